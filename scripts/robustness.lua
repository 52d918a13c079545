-- What do the springs cost in robustness? (issue 27) One command, a map:
-- for NMS-ref, NMS-1, NMS-2, NMS-3 (nms.paper.data) and each gain set, the
-- largest survivable forward and backward trunk push at every phase of
-- several steady strides, the largest step up and down, the steepest slope
-- up and down, and the largest sudden belt-speed change either way, each by
-- bisection from one shared warm-up per configuration (nms.analysis.robustness_trials says
-- exactly what is measured and how).
--   build/nms run scripts/robustness.lua [-D configs=ref,nms1,nms2,nms3]
--       [-D gains=seed_ref,ga_paper] [-D seeds_dir=out/findings_seeds]
--       [-D measures=push,step,slope,belt] [-D workers=N] [-D docs=1]
--       [-D warmup=8] [-D strides=3] [-D phases=10] [-D width=0.1] [-D hold=4]
--       [-D push_max=100] [-D push_tol=2] [-D step_max=0.2] [-D step_tol=0.005]
--       [-D slope_max=0.5] [-D slope_tol=0.01] [-D belt_max=2] [-D belt_tol=0.05]
--       [-D walk_m=4] [-D edge_m=1] [-D springs=paper|fit]
--   build/nms run scripts/robustness.lua -D from=out/robustness/robustness.json [-D docs=1]
--       (re-writes the outputs from a finished run, without running it again)
--   mpirun -n 3 build/nms run scripts/robustness.lua -D backend=mpi ...
-- Writes robustness.csv (every bisection), robustness.md (the table, one
-- sentence per configuration, the pushes by phase), robustness.json and one
-- polar plot per run (push_<gains>_<config>.svg) into out/robustness/ (or -o).
-- -D docs=1 also rewrites the measured section of docs/ROBUSTNESS.md.
local RB = require("nms.analysis.robustness_trials")
local RR = require("nms.output.robustness_report")
local res
if nms.params.from then
  -- -D from=PATH: re-write the outputs (and with -D docs=1 the docs) from a
  -- robustness.json without running the study again
  res = RR.load(nms.params.from)
else
  res = RB.run(RB.options())
end
-- under MPI every rank runs the warm-ups (deterministic, so the same) and
-- reaches the one map; the workers leave from inside it, rank 0 writes
local paths = RR.write(res, nms.out_dir)
io.write(RR.markdown(res))
for _, p in ipairs(paths) do print("wrote " .. p) end
if nms.param("docs", false) then
  local doc = nms.home .. "/docs/ROBUSTNESS.md"
  print("updated " .. RR.update_docs(doc, res))
end
