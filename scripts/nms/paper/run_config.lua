-- nms.paper.run_config: one configuration of the paper (nms.paper.data.CONFIGS) run
-- and reported: the -D options of the experiment scripts, the run with its
-- summary.json, report page and filmstrip, its status line and printout.
-- Used by scripts/nms1/2/3.lua, paper.lua, sweep.lua, eliminate.lua, ...
--
--   local R = require("nms.paper.run_config")
--   local o = R.options()                       -- -D gains=, springs=, duration=, ...
--   local r = R.run("nms2", R.merge(o, {out = dir}))
--   -- r: summary.json as a plain table (no json.null), r.walked, r.fall_time_s,
--   --    r.metrics (empty when there is no complete analysed stride), ...
--
-- A configuration that falls is a result, never an error: R.run returns
-- walked = false with the fall time and reason; metrics are those of the
-- analysed stride when it completed before the fall, else {} with
-- metrics_error saying why.
local P = require("nms.paper.data")
local W = require("nms.model.walker")
local gait = require("nms.analysis.gait")
local SF = require("nms.paper.springs")
local ser = require("nms.output.serialize")

local E = {}

-- The gain set every script uses unless -D gains= says otherwise: the
-- walker's (nms.walker.DEFAULT_GAINS, which is nms.muscles.DEFAULT_GAINS).
E.DEFAULT_GAINS = W.DEFAULT_GAINS
E.STEADY_STRIDES = 6          -- strides averaged for the steady gait (finding 4 there too)
E.MIN_STRIDE_S = 0.4          -- shorter analysed "strides" (contact flicker in a fall) give no metrics

-- ---------------------------------------------------------------- helpers
-- a shallow merge: b's fields over a's, in a new table
function E.merge(a, b)
  local out = {}
  for k, v in pairs(a or {}) do out[k] = v end
  for k, v in pairs(b or {}) do out[k] = v end
  return out
end

local function now() return nms.parallel.now() end -- the one monotonic clock (engine/sys/sys.c)
E.now = now
E.plain = ser.plain

E.file_exists = nms.exists

-- the checked writer (nms.write_file); scratch = true: no fsync
function E.write_text(path, text, scratch)
  nms.core.write_file(path, text, not scratch)
  return path
end

local fmtnum = gait.fmt
E.fmt = fmtnum

-- ---------------------------------------------------------------- options
-- E.options(defaults) -> options from -D flags, read through nms.param (its
-- types and ranges, nms.PARAM_RANGES; no parser of its own):
--   gains=NAME (E.DEFAULT_GAINS)  springs=paper|fit  duration=20 (the steady gait needs it)  dt=
--   frames=0|1  filmstrip=0|1  step=6  after_steps=3  steady_step=14
--   k_GAS=, k_SOL= (N/mm) and l0_GAS=, l0_SOL= (m): override one spring
--   springs_json=PATH (where springs=fit looks first)  workers=N
--   basal=W/kg: a whole-body basal rate added to E_metab (0: the muscles'
--     sum, the Table's "sum E_metab"; 1.2: OpenSim's default basal rate for
--     Umberger's model, docs/MODEL.md "Metabolic cost")
function E.options(defaults)
  defaults = defaults or {}
  local p = function(name, d) return nms.param(name, d) end
  local o = {
    gains = tostring(p("gains", defaults.gains or E.DEFAULT_GAINS)),
    springs = tostring(p("springs", defaults.springs or SF.DEFAULT_SPRINGS)),
    duration = p("duration", defaults.duration or 20),
    dt = p("dt", nil),
    frames = p("frames", defaults.frames or false),
    filmstrip = p("filmstrip", defaults.filmstrip == nil and false or defaults.filmstrip),
    step = p("step", defaults.step or P.STEP),
    after_steps = p("after_steps", defaults.after_steps or P.AFTER_STEPS),
    steady_step = p("steady_step", defaults.steady_step or SF.STEADY_STEP),
    springs_json = nms.params.springs_json or SF.SPRING_FIT_JSON,
    workers = p("workers", nil),
    basal = p("basal", defaults.basal or 0),
    override = {},
  }
  if type(o.basal) ~= "number" or o.basal ~= o.basal or o.basal < 0 or o.basal > 10 then
    error(("-D basal=%s: a whole-body basal rate in W/kg, 0 to 10"):format(tostring(o.basal)), 2)
  end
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

-- ---------------------------------------------------------------- filmstrip
-- E.renderer() -> true or false, why
function E.renderer()
  local c = nms.render
  if type(c) ~= "table" or not c.filmstrip or not c.record then
    return false, "this build has no renderer (nms.render.filmstrip)"
  end
  return true
end

-- E.filmstrip(key, opts, stride, path) -> path or nil, message. Re-runs the
-- configuration (deterministic) to the end of the analysed stride and
-- renders `count` (10) evenly spaced stick figures (sim:figure()) of it side
-- by side.
function E.filmstrip(key, opts, stride, path)
  local ok, why = E.renderer()
  if not ok then return nil, why end
  if not stride then return nil, "no analysed stride" end
  local cfg = P.config(key)
  local springs = opts.springs_table or SF.springs(opts)
  local sim = W.build({ gains = opts.gains, dt = opts.dt, integration = opts.integration,
    muscles = SF.muscles(cfg, springs, opts) })
  local count = opts.filmstrip_count or 10
  local figs = {}
  local T = stride.t_end_s - stride.t_start_s
  local t_next = stride.t_start_s
  sim:run(stride.t_start_s)
  figs[1] = sim:figure()
  sim:on_step(function(s)
    if #figs < count and s:time() >= t_next + T / count - 1e-9 then
      t_next = t_next + T / count
      figs[#figs + 1] = s:figure()
    end
  end, 1)
  sim:run(math.max(0, stride.t_end_s - sim:time()))
  -- the clock in % of the analysed stride, and the key at the bottom
  for _, f in ipairs(figs) do f.clock = nms.render.stride_clock(f, stride) end
  local ok2, p = pcall(nms.render.filmstrip, figs, path, { mode = "side", height = 440, width = 160 * #figs, legend = true,
    title = cfg.name .. ": the analysed stride (step " .. tostring(stride.step or P.STEP) .. ")" })
  if not ok2 then return nil, "filmstrip: " .. tostring(p) end
  -- the figures beside it, so a page of several configurations can lay them
  -- out in rows without running them again (E.filmstrip_rows)
  local dir = path:match("^(.*)/[^/]*$") or "."
  pcall(nms.write_json, dir .. "/filmstrip_figs.json", { name = cfg.name, stride = { t_start_s = stride.t_start_s,
    t_end_s = stride.t_end_s }, figs = figs })
  return p
end

-- E.filmstrip_rows(root, keys, path) -> path or nil, why: one labelled row
-- per configuration (their analysed strides, the clock in % of each), from
-- the figures E.filmstrip saved in root/<key>/filmstrip_figs.json
function E.filmstrip_rows(root, keys, path)
  local ok, why = E.renderer()
  if not ok then return nil, why end
  local rows = {}
  for _, key in ipairs(keys) do
    local okj, j = pcall(nms.read_json, root .. "/" .. key .. "/filmstrip_figs.json")
    if okj and type(j) == "table" and type(j.figs) == "table" and #j.figs > 0 then
      rows[#rows + 1] = { label = j.name, figs = j.figs, stride = j.stride }
    end
  end
  if #rows < 2 then return nil, "fewer than two configurations have a filmstrip" end
  local n = math.huge
  for _, r in ipairs(rows) do n = math.min(n, #r.figs) end
  local okf, p = pcall(nms.render.filmstrip_rows, rows, path, { mode = "side", time = "stride", legend = true, count = n,
    title = "the analysed strides, one row a configuration" })
  if not okf then return nil, "filmstrip rows: " .. tostring(p) end
  return p
end

-- ---------------------------------------------------------------- run one
-- E.run(key, opts) -> plain summary table (never raises because the walker
-- falls; a Lua error in the engine comes back as r.error with walked = false).
--   opts: scene (default W.scene()), gains, springs / springs_table, duration, dt, integration, frames, step,
--   after_steps, extra (muscle overrides), out (folder), filmstrip,
--   keep_timeseries (true), report (report.html; default -D report),
--   report_index (a link from the report to the page of all runs)
function E.run(key, opts)
  opts = opts or {}
  local cfg = P.config(key)
  local dir = opts.out or nms.out_dir
  nms.mkdir(dir)
  local t0 = now()
  local ok_sp, springs = pcall(function() return opts.springs_table or SF.springs(opts) end)
  if not ok_sp then
    return { config = key, name = cfg.name, walked = false, error = tostring(springs), metrics = {} }
  end
  local used = {}
  for _, mus in ipairs(cfg.springs) do used[mus] = springs[mus] end
  local frames, frames_skipped = opts.frames, nil
  if frames and not E.renderer() then
    frames, frames_skipped = false, "frames: this build has no renderer (video skipped)"
  end
  local ok, summary, wsim, series, stride = pcall(W.run, {
    scene = opts.scene,
    gains = opts.gains or E.DEFAULT_GAINS,
    muscles = SF.muscles(cfg, springs, opts),
    duration = opts.duration or 10,
    dt = opts.dt,
    integration = opts.integration,
    frames = frames,
    step = opts.step or P.STEP,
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
  r.after_steps = #cfg.springs > 0 and (opts.after_steps or P.AFTER_STEPS) or nil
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
  -- a whole-body basal rate on top of the muscles' sum (opts.basal, W/kg)
  local function add_basal(m)
    if m and m.metabolic_w_per_kg and (opts.basal or 0) > 0 then
      m.metabolic_muscles_w_per_kg = m.metabolic_w_per_kg
      m.metabolic_w_per_kg = m.metabolic_w_per_kg + opts.basal
    end
  end
  add_basal(r.metrics)
  r.basal_w_per_kg = opts.basal or 0
  -- the steady gait: the mean over the steps of E.STEADY_STRIDES strides of
  -- both legs from the steady step on, whole periods of its cycle (the law's
  -- gait can settle with unlike legs: W.steady_cycle), with the period and
  -- the legs' asymmetry (nil when the run is too short or fell before)
  if r.walked and wsim then
    local nsteps = 2 * E.STEADY_STRIDES
    local oks, c = pcall(W.steady_cycle, wsim, { from = opts.steady_step or SF.STEADY_STEP, steps = nsteps })
    if oks and c and c.n == nsteps then
      r.steady, r.steady_strides = c.mean, E.STEADY_STRIDES
      r.steady_period_steps, r.steady_asymmetry = c.period_steps, c.asymmetry
    end
    add_basal(r.steady)
  end
  if r.has_metrics and stride then pcall(E.write_force_length, dir .. "/force_length.csv", series, stride) end
  local okev, ev = pcall(gait.events, series)
  r.n_steps = okev and #ev.steps or 0
  r.wall_s = now() - t0
  r.out = dir
  r.frames_skipped = frames_skipped
  nms.write_json(dir .. "/summary.json", r)
  local rep = require("nms.output.report")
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
  if r.status == "diverged" or r.status == "interrupted" then
    return ("%s at %s s (%s)"):format(r.status, fmtnum(r.fall_time_s or r.sim_time_s, 2),
      tostring(r.fall_reason or r.interrupted or "?"))
  end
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
        sp.k_N_per_m / 1000, sp.l0_m, r.after_steps or P.AFTER_STEPS, tostring(r.springs_source))
    end
  end
  if r.springs_note then lines[#lines + 1] = "  note: " .. r.springs_note end
  if r.frames_skipped then lines[#lines + 1] = "  " .. r.frames_skipped end
  if r.has_metrics then
    lines[#lines + 1] = gait.markdown_table(gait.compare(r.metrics, P.TABLE[r.name]),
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

return E
