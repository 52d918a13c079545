-- nms.optimisation.optimize_many: several nms.optimize runs in lockstep, so the
-- candidates of all of them go through ONE nms.parallel.map per round and the
-- parallelism is the sum of the populations (a stiffness sweep that
-- re-optimises at every point, ten seeds of one problem).
--
--   local many = require("nms.optimisation.optimize_many")
--   local results = many.run({ spec1, spec2, ... }, { workers =, timeout_s =, backend =, log = true })
--   -> results[k] = what nms.optimize(spec_k) returns
--
-- Each spec is an ordinary nms.optimize spec (its own cost, params, method,
-- seed, checkpoint, resume, log). Each runs in a coroutine whose map yields
-- its batch; a round collects the batches of every run still going, in spec
-- order, evaluates them in one map call (items {k, i}), and hands each run
-- its share. Every run therefore sees exactly the results it would see alone
-- (same candidates, same order, same values), so results[k] equals
-- nms.optimize(spec_k) bit for bit, for any backend and number of workers;
-- a run that stops early (stall, target) just drops out of later rounds.
-- log (default true; rank 0 only): a line per round on stderr with the
-- evaluations per second of all runs together (each run's own line shows
-- only its share).
local optimize = require("nms.optimisation.optimize")

local M = {}

function M.run(specs, opts)
  assert(type(specs) == "table" and #specs >= 1, "optimize_many: expected a non-empty list of specs")
  opts = opts or {}
  local P = nms.parallel
  local cos, req, results = {}, {}, {}
  for k, spec in ipairs(specs) do
    assert(type(spec) == "table", ("optimize_many: specs[%d] is not a table"):format(k))
    local s = {}
    for key, v in pairs(spec) do s[key] = v end
    s.map = function(fn, xs) return coroutine.yield(fn, xs) end
    cos[k] = coroutine.create(function() return optimize(s) end)
  end
  local function step(k, ...)
    local co = cos[k]
    local ok, a, b = coroutine.resume(co, ...)
    if not ok then error(debug.traceback(co, ("optimize_many: run %d: %s"):format(k, tostring(a))), 0) end
    if coroutine.status(co) == "dead" then
      results[k], req[k] = a, nil
    else
      req[k] = { fn = a, xs = b }
    end
  end
  for k = 1, #specs do step(k) end
  local rounds, evals, t0 = 0, 0, P.now()
  local log = opts.log ~= false and not (P.is_worker and P.is_worker())
  while true do
    local items, fns, xss = {}, {}, {}
    for k = 1, #specs do
      if req[k] then
        fns[k], xss[k] = req[k].fn, req[k].xs
        for i = 1, #req[k].xs do items[#items + 1] = { k, i } end
      end
    end
    if #items == 0 and not next(req) then break end
    rounds = rounds + 1
    local res, errs = P.map(function(it) return fns[it[1]](xss[it[1]][it[2]]) end, items,
      { workers = opts.workers, timeout_s = opts.timeout_s, backend = opts.backend })
    local per_res, per_err = {}, {}
    for j, it in ipairs(items) do
      local k, i = it[1], it[2]
      per_res[k] = per_res[k] or {}
      per_err[k] = per_err[k] or {}
      per_res[k][i], per_err[k][i] = res[j], errs[j]
    end
    evals = evals + #items
    local going = 0
    for k = 1, #specs do
      if req[k] then step(k, per_res[k] or {}, per_err[k] or {}) end
      if req[k] then going = going + 1 end
    end
    if log then
      local dt = P.now() - t0
      io.stderr:write(("optimize_many: round %d, %d evaluations in %.0f s (%.2f evals/s), %d of %d runs going\n"):format(
        rounds, evals, dt, evals / math.max(dt, 1e-9), going, #specs))
    end
  end
  return results, rounds
end

return M
