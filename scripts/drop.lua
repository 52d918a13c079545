-- The passive body dropped from 5 cm: it falls, lands and settles. Writes
-- timeseries.csv and summary.json (and frames with -D frames=1).
local duration = nms.param("duration", 4.0)
local sim = nms.load("drop", { dt = nms.param("dt", nil) })
sim:record({ every = math.max(1, math.floor(0.001 / sim:dt() + 0.5)) })
if nms.param("frames", false) and nms.render_lua then
  nms.render_lua.record(sim, { dir = nms.out_dir .. "/frames", every_ms = 1000 / 30 })
end
sim:run(duration)
local fy = 0
for _, c in ipairs(sim:contacts()) do fy = fy + c.fy end
local weight = sim:model().mass * sim:model().gravity
local _, com_y = sim:com()
local s = nms.write_outputs(sim, {
  metrics = { grf_y_total_N = fy, weight_N = weight, grf_over_weight = fy / weight, com_y_m = com_y },
})
print(("drop: %.1f s simulated; summed vertical ground force %.1f N = %.4f x weight; hash %s")
  :format(s.sim_time_s, fy, fy / weight, s.state_hash))
print("outputs in " .. nms.out_dir .. "/ (timeseries.csv, summary.json)")
