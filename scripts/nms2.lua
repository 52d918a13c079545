-- NMS-2 of the seed paper: the SOL MTU replaced by linear spring. Starts as NMS-ref,
-- turns the spring on after the third step (loading while heel and ball are down,
-- off when the foot lifts), keeps the reflex gains. summary.json carries the
-- same metrics as NMS-ref (scripts/nms_ref.lua), plus the springs used.
--   build/nms run scripts/nms2.lua [-D duration=10|60] [-D frames=0|1] [-D springs=paper|fit]
--       [-D gains=NAME] [-D filmstrip=0|1] [-D after_steps=3] [-D step=6] [-D dt=0.000125]
--       [-D k_GAS=N/mm -D l0_GAS=m -D k_SOL=N/mm -D l0_SOL=m (override one spring)]
-- A fall is a result: walked = false with the fall time and reason.
local R = require("nms.paper.run_config")
R.main_config("nms2")
