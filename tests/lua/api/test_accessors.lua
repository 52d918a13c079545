-- The number-returning accessors for controllers (README "A first script",
-- docs/USAGE.md "The Lua API"):
-- sim:joint_id / segment_id, sim:joint_state / segment_state /
-- joint_states and sim:set_torque by id give exactly what the table
-- accessors give, and a controller written with either makes the same run.
local T = require("nms.test")

local function walker()
  local sim = nms.load("human")
  nms.muscles.attach(sim, { gains = "nms_ref_robust" })
  return sim
end

local sim = walker()
sim:step(2000) -- 0.25 s into a walk: every joint moving
local model = sim:model()

-- ids are the 1-based positions in sim:model().joints / .segments
for i, name in ipairs(model.joints) do
  T.check(("joint_id(%s) = %d"):format(name, i), sim:joint_id(name) == i)
end
for i, name in ipairs(model.segments) do
  T.check(("segment_id(%s) = %d"):format(name, i), sim:segment_id(name) == i)
end

-- the same numbers as the tables, by id and by name, bit for bit
local all = sim:joint_states({})
for i, name in ipairs(model.joints) do
  local j = sim:joint(name)
  local a, r, tq = sim:joint_state(i)
  local a2, r2, tq2 = sim:joint_state(name)
  T.check(name .. ": joint_state = joint() (angle, rate, torque)", a == j.angle and r == j.rate and tq == j.torque,
    ("%.17g %.17g %.17g vs %.17g %.17g %.17g"):format(a, r, tq, j.angle, j.rate, j.torque))
  T.check(name .. ": by name = by id", a2 == a and r2 == r and tq2 == tq)
  T.check(name .. ": joint_states fills t[3i-2..3i]", all[3 * i - 2] == a and all[3 * i - 1] == r and all[3 * i] == tq)
end
for i, name in ipairs(model.segments) do
  local g = sim:segment(name)
  local x, y, vx, vy, ang, om = sim:segment_state(i)
  T.check(name .. ": segment_state = segment()", x == g.x and y == g.y and vx == g.vx and vy == g.vy
    and om == g.omega and math.abs(math.deg(ang) - g.angle_deg) < 1e-12)
end
local segs = sim:segment_states({})
for i, name in ipairs(model.segments) do
  local x, y, vx, vy, ang, om = sim:segment_state(i)
  T.check(name .. ": segment_states fills t[6i-5..6i]", segs[6 * i - 5] == x and segs[6 * i - 4] == y
    and segs[6 * i - 3] == vx and segs[6 * i - 2] == vy and segs[6 * i - 1] == ang and segs[6 * i] == om)
end
-- set_torques: numbers set, holes keep what was set (a body without
-- muscles: a joint's torque is the script's plus its soft limit's)
do
  -- the pin joints in id order (Geyer's model has a load sheet among them,
  -- which takes no torque)
  local b = nms.load("human")
  local pins = {}
  for i, name in ipairs(b:model().joints) do
    if b:joint(name).type ~= "sheet" then pins[#pins + 1] = i end
  end
  b:set_torque(pins[1], 7)
  local t = {}
  for i = 1, #b:model().joints do t[i] = false end
  t[pins[2]], t[pins[3]] = 3.5, -1
  b:set_torques(t)
  b:step(1)
  local want = { 7, 3.5, -1 }
  for k = 1, 3 do
    local i = pins[k]
    local _, _, tq = b:joint_state(i)
    T.near(("set_torques: joint %d's script torque"):format(i), tq - b:joint(i).limit_torque, want[k], 1e-12)
  end
  local sheet = b:joint_id("sheet_l")
  local bad = {}
  bad[sheet] = 1
  local ok, err = pcall(b.set_torques, b, bad)
  T.check("set_torques on a sheet: refused, named", not ok and tostring(err):find("sheet_l) is a sheet", 1, true), tostring(err))
end
-- the reused table is the one given, and keeps its identity
local t = {}
T.check("joint_states returns the table it was given", sim:joint_states(t) == t and #t == 3 * #model.joints)

-- errors name what is wrong
local ok, err = pcall(sim.joint_state, sim, 99)
T.check("an id out of range is an error naming it", not ok and tostring(err):find("joint id out of range", 1, true), err)
ok, err = pcall(sim.set_torque, sim, 0, 1)
T.check("set_torque with id 0 is an error", not ok and tostring(err):find("joint id out of range", 1, true), err)
ok, err = pcall(sim.segment_state, sim, "no_such_segment")
T.check("an unknown segment name is an error", not ok and tostring(err):find("unknown segment", 1, true), err)

-- a PD torque on the hips through ids, through names and through the bulk
-- calls: the same run
local function run(by_id)
  local s = walker()
  local ids = { s:joint_id("hip_l"), s:joint_id("hip_r") }
  local names = { "hip_l", "hip_r" }
  s:on_step(function(x)
    for k = 1, 2 do
      if by_id == "bulk" then
        local js = x:joint_states({})
        local tq = {}
        for i = 1, #model.joints do tq[i] = false end
        tq[ids[k]] = 5 * (math.pi - js[3 * ids[k] - 2]) - 0.5 * js[3 * ids[k] - 1]
        x:set_torques(tq)
      elseif by_id then
        local a, r = x:joint_state(ids[k])
        x:set_torque(ids[k], 5 * (math.pi - a) - 0.5 * r)
      else
        local j = x:joint(names[k])
        x:set_torque(names[k], 5 * (math.pi - j.angle) - 0.5 * j.rate)
      end
    end
  end)
  s:step(800)
  return s:hash()
end
local h_names = run(false)
T.check("a controller through ids makes the same run as through names", run(true) == h_names)
T.check("... and through joint_states / set_torques", run("bulk") == h_names)
T.finish()
