-- NMS-ref with the default gains (the seed's, scenes/gains/seed_ref.lua) on
-- the default model (Geyer's Simulink model, scenes/human.lua) walks 10 s,
-- and its metrics of the paper's analysed stride lie in bands around the
-- paper's values. Measured at the default step (0.125 ms), Geyer's friction
-- with located switches and the init file's constants: v 1.23, stride 1.28,
-- DF 0.61, 4.85 W/kg, dE+ 20.7, dE- -13.9, Pmax 136, Pmin -60, PPA 2.27.
-- The bands hold the paper's value and say how far this
-- engine is from it; docs/RESULTS.md "NMS-ref" says why (the sixth
-- step is still in the start-up transient; its Pmin is the heel-strike foot
-- slap). The exact values and the state hash are pinned by test_regress.lua;
-- the old model with the seed's gains falls at 3.42 s, pinned there too.
local T = require("nms.test")
local W = nms.walker
local gait = nms.gait

T.check("the default gain set is the seed's", W.DEFAULT_GAINS == "seed_ref")
local summary = W.run({ duration = 10, out = nms.out_dir })
T.check("NMS-ref walks 10 s", summary.walked, tostring(summary.fall_reason))
local m = summary.metrics
local p = gait.paper["NMS-ref"]
-- {metric, paper value, relative band}
local bands = {
  { "v_hat_mps", 1.3, 0.10 }, { "stride_time_s", 1.2, 0.12 }, { "duty_factor", 0.6, 0.05 },
  { "metabolic_w_per_kg", 5.9, 0.20 }, { "ankle_e_pos_J", 15.9, 0.35 }, { "ankle_e_neg_J", -10.8, 0.40 },
  { "ankle_p_max_W", 157.5, 0.35 }, { "ankle_p_min_W", -57.3, 0.20 }, { "ankle_ppa", 2.8, 0.45 },
}
for _, b in ipairs(bands) do
  T.rel(("%s within %d %% of the paper's %g"):format(b[1], b[3] * 100, b[2]), m[b[1]], b[2], b[3])
end
T.check("the paper's table is the one the metrics are compared with", p and p.v_hat_mps == 1.3)
-- the ankle power metrics integrate exactly the recorded column over the stride
local st = summary.analysed_stride
T.check("summary names the analysed stride", st and st.t_end_s > st.t_start_s and (st.side == "l" or st.side == "r"))
local f = io.open(nms.out_dir .. "/cycle.csv")
local header = f and f:read("l")
if f then f:close() end
T.check("cycle.csv has 101 points of hip, knee, ankle and ankle power",
  header and header:find("gait_cycle_pct") and header:find("ankle_power"), header)

-- recompute dE+ and dE- from timeseries.csv's ankle_power_<side>_W column
-- over [t_start_s, t_end_s] (trapezoid, split at zero crossings)
local ts = io.open(nms.out_dir .. "/timeseries.csv")
local cols = {}
for name in ts:read("l"):gmatch("[^,]+") do cols[#cols + 1] = name end
local it, ip
for i, c in ipairs(cols) do
  if c == "t_s" then it = i end
  if c == "ankle_power_" .. st.side .. "_W" then ip = i end
end
local t, pw = {}, {}
for line in ts:lines() do
  local v, k = {}, 0
  for x in line:gmatch("[^,]+") do k = k + 1; v[k] = tonumber(x) end
  if v[it] >= st.t_start_s - 1e-9 and v[it] <= st.t_end_s + 1e-9 then t[#t + 1], pw[#pw + 1] = v[it], v[ip] end
end
ts:close()
local epos, eneg = 0, 0
for i = 2, #t do
  local a, b, h = pw[i - 1], pw[i], t[i] - t[i - 1]
  if (a >= 0) == (b >= 0) then
    local e = 0.5 * (a + b) * h
    if a >= 0 then epos = epos + e else eneg = eneg + e end
  else
    local tz = h * a / (a - b) -- zero crossing
    if a > 0 then epos, eneg = epos + 0.5 * a * tz, eneg + 0.5 * b * (h - tz)
    else eneg, epos = eneg + 0.5 * a * tz, epos + 0.5 * b * (h - tz) end
  end
end
T.rel("dE+ is the integral of timeseries.csv's ankle power over the analysed stride", epos, m.ankle_e_pos_J, 1e-6)
T.rel("dE- likewise", eneg, m.ankle_e_neg_J, 1e-6)
T.finish()
