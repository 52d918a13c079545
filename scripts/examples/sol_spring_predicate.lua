-- Study "a custom SOL spring": NMS-2 (SOL replaced by the paper's linear
-- spring) with its own engagement rule, which sees the simulation: the spring
-- holds while the foot's ball is on the ground and the ankle is dorsiflexed
-- past neutral (Geyer's ankle angle below 90 deg).
--   nms run scripts/examples/sol_spring_predicate.lua [-D duration=10]
local spring = nms.muscles.spring("SOL")             -- k = 200 N/mm, l0 = 0.290 m
spring.engage = function(side, muscle, sim)         -- called every step per leg
  local ball_down = false
  for _, c in ipairs(sim:contacts()) do
    if c.leg == side and c.point == "ball" and c.touching then ball_down = true end
  end
  return ball_down and sim:joint("ankle_" .. side).angle_deg < 90
end
local sim = nms.walker.build({ muscles = { SOL = spring } })
nms.walker.record(sim)
sim:run(nms.param("duration", 10))
local m, stride = nms.walker.measure(sim)
local st, why, t = sim:status()
print(("NMS-2 with the custom rule: %s"):format(st == "running" and "walked" or ("fell at %.2f s (%s)"):format(t, why)))
if m then
  print(("sixth step: Pmax %.0f W (%.2f W/kg), v %.2f m/s, %.2f W/kg metabolic"):format(m.ankle_p_max_W,
    m.ankle_p_max_W / sim:model().mass, m.v_hat_mps, m.metabolic_w_per_kg))
  -- the cycle at full resolution keeps the true peak (a 101-point resampling can miss it)
  local cyc = nms.gait.cycle(sim:series(), stride, { "ankle_power_" .. stride.side .. "_W" }, "full")
  local peak = -math.huge
  for _, p in ipairs(cyc["ankle_power_" .. stride.side .. "_W"]) do peak = math.max(peak, p) end
  local c101, p101 = nms.gait.cycle(sim:series(), stride, { "ankle_power_" .. stride.side .. "_W" }), -math.huge
  for _, p in ipairs(c101["ankle_power_" .. stride.side .. "_W"]) do p101 = math.max(p101, p) end
  print(("peak of the full-resolution cycle: %.0f W, of the 101-point cycle %.0f W (the metric: %.0f W)"):format(peak,
    p101, m.ankle_p_max_W))
  nms.gait.write_cycle_csv(nms.out_dir .. "/cycle_full.csv", cyc)
end
nms.write_outputs(sim, { metrics = m or {} })
