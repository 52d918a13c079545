-- nms.optimize: bounded, seeded, parallel and resumable minimisation with a
-- genetic algorithm (like MATLAB's ga, which the seed paper used) or CMA-ES.
--
--   local optimize = require("nms.optimisation.optimize")
--   local r = optimize{
--     cost = function(x) return J, info end,  -- x: name -> value; J a number
--            -- or an evaluation spec: a table with :evaluate(x) -> J, info
--            -- (or a callable table). info must be plain data (numbers,
--            -- strings, booleans, tables): it travels back from the worker.
--     params = { {name = "G_SOL", lo = 0.8, hi = 1.6, x0 = 1.2}, ... },
--     method = "ga" | "cmaes",          -- default "ga"
--     population = N,                   -- ga: 200; cmaes: lambda = 4 + floor(3 ln n)
--     generations = G,                  -- ga: 100 n (MATLAB); cmaes: 100 + 150 (n+3)^2 / sqrt(lambda)
--     stall_generations = 50,           -- W: stop when the best changed by at most
--     function_tolerance = 1e-6,        --   W * this * max(1, |best|) over the last W generations
--     stall_test = "average" | "reset", -- MATLAB's rule (default) or nms's earlier one (below)
--     budget = max_evals,               -- never start a generation that would exceed it
--     target = J_stop,                  -- stop once best <= target
--     workers = K,                      -- default nms.parallel.cpu_count() (1 outside nms)
--     timeout_s = T,                    -- per evaluation; killed and penalised after T
--     backend = "fork" | "mpi",         -- nms.parallel.map's (default: -D backend, else fork)
--     map = function(fn, xs, opts) -> results, errors   -- replaces nms.parallel.map
--                                       -- (nms.optimisation.optimize_many runs several optimisations
--                                       -- through one map this way)
--     isolate = true,                   -- false: evaluate in this process (no fork)
--     fail_cost = 1e12,                 -- cost given to a failed evaluation
--     seed = S,                         -- integer; default 1
--     checkpoint = path, resume = bool, -- state after each generation; continue from it
--     log = true | false | function(row, line),   -- default true: one line on stderr
--     -- ga only:
--     elite_count = ceil(0.05 N), crossover_fraction = 0.8, tournament_size = 4,
--     crossover = "blend" | "scattered", blend_alpha = 0.25,
--     mutation_scale = 0.1, mutation_shrink = 1,  -- sigma_g = scale (1 - shrink g/G), normalised units
--     init = "uniform" | "x0",          -- "x0": N(x0, init_sigma) around x0 instead of uniform
--     init_sigma = 0.1,
--     -- cmaes only:
--     sigma0 = 0.3,                     -- initial step size in normalised units
--     tolx = 1e-12,                     -- stop when sigma * max sqrt(eig C) < tolx
--   }
--   -> { best_x = {name = value}, best_cost, best_info, generations, evals,
--        failures, history = { {gen, evals, best, median, sigma, elapsed_s}, ... },
--        stopped = "stall" | "generations" | "budget" | "target" | "tolx", method }
--
-- Both methods work in normalised coordinates u in [0, 1]^n,
-- x = lo + u (hi - lo), so one step size fits parameters of any scale.
--
-- Determinism: every random number comes from nms.rng seeded with `seed`;
-- candidates are generated before they are evaluated, results come back in
-- item order (nms.parallel.map), ties are broken by index, so the same seed
-- gives bit-identical results for any number of workers, and a run resumed
-- from a checkpoint (written after each generation, temp name + rename)
-- continues exactly as the uninterrupted run would have.
--
-- GA (after MATLAB ga's defaults): each generation the elite_count best
-- survive unchanged (their costs are kept, not re-evaluated), a fraction
-- crossover_fraction of the rest are crossover children of two tournament
-- winners ("blend", the default: BLX-alpha, each gene uniform on the parents'
-- interval widened by alpha on both sides; "scattered": each gene from
-- either parent at random, MATLAB's crossoverscattered), the rest are
-- Gaussian mutations of
-- a tournament winner with sigma shrinking linearly over `generations`
-- (MATLAB's mutationgaussian, scale and shrink). Out-of-range genes are
-- mirrored back into [0, 1]. Why blend by default: scattered crossover only
-- recombines gene values already present, so once the population has
-- converged only mutation moves it; on the 5-d sphere (population 200, seed
-- 3, the "reset" stall test) scattered stalled at max |x - x*| = 0.13 after
-- 61 generations, blend reached 7e-16 in 146 generations.
--
-- CMA-ES: Hansen's (mu/mu_w, lambda) with rank-one and rank-mu updates and
-- cumulative step-size adaptation (Hansen 2016, "The CMA Evolution Strategy:
-- A Tutorial", default parameters of its Table 1). Bounds: a sampled point
-- outside [0, 1] is mirrored back in (periodically reflected at the bounds),
-- and the mirrored point is both evaluated and used in the update, so the
-- update always describes points that were actually evaluated. The
-- eigendecomposition of C is a cyclic Jacobi iteration, done each generation.
--
-- Stall rule, stall_test = "average" (the default): MATLAB's ga since R2014a
-- (its StallTest "averageChange", which the seed's R2020b used): after
-- generation g > W (W = stall_generations) the run stops when the average
-- relative change of the best over the last W generations,
-- |best(g - W) - best(g)| / (W max(1, |best(g)|)), is <= function_tolerance
-- (MathWorks' support answer 567891 gives the formula). Improvements that
-- together stay under W * tol * |best| do not hold the run open, and one
-- larger improvement ages out of the window after W generations. The stall
-- count printed is the number of generations since the last one whose best
-- lies above best(g) (1 + W tol): the rule fires when it reaches W. With
-- stall_test = "reset" (nms's rule before, kept to re-run older results):
-- a generation resets the count when the best drops by more than
-- function_tolerance relative to the best at the last reset, a much stricter
-- test (tol |best| per step instead of W tol |best| per window).
local rng_mod = require("nms.optimisation.rng")
local ser = require("nms.output.serialize")
local O = require("nms.options")
local eigen = require("nms.optimisation.eigen")

local M = {}

local CHECKPOINT_VERSION = 1

-- ---- small helpers ------------------------------------------------------

local function parallel()
  local n = rawget(_G, "nms")
  return type(n) == "table" and n.parallel or nil
end

local function now()
  local P = parallel()
  if P and P.now then return P.now() end
  return os.time() + 0.0
end

local function median(xs)
  local s = {}
  for i = 1, #xs do s[i] = xs[i] end
  table.sort(s)
  local n = #s
  if n == 0 then return 0 / 0 end
  if n % 2 == 1 then return s[(n + 1) // 2] end
  return 0.5 * (s[n // 2] + s[n // 2 + 1])
end

-- indices 1..#costs sorted by (cost, index): a total order, no ties
local function order(costs)
  local idx = {}
  for i = 1, #costs do idx[i] = i end
  table.sort(idx, function(a, b)
    local ca, cb = costs[a], costs[b]
    if ca ~= cb then return ca < cb end
    return a < b
  end)
  return idx
end

-- periodic reflection into [0, 1]
local function mirror(v)
  if v >= 0 and v <= 1 then return v end
  v = v % 2.0
  if v > 1 then v = 2.0 - v end
  return v
end

local function fmt_duration(s)
  if s ~= s or s == math.huge then return "?" end
  s = math.floor(s + 0.5)
  if s >= 3600 then return string.format("%dh%02dm", s // 3600, (s % 3600) // 60) end
  if s >= 60 then return string.format("%dm%02ds", s // 60, s % 60) end
  return string.format("%ds", s)
end

local function copy_vec(v)
  local c = {}
  for i = 1, #v do c[i] = v[i] end
  return c
end

-- ---- dense linear algebra for CMA-ES: nms.optimisation.eigen ----------------
local eye, jacobi_eigen = eigen.eye, eigen.jacobi
M.jacobi_eigen = jacobi_eigen

-- ---- specification --------------------------------------------------------

local FN = "nms.optimize"

local function check_spec(spec)
  O.table(FN, spec, true)
  local c = spec.cost
  local fn
  if type(c) == "function" then
    fn = c
  elseif type(c) == "table" and type(c.evaluate) == "function" then
    fn = function(x) return c:evaluate(x) end
  elseif type(c) == "table" and getmetatable(c) and getmetatable(c).__call then
    fn = function(x) return c(x) end
  else
    O.fail(FN, "cost", "must be a function(x) -> J, info or a table with :evaluate(x)", c)
  end
  local ps = spec.params
  if type(ps) ~= "table" or #ps < 1 then O.fail(FN, "params", "must be a non-empty list", ps) end
  local names, seen = {}, {}
  for i, p in ipairs(ps) do
    local at = ("params[%d]"):format(i)
    if type(p) ~= "table" then O.fail(FN, at, "must be a table {name, lo, hi, x0}", p) end
    if type(p.name) ~= "string" then O.fail(FN, at .. ".name", "must be a string", p.name) end
    if seen[p.name] then O.fail(FN, at .. ".name", "must not repeat an earlier parameter's name", p.name) end
    seen[p.name] = true
    names[i] = p.name
    if not (type(p.lo) == "number" and p.lo > -math.huge and p.lo < math.huge) then
      O.fail(FN, at .. ".lo", "must be a finite number", p.lo)
    end
    if not (type(p.hi) == "number" and p.hi > p.lo and p.hi < math.huge) then
      O.fail(FN, at .. ".hi", ("must be a finite number above lo = %g"):format(p.lo), p.hi)
    end
    if p.x0 ~= nil and not (type(p.x0) == "number" and p.x0 >= p.lo and p.x0 <= p.hi) then
      O.fail(FN, at .. ".x0", ("must lie in [lo, hi] = [%g, %g] (%s)"):format(p.lo, p.hi, p.name), p.x0)
    end
  end
  local method = O.choice(FN, spec, "method", { "ga", "cmaes" }) or "ga"
  return fn, names, method
end

local function to_x(params, u)
  local x = {}
  for i, p in ipairs(params) do x[p.name] = p.lo + u[i] * (p.hi - p.lo) end
  return x
end

local function all_x0(params)
  for _, p in ipairs(params) do
    if p.x0 == nil then return nil end
  end
  local u = {}
  for i, p in ipairs(params) do u[i] = (p.x0 - p.lo) / (p.hi - p.lo) end
  return u
end

-- ---- evaluation -----------------------------------------------------------

-- evaluates a list of u vectors; returns costs, infos, list of {k, reason}
local function evaluate_batch(ctx, us)
  local xs = {}
  for k, u in ipairs(us) do xs[k] = to_x(ctx.params, u) end
  local costfn = ctx.costfn
  local wrapped = function(x)
    local J, info = costfn(x)
    return { J, info }
  end
  local P = parallel()
  local res, errs
  if ctx.map then
    res, errs = ctx.map(wrapped, xs, { workers = ctx.workers, timeout_s = ctx.timeout_s, backend = ctx.backend })
  elseif P and ctx.isolate then
    res, errs = P.map(wrapped, xs, { workers = ctx.workers, timeout_s = ctx.timeout_s, backend = ctx.backend })
  elseif P then
    res, errs = P.map(wrapped, xs, { inline = true })
  else
    res, errs = {}, {}
    for k, x in ipairs(xs) do
      local ok, r = pcall(wrapped, x)
      if ok then res[k] = r else res[k], errs[k] = false, tostring(r) end
    end
  end
  local costs, infos, failed = {}, {}, {}
  for k = 1, #xs do
    local r, why = res[k], errs[k]
    local J = type(r) == "table" and r[1] or nil
    if why == nil then
      if type(J) ~= "number" then
        why = "cost returned " .. (J == nil and "nil" or type(J)) .. ", not a number"
      elseif J ~= J or J == math.huge or J == -math.huge then
        why = "cost is " .. tostring(J)
      end
    end
    if why then
      costs[k] = ctx.fail_cost
      failed[#failed + 1] = { k, why }
    else
      costs[k] = J + 0.0
      infos[k] = r[2]
    end
  end
  return costs, infos, failed
end

-- ---- GA -------------------------------------------------------------------

local GA = {}

function GA.init(ctx, st)
  local n, N = ctx.n, ctx.population
  local r = ctx.rng
  local pop = {}
  local u0 = all_x0(ctx.params)
  local start = 1
  if u0 then
    pop[1] = u0
    start = 2
  end
  for i = start, N do
    local u = {}
    for j = 1, n do
      if ctx.spec.init == "x0" and u0 then
        u[j] = mirror(u0[j] + ctx.init_sigma * r:normal())
      else
        u[j] = r:uniform()
      end
    end
    pop[i] = u
  end
  st.ga = { pop = pop, costs = {} }
end

-- individuals without a cost
function GA.ask(_, st)
  local batch, where = {}, {}
  for i, u in ipairs(st.ga.pop) do
    if st.ga.costs[i] == nil then
      batch[#batch + 1] = u
      where[#batch] = i
    end
  end
  st.ga.where = where
  return batch
end

function GA.tell(_, st, _, costs, infos)
  -- infos are kept only for this generation (the best's goes into st)
  local gen_infos = {}
  for k, i in ipairs(st.ga.where) do
    st.ga.costs[i] = costs[k]
    gen_infos[i] = infos[k]
  end
  st.ga.where = nil
  -- the generation's costs, in population order (for median and best)
  return st.ga.pop, st.ga.costs, gen_infos
end

function GA.spread(ctx, st)
  local pop, n = st.ga.pop, ctx.n
  local s = 0.0
  for j = 1, n do
    local m, q = 0.0, 0.0
    for i = 1, #pop do m = m + pop[i][j] end
    m = m / #pop
    for i = 1, #pop do q = q + (pop[i][j] - m) ^ 2 end
    s = s + math.sqrt(q / #pop)
  end
  return s / n
end

-- next population from the current one (uses the rng)
function GA.breed(ctx, st)
  local r, n, N = ctx.rng, ctx.n, ctx.population
  local pop, costs = st.ga.pop, st.ga.costs
  local idx = order(costs)
  local rank = {}
  for k, i in ipairs(idx) do rank[i] = k end
  local function tournament()
    local best = r:int(N)
    for _ = 2, ctx.tournament_size do
      local c = r:int(N)
      if rank[c] < rank[best] then best = c end
    end
    return pop[best]
  end
  local E = ctx.elite_count
  local nxo = math.floor(ctx.crossover_fraction * (N - E) + 0.5)
  local sigma = ctx.mutation_scale * (1.0 - ctx.mutation_shrink * st.gen / ctx.generations)
  if sigma < 0 then sigma = 0.0 end
  local newpop, newcosts = {}, {}
  for k = 1, E do
    newpop[k] = pop[idx[k]]
    newcosts[k] = costs[idx[k]]
  end
  for k = E + 1, E + nxo do
    local a, b = tournament(), tournament()
    local c = {}
    if ctx.crossover == "blend" then
      local al = ctx.blend_alpha
      for j = 1, n do c[j] = mirror(a[j] + r:uniform(-al, 1 + al) * (b[j] - a[j])) end
    else
      for j = 1, n do c[j] = (r:uniform() < 0.5) and a[j] or b[j] end
    end
    newpop[k] = c
  end
  for k = E + nxo + 1, N do
    local a = tournament()
    local c = {}
    for j = 1, n do c[j] = mirror(a[j] + sigma * r:normal()) end
    newpop[k] = c
  end
  st.ga.pop, st.ga.costs = newpop, newcosts
end

-- ---- CMA-ES ---------------------------------------------------------------

local CMA = {}

-- strategy constants from n and lambda (Hansen 2016, Table 1)
local function cma_constants(n, lambda)
  local mu = lambda // 2
  local w, sw = {}, 0.0
  for i = 1, mu do
    w[i] = math.log(mu + 0.5) - math.log(i)
    sw = sw + w[i]
  end
  local sw2 = 0.0
  for i = 1, mu do
    w[i] = w[i] / sw
    sw2 = sw2 + w[i] * w[i]
  end
  local mueff = 1.0 / sw2
  local k = {
    n = n, lambda = lambda, mu = mu, w = w, mueff = mueff,
    cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n),
    cs = (mueff + 2) / (n + mueff + 5),
    c1 = 2 / ((n + 1.3) ^ 2 + mueff),
    chiN = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n)),
  }
  k.cmu = math.min(1 - k.c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ^ 2 + mueff))
  k.damps = 1 + 2 * math.max(0, math.sqrt((mueff - 1) / (n + 1)) - 1) + k.cs
  return k
end

function CMA.init(ctx, st)
  local n = ctx.n
  local m = all_x0(ctx.params)
  if not m then
    m = {}
    for i = 1, n do m[i] = 0.5 end
  end
  local z = {}
  for i = 1, n do z[i] = 0.0 end
  local D = {}
  for i = 1, n do D[i] = 1.0 end
  st.cma = { m = m, sigma = ctx.sigma0, C = eye(n), B = eye(n), D = D, pc = copy_vec(z), ps = copy_vec(z) }
end

function CMA.ask(ctx, st)
  local c, n, r = st.cma, ctx.n, ctx.rng
  local batch = {}
  for k = 1, ctx.population do
    local z = {}
    for i = 1, n do z[i] = c.D[i] * r:normal() end
    local x = {}
    for i = 1, n do
      local y = 0.0
      for j = 1, n do y = y + c.B[i][j] * z[j] end
      x[i] = mirror(c.m[i] + c.sigma * y)
    end
    batch[k] = x
  end
  return batch
end

function CMA.tell(ctx, st, batch, costs, infos)
  local c, n, K = st.cma, ctx.n, ctx.cma
  local idx = order(costs)
  local old = c.m
  local m = {}
  for i = 1, n do
    local s = 0.0
    for k = 1, K.mu do s = s + K.w[k] * batch[idx[k]][i] end
    m[i] = s
  end
  local ymean = {}
  for i = 1, n do ymean[i] = (m[i] - old[i]) / c.sigma end
  -- C^(-1/2) ymean = B D^-1 B^T ymean
  local bt = {}
  for j = 1, n do
    local s = 0.0
    for i = 1, n do s = s + c.B[i][j] * ymean[i] end
    bt[j] = s / c.D[j]
  end
  local cs, cc = K.cs, K.cc
  local fs = math.sqrt(cs * (2 - cs) * K.mueff)
  local psn = 0.0
  for i = 1, n do
    local s = 0.0
    for j = 1, n do s = s + c.B[i][j] * bt[j] end
    c.ps[i] = (1 - cs) * c.ps[i] + fs * s
    psn = psn + c.ps[i] * c.ps[i]
  end
  psn = math.sqrt(psn)
  local g = st.gen + 1 -- this generation's number
  local hsig = (psn / math.sqrt(1 - (1 - cs) ^ (2 * g)) / K.chiN < 1.4 + 2 / (n + 1)) and 1.0 or 0.0
  local fc = math.sqrt(cc * (2 - cc) * K.mueff)
  for i = 1, n do c.pc[i] = (1 - cc) * c.pc[i] + hsig * fc * ymean[i] end
  -- rank-one and rank-mu update
  local ys = {}
  for k = 1, K.mu do
    local x, y = batch[idx[k]], {}
    for i = 1, n do y[i] = (x[i] - old[i]) / c.sigma end
    ys[k] = y
  end
  local c1, cmu = K.c1, K.cmu
  local keep = 1 - c1 - cmu + (1 - hsig) * c1 * cc * (2 - cc)
  for i = 1, n do
    for j = 1, i do
      local s = 0.0
      for k = 1, K.mu do s = s + K.w[k] * ys[k][i] * ys[k][j] end
      local v = keep * c.C[i][j] + c1 * c.pc[i] * c.pc[j] + cmu * s
      c.C[i][j] = v
      c.C[j][i] = v
    end
  end
  -- step size (CSA), capped so a runaway cannot overflow
  c.sigma = c.sigma * math.exp((cs / K.damps) * (psn / K.chiN - 1))
  if c.sigma > 10 then c.sigma = 10.0 end
  c.m = m
  -- eigendecomposition for the next sampling
  local d, B = M.jacobi_eigen(c.C)
  for i = 1, n do
    if not (d[i] > 1e-300) then d[i] = 1e-300 end
    d[i] = math.sqrt(d[i])
  end
  c.B, c.D = B, d
  return batch, costs, infos
end

function CMA.spread(ctx, st)
  local c, s = st.cma, 0.0
  for i = 1, ctx.n do s = s + c.C[i][i] end
  return c.sigma * math.sqrt(s / ctx.n)
end

function CMA.tolx(ctx, st)
  local c, mx = st.cma, 0.0
  for i = 1, ctx.n do mx = math.max(mx, c.D[i]) end
  return c.sigma * mx < ctx.tolx
end

-- ---- the driver -----------------------------------------------------------

local function fingerprint(ctx)
  local f = { method = ctx.method, population = ctx.population, seed = ctx.seed, names = {}, lo = {}, hi = {} }
  for i, p in ipairs(ctx.params) do
    f.names[i], f.lo[i], f.hi[i] = p.name, p.lo, p.hi
  end
  return ser.encode(f)
end

-- the generations the best has stalled for, by ctx.stall_test (see the top);
-- the run stops when this reaches stall_generations. "reset" also moves its
-- reference, st.stall_ref; "average" reads only the history.
local function stall_count(ctx, st)
  if st.best_cost == math.huge then return 0 end
  if ctx.stall_test == "reset" then
    if st.stall_ref == math.huge or st.stall_ref - st.best_cost > ctx.ftol * math.abs(st.stall_ref) then
      st.stall_ref = st.best_cost
      return 0
    end
    return st.stall_count + 1
  end
  -- "average": the history's bests never rise; count back to the last one
  -- above the threshold (generation 0, before any, counts as above it)
  local W, h = ctx.stall_generations, st.history
  local above = st.best_cost + W * ctx.ftol * math.max(1, math.abs(st.best_cost))
  local j = #h
  while j >= 1 and j > #h - W - 1 and h[j].best <= above do j = j - 1 end
  return #h - j - 1
end

local function result_of(ctx, st)
  return {
    best_x = to_x(ctx.params, st.best_u),
    best_u = copy_vec(st.best_u),
    best_cost = st.best_cost,
    best_info = st.best_info,
    generations = st.gen,
    evals = st.evals,
    failures = st.failures,
    history = st.history,
    stopped = st.stopped,
    method = ctx.method,
  }
end

-- the run's settings from the spec, checked: ctx, the algorithm, and
-- whether this process is an mpi worker
local function context(spec)
  local costfn, names, method = check_spec(spec)
  local n = #spec.params
  local P = parallel()
  local ctx = {
    spec = spec, costfn = costfn, names = names, method = method, params = spec.params, n = n,
    seed = spec.seed or 1,
    workers = spec.workers or (P and P.cpu_count and P.cpu_count()) or 1,
    timeout_s = spec.timeout_s or 0,
    isolate = spec.isolate ~= false,
    fail_cost = spec.fail_cost or 1e12,
    stall_generations = spec.stall_generations or 50,
    ftol = spec.function_tolerance or 1e-6,
    stall_test = spec.stall_test or "average",
    budget = spec.budget, target = spec.target,
    backend = spec.backend, map = spec.map,
  }
  O.choice(FN, spec, "stall_test", { "average", "reset" })
  -- under the mpi backend every rank runs this; rank 0 alone reads the
  -- checkpoint (and shares it), writes it and logs (scripts/nms/run/mpi_map.lua)
  local worker = P and P.is_worker and P.is_worker()
  local alg
  if method == "ga" then
    alg = GA
    ctx.population = spec.population or 200
    ctx.generations = spec.generations or 100 * n
    ctx.elite_count = spec.elite_count or math.max(1, math.ceil(0.05 * ctx.population))
    ctx.crossover_fraction = spec.crossover_fraction or 0.8
    ctx.tournament_size = spec.tournament_size or 4
    ctx.crossover = spec.crossover or "blend"
    O.choice(FN, spec, "crossover", { "scattered", "blend" })
    ctx.blend_alpha = spec.blend_alpha or 0.25
    ctx.mutation_scale = spec.mutation_scale or 0.1
    ctx.mutation_shrink = spec.mutation_shrink or 1.0
    ctx.init_sigma = spec.init_sigma or 0.1
    if not (ctx.elite_count < ctx.population) then
      O.fail(FN, "elite_count", ("must be below population (%s)"):format(O.show(ctx.population)), ctx.elite_count)
    end
  else
    alg = CMA
    ctx.population = spec.population or (4 + math.floor(3 * math.log(n)))
    if not (ctx.population >= 2) then O.fail(FN, "population", "must be at least 2", ctx.population) end
    ctx.generations = spec.generations or math.floor(100 + 150 * (n + 3) ^ 2 / math.sqrt(ctx.population))
    ctx.sigma0 = spec.sigma0 or 0.3
    ctx.tolx = spec.tolx or 1e-12
    ctx.cma = cma_constants(n, ctx.population)
  end
  -- a count of generations, evaluations or a population below one is not a run
  -- (generations = -1 returned best = inf with exit 0)
  for _, f in ipairs({ "generations", "population", "budget", "stall_generations" }) do
    local v = f == "generations" and ctx.generations or f == "population" and ctx.population
      or f == "budget" and ctx.budget or ctx.stall_generations
    if v ~= nil and (math.type(v) == nil or v ~= math.floor(v) or v < 1) then
      O.fail(FN, f, "must be an integer >= 1", v)
    end
  end
  return ctx, alg, worker
end

-- the state: fresh, or from the checkpoint (under mpi, rank 0's)
local function initial_state(ctx, alg, fp)
  local spec, P = ctx.spec, parallel()
  local st
  if spec.checkpoint and spec.resume then
    local function read()
      local saved, rerr = ser.read_file(spec.checkpoint)
      local exists = io.open(spec.checkpoint, "rb")
      if exists then exists:close() end
      if exists and type(saved) ~= "table" then
        -- refuse rather than start again over it: it may hold hours of work
        error(("optimize: cannot resume: checkpoint %s is unreadable (%s); move it away to start afresh")
          :format(spec.checkpoint, tostring(saved == nil and rerr or "not a table")), 0)
      end
      return saved
    end
    local saved
    if P and P.share then saved = P.share(read, ctx.backend) else saved = read() end
    if saved then
      assert(saved.version == CHECKPOINT_VERSION, "optimize: checkpoint " .. spec.checkpoint .. " has another version")
      assert(saved.fingerprint == fp, "optimize: checkpoint " .. spec.checkpoint
        .. " belongs to a different problem (method, population, seed or parameters differ)")
      st = saved
      ctx.rng = rng_mod.from_state(st.rng)
      ctx.resumed = true
    end
  end
  if not st then
    ctx.rng = rng_mod.new(ctx.seed)
    st = { version = CHECKPOINT_VERSION, fingerprint = fp, gen = 0, evals = 0, failures = 0,
      best_cost = math.huge, best_u = nil, best_info = nil, stall_ref = math.huge, stall_count = 0,
      history = {}, elapsed_s = 0.0 }
    alg.init(ctx, st)
    st.best_u = all_x0(ctx.params) or copy_vec(alg == GA and st.ga.pop[1] or st.cma.m)
  end
  return st
end

-- A finished run resumed: it goes on (nil) when it stopped at its generation
-- count and the new one is larger (that stop comes before a generation is
-- asked for, so the state is the next generation's); otherwise its
-- result, with a note saying why it does not go on
local function finished_result(ctx, st, worker)
  local spec = ctx.spec
  if st.stopped == "generations" and st.gen < ctx.generations then
    st.done, st.stopped = nil, nil
    return nil
  end
  local why = ({ generations = ("it ran its %d generations (generations = %d asks for no more)"):format(st.gen, ctx.generations),
    budget = ("it stopped at its budget of evaluations (%d evaluations; a stop by budget is not continued)"):format(st.evals),
    stall = ("its best stalled for %d generations (stall_generations); more generations would stop at once"):format(st.stall_count),
    target = "it reached its target cost", tolx = "CMA-ES's step size fell below tolx" })[st.stopped]
    or tostring(st.stopped)
  local r = result_of(ctx, st)
  r.note = ("optimize: checkpoint %s is of a finished run: %s; its result is returned as it was"):format(
    tostring(spec.checkpoint), why)
  if not worker and spec.log ~= false then io.stderr:write(r.note, "\n") end
  return r
end

-- a generation's progress line
local function log_line(ctx, st, row, failed, t, t_session, evals_session, gens_session)
  local rate = evals_session / math.max(t - t_session, 1e-9)
  local per_gen = (t - t_session) / gens_session
  local eta = (ctx.generations - st.gen) * per_gen
  -- the stall rule stops at the earliest after stall_generations more
  -- generations without improvement: an ETA for that, too
  local eta_stall = math.min(ctx.generations - st.gen, ctx.stall_generations - st.stall_count) * per_gen
  local line = string.format("gen %d/%d  best %.4e  median %.2e  evals/s %.1f  eta %s  stall %d/%d (>= %s)",
    st.gen, ctx.generations, row.best, row.median, rate, fmt_duration(eta), st.stall_count,
    ctx.stall_generations, fmt_duration(eta_stall))
  if #failed > 0 then
    line = line .. string.format("  failed %d (first: %s)", #failed, (failed[1][2]:gsub("\n.*", "")))
  end
  return line
end

function M.optimize(spec)
  local ctx, alg, worker = context(spec)
  local st = initial_state(ctx, alg, fingerprint(ctx))
  if st.done then
    local r = finished_result(ctx, st, worker)
    if r then return r end
  end

  local function save()
    if not spec.checkpoint or worker then return end
    st.rng = ctx.rng:state()
    ser.write_file(spec.checkpoint, st)
  end

  local log = spec.log
  if log == nil then log = true end
  if worker then log = false end
  local t_session, evals_session, gens_session = now(), 0, 0
  local elapsed0 = st.elapsed_s

  local function stop(why)
    st.stopped = why
    st.done = true
    st.elapsed_s = elapsed0 + (now() - t_session)
    save()
    return result_of(ctx, st)
  end

  while true do
    if st.gen >= ctx.generations then return stop("generations") end
    local batch = alg.ask(ctx, st)
    if ctx.budget and st.evals + #batch > ctx.budget then return stop("budget") end

    -- evaluate, in item order
    local costs, infos, failed = evaluate_batch(ctx, batch)
    st.evals = st.evals + #batch
    st.failures = st.failures + #failed
    evals_session = evals_session + #batch
    local gen_us, gen_costs, gen_infos = alg.tell(ctx, st, batch, costs, infos)
    st.gen = st.gen + 1
    gens_session = gens_session + 1

    -- best so far (first of equals wins)
    for i = 1, #gen_us do
      if gen_costs[i] < st.best_cost then
        st.best_cost = gen_costs[i]
        st.best_u = copy_vec(gen_us[i])
        st.best_info = gen_infos[i]
      end
    end

    -- history, stall count and progress
    local t = now()
    local elapsed = elapsed0 + (t - t_session)
    local row = { gen = st.gen, evals = st.evals, best = st.best_cost, median = median(gen_costs),
      sigma = alg.spread(ctx, st), elapsed_s = elapsed, failed = #failed }
    st.history[#st.history + 1] = row
    st.stall_count = stall_count(ctx, st)
    if log then
      local line = log_line(ctx, st, row, failed, t, t_session, evals_session, gens_session)
      if type(log) == "function" then log(row, line) else io.stderr:write(line, "\n") end
    end

    -- stop tests, then the next generation's state
    if ctx.target and st.best_cost <= ctx.target then return stop("target") end
    if st.stall_count >= ctx.stall_generations then return stop("stall") end
    if alg == CMA and CMA.tolx(ctx, st) then return stop("tolx") end
    if alg.breed then alg.breed(ctx, st) end
    st.elapsed_s = elapsed
    save()
  end
end

-- one CSV row per generation; numbers with %.17g; temp name + rename
function M.write_history_csv(path, history)
  local out = { "gen,evals,best,median,sigma,elapsed_s,failed" }
  for _, r in ipairs(history) do
    out[#out + 1] = string.format("%d,%d,%.17g,%.17g,%.17g,%.6f,%d", r.gen, r.evals, r.best, r.median,
      r.sigma, r.elapsed_s, r.failed or 0)
  end
  nms.write_file(path, table.concat(out, "\n") .. "\n")
end

M.mirror = mirror
M.to_x = to_x

return setmetatable(M, { __call = function(_, spec) return M.optimize(spec) end })
