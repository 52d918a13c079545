-- nms.walker.steady_cycle: the period of the steady gait, the legs' means and
-- asymmetry, on per-step metrics known by hand (W.measure stubbed), and on a
-- real walk at the default step (a symmetric period-1 cycle).
local T = require("nms.test")
local W = require("nms.model.walker")

-- a stub sim: W.measure returns metrics[k] and a stride of the side of step k
local function with_steps(fn_of_step, sides)
  local real = W.measure
  W.measure = function(_, o)
    local k = o.step
    local m = fn_of_step(k)
    if not m then return nil end
    return m, { side = sides(k) }
  end
  local ok, c = pcall(W.steady_cycle, {}, { from = 14, steps = 12 })
  W.measure = real
  assert(ok, c)
  return c
end
local function alt(k) return k % 2 == 0 and "l" or "r" end
local function metrics(v, pmax, pmin)
  return { v_hat_mps = v, stride_time_s = 1.2, duty_factor = 0.6, ankle_e_pos_J = 20, ankle_e_neg_J = -13,
    ankle_p_max_W = pmax, ankle_p_min_W = pmin }
end

-- legs alike: period 1, no asymmetry
local c = with_steps(function() return metrics(1.3, 160, -60) end, alt)
T.check("equal steps: period 1", c.period_steps == 1, tostring(c.period_steps))
T.near("equal steps: mean Pmax", c.mean.ankle_p_max_W, 160, 1e-12)
T.near("equal steps: asymmetry 0", c.asymmetry.ankle_p_max_W, 0, 1e-12)

-- unlike legs (left Pmax 170, right 162): period 2; asymmetry (170-162)/166
c = with_steps(function(k) return k % 2 == 0 and metrics(1.306, 170, -66) or metrics(1.306, 162, -59.5) end, alt)
T.check("unlike legs: period 2", c.period_steps == 2, tostring(c.period_steps))
T.near("unlike legs: left mean", c.legs.l.ankle_p_max_W, 170, 1e-12)
T.near("unlike legs: right mean", c.legs.r.ankle_p_max_W, 162, 1e-12)
T.near("unlike legs: mean", c.mean.ankle_p_max_W, 166, 1e-12)
T.near("unlike legs: asymmetry", c.asymmetry.ankle_p_max_W, 8 / 166, 1e-12)
T.near("unlike legs: Pmin asymmetry", c.asymmetry.ankle_p_min_W, -6.5 / 62.75, 1e-12)

-- a 3-step pattern (161.1, 161.6, 165.8): period 3; 12 steps = 4 whole periods
local p3 = { [0] = 161.1, 161.6, 165.8 }
c = with_steps(function(k) return metrics(1.296, p3[k % 3], -59) end, alt)
T.check("3-step pattern: period 3", c.period_steps == 3, tostring(c.period_steps))
T.near("3-step pattern: mean over whole periods", c.mean.ankle_p_max_W, (161.1 + 161.6 + 165.8) / 3, 1e-9)
-- 13 steps: only the first 12 (4 periods) go into the mean
local real = W.measure
W.measure = function(_, o) return metrics(1.296, p3[o.step % 3], -59), { side = alt(o.step) } end
local c13 = W.steady_cycle({}, { from = 14, steps = 13 })
W.measure = real
T.check("13 steps of period 3: 13 measured", c13.n == 13, tostring(c13.n))
T.near("13 steps of period 3: mean of 12", c13.mean.ankle_p_max_W, (161.1 + 161.6 + 165.8) / 3, 1e-9)

-- differences above tol everywhere (a drift): no period
c = with_steps(function(k) return metrics(1.3, 100 + 5 * k, -60) end, alt)
T.check("drifting steps: no period", c.period_steps == nil, tostring(c.period_steps))
-- within tol (1 % jitter, tol 2 %): period 1
c = with_steps(function(k) return metrics(1.3, 160 * (1 + 0.01 * (k % 2)), -60) end, alt)
T.check("1 % jitter: period 1 under the 2 % tolerance", c.period_steps == 1, tostring(c.period_steps))
-- a run with fewer steps than asked
c = with_steps(function(k) return k < 20 and metrics(1.3, 160, -60) or nil end, alt)
T.check("a short run: 6 steps measured", c.n == 6, tostring(c.n))

-- a real walk at the default step: NMS-ref settles into a symmetric cycle
local sim = W.build({ gains = W.DEFAULT_GAINS })
W.record(sim)
sim:run(45)
c = W.steady_cycle(sim)
T.check("NMS-ref at 0.125 ms: period 1", c.period_steps == 1, tostring(c.period_steps))
T.check("NMS-ref at 0.125 ms: 24 steps", c.n == 24, tostring(c.n))
T.check("NMS-ref at 0.125 ms: legs alike within 1 %", math.abs(c.asymmetry.ankle_p_max_W) < 0.01 and
  math.abs(c.asymmetry.v_hat_mps) < 0.01, tostring(c.asymmetry.ankle_p_max_W))
-- the cycle's one-leg mean is measure_steady's
local ms = W.measure_steady(sim, { from = 14, average = 10 })
T.rel("one leg's mean = measure_steady's (v)", c.legs[c.sides[1]].v_hat_mps, ms.v_hat_mps, 0.002)
T.finish()
