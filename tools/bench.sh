#!/bin/sh
# make bench: prints "name: value" lines (figures measured in this run).
# make bench REF=<another build folder> (e.g. one of today's main) adds the
# paired ratios: this build and REF's nms alternately, 3 pairs of each.
B=${1:-build}
"$B/nms" run scripts/bench.lua -D what=passive -o out/bench
"$B/nms" run scripts/bench.lua -D what=nms_ref -o out/bench
# stepping only, as nms_ref.lua runs it (CSV), the dWorldStep share
"$B/nms" run scripts/bench.lua -D what=cost -o out/bench
if [ -n "$REF" ]; then
  # each pair: this build, then REF's, 5 s walks (best of 3 inside each run);
  # the ratio REF / this per pair, the median of the 3 printed
  : > out/bench/pairs.txt
  for i in 1 2 3; do
    a=$("$B/nms" run scripts/bench.lua -D what=pair -D seconds=5 -o out/bench/pair_this)
    r=$("$REF/nms" run scripts/bench.lua -D what=pair -D seconds=5 -o out/bench/pair_ref)
    printf '%s\n%s\n' "$a" "$r" | awk '
      /^step_us:/ { s[n_s++] = $2 } /^nms_ref_csv_us_per_step:/ { c[n_c++] = $2 }
      END { printf "%.4f %.4f %s %s %s %s\n", s[1] / s[0], c[1] / c[0], s[0], s[1], c[0], c[1] }' >> out/bench/pairs.txt
  done
  sort -n -k1 out/bench/pairs.txt | awk 'NR == 2 { printf "step_speedup_vs_ref: %s     # REF / this build, stepping only, median of 3 pairs (%s vs %s us)\n", $1, $3, $4 }'
  sort -n -k2 out/bench/pairs.txt | awk 'NR == 2 { printf "nms_ref_csv_speedup_vs_ref: %s     # REF / this build, as nms_ref.lua runs it (%s vs %s us)\n", $2, $5, $6 }'
else
  echo "step_speedup_vs_ref: not measured     # make bench REF=<build folder of the reference>"
fi
"$B/nms" run scripts/bench.lua -D what=nms_ref_coarse -o out/bench
"$B/nms" run scripts/bench.lua -D what=conv -o out/bench
"$B/nms" run scripts/bench.lua -D what=converged -o out/bench
"$B/nms" run scripts/bench.lua -D what=robot -o out/bench
"$B/nms" run scripts/bench.lua -D what=rss -o out/bench
"$B/nms" run scripts/bench.lua -D what=lua_pd -o out/bench
"$B/nms" run scripts/bench.lua -D what=render -o out/bench
"$B/nms" run scripts/bench_optimize.lua -D eval=nms.optimisation.eval_walker -D evals=12 -o out/bench
exit 0
