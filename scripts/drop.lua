-- The passive body dropped from 5 cm: it falls, lands and settles. Writes
-- timeseries.csv and summary.json (and frames with -D frames=1).
local duration = nms.param("duration", 4.0)
local sim = nms.load("drop", { dt = nms.param("dt", nil) })
nms.mkdir(nms.out_dir)
sim:record({ every = math.max(1, math.floor(0.001 / sim:dt() + 0.5)), file = nms.out_dir .. "/timeseries.csv" })
if nms.param("frames", false) and nms.render then
  nms.render.record(sim, { dir = nms.out_dir .. "/frames", every_ms = 1000 / 30 })
end
-- the mean over the last 0.5 s: a collapsed joint resting on Geyer's soft
-- stop switches its stop torque on and off from step to step
local sum, n = 0, 0
sim:on_step(function(s)
  if s:time() >= duration - 0.5 then
    for _, c in ipairs(s:contacts()) do sum = sum + c.fy end
    n = n + 1
  end
end, 1)
sim:run(duration)
local fy = sum / math.max(n, 1)
local weight = sim:model().mass * sim:model().gravity
local _, com_y = sim:com()
local s = nms.write_outputs(sim, {
  metrics = { grf_y_total_N = fy, weight_N = weight, grf_over_weight = fy / weight, com_y_m = com_y },
})
print(("drop: %.1f s simulated; summed vertical ground force (mean of the last 0.5 s) %.1f N = %.4f x weight; hash %s")
  :format(s.sim_time_s, fy, fy / weight, s.state_hash))
print("outputs in " .. nms.out_dir .. "/ (timeseries.csv, summary.json)")
