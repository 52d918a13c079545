-- The seed's "further research": a spring-stiffness sweep that RE-OPTIMISES
-- the ten reflex gains at every stiffness (sweep.lua keeps the gains fixed).
-- All optimisations run in lockstep (nms.optimisation.optimize_many), so one
-- nms.parallel.map per generation carries every point's candidates: the
-- work is parallel over the stiffnesses and the population at once, with the
-- fork backend or, under mpirun, -D backend=mpi.
--
--   build/nms run scripts/sweep_reopt.lua [-D config=nms1|nms2|nms3]
--       [-D points=3] [-D lo=0.5] [-D hi=2] [-D method=ga|cmaes]
--       [-D population=P] [-D generations=G] [-D duration=10] [-D start=NAME]
--       [-D seed=1] [-D workers=K] [-D resume=1]
--   mpirun -n N build/nms run scripts/sweep_reopt.lua -D backend=mpi ...
--
-- config: which spring is scaled (nms1: GAS, nms2: SOL, nms3: both by the
-- same factor); factors lo..hi geometric around the paper's k. Each point's
-- cost is the seed's J of a `duration` s walk of that configuration (the
-- springs engage after the third step as in the paper), the optimiser starts
-- from -D start (default: the walker's default gain set; the GA, the default,
-- has the start in its first population, so a point never ends worse).
-- Writes to the output folder: sweep_reopt.csv (per point: k, J and walked
-- with the start gains and with the point's optimised gains, metabolic cost
-- and Pmax of both), sweep_reopt.json, sweep_reopt.png (J against k, fixed
-- vs re-optimised gains), points/<i>/checkpoint.lua and
-- best_gains.lua per point.
local many = require("nms.optimisation.optimize_many")
local W = nms.walker
local gait = nms.gait
local P = nms.parallel

local config = nms.param("config", "nms1")
local MUS = ({ nms1 = { "GAS" }, nms2 = { "SOL" }, nms3 = { "GAS", "SOL" } })[config]
if not MUS then error("-D config=" .. tostring(config) .. ": must be nms1, nms2 or nms3", 0) end
local npts = nms.param("points", 3)
local lo, hi = nms.param("lo", 0.5), nms.param("hi", 2)
if not (math.type(npts) == "integer" and npts >= 1) then error("-D points: must be an integer >= 1", 0) end
if not (lo > 0 and hi >= lo) then error("-D lo, -D hi: need 0 < lo <= hi", 0) end
local method = nms.param("method", "ga")
local duration = nms.param("duration", 10)
local seed = nms.param("seed", 1)
local dir = nms.out_dir
nms.mkdir(dir)

local start_name = nms.param("start", W.DEFAULT_GAINS)
local params, start, full_gains = W.gain_problem(start_name)
local terms = W.cost_terms(nms.param("weights", "tuned"))
local SP = nms.muscles.spring
local base = gait.paper_springs

local factors, points = {}, {}
for i = 1, npts do
  factors[i] = npts == 1 and 1 or lo * (hi / lo) ^ ((i - 1) / (npts - 1))
  local muscles, k = {}, {}
  for _, m in ipairs(MUS) do
    k[m] = base[m].k_N_per_m * factors[i]
    muscles[m] = SP(m, k[m], base[m].l0_m)
  end
  points[i] = { factor = factors[i], k = k, muscles = muscles }
end


-- the seed's J for one walk of this point's configuration (as W.evaluate
-- does for NMS-ref: the seed's early stops, fall penalty in J)
local function walk(pt, gains, measure)
  local sim = W.build({ gains = gains, dt = nms.params.dt, muscles = pt.muscles,
    scene_overrides = { fall = W.SEED_FALL } })
  W.record(sim)
  sim:run(duration)
  local _, _, t_fall = sim:status()
  local r = nms.cost.evaluate(sim:series(), { t_max = duration, t_end = t_fall or sim:time(),
    mass = sim:model().mass, terms = terms })
  local out = { walked = sim:status() == "running", t_end = t_fall or sim:time() }
  if measure then
    local m = W.measure(sim)
    if m then out.metabolic_w_per_kg, out.ankle_p_max_W, out.v_hat_mps = m.metabolic_w_per_kg, m.ankle_p_max_W, m.v_hat_mps end
  end
  return r.J, out
end

local specs = {}
for i, pt in ipairs(points) do
  local pdir = ("%s/points/%d"):format(dir, i)
  nms.mkdir(pdir)
  specs[i] = {
    cost = function(x) return walk(pt, full_gains(x)) end,
    params = params, method = method, seed = seed,
    population = nms.params.population,
    generations = nms.param("generations", 10),
    stall_generations = nms.param("stall", 50),
    init = "x0", sigma0 = nms.param("sigma0", 0.15),
    checkpoint = pdir .. "/checkpoint.lua", resume = nms.param("resume", false),
    log = function(_, line) io.stderr:write(("point %d (x%.2f): %s\n"):format(i, pt.factor, line)) end,
  }
end
local t0 = P.now()
local results, rounds = many.run(specs, { workers = nms.param("workers", P.cpu_count()),
  timeout_s = nms.param("timeout_s", 60 + 20 * duration) })

-- every point with its start gains and its optimised gains, measured
local checks = {}
for i = 1, npts do
  checks[#checks + 1] = { i = i, which = "start" }
  checks[#checks + 1] = { i = i, which = "reopt" }
end
local cres, cerr = P.map(function(c)
  local x = c.which == "reopt" and results[c.i].best_x or nil
  local J, o = walk(points[c.i], full_gains(x), true)
  o.J = J
  return o
end, checks, { workers = nms.param("workers", P.cpu_count()), timeout_s = 60 + 20 * duration })

local rows = {}
local head = "point,factor,k_GAS_Nmm,k_SOL_Nmm,J_start,walked_start,t_end_start,E_metab_start,Pmax_start,"
  .. "J_reopt,walked_reopt,t_end_reopt,E_metab_reopt,Pmax_reopt,evals,generations"
local lines = { head }
local function num(v) return type(v) == "number" and ("%.6g"):format(v) or "" end
for i, pt in ipairs(points) do
  local s = type(cres[2 * i - 1]) == "table" and cres[2 * i - 1] or { error = cerr[2 * i - 1] }
  local r = type(cres[2 * i]) == "table" and cres[2 * i] or { error = cerr[2 * i] }
  local res = results[i]
  rows[i] = { factor = pt.factor, k_N_per_m = pt.k, start = s, reopt = r, best_x = res.best_x,
    best_cost = res.best_cost, evals = res.evals, generations = res.generations, stopped = res.stopped }
  lines[#lines + 1] = table.concat({ i, num(pt.factor), num(pt.k.GAS and pt.k.GAS / 1000 or base.GAS.k_N_per_m / 1000),
    num(pt.k.SOL and pt.k.SOL / 1000 or base.SOL.k_N_per_m / 1000), num(s.J), s.walked and 1 or 0, num(s.t_end),
    num(s.metabolic_w_per_kg), num(s.ankle_p_max_W), num(r.J), r.walked and 1 or 0, num(r.t_end),
    num(r.metabolic_w_per_kg), num(r.ankle_p_max_W), res.evals, res.generations }, ",")
  W.write_gains(("%s/points/%d/best_gains.lua"):format(dir, i), full_gains(res.best_x),
    ("Reflex gains re-optimised by scripts/sweep_reopt.lua\n%s x%.3f, J = %.6g"):format(config, pt.factor, res.best_cost))
end
nms.write_file(dir .. "/sweep_reopt.csv", table.concat(lines, "\n") .. "\n")
nms.write_json(dir .. "/sweep_reopt.json", { config = config, springs = MUS, start = start_name, method = method,
  duration_s = duration, seed = seed, rounds = rounds, wall_s = P.now() - t0, points = rows })

print(("sweep_reopt: %s, %d points x%.2f..x%.2f, %s from %s, %d rounds, %.0f s"):format(config, npts, lo, hi, method,
  start_name, rounds, P.now() - t0))
print("point  factor  J start (walked)      J reopt (walked)      E_metab start/reopt  evals")
for i, row in ipairs(rows) do
  print(("%5d  %6.2f  %10.4g (%-5s)  %10.4g (%-5s)  %6s / %6s       %d"):format(i, row.factor, row.start.J or 0 / 0,
    tostring(row.start.walked), row.reopt.J or 0 / 0, tostring(row.reopt.walked),
    row.start.metabolic_w_per_kg and ("%.2f"):format(row.start.metabolic_w_per_kg) or "-",
    row.reopt.metabolic_w_per_kg and ("%.2f"):format(row.reopt.metabolic_w_per_kg) or "-", row.evals))
end

if nms.plot and nms.plot.lines then
  local kcol = config == "nms2" and "k_SOL_Nmm" or "k_GAS_Nmm"
  local ok, err = pcall(nms.plot.lines, { csv = dir .. "/sweep_reopt.csv", out = dir .. "/sweep_reopt.png",
    x = kcol, y = { "J_start", "J_reopt" },
    labels = { "J, gains fixed (" .. start_name .. ")", "J, gains re-optimised at each k" },
    title = ("%s: stiffness sweep with re-optimised gains (%s, %g s walks)"):format(config, method, duration),
    xlabel = kcol:gsub("_Nmm", " (N/mm)"), ylabel = "cost J", logy = true })
  if not ok then print("sweep_reopt: no plot: " .. tostring(err)) end
end
-- a check walk that could not be run (an error, a crash, a timeout) is not
-- a result: exit 1 naming it, after the outputs are written
local cnames = {}
for j, c in ipairs(checks) do cnames[j] = ("point %d %s"):format(c.i, c.which) end
nms.fail_parts("sweep_reopt", cerr, #checks, cnames)
