-- One actuation serves one sim: binding completes its constants for that
-- sim's model (the joint map, the reflexes' delay lengths and load filter for
-- its dt, the column names), so binding it to a second sim would change the
-- first sim's run. sim:set_actuation refuses an actuation another live sim
-- uses, and the first sim's run is the run of a sim that never met another.
local T = require("nms.test")

local STEPS = 400 -- 50 ms at the default step: the delay lines are in use

-- a human at dt (nil: the scene's) with its muscle layer; returns sim, actuation
local function human(dt)
  local s = nms.load("human", dt and { dt = dt } or nil)
  local act = nms.muscles.attach(s, {})
  return s, act
end

-- alone: the reference run
local alone = human()
alone:step(STEPS)
local h_alone = alone:hash()
T.check("the reference walker is running", alone:status() == "running", alone:status())

-- shared: a second sim, with another dt, tries to take the first one's actuation
local first, act = human()
local other = nms.load("human", { dt = 0.0005 })
local ok, err = pcall(other.set_actuation, other, act)
T.check("a second bind is refused", not ok)
T.check("the error says why and what to do", tostring(err):find(
  "this actuation is bound to another sim (human); build one for each sim: nms.actuation.new(sim, cfg)", 1, true) ~= nil,
  tostring(err))
T.check("the refused sim has no actuation", other:actuation() == nil)
first:step(STEPS)
T.check("the first sim's run is the run alone (state hash)", first:hash() == h_alone, first:hash() .. " vs " .. h_alone)
T.check("the first sim still uses it", first:actuation() == act)

-- rebinding to the same sim is allowed (it starts the layer's state again)
ok, err = pcall(first.set_actuation, first, act)
T.check("the same sim may bind it again", ok, tostring(err))

-- a sim of its own for the second one: both runs are the runs alone
local second, act2 = human(0.0005)
local solo = human(0.0005)
second:step(STEPS / 4)
solo:step(STEPS / 4)
T.check("a second sim with its own actuation runs as alone", second:hash() == solo:hash())

-- released when the first sim takes another actuation, or is gone
local a, act_a = human()
local b = nms.load("human")
a:set_actuation(nil)
ok, err = pcall(b.set_actuation, b, act_a)
T.check("released once its sim dropped it (set_actuation(nil))", ok, tostring(err))
local c = nms.load("human")
ok = pcall(c.set_actuation, c, act_a)
T.check("... and then bound to b: refused for c", not ok)
b = nil -- luacheck: ignore
collectgarbage()
collectgarbage()
ok, err = pcall(c.set_actuation, c, act_a)
T.check("released once its sim was collected", ok, tostring(err))
c:step(STEPS)
T.check("the rebound actuation runs as a fresh one", c:hash() == h_alone, c:hash() .. " vs " .. h_alone)
T.finish()
