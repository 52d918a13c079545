-- The run behind regress_scenes/short_walk.lua (a regression scene of the user): NMS-ref for -D duration s; writes
-- summary.json with two metrics (what the scene pins).
local sim = nms.walker.build({})
local x0 = sim:segment("hat").x
sim:run(nms.param("duration", 1.5))
nms.write_outputs(sim, { metrics = {
  distance_m = sim:segment("hat").x - x0,
  hat_vx_end_mps = sim:segment("hat").vx,
} })
