-- Throughput of nms.parallel.map's backends on optimiser-like evaluations,
-- and the master's own cost per evaluation (for the scaling in docs/OPTIMISATION.md).
--
--   mpirun -n N build/nms run scripts/bench_mpi.lua -D backend=mpi [-D eval=walk|null] [-D evals=K]
--   build/nms run scripts/bench_mpi.lua -D workers=K [-D eval=walk|null]      (fork backend)
--
-- eval=walk (default): K gain sets drawn around the seed's (seeded, the
-- same for every run) each walked for -D duration=2 s with the seed's cost,
-- as optimize_ref.lua evaluates; eval=null: no walk, a result of the same
-- shape ({J, info} with seven cost terms), so the time is the machinery's.
-- Prints one line:
--   bench_mpi: backend B ranks N workers W evals K wall S evals/s R
--     eval_s mean/min/max (wall, inside the child) eval_cpu_s mean/max (CPU,
--     inside the child) sim_s (mean simulated time: falls end early)
--     master_cpu_us_per_eval C
-- master_cpu is rank 0's own CPU time (os.clock: not its children's) over
-- the map, divided by K; with mpi split into handling (decoding results,
-- handing out items: what grows with the evaluations) and polling (the
-- probe-and-sleep waits: what grows with the wall time).
local P = nms.parallel
local rng = require("nms.optimisation.rng")
local W = nms.walker
local which = nms.param("eval", "walk")
local K = nms.param("evals", which == "walk" and 24 or 2000)
local duration = nms.param("duration", 2)
local backend = P.default_backend
if which ~= "walk" and which ~= "null" then error("-D eval=" .. tostring(which) .. ": must be walk or null", 0) end

local base = nms.reflex.resolve((nms.muscles.gains("seed_ref")))
local names = nms.sorted_keys(base)
local r = rng.new(7)
local items = {}
for k = 1, K do
  local g = {}
  for _, n in ipairs(names) do
    local v = base[n]
    if type(v) == "number" then v = v * (1 + 0.05 * r:normal()) end
    g[n] = v
  end
  items[k] = g
end

local function eval(g)
  local t0, c0 = P.now(), os.clock()
  local J, info
  if which == "walk" then
    J, info = W.evaluate(g, { duration = duration })
  else
    J, info = g.G_SOL or 1.0, { walked = true, t_end = 10.0,
      terms = { E_CoT = 1.5, ACT2 = 2.5, GRF_jerk = 3.5, HAT_acc = 4.5, T_K = 5.5, T_A = 6.5, fall = 0.0 } }
  end
  return { J, info, P.now() - t0, os.clock() - c0, info.t_end }
end

local c0, t0 = os.clock(), P.now()
local res, _, nf = P.map(eval, items, { workers = nms.param("workers", 1), timeout_s = 120 })
local wall, cpu = P.now() - t0, os.clock() - c0
local mean, lo, hi, cpu_mean, cpu_hi, sim_mean = 0.0, math.huge, 0.0, 0.0, 0.0, 0.0
for k = 1, K do
  local e = res[k] and res[k][3] or 0
  mean = mean + e / K
  lo, hi = math.min(lo, e), math.max(hi, e)
  local c = res[k] and res[k][4] or 0
  cpu_mean, cpu_hi = cpu_mean + c / K, math.max(cpu_hi, c)
  sim_mean = sim_mean + (res[k] and res[k][5] or 0) / K
end
local st = P.mpi_stats()
local ranks = backend == "mpi" and st.ranks or 1
local workers = backend == "mpi" and math.max(1, ranks - 1) or nms.param("workers", 1)
print(("bench_mpi: backend %s ranks %d workers %d eval %s evals %d failed %d wall %.2f s evals/s %.2f "
  .. "eval_s %.3f/%.3f/%.3f eval_cpu_s %.3f/%.3f sim_s %.2f master_cpu_us_per_eval %.0f (handling %.0f, polling %.0f)"):format(
  backend, ranks, workers, which, K, nf, wall, K / wall, mean, lo, hi, cpu_mean, cpu_hi, sim_mean, 1e6 * cpu / K,
  1e6 * st.handle_cpu_s / K, 1e6 * st.recv_cpu_s / K))
