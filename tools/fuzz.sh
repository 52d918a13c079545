#!/bin/sh
# make fuzz: runs the fuzz target (tests/fuzz/fuzz.lua) over N inputs in
# batches of one nms process each; when a process dies (a signal, an abort,
# a sanitizer report: any non-zero exit), the input it was running (from the
# progress file) is regenerated into tests/fuzz/crashes/ as a regression
# input and fuzzing goes on after it. Last line: "fuzz: N inputs ..., C crash(es)".
#   sh tools/fuzz.sh [BUILD] [N] [SEED] [BATCH]
# FUZZ_CRASHES=DIR keeps crashes elsewhere; FUZZ_EXTRA="-D crash_at=I"
# passes options to the fuzzer (a test of this script).
BUILD=${1:-build}
N=${2:-1000000}
SEED=${3:-1}
BATCH=${4:-20000}
OUT=${FUZZ_OUT:-out/fuzz}
CRASHES=${FUZZ_CRASHES:-tests/fuzz/crashes}
mkdir -p "$OUT" "$CRASHES"
i=1
crashes=0
t0=$(date +%s)
while [ "$i" -le "$N" ]; do
  n=$BATCH
  if [ $((i + n - 1)) -gt "$N" ]; then n=$((N - i + 1)); fi
  rm -f "$OUT/progress"
  NMS_FSYNC=0 "$BUILD/nms" run tests/fuzz/fuzz.lua -D seed="$SEED" -D start="$i" -D n="$n" \
    -D progress="$OUT/progress" $FUZZ_EXTRA -o "$OUT/run" > "$OUT/last.log" 2>&1
  rc=$?
  if [ "$rc" -eq 0 ]; then
    tail -n 1 "$OUT/last.log"
    i=$((i + n))
    continue
  fi
  at=$(awk '{print $1; exit}' "$OUT/progress" 2>/dev/null)
  case "$at" in
    ''|*[!0-9]*) echo "fuzz: the fuzzer itself failed (exit $rc):"; tail -n 20 "$OUT/last.log"; exit 2 ;;
  esac
  keep=$CRASHES/seed$SEED-input$at.lua
  "$BUILD/nms" run tests/fuzz/fuzz.lua -D seed="$SEED" -D only="$at" -D save="$keep" -o "$OUT/run" > /dev/null
  crashes=$((crashes + 1))
  echo "fuzz: input $at (seed $SEED) killed the process (exit $rc); kept as $keep"
  tail -n 5 "$OUT/last.log"
  i=$((at + 1))
done
echo "fuzz: $N inputs (seed $SEED) in $(( $(date +%s) - t0 )) s, $crashes crash(es)"
[ "$crashes" -eq 0 ]
