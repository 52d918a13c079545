-- nms.paper.springs: the springs of the paper's spring configurations. Our own
-- fit of NMS-ref's GAS and SOL force-length curves as the paper made its own
-- (scripts/spring_fit.lua), the springs a run uses (the paper's, or ours:
-- -D springs=fit) and the muscles option of a configuration.
--
--   local SF = require("nms.paper.springs")
--   local fit = SF.fit{gains =, dt =, step = 6, steady_step = 14}
--   local sp = SF.springs{springs = "paper" | "fit", override = {GAS = {k_N_per_m =}}}
--   local m = SF.muscles(require("nms.paper.data").config("nms3"), sp)
local P = require("nms.paper.data")
local W = require("nms.model.walker")
local gait = require("nms.analysis.gait")
local ser = require("nms.output.serialize")
local O = require("nms.options")

local SF = {}

SF.DEFAULT_SPRINGS = "paper"   -- "paper" | "fit"
SF.STEADY_STEP = 14            -- the steady stride for the spring fit (ref settles by step ~12)
SF.SPRING_FIT_JSON = "out/spring_fit/springs.json"

local file_exists = nms.exists

-- SF.fit(opts) -> fit table (also what springs.json holds):
--   {gains, dt_s, ref = {walked, fall_time_s, fall_reason, state_hash, n_steps},
--    analysed = {step, side, t_start_s, t_end_s, GAS = <gait.spring_fit>, SOL = ...} or {error},
--    steady = {...same for step opts.steady_step...},
--    use = "steady"|"analysed"|nil, springs = {GAS = {k_N_per_m, l0_m}, SOL = ...} or nil,
--    paper = nms.paper.data.SPRINGS, error = string when no fit was possible}
-- The spring used is the fitted line with k rounded UP to the next 10 N/mm
-- (gait.spring_fit k_N_per_m) and l0 = the line's zero-force length l0_raw_m.
function SF.fit(opts)
  opts = opts or {}
  local gains = opts.gains or W.DEFAULT_GAINS
  local dur = opts.fit_duration or 10
  local sim = W.build({ gains = gains, dt = opts.dt })
  W.record(sim)
  sim:run(dur)
  local s = sim:series()
  local status, reason, tf = sim:status()
  local ev = gait.events(s)
  local r = {
    gains = gains, dt_s = sim:dt(), duration_s = dur, paper = P.SPRINGS,
    ref = { walked = status == "running", fall_time_s = tf, fall_reason = reason,
      state_hash = sim:hash(), n_steps = #ev.steps, sim_time_s = sim:time() },
  }
  local function one(step)
    local ok, st = pcall(gait.stride, s, { step = step })
    if not ok then return { step = step, error = tostring(st) } end
    local out = { step = st.step, side = st.side, t_start_s = st.t_start_s, t_end_s = st.t_end_s }
    for _, mus in ipairs({ "GAS", "SOL" }) do
      local ok2, f = pcall(gait.spring_fit, s, st, mus)
      if ok2 then out[mus] = f else out.error = tostring(f) end
    end
    return out
  end
  r.analysed = one(opts.step or P.STEP)
  r.steady = one(opts.steady_step or SF.STEADY_STEP)
  local function usable(x) return x and x.GAS and x.SOL and not x.error end
  r.use = usable(r.steady) and "steady" or (usable(r.analysed) and "analysed" or nil)
  if r.use then
    local f = r[r.use]
    r.springs = {}
    for _, mus in ipairs({ "GAS", "SOL" }) do
      r.springs[mus] = { k_N_per_m = f[mus].k_N_per_m, l0_m = f[mus].l0_raw_m }
    end
  else
    r.error = ("no spring fit: NMS-ref (%s) has no complete stride %d or %d%s"):format(gains,
      opts.step or P.STEP, opts.steady_step or SF.STEADY_STEP,
      r.ref.walked and "" or (" (fell at %.2f s)"):format(tf or -1))
  end
  return ser.plain(r)
end

-- the fit lines printed by spring_fit.lua (ours beside the paper's)
function SF.fit_report(fit)
  local lines = {}
  local function row(label, f, mus)
    local p = P.SPRINGS[mus]
    if not (f and f[mus]) then
      lines[#lines + 1] = ("  %-9s %s: %s"):format(label, mus, f and f.error or "no fit")
      return
    end
    local x = f[mus]
    lines[#lines + 1] = ("  %-9s %s: k %6.1f N/mm raw -> %4.0f N/mm (paper %3.0f), l0 %.4f m (mm-rounded %.3f, paper %.3f);" ..
      " F %5.0f N @ %.4f m -> %5.0f N @ %.4f m"):format(label, mus, x.k_raw_N_per_mm, x.k_N_per_mm,
      p.k_N_per_m / 1000, x.l0_raw_m, x.l0_m, p.l0_m, x.f_min_N, x.l_at_f_min_m, x.f_max_N, x.l_at_f_max_m)
  end
  for _, which in ipairs({ "analysed", "steady" }) do
    local f = fit[which]
    local label = ("step %d"):format(f and f.step or 0)
    for _, mus in ipairs({ "GAS", "SOL" }) do row(label, f, mus) end
  end
  return table.concat(lines, "\n")
end

-- SF.springs(opts) -> {GAS = {k_N_per_m, l0_m}, SOL = {...}, source = "...", note = ...}
--   opts.springs "paper": nms.paper.data.SPRINGS (60 N/mm / 0.440 m, 200 N/mm / 0.290 m).
--   opts.springs "fit": springs.json (opts.springs_json) when it was fitted with
--   the same gains and dt, else a fresh fit (a 10 s NMS-ref run). When no fit
--   is possible (NMS-ref falls) the paper's springs are used and note says so.
--   opts.override = {GAS = {k_N_per_m =, l0_m =}} replaces single values.
function SF.springs(opts)
  opts = opts or {}
  local src = opts.springs or SF.DEFAULT_SPRINGS
  local out = { source = src }
  local base = P.SPRINGS
  if src == "fit" then
    local fit
    local path = opts.springs_json or SF.SPRING_FIT_JSON
    if file_exists(path) then
      local ok, j = pcall(nms.read_json, path)
      local dt = opts.dt or nms.scene(W.scene()).dt
      if ok and type(j) == "table" and j.gains == (opts.gains or W.DEFAULT_GAINS) and j.springs
        and type(j.dt_s) == "number" and math.abs(j.dt_s - dt) < 1e-12 then
        fit = j
        out.from = path
      end
    end
    if not fit then
      fit = SF.fit(opts)
      out.from = "fresh fit"
    end
    if fit.springs then
      base = fit.springs
      local st = fit.use and fit[fit.use].step
      out.source = ("fit (%s stride, step %s, %s)"):format(fit.use, st and math.tointeger(st) or "?", out.from)
    else
      out.source = "paper (fit unavailable)"
      out.note = fit.error
    end
  elseif src ~= "paper" then
    O.fail("nms.paper.springs.springs", "springs", 'must be "paper" or "fit"', src)
  end
  for _, mus in ipairs({ "GAS", "SOL" }) do
    local b = base[mus]
    local ov = opts.override and opts.override[mus] or {}
    out[mus] = { k_N_per_m = ov.k_N_per_m or b.k_N_per_m, l0_m = ov.l0_m or b.l0_m }
    if opts.override and opts.override[mus] then out.source = out.source .. " + -D override of " .. mus end
  end
  return out
end

-- the muscles override of a configuration: {GAS = {mode = "spring", ...}}
-- opts.after_steps (nms.paper.data.AFTER_STEPS); opts.extra: further overrides
-- merged in (e.g. {SOL = {mode = "removed"}})
function SF.muscles(cfg, springs, opts)
  opts = opts or {}
  local m = {}
  for _, mus in ipairs(cfg.springs or {}) do
    local sp = springs[mus]
    m[mus] = nms.muscles.spring(mus, sp.k_N_per_m, sp.l0_m, { after_steps = opts.after_steps or P.AFTER_STEPS })
  end
  for k, v in pairs(opts.extra or {}) do m[k] = v end
  return m
end

return SF
