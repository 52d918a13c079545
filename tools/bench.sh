#!/bin/sh
# make bench: prints "name: value" lines (figures measured in this run).
B=${1:-build}
"$B/nms" run scripts/bench.lua -D what=passive -o out/bench
"$B/nms" run scripts/bench.lua -D what=nms_ref -o out/bench
"$B/nms" run scripts/bench.lua -D what=nms_ref_coarse -o out/bench
"$B/nms" run scripts/bench.lua -D what=conv -o out/bench
"$B/nms" run scripts/bench.lua -D what=rss -o out/bench
"$B/nms" run scripts/bench.lua -D what=lua_pd -o out/bench
"$B/nms" run scripts/bench.lua -D what=render -o out/bench
"$B/nms" run scripts/bench_optimize.lua -D eval=nms.eval_walker -D evals=12 -o out/bench
exit 0
