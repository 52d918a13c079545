-- nms.walker.overrides: the scene overrides every walker build loads with
-- (dt, the ground's integration from the call, the overrides or
-- -D integration), for scripts that load the scene themselves
-- (model_gap.lua, walk_metrics.lua) so they follow the same flags.
local T = require("nms.test")
local W = nms.walker

local o = W.overrides({ dt = 0.0000625, integration = "explicit" })
T.check("dt and the integration are set", o.dt == 0.0000625 and o.ground and o.ground.integration == "explicit")
local keep = W.overrides({ scene_overrides = { ground = { integration = "explicit", friction = "latch" } } })
T.check("the overrides' own integration and other ground keys are kept",
  keep.ground.integration == "explicit" and keep.ground.friction == "latch")
local mine = { ground = { friction = "latch" } }
local merged = W.overrides({ scene_overrides = mine, dt = 0.0001 })
T.check("the caller's overrides are not changed (a new table)", mine.dt == nil and merged ~= mine and merged.dt == 0.0001
  and merged.ground.friction == "latch")
local none = W.overrides({})
T.check("without -D integration nothing is set (the scene's, implicit)",
  nms.params.integration == nil and (none.ground == nil or none.ground.integration == nil) and none.dt == nil)
local ok, err = pcall(W.overrides, { integration = "rk4" })
T.check("a bad integration is refused by name", not ok and tostring(err):find('integration = rk4: must be "implicit" or "explicit"', 1, true), err)

-- the same state as W.build's and as a scene override written by hand, and
-- not the implicit one: 50 ms of NMS-ref
local function hash(sim)
  sim:run(0.05)
  return sim:hash()
end
local by_over = nms.load("human", W.overrides({ integration = "explicit", dt = 0.0000078125 }))
nms.muscles.attach(by_over, { gains = W.DEFAULT_GAINS })
local by_hand = nms.load("human", { dt = 0.0000078125, ground = { integration = "explicit" } })
nms.muscles.attach(by_hand, { gains = W.DEFAULT_GAINS })
local by_build = W.build({ integration = "explicit", dt = 0.0000078125 })
local implicit = W.build({ dt = 0.0000078125 })
local h1, h2, h3, h4 = hash(by_over), hash(by_hand), hash(by_build), hash(implicit)
T.check("overrides = by hand = W.build (state hash after 50 ms)", h1 == h2 and h2 == h3, h1 .. " " .. h2 .. " " .. h3)
T.check("and differs from the implicit integration", h1 ~= h4, h4)

-- -D integration reaches the scripts that load the scene themselves: a bad
-- value stops walk_metrics.lua, model_gap.lua and fit_robot_cpg.lua by the flag's name
local bin = T.bin()
for _, s in ipairs({ "walk_metrics.lua", "model_gap.lua", "fit_robot_cpg.lua" }) do
  local rc, out = T.sh(("%s run %s/scripts/%s -o %s/%s -D integration=rk4 -D duration=0.1 -D only=default"):format(
    bin, nms.home, s, nms.out_dir, s))
  T.check(s .. ": -D integration=rk4 exits non-zero naming the flag",
    rc ~= 0 and out:find("-D integration=rk4: must be implicit or explicit", 1, true), out)
end
T.finish()
