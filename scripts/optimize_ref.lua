-- Re-optimises NMS-ref's ten reflex gains (the seed paper's set) with the
-- seed's cost J, starting from Table I's gains.
--   nms run scripts/optimize_ref.lua -D method=ga|cmaes -D generations=N
--       -D workers=K -D seed=S [-D population=P] [-D resume=1] [-D duration=10]
-- Writes best_gains.lua (a gain-set file: nms_ref.lua -D gains=<path>),
-- history.csv, convergence.png and summary.json (best_cost) to the output folder.
local optimize = nms.optimize
local cost = nms.cost
local W = nms.walker

local method = nms.param("method", "cmaes")
local duration = nms.param("duration", 10)
local dir = nms.out_dir
nms.mkdir(dir)

-- the ten gains of the seed, bounded by Table I (finite caps where it is open)
local NAMES = { "k_phi", "G_HAMHFL", "G_GAS", "G_TA", "G_VAS", "G_SOLTA", "G_SOL", "G_HFL", "G_HAM", "G_GLU" }
local info = {}
for _, g in ipairs(nms.reflex.info()) do info[g.name] = g end
-- Table I is where the seed started; -D start=seed_ref starts from the seed's result
local start = nms.param("start", "table1") == "seed_ref" and nms.reflex.resolve(nms.muscles.gains("seed_ref"))
  or nms.reflex.defaults()
local params = {}
for _, n in ipairs(NAMES) do
  local g = assert(info[n], "unknown gain " .. n)
  params[#params + 1] = { name = n, lo = g.lo, hi = g.hi, x0 = start[n] }
end

-- Cost weights. "seed": the seed's w1..w7 as printed. "tuned" (default): the
-- same, except w4 (HAT acceleration): with the seed's w4 = 2e4 our a_HAT term
-- is 39519 for NMS-ref with the seed gains, against the seed's J_cont of 45,
-- while every other term lands within 2x of the seed's column (E_CoT 181 vs
-- 239, ACT2 4.2 vs 2.9, GRF_jerk 35 vs 40, T_K 23 vs 15): the seed's a_HAT
-- must be normalised differently, which the paper does not say. Following the
-- seed's own tuning rule (weights set so that the contributions of a known
-- run match the intended ones), w4 is scaled so that run gives 45.
local weights = nms.param("weights", "tuned")
local terms = cost.seed_terms()
if weights == "tuned" then
  for _, t in ipairs(terms) do
    if t.name == "HAT_acc" then t.weight = 2e4 * 45 / 39519 end
  end
elseif weights ~= "seed" then
  error("-D weights=" .. tostring(weights) .. ": must be seed or tuned")
end

-- one evaluation: a 10 s walk that stops early as the seed's does (CoM below
-- 1 m, trunk moving backwards, a joint out of range), scored by J
local function evaluate(x)
  local gains = {}
  for k, v in pairs(start) do gains[k] = v end
  for k, v in pairs(x) do gains[k] = v end
  local sim = W.build({ gains = gains, dt = nms.params.dt,
    scene_overrides = { fall = { com_min_y = 1.0, hat_vx_min = 0, joint_ranges = true } } })
  W.record(sim)
  sim:run(duration)
  local rec = sim:series()
  local _, _, t_fall = sim:status()
  local r = cost.evaluate(rec, { t_max = duration, t_end = t_fall or sim:time(), mass = sim:model().mass, terms = terms })
  local terms = {}
  for _, t in ipairs(r.terms) do terms[t.name] = t.contribution end
  return r.J, { walked = sim:status() == "running", t_end = t_fall or sim:time(), terms = terms }
end

local result = optimize({
  cost = evaluate,
  params = params,
  method = method,
  population = nms.params.population,
  generations = nms.param("generations", method == "ga" and 50 or 40),
  stall_generations = nms.param("stall", 50),
  workers = nms.param("workers", nms.parallel.cpu_count()),
  seed = nms.param("seed", 1),
  timeout_s = nms.param("timeout_s", 120),
  checkpoint = dir .. "/checkpoint.lua",
  resume = nms.param("resume", false),
  init = "x0",
  sigma0 = nms.param("sigma0", 0.15),
})

-- best_gains.lua: a gain-set file scenario scripts load
local lines = { "-- Reflex gains found by scripts/optimize_ref.lua",
  ("-- method %s, seed %d, %d generations, %d evaluations, best J = %.6g"):format(
    method, nms.param("seed", 1), result.generations, result.evals, result.best_cost),
  "return {" }
local full = {}
for k, v in pairs(start) do full[k] = v end
for k, v in pairs(result.best_x) do full[k] = v end
for _, k in ipairs(nms.sorted_keys(full)) do
  if type(full[k]) == "number" then lines[#lines + 1] = ("  %s = %.17g,"):format(k, full[k]) end
end
lines[#lines + 1] = "}"
nms.write_file(dir .. "/best_gains.lua", table.concat(lines, "\n") .. "\n")
optimize.write_history_csv(dir .. "/history.csv", result.history)
if nms.plot_lua and nms.plot_lua.lines then
  pcall(nms.plot_lua.lines, { csv = dir .. "/history.csv", out = dir .. "/convergence.png",
    x = "gen", y = { "best", "median" }, title = "optimize_ref: " .. method, xlabel = "generation",
    ylabel = "cost J", logy = true })
end
nms.write_json(dir .. "/summary.json", {
  scenario = nms.scenario, method = method, seed = nms.param("seed", 1),
  best_cost = result.best_cost, best_x = result.best_x, generations = result.generations,
  evals = result.evals, failures = result.failures, stopped = result.stopped,
  best_info = result.best_info,
})
print(("optimize_ref: best J = %.6g after %d generations (%d evaluations, stopped: %s)"):format(
  result.best_cost, result.generations, result.evals, result.stopped))
print("gains in " .. dir .. "/best_gains.lua")
