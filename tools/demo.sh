#!/bin/sh
# make demo: runs NMS-ref (10 s) at the converged step of Geyer's ground law
# (the explicit integration at 7.8 us, as make paper: docs/NUMERICS.md "Step
# size") with its stick-figure frames, and prints the metrics table beside the
# paper's; outputs go to out/nms_ref/, and the last line is the page to open
# (report.html: frames, plots, table, parameters).
B=${1:-build}
"$B/nms" run scripts/nms_ref.lua -D integration=explicit -D dt=0.0000078125 -D frames=1 -D report=1 || exit 1
echo "open the report page: file://$(pwd)/out/nms_ref/report.html"
