-- nms.model.biped_robot (require "nms.model.biped_robot"): helpers of the bipedal robot (scenes/robot.lua).
--
--   R.fourier(y, K) -> a0, a, b        least-squares (= DFT) fit of K harmonics to
--                                       y[1..N] sampled at theta_i = 2 pi (i-1)/N
--   R.eval_fourier(a0, a, b, theta)    a0 + sum_k a_k cos k theta + b_k sin k theta
--   R.phase_average(s, side, cols, opts) -> {theta, <col> = {...}, strides, stride_s}
--                                       mean over complete strides (heel strike
--                                       to heel strike of `side`) resampled at N
--                                       points, opts = {n = 200, t_min = 0}
--   R.ankle_power(phi_dot, alpha_A, alpha_K, p)  the seed's robot formula (W)
--   R.engagement(scene)                 {k_sol, k_gas, r_sol, r_gas, phiA0, phiK0}
--                                       from the scene's cables (SI units)
--   R.stride_metrics(s, opts)           mean metrics over the complete strides
--   R.drift(s, window)                  max |mean x(window k+1) - mean x(window k)|
--   R.source_run(fit) -> sim            the human NMS run the CPG patterns come from,
--                                       fit = {source = "nms3"|"nms_ref", gains =, duration_s =, scene_overrides =}
--                                       (scenes/robot.lua's robot.cpg_fit), run and recorded
--   R.toe_off_pct(s, side, hs)          mean toe-off (% of the stride) over the strides hs
--   R.speed_match(sim, opts)            the treadmill's speed-matching rule (the boom's pitch set point)
--   R.start_hold(sim, opts)             the operator's hand at the start: a faded-out horizontal hold
local R = {}

local pi = math.pi

function R.fourier(y, K)
  local N = #y
  local a0 = 0
  for i = 1, N do a0 = a0 + y[i] end
  a0 = a0 / N
  local a, b = {}, {}
  for k = 1, K do
    local sa, sb = 0, 0
    for i = 1, N do
      local th = 2 * pi * (i - 1) / N
      sa = sa + y[i] * math.cos(k * th)
      sb = sb + y[i] * math.sin(k * th)
    end
    a[k], b[k] = 2 * sa / N, 2 * sb / N
  end
  return a0, a, b
end

function R.eval_fourier(a0, a, b, th)
  local v = a0
  for k = 1, #a do v = v + a[k] * math.cos(k * th) + b[k] * math.sin(k * th) end
  return v
end

local function interp(t, y, tq, j)
  while j < #t - 1 and t[j + 1] < tq do j = j + 1 end
  local w = (tq - t[j]) / (t[j + 1] - t[j])
  if w < 0 then w = 0 elseif w > 1 then w = 1 end
  return y[j] + w * (y[j + 1] - y[j]), j
end

-- heel strikes (contact 0 -> 1) of a side at or after t_min, debounced: the
-- foot must have been off the ground for at least min_swing_s (default
-- 0.15 s) before, so a bounce or a scuff inside a stance or swing is no step
function R.heel_strikes(s, side, t_min, min_swing_s)
  local t, c = s.t_s, s["contact_" .. side]
  local gap = min_swing_s or 0.15
  local hs = {}
  local off_since = nil
  for i = 2, #t do
    if c[i] < 0.5 and c[i - 1] >= 0.5 then off_since = t[i] end
    if c[i] >= 0.5 and c[i - 1] < 0.5 and off_since and t[i] - off_since >= gap then
      if t[i] >= (t_min or 0) then hs[#hs + 1] = t[i] end
      off_since = nil
    end
  end
  return hs
end

function R.phase_average(s, side, cols, opts)
  opts = opts or {}
  local n = opts.n or 200
  local hs = R.heel_strikes(s, side, opts.t_min)
  if #hs < 2 then error("robot.phase_average: fewer than two heel strikes of side " .. side, 2) end
  local out = { theta = {}, strides = #hs - 1, stride_s = (hs[#hs] - hs[1]) / (#hs - 1) }
  for i = 1, n do out.theta[i] = 2 * pi * (i - 1) / n end
  for _, c in ipairs(cols) do
    local acc = {}
    for i = 1, n do acc[i] = 0 end
    local j = 1
    for k = 1, #hs - 1 do
      local T = hs[k + 1] - hs[k]
      for i = 1, n do
        local v
        v, j = interp(s.t_s, s[c], hs[k] + T * (i - 1) / n, j)
        acc[i] = acc[i] + v
      end
    end
    for i = 1, n do acc[i] = acc[i] / (#hs - 1) end
    out[c] = acc
  end
  return out
end

-- The seed's equation (ankle_power_robot): alpha_A, alpha_K in rad from the
-- engagement configuration, positive in the direction that stretches the
-- cables (ankle: dorsiflexion from 112 deg, knee: extension past its
-- reference); phi_dot the ankle angular velocity (rad/s) with the sign of
-- alpha_A, so P > 0 while the springs unload (plantar flexion, alpha falling).
-- The seed writes P = phi_dot * (...) with its own sign convention; here the
-- convention is fixed by the requirement that P equals the power the springs
-- deliver to the ankle: tau_spring * d(phi)/dt with phi the Geyer angle.
--   p = {k_sol =, k_gas =, r_sol =, r_gas =}
function R.ankle_power(phi_dot, alpha_A, alpha_K, p)
  local M
  if alpha_A >= alpha_K then
    M = p.k_sol * p.r_sol ^ 2 * math.max(alpha_A, 0) + p.k_gas * p.r_gas ^ 2 * (alpha_A - alpha_K)
  else
    M = p.k_sol * p.r_sol ^ 2 * math.max(alpha_A, 0)
  end
  return phi_dot * M
end

-- cable constants of a scene (SI): the first SOL and GAS cables
function R.engagement(scene)
  local out = {}
  for _, c in ipairs(scene.actuation.cables) do
    if c.name == "SOL" and not out.k_sol then
      out.k_sol, out.r_sol = c.k, math.abs(c.joints[1].r)
      out.phiA0 = c.joints[1].theta0_deg * pi / 180
    elseif c.name == "GAS" and not out.k_gas then
      out.k_gas = c.k
      for _, j in ipairs(c.joints) do
        if j.joint == "ankle" then out.r_gas = math.abs(j.r) end
        if j.joint == "knee" then
          out.r_gas_knee = math.abs(j.r)
          out.phiK0 = j.theta0_deg * pi / 180
        end
      end
    end
  end
  return out
end

-- max over consecutive windows of |mean x(next) - mean x(this)| and the
-- overall slope (m per window) from a least-squares line through x(t) after
-- t_min (nil when fewer than two samples lie there)
function R.drift(t, x, window, t_min)
  local means, sums, cnt = {}, {}, {}
  for i = 1, #t do
    if t[i] >= (t_min or 0) then
      local w = math.floor((t[i] - (t_min or 0)) / window) + 1
      sums[w] = (sums[w] or 0) + x[i]
      cnt[w] = (cnt[w] or 0) + 1
    end
  end
  local worst = 0
  -- complete windows only (the last may be partial)
  local nw = 0
  for w = 1, #cnt do
    if cnt[w] and cnt[w] * (t[2] - t[1]) >= 0.99 * window then nw = w; means[w] = sums[w] / cnt[w] end
  end
  for w = 2, nw do worst = math.max(worst, math.abs(means[w] - means[w - 1])) end
  -- slope
  local n, st, sx, stt, stx = 0, 0, 0, 0, 0
  for i = 1, #t do
    if t[i] >= (t_min or 0) then
      n = n + 1
      st, sx, stt, stx = st + t[i], sx + x[i], stt + t[i] * t[i], stx + t[i] * x[i]
    end
  end
  -- no line through fewer than two samples (a run that ends before t_min):
  -- nil, not NaN
  local den = n * stt - st * st
  if n < 2 or not (den > 0) then return worst, nil, means, nw end
  local slope = (n * stx - st * sx) / den
  return worst, slope * window, means, nw
end



-- R.speed_match(sim, opts): the speed-matching rule of the treadmill runs.
-- The robot's walking speed over the belt falls monotonically as the boom
-- tilts its trunk forward (about -0.03 m/s per degree near upright, measured
-- with constant tilts: scripts/robot.lua -D tilt_deg=x). Every `every` steps
-- the rule low-passes the trunk's x (time constant tau_s, to remove the
-- within-stride sway), and sets the boom's pitch set point to
--   tilt = clamp(k_x (x_f - x_ref) + k_v v_f, lo, hi)   (deg, + = forward)
-- slewed at most rate_dps; x_ref = the trunk's x at t_on (before t_on the
-- tilt is 0). It acts through the boom joint's external torque: the boom
-- servo's stiffness P (N m/rad) times the set-point shift. Returns a state
-- table (tilt_deg, x_f, v_f) updated as the sim runs.
function R.speed_match(sim, opts)
  opts = opts or {}
  local P = opts.boom_P or 50
  local kx, kv = opts.k_x or 5, opts.k_v or 10        -- deg/m, deg/(m/s)
  local lo, hi = opts.lo or -1.5, opts.hi or 4         -- deg
  local tau, rate = opts.tau_s or 1.0, opts.rate_dps or 2
  local t_on = opts.t_on or 2
  local every = opts.every or 10
  local joint, trunk = opts.joint or "boom", opts.trunk or "hat"
  local st = { tilt_deg = opts.bias_deg or 0, x_f = nil, v_f = 0, x_ref = opts.x_ref }
  local dt = sim:dt() * every
  sim:set_torque(joint, -P * st.tilt_deg * pi / 180)
  sim:on_step(function(s)
    local x = s:segment(trunk).x
    if not st.x_f then st.x_f = x end
    local a = dt / (tau + dt)
    local xf = st.x_f + a * (x - st.x_f)
    st.v_f = st.v_f + a * ((xf - st.x_f) / dt - st.v_f)
    st.x_f = xf
    local t = s:time()
    if t < t_on then return end
    if not st.x_ref then st.x_ref = st.x_f end
    local want = (opts.bias_deg or 0) + kx * (st.x_f - st.x_ref) + kv * st.v_f
    want = math.max(lo, math.min(hi, want))
    local d = math.max(-rate * dt, math.min(rate * dt, want - st.tilt_deg))
    st.tilt_deg = st.tilt_deg + d
    s:set_torque(joint, -P * st.tilt_deg * pi / 180)
  end, every)
  return st
end
-- R.start_hold(sim, opts): the operator's hand that holds the robot on the
-- running belt at the start and lets it go. A horizontal spring-damper on
-- the trunk's centre of mass towards its starting x, F = -(k (x - x0) + c vx),
-- at full strength until t_s, then faded out linearly over ramp_s; it is
-- renewed every `every` steps as a push of that length (sim:push). Without it
-- the belt drags the standing robot back at up to 1 m/s in its first second,
-- and whether it finds its gait after that depends on the smallest change of
-- the scene. opts = {t_s = 3, ramp_s = 1, k = 200 N/m, c = 20 N s/m, every = 10,
-- segment = "hat"}; t_s = 0 is no hold.
function R.start_hold(sim, opts)
  opts = opts or {}
  local t1, ramp = opts.t_s or 3, opts.ramp_s or 1
  if t1 <= 0 then return nil end
  local k, c = opts.k or 200, opts.c or 20
  local every = opts.every or 10
  local seg = opts.segment or "hat"
  local x0 = sim:segment(seg).x
  local st = { id = nil }
  local dur = every * sim:dt()
  sim:on_step(function(s)
    local t = s:time()
    if st.id then s:clear_push(st.id); st.id = nil end
    local w = t < t1 and 1 or math.max(0, 1 - (t - t1) / ramp)
    if w <= 0 then return end
    local sg = s:segment(seg)
    st.id = s:push({ segment = seg, force = { -w * (k * (sg.x - x0) + c * sg.vx), 0 }, duration = dur })
  end, every)
  return st
end

-- The human model's run behind the robot's CPG patterns (scripts/fit_robot_cpg.lua
-- fits it; scripts/robot.lua plots the robot against it). NMS-3: both
-- springs (the paper's, nms.muscles.spring defaults) replace GAS and SOL
-- after the third step, as scripts/nms3.lua does.
function R.source_run(fit)
  local source = fit.source or "nms3"
  local config = ({ nms3 = "NMS-3", nms_ref = "NMS-ref" })[source]
  if not config then error("robot.source_run: source " .. tostring(source) .. ": must be nms_ref or nms3", 2) end
  local muscles = nms.walker.config_muscles(config)
  -- the engine settings the patterns were fitted with (scenes/robot.lua CPG_FIT)
  local sim = nms.walker.build({ gains = fit.gains, muscles = muscles, scene_overrides = fit.scene_overrides })
  nms.walker.record(sim)
  sim:run(fit.duration_s)
  local status = sim:status()
  if status ~= "running" then error("robot.source_run: the " .. source .. " run fell: " .. tostring(status), 2) end
  return sim
end

-- toe-off of each stride: the last 1 -> 0 of the side's contact before the
-- next heel strike, in % of the stride; the mean over the strides hs[k]..hs[k+1]
function R.toe_off_pct(s, side, hs)
  local t, c = s.t_s, s["contact_" .. side]
  local sum, cnt, i = 0, 0, 2
  for k = 1, #hs - 1 do
    local last
    while i <= #t and t[i] <= hs[k + 1] do
      if t[i] > hs[k] and c[i] < 0.5 and c[i - 1] >= 0.5 then last = t[i] end
      i = i + 1
    end
    if last then sum, cnt = sum + 100 * (last - hs[k]) / (hs[k + 1] - hs[k]), cnt + 1 end
  end
  return cnt > 0 and sum / cnt or nil
end
return R
