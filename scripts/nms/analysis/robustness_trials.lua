-- nms.analysis.robustness_trials: what do the springs cost in robustness? (issue 27)
--
-- For each gain set and each configuration of the paper (nms.paper.data.CONFIGS:
-- NMS-ref, NMS-1, NMS-2, NMS-3) one steady-gait warm-up is run in this
-- process; every trial forks from a snapshot of it (nms.parallel.map), so a
-- trial costs only the perturbation and the time it is judged over. Measured,
-- each by bisection to a stated resolution:
--   push_fwd / push_bwd  the largest survivable forward / backward impulse on
--                        the trunk (HAT centre of mass, half-sine of `width` s)
--                        at `phases` phases of `strides` steady strides
--                        (phase 0 = left heel strike); survived = still
--                        walking `hold` s after the push began
--   step_up / step_down  the largest step (m) walked for `walk_m` m past it
--   slope_up / slope_down the steepest grade (rise / run) walked `walk_m` m
--   belt_fast / belt_slow the largest sudden belt-speed change (m/s) held
--                        from a left heel strike: + the surface moves faster
--                        towards -x (a treadmill speeding up: the feet are
--                        pulled back), - slower / towards +x; survived = still
--                        walking `hold` s later
-- Each (gain set, configuration, measure, stride, phase) is one job that does
-- its own bisection in sequence, so the results do not depend on how the jobs
-- are spread over workers: bit-identical for any worker count.
--
--   local RB = require("nms.analysis.robustness_trials")
--   local o = RB.options()                -- the -D flags, checked
--   local res = RB.run(o)                 -- the study (a plain table)
--   -- written out by nms.output.robustness_report (robustness.csv / .md / .json / <gains>_<config>.svg)
local P = require("nms.paper.data")
local W = require("nms.model.walker")
local SF = require("nms.paper.springs")
local gait = require("nms.analysis.gait")

local M = {}

-- ---------------------------------------------------------------- options
-- name, default, lo, hi, integer?, what (the docs and the -D help)
M.OPTIONS = {
  { "warmup", 8, 2, 1000, false, "s of walking before the first measured stride (the springs engage after step 3)" },
  { "strides", 3, 1, 100, true, "steady strides the pushes are spread over" },
  { "phases", 10, 1, 100, true, "phases per stride (phase 0 = left heel strike)" },
  { "width", 0.1, 0.001, 2, false, "s, the push's half-sine duration" },
  { "hold", 4, 0.1, 100, false, "s: survived = still walking this long after the perturbation began" },
  { "push_max", 100, 0.01, 1e4, false, "N s, the top of the impulse bracket" },
  { "push_tol", 2, 1e-6, 1e4, false, "N s, the impulse resolution (bracket width at the end)" },
  { "step_max", 0.2, 1e-4, 2, false, "m, the top of the step bracket" },
  { "step_tol", 0.005, 1e-6, 1, false, "m, the step resolution" },
  { "slope_max", 0.5, 1e-4, 5, false, "the top of the grade bracket (rise / run)" },
  { "slope_tol", 0.01, 1e-6, 1, false, "grade resolution" },
  { "belt_max", 2, 1e-4, 20, false, "m/s, the top of the belt-change bracket" },
  { "belt_tol", 0.05, 1e-6, 10, false, "m/s, the belt-change resolution" },
  { "walk_m", 4, 0.1, 100, false, "m walked past a step / onto a slope to count as walked" },
  { "edge_m", 1.0, 0, 10, false, "m ahead of the HAT at the left heel strike where the step or slope starts" },
}
M.MEASURES = {
  { key = "push_fwd", name = "forward push", unit = "N s", kind = "push", sign = 1 },
  { key = "push_bwd", name = "backward push", unit = "N s", kind = "push", sign = -1 },
  { key = "step_up", name = "step up", unit = "m", kind = "step", sign = 1 },
  { key = "step_down", name = "step down", unit = "m", kind = "step", sign = -1 },
  { key = "slope_up", name = "uphill grade", unit = "-", kind = "slope", sign = 1 },
  { key = "slope_down", name = "downhill grade", unit = "-", kind = "slope", sign = -1 },
  { key = "belt_fast", name = "belt speed-up", unit = "m/s", kind = "belt", sign = 1 },
  { key = "belt_slow", name = "belt slow-down", unit = "m/s", kind = "belt", sign = -1 },
}
local MEASURE = {}
for _, m in ipairs(M.MEASURES) do MEASURE[m.key] = m end
M.MEASURE_BY_KEY = MEASURE

-- Human reference values, with their sources (docs/ROBUSTNESS.md cites them).
-- Each is a lower bound on what healthy young adults recover from (they were
-- not pushed to failure), normalised to the model's 80 kg where a body-weight
-- fraction is given.
M.LITERATURE = {
  { measure = "push_fwd", value = 0.16 * 80 * 9.81 * 0.15, phases_pct = { 10, 60 },
    text = "pelvis push of 16 % body weight for 150 ms at toe-off, recovered by all",
    cite = "Vlutters, van Asseldonk, van der Kooij 2016, J Exp Biol 219:1514-1523 (treadmill 0.63 and 1.25 m/s)" },
  { measure = "push_bwd", value = 0.16 * 80 * 9.81 * 0.15, phases_pct = { 10, 60 },
    text = "pelvis pull of 16 % body weight for 150 ms at toe-off, recovered by all",
    cite = "Vlutters, van Asseldonk, van der Kooij 2016, J Exp Biol 219:1514-1523" },
}

local function check_num(name, v, lo, hi, int)
  if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then
    error(("-D %s=%s: must be a finite number"):format(name, tostring(v)), 0)
  end
  if v < lo or v > hi then
    error(("-D %s=%s: must be in [%.10g, %.10g]"):format(name, tostring(v), lo, hi), 0)
  end
  if int and v ~= math.floor(v) then error(("-D %s=%s: must be an integer"):format(name, tostring(v)), 0) end
  return int and math.tointeger(v) or v
end

local function split_list(s)
  local out = {}
  for w in tostring(s):gmatch("[^,%s]+") do out[#out + 1] = w end
  return out
end

-- the measure keys of -D measures=push,step,... (kinds or keys)
local function measures_of(s)
  local want, out = {}, {}
  for _, w in ipairs(split_list(s)) do
    local ok = false
    for _, m in ipairs(M.MEASURES) do
      if m.key == w or m.kind == w then want[m.key] = true; ok = true end
    end
    if not ok then
      error(("-D measures=%s: unknown measure '%s' (push, step, slope, belt or one of %s)"):format(s, w,
        table.concat((function() local t = {} for _, m in ipairs(M.MEASURES) do t[#t + 1] = m.key end return t end)(), ", ")), 0)
    end
  end
  for _, m in ipairs(M.MEASURES) do if want[m.key] then out[#out + 1] = m.key end end
  return out
end

local file_exists = nms.exists

-- the gain sets: names in scenes/gains or paths, plus seed*/best_gains.lua of
-- a findings_seeds.lua output folder (-D seeds_dir=)
local function gain_sets_of(list, seeds_dir)
  local out = {}
  for _, g in ipairs(split_list(list)) do
    local ok, err = pcall(nms.muscles.gains, g)
    if not ok then error(("-D gains=%s: %s"):format(g, tostring(err):gsub("^.-:%d+: ", "")), 0) end
    out[#out + 1] = g
  end
  if seeds_dir then
    local n = 0
    for k = 1, 1000 do
      local p = ("%s/seed%d/best_gains.lua"):format(seeds_dir, k)
      if file_exists(p) then out[#out + 1] = p; n = n + 1 end
    end
    if n == 0 then error(("-D seeds_dir=%s: no seed<k>/best_gains.lua there (scripts/findings_seeds.lua writes them)"):format(seeds_dir), 0) end
  end
  if #out == 0 then error("-D gains: no gain set given", 0) end
  return out
end

-- M.options(defaults) -> the study's options from the -D flags (defaults
-- override M.OPTIONS' defaults; the test uses small ones). Bad input is an
-- error naming the flag.
function M.options(defaults)
  defaults = defaults or {}
  local o = {}
  for _, spec in ipairs(M.OPTIONS) do
    local name, d, lo, hi, int = spec[1], spec[2], spec[3], spec[4], spec[5]
    if defaults[name] ~= nil then d = defaults[name] end
    local v = nms.params[name]
    if v == nil then v = d end
    if type(v) == "string" then v = tonumber(v) or v end
    o[name] = check_num(name, v, lo, hi, int)
  end
  for _, t in ipairs({ { "push_tol", "push_max" }, { "step_tol", "step_max" }, { "slope_tol", "slope_max" },
    { "belt_tol", "belt_max" } }) do
    if o[t[1]] >= o[t[2]] then
      error(("-D %s=%g: must be below -D %s=%g"):format(t[1], o[t[1]], t[2], o[t[2]]), 0)
    end
  end
  local cfgs = nms.params.configs or defaults.configs or "ref,nms1,nms2,nms3"
  o.configs = {}
  for _, k in ipairs(split_list(cfgs)) do
    local c = P.find(k)
    if not c then
      error(("-D configs=%s: unknown configuration '%s' (ref, nms1, nms2, nms3 or NMS-ref, NMS-1, NMS-2, NMS-3)"):format(
        cfgs, k), 0)
    end
    o.configs[#o.configs + 1] = c.key
  end
  if #o.configs == 0 then error("-D configs: no configuration given", 0) end
  o.measures = measures_of(nms.params.measures or defaults.measures or "push,step,slope,belt")
  o.gain_sets = gain_sets_of(nms.params.gains or defaults.gains or W.DEFAULT_GAINS,
    nms.params.seeds_dir or defaults.seeds_dir)
  local w = nms.params.workers or defaults.workers or nms.parallel.cpu_count()
  o.workers = check_num("workers", type(w) == "string" and (tonumber(w) or w) or w, 1, 1024, true)
  o.springs = nms.params.springs or defaults.springs or "paper"
  if o.springs ~= "paper" and o.springs ~= "fit" then
    error(("-D springs=%s: must be paper or fit"):format(tostring(o.springs)), 0)
  end
  return o
end

-- ---------------------------------------------------------------- warm-up
local function steps_of(sim, t) return math.floor(t / sim:dt() + 0.5) end
local function run_to_step(sim, n)
  local cur = steps_of(sim, sim:time())
  if n > cur then sim:run((n - cur) * sim:dt()) end
end

local function build(o, gains, key, springs)
  return W.build({ gains = gains, muscles = SF.muscles(P.config(key), springs, {}) })
end

-- left heel strikes after t0 in a recorded probe run
local function heel_strikes(o, gains, key, springs)
  local sim = build(o, gains, key, springs)
  sim:record({ every = math.max(1, math.floor(0.001 / sim:dt() + 0.5)) })
  local T = o.warmup + 1.6 * (o.strides + 1) + 0.5
  sim:run(T)
  local st, why, t = sim:status()
  if st ~= "running" then return nil, ("fell during the warm-up at %.2f s: %s"):format(t, tostring(why)) end
  local ev = gait.events(sim:series(), "l")
  local hs = {}
  for _, ts in ipairs(ev.heel_strike_s) do
    if ts >= o.warmup and #hs < o.strides + 1 then hs[#hs + 1] = ts end
  end
  if #hs < o.strides + 1 then
    return nil, ("only %d left heel strikes after %.1f s in %.1f s"):format(#hs, o.warmup, T)
  end
  return hs
end

-- M.warm(o, gains, key, springs) -> ctx: the sim and its snapshots at every
-- push time (stride k, phase p) and at the first left heel strike; or
-- ctx.error when the configuration does not reach a steady gait
function M.warm(o, gains, key, springs)
  local ctx = { gains = gains, key = key, name = P.config(key).name }
  local hs, err = heel_strikes(o, gains, key, springs)
  if not hs then ctx.error = err; return ctx end
  local sim = build(o, gains, key, springs)
  ctx.sim = sim
  ctx.dt = sim:dt()
  ctx.base_belt = sim:model().belt_speed or 0
  ctx.heel_strikes_s = hs
  ctx.stride_s = {}
  local marks = {}
  for k = 1, o.strides do
    ctx.stride_s[k] = hs[k + 1] - hs[k]
    for p = 0, o.phases - 1 do
      local n = steps_of(sim, hs[k] + p / o.phases * (hs[k + 1] - hs[k]))
      marks[#marks + 1] = { k = k, p = p, n = n }
    end
  end
  table.sort(marks, function(a, b) if a.n ~= b.n then return a.n < b.n end return a.k < b.k end)
  ctx.snap, ctx.t = {}, {}
  for k = 1, o.strides do ctx.snap[k], ctx.t[k] = {}, {} end
  for _, mk in ipairs(marks) do
    run_to_step(sim, mk.n)
    ctx.snap[mk.k][mk.p] = sim:save()
    ctx.t[mk.k][mk.p + 1] = sim:time()
  end
  if sim:status() ~= "running" then ctx.error = "fell in the replayed warm-up (not deterministic?)" end
  return ctx
end

-- ---------------------------------------------------------------- trials
-- one trial of measure m at value v from (stride k, phase p): survived?, why, t
function M.trial(o, ctx, mkey, v, k, p)
  local m = MEASURE[mkey]
  local sim = ctx.sim
  sim:restore(ctx.snap[k or 1][p or 0])
  local t0 = sim:time()
  if m.kind == "push" then
    local F = v / (2 * o.width / math.pi) -- half-sine: impulse = 2 F T / pi
    sim:push({ segment = "hat", force = { m.sign * F, 0 }, start = t0, duration = o.width, profile = "half_sine" })
    sim:run(o.hold)
  elseif m.kind == "belt" then
    sim:set_belt_speed(ctx.base_belt + m.sign * v)
    sim:run(o.hold)
  else
    local x0 = sim:segment("hat").x + o.edge_m
    -- 100 m of it (the trial walks walk_m past the edge; a profile stays
    -- within sim:set_ground's +-1000 m)
    local prof = m.kind == "step" and nms.perturb.slope(x0, 0, 100, m.sign * v)
      or nms.perturb.slope(x0, m.sign * v, 100)
    sim:set_ground(prof)
    -- walk until the HAT is walk_m past the edge; slower than 0.3 m/s on
    -- average is "did not get there"
    local t_lim = t0 + (o.edge_m + o.walk_m) / 0.3
    while sim:status() == "running" and sim:segment("hat").x < x0 + o.walk_m do
      if sim:time() >= t_lim then
        return false, ("did not walk %.1f m in %.1f s"):format(o.walk_m, t_lim - t0), sim:time()
      end
      sim:run(0.05)
    end
  end
  local st, why, t = sim:status()
  return st == "running", why, t
end

-- bisection on [0, max] to tol: the top first (an open bracket if survived)
function M.bisect(fn, max, tol)
  local rec = {}
  local ok, why, t = fn(max)
  rec[1] = { v = max, survived = ok }
  if ok then return { survived = max, fell = nil, open = true, trials = rec } end
  local lo, hi, fall = 0, max, { why = why, t = t }
  while hi - lo > tol do
    local mid = (lo + hi) / 2
    ok, why, t = fn(mid)
    rec[#rec + 1] = { v = mid, survived = ok }
    if ok then lo = mid else hi = mid; fall = { why = why, t = t } end
  end
  return { survived = lo, fell = hi, open = false, fall_reason = fall.why, fall_time_s = fall.t, trials = rec }
end

local function range_of(o, mkey)
  local kind = MEASURE[mkey].kind
  return o[kind .. "_max"], o[kind .. "_tol"]
end

-- the jobs of one (gain set, configuration)
local function jobs_for(o, gi, key)
  local out = {}
  for _, mk in ipairs(o.measures) do
    if MEASURE[mk].kind == "push" then
      for k = 1, o.strides do
        for p = 0, o.phases - 1 do out[#out + 1] = { gi = gi, key = key, m = mk, k = k, p = p } end
      end
    else
      out[#out + 1] = { gi = gi, key = key, m = mk, k = 1, p = 0 }
    end
  end
  return out
end

-- ---------------------------------------------------------------- the study
local function stats(list)
  local v = {}
  for _, x in ipairs(list) do if type(x) == "number" then v[#v + 1] = x end end
  if #v == 0 then return nil end
  table.sort(v)
  local s = 0
  for _, x in ipairs(v) do s = s + x end
  local med = #v % 2 == 1 and v[(#v + 1) // 2] or (v[#v // 2] + v[#v // 2 + 1]) / 2
  return { min = v[1], max = v[#v], mean = s / #v, median = med, n = #v }
end
M.stats = stats

-- M.run(o) -> results: {options, runs = {{gains, key, name, error?, heel_strikes_s,
--   stride_s, push_fwd = {[k] = {[p+1] = {survived, fell, open, ...}}}, step_up = {...}, ...,
--   summary = {measure = {min, median, mean, max, n}}}}, timing}
function M.run(o)
  local t0 = nms.parallel.now()
  local springs = SF.springs({ springs = o.springs, gains = o.gain_sets[1] })
  local ctxs, runs, jobs = {}, {}, {}
  for gi, g in ipairs(o.gain_sets) do
    ctxs[gi] = {}
    for _, key in ipairs(o.configs) do
      local ctx = M.warm(o, g, key, springs)
      ctxs[gi][key] = ctx
      local r = { gains = g, key = key, name = ctx.name, error = ctx.error,
        heel_strikes_s = ctx.heel_strikes_s, stride_s = ctx.stride_s, push_t_s = ctx.t }
      runs[#runs + 1] = r
      if not ctx.error then
        for _, j in ipairs(jobs_for(o, gi, key)) do jobs[#jobs + 1] = j end
      end
    end
  end
  local t_warm = nms.parallel.now() - t0
  local res, errs = nms.parallel.map(function(j)
    local ctx = ctxs[j.gi][j.key]
    local mx, tol = range_of(o, j.m)
    local c = os.clock()
    local b = M.bisect(function(v) return M.trial(o, ctx, j.m, v, j.k, j.p) end, mx, tol)
    b.cpu_s = os.clock() - c -- timing only: taken out below, never part of the results
    return b
  end, jobs, { workers = o.workers, timeout_s = 3600, progress = "robustness" })
  for i, j in ipairs(jobs) do
    if not res[i] then error(("robustness: job %s %s %s stride %d phase %d failed: %s"):format(
      o.gain_sets[j.gi], j.key, j.m, j.k, j.p, tostring(errs[i])), 0) end
  end
  -- gather
  local by, cpu, trials = {}, 0, 0
  for _, r in ipairs(runs) do by[r.gains .. "|" .. r.key] = r end
  for i, j in ipairs(jobs) do
    local r = by[o.gain_sets[j.gi] .. "|" .. j.key]
    local b = res[i]
    b.trials_n = #b.trials
    b.trials = nil
    cpu, trials = cpu + b.cpu_s, trials + b.trials_n
    b.cpu_s = nil
    if MEASURE[j.m].kind == "push" then
      r[j.m] = r[j.m] or {}
      r[j.m][j.k] = r[j.m][j.k] or {}
      r[j.m][j.k][j.p + 1] = b
    else
      r[j.m] = b
    end
  end
  for _, r in ipairs(runs) do
    r.summary = {}
    if not r.error then
      for _, mk in ipairs(o.measures) do
        if MEASURE[mk].kind == "push" then
          local all, per_phase = {}, {}
          for p = 1, o.phases do
            local col = {}
            for k = 1, o.strides do
              local b = r[mk][k][p]
              all[#all + 1] = b.survived
              col[#col + 1] = b.survived
            end
            per_phase[p] = stats(col)
          end
          r.summary[mk] = stats(all)
          r.summary[mk].per_phase = per_phase
          -- the weakest phase (the phase whose mean over strides is lowest)
          local wp, wv = 1, math.huge
          for p = 1, o.phases do if per_phase[p].mean < wv then wp, wv = p, per_phase[p].mean end end
          r.summary[mk].weakest_phase_pct = 100 * (wp - 1) / o.phases
        else
          local b = r[mk]
          r.summary[mk] = { min = b.survived, max = b.survived, mean = b.survived, median = b.survived, n = 1,
            open = b.open }
        end
      end
    end
  end
  local wall = nms.parallel.now() - t0
  return { options = o, runs = runs, jobs = #jobs,
    timing = { wall_s = wall, warmup_wall_s = t_warm, workers = o.workers, trials = trials,
      trials_cpu_s = cpu, backend = nms.parallel.default_backend } }
end

return M
