-- slow: eight 60 s walks (about 45 s wall on 2 cores); skipped with NMS_QUICK=1.
-- With the seed's gains (the default) and the
-- paper's springs, NMS-ref, NMS-1, NMS-2 and NMS-3 all walk 60 s on Geyer's
-- Simulink model (the default scene), at the default step and at half of it.
-- (The paper appendix's model, scenes/human_appendix.lua, does not: NMS-ref
-- falls at 3.42 s, pinned by scenes/regress/nms_ref_appendix.lua.)
local T = require("nms.test")
local W = nms.walker
local dt = nms.scene("human").dt
local jobs = {}
for _, h in ipairs({ dt, dt / 2 }) do
  for _, c in ipairs(W.configs()) do jobs[#jobs + 1] = { config = c.name, dt = h } end
end
local res, errs = nms.parallel.map(function(j)
  local sim = W.build({ muscles = W.config_muscles(j.config), dt = j.dt })
  sim:run(60)
  local st, why, tf = sim:status()
  local _, _, touchdowns = sim:energy()
  return { status = st, why = why, t = tf or sim:time(), touchdowns = touchdowns }
end, jobs, { timeout_s = 900 })
for i, j in ipairs(jobs) do
  local r = res[i]
  local name = ("%s walks 60 s at dt %.4g ms"):format(j.config, j.dt * 1e3)
  if type(r) ~= "table" then
    T.check(name, false, tostring(errs[i]))
  else
    T.check(name, r.status == "running", ("%s at %.2f s: %s"):format(r.status, r.t, tostring(r.why)))
    -- about 0.64 s per step at 1.25 m/s: a walker that stopped stepping would not count 80
    T.check(j.config .. " keeps stepping (> 80 touch-downs in 60 s)", (r.touchdowns or 0) > 80, r.touchdowns)
  end
end
T.finish()
