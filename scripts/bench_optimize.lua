-- Evaluations per second of the optimiser's parallel evaluation with 1 and 2
-- workers (for `make bench`). Prints
--   evals_per_s_1w: X
--   evals_per_s_2w: Y
--
--   nms run scripts/bench_optimize.lua [-D eval=sphere] [-D evals=40] [-D busy_ms=20]
--
-- eval=sphere (default): the 5-d sphere plus a busy loop of busy_ms
-- milliseconds per evaluation, so the 1w/2w ratio measures the parallel
-- machinery rather than fork overhead. Any other value names a module
-- (require(eval)) returning either a function(x) -> J or a table
-- {cost = function(x) -> J, params = {{name, lo, hi, x0}, ...}}; that is
-- where the walking evaluation plugs in. Each evaluation gets a different
-- point (seeded), the same points for both worker counts.
local rng = require("nms.optimisation.rng")
local P = assert(nms.parallel, "bench_optimize: needs nms.parallel")
local prm = nms.params or {}
local which = prm.eval or "sphere"
local n_evals = math.tointeger(prm.evals) or 40
local busy = (prm.busy_ms or 20) / 1000

local cost, params
if which == "sphere" then
  params = {}
  for i = 1, 5 do params[i] = { name = "x" .. i, lo = -5, hi = 5 } end
  cost = function(x)
    local t = P.now()
    while P.now() - t < busy do end
    local s = 0.0
    for i = 1, 5 do s = s + x["x" .. i] ^ 2 end
    return s
  end
else
  local m = require(which)
  if type(m) == "function" then
    cost = m
  else
    cost, params = m.cost, m.params
  end
  assert(type(cost) == "function", "bench_optimize: module " .. which .. " gives no cost function")
end

local r = rng.new(1)
local items = {}
for k = 1, n_evals do
  local x = {}
  for _, p in ipairs(params or {}) do x[p.name] = p.lo + r:uniform() * (p.hi - p.lo) end
  if params and params[1] and params[1].x0 and k == 1 then
    for _, p in ipairs(params) do x[p.name] = p.x0 end
  end
  items[k] = x
end

local function rate(workers)
  local t = P.now()
  local _, errs, nf = P.map(function(x) return (cost(x)) end, items, { workers = workers })
  local dt = P.now() - t
  if nf > 0 then
    for k = 1, n_evals do
      if errs[k] then
        io.stderr:write("bench_optimize: evaluation ", k, " failed: ", errs[k], "\n")
        break
      end
    end
  end
  return n_evals / dt
end

local r1 = rate(1)
local r2 = rate(2)
print(string.format("evals_per_s_1w: %.2f", r1))
print(string.format("evals_per_s_2w: %.2f", r2))
io.stderr:write(string.format("bench_optimize: eval=%s, %d evaluations, speed-up %.2f on %d cpus\n", which,
  n_evals, r2 / r1, P.cpu_count()))
