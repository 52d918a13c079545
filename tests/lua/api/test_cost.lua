-- Tests of scripts/nms/optimisation/cost.lua (the seed's cost J) on small synthetic
-- recordings, against hand computation.
package.path = "scripts/?.lua;" .. package.path
local cost = require("nms.optimisation.cost")

local T = require("nms.test")
local check = T.check
local function near(name, a, b, rel)
  local ok = type(a) == "number" and math.abs(a - b) <= (rel or 1e-9) * math.max(math.abs(b), 1e-300)
  check(name, ok, string.format("got %.17g, expected %.17g (rel %g)", a or 0 / 0, b, rel or 1e-9))
end

-- a 2 s recording at 100 Hz: constant metabolic power 400 W, all activations
-- 0.1, a left vertical GRF ramp of 100 N/s, HAT vx = 1.3 + 0.5 t, knee limit
-- torques -5 and 3 N m, HAT moving 1.3 m/s (2.6 m in 2 s)
local function recording(n, dt)
  local rec = { t_s = {}, metab_W = {}, hat_x_m = {}, hat_vx_mps = {}, hat_vy_mps = {},
    grf_x_l_N = {}, grf_y_l_N = {}, grf_x_r_N = {}, grf_y_r_N = {},
    knee_limit_torque_l_Nm = {}, knee_limit_torque_r_Nm = {},
    ankle_limit_torque_l_Nm = {}, ankle_limit_torque_r_Nm = {} }
  for _, m in ipairs(cost.MUSCLES) do
    for _, s in ipairs(cost.SIDES) do rec["act_" .. m .. "_" .. s] = {} end
  end
  for i = 1, n do
    local t = (i - 1) * dt
    rec.t_s[i] = t
    rec.metab_W[i] = 400
    rec.hat_x_m[i] = 1.3 * t
    rec.hat_vx_mps[i] = 1.3 + 0.5 * t
    rec.hat_vy_mps[i] = 0
    rec.grf_x_l_N[i], rec.grf_y_l_N[i] = 0, 100 * t
    rec.grf_x_r_N[i], rec.grf_y_r_N[i] = 0, 0
    rec.knee_limit_torque_l_Nm[i], rec.knee_limit_torque_r_Nm[i] = -5, 3
    rec.ankle_limit_torque_l_Nm[i], rec.ankle_limit_torque_r_Nm[i] = 0, 0
    for _, m in ipairs(cost.MUSCLES) do
      for _, s in ipairs(cost.SIDES) do rec["act_" .. m .. "_" .. s][i] = 0.1 end
    end
  end
  return rec
end

local function term(r, name)
  for _, x in ipairs(r.terms) do
    if x.name == name then return x end
  end
end

-- weights of the seed's table
local w = {}
for _, t in ipairs(cost.seed_terms()) do w[t.name] = t.weight end
check("seed weights w1..w7", w.E_CoT == 5e2 and w.ACT2 == 10 and w.GRF_jerk == 2 and w.HAT_acc == 2e4
  and w.T_K == 10 and w.T_A == 1e4 and w.fall_penalty == 1e5)

local rec = recording(201, 0.01)
local bw = 80 * 9.81
local r = cost.evaluate(rec, {}) -- one touchdown only -> integrate from 0
near("t_start is 0 with fewer than three steps", r.t_start + 1, 1)
near("x_end from hat_x", r.x_end, 2.6)
-- E_CoT: 400 W for 2 s over 2.6 m, divided by m g: 800 / (784.8 * 2.6)
near("E_CoT raw = E / (m g x)", term(r, "E_CoT").raw, 800 / (bw * 2.6))
near("E_CoT contribution = w1 raw", term(r, "E_CoT").contribution, 500 * 800 / (bw * 2.6))
-- ACT2: 14 muscles * 0.01 * 2 s / 2.6 m
near("ACT2 raw", term(r, "ACT2").raw, 14 * 0.01 * 2 / 2.6)
-- GRF jerk: a ramp of 100 N/s has jerk 100 N/s everywhere: 100 * 2 / bw / 2.6
near("GRF jerk of a ramp = slope (in body weights)", term(r, "GRF_jerk").raw, 100 * 2 / bw / 2.6, 1e-6)
local rN = cost.evaluate(rec, { grf_norm = "N" })
near("GRF jerk of a ramp = slope (in N)", term(rN, "GRF_jerk").raw, 100 * 2 / 2.6, 1e-6)
near("HAT acceleration 0.5 m/s^2", term(r, "HAT_acc").raw, 0.5 * 2 / 2.6, 1e-6)
near("T_K = |-5| + |3| N m", term(r, "T_K").raw, 8 * 2 / 2.6)
check("T_A = 0", term(r, "T_A").raw == 0)
near("fall penalty (10 - 2)^2 unscaled", term(r, "fall_penalty").raw, 64)
local sum, psum = 0, 0
for _, x in ipairs(r.terms) do
  sum = sum + x.contribution
  psum = psum + x.percent
end
near("J is the sum of contributions", r.J, sum)
near("percent sums to 100", psum, 100)
local rw = cost.evaluate(rec, { metab_norm = "W_per_kg" })
near("metab_norm W_per_kg", term(rw, "E_CoT").raw, 800 / (80 * 2.6))
local rW = cost.evaluate(rec, { metab_norm = "W" })
near("metab_norm W", term(rW, "E_CoT").raw, 800 / 2.6)
-- t_end before the last sample and a full 10 s run
local r2 = cost.evaluate(rec, { t_end = 1.0, x_end = 1.3 })
near("t_end cuts the integral", term(r2, "E_CoT").raw, 400 / (bw * 1.3))
near("fall penalty (10 - 1)^2", term(r2, "fall_penalty").raw, 81)
local r3 = cost.evaluate(rec, { t_max = 2 })
check("no penalty when the run lasts t_max", term(r3, "fall_penalty").raw == 0)

-- right Riemann sum: value at the right end of each interval. metab = t:
-- sum_{i=2..n} t_i dt = dt^2 n(n-1)/2 (n intervals 1..N: dt^2 N(N+1)/2)
local rr = recording(11, 0.1)
for i = 1, 11 do rr.metab_W[i] = rr.t_s[i] * bw end
local r4 = cost.evaluate(rr, { x_end = 1, t_max = 1 })
near("right Riemann sum of t over [0, 1] at dt 0.1 is 0.55", term(r4, "E_CoT").raw, 0.55, 1e-12)

-- three steps: integrate from the third touchdown
local rs = recording(201, 0.01)
for i = 1, 201 do
  local t = rs.t_s[i]
  -- left down at 0.2 and 1.2 s, right down at 0.7 s, each for 0.3 s
  local function on(a) return t >= a and t < a + 0.3 end
  rs.grf_y_l_N[i] = (on(0.2) or on(1.2)) and 700 or 0
  rs.grf_y_r_N[i] = on(0.7) and 700 or 0
end
local st = cost.step_times(rs)
check("three touchdowns found", #st == 3 and math.abs(st[1] - 0.2) < 1e-9 and math.abs(st[2] - 0.7) < 1e-9
  and math.abs(st[3] - 1.2) < 1e-9, table.concat(st, ","))
local r5 = cost.evaluate(rs, {})
near("t_start = third touchdown", r5.t_start, 1.2)
near("E_CoT from the third step", term(r5, "E_CoT").raw, 400 * 0.8 / (bw * 2.6), 1e-9)

-- user terms replace the list
local r6 = cost.evaluate(rec, { terms = {
  { name = "speed", weight = 3, fn = function(rc, i) return rc.hat_vx_mps[i] end },
  { name = "const", weight = 1, fn = function() return 7 end, integrate = false },
} })
-- int_0^2 (1.3 + 0.5 t) dt (right sum, dt 0.01) = 2.6 + 0.25 * (4 + 0.02) ... exact: 2.6 + 0.5 * 0.01^2 * 200*201/2
near("user integrated term", r6.terms[1].raw, (2.6 + 0.5 * 0.0001 * 200 * 201 / 2) / 2.6, 1e-9)
check("user constant term", r6.terms[2].contribution == 7 and math.abs(r6.J - (3 * r6.terms[1].raw + 7)) < 1e-9)
local ok, err = pcall(cost.evaluate, { t_s = { 0, 1 }, hat_x_m = { 0, 1 } }, {})
check("missing column is named", not ok and tostring(err):find("metab_W", 1, true), err)
print(cost.format(r))

T.finish()
