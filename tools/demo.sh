#!/bin/sh
# make demo: runs NMS-ref (10 s) with its stick-figure frames and prints the
# metrics table beside the paper's; outputs go to out/nms_ref/.
B=${1:-build}
"$B/nms" run scripts/nms_ref.lua -D frames=1 || exit 1
