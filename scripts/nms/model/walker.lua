-- The walking scenario shared by nms_ref.lua, nms1/2/3.lua, paper.lua and
-- the optimiser: build the human, attach muscles and reflexes, run, measure
-- one stride as the seed paper does, and write the outputs.
local W = {}
local O = require("nms.options")

-- The gains NMS-ref walks with by default: the one default of the muscle
-- layer (scripts/nms/model/muscles.lua M.DEFAULT_GAINS, the place to change it):
-- the seed paper's ("seed_ref"), on Geyer's Simulink model (scenes/human.lua).
W.DEFAULT_GAINS = (nms.muscles or require("nms.model.muscles")).DEFAULT_GAINS

-- The human model every walker run builds: -D model=NAME picks another scene
-- ("human_appendix": the paper appendix's wiring, one-piece thigh, ground-
-- force load; docs/RESULTS.md "Model variants"), else "human".
function W.scene() return nms.params.model or "human" end

-- The ground law's integrations a build can ask for (ground.integration)
W.INTEGRATIONS = { implicit = true, explicit = true }

local function check_integration(v, fmt)
  if v ~= nil and not W.INTEGRATIONS[v] then error(fmt:format(tostring(v)), 0) end
  return v
end

-- The ground law's integration every walker run builds unless its options
-- or scene overrides say otherwise: -D integration=implicit|explicit, else
-- the scene's ("implicit"). The explicit one converges at a 7.8 us step
-- (docs/NUMERICS.md "Step size").
function W.integration()
  return check_integration(nms.params.integration, "-D integration=%s: must be implicit or explicit")
end

-- W.overrides{dt =, integration =, scene_overrides =} -> the scene overrides
-- a walker build loads with: scene_overrides, with dt and the ground's
-- integration (this build's, else the overrides' own, else -D integration)
-- set. For scripts that load a scene themselves (nms.load(scene, over)) and
-- should still follow -D integration and a dt option as every walker does.
function W.overrides(opts)
  opts = opts or {}
  local over = nms.merge(opts.scene_overrides or {}, { dt = opts.dt }) -- a new table: the caller's stays as it was
  local integ = check_integration(opts.integration, 'integration = %s: must be "implicit" or "explicit"')
  local given = W.integration() -- read (and checked) on every build, as any -D a run is given
  if integ == nil and not (over.ground and over.ground.integration) then integ = given end
  if integ then over = nms.merge(over, { ground = { integration = integ } }) end
  return over
end

-- W.build{gains =, muscles =, dt =, integration =, scene_overrides =} -> sim
-- integration: this build's ground integration, before the scene overrides'
-- and -D integration
function W.build(opts)
  opts = opts or {}
  local sim = nms.load(opts.scene or W.scene(), W.overrides(opts))
  nms.muscles.attach(sim, { gains = opts.gains or W.DEFAULT_GAINS, muscles = opts.muscles })
  return sim
end

-- record every ~1 ms of simulated time (every step at dt >= 1 ms), or every
-- `interval` s; with file, the CSV streams there as the run goes (closed
-- whole on an error)
function W.record(sim, file, interval)
  sim:record({ every = math.max(1, math.floor((interval or 0.001) / sim:dt() + 0.5)), file = file })
end

-- Metrics of the analysed stride (default: the paper's sixth step).
function W.measure(sim, opts)
  opts = opts or {}
  local gait = nms.gait
  local s = sim:series()
  local ok, stride = pcall(gait.stride, s, { step = opts.step or 6, side = opts.side })
  if not ok or not stride then return nil, nil, s, tostring(stride) end
  local m = gait.metrics(s, stride, { mass = sim:model().mass })
  return m, stride, s
end

-- the mean of each numeric metric over a list of metric tables (nil for none)
local function mean_metrics(list)
  if #list == 0 then return nil end
  local out = {}
  for _, m in ipairs(list) do
    for key, v in pairs(m) do if type(v) == "number" then out[key] = (out[key] or 0) + v end end
  end
  for key, v in pairs(out) do out[key] = v / #list end
  return out
end

-- The steady gait: the mean of each numeric metric over `average` strides of
-- one leg from step `from` on (steps from, from + 2, ...). Returns the mean
-- (nil when no stride was found) and how many strides went into it.
function W.measure_steady(sim, opts)
  opts = opts or {}
  local from, navg = opts.from or 14, opts.average or 10
  local found = {}
  for k = 0, navg - 1 do
    local m = W.measure(sim, { step = from + 2 * k })
    if m then found[#found + 1] = m end
  end
  return mean_metrics(found), #found
end

-- The steady gait as a cycle: the metrics of every step from `from` on
-- (both legs, `steps` of them), the smallest period in steps (1 .. max_period)
-- with which each of `keys` repeats within `tol` (default 2 %: peak powers
-- read from 1 ms samples jitter by 1-2 % from step to step) of its mean,
-- the mean over whole periods, each leg's mean and the legs' asymmetry (l - r) / |mean|.
-- A walker can settle into a cycle with unlike legs (period 2) or a longer
-- one; a mean of one leg's strides then says nothing of the other.
-- -> {period_steps = p or nil (none within tol), n = steps measured,
--     mean =, legs = {l =, r =}, asymmetry = {key = rel}, steps = {metrics...}}
W.CYCLE_KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "ankle_e_pos_J", "ankle_e_neg_J",
  "ankle_p_max_W", "ankle_p_min_W" }
function W.steady_cycle(sim, opts)
  opts = opts or {}
  local from, nsteps = opts.from or 14, opts.steps or 24
  local keys, tol, maxp = opts.keys or W.CYCLE_KEYS, opts.tol or 0.02, opts.max_period or 8
  local per, side = {}, {}
  for k = from, from + nsteps - 1 do
    local m, stride = W.measure(sim, { step = k })
    if not m then break end
    per[#per + 1], side[#side + 1] = m, stride.side
  end
  local n = #per
  local overall = mean_metrics(per)
  local period
  for p = 1, math.min(maxp, n // 2) do
    local ok = true
    for i = 1, n - p do
      for _, key in ipairs(keys) do
        local a, b, ref = per[i][key], per[i + p][key], overall[key]
        if a and b and math.abs(b - a) > tol * math.abs(ref) then ok = false end
      end
    end
    if ok then period = p; break end
  end
  local whole, by_leg = {}, { l = {}, r = {} }
  for i = 1, period and (n // period) * period or n do
    whole[i] = per[i]
    table.insert(by_leg[side[i]], per[i])
  end
  local legs = { l = mean_metrics(by_leg.l), r = mean_metrics(by_leg.r) }
  local mean = mean_metrics(whole)
  local asym = {}
  if legs.l and legs.r then
    for _, key in ipairs(keys) do
      if mean and mean[key] and mean[key] ~= 0 then asym[key] = (legs.l[key] - legs.r[key]) / math.abs(mean[key]) end
    end
  end
  return { period_steps = period, n = n, mean = mean, legs = legs, asymmetry = asym, steps = per, sides = side }
end

-- W.run{name =, gains =, muscles =, duration = 10, dt =, frames = bool,
--       step = 6, out = dir, quiet = bool, report = false (none; default: -D report),
--       timeseries = "csv" | "npy"} -> summary table
function W.run(opts)
  local dir = opts.out or nms.out_dir
  local sim = W.build(opts)
  nms.mkdir(dir)
  -- timeseries = "csv" (the default) or "npy" (binary, for large runs: docs/USAGE.md "Outputs")
  local fmt = O.choice("nms.walker.run", opts, "timeseries", { "csv", "npy" }) or "csv"
  W.record(sim, dir .. "/timeseries." .. fmt)
  if opts.frames and nms.render then
    nms.render.record(sim, { dir = dir .. "/frames", every_ms = 1000 / 30, follow = true,
      title = opts.title or nms.scenario })
  end
  -- an error or an interruption inside the run (also in a forked worker,
  -- which never reaches nms.at_exit) closes this recording whole first
  local okrun, err = pcall(sim.run, sim, opts.duration or 10)
  if not okrun then
    nms.close_recordings(true, tostring(err):match("^[^\n]*"), sim)
    error(err, 0)
  end
  local metrics, stride, series, why = W.measure(sim, opts)
  local extra = { metrics = metrics or {}, gains = nms.actuation.describe(sim:actuation()).gains }
  if stride then
    extra.analysed_stride = { t_start_s = stride.t_start_s, t_end_s = stride.t_end_s, side = stride.side }
    local cyc = nms.gait.cycle(series, stride)
    nms.gait.write_cycle_csv(dir .. "/cycle.csv", cyc)
    -- every recorded sample of the stride: what plots draw, so peaks are the true ones
    nms.gait.write_cycle_csv(dir .. "/cycle_full.csv", nms.gait.cycle(series, stride, nil, "full"))
  else
    extra.analysed_stride = nms.json.null
    extra.metrics_error = why
  end
  local summary = nms.write_outputs(sim, extra, dir, { report = opts.report })
  if opts.frames and nms.render and nms.render.video then
    nms.render.video(dir .. "/frames", { mp4 = true, fps = 30 })
  end
  return summary, sim, series, stride
end

-- The metrics table beside the paper's column `col` ("NMS-ref", "NMS-1", ...).
function W.report(summary, col)
  local gait = nms.gait
  local rows = gait.compare(summary.metrics, gait.paper[col or "NMS-ref"])
  return gait.markdown_table(rows)
end

-- The seed's cost terms. "seed": w1..w7 as printed. "tuned": the same except
-- w4 (HAT acceleration): with the seed's w4 = 2e4 our a_HAT term is 39519 for
-- NMS-ref with the seed gains, against the seed's J_cont of 45, while every
-- other term lands within 2x of the seed's column (E_CoT 181 vs 239, ACT2 4.2
-- vs 2.9, GRF_jerk 35 vs 40, T_K 23 vs 15): the seed's a_HAT must be
-- normalised differently, which the paper does not say. Following the seed's
-- own tuning rule (weights set so that the contributions of a known run match
-- the intended ones), w4 is scaled so that this run gives 45.
function W.cost_terms(weights)
  local terms = nms.cost.seed_terms()
  if weights == "tuned" or weights == nil then
    for _, t in ipairs(terms) do
      if t.name == "HAT_acc" then t.weight = 2e4 * 45 / 39519 end
    end
  elseif weights ~= "seed" then
    error("weights=" .. tostring(weights) .. ": must be seed or tuned", 2)
  end
  return terms
end

-- The early stops of the seed's optimisation: CoM below 1 m, the trunk moving
-- backwards, a joint out of its range.
W.SEED_FALL = { com_min_height = 1.0, hat_vx_min = 0, joint_ranges = true }

-- The muscles option of a configuration of the paper by name ("NMS-ref",
-- "NMS-1", "NMS-2", "NMS-3", or its key "ref", "nms1", ...); an unknown name
-- is an error naming the flag.
function W.config_muscles(name, flag)
  for _, c in ipairs(W.configs()) do
    if c.name == name or c.key == name then return c.muscles end
  end
  local names = require("nms.paper.data").NAMES
  error(("%s=%s: must be %s or %s"):format(flag or "config", tostring(name),
    table.concat(names, ", ", 1, #names - 1), names[#names]), 2)
end

-- The configurations of the paper (nms.paper.data.CONFIGS) with their muscles
-- option: {key, name, muscles = nil | {GAS = nms.muscles.spring("GAS"), ...}}
function W.configs()
  local out = {}
  for i, c in ipairs(require("nms.paper.data").CONFIGS) do
    local m
    for _, mus in ipairs(c.springs) do
      m = m or {}
      m[mus] = nms.muscles.spring(mus)
    end
    out[i] = { key = c.key, name = c.name, muscles = m }
  end
  return out
end

-- One optimiser evaluation of a gain set: a walk of `duration` s (default 10)
-- that stops early as the seed's does, scored by the seed's J. With
-- robust = true the same gains must also carry NMS-1, 2 and 3 (the paper's
-- springs after the third step): each early fall adds the seed's penalty
-- w7 (t_max - t_end)^2, so that walking all four comes first.
-- Returns J, info {walked, t_end, terms = {name = contribution}, replaced}.
function W.evaluate(gains, opts)
  opts = O.table("nms.walker.evaluate", opts)
  local duration = opts.duration or 10
  local terms = opts.terms or W.cost_terms("tuned")
  local sim = W.build({ gains = gains, dt = opts.dt, scene_overrides = { fall = W.SEED_FALL } })
  W.record(sim)
  sim:run(duration)
  local _, _, t_fall = sim:status()
  local r = nms.cost.evaluate(sim:series(), { t_max = duration, t_end = t_fall or sim:time(),
    mass = sim:model().mass, terms = terms })
  local contrib = {}
  for _, t in ipairs(r.terms) do contrib[t.name] = t.contribution end
  local J = r.J
  local info = { walked = sim:status() == "running", t_end = t_fall or sim:time(), terms = contrib }
  if opts.robust then
    info.replaced = {}
    for i, case in ipairs(W.configs()) do
      if i > 1 then
        local s2 = W.build({ gains = gains, dt = opts.dt, muscles = case.muscles,
          scene_overrides = { fall = W.SEED_FALL } })
        local rd = opts.robust_duration or duration
        s2:run(rd)
        local _, _, tf = s2:status()
        local t_end = tf or s2:time()
        J = J + 1e5 * (rd - t_end) ^ 2
        info.replaced[case.name] = t_end
      end
    end
  end
  return J, info
end

-- The ten reflex gains the seed re-optimised (Table I names, its order).
W.OPT_GAINS = { "k_phi", "G_HAMHFL", "G_GAS", "G_TA", "G_VAS", "G_SOLTA", "G_SOL", "G_HFL", "G_HAM", "G_GLU" }

-- The optimisation problem over W.OPT_GAINS from a start gain set:
-- params (name, Table I bounds, x0 = the start's value clamped into them),
-- the start's complete gain table, and full(x): the start with x over it
-- (a fresh table). start: "table1" (Table I), a name in scenes/gains or a path.
function W.gain_problem(start_name)
  local info = {}
  for _, g in ipairs(nms.reflex.info()) do info[g.name] = g end
  local start = start_name == "table1" and nms.reflex.defaults()
    or nms.reflex.resolve((nms.muscles.gains(start_name)))
  local params = {}
  for _, n in ipairs(W.OPT_GAINS) do
    local g = assert(info[n], "unknown gain " .. n)
    params[#params + 1] = { name = n, lo = g.lo, hi = g.hi, x0 = math.min(g.hi, math.max(g.lo, start[n])) }
  end
  local function full(x)
    local g = {}
    for k, v in pairs(start) do g[k] = v end
    for k, v in pairs(x or {}) do g[k] = v end
    return g
  end
  return params, start, full
end

-- Writes a gain-set file (what -D gains=<path> loads): the comment lines of
-- `header`, then the number-valued entries of `gains` at full precision.
function W.write_gains(path, gains, header)
  local nums = {}
  for k, v in pairs(gains) do if type(v) == "number" then nums[k] = v end end
  local lines = {}
  for line in (header .. "\n"):gmatch("(.-)\n") do lines[#lines + 1] = "-- " .. line end
  nms.write_file(path, table.concat(lines, "\n") .. "\nreturn "
    .. nms.serialize.encode(nums, { pretty = true, number = "%.17g" }) .. "\n")
end

return W
