#!/bin/sh
# make demo: runs NMS-ref (10 s) with its stick-figure frames and prints the
# metrics table beside the paper's; outputs go to out/nms_ref/, and the last
# line is the page to open (report.html: frames, plots, table, parameters).
B=${1:-build}
"$B/nms" run scripts/nms_ref.lua -D frames=1 -D report=1 || exit 1
echo "open the report page: file://$(pwd)/out/nms_ref/report.html"
