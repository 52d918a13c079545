-- Study "plots": the figures people show from a run with a push, in the units
-- of the human reference bands: the gait cycle of the stride the push falls
-- in (joint angles in clinical senses, ankle power in W/kg against Falisse
-- 2019, from every recorded sample so the peaks are the true ones, the push
-- marked), a time plot of the trunk speed with the push marked, and a frame
-- with its legend.
--   nms run scripts/examples/plots.lua [-D duration=6] [-D at=4.2] [-D force=-250]
local at, force = nms.param("at", 4.2), nms.param("force", -250)
local sim = nms.walker.build({})
nms.walker.record(sim)
sim:push({ segment = "hat", force = { force, 0 }, start = at, duration = 0.1, profile = "half_sine" })
sim:run(at + 0.05)
nms.render.snapshot(sim, nms.out_dir .. "/frame.png", { width = 640, height = 480, legend = true,
  title = ("NMS-ref, push %+.0f N"):format(force) })
sim:run(nms.param("duration", 6) - sim:time())
local s = sim:series()
-- the left stride that contains the push
local function stride_from(t)
  local ok, st = pcall(nms.gait.stride, s, { side = "l", t_start = t })
  return ok and st or nil
end
local stride = stride_from(at - 1.2)
while stride and stride.t_end_s < at do stride = stride_from(stride.t_end_s) end
if not stride then print("no complete left stride contains the push (run longer: -D duration=)") end
local files = {}
if stride then
  local cyc = nms.gait.cycle(s, stride, nil, "full")
  local pct = 100 * (at - stride.t_start_s) / (stride.t_end_s - stride.t_start_s)
  files.cycle = nms.plot.gait_cycle({ csv = cyc, out = nms.out_dir .. "/cycle.png", geyer = true,
    mass = sim:model().mass, marker = pct, marker_label = "push",
    columns = { hip = "hip_angle_l_deg", knee = "knee_angle_l_deg", ankle = "ankle_angle_l_deg",
      ankle_power = "ankle_power_l_W" },
    title = ("NMS-ref, left stride with a %+.0f N push at %.0f %%"):format(force, pct), label = "NMS-ref (left)" })
end
files.speed = nms.plot.lines({ csv = s, x = "t_s", y = { "hat_vx_mps", "com_vx_mps" }, out = nms.out_dir .. "/speed.png",
  labels = { "trunk", "centre of mass" }, xlabel = "t (s)", ylabel = "forward speed (m/s)", marker = at,
  marker_label = "push", title = "forward speed" })
local st = sim:status()
print(("push %+.0f N at %.1f s: %s; plots: %s, %s, %s"):format(force, at, st == "running" and "recovered" or "fell",
  tostring(files.cycle), tostring(files.speed), nms.out_dir .. "/frame.png"))
