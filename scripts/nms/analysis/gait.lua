-- nms.gait: gait events, the analysed stride and the seed
-- paper's "Global gait measures and ankle power analysis" on a RECORDED run.
--
-- Pure Lua over a series table: equal-length arrays keyed by the column
-- names of timeseries.csv (t_s, hat_x_m, contact_l, ankle_power_l_W, ...),
-- as sim:series() returns them, or a synthetic table in a test.
--
--   local gait = require("nms.analysis.gait")
--   local st = gait.stride(s)                 -- the paper's "sixth step"
--   local m  = gait.metrics(s, st)            -- v_hat_mps, ..., apo_onset_pct
--   local rows = gait.compare(gait.table_row(m), gait.paper["NMS-ref"])
--   print(gait.markdown_table(rows))
--   gait.write_cycle_csv(dir .. "/cycle.csv", gait.cycle(s, st))
--   local f = gait.spring_fit(s, st, "SOL")   -- f.k_N_per_m, f.l0_m, ...
--
-- Definitions (all interpolation-free: times are sample times t_s[i]):
--
-- Touch-down (heel strike) of a side: a sample i >= 2 with contact_<side>[i-1]
--   == 0 and contact_<side>[i] == 1. Toe-off: contact 1 -> 0. A leg already in
--   contact at the first sample is NOT a touch-down (its landing time is
--   unknown) unless opts.initial = true, which counts it as one at t_s[1].
--   In the human scene both feet start in the air, so the first landing (left,
--   t = 1 ms) is a real rising edge and is step 1.
-- Step: a touch-down of either leg. Steps are numbered 1, 2, ... in time order
--   from t = 0 (the paper: "the sixth step"); two touch-downs on the same
--   sample are ordered left before right.
-- Analysed stride (M.stride): the stride of the leg that makes step number
--   `step` (default 6), from that touch-down to the next touch-down of the same
--   leg. With opts.side given: the first touch-down of that side whose step
--   number is >= `step`. With opts.t_start given (s): the first touch-down (of
--   opts.side if given) at or after that time. i0, i1 are the sample indices
--   with t_s[i0] = t_start_s and t_s[i1] = t_end_s.
-- Stance of the stride: [t_start, toe-off], toe-off = the first 1 -> 0 of that
--   leg's contact after i0 (before i1).
--
-- Metrics (M.metrics) over exactly [t_start_s, t_end_s]:
--   v_hat_mps           (hat_x[i1] - hat_x[i0]) / stride_time
--   stride_time_s       t_end - t_start
--   stance_time_s       toe_off - t_start;  duty_factor = stance / stride
--   metabolic_w_per_kg  (metab_J[i1] - metab_J[i0]) / stride_time / mass when
--                       metab_J is recorded, else the trapezoid of metab_W
--   ankle_e_pos_J, ankle_e_neg_J  integrals of the positive and negative part
--                       of ankle_power_<side>_W: trapezoid rule on the samples,
--                       each segment that changes sign split at its linear
--                       zero crossing (so e_pos + e_neg = the plain trapezoid
--                       integral = ankle_e_tot_J, exact for piecewise-linear P)
--   ankle_p_max_W, ankle_p_min_W, ankle_ppa = |Pmax / Pmin|
--   ankle_peak_pct      time of Pmax, % of the stride
--   apo_onset_pct       ankle push-off onset: the first sample of the positive
--                       run that contains Pmax (i.e. the sample after the last
--                       sample with P <= 0 before the peak), % of the stride
--   apo_onset_thresh_pct  alternative: the first sample of the run up to the
--                       peak where P > apo_threshold * Pmax (default 5 %)
--   toe_off_pct         toe-off, % of the stride
--   ankle_e_pos_stance_J, ankle_e_neg_stance_J  the same integrals over the
--                       stance only (the table caption says "for stance
--                       phase" but "over one stride"; the stride is the default)
--   ankle_e_tot_stance_J  their sum
--   ankle_p_max_stance_W, ankle_p_min_stance_W, ankle_ppa_stance  Pmax, Pmin
--                       and |Pmax / Pmin| over the stance only (a foot that
--                       swings into its stop after a spring lets go makes
--                       the stride's minimum a swing-phase impact)
--   ankle_double_hump   1 when M.double_hump finds two push-off maxima, else 0
--   ankle_hump_dip_pct  the dip between the two maxima, % of the stride (a hump only)
--   contra_strike_pct   the other leg's heel strike, % of the stride: the final
--                       double support runs from it to toe_off_pct
--   ankle_hump_early_ds 1 when the dip lies in the first half of that double
--                       support (the seed: "interrupted unloading during the
--                       first half of the final double support"), else 0
--
-- Percent of stride everywhere = 100 (t - t_start) / (t_end - t_start).
local O = require("nms.options")

local M = {}

M.MUSCLES = { "SOL", "TA", "GAS", "VAS", "HAM", "GLU", "HFL" }
M.SIDES = { "l", "r" }

local function col(s, name, who)
  local c = s[name]
  if type(c) ~= "table" then
    error(("%s: the series has no column '%s'"):format(who, name), 3)
  end
  return c
end

local function check_side(side, who)
  if side ~= "l" and side ~= "r" then
    error(("%s: side must be 'l' or 'r' (got %s)"):format(who, tostring(side)), 3)
  end
end

-- ---------------------------------------------------------------- events
-- Contact bounces are not steps: a flight shorter than opts.min_flight_s
-- (default 0.1 s) is merged into the contact around it, then a contact
-- shorter than opts.min_stance_s (default 0.1 s: a toe scuff in swing) is
-- dropped. Human swing lasts about 0.4 s and stance 0.7 s, so neither
-- threshold can remove a real step.
local function debounce(on, off, t, min_flight, min_stance)
  -- on[k] < off[k] < on[k+1] ... as sample indices (off may be one shorter)
  local pairs_ = {}
  for k = 1, #on do pairs_[#pairs_ + 1] = { on[k], off[k] } end
  local merged = {}
  for _, p in ipairs(pairs_) do
    local last = merged[#merged]
    if last and last[2] and t[p[1]] - t[last[2]] < min_flight then
      last[2] = p[2] -- the foot never really left: extend the previous contact
    else
      merged[#merged + 1] = { p[1], p[2] }
    end
  end
  local out_on, out_off = {}, {}
  for _, p in ipairs(merged) do
    if not (p[2] and t[p[2]] - t[p[1]] < min_stance) then
      out_on[#out_on + 1] = p[1]
      if p[2] then out_off[#out_off + 1] = p[2] end
    end
  end
  return out_on, out_off
end

local function side_events(s, side, opts)
  local t = col(s, "t_s", "gait.events")
  local c = col(s, "contact_" .. side, "gait.events")
  local ev = { side = side, heel_strike_s = {}, heel_strike_i = {}, toe_off_s = {}, toe_off_i = {} }
  local on, off = {}, {}
  local in_contact = false
  if opts.initial and (c[1] or 0) >= 0.5 then
    on[1], in_contact = 1, true
  end
  for i = 2, #t do
    local a, b = (c[i - 1] or 0) >= 0.5, (c[i] or 0) >= 0.5
    if b and not a then
      on[#on + 1], in_contact = i, true
    elseif a and not b and in_contact then
      off[#off + 1] = i
    end
  end
  on, off = debounce(on, off, t, opts.min_flight_s or 0.1, opts.min_stance_s or 0.1)
  for _, i in ipairs(on) do
    ev.heel_strike_s[#ev.heel_strike_s + 1] = t[i]
    ev.heel_strike_i[#ev.heel_strike_i + 1] = i
  end
  for _, i in ipairs(off) do
    ev.toe_off_s[#ev.toe_off_s + 1] = t[i]
    ev.toe_off_i[#ev.toe_off_i + 1] = i
  end
  return ev
end

-- M.events(s, side, opts) -> {side, heel_strike_s, heel_strike_i, toe_off_s,
--   toe_off_i, l = <events of l>, r = <events of r>, steps = {{n, t_s, i, side}}}
-- With side nil the per-side arrays are only under .l and .r.
function M.events(s, side, opts)
  opts = opts or {}
  if side ~= nil then check_side(side, "gait.events") end
  local ev = { l = side_events(s, "l", opts), r = side_events(s, "r", opts), steps = {} }
  for _, sd in ipairs(M.SIDES) do
    for k, i in ipairs(ev[sd].heel_strike_i) do
      ev.steps[#ev.steps + 1] = { t_s = ev[sd].heel_strike_s[k], i = i, side = sd }
    end
  end
  table.sort(ev.steps, function(a, b)
    if a.i ~= b.i then return a.i < b.i end
    return a.side < b.side
  end)
  for n, st in ipairs(ev.steps) do st.n = n end
  if side then
    for k, v in pairs(ev[side]) do ev[k] = v end
  end
  return ev
end

-- ---------------------------------------------------------------- stride
-- M.stride(s, {step = 6, side = nil, t_start = nil, initial = false})
--   -> {t_start_s, t_end_s, side, i0, i1, step, toe_off_s, toe_off_i}
function M.stride(s, opts)
  opts = O.table("nms.gait.stride", opts)
  O.choice("nms.gait.stride", opts, "side", M.SIDES)
  local step = opts.step or 6
  local ev = M.events(s, nil, opts)
  local chosen
  for _, st in ipairs(ev.steps) do
    local ok = (opts.side == nil or st.side == opts.side)
    if opts.t_start ~= nil then
      ok = ok and st.t_s >= opts.t_start
    else
      ok = ok and st.n >= step
    end
    if ok then chosen = st; break end
  end
  if not chosen then
    error(("gait.stride: no touch-down for step %s%s (the run has %d steps)"):format(
      opts.t_start and ("at t >= " .. opts.t_start) or tostring(step),
      opts.side and (" of side " .. opts.side) or "", #ev.steps), 2)
  end
  local sev = ev[chosen.side]
  local i1
  for _, i in ipairs(sev.heel_strike_i) do
    if i > chosen.i then i1 = i; break end
  end
  if not i1 then
    error(("gait.stride: step %d (%s, t = %.3f s) has no next touch-down of the same leg"):format(
      chosen.n, chosen.side, chosen.t_s), 2)
  end
  local t = s.t_s
  local st = { t_start_s = t[chosen.i], t_end_s = t[i1], side = chosen.side, i0 = chosen.i, i1 = i1,
    step = chosen.n }
  for k, i in ipairs(sev.toe_off_i) do
    if i > chosen.i and i <= i1 then st.toe_off_i, st.toe_off_s = i, sev.toe_off_s[k]; break end
  end
  return st
end

-- the stride table may come from summary.json (only t_start_s, t_end_s, side):
-- find the sample indices again
local function resolve(s, stride, who)
  if type(stride) ~= "table" then error(who .. ": stride must be a table (from gait.stride)", 3) end
  check_side(stride.side, who)
  local t = col(s, "t_s", who)
  local i0, i1 = stride.i0, stride.i1
  if not (i0 and i1 and t[i0] == stride.t_start_s and t[i1] == stride.t_end_s) then
    i0, i1 = nil, nil
    for i = 1, #t do
      if not i0 and t[i] >= stride.t_start_s - 1e-12 then i0 = i end
      if t[i] <= stride.t_end_s + 1e-12 then i1 = i end
    end
  end
  if not (i0 and i1 and i1 > i0) then
    error(("%s: the stride [%s, %s] is not inside the series"):format(who,
      tostring(stride.t_start_s), tostring(stride.t_end_s)), 3)
  end
  local toi = stride.toe_off_i
  if not (toi and toi > i0 and toi <= i1) then
    toi = nil
    local c = s["contact_" .. stride.side]
    if c then
      for i = i0 + 1, i1 do
        if (c[i - 1] or 0) >= 0.5 and (c[i] or 0) < 0.5 then toi = i; break end
      end
    end
  end
  return i0, i1, toi
end

-- ---------------------------------------------------------------- integrals
-- positive and negative parts of the trapezoid integral of p over t[i0..i1],
-- segments with a sign change split at the linear zero crossing
function M.integrate_parts(t, p, i0, i1)
  local pos, neg = 0, 0
  for i = i0 + 1, i1 do
    local a, b, h = p[i - 1], p[i], t[i] - t[i - 1]
    if a >= 0 and b >= 0 then
      pos = pos + 0.5 * (a + b) * h
    elseif a <= 0 and b <= 0 then
      neg = neg + 0.5 * (a + b) * h
    else
      local hz = h * a / (a - b) -- time from t[i-1] to the zero
      local area_a, area_b = 0.5 * a * hz, 0.5 * b * (h - hz)
      if a > 0 then pos, neg = pos + area_a, neg + area_b
      else neg, pos = neg + area_a, pos + area_b end
    end
  end
  return pos, neg
end

-- ---------------------------------------------------------------- double hump
-- M.double_hump(p, opts) -> boolean, detail
--   p: an array of power samples (e.g. a cycle's ankle power, or the stride's
--      samples). Finds the global maximum P1 = p[i1] > 0 and, among the other
--      local maxima within +-window (default 15 % of #p samples) of it with
--      p >= min_peak * P1 (default 0.25), the one with the deepest dip between
--      it and the main peak. A double hump ("interrupted unloading") is when
--      min(P1, P2) - dip >= dip_frac * P1 (default 0.10).
--   detail = {peaks = {{i, p}, {i, p}} (time order), dip_i, dip_p, depth_frac,
--      p_max}; depth_frac is (min(P1,P2) - dip)/P1 of the best candidate (0 if
--      there is none).
function M.double_hump(p, opts)
  opts = opts or {}
  local dip_frac = opts.dip_frac or 0.10
  local min_peak = opts.min_peak or 0.25
  local n = #p
  local window = opts.window or math.max(1, math.floor(0.15 * n + 0.5))
  local im, pm = nil, -math.huge
  for i = 1, n do if p[i] > pm then im, pm = i, p[i] end end
  local detail = { p_max = pm, depth_frac = 0, peaks = { { i = im, p = pm } } }
  if not im or pm <= 0 then return false, detail end
  -- local maxima (a plateau counts once, at its first sample)
  local best
  for i = math.max(1, im - window), math.min(n, im + window) do
    if i ~= im and p[i] >= min_peak * pm then
      local j = i + 1
      while j <= n and p[j] == p[i] do j = j + 1 end
      local left_ok = (i == 1) or p[i - 1] < p[i]
      local right_ok = (j > n) or p[j] < p[i]
      if left_ok and right_ok and i > 1 and j <= n then
        local a, b = math.min(i, im), math.max(i, im)
        local di, dp = a, p[a]
        for k = a, b do if p[k] < dp then di, dp = k, p[k] end end
        local depth = (math.min(pm, p[i]) - dp) / pm
        if not best or depth > best.depth then best = { i = i, depth = depth, di = di, dp = dp } end
      end
    end
  end
  if not best then return false, detail end
  detail.depth_frac = best.depth
  detail.dip_i, detail.dip_p = best.di, best.dp
  local second = { i = best.i, p = p[best.i] }
  if best.i < im then detail.peaks = { second, detail.peaks[1] } else detail.peaks[2] = second end
  return best.depth >= dip_frac, detail
end

-- ---------------------------------------------------------------- metrics
-- M.metrics(s, stride, {mass = 80, apo_threshold = 0.05, double_hump = {...}})
function M.metrics(s, stride, opts)
  opts = opts or {}
  local who = "gait.metrics"
  local mass = opts.mass or 80
  local i0, i1, toi = resolve(s, stride, who)
  local side = stride.side
  local t = col(s, "t_s", who)
  local T = t[i1] - t[i0]
  local pct = function(tt) return 100 * (tt - t[i0]) / T end
  local m = { t_start_s = t[i0], t_end_s = t[i1], side = side, stride_time_s = T }
  local hx = col(s, "hat_x_m", who)
  m.v_hat_mps = (hx[i1] - hx[i0]) / T
  if toi then
    m.toe_off_s = t[toi]
    m.stance_time_s = t[toi] - t[i0]
    m.duty_factor = m.stance_time_s / T
    m.toe_off_pct = pct(t[toi])
  end
  if s.metab_J then
    m.metabolic_w_per_kg = (s.metab_J[i1] - s.metab_J[i0]) / T / mass
  elseif s.metab_W then
    local e = 0
    for i = i0 + 1, i1 do e = e + 0.5 * (s.metab_W[i] + s.metab_W[i - 1]) * (t[i] - t[i - 1]) end
    m.metabolic_w_per_kg = e / T / mass
  end
  local p = s["ankle_power_" .. side .. "_W"]
  if p then
    m.ankle_e_pos_J, m.ankle_e_neg_J = M.integrate_parts(t, p, i0, i1)
    m.ankle_e_tot_J = m.ankle_e_pos_J + m.ankle_e_neg_J
    if toi then
      m.ankle_e_pos_stance_J, m.ankle_e_neg_stance_J = M.integrate_parts(t, p, i0, toi)
      m.ankle_e_tot_stance_J = m.ankle_e_pos_stance_J + m.ankle_e_neg_stance_J
    end
    local imax, imin = i0, i0
    for i = i0, i1 do
      if p[i] > p[imax] then imax = i end
      if p[i] < p[imin] then imin = i end
    end
    m.ankle_p_max_W, m.ankle_p_min_W = p[imax], p[imin]
    m.ankle_ppa = (p[imin] ~= 0) and math.abs(p[imax] / p[imin]) or math.huge
    if toi then
      local js = i0
      for i = i0, toi do if p[i] < p[js] then js = i end end
      local ks = i0
      for i = i0, toi do if p[i] > p[ks] then ks = i end end
      m.ankle_p_min_stance_W = p[js]
      m.ankle_p_max_stance_W = p[ks]
      m.ankle_ppa_stance = (p[js] ~= 0) and math.abs(p[ks] / p[js]) or math.huge
    end
    m.ankle_peak_pct = pct(t[imax])
    m.ankle_p_min_pct = pct(t[imin])
    if p[imax] > 0 then
      local k = imax
      while k > i0 and p[k - 1] > 0 do k = k - 1 end
      m.apo_onset_pct = pct(t[k])
      local thr = (opts.apo_threshold or 0.05) * p[imax]
      k = imax
      while k > i0 and p[k - 1] > thr do k = k - 1 end
      m.apo_onset_thresh_pct = pct(t[k])
    end
    local seg = {}
    for i = i0, i1 do seg[#seg + 1] = p[i] end
    local dh, dd = M.double_hump(seg, opts.double_hump)
    m.ankle_double_hump = dh and 1 or 0
    -- where the unloading is interrupted, and whether that is in the first
    -- half of the final double support (the seed's words for NMS-2/3)
    if dh and dd.dip_i then m.ankle_hump_dip_pct = pct(t[i0 + dd.dip_i - 1]) end
  end
  -- the other leg's heel strike inside the stride: the final double support
  -- runs from it to this leg's toe-off
  local co = s["contact_" .. (side == "l" and "r" or "l")]
  if co then
    for i = i0 + 1, i1 do
      if (co[i - 1] or 0) < 0.5 and (co[i] or 0) >= 0.5 and (not toi or i < toi) then m.contra_strike_pct = pct(t[i]) end
    end
  end
  if m.ankle_hump_dip_pct and m.contra_strike_pct and m.toe_off_pct then
    local a, b = m.contra_strike_pct, 0.5 * (m.contra_strike_pct + m.toe_off_pct)
    m.ankle_hump_early_ds = (m.ankle_hump_dip_pct >= a and m.ankle_hump_dip_pct <= b) and 1 or 0
  end
  return m
end

-- M.analyse(s, opts) -> metrics, stride   (opts: those of stride and metrics)
function M.analyse(s, opts)
  local st = M.stride(s, opts)
  return M.metrics(s, st, opts), st
end

-- ---------------------------------------------------------------- cycle
local function interp(t, y, i0, i1, tq, hint)
  -- hint: search start index, tq increasing between calls
  local j = hint
  while j < i1 and t[j + 1] < tq do j = j + 1 end
  if j >= i1 then return y[i1], j end
  local a, b = t[j], t[j + 1]
  if tq <= a then return y[j], j end
  local w = (tq - a) / (b - a)
  return y[j] + w * (y[j + 1] - y[j]), j
end

-- default columns of a side, in a fixed order
function M.cycle_columns(s, side)
  local names = {}
  for _, c in ipairs({ "hip_angle_", "knee_angle_", "ankle_angle_" }) do
    names[#names + 1] = c .. side .. "_deg"
  end
  names[#names + 1] = "ankle_power_" .. side .. "_W"
  for _, mus in ipairs(M.MUSCLES) do
    names[#names + 1] = "F_" .. mus .. "_" .. side .. "_N"
  end
  for _, mus in ipairs(M.MUSCLES) do
    names[#names + 1] = "lmtu_" .. mus .. "_" .. side .. "_m"
  end
  local out = {}
  for _, nm in ipairs(names) do if s[nm] then out[#out + 1] = nm end end
  return out
end

-- M.cycle(s, stride, columns, n) -> {gait_cycle_pct = {...}, <column> = {...},
--   columns = {"gait_cycle_pct", ...} (order), side, t_start_s, t_end_s, n}
-- Point k (1..n) is at t_start + (k-1)/(n-1) * stride time, linear interpolation.
-- n = "full": every recorded sample of the stride, unresampled (keeps the true
-- peaks that a 101-point resampling can cut; gait_cycle_pct is then uneven).
function M.cycle(s, stride, columns, n)
  local who = "gait.cycle"
  if n == "full" then
    local i0, i1 = resolve(s, stride, who)
    local t = s.t_s
    columns = columns or M.cycle_columns(s, stride.side)
    local cyc = { side = stride.side, t_start_s = t[i0], t_end_s = t[i1], n = i1 - i0 + 1,
      columns = { "gait_cycle_pct" }, gait_cycle_pct = {} }
    for i = i0, i1 do cyc.gait_cycle_pct[#cyc.gait_cycle_pct + 1] = 100 * (t[i] - t[i0]) / (t[i1] - t[i0]) end
    for _, name in ipairs(columns) do
      local y, out = col(s, name, who), {}
      for i = i0, i1 do out[#out + 1] = y[i] end
      cyc[name] = out
      cyc.columns[#cyc.columns + 1] = name
    end
    return cyc
  end
  n = n or 101
  if n < 2 then error(who .. ": n must be >= 2", 2) end
  local i0, i1 = resolve(s, stride, who)
  local t = s.t_s
  columns = columns or M.cycle_columns(s, stride.side)
  local cyc = { side = stride.side, t_start_s = t[i0], t_end_s = t[i1], n = n,
    columns = { "gait_cycle_pct" }, gait_cycle_pct = {} }
  local T = t[i1] - t[i0]
  for k = 1, n do cyc.gait_cycle_pct[k] = 100 * (k - 1) / (n - 1) end
  for _, name in ipairs(columns) do
    local y = col(s, name, who)
    local out, hint = {}, i0
    for k = 1, n do
      local tq = (k == n) and t[i1] or (t[i0] + T * (k - 1) / (n - 1))
      out[k], hint = interp(t, y, i0, i1, tq, hint)
    end
    cyc[name] = out
    cyc.columns[#cyc.columns + 1] = name
  end
  return cyc
end

-- M.write_cycle_csv(path, cycle): header = cycle.columns, %.9g numbers;
-- written by the checked writer (nms.write_file: temp name, fsync, rename).
function M.write_cycle_csv(path, cyc)
  local lines = { table.concat(cyc.columns, ",") .. "\n" }
  local n = #cyc.gait_cycle_pct
  for k = 1, n do
    local row = {}
    for j, name in ipairs(cyc.columns) do row[j] = ("%.9g"):format(cyc[name][k]) end
    lines[#lines + 1] = table.concat(row, ",") .. "\n"
  end
  local ok, err = pcall(nms.write_file, path, table.concat(lines))
  if not ok then error("gait.write_cycle_csv: " .. tostring(err), 2) end
  return path
end

-- ---------------------------------------------------------------- spring fit
-- M.spring_fit(s, stride, muscle, {round_to = 10e3, l0_round_to = 1e-3})
-- The seed: "We measured the MTUs length at minimum and maximum force in
-- ascending force-length slope of stance phase and fitted these points coarse
-- with a linear stiffness rounding to the next full ten N/mm".
--   Stance = samples i0 .. toe-off - 1 (contact on). i_max = the stance sample
--   of maximum F_<MUS>; i_min = the sample of minimum F among the stance
--   samples before i_max (the foot of the ascending slope). The line through
--   (l[i_min], F[i_min]) and (l[i_max], F[i_max]):
--     k_raw_N_per_m = dF / dl,   l0_raw_m = l[i_min] - F[i_min] / k_raw
--   k_N_per_m = k_raw rounded UP to the next multiple of round_to (10 N/mm);
--   l0_m = l0_raw rounded to the nearest l0_round_to (1 mm; the paper quotes
--   0.440 and 0.290 m); l0_kround_m = l[i_max] - F[i_max] / k_N_per_m (the
--   spring with the rounded k that reaches the measured peak force at the
--   measured length). Also k_N_per_mm (rounded) and k_raw_N_per_mm.
function M.spring_fit(s, stride, muscle, opts)
  local who = "gait.spring_fit"
  opts = opts or {}
  local round_to = opts.round_to or 10e3
  local l0_round_to = opts.l0_round_to or 1e-3
  local i0, i1, toi = resolve(s, stride, who)
  local side = stride.side
  local F = col(s, "F_" .. muscle .. "_" .. side .. "_N", who)
  local l = col(s, "lmtu_" .. muscle .. "_" .. side .. "_m", who)
  local last = (toi and toi - 1) or i1
  local imax = i0
  for i = i0, last do if F[i] > F[imax] then imax = i end end
  local imin = i0
  for i = i0, imax do if F[i] < F[imin] then imin = i end end
  local r = { muscle = muscle, side = side, i_min = imin, i_max = imax,
    l_at_f_min_m = l[imin], f_min_N = F[imin], l_at_f_max_m = l[imax], f_max_N = F[imax],
    t_f_min_s = s.t_s[imin], t_f_max_s = s.t_s[imax] }
  local dl = l[imax] - l[imin]
  if imax == imin or dl == 0 then
    error(("%s: %s has no ascending force-length slope in stance (i_min %d, i_max %d, dl %g)"):format(
      who, muscle, imin, imax, dl), 2)
  end
  r.k_raw_N_per_m = (F[imax] - F[imin]) / dl
  r.l0_raw_m = l[imin] - F[imin] / r.k_raw_N_per_m
  -- round up; the small tolerance keeps an exact 60 N/mm at 60
  local q = r.k_raw_N_per_m / round_to
  local qc = math.ceil(q - 1e-9)
  r.k_N_per_m = qc * round_to
  r.l0_m = math.floor(r.l0_raw_m / l0_round_to + 0.5) * l0_round_to
  r.l0_kround_m = l[imax] - F[imax] / r.k_N_per_m
  r.k_N_per_mm = r.k_N_per_m / 1000
  r.k_raw_N_per_mm = r.k_raw_N_per_m / 1000
  return r
end

-- ---------------------------------------------------------------- paper
-- The seed's table "Global gait measures and ankle power analysis": its rows,
-- its printed values per configuration and the configuration names, defined
-- in nms.paper.data (scripts/nms/paper/data.lua) and shown here under their gait names.
local paper = require("nms.paper.data")
M.ROWS = paper.ROWS
M.paper = paper.TABLE
M.CONFIGS = paper.NAMES

-- The paper's ankle columns read two ways: its caption says "ankle power
-- analysis for stance phase", its text "integral over one stride". The
-- same printed numbers are held against our stride and our stance values.
M.ANKLE_WAYS = {
  stride = { "ankle_e_pos_J", "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa" },
  stance = { "ankle_e_pos_stance_J", "ankle_e_neg_stance_J", "ankle_p_max_stance_W",
             "ankle_p_min_stance_W", "ankle_ppa_stance" },
}
M.ANKLE_PAPER_KEYS = { "ankle_e_pos_J", "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa" }

-- M.ankle_way(by_config) -> {stride = mean |rel err|, stance = ..., best = "stride"|"stance", n}
-- by_config: {["NMS-ref"] = metrics, ...}; the mean runs over dE+, dE-,
-- Pmax, Pmin, PPA of every configuration that has both values.
function M.ankle_way(by_config)
  local out = { n = 0 }
  for way, keys in pairs(M.ANKLE_WAYS) do
    local sum, n = 0, 0
    for _, c in ipairs(M.CONFIGS) do
      local m, p = by_config[c], M.paper[c]
      for i, k in ipairs(keys) do
        local ours, ref = m and m[k], p[M.ANKLE_PAPER_KEYS[i]]
        if type(ours) == "number" and type(ref) == "number" and ref ~= 0 then
          sum, n = sum + math.abs((ours - ref) / ref), n + 1
        end
      end
    end
    out[way] = n > 0 and sum / n or nil
    out.n = n
  end
  if out.stride and out.stance then out.best = out.stance <= out.stride and "stance" or "stride" end
  return out
end
-- the paper's spring fit of its NMS-ref (nms.paper.data.SPRINGS)
M.paper_springs = paper.SPRINGS

-- M.table_row(metrics) -> {key = value} for the keys of M.ROWS
function M.table_row(m)
  local row = {}
  for _, r in ipairs(M.ROWS) do row[r.key] = m[r.key] end
  return row
end

-- M.compare(ours, paper) -> rows {key, name, unit, ours, paper, rel_err}
-- rel_err = (ours - paper) / |paper| (nil when either is missing)
function M.compare(ours, paper)
  local rows = {}
  for _, r in ipairs(M.ROWS) do
    local o, p = ours and ours[r.key], paper and paper[r.key]
    local rel
    if type(o) == "number" and type(p) == "number" and p ~= 0 then rel = (o - p) / math.abs(p) end
    rows[#rows + 1] = { key = r.key, name = r.name, unit = r.unit, ours = o, paper = p, rel_err = rel }
  end
  return rows
end

-- a metric as the library's tables and pages print it: "-" for no number,
-- "nan", else fixed with `digits` (2) decimals
function M.fmt(v, digits)
  if type(v) ~= "number" then return "-" end
  if v ~= v then return "nan" end
  return ("%." .. (digits or 2) .. "f"):format(v)
end
local fmt = M.fmt

-- M.markdown_table(rows, {ours = "ours", paper = "paper", digits = 2})
function M.markdown_table(rows, opts)
  opts = opts or {}
  local d = opts.digits or 2
  local out = {
    ("| measure | unit | %s | %s | rel. err. |"):format(opts.ours or "ours", opts.paper or "paper"),
    "|---|---|---:|---:|---:|",
  }
  for _, r in ipairs(rows) do
    local rel = r.rel_err and ("%+.1f %%"):format(100 * r.rel_err) or "-"
    out[#out + 1] = ("| %s | %s | %s | %s | %s |"):format(r.name, r.unit, fmt(r.ours, d), fmt(r.paper, d), rel)
  end
  return table.concat(out, "\n") .. "\n"
end

return M
