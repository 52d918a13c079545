-- Studies "downhill / uphill / a step": NMS-ref walks onto a slope or a step
-- that starts 2 m ahead; a fall is judged against the local ground (the
-- centre of mass less than 0.5 m above the ground under it) and the reason
-- says which rule ended the run.
--   nms run scripts/examples/terrain.lua [-D terrain=downhill|uphill|step_up|step_down]
--       [-D grade=0.05] [-D step=0.02 (m)] [-D duration=10] [-D frames=0]
local kind = nms.param("terrain", "downhill")
local grade, step = nms.param("grade", 0.05), nms.param("step", 0.02)
local profiles = {
  downhill = nms.perturb.slope(2, -grade), uphill = nms.perturb.slope(2, grade),
  step_up = nms.perturb.slope(2, 0, 100, step), step_down = nms.perturb.slope(2, 0, 100, -step),
}
local profile = profiles[kind]
if not profile then error("-D terrain=" .. kind .. ": must be downhill, uphill, step_up or step_down") end
local sim = nms.walker.build({ scene_overrides = { ground = { profile = profile } } })
sim:record({ every = 8 })
if nms.param("frames", false) then
  nms.render.record(sim, { dir = nms.out_dir .. "/frames", every_ms = 1000 / 30, title = "NMS-ref, " .. kind })
end
sim:run(nms.param("duration", 10))
local st, why, t = sim:status()
local s = sim:series()
local x = sim:segment("hat").x
local out = { terrain = kind, grade = grade, step_m = step, walked = st == "running", fall_reason = why, fall_time_s = t,
  distance_m = x - s.hat_x_m[1], com_height_end_m = s.com_height_m[#s.com_height_m], ground_at_end_m = sim:ground_height(x) }
print(("%s: %s after %.1f m (CoM %.2f m above the local ground at the end, ground at %.2f m)"):format(kind,
  st == "running" and ("walked " .. sim:time() .. " s") or ("fell at " .. ("%.2f"):format(t) .. " s: " .. why),
  out.distance_m, out.com_height_end_m, out.ground_at_end_m))
nms.write_outputs(sim, out)
nms.render.snapshot(sim, nms.out_dir .. "/end.png", { width = 480, height = 360,
  title = ("NMS-ref, %s: %s"):format(kind, out.walked and "walked" or "fell") })
