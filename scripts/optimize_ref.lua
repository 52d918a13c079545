-- Re-optimises NMS-ref's ten reflex gains (the seed paper's set) with the
-- seed's cost J, starting from Table I's gains.
--   nms run scripts/optimize_ref.lua -D method=ga|cmaes -D generations=N
--       -D workers=K -D seed=S [-D population=P] [-D resume=1] [-D duration=10]
--       [-D stall=50] [-D stall_test=average|reset]
-- Writes best_gains.lua (a gain-set file: nms_ref.lua -D gains=<path>),
-- history.csv, convergence.png and summary.json (best_cost) to the output folder.
local optimize = nms.optimize
local cost = nms.cost
local W = nms.walker

local method = nms.param("method", "cmaes")
local duration = nms.param("duration", 10)
local dir = nms.out_dir
nms.mkdir(dir)

-- the ten gains of the seed (W.OPT_GAINS), bounded by Table I (finite caps where
-- it is open). Table I is where the seed started; -D start=seed_ref starts from
-- the seed's result (or any gain set: -D start=<name in scenes/gains or path>)
local params, start, full_gains = W.gain_problem(nms.param("start", "table1"))

local robust = nms.param("robust", false)
local terms = W.cost_terms(nms.param("weights", "tuned"))
local function evaluate(x)
  return W.evaluate(full_gains(x), { duration = duration, dt = nms.params.dt, robust = robust, terms = terms,
    robust_duration = nms.param("robust_duration", duration) })
end

local result = optimize({
  cost = evaluate,
  params = params,
  method = method,
  population = nms.params.population,
  generations = nms.param("generations", method == "ga" and 50 or 40),
  stall_generations = nms.param("stall", 50),
  stall_test = nms.params.stall_test,   -- nil: MATLAB's ("average"); "reset": nms's earlier rule
  workers = nms.param("workers", nms.parallel.cpu_count()),
  seed = nms.param("seed", 1),
  timeout_s = nms.param("timeout_s", 120),
  checkpoint = dir .. "/checkpoint.lua",
  resume = nms.param("resume", false),
  init = "x0",
  sigma0 = nms.param("sigma0", 0.15),
})

-- best_gains.lua: a gain-set file scenario scripts load
W.write_gains(dir .. "/best_gains.lua", full_gains(result.best_x), ("Reflex gains found by scripts/optimize_ref.lua\n" ..
  "method %s, seed %d, %d generations, %d evaluations, best J = %.6g"):format(
    method, nms.param("seed", 1), result.generations, result.evals, result.best_cost))
optimize.write_history_csv(dir .. "/history.csv", result.history)
if nms.plot and nms.plot.lines then
  pcall(nms.plot.lines, { csv = dir .. "/history.csv", out = dir .. "/convergence.png",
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
