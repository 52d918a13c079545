-- How robust are the paper's conclusions? The paper rests on ONE optimised
-- gain set. This optimises the ten reflex gains from -D seeds=10 different
-- optimiser seeds (same cost, start and budget; all runs in lockstep through
-- nms.optimisation.optimize_many, so the work is parallel over seeds and population),
-- then runs NMS-ref/1/2/3 with each gain set as paper.lua does and re-checks
-- the paper's findings (nms.paper.findings.findings) for each: a table of how
-- often each finding holds and the spread (mean, SD, min, max over the gain
-- sets whose configuration walked) of each metric.
--
--   build/nms run scripts/findings_seeds.lua [-D seeds=10] [-D method=ga|cmaes]
--       [-D population=P] [-D generations=G] [-D duration=10] [-D check_duration=10]
--       [-D robust=0|1] [-D start=NAME] [-D workers=K] [-D resume=1]
--   mpirun -n N build/nms run scripts/findings_seeds.lua -D backend=mpi ...
--
-- duration: the walk of each optimiser evaluation (the seed's J, as
-- optimize_ref.lua; robust=1 adds the NMS-1/2/3 early-fall penalties);
-- check_duration: the walks of the four configurations afterwards.
-- Writes findings_seeds.md (the two tables), findings_seeds.json, and per
-- seed seed<k>/best_gains.lua, seed<k>/checkpoint.lua, seed<k>/<config>/summary.json.
local many = require("nms.optimisation.optimize_many")
local paper = require("nms.paper.data")
local SF = require("nms.paper.springs")
local R = require("nms.paper.run_config")
local findings = require("nms.paper.findings")
local W = nms.walker
local P = nms.parallel

local nseeds = nms.param("seeds", 10)
if not (math.type(nseeds) == "integer" and nseeds >= 1) then error("-D seeds: must be an integer >= 1", 0) end
local method = nms.param("method", "ga")
local duration = nms.param("duration", 10)
local check_duration = nms.param("check_duration", 10)
local robust = nms.param("robust", false)
local workers = nms.param("workers", P.cpu_count())
local dir = nms.out_dir
nms.mkdir(dir)

local start_name = nms.param("start", "seed_ref")
local params, start, full_gains = W.gain_problem(start_name)
local terms = W.cost_terms(nms.param("weights", "tuned"))

-- 1. the optimisations, one per seed, in lockstep
local specs = {}
for s = 1, nseeds do
  local sdir = ("%s/seed%d"):format(dir, s)
  nms.mkdir(sdir)
  specs[s] = {
    cost = function(x)
      return W.evaluate(full_gains(x), { duration = duration, dt = nms.params.dt, robust = robust, terms = terms })
    end,
    params = params, method = method, seed = s, population = nms.params.population,
    generations = nms.param("generations", 10), stall_generations = nms.param("stall", 50),
    init = "x0", sigma0 = nms.param("sigma0", 0.15),
    checkpoint = sdir .. "/checkpoint.lua", resume = nms.param("resume", false),
    log = function(_, line) io.stderr:write(("seed %d: %s\n"):format(s, line)) end,
  }
end
local t0 = P.now()
local results, rounds = many.run(specs, { workers = workers, timeout_s = nms.param("timeout_s", 60 + 20 * duration) })
local t_opt = P.now() - t0
for s = 1, nseeds do
  W.write_gains(("%s/seed%d/best_gains.lua"):format(dir, s), full_gains(results[s].best_x),
    ("Reflex gains found by scripts/findings_seeds.lua\n%s, seed %d, %d evaluations, J = %.6g"):format(
      method, s, results[s].evals, results[s].best_cost))
end

-- 2. NMS-ref/1/2/3 with every gain set, in one map
local o = R.options({ duration = check_duration })
o.duration = check_duration
local springs = SF.springs(o)
local runs = {}
for s = 1, nseeds do
  for _, c in ipairs(paper.CONFIGS) do runs[#runs + 1] = { s = s, key = c.key } end
end
local rres, rerr = P.map(function(it)
  local r = R.run(it.key, R.merge(o, { gains = full_gains(results[it.s].best_x), springs_table = springs,
    out = ("%s/seed%d/%s"):format(dir, it.s, it.key), keep_timeseries = false, filmstrip = false, frames = false }))
  return { walked = r.walked, metrics = r.metrics, fall_time_s = r.fall_time_s, fall_reason = r.fall_reason,
    sim_time_s = r.sim_time_s, duration_s = r.duration_s,
    error = r.error, config = it.key }
end, runs, { workers = workers, timeout_s = 60 + 20 * check_duration })
local per_seed = {}
for j, it in ipairs(runs) do
  per_seed[it.s] = per_seed[it.s] or {}
  per_seed[it.s][it.key] = type(rres[j]) == "table" and rres[j]
    or { walked = false, metrics = {}, error = tostring(rerr[j]), config = it.key }
end

-- 3. the tables
local F = {}
for s = 1, nseeds do F[s] = findings.findings(per_seed[s]) end
local md = { ("# The paper's findings over %d gain sets"):format(nseeds), "",
  ("Each gain set: %s from `%s`, optimiser seed k = 1..%d, %s, %d evaluations each (%s walks of %g s%s); "
    .. "then NMS-ref/1/2/3 walked %g s with the paper's springs (%s). Optimisation %.0f s wall, %d rounds."):format(
    method, start_name, nseeds, nms.params.population and ("population " .. nms.params.population) or "default population",
    results[1].evals, "the seed's J on", duration, robust and ", robust: NMS-1/2/3 fall penalties" or "",
    check_duration, springs.source, t_opt, rounds), "",
  "| # | finding | held | seeds where it held |", "|---|---|---:|---|" }
local held = {}
for i, f in ipairs(F[1]) do
  local n, which = 0, {}
  for s = 1, nseeds do
    if F[s][i].held then
      n = n + 1
      which[#which + 1] = tostring(s)
    end
  end
  held[i] = { id = f.id, text = f.text, held = n, of = nseeds, seeds = which }
  md[#md + 1] = ("| %d | %s | %d / %d | %s |"):format(i, f.text, n, nseeds, #which > 0 and table.concat(which, ", ") or "-")
end
md[#md + 1] = ""
md[#md + 1] = "| config | metric | n (walked, with the metric) | mean | SD | min | max |"
md[#md + 1] = "|---|---|---:|---:|---:|---:|---:|"
local METRICS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J", "ankle_e_neg_J",
  "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct" }
local spread = {}
for _, c in ipairs(paper.CONFIGS) do
  spread[c.key] = {}
  for _, key in ipairs(METRICS) do
    local v = {}
    for s = 1, nseeds do
      local r = per_seed[s][c.key]
      local x = r.walked and r.metrics and r.metrics[key]
      if type(x) == "number" and x == x then v[#v + 1] = x end
    end
    local n, mean, sd, mn, mx = #v, 0, 0, math.huge, -math.huge
    for _, x in ipairs(v) do mean, mn, mx = mean + x / n, math.min(mn, x), math.max(mx, x) end
    for _, x in ipairs(v) do sd = sd + (x - mean) ^ 2 end
    sd = n > 1 and math.sqrt(sd / (n - 1)) or 0
    spread[c.key][key] = { n = n, mean = n > 0 and mean or nil, sd = n > 0 and sd or nil, min = n > 0 and mn or nil,
      max = n > 0 and mx or nil }
    local f = function(x) return x and ("%.3g"):format(x) or "-" end
    md[#md + 1] = ("| %s | %s | %d | %s | %s | %s | %s |"):format(c.name, key, n, f(n > 0 and mean or nil),
      f(n > 0 and sd or nil), f(n > 0 and mn or nil), f(n > 0 and mx or nil))
  end
end
local text = table.concat(md, "\n") .. "\n"
nms.write_file(dir .. "/findings_seeds.md", text)
local seeds_out = {}
for s = 1, nseeds do
  seeds_out[s] = { seed = s, best_cost = results[s].best_cost, evals = results[s].evals, best_x = results[s].best_x,
    runs = per_seed[s], findings = F[s] }
end
nms.write_json(dir .. "/findings_seeds.json", { method = method, start = start_name, duration_s = duration,
  check_duration_s = check_duration, robust = robust, held = held, spread = spread, seeds = seeds_out,
  optimise_wall_s = t_opt, rounds = rounds })
print(text)
-- a run that could not be made (an error, a crash, a timeout) is not a
-- result: exit 1 naming it, after the outputs are written
local ferr, fnames = {}, {}
for j, it in ipairs(runs) do
  ferr[j] = per_seed[it.s][it.key].error
  fnames[j] = ("seed%d/%s"):format(it.s, it.key)
end
nms.fail_parts("findings_seeds", ferr, #runs, fnames)
