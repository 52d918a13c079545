-- slow: a 10 s walk of the default gains (~1 s of CPU); skipped with NMS_QUICK=1.
-- nms.gait on a real recording: the sixth-step metrics are finite and
-- physically plausible, the two metabolic paths agree, the cycle and the
-- GAS/SOL spring fits are sane.
local T = require("nms.test")
local gait = nms.gait
T.check("nms.gait is loaded by the library", type(gait) == "table" and gait.metrics ~= nil)
gait = gait or require("nms.analysis.gait")

local sim = nms.load("human")
nms.muscles.attach(sim, { gains = nms.walker.DEFAULT_GAINS })
sim:record({ every = 8 })
sim:run(10)
local s = sim:series()

local function finite(x) return type(x) == "number" and x == x and x > -math.huge and x < math.huge end
local function within(name, x, lo, hi)
  T.check(name, finite(x) and x >= lo and x <= hi, ("%s not in %g..%g"):format(tostring(x), lo, hi))
end

local ev = gait.events(s)
T.check("at least 12 steps in 10 s", #ev.steps >= 12, tostring(#ev.steps))
local m, st = gait.analyse(s, { step = 6 })
T.check("stride: step 6", st.step == 6 and st.t_end_s > st.t_start_s)
for _, r in ipairs(gait.ROWS) do T.check("finite " .. r.key, finite(m[r.key]), tostring(m[r.key])) end
within("v_hat 0.8..2 m/s", m.v_hat_mps, 0.8, 2)
within("stride 0.8..1.6 s", m.stride_time_s, 0.8, 1.6)
within("duty factor 0.5..0.75", m.duty_factor, 0.5, 0.75)
within("metabolic 2..12 W/kg", m.metabolic_w_per_kg, 2, 12)
T.check("Pmax > 0 > Pmin", m.ankle_p_max_W > 0 and m.ankle_p_min_W < 0)
T.check("e_pos > 0 > e_neg, e_tot = sum", m.ankle_e_pos_J > 0 and m.ankle_e_neg_J < 0
  and math.abs(m.ankle_e_tot_J - m.ankle_e_pos_J - m.ankle_e_neg_J) < 1e-9)
within("APO onset in stance (10..toe-off %)", m.apo_onset_pct, 10, m.toe_off_pct)
within("ankle peak after APO onset, before 75 %", m.ankle_peak_pct, m.apo_onset_pct, 75)

-- metab_J difference and trapezoid of metab_W agree
local s2 = {}
for _, k in ipairs(nms.sorted_keys(s)) do s2[k] = s[k] end
s2.metab_J = nil
local m2 = gait.metrics(s2, st)
T.rel("metabolic: metab_J and metab_W trapezoid agree within 1 %", m2.metabolic_w_per_kg, m.metabolic_w_per_kg, 0.01)

-- the ankle power integral is the recorded column over exactly the stride
local p, t = s["ankle_power_" .. st.side .. "_W"], s.t_s
local tr = 0
for i = st.i0 + 1, st.i1 do tr = tr + 0.5 * (p[i] + p[i - 1]) * (t[i] - t[i - 1]) end
T.near("e_tot = plain trapezoid of the column", m.ankle_e_tot_J, tr, 1e-9)

local cyc = gait.cycle(s, st)
T.check("cycle: 101 points with angles, power and muscle forces", #cyc.gait_cycle_pct == 101
  and cyc["ankle_angle_" .. st.side .. "_deg"] and cyc["ankle_power_" .. st.side .. "_W"]
  and cyc["F_SOL_" .. st.side .. "_N"] and cyc["lmtu_GAS_" .. st.side .. "_m"])

for _, mus in ipairs({ "GAS", "SOL" }) do
  local f = gait.spring_fit(s, st, mus)
  within(mus .. " spring k 10..2000 N/mm", f.k_raw_N_per_mm, 10, 2000)
  T.check(mus .. " spring k rounded up to 10 N/mm", f.k_N_per_m >= f.k_raw_N_per_m and f.k_N_per_m % 10e3 == 0
    and f.k_N_per_m - f.k_raw_N_per_m < 10e3)
  within(mus .. " spring l0 0.2..0.6 m", f.l0_raw_m, 0.2, 0.6)
end
T.finish()
