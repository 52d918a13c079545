-- nms.optimisation.optimize_many: two optimisations run in lockstep through one map per
-- round give bit-identical results to each run alone (same best, history,
-- evaluations), and a run that stops early drops out of later rounds.
package.path = "scripts/?.lua;" .. package.path
local optimize = require("nms.optimisation.optimize")
local many = require("nms.optimisation.optimize_many")
local ser = require("nms.output.serialize")
local T = require("nms.test")

local function params(n)
  local ps = {}
  for i = 1, n do ps[i] = { name = "x" .. i, lo = -2, hi = 3, x0 = 0.5 } end
  return ps
end
local function rosen(x)
  local s = 0.0
  for i = 1, 2 do s = s + 100 * (x["x" .. (i + 1)] - x["x" .. i] ^ 2) ^ 2 + (1 - x["x" .. i]) ^ 2 end
  return s, { n = 3 }
end
local function sphere(x)
  local s = 0.0
  for i = 1, 4 do s = s + (x["x" .. i] - 0.3) ^ 2 end
  return s
end
local specs = {
  { cost = rosen, params = params(3), method = "ga", population = 10, generations = 6, seed = 5, log = false },
  { cost = sphere, params = params(4), method = "cmaes", generations = 4, seed = 9, log = false },
  -- a constant cost: stalls after 3 generations, before the others end
  { cost = function() return 1.0 end, params = params(2), method = "ga", population = 6, stall_generations = 2,
    seed = 1, log = false },
}
local alone = {}
for k, s in ipairs(specs) do
  local c = {}
  for key, v in pairs(s) do c[key] = v end
  c.workers = 2
  alone[k] = optimize(c)
end
local together, rounds = many.run(specs, { workers = 2 })
for k = 1, #specs do
  local a, b = alone[k], together[k]
  local same = a.best_cost == b.best_cost and ser.encode(a.best_x) == ser.encode(b.best_x) and a.evals == b.evals
    and a.generations == b.generations and #a.history == #b.history
  for g = 1, math.min(#a.history, #b.history) do
    if a.history[g].best ~= b.history[g].best or a.history[g].median ~= b.history[g].median then same = false end
  end
  T.check(("run %d (%s): lockstep result bit-identical to the run alone (best %.6g, %d evals)"):format(k,
    specs[k].method, a.best_cost, a.evals), same, ("%.17g vs %.17g"):format(a.best_cost, b.best_cost))
end
T.check("the stalled run stopped early, the others ran their generations", together[3].stopped == "stall"
  and together[3].generations == 3 and together[1].generations == 6 and together[2].generations == 4,
  ("%s %d"):format(together[3].stopped, together[3].generations))
T.check("one map per round: rounds = the longest run's generations", rounds == 6, rounds)
T.finish()
