-- The committed result of the paper's GA protocol (docs/runs/ga_paper_geyer)
-- is what it says: its gain-set file, walked through the optimiser's own
-- evaluation, gives the checkpoint's best J to the bit, the set is the
-- checkpoint's best individual, it beats the seed's gains, and the run ended
-- by the stall rule (50 generations without a relative gain of 1e-6).
local T = require("nms.test")
local W = nms.walker
local ser = require("nms.serialize")
local run = nms.home .. "/docs/runs/ga_paper_geyer"

local cp = assert(ser.read_file(run .. "/checkpoint.lua"))
local summary = nms.read_json(run .. "/summary.json")
local gains = dofile(run .. "/best_gains.lua")
local installed = dofile(nms.home .. "/scenes/gains/ga_paper.lua")

T.check("summary.json and the checkpoint agree on the best J", summary.best_cost == cp.best_cost,
  ("%.17g vs %.17g"):format(summary.best_cost, cp.best_cost))
T.check("the run stopped by the stall rule", summary.stopped == "stall" and cp.stall_count >= 50,
  ("stopped: %s, stall count %s"):format(tostring(summary.stopped), tostring(cp.stall_count)))
for _, name in ipairs(W.OPT_GAINS) do
  T.check("best_gains.lua holds the best individual's " .. name, gains[name] == summary.best_x[name],
    ("%s vs %s"):format(tostring(gains[name]), tostring(summary.best_x[name])))
end
local same = true
for k, v in pairs(gains) do same = same and installed[k] == v end
for k in pairs(installed) do same = same and gains[k] ~= nil end
T.check("scenes/gains/ga_paper.lua is the run's best set", same)

local J = W.evaluate(gains, { duration = 10, terms = W.cost_terms("tuned") })
T.check("the set walked again gives the committed best J bit for bit", J == summary.best_cost,
  ("%.17g vs %.17g"):format(J, summary.best_cost))
local J_seed = W.evaluate("seed_ref", { duration = 10, terms = W.cost_terms("tuned") })
T.near("the seed's gains score J = 292.7 on this model", J_seed, 292.71, 0.01)
T.check("the GA's set beats the seed's by more than 5 %", J < 0.95 * J_seed, ("%.3f vs %.3f"):format(J, J_seed))
T.finish()
