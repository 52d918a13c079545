-- nms.cost: the seed paper's cost J (section Optimization, equation J and the
-- table "Cost function weights") evaluated on a RECORDED run:
--
--   J = 1/x_end * integral_{t_step3}^{t_end} ( w1 E_Met + w2 ACT^2 + w3 GRF_jerk
--         + w4 a_HAT + w5 |T_K| + w6 |T_A| ) dt  +  w7 (t_max - t_end)^2
--
--   local cost = require("nms.optimisation.cost")
--   local r = cost.evaluate(rec, opts)   -- rec: table of equal-length arrays
--   r.J, r.terms[k] = {name, weight, raw, contribution, percent}
--   print(cost.format(r))                -- like the seed's J_cont and % columns
--
-- rec columns: t_s, metab_W, act_<MUS>_<side> (MUS in SOL TA GAS VAS HAM GLU
-- HFL, side l r), grf_x_l_N grf_y_l_N grf_x_r_N grf_y_r_N, hat_vx_mps
-- hat_vy_mps, hat_x_m, knee_limit_torque_{l,r}_Nm, ankle_limit_torque_{l,r}_Nm.
-- Only the columns the chosen terms read must be present.
--
-- opts (all optional):
--   t_start   integrate from here (s). Default: the third touchdown found in
--             grf_y_* (cost.step_times), or 0 when there are fewer than three
--             steps ("If the NMS stopped before finishing three steps the
--             entire simulation time was evaluated").
--   t_end     end of the run or fall time (s); default the last sample.
--   t_max     planned simulation time (s), default 10.
--   x_end     distance walked (m); default hat_x at t_end - hat_x at the first
--             sample. Clamped below by x_min (default 0.1 m) so a run that
--             falls on the spot gives a large but finite J.
--   mass      body mass (kg), default 80. g = 9.81 m/s^2.
--   metab_norm "cot" (default) | "W_per_kg" | "W"      (see E_Met below)
--   grf_norm   "bw" (default) | "N"                    (see GRF_jerk below)
--   contact_threshold_N  vertical GRF above which a foot is on the ground
--             (for step detection), default 20 N.
--   terms     a term list replacing cost.seed_terms() (add your own).
--
-- Integration: right Riemann sum over the samples t_start < t_i <= t_end,
-- value(i) * (t_i - t_{i-1}). Rates (jerk, acceleration) are backward
-- differences (v_i - v_{i-1}) / (t_i - t_{i-1}), so the right sum of |rate|
-- is exactly the total variation of the signal over the window.
--
-- A term is {name = , weight = , fn = , integrate = true|false}:
--   integrate ~= false: fn(rec, i, ctx) -> value at sample i (i >= 2; may read
--     i - 1); raw = (1/x_end) * right Riemann integral.
--   integrate == false: fn(rec, ctx) -> raw directly (the fall penalty).
--   ctx = {mass, g, bw = mass g, t_start, t_end, t_max, x_end, metab_norm,
--          grf_norm, opts}.
--
-- Units and the reasoning behind the defaults (the seed gives the weights and,
-- for NMS-ref, the contributions J_cont; it does not state units):
--   E_Met: the table calls the term E_CoT with w1 = 500 and J_cont = 239, so
--     raw = 0.48. Integrated metabolic power over distance is energy per metre,
--     about 250 J/m for an 80 kg walker; per kg that is ~3 J/(kg m) (J_cont
--     ~1500), raw in W ~250 (J_cont ~1e5). Divided by body weight m g it is
--     the dimensionless cost of transport, 0.3-0.5 for walking models with
--     Umberger's energetics, which gives J_cont ~150-250: matches. So the
--     default is metab_norm = "cot": value = P / (m g), raw = E / (m g x_end).
--   ACT^2: sum of activation^2 over the 14 muscles; raw in s/m. With mean
--     a^2 ~0.05 per muscle at 1.3 m/s, raw ~0.5 (seed: 2.9 / 10 = 0.29).
--   GRF_jerk: sum over legs of |dGRF_x/dt| + |dGRF_y/dt|. Default normalised
--     by body weight ("bw"): raw = total GRF variation in body weights per
--     metre, ~5 for smooth walking GRFs (seed: 40 / 2 = 20, plausible for the
--     spiky contact forces of a simulation); in N it would be ~4000.
--   a_HAT: |dv_x/dt| + |dv_y/dt| of the HAT in m/s^2; raw = total variation of
--     the HAT velocity per metre, ~1 (m/s)/m. The seed's 45 / 2e4 = 0.002 does
--     not fit this or any normalisation we found; kept in SI, flagged.
--   T_K, T_A: sum over legs of |soft joint-limit torque| (N m); raw in N m s/m.
--   fall penalty: (t_max - t_end)^2 in s^2, NOT divided by x_end (it is
--     outside the 1/x_end factor in the equation); 0 when the run lasts.
local O = require("nms.options")

local M = {}

M.MUSCLES = nms.mtu.MUSCLES
M.SIDES = nms.mtu.SIDES
M.G = 9.81

local function col(rec, name)
  local c = rec[name]
  if type(c) ~= "table" then error("cost: the recording lacks column '" .. name .. "'", 0) end
  return c
end

-- ---- term functions ---------------------------------------------------------

local function metab(rec, i, ctx)
  local p = col(rec, "metab_W")[i]
  if ctx.metab_norm == "cot" then return p / ctx.bw end
  if ctx.metab_norm == "W_per_kg" then return p / ctx.mass end
  return p
end

local ACT_COLS = {}
for _, m in ipairs(M.MUSCLES) do
  for _, s in ipairs(M.SIDES) do ACT_COLS[#ACT_COLS + 1] = "act_" .. m .. "_" .. s end
end

local function act2(rec, i)
  local s = 0.0
  for _, c in ipairs(ACT_COLS) do
    local a = col(rec, c)[i]
    s = s + a * a
  end
  return s
end

local GRF_COLS = { "grf_x_l_N", "grf_y_l_N", "grf_x_r_N", "grf_y_r_N" }

local function grf_jerk(rec, i, ctx)
  local t = rec.t_s
  local dt = t[i] - t[i - 1]
  local s = 0.0
  for _, c in ipairs(GRF_COLS) do
    local g = col(rec, c)
    s = s + math.abs(g[i] - g[i - 1])
  end
  s = s / dt
  if ctx.grf_norm == "bw" then s = s / ctx.bw end
  return s
end

local function hat_acc(rec, i)
  local t = rec.t_s
  local dt = t[i] - t[i - 1]
  local vx, vy = col(rec, "hat_vx_mps"), col(rec, "hat_vy_mps")
  return (math.abs(vx[i] - vx[i - 1]) + math.abs(vy[i] - vy[i - 1])) / dt
end

local function limit_torque(joint)
  local cl, cr = joint .. "_limit_torque_l_Nm", joint .. "_limit_torque_r_Nm"
  return function(rec, i)
    return math.abs(col(rec, cl)[i]) + math.abs(col(rec, cr)[i])
  end
end

local function fall_penalty(_, ctx)
  local d = ctx.t_max - ctx.t_end
  if d < 0 then d = 0.0 end
  return d * d
end

-- the seed's terms and weights w1..w7 (table "Cost function weights")
function M.seed_terms()
  return {
    { name = "E_CoT", weight = 5e2, fn = metab },
    { name = "ACT2", weight = 10, fn = act2 },
    { name = "GRF_jerk", weight = 2, fn = grf_jerk },
    { name = "HAT_acc", weight = 2e4, fn = hat_acc },
    { name = "T_K", weight = 10, fn = limit_torque("knee") },
    { name = "T_A", weight = 1e4, fn = limit_torque("ankle") },
    { name = "fall_penalty", weight = 1e5, fn = fall_penalty, integrate = false },
  }
end

-- ---- steps -------------------------------------------------------------------

-- touchdown times (s), both legs merged in time order: the first sample of
-- each ground contact that begins after the start (feet already on the ground
-- at t = 0 do not count as steps)
function M.step_times(rec, threshold_N)
  threshold_N = threshold_N or 20
  local t = rec.t_s
  local out = {}
  for _, s in ipairs(M.SIDES) do
    local fy = rec["grf_y_" .. s .. "_N"]
    if fy then
      for i = 2, #t do
        if fy[i - 1] <= threshold_N and fy[i] > threshold_N then out[#out + 1] = t[i] end
      end
    end
  end
  table.sort(out)
  return out
end

-- ---- evaluation -----------------------------------------------------------------

local FN = "nms.cost.evaluate"
function M.evaluate(rec, opts)
  opts = O.table(FN, opts)
  local t = col(rec, "t_s")
  local n = #t
  assert(n >= 2, "cost: the recording needs at least two samples")
  local mass = opts.mass or 80
  local metab_norm = O.choice(FN, opts, "metab_norm", { "cot", "W_per_kg", "W" }) or "cot"
  local grf_norm = O.choice(FN, opts, "grf_norm", { "bw", "N" }) or "bw"
  local t_end = opts.t_end or t[n]
  local t_start = opts.t_start
  if t_start == nil then
    local steps = M.step_times(rec, opts.contact_threshold_N)
    t_start = steps[3] or t[1]
  end
  -- last sample inside the run
  local i1 = n
  while i1 > 1 and t[i1] > t_end + 1e-12 do i1 = i1 - 1 end
  local x_end = opts.x_end
  if x_end == nil then
    local hx = col(rec, "hat_x_m")
    x_end = hx[i1] - hx[1]
  end
  local x_min = opts.x_min or 0.1
  if not (x_end >= x_min) then x_end = x_min end
  local ctx = {
    mass = mass, g = M.G, bw = mass * M.G, t_start = t_start, t_end = t_end,
    t_max = opts.t_max or 10, x_end = x_end, metab_norm = metab_norm, grf_norm = grf_norm, opts = opts,
  }
  local terms = opts.terms or M.seed_terms()
  local out, J = {}, 0.0
  for k, term in ipairs(terms) do
    if not (type(term) == "table" and type(term.name) == "string" and type(term.weight) == "number"
      and type(term.fn) == "function") then
      O.fail(FN, ("terms[%d]"):format(k), "must be {name = string, weight = number, fn = function}", term)
    end
    local raw
    if term.integrate == false then
      raw = term.fn(rec, ctx)
    else
      local s = 0.0
      for i = 2, i1 do
        if t[i] > t_start + 1e-12 then s = s + term.fn(rec, i, ctx) * (t[i] - t[i - 1]) end
      end
      raw = s / x_end
    end
    local c = term.weight * raw
    out[k] = { name = term.name, weight = term.weight, raw = raw, contribution = c }
    J = J + c
  end
  for _, r in ipairs(out) do r.percent = (J ~= 0) and 100 * r.contribution / J or 0 end
  return { J = J, terms = out, t_start = t_start, t_end = t_end, x_end = x_end }
end

-- a text table like the seed's (name, weight, raw, J_cont, %)
function M.format(r)
  local lines = { string.format("%-14s %10s %12s %12s %7s", "term", "weight", "raw", "J_cont", "%") }
  for _, x in ipairs(r.terms) do
    lines[#lines + 1] = string.format("%-14s %10.3g %12.5g %12.5g %7.1f", x.name, x.weight, x.raw, x.contribution,
      x.percent)
  end
  lines[#lines + 1] = string.format("%-14s %10s %12s %12.5g %7.1f", "J", "", "", r.J, 100)
  return table.concat(lines, "\n")
end

return M
