-- The committed result of the paper's GA protocol (docs/runs/ga_paper_geyer)
-- is what it says: its gain-set file (scenes/gains/ga_paper.lua, the run's
-- best_gains.lua) is the checkpoint's best individual over the seed's gains
-- as they were then (seed_ref_table1: the ten over Table I), and the run
-- ended by the stall rule (MATLAB's: the best moved by at most 50 x 1e-6 |J|
-- over the last 50 generations). The run's J (274.558, the seed's 292.71)
-- was measured on the model before the init file's constants and Geyer's
-- friction with located switches; on today's model the same sets score
-- J 279.72 and 291.07 (pinned below; seed_ref, with the init file's
-- constants, 288.59): the GA's set still beats the seed's, by 3.9 % instead
-- of 6.2 %.
local T = require("nms.test")
local W = nms.walker
local ser = require("nms.output.serialize")
local run = nms.home .. "/docs/runs/ga_paper_geyer"

local cp = assert(ser.read_file(run .. "/checkpoint.lua"))
local summary = nms.read_json(run .. "/summary.json")
local gains = dofile(nms.home .. "/scenes/gains/ga_paper.lua")
local _, _, full_gains = W.gain_problem("seed_ref_table1")

T.check("summary.json and the checkpoint agree on the best J", summary.best_cost == cp.best_cost,
  ("%.17g vs %.17g"):format(summary.best_cost, cp.best_cost))
T.check("the run stopped by the stall rule", summary.stopped == "stall" and cp.stall_count >= 50,
  ("stopped: %s, stall count %s"):format(tostring(summary.stopped), tostring(cp.stall_count)))
for _, name in ipairs(W.OPT_GAINS) do
  T.check("ga_paper.lua holds the best individual's " .. name, gains[name] == summary.best_x[name],
    ("%s vs %s"):format(tostring(gains[name]), tostring(summary.best_x[name])))
end
local best, same = full_gains(summary.best_x), true
for k, v in pairs(best) do same = same and (type(v) ~= "number" or gains[k] == v) end
for k in pairs(gains) do same = same and best[k] ~= nil end
T.check("scenes/gains/ga_paper.lua is the run's best set over the seed's gains, entry for entry", same)

local J = W.evaluate(gains, { duration = 10, terms = W.cost_terms("tuned") })
T.near("the set walked on today's model scores J = 279.72", J, 279.719, 0.01)
local J_seed = W.evaluate("seed_ref_table1", { duration = 10, terms = W.cost_terms("tuned") })
T.near("the seed's gains (over Table I, as the run started) score J = 291.07 on today's model", J_seed, 291.069, 0.01)
T.check("the GA's set still beats the seed's", J < J_seed, ("%.3f vs %.3f"):format(J, J_seed))
T.finish()
