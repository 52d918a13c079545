-- Tests of scripts/nms/analysis/gait.lua (events, analysed stride, the seed's gait and
-- ankle power measures, cycle resampling, spring fit, double hump, paper
-- table) on synthetic series whose answers are known by hand.
local T = require("nms.test")
local gait = require("nms.analysis.gait")
local pi = math.pi

-- 5 s at 1 kHz. Left touch-downs at samples 100 + 1200 k (t = 0.1 + 1.2 k),
-- right at 700 + 1200 k (t = 0.7 + 1.2 k); each stance 720 samples (0.72 s):
-- stride 1.2 s, duty factor 0.6, toe-off at 60 % of the stride.
-- Steps: 1 l 0.1, 2 r 0.7, 3 l 1.3, 4 r 1.9, 5 l 2.5, 6 r 3.1 -> the
-- analysed stride is right, 3.1 .. 4.3 s, toe-off 3.82 s.
local dt, N = 0.001, 5001
local A, P = 150, 1.2
local function series()
  local s = { t_s = {}, hat_x_m = {}, contact_l = {}, contact_r = {}, metab_W = {}, metab_J = {},
    ankle_power_r_W = {}, ankle_power_l_W = {}, ramp = {}, F_SOL_r_N = {}, lmtu_SOL_r_m = {} }
  for i = 1, N do
    local k = i - 1
    local t = k * dt
    s.t_s[i] = t
    s.hat_x_m[i] = 0.3 + 1.25 * t -- constant-speed HAT
    s.contact_l[i] = (k >= 100 and (k - 100) % 1200 < 720) and 1 or 0
    s.contact_r[i] = (k >= 700 and (k - 700) % 1200 < 720) and 1 or 0
    s.metab_W[i] = 400           -- 400 W / 80 kg = 5 W/kg
    s.metab_J[i] = 400 * t
    -- A sin over the stride starting at 3.1 s: 3.1 - 0.1 = 2.5 periods, so the
    -- stride starts with the negative half: P < 0 on 0..50 %, > 0 on 50..100 %
    s.ankle_power_r_W[i] = A * math.sin(2 * pi * (t - 0.1) / P)
    s.ankle_power_l_W[i] = 0
    s.ramp[i] = 3 * t + 1
    -- SOL force-length during the right stances (u = 0..1 over 0.72 s):
    -- u < 0.2: F falls 300 -> F_a at constant l = 0.292 (unloading of the
    -- previous step), 0.2..0.8: F = k (l - l0) with l rising 0.292 -> 0.302,
    -- after 0.8 F and l fall; in swing F = 5000 N (must be ignored)
    local kS, l0 = 53e3, 0.2905
    local Fa = kS * (0.292 - l0)
    local ph = (k - 700) % 1200
    if k >= 700 and ph < 720 then
      local u = ph / 720
      local l, F
      if u < 0.2 then
        l = 0.292; F = 300 + (Fa - 300) * u / 0.2
      elseif u <= 0.8 then
        l = 0.292 + 0.010 * (u - 0.2) / 0.6; F = kS * (l - l0)
      else
        l = 0.302 - 0.02 * (u - 0.8); F = kS * (0.302 - l0) * (1 - (u - 0.8) / 0.2)
      end
      s.lmtu_SOL_r_m[i], s.F_SOL_r_N[i] = l, F
    else
      s.lmtu_SOL_r_m[i], s.F_SOL_r_N[i] = 0.28, 5000
    end
  end
  return s
end
local s = series()

-- events
local ev = gait.events(s, "r")
T.check("events: 4 right touch-downs", #ev.heel_strike_s == 4, tostring(#ev.heel_strike_s))
T.near("events: first right touch-down 0.7 s", ev.heel_strike_s[1], 0.7, 1e-12)
T.near("events: first right toe-off 1.42 s", ev.toe_off_s[1], 1.42, 1e-12)
T.check("events: 9 steps both legs", #ev.steps == 9, tostring(#ev.steps))
local order = {}
for _, st in ipairs(ev.steps) do order[#order + 1] = st.side end
T.check("events: steps alternate l r l r ...", table.concat(order) == "lrlrlrlrl", table.concat(order))
T.near("events: step 6 at 3.1 s", ev.steps[6].t_s, 3.1, 1e-12)
T.check("events: a leg down at t = 0 is not a touch-down by default", (function()
  local c = { t_s = { 0, 1, 2, 3 }, contact_l = { 1, 0, 1, 0 }, contact_r = { 0, 0, 0, 0 } }
  local a = gait.events(c, "l")
  local b = gait.events(c, "l", { initial = true })
  return #a.heel_strike_s == 1 and a.heel_strike_s[1] == 2 and #b.heel_strike_s == 2 and b.heel_strike_s[1] == 0
end)())

-- stride
local st = gait.stride(s)
T.check("stride: sixth step is the right leg", st.side == "r", tostring(st.side))
T.near("stride: t_start 3.1 s", st.t_start_s, 3.1, 1e-12)
T.near("stride: t_end 4.3 s", st.t_end_s, 4.3, 1e-12)
T.check("stride: indices", st.i0 == 3101 and st.i1 == 4301 and st.step == 6, st.i0 .. " " .. st.i1)
local stl = gait.stride(s, { side = "l" })
T.near("stride side=l: first left at step >= 6 is step 7 at 3.7 s", stl.t_start_s, 3.7, 1e-12)
T.check("stride side=l: step 7", stl.step == 7 and stl.side == "l")
local st3 = gait.stride(s, { step = 3 })
T.near("stride step 3: 1.3 s", st3.t_start_s, 1.3, 1e-12)
local stt = gait.stride(s, { t_start = 2.0 })
T.near("stride t_start=2.0: next touch-down 2.5 s (left)", stt.t_start_s, 2.5, 1e-12)
T.check("stride: error when the step has no next touch-down", not pcall(gait.stride, s, { step = 9 }))

-- metrics
local m = gait.metrics(s, st, { mass = 80 })
T.near("v_hat 1.25 m/s (constant-speed HAT)", m.v_hat_mps, 1.25, 1e-9)
T.near("stride time 1.2 s", m.stride_time_s, 1.2, 1e-12)
T.near("duty factor 0.72/1.2 = 0.6", m.duty_factor, 0.6, 1e-9)
T.near("toe-off at 60 %", m.toe_off_pct, 60, 1e-9)
T.near("metabolic 400 W / 80 kg = 5 W/kg (metab_J)", m.metabolic_w_per_kg, 5, 1e-9)
local s2 = series(); s2.metab_J = nil
T.near("metabolic 5 W/kg (trapezoid of metab_W)", gait.metrics(s2, st).metabolic_w_per_kg, 5, 1e-9)
-- integral of the positive half of A sin over one period = A T / pi
T.rel("ankle e_pos = A T / pi", m.ankle_e_pos_J, A * P / pi, 1e-5)
T.rel("ankle e_neg = -A T / pi", m.ankle_e_neg_J, -A * P / pi, 1e-5)
T.near("ankle e_tot = 0", m.ankle_e_tot_J, 0, 1e-6)
T.near("ankle P_max = A", m.ankle_p_max_W, A, 1e-6)
T.near("ankle P_min = -A", m.ankle_p_min_W, -A, 1e-6)
T.near("ankle PPA = 1", m.ankle_ppa, 1, 1e-6)
T.near("stance-only P_min = -A (min at 25 %, toe-off at 60 %)", m.ankle_p_min_stance_W, -A, 1e-6)
do -- a swing-phase spike of -3 A at 80 % sets the stride's Pmin, not the stance's
  local s3 = series()
  local col = s3["ankle_power_" .. st.side .. "_W"]
  local ispike = st.i0 + math.floor(0.8 * (st.i1 - st.i0))
  col[ispike] = -3 * A
  local m3 = gait.metrics(s3, st)
  T.near("spike: stride P_min = -3 A", m3.ankle_p_min_W, -3 * A, 1e-9)
  T.near("spike: stride PPA = 1/3", m3.ankle_ppa, 1 / 3, 1e-6)
  T.near("spike: stance P_min stays -A", m3.ankle_p_min_stance_W, -A, 1e-6)
  -- P = -A sin(2 pi t / T): over the stance (toe-off at 60 %) the largest
  -- value is at the toe-off, A sin(0.2 pi) = 0.5878 A
  T.near("spike: stance P_max = A sin(0.2 pi) (the stance ends at 60 %)", m3.ankle_p_max_stance_W,
    A * math.sin(0.2 * math.pi), 1e-3 * A)
  T.near("spike: stance PPA = sin(0.2 pi), both peaks over the stance", m3.ankle_ppa_stance, math.sin(0.2 * math.pi), 1e-3)
end
T.near("ankle peak at 75 %", m.ankle_peak_pct, 75, 1e-6)
T.near("APO onset = zero crossing at 50 %", m.apo_onset_pct, 50, 0.1)
-- P > 5 % A first where sin > 0.05: asin(0.05)/(2 pi) of the stride after 50 %
T.near("APO onset (5 % threshold)", m.apo_onset_thresh_pct, 50 + 100 * math.asin(0.05) / (2 * pi), 0.1)
T.check("sine: no double hump", m.ankle_double_hump == 0)
-- the split-at-zero trapezoid is exact for a piecewise-linear power
do
  local p = { t_s = { 0, 1, 2 } }
  local pos, neg = gait.integrate_parts(p.t_s, { -1, 3, 3 }, 1, 3)
  -- segment 1: zero at 0.25: -1*0.25/2 = -0.125, 3*0.75/2 = 1.125; segment 2: 3
  T.near("integrate_parts: positive 4.125", pos, 4.125, 1e-15)
  T.near("integrate_parts: negative -0.125", neg, -0.125, 1e-15)
end
-- a stride given as in summary.json (times and side only) gives the same
local m2 = gait.metrics(s, { t_start_s = st.t_start_s, t_end_s = st.t_end_s, side = "r" })
T.check("metrics from {t_start_s, t_end_s, side} equal", m2.ankle_e_pos_J == m.ankle_e_pos_J
  and m2.duty_factor == m.duty_factor and m2.v_hat_mps == m.v_hat_mps)

-- cycle
local cyc = gait.cycle(s, st, { "ramp", "hat_x_m" }, 101)
T.check("cycle: 101 points, columns in order", #cyc.gait_cycle_pct == 101 and #cyc.ramp == 101
  and table.concat(cyc.columns, ",") == "gait_cycle_pct,ramp,hat_x_m")
T.near("cycle: 0 %", cyc.gait_cycle_pct[1], 0, 0)
T.near("cycle: 100 %", cyc.gait_cycle_pct[101], 100, 1e-12)
local maxerr = 0
for k = 1, 101 do
  local t = 3.1 + 1.2 * (k - 1) / 100
  maxerr = math.max(maxerr, math.abs(cyc.ramp[k] - (3 * t + 1)))
end
T.near("cycle: linear ramp resampled exactly", maxerr, 0, 1e-12)
local cd = gait.cycle(s, st)
T.check("cycle: default columns present on this series", cd.ankle_power_r_W ~= nil and cd.F_SOL_r_N ~= nil
  and cd.lmtu_SOL_r_m ~= nil and cd.hip_angle_r_deg == nil)
local cyc5 = gait.cycle(s, st, { "ramp" }, 5)
T.near("cycle n=5: 25 % point", cyc5.ramp[2], 3 * (3.1 + 0.3) + 1, 1e-12)
do
  local dir = (nms.out_dir or "out/tests/test_gait")
  nms.mkdir(dir)
  local path = dir .. "/cycle.csv"
  gait.write_cycle_csv(path, cyc)
  local f = io.open(path)
  local header = f:read("l")
  local nrows = 0
  local first
  for line in f:lines() do nrows = nrows + 1; first = first or line end
  f:close()
  T.check("cycle csv: header", header == "gait_cycle_pct,ramp,hat_x_m", header)
  T.check("cycle csv: 101 rows", nrows == 101, tostring(nrows))
  T.check("cycle csv: first row", first == "0,10.3,4.175", first)
  T.check("cycle csv: no .tmp left", io.open(path .. ".tmp") == nil)
end

-- spring fit: the ascending segment is exactly F = 53 N/mm (l - 0.2905 m)
local f = gait.spring_fit(s, st, "SOL")
T.rel("spring fit: k_raw 53 N/mm", f.k_raw_N_per_m, 53e3, 1e-9)
T.near("spring fit: l0_raw 0.2905 m", f.l0_raw_m, 0.2905, 1e-12)
T.near("spring fit: k rounded UP to 60 N/mm", f.k_N_per_m, 60e3, 0)
T.near("spring fit: k in N/mm", f.k_N_per_mm, 60, 0)
T.near("spring fit: l at F min 0.292 m", f.l_at_f_min_m, 0.292, 1e-12)
T.near("spring fit: l at F max 0.302 m (swing 5000 N ignored)", f.l_at_f_max_m, 0.302, 1e-12)
T.near("spring fit: l0 at rounded k through the max point", f.l0_kround_m, 0.302 - 53e3 * (0.302 - 0.2905) / 60e3, 1e-12)
do -- rounding: exactly 60 N/mm stays 60, 60.5 goes to 70, 10 N/mm steps configurable
  local function fit(k, rt)
    local t = { t_s = { 0, 1, 2, 3 }, contact_r = { 0, 1, 1, 0 }, F_X_r_N = { 0, 0, k * 0.01, 0 },
      lmtu_X_r_m = { 0, 0.3, 0.31, 0 } }
    return gait.spring_fit(t, { t_start_s = 1, t_end_s = 3, side = "r" }, "X", { round_to = rt }).k_N_per_m
  end
  T.near("rounding: 60 N/mm stays 60", fit(60e3), 60e3, 0)
  T.near("rounding: 60.5 N/mm -> 70", fit(60.5e3), 70e3, 0)
  T.near("rounding: 191 N/mm -> 200", fit(191e3), 200e3, 0)
  T.near("rounding to 5 N/mm: 53 -> 55", fit(53e3, 5e3), 55e3, 0)
end

-- double hump
do
  local one, two, ripple = {}, {}, {}
  for i = 1, 101 do
    local x = (i - 1) / 100
    one[i] = 200 * math.exp(-((x - 0.55) / 0.05) ^ 2) - 50 * math.exp(-((x - 0.35) / 0.08) ^ 2)
    two[i] = 200 * math.exp(-((x - 0.5) / 0.03) ^ 2) + 160 * math.exp(-((x - 0.6) / 0.03) ^ 2)
    ripple[i] = one[i] + 1.5 * math.sin(2 * pi * x * 40)
  end
  local b1 = gait.double_hump(one)
  local b2, d2 = gait.double_hump(two)
  local b3 = gait.double_hump(ripple)
  T.check("double hump: one hump -> false", b1 == false)
  T.check("double hump: two humps -> true", b2 == true)
  T.check("double hump: peaks at 50 % and 60 % (samples 51, 61)", d2.peaks[1].i == 51 and d2.peaks[2].i == 61,
    d2.peaks[1].i .. " " .. tostring(d2.peaks[2] and d2.peaks[2].i))
  T.check("double hump: dip between them", d2.dip_i > 51 and d2.dip_i < 61 and d2.depth_frac > 0.5)
  T.check("double hump: 1.5 W ripple on one hump -> false", b3 == false)
  T.check("double hump: a shallow dip below dip_frac -> false", not gait.double_hump(two, { dip_frac = 0.9 }))
end

-- paper table, compare, markdown
local pr = gait.paper["NMS-ref"]
T.check("paper NMS-ref values", pr.v_hat_mps == 1.3 and pr.stride_time_s == 1.2 and pr.duty_factor == 0.6
  and pr.metabolic_w_per_kg == 5.9 and pr.ankle_e_pos_J == 15.9 and pr.ankle_e_neg_J == -10.8
  and pr.ankle_e_tot_J == 5.2 and pr.ankle_p_max_W == 157.5 and pr.ankle_p_min_W == -57.3
  and pr.ankle_ppa == 2.8 and pr.apo_onset_pct == 37)
local p3 = gait.paper["NMS-3"]
T.check("paper NMS-3 values", p3.v_hat_mps == 1.2 and p3.stride_time_s == 1.1 and p3.metabolic_w_per_kg == 4.7
  and p3.ankle_p_max_W == 304.7 and p3.ankle_p_min_W == -93.0 and p3.ankle_ppa == 3.2)
T.check("paper NMS-1 APO 40 %, human 45 %", gait.paper["NMS-1"].apo_onset_pct == 40 and gait.paper.human.apo_onset_pct == 45)
for _, c in ipairs(gait.CONFIGS) do -- the table's own consistency (rounded to 0.1)
  local p = gait.paper[c]
  T.near("paper " .. c .. ": dE+ + dE- = dE_tot", p.ankle_e_pos_J + p.ankle_e_neg_J, p.ankle_e_tot_J, 0.11)
  T.near("paper " .. c .. ": |Pmax/Pmin| = PPA", math.abs(p.ankle_p_max_W / p.ankle_p_min_W), p.ankle_ppa, 0.1)
end
local rows = gait.compare(gait.table_row(m), pr)
T.check("compare: one row per measure", #rows == #gait.ROWS and rows[1].key == "v_hat_mps")
T.near("compare: v rel err (1.25 - 1.3)/1.3", rows[1].rel_err, (1.25 - 1.3) / 1.3, 1e-9)
T.check("compare: toe-off has no paper value", rows[12].paper == nil and rows[12].rel_err == nil)
local md = gait.markdown_table(rows)
T.check("markdown: v row", md:find("| v_HAT | m/s | 1.25 | 1.30 | -3.8 % |", 1, true) ~= nil, md)
T.check("markdown: header and 12 rows", select(2, md:gsub("\n", "")) == 14)

-- which reading of the paper's ankle columns fits: stance values equal to
-- the paper's and stride values 10 % larger give 0 % and 10 %: "stance"
do
  local by = {}
  for _, c in ipairs(gait.CONFIGS) do
    local p, m = gait.paper[c], {}
    for i, k in ipairs(gait.ANKLE_PAPER_KEYS) do
      m[gait.ANKLE_WAYS.stance[i]] = p[k]
      m[gait.ANKLE_WAYS.stride[i]] = 1.1 * p[k]
    end
    by[c] = m
  end
  local w = gait.ankle_way(by)
  T.near("ankle_way: stance 0 %", w.stance, 0, 1e-12)
  T.near("ankle_way: stride 10 %", w.stride, 0.1, 1e-12)
  T.check("ankle_way: 4 configurations x 5 columns, best = stance", w.n == 20 and w.best == "stance", w.n)
end
T.finish()
