-- nms.experiments: the seed paper's experiments (issue 7). NMS-ref and the
-- spring replacements NMS-1 (GAS), NMS-2 (SOL), NMS-3 (GAS and SOL), the spring
-- fit, the Table, the findings, figures, filmstrips and regression scenes.
-- Used by scripts/spring_fit.lua, nms1/2/3.lua, paper.lua, sweep.lua,
-- eliminate.lua, regress_update.lua and tests/lua/test_regress.lua.
--
--   local E = require("nms.experiments")
--   local o = E.options()                       -- -D gains=, springs=, duration=, ...
--   local sp = E.springs(o)                     -- {GAS = {k_N_per_m, l0_m}, SOL = ..., source}
--   local r = E.run("nms2", E.merge(o, {out = dir, springs_table = sp}))
--   -- r: summary.json as a plain table (no json.null), r.walked, r.fall_time_s,
--   --    r.metrics (empty when there is no complete analysed stride), ...
--
-- A configuration that falls is a result, never an error: E.run returns
-- walked = false with the fall time and reason; metrics are those of the
-- analysed stride when it completed before the fall, else {} with
-- metrics_error saying why. E.findings says "did not hold" for every finding
-- that needs a configuration that fell.
local E = {}
local W = nms.walker_lua or require("nms.walker")

-- The gain set every script uses unless -D gains= says otherwise: the
-- walker's (scripts/nms/walker.lua W.DEFAULT_GAINS, the one place to change it).
E.DEFAULT_GAINS = W.DEFAULT_GAINS
E.DEFAULT_SPRINGS = "paper"   -- "paper" | "fit"
E.STEADY_STEP = 14            -- the steady stride for the spring fit (ref settles by step ~12)
E.AFTER_STEPS = 3             -- the paper: springs on after the third step
E.SPRING_FIT_JSON = "out/spring_fit/springs.json"
E.MIN_STRIDE_S = 0.4          -- shorter analysed "strides" (contact flicker in a fall) give no metrics

local gait = nms.gait_lua or require("nms.gait")
local muscles = nms.muscles_lua or require("nms.muscles")

E.CONFIGS = {
  { key = "ref", name = "NMS-ref", springs = {}, text = "the Geyer & Herr reflex walker" },
  { key = "nms1", name = "NMS-1", springs = { "GAS" }, text = "GAS MTU replaced by a spring" },
  { key = "nms2", name = "NMS-2", springs = { "SOL" }, text = "SOL MTU replaced by a spring" },
  { key = "nms3", name = "NMS-3", springs = { "GAS", "SOL" }, text = "GAS and SOL MTUs replaced by springs" },
}
local by = {}
for _, c in ipairs(E.CONFIGS) do by[c.key] = c; by[c.name] = c end

function E.config(key)
  local c = by[key]
  if not c then error(("experiments: unknown configuration '%s' (ref, nms1, nms2, nms3)"):format(tostring(key)), 2) end
  return c
end

-- the paper's springs (Methods, "Muscle-Tendon-Unit Replacement")
E.PAPER_SPRINGS = {
  GAS = { k_N_per_m = gait.paper_springs.GAS.k_N_per_m, l0_m = gait.paper_springs.GAS.l0_m },
  SOL = { k_N_per_m = gait.paper_springs.SOL.k_N_per_m, l0_m = gait.paper_springs.SOL.l0_m },
}

-- ---------------------------------------------------------------- helpers
function E.merge(a, b)
  local out = {}
  for k, v in pairs(a or {}) do out[k] = v end
  for k, v in pairs(b or {}) do out[k] = v end
  return out
end

local function now() return (nms.parallel and nms.parallel.now and nms.parallel.now()) or os.clock() end
E.now = now

local function is_null(v) return type(v) == "userdata" end -- nms.json.null

-- a deep copy without json.null / functions / userdata (what nms.parallel can send)
function E.plain(v)
  if type(v) == "table" then
    local out = {}
    for k, x in pairs(v) do
      local t = type(x)
      if t == "table" then out[k] = E.plain(x)
      elseif t == "number" or t == "string" or t == "boolean" then out[k] = x end
    end
    return out
  end
  if type(v) == "number" or type(v) == "string" or type(v) == "boolean" then return v end
  return nil
end

local function file_exists(p)
  local f = io.open(p, "rb")
  if f then f:close() return true end
  return false
end
E.file_exists = file_exists

-- the checked writer (nms.write_file); scratch = true: no fsync
function E.write_text(path, text, scratch)
  nms.core.write_file(path, text, not scratch)
  return path
end

local function fmtnum(v, d)
  if type(v) ~= "number" then return "-" end
  if v ~= v then return "nan" end
  return ("%." .. (d or 2) .. "f"):format(v)
end
E.fmt = fmtnum

-- ---------------------------------------------------------------- options
-- E.options(defaults) -> options from -D flags:
--   gains=NAME (E.DEFAULT_GAINS)  springs=paper|fit  duration=10  dt=
--   frames=0|1  filmstrip=0|1  step=6  after_steps=3  steady_step=14
--   k_GAS=, k_SOL= (N/mm) and l0_GAS=, l0_SOL= (m): override one spring
--   springs_json=PATH (where springs=fit looks first)  workers=N
function E.options(defaults)
  defaults = defaults or {}
  local p = function(name, d) return nms.param(name, d) end
  local o = {
    gains = tostring(p("gains", defaults.gains or E.DEFAULT_GAINS)),
    springs = tostring(p("springs", defaults.springs or E.DEFAULT_SPRINGS)),
    duration = p("duration", defaults.duration or 10),
    dt = nms.params.dt,
    frames = p("frames", defaults.frames or false),
    filmstrip = p("filmstrip", defaults.filmstrip == nil and false or defaults.filmstrip),
    step = p("step", defaults.step or 6),
    after_steps = p("after_steps", defaults.after_steps or E.AFTER_STEPS),
    steady_step = p("steady_step", defaults.steady_step or E.STEADY_STEP),
    springs_json = nms.params.springs_json or E.SPRING_FIT_JSON,
    workers = nms.params.workers,
    override = {},
  }
  if o.springs ~= "paper" and o.springs ~= "fit" then
    error(("-D springs=%s: must be paper or fit"):format(o.springs), 2)
  end
  for _, mus in ipairs({ "GAS", "SOL" }) do
    local k, l0 = nms.params["k_" .. mus], nms.params["l0_" .. mus]
    if k ~= nil or l0 ~= nil then
      o.override[mus] = { k_N_per_m = k and tonumber(k) * 1000 or nil, l0_m = l0 and tonumber(l0) or nil }
    end
  end
  return o
end

-- ---------------------------------------------------------------- spring fit
-- E.fit(opts) -> fit table (also what springs.json holds):
--   {gains, dt_s, ref = {walked, fall_time_s, fall_reason, state_hash, n_steps},
--    analysed = {step, side, t_start_s, t_end_s, GAS = <gait.spring_fit>, SOL = ...} or {error},
--    steady = {...same for step opts.steady_step...},
--    use = "steady"|"analysed"|nil, springs = {GAS = {k_N_per_m, l0_m}, SOL = ...} or nil,
--    paper = E.PAPER_SPRINGS, error = string when no fit was possible}
-- The spring used is the fitted line with k rounded UP to the next 10 N/mm
-- (gait.spring_fit k_N_per_m) and l0 = the line's zero-force length l0_raw_m.
function E.fit(opts)
  opts = opts or {}
  local gains = opts.gains or E.DEFAULT_GAINS
  local dur = opts.fit_duration or 10
  local sim = W.build({ gains = gains, dt = opts.dt })
  W.record(sim)
  sim:run(dur)
  local s = sim:series()
  local status, reason, tf = sim:status()
  local ev = gait.events(s)
  local r = {
    gains = gains, dt_s = sim:dt(), duration_s = dur, paper = E.PAPER_SPRINGS,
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
  r.analysed = one(opts.step or 6)
  r.steady = one(opts.steady_step or E.STEADY_STEP)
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
      opts.step or 6, opts.steady_step or E.STEADY_STEP,
      r.ref.walked and "" or (" (fell at %.2f s)"):format(tf or -1))
  end
  return E.plain(r)
end

-- the fit lines printed by spring_fit.lua (ours beside the paper's)
function E.fit_report(fit)
  local lines = {}
  local function row(label, f, mus)
    local p = E.PAPER_SPRINGS[mus]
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

-- E.springs(opts) -> {GAS = {k_N_per_m, l0_m}, SOL = {...}, source = "...", note = ...}
--   opts.springs "paper": the paper's 60 N/mm / 0.440 m, 200 N/mm / 0.290 m.
--   opts.springs "fit": springs.json (opts.springs_json) when it was fitted with
--   the same gains and dt, else a fresh fit (a 10 s NMS-ref run). When no fit
--   is possible (NMS-ref falls) the paper's springs are used and note says so.
--   opts.override = {GAS = {k_N_per_m =, l0_m =}} replaces single values.
function E.springs(opts)
  opts = opts or {}
  local src = opts.springs or E.DEFAULT_SPRINGS
  local out = { source = src }
  local base = E.PAPER_SPRINGS
  if src == "fit" then
    local fit
    local path = opts.springs_json or E.SPRING_FIT_JSON
    if file_exists(path) then
      local ok, j = pcall(nms.read_json, path)
      local dt = opts.dt or nms.scene(W.scene()).dt
      if ok and type(j) == "table" and j.gains == (opts.gains or E.DEFAULT_GAINS) and j.springs
        and type(j.dt_s) == "number" and math.abs(j.dt_s - dt) < 1e-12 then
        fit = j
        out.from = path
      end
    end
    if not fit then
      fit = E.fit(opts)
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
    error(("experiments.springs: source must be paper or fit (got %s)"):format(tostring(src)), 2)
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
-- opts.extra: further overrides merged in (e.g. {SOL = {mode = "removed"}})
function E.muscles(cfg, springs, opts)
  opts = opts or {}
  local m = {}
  for _, mus in ipairs(cfg.springs or {}) do
    local sp = springs[mus]
    m[mus] = muscles.spring(mus, sp.k_N_per_m, sp.l0_m, { after_steps = opts.after_steps or E.AFTER_STEPS })
  end
  for k, v in pairs(opts.extra or {}) do m[k] = v end
  return m
end

-- ---------------------------------------------------------------- stick figures
-- A stick figure of the sim's state, for nms.render.filmstrip: sim:figure()
-- when the engine has it, else built here from the scene's segment points.
function E.figure(sim)
  if sim.figure then return sim:figure() end
  local scene = nms.scene_of(sim) or {}
  local fig = { time = sim:time(), segments = {}, joints = {}, contacts = {} }
  local sidecode = { l = 0, r = 1 }
  local seen = {}
  for _, seg in ipairs(scene.segments or {}) do
    local pts = {}
    for _, name in ipairs(nms.sorted_keys(seg.points or {})) do
      pts[#pts + 1] = { name = name, lx = seg.points[name][1] }
    end
    table.sort(pts, function(a, b) return a.lx < b.lx end)
    local sd = sidecode[seg.side] or 2
    local xy = {}
    for i, p in ipairs(pts) do
      local x, y = sim:point(seg.name, p.name)
      xy[i] = { x, y }
      local key = ("%.4f,%.4f"):format(x, y)
      if (p.name == "hip" or p.name == "knee" or p.name == "ankle") and not seen[key] then
        seen[key] = true
        fig.joints[#fig.joints + 1] = { p = { x, y }, r = 0.025, side = sd }
      end
    end
    for i = 2, #xy do
      fig.segments[#fig.segments + 1] = { a = xy[i - 1], b = xy[i], side = sd,
        thickness = seg.name == "hat" and 0.07 or 0.04 }
    end
  end
  local hx = sim:point("hat", "hip")
  fig.camera = { center = { hx, 0.9 }, scale = 2.2 }
  local ok, cs = pcall(sim.contacts, sim)
  if ok then
    for _, c in ipairs(cs) do
      if c.touching then fig.contacts[#fig.contacts + 1] = { p = { c.x, c.y }, f = { c.fx, c.fy } } end
    end
  end
  return fig
end

-- E.renderer() -> true or false, why
function E.renderer()
  local c = nms.render
  if type(c) ~= "table" or not c.filmstrip then return false, "this build has no renderer (nms.render.filmstrip)" end
  return true
end

-- E.filmstrip(key, opts, stride, path) -> path or nil, message. Re-runs the
-- configuration (deterministic) to the end of the analysed stride and
-- renders `count` (10) evenly spaced stick figures of it side by side.
function E.filmstrip(key, opts, stride, path)
  local ok, why = E.renderer()
  if not ok then return nil, why end
  if not stride then return nil, "no analysed stride" end
  local cfg = E.config(key)
  local springs = opts.springs_table or E.springs(opts)
  local sim = W.build({ gains = opts.gains, dt = opts.dt, muscles = E.muscles(cfg, springs, opts) })
  local count = opts.filmstrip_count or 10
  local figs = {}
  local T = stride.t_end_s - stride.t_start_s
  local every = math.max(1, math.floor(T / count / sim:dt() + 0.5))
  local t_next = stride.t_start_s
  sim:run(stride.t_start_s)
  figs[1] = E.figure(sim)
  sim:on_step(function(s)
    if #figs < count and s:time() >= t_next + T / count - 1e-9 then
      t_next = t_next + T / count
      figs[#figs + 1] = E.figure(s)
    end
  end, 1)
  sim:run(math.max(0, stride.t_end_s - sim:time()))
  local ok2, p = pcall(nms.render.filmstrip, figs, path, { mode = "side", height = 400, width = 160 * #figs })
  if not ok2 then return nil, "filmstrip: " .. tostring(p) end
  return p
end

-- ---------------------------------------------------------------- run one
-- E.run(key, opts) -> plain summary table (never raises because the walker
-- falls; a Lua error in the engine comes back as r.error with walked = false).
--   opts: scene (default W.scene()), gains, springs / springs_table, duration, dt, frames, step,
--   after_steps, extra (muscle overrides), out (folder), filmstrip,
--   keep_timeseries (true), report (report.html; default -D report),
--   report_index (a link from the report to the page of all runs)
function E.run(key, opts)
  opts = opts or {}
  local cfg = E.config(key)
  local dir = opts.out or nms.out_dir
  nms.mkdir(dir)
  local t0 = now()
  local ok_sp, springs = pcall(function() return opts.springs_table or E.springs(opts) end)
  if not ok_sp then
    return { config = key, name = cfg.name, walked = false, error = tostring(springs), metrics = {} }
  end
  local used = {}
  for _, mus in ipairs(cfg.springs) do used[mus] = springs[mus] end
  local frames, frames_skipped = opts.frames, nil
  if frames and not (nms.core.sim_methods and nms.core.sim_methods.figure and nms.render_lua) then
    frames, frames_skipped = false, "frames: this build has no sim:figure() yet (video skipped)"
  end
  local ok, summary, wsim, series, stride = pcall(W.run, {
    scene = opts.scene,
    gains = opts.gains or E.DEFAULT_GAINS,
    muscles = E.muscles(cfg, springs, opts),
    duration = opts.duration or 10,
    dt = opts.dt,
    frames = frames,
    step = opts.step or 6,
    out = dir,
    report = false, -- written below, once summary.json is complete
    title = cfg.name, -- on the frames
  })
  if not ok then
    return { config = key, name = cfg.name, walked = false, error = tostring(summary), metrics = {},
      springs = used, springs_source = springs.source, wall_s = now() - t0 }
  end
  local r = E.plain(summary)
  r.metrics = r.metrics or {}
  r.config, r.name, r.description = key, cfg.name, cfg.text
  r.gains_name = opts.gains or E.DEFAULT_GAINS
  r.springs, r.springs_source, r.springs_note = used, springs.source, springs.note
  r.after_steps = #cfg.springs > 0 and (opts.after_steps or E.AFTER_STEPS) or nil
  r.extra_muscles = opts.extra and E.plain(opts.extra) or nil
  r.duration_s = opts.duration or 10
  -- a "stride" made of contact flickers during a fall is no stride
  local T = r.metrics.stride_time_s
  if T and (T < E.MIN_STRIDE_S or not ((r.metrics.v_hat_mps or 0) > 0)) then
    r.metrics_error = ("degenerate analysed stride (%.3f s, v_HAT %.2f m/s)%s"):format(T, r.metrics.v_hat_mps or 0 / 0,
      r.walked and "" or " during the fall")
    r.degenerate_metrics = r.metrics
    r.metrics = {}
    stride = nil
  end
  r.has_metrics = r.metrics.stride_time_s ~= nil
  if r.has_metrics and stride then pcall(E.write_force_length, dir .. "/force_length.csv", series, stride) end
  local okev, ev = pcall(gait.events, series)
  r.n_steps = okev and #ev.steps or 0
  r.wall_s = now() - t0
  r.out = dir
  r.frames_skipped = frames_skipped
  nms.write_json(dir .. "/summary.json", r)
  local rep = require("nms.report")
  if rep.wanted(opts.report) then rep.write_sim(dir, wsim, r, { index = opts.report_index }) end
  if opts.keep_timeseries == false then os.remove(dir .. "/timeseries.csv") end
  if opts.filmstrip then
    local st = r.has_metrics and stride or nil
    local okf, p, why = pcall(E.filmstrip, key, E.merge(opts, { springs_table = springs }), st, dir .. "/filmstrip.png")
    if okf and p then r.filmstrip = p else r.filmstrip_skipped = tostring(okf and why or p) end
  end
  return r
end

-- "walked" / "fell at 4.10 s (centre of mass below 0.50 m)" / "error: ..."
function E.status(r)
  if not r then return "no result" end
  if r.error and not r.sim_time_s then return "error: " .. tostring(r.error):match("^[^\n]*") end
  if r.walked then return ("walked %g s"):format(tonumber(("%.3f"):format(r.sim_time_s or 0))) end
  return ("fell at %s s (%s)"):format(fmtnum(r.fall_time_s, 2), tostring(r.fall_reason or "?"))
end

-- the standard printout of one configuration (nms1/2/3.lua)
function E.report(r)
  local lines = { ("%s (%s): %s, %d steps, state hash %s"):format(r.name, r.description or "", E.status(r),
    r.n_steps or 0, tostring(r.state_hash)) }
  for _, mus in ipairs({ "GAS", "SOL" }) do
    local sp = r.springs and r.springs[mus]
    if sp then
      lines[#lines + 1] = ("  %s spring: k %.0f N/mm, l0 %.4f m, on after step %d (%s)"):format(mus,
        sp.k_N_per_m / 1000, sp.l0_m, r.after_steps or 3, tostring(r.springs_source))
    end
  end
  if r.springs_note then lines[#lines + 1] = "  note: " .. r.springs_note end
  if r.frames_skipped then lines[#lines + 1] = "  " .. r.frames_skipped end
  if r.has_metrics then
    lines[#lines + 1] = gait.markdown_table(gait.compare(r.metrics, gait.paper[r.name]),
      { ours = r.name .. " (ours)", paper = r.name .. " (paper)" })
  else
    lines[#lines + 1] = "  no metrics: " .. tostring(r.metrics_error or r.error or "no complete analysed stride")
  end
  return table.concat(lines, "\n")
end

-- main of scripts/nms1.lua, nms2.lua, nms3.lua
function E.main_config(key)
  local o = E.options({ filmstrip = false })
  o.out = nms.out_dir
  local r = E.run(key, o)
  print(E.report(r))
  if r.filmstrip then print("filmstrip: " .. r.filmstrip) elseif o.filmstrip then print("filmstrip skipped: " .. tostring(r.filmstrip_skipped)) end
  print(("outputs in %s/ (%.1f s wall)"):format(nms.out_dir, r.wall_s or 0))
  return r
end

-- ---------------------------------------------------------------- the Table
-- rows of the seed's table, then the push-off timing of its Results text
E.TABLE_ROWS = {}
for _, r in ipairs(gait.ROWS) do E.TABLE_ROWS[#E.TABLE_ROWS + 1] = r end
E.TABLE_ROWS[#E.TABLE_ROWS + 1] = { key = "ankle_double_hump", name = "double hump", unit = "0/1" }
-- the ankle columns over the stance only (see nms.gait.ankle_way: the caption
-- says stance, the text says stride), each held against the same printed number
for _, r in ipairs({
  { key = "ankle_e_pos_stance_J", name = "dE+ stance", unit = "J", paper = "ankle_e_pos_J" },
  { key = "ankle_e_neg_stance_J", name = "dE- stance", unit = "J", paper = "ankle_e_neg_J" },
  { key = "ankle_e_tot_stance_J", name = "dE_tot stance", unit = "J", paper = "ankle_e_tot_J" },
  { key = "ankle_p_max_stance_W", name = "P_max stance", unit = "W", paper = "ankle_p_max_W" },
  { key = "ankle_p_min_stance_W", name = "P_min stance", unit = "W", paper = "ankle_p_min_W" },
  { key = "ankle_ppa_stance", name = "P_PA stance", unit = "-", paper = "ankle_ppa" },
}) do E.TABLE_ROWS[#E.TABLE_ROWS + 1] = r end

-- relative error of ours against the paper's value, (ours - paper) / |paper|
-- as in nms.gait.compare: "+8 %", or "-"
local function relerr(ours, paper)
  if type(ours) ~= "number" or type(paper) ~= "number" or paper == 0 then return "-" end
  return ("%+.0f %%"):format(100 * (ours - paper) / math.abs(paper))
end
E.relerr = relerr

-- E.table_markdown(results) where results = {ref = r, nms1 = r, ...} (any may be missing)
function E.table_markdown(results)
  local head = { "| measure | unit |" }
  local sep = { "|---|---|" }
  for _, c in ipairs(E.CONFIGS) do
    head[#head + 1] = (" %s ours | paper | err |"):format(c.name)
    sep[#sep + 1] = "---:|---:|---:|"
  end
  local out = { table.concat(head), table.concat(sep) }
  local st = { "| status | |" }
  for _, c in ipairs(E.CONFIGS) do
    local r = results[c.key]
    local s = "not run"
    if r then
      s = r.walked and E.status(r) or (r.fall_time_s and ("fell at %.2f s"):format(r.fall_time_s) or E.status(r))
    end
    st[#st + 1] = (" %s | walked | |"):format((s:gsub("|", "/")))
  end
  out[#out + 1] = table.concat(st)
  for _, row in ipairs(E.TABLE_ROWS) do
    local line = { ("| %s | %s |"):format(row.name, row.unit) }
    for _, c in ipairs(E.CONFIGS) do
      local r = results[c.key]
      local ours = r and r.metrics and r.metrics[row.key]
      local paper = gait.paper[c.name] and gait.paper[c.name][row.paper or row.key]
      local d = (row.key == "apo_onset_pct" or row.key == "toe_off_pct") and 1 or 2
      if row.key == "ankle_double_hump" then d = 0 end
      line[#line + 1] = (" %s | %s | %s |"):format(fmtnum(ours, d), fmtnum(paper, d), relerr(ours, paper))
    end
    out[#out + 1] = table.concat(line)
  end
  return table.concat(out, "\n") .. "\n"
end

local function csvnum(v)
  if type(v) ~= "number" then return "" end
  if v ~= v then return "nan" end
  return ("%.6g"):format(v)
end

function E.table_csv(results)
  local head = { "key", "measure", "unit" }
  for _, c in ipairs(E.CONFIGS) do head[#head + 1] = c.key .. "_ours"; head[#head + 1] = c.key .. "_paper" end
  local out = { table.concat(head, ",") }
  local function add(key, name, unit, f)
    local line = { key, name, unit }
    for _, c in ipairs(E.CONFIGS) do
      local o, p = f(c, results[c.key])
      line[#line + 1] = csvnum(o)
      line[#line + 1] = csvnum(p)
    end
    out[#out + 1] = table.concat(line, ",")
  end
  add("walked", "walked", "0/1", function(_, r) return r and (r.walked and 1 or 0) or nil, 1 end)
  add("fall_time_s", "fall time", "s", function(_, r) return r and r.fall_time_s or nil, nil end)
  for _, row in ipairs(E.TABLE_ROWS) do
    add(row.key, row.name, row.unit, function(c, r)
      return r and r.metrics and r.metrics[row.key], gait.paper[c.name] and gait.paper[c.name][row.paper or row.key]
    end)
  end
  return table.concat(out, "\n") .. "\n"
end

-- ---------------------------------------------------------------- findings
-- Tolerances of the findings (stated in findings.md)
E.FINDING_TOL = {
  metab_drop_nms3 = { 0.10, 0.30 },   -- "by max. 20 %": held when the NMS-3 drop is 10..30 %
  pmax_ratio = { 1.5, 2.1 },          -- "1.8 times higher": held when Pmax/Pmax_ref is 1.5..2.1
  ref_apo_onset_max_pct = 45,         -- NMS-ref push-off starts before 45 % (paper: 37 %)
}

-- E.findings(results) -> list of {id, text, held = bool, detail}
function E.findings(results, tol)
  tol = tol or E.FINDING_TOL
  local F = {}
  local function need(keys, fields)
    for _, k in ipairs(keys) do
      local r = results[k]
      local name = by[k] and by[k].name or k
      if not r then return false, name .. " was not run" end
      if not r.walked then return false, name .. " " .. E.status(r) end
      for _, f in ipairs(fields or {}) do
        if type(r.metrics and r.metrics[f]) ~= "number" then return false, name .. " has no " .. f end
      end
    end
    return true
  end
  local function add(id, text, ok, detail) F[#F + 1] = { id = id, text = text, held = ok and true or false, detail = detail } end
  local function m(k, f) return results[k].metrics[f] end

  -- 1. all four walk
  do
    local bad = {}
    for _, c in ipairs(E.CONFIGS) do
      local r = results[c.key]
      if not (r and r.walked) then bad[#bad + 1] = c.name .. " " .. (r and E.status(r) or "not run") end
    end
    local dur = results.ref and results.ref.duration_s
    add("all_walk", "all four configurations walk" .. (dur and (" the full %g s"):format(dur) or ""),
      #bad == 0, #bad == 0 and "NMS-ref, NMS-1, NMS-2, NMS-3 walked" or table.concat(bad, "; "))
  end
  -- 2. metabolic order
  do
    local keys = { "ref", "nms1", "nms2", "nms3" }
    local ok, why = need(keys, { "metabolic_w_per_kg" })
    local detail = why
    if ok then
      local v = {}
      for i, k in ipairs(keys) do v[i] = m(k, "metabolic_w_per_kg") end
      ok = v[1] > v[2] and v[2] > v[3] and v[3] > v[4]
      detail = ("E_metab %s > %s > %s > %s W/kg (paper 5.9 > 5.5 > 5.3 > 4.7)"):format(
        fmtnum(v[1]), fmtnum(v[2]), fmtnum(v[3]), fmtnum(v[4]))
      if not ok then detail = detail .. ": order violated" end
    end
    add("metab_order", "metabolic cost falls NMS-ref > NMS-1 > NMS-2 > NMS-3", ok, detail)
  end
  -- 3. about 20 % for NMS-3
  do
    local ok, why = need({ "ref", "nms3" }, { "metabolic_w_per_kg" })
    local detail = why
    if ok then
      local drop = 1 - m("nms3", "metabolic_w_per_kg") / m("ref", "metabolic_w_per_kg")
      ok = drop >= tol.metab_drop_nms3[1] and drop <= tol.metab_drop_nms3[2]
      detail = ("NMS-3 %.1f %% below NMS-ref (paper 20 %%; held within %.0f..%.0f %%)"):format(100 * drop,
        100 * tol.metab_drop_nms3[1], 100 * tol.metab_drop_nms3[2])
    end
    add("metab_drop_nms3", "metabolic cost of NMS-3 about 20 % below NMS-ref", ok, detail)
  end
  -- 4. Pmax of NMS-2 and NMS-3 about 1.8 x NMS-ref
  do
    local ok, why = need({ "ref", "nms2", "nms3" }, { "ankle_p_max_W" })
    local detail = why
    if ok then
      local r2 = m("nms2", "ankle_p_max_W") / m("ref", "ankle_p_max_W")
      local r3 = m("nms3", "ankle_p_max_W") / m("ref", "ankle_p_max_W")
      local lo, hi = tol.pmax_ratio[1], tol.pmax_ratio[2]
      ok = r2 >= lo and r2 <= hi and r3 >= lo and r3 <= hi
      detail = ("Pmax NMS-2 / NMS-ref %.2f, NMS-3 / NMS-ref %.2f (paper 1.83, 1.93; held within %.1f..%.1f)"):format(
        r2, r3, lo, hi)
    end
    add("pmax_ratio", "Pmax of NMS-2 and NMS-3 about 1.8 x NMS-ref", ok, detail)
  end
  -- 5. double hump
  do
    local ok, why = need({ "nms2", "nms3" }, { "ankle_double_hump" })
    local detail = why
    if ok then
      local a, b = m("nms2", "ankle_double_hump"), m("nms3", "ankle_double_hump")
      ok = a == 1 and b == 1
      detail = ("double hump: NMS-2 %s, NMS-3 %s (gait.double_hump)"):format(a == 1 and "yes" or "no", b == 1 and "yes" or "no")
    end
    add("double_hump", "a double-hump push-off in NMS-2 and NMS-3", ok, detail)
  end
  -- 6. ref push-off before 45 %
  do
    local ok, why = need({ "ref" }, { "apo_onset_pct" })
    local detail = why
    if ok then
      local on = m("ref", "apo_onset_pct")
      ok = on < tol.ref_apo_onset_max_pct
      detail = ("NMS-ref push-off starts at %.1f %% of the stride (paper 37 %%, human 45 %%)"):format(on)
    end
    add("ref_apo_early", "the NMS-ref push-off starts before 45 % of the stride", ok, detail)
  end
  return F
end

function E.findings_text(F)
  local lines = {}
  for i, f in ipairs(F) do
    lines[#lines + 1] = ("%d. %-12s %s -- %s"):format(i, f.held and "held" or "did not hold", f.text, f.detail or "")
  end
  return table.concat(lines, "\n")
end

function E.findings_markdown(F, header)
  local out = { "# The paper's findings" .. (header and (" (" .. header .. ")") or ""), "",
    "| # | finding | outcome | detail |", "|---|---|---|---|" }
  for i, f in ipairs(F) do
    out[#out + 1] = ("| %d | %s | **%s** | %s |"):format(i, f.text, f.held and "held" or "did not hold", (f.detail or ""):gsub("|", "/"))
  end
  out[#out + 1] = ""
  out[#out + 1] = ("Tolerances: NMS-3 metabolic drop %.0f..%.0f %%; Pmax ratio %.1f..%.1f; NMS-ref push-off onset < %d %%." ..
    " A finding that needs a configuration which fell did not hold."):format(100 * E.FINDING_TOL.metab_drop_nms3[1],
    100 * E.FINDING_TOL.metab_drop_nms3[2], E.FINDING_TOL.pmax_ratio[1], E.FINDING_TOL.pmax_ratio[2],
    E.FINDING_TOL.ref_apo_onset_max_pct)
  return table.concat(out, "\n") .. "\n"
end

-- ---------------------------------------------------------------- figures
local function gq(s) return "'" .. (tostring(s):gsub("'", "''")) .. "'" end -- gnuplot string
local function shq(s) return "'" .. (tostring(s):gsub("'", "'\\''")) .. "'" end -- shell word
E.shq = shq

local function run_gnuplot(out, script, dats)
  local gp = out .. ".gp"
  E.write_text(gp, "set output " .. gq(out .. ".tmp") .. "\n" .. script .. "\nunset output\n", true)
  local p = io.popen("gnuplot " .. shq(gp) .. " 2>&1")
  local msg = p:read("a")
  local ok = p:close()
  os.remove(gp)
  for _, d in ipairs(dats or {}) do os.remove(d) end
  if not ok or not file_exists(out .. ".tmp") then
    os.remove(out .. ".tmp")
    error("gnuplot failed for " .. out .. ": " .. msg, 2)
  end
  local rok, rerr = os.rename(out .. ".tmp", out)
  if not rok then os.remove(out .. ".tmp"); error("cannot rename " .. out .. ".tmp: " .. tostring(rerr), 2) end
  return out
end

local function write_dat(path, cols)
  local lines = {}
  for i = 1, #cols[1] do
    local parts = {}
    for c = 1, #cols do
      local v = cols[c][i]
      parts[c] = (type(v) == "number" and v == v) and ("%.8g"):format(v) or "NaN"
    end
    lines[#lines + 1] = table.concat(parts, " ") .. "\n"
  end
  return E.write_text(path, table.concat(lines), true)
end

E.COLOURS = { ref = "#e67e22", nms1 = "#2e86c1", nms2 = "#27ae60", nms3 = "#8e44ad" }

-- force_length.csv: GAS and SOL MTU length and force of the analysed stride
-- at the recorded resolution (columns t_s, pct, lmtu_<M>_m, F_<M>_N; the
-- stride's side), written by E.run
function E.write_force_length(path, s, stride)
  local sd, t = stride.side, s.t_s
  local i0, i1 = stride.i0, stride.i1
  local cols = { "lmtu_GAS_" .. sd .. "_m", "F_GAS_" .. sd .. "_N", "lmtu_SOL_" .. sd .. "_m", "F_SOL_" .. sd .. "_N" }
  for _, c in ipairs(cols) do if not s[c] then return nil end end
  local lines = { "t_s,pct,lmtu_GAS_m,F_GAS_N,lmtu_SOL_m,F_SOL_N" }
  local T = t[i1] - t[i0]
  for i = i0, i1 do
    lines[#lines + 1] = ("%.6f,%.4f,%.9g,%.9g,%.9g,%.9g"):format(t[i], 100 * (t[i] - t[i0]) / T,
      s[cols[1]][i], s[cols[2]][i], s[cols[3]][i], s[cols[4]][i])
  end
  return E.write_text(path, table.concat(lines, "\n") .. "\n")
end

E.gq, E.run_gnuplot, E.write_dat = gq, run_gnuplot, write_dat

-- cycle.csv (or another CSV file name) of a run as {col = list}
function E.read_cycle(dir, file)
  local plot = nms.plot_lua or require("nms.plot")
  local path = dir .. "/" .. (file or "cycle.csv")
  if not file_exists(path) then return nil end
  local csv = plot.read_csv(path)
  local t = {}
  for i, name in ipairs(csv.header) do
    local c = {}
    for k, row in ipairs(csv.rows) do c[k] = row[i] end
    t[name] = c
  end
  return t
end

-- Figure 3 / 4: panels over the gait cycle, every configuration's line over
-- the human mean +- SD band (plot.references.falisse).
--   E.plot_cycles{out=, title=, runs = {{key, label, dir, side}}, panels = {"hip","knee","ankle"} or {"ankle_power"}, mass = 80}
function E.plot_cycles(opts)
  local plot = nms.plot_lua or require("nms.plot")
  local ref = plot.references[opts.reference or "falisse"]
  local refcsv = plot.read_csv(nms.home .. "/" .. ref.file)
  local function col(csv, name)
    local i = csv.index[name]
    local out = {}
    for k, row in ipairs(csv.rows) do out[k] = row[i] end
    return out
  end
  local ylabels = { hip = "hip flexion (deg)", knee = "knee flexion (deg)", ankle = "ankle dorsiflexion (deg)",
    ankle_power = "ankle power (W/kg)" }
  local dats, lines = {}, {}
  local n = #opts.panels
  lines[#lines + 1] = ("set terminal pngcairo size %d,%d font 'DejaVu Sans,10' noenhanced"):format(opts.width or 900, opts.height or 300 * n)
  lines[#lines + 1] = ("set multiplot layout %d,1 title %s"):format(n, gq(opts.title or ""))
  lines[#lines + 1] = "set grid; set xrange [0:100]; set key outside right font ',9'"
  for pi, panel in ipairs(opts.panels) do
    local items = {}
    local rs = ref[panel]
    if rs then
      local m, s, sc = col(refcsv, rs.mean), col(refcsv, rs.sd), rs.sd_scale or 1
      local lo, hi = {}, {}
      for i = 1, #m do lo[i], hi[i] = m[i] - s[i] * sc, m[i] + s[i] * sc end
      local d = write_dat(("%s.ref%d.dat"):format(opts.out, pi), { col(refcsv, "gait_cycle_pct"), lo, hi, m })
      dats[#dats + 1] = d
      items[#items + 1] = ("%s using 1:2:3 with filledcurves fc rgb '#d5dbe3' fs solid 1.0 noborder title %s"):format(gq(d), gq("human " .. ref.label:gsub(", mean.*", "")))
      items[#items + 1] = ("%s using 1:4 with lines lw 1.5 dt 2 lc rgb '#5a6b80' notitle"):format(gq(d))
    end
    for ri, run in ipairs(opts.runs) do
      local cyc = run.cycle
      local side = run.side
      local y
      if cyc then
        if panel == "ankle_power" then
          local p = cyc["ankle_power_" .. side .. "_W"]
          if p then y = {}; for i = 1, #p do y[i] = p[i] / (opts.mass or 80) end end
        else
          local a = cyc[panel .. "_angle_" .. side .. "_deg"]
          if a then y = plot.to_clinical(panel, a) end
        end
      end
      if y then
        local d = write_dat(("%s.%d.%d.dat"):format(opts.out, pi, ri), { cyc.gait_cycle_pct, y })
        dats[#dats + 1] = d
        items[#items + 1] = ("%s using 1:2 with lines lw 2.2 lc rgb '%s' title %s"):format(gq(d),
          E.COLOURS[run.key] or "#000000", gq(run.label))
        local to = run.toe_off_pct
        if to then
          lines[#lines + 1] = ("set arrow %d from %.3f, graph 0 to %.3f, graph 1 nohead lc rgb '%s' dt 3"):format(ri, to, to,
            E.COLOURS[run.key] or "#000000")
        end
      end
    end
    lines[#lines + 1] = "set ylabel " .. gq(ylabels[panel] or panel)
    lines[#lines + 1] = "set xlabel " .. gq(pi == n and "gait cycle (% of the analysed stride; dotted: toe-off)" or "")
    if #items > 0 then lines[#lines + 1] = "plot " .. table.concat(items, ", ") end
    lines[#lines + 1] = "unset arrow"
  end
  lines[#lines + 1] = "unset multiplot"
  return run_gnuplot(opts.out, table.concat(lines, "\n"), dats)
end

-- Figure 2: force-length loops of one muscle over the analysed stride,
-- NMS-ref in orange, the spring configuration's curve and the ideal spring
-- line F = k (l - l0)+ in black; triangles at touch-down (first sample) and
-- toe-off.
--   E.plot_force_length{out=, muscle="GAS", ref={fl, toe_off_pct}, spring_run={fl, label, toe_off_pct} or nil,
--       spring={k_N_per_m, l0_m}}   (fl = E.read_cycle(dir, "force_length.csv"))
function E.plot_force_length(opts)
  local mus = opts.muscle
  local dats, items = {}, {}
  local lines = { "set terminal pngcairo size 800,550 font 'DejaVu Sans,10' noenhanced", "set grid; set key top left",
    "set title " .. gq(opts.title or (mus .. " force-length over the analysed stride")),
    "set xlabel 'MTU length (m)'", "set ylabel 'force (N)'" }
  local lmin, lmax = math.huge, -math.huge
  local function add_run(run, colour, label, idx)
    local cyc = run and run.fl
    if not cyc then return end
    local l, F = cyc["lmtu_" .. mus .. "_m"], cyc["F_" .. mus .. "_N"]
    if not (l and F) then return end
    for i = 1, #l do lmin = math.min(lmin, l[i]); lmax = math.max(lmax, l[i]) end
    local d = write_dat(("%s.%d.dat"):format(opts.out, idx), { l, F })
    dats[#dats + 1] = d
    items[#items + 1] = ("%s using 1:2 with lines lw 2.2 lc rgb '%s' title %s"):format(gq(d), colour, gq(label))
    items[#items + 1] = ("%s every ::0::0 using 1:2 with points pt 9 ps 1.6 lc rgb '%s' notitle"):format(gq(d), colour)
    local to = run.toe_off_pct
    if to then
      local k = #l
      for i = 1, #l do if cyc.pct[i] >= to - 1e-9 then k = i; break end end
      local dt = write_dat(("%s.%d.to.dat"):format(opts.out, idx), { { l[k] }, { F[k] } })
      dats[#dats + 1] = dt
      items[#items + 1] = ("%s using 1:2 with points pt 11 ps 1.6 lc rgb '%s' notitle"):format(gq(dt), colour)
    end
  end
  add_run(opts.ref, E.COLOURS.ref, "NMS-ref (MTU)", 1)
  if opts.spring_run then add_run(opts.spring_run, "#000000", opts.spring_run.label, 2) end
  if opts.spring and lmin < lmax then
    local k, l0 = opts.spring.k_N_per_m, opts.spring.l0_m
    local xs, ys = {}, {}
    for i = 0, 50 do
      local l = lmin + (lmax - lmin) * i / 50
      xs[#xs + 1] = l
      ys[#ys + 1] = l > l0 and k * (l - l0) or 0
    end
    local d = write_dat(opts.out .. ".line.dat", { xs, ys })
    dats[#dats + 1] = d
    items[#items + 1] = ("%s using 1:2 with lines lw 1.2 dt 2 lc rgb '#000000' title %s"):format(gq(d),
      gq(("spring k %.0f N/mm, l0 %.4f m"):format(k / 1000, l0)))
  end
  if #items == 0 then return nil, "no force-length data" end
  lines[#lines + 1] = "plot " .. table.concat(items, ", ")
  return run_gnuplot(opts.out, table.concat(lines, "\n"), dats)
end

-- ---------------------------------------------------------------- serialise
-- Lua source of a value: sorted keys, %.17g numbers (round-trips exactly)
local function lua_str(s) return ("%q"):format(s) end
function E.to_lua(v, indent)
  indent = indent or ""
  local t = type(v)
  if t == "number" then
    if v == math.floor(v) and math.abs(v) < 1e15 then return ("%d"):format(v) end
    return ("%.10g"):format(v)
  elseif t == "string" then return lua_str(v)
  elseif t == "boolean" then return tostring(v)
  elseif t ~= "table" then return "nil" end
  local n = #v
  local parts = {}
  if n > 0 then
    for i = 1, n do parts[i] = E.to_lua(v[i], indent .. "  ") end
    local one = "{ " .. table.concat(parts, ", ") .. " }"
    if #one < 80 then return one end
  end
  parts = {}
  for _, k in ipairs(nms.sorted_keys(v)) do
    if not (type(k) == "number" and k >= 1 and k <= n and k == math.floor(k)) then
      local key = (type(k) == "string" and k:match("^[%a_][%w_]*$")) and k or ("[" .. E.to_lua(k) .. "]")
      parts[#parts + 1] = indent .. "  " .. key .. " = " .. E.to_lua(v[k], indent .. "  ") .. ","
    end
  end
  for i = 1, n do table.insert(parts, i, indent .. "  " .. E.to_lua(v[i], indent .. "  ") .. ",") end
  if #parts == 0 then return "{}" end
  return "{\n" .. table.concat(parts, "\n") .. "\n" .. indent .. "}"
end

-- ---------------------------------------------------------------- regression
-- A regression scene (scenes/regress/<name>.lua) returns
--   { name = "nms2", runner = "experiment" (default) | "script",
--     config = "nms2",                 -- runner experiment: E.CONFIGS key
--     script = "scripts/x.lua",        -- runner script: run as a child nms process,
--                                      --   its summary.json is the result
--     run = { gains =, springs =, duration =, dt =, ... },   -- options (-D for scripts)
--     expected = { walked = bool, state_hash = "...",
--                  metrics = { name = { value, tol_rel }, ... } } }
-- A metric name is looked up in the result's metrics, then at its top level
-- (fall_time_s, sim_time_s, n_steps). |got - value| <= tol_rel * |value|
-- (an absolute tol_rel when value is 0).
E.REGRESS_DIR = "scenes/regress"
E.REGRESS_TOL = {
  default = 0.02, ankle_e_tot_J = 0.05, ankle_ppa = 0.03, ankle_p_min_W = 0.03,
  apo_onset_pct = 0.03, toe_off_pct = 0.02, fall_time_s = 0.02, n_steps = 0, ankle_double_hump = 0,
}
E.REGRESS_METRICS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct",
  "toe_off_pct", "ankle_double_hump" }

function E.regress_scenes(dir)
  dir = dir or (nms.home .. "/" .. E.REGRESS_DIR)
  local p = io.popen("ls " .. shq(dir) .. "/*.lua 2>/dev/null")
  local files = {}
  for line in p:lines() do files[#files + 1] = line end
  p:close()
  table.sort(files)
  local scenes = {}
  for _, path in ipairs(files) do
    local chunk, err = loadfile(path)
    local ok, sc = false, err
    if chunk then ok, sc = pcall(chunk) end
    if ok and type(sc) == "table" then
      sc.path = path
      sc.name = sc.name or path:match("([^/]+)%.lua$")
      scenes[#scenes + 1] = sc
    else
      scenes[#scenes + 1] = { name = path:match("([^/]+)%.lua$"), path = path, load_error = tostring(sc) }
    end
  end
  return scenes
end

-- runs a scene; returns a plain result (walked, state_hash, metrics, ...)
function E.regress_run(scene, out)
  local t0 = now()
  if scene.load_error then return { error = scene.load_error } end
  local run = scene.run or {}
  local r
  if (scene.runner or "experiment") == "experiment" then
    r = E.run(scene.config or scene.name, E.merge(run, { out = out, keep_timeseries = false,
      springs = run.springs or "paper", gains = run.gains or E.DEFAULT_GAINS }))
  elseif scene.runner == "script" then
    local args = {}
    for _, k in ipairs(nms.sorted_keys(run)) do args[#args + 1] = ("-D %s=%s"):format(k, tostring(run[k])) end
    local bin = nms.params.nms_bin or (nms.home .. "/build/nms") -- the binary under test
    local script = scene.script_path or (scene.script:sub(1, 1) == "/" and scene.script) or (nms.home .. "/" .. scene.script)
    local cmd = ("%s run %s -o %s %s > %s/log.txt 2>&1"):format(bin, shq(script), out,
      table.concat(args, " "), out)
    nms.mkdir(out)
    os.execute(cmd)
    local ok, s = pcall(nms.read_json, out .. "/summary.json")
    r = ok and E.plain(s) or { error = "script wrote no summary.json: " .. tostring(s) }
    os.remove(out .. "/timeseries.csv")
  else
    r = { error = "unknown runner " .. tostring(scene.runner) }
  end
  r.wall_s = now() - t0
  return r
end

local function value_of(r, name)
  local v = r.metrics and r.metrics[name]
  if v == nil then v = r[name] end
  if type(v) == "boolean" then v = v and 1 or 0 end
  return v
end
E.regress_value = value_of

-- E.regress_compare(scene, r) -> list of {ok, text, line}; the lines read like
--   "FAIL nms2 ankle_p_max_W: 288.1 -> 301.5 (+4.6 %, band 2 %)" (text: without
--   the "ok   "/"FAIL " prefix)
function E.regress_compare(scene, r)
  local out = {}
  local name = scene.name
  local function add(ok, text)
    out[#out + 1] = { ok = ok, text = name .. " " .. text, line = (ok and "ok   " or "FAIL ") .. name .. " " .. text }
  end
  local function g(v) return type(v) == "number" and ("%.5g"):format(v) or tostring(v) end
  if r.error and not r.state_hash then add(false, "did not run: " .. tostring(r.error)); return out end
  local ex = scene.expected or {}
  add(r.walked == ex.walked, ("walked: expected %s, got %s (%s)"):format(tostring(ex.walked), tostring(r.walked), E.status(r)))
  for _, k in ipairs(nms.sorted_keys(ex.metrics or {})) do
    local want, tol = ex.metrics[k][1], ex.metrics[k][2] or E.REGRESS_TOL.default
    local got = value_of(r, k)
    if type(got) ~= "number" then
      add(false, ("%s: %s -> missing"):format(k, g(want)))
    else
      local band = tol * math.abs(want)
      if want == 0 then band = tol end
      local ok = math.abs(got - want) <= band + 1e-12
      local rel = want ~= 0 and ("%+.1f %%"):format(100 * (got - want) / math.abs(want)) or ("%+g"):format(got - want)
      add(ok, ("%s: %s -> %s (%s, band %g %%)"):format(k, g(want), g(got), rel, 100 * tol))
    end
  end
  if ex.state_hash then
    local ok = r.state_hash == ex.state_hash
    add(ok, ("state_hash: %s -> %s%s"):format(ex.state_hash, tostring(r.state_hash),
      ok and "" or ("  (new hash to paste: state_hash = \"%s\", or run nms regress --update)"):format(tostring(r.state_hash))))
  end
  return out
end

-- the expected block measured from r, keeping the tolerances of old
function E.regress_expected(r, old)
  old = old or {}
  local ex = { walked = r.walked and true or false, state_hash = r.state_hash, metrics = {} }
  local names = {}
  if old.metrics and old.runner_script then
    -- a script scene pins its own metrics: re-measure those
    names = nms.sorted_keys(old.metrics)
  else
    if r.walked or r.has_metrics then for _, k in ipairs(E.REGRESS_METRICS) do names[#names + 1] = k end end
    if not r.walked then names[#names + 1] = "fall_time_s" end
    names[#names + 1] = "n_steps"
  end
  for _, k in ipairs(names) do
    local v = value_of(r, k)
    if type(v) == "number" then
      local tol = old.metrics and old.metrics[k] and old.metrics[k][2] or E.REGRESS_TOL[k] or E.REGRESS_TOL.default
      ex.metrics[k] = { v, tol }
    end
  end
  return ex
end

-- the four configurations as regression scenes (regress_update.lua creates
-- missing files from these)
E.REGRESS_DEFAULTS = {
  { name = "nms_ref", config = "ref" },
  { name = "nms1", config = "nms1" },
  { name = "nms2", config = "nms2" },
  { name = "nms3", config = "nms3" },
}
function E.regress_default(d, gains)
  return { name = d.name, runner = "experiment", config = d.config,
    description = by[d.config].name .. ": " .. by[d.config].text .. (d.config == "ref" and " (10 s)" or " (paper springs, 10 s)"),
    run = { gains = gains or E.DEFAULT_GAINS, springs = "paper", duration = 10 } }
end

function E.regress_scene_text(scene)
  local t = {}
  for _, k in ipairs({ "name", "description", "runner", "config", "script", "run", "expected" }) do t[k] = scene[k] end
  return ("-- Regression scene %s (%s): checked by nms regress (the project's scenes also by\n" ..
    "-- tests/lua/test_regress.lua); every metric must stay in its band {value, tol_rel} and the state\n" ..
    "-- hash must match. Re-measure after an intended change with: nms regress --update <this file>\n" ..
    "-- (or build/nms run scripts/regress_update.lua [-D only=%s])\n" ..
    "-- (the format is described in scripts/nms/experiments.lua, section regression)\n" ..
    "return %s\n"):format(scene.name, scene.description or (by[scene.config or ""] and by[scene.config].text) or "",
    scene.name, E.to_lua(t))
end

return E
