#!/bin/sh
# Runs the C unit tests and every Lua scenario test through the real nms
# binary; sums their "N passed, N failed" lines into one last line.
# NMS_QUICK=1 skips tests marked slow (used by check-asan).
# Each Lua test gets -D nms_bin=<absolute $BUILD/nms>: tests that start a child nms
# take it, so under check-asan the children are the sanitizer build too.
BUILD=${1:-build}
NMS_BIN=$(cd "$BUILD" && pwd)/nms
P=0; F=0; seen=" "
SKIPS=out/tests/skipped.txt
mkdir -p out/tests; : > "$SKIPS"
tally() { # $1 = log file, $2 = label, $3 = exit code
  line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$1" | tail -n 1)
  if [ -z "$line" ]; then
    echo "FAIL $2 (no result line, exit $3)"; tail -n 20 "$1"; F=$((F + 1)); return
  fi
  p=$(echo "$line" | cut -d' ' -f1); f=$(echo "$line" | cut -d' ' -f3)
  if [ "$3" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; echo "FAIL $2 (exit $3)"; tail -n 20 "$1"; fi
  P=$((P + p)); F=$((F + f))
}
mkdir -p out/tests
log=out/tests/unit.log
"$BUILD/nms_test" > "$log" 2>&1; rc=$?
grep -E '^(FAIL|  )' "$log"
tally "$log" unit $rc
echo "unit: $(tail -n 1 "$log")"
# tests/lua/api/ (the library's functions and the engine's Lua API) and
# tests/lua/studies/ (the paper, robustness, sweeps, examples), and any test
# still at tests/lua/ itself; the names are unique across the folders (the
# logs are out/tests/<name>.log)
for t in tests/lua/test_*.lua tests/lua/*/test_*.lua; do
  [ -f "$t" ] || continue
  name=$(basename "$t" .lua)
  case "$seen" in *" $name "*) echo "FAIL $t: a second test named $name"; F=$((F + 1)); continue ;; esac
  seen="$seen$name "
  if [ -n "$NMS_QUICK" ] && grep -q '^-- slow' "$t"; then continue; fi
  log=out/tests/$name.log
  "$BUILD/nms" run "$t" -o "out/tests/$name" -D nms_bin="$NMS_BIN" > "$log" 2>&1; rc=$?
  grep -E '^(FAIL|  )' "$log"
  tally "$log" "$name" $rc
  echo "$name: $(grep -E '^[0-9]+ passed' "$log" | tail -n 1)"
  # a test that could not run a part says "skip: why" (a missing browser, MPI, tmux)
  grep -E '^ *skip: ' "$log" | sed -e 's/^ *skip: *//' -e "s/^/  $name: /" >> "$SKIPS"
done
# the skips last, so they do not scroll away: what did not run, and why
S=$(wc -l < "$SKIPS" | tr -d ' ')
if [ "$S" -gt 0 ]; then
  echo "$S skipped (tools/deps.sh, as root, installs what they need):"
  cat "$SKIPS"
fi
echo "$P passed, $F failed, $S skipped"
[ "$F" -eq 0 ]
