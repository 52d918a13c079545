-- Perturbations (engine/perturb.h, engine/lua_perturb.c): pushes as forces
-- and torques at a point, world or body frame, pulse profiles or held;
-- velocities; belt and ground changes during a run; their place in the
-- state (save, restore, hash), the recorded columns and the figure; the fall
-- rules relative to the terrain. Values from Newton's laws on a free body.
local T = require("nms.test")

-- one free rigid body, no gravity, no contacts: dp = impulse, dL = r x J
local function box(extra)
  local sc = {
    name = "box", dt = 0.001, gravity = 0,
    segments = { { name = "box", mass = 2, inertia = 0.1, length = 0.4, com = { 0.2, 0 },
      points = { a = { 0, 0 }, b = { 0.4, 0 } } } },
    joints = {}, contacts = {},
    fall = { joint_ranges = false },
    initial = { root = "box", point = "a", pos = { 0, 2 }, angle_deg = 0, joints_deg = {} },
  }
  return nms.load(nms.merge(sc, extra or {}))
end

-- impulses of the three profiles: F T, 2 F T / pi, F T / 2 (perturb.h)
for _, c in ipairs({ { "constant", 1 }, { "half_sine", 2 / math.pi }, { "triangle", 0.5 } }) do
  local sim = box()
  sim:push({ segment = "box", force = { 100, 0 }, start = 0.01, duration = 0.1, profile = c[1] })
  sim:run(0.2)
  local vx = sim:segment("box").vx
  T.rel("impulse of a " .. c[1] .. " pulse: m dv = " .. c[2] .. " F T", 2 * vx, c[2] * 100 * 0.1, 1e-4)
end

-- a force at the box's end: dv = J/m and domega = (r x J)/I (r = 0.2 m along x, J along y)
do
  local sim = box()
  sim:push({ segment = "box", point = "b", force = { 0, 50 }, duration = 0.002 })
  sim:step(2)
  local s = sim:segment("box")
  T.rel("force at a point: linear dv = J/m", s.vy, 50 * 0.002 / 2, 1e-9)
  T.rel("force at a point: domega = r x J / I", s.omega, 0.2 * 50 * 0.002 / 0.1, 1e-3)
end

-- a pure torque, held until cleared
do
  local sim = box()
  local id = sim:push({ segment = "box", torque = 2 })
  sim:step(10)
  T.rel("held torque: domega = tau t / I", sim:segment("box").omega, 2 * 0.01 / 0.1, 1e-9)
  sim:clear_push(id)
  local w = sim:segment("box").omega
  sim:step(10)
  T.near("cleared push: no more torque", sim:segment("box").omega, w, 1e-12)
end

-- body frame: the box turned by 90 deg, a body-frame force along its axis is world +y
do
  local sim = box({ initial = { angle_deg = 90 } })
  sim:push({ segment = "box", force = { 10, 0 }, frame = "body", duration = 0.01 })
  sim:run(0.02)
  local s = sim:segment("box")
  T.near("body frame: force along the turned axis moves it along world y", s.vy, 10 * 0.01 / 2, 1e-6)
  T.near("body frame: nothing along world x", s.vx, 0, 1e-9)
end

-- recorded columns: the impulse from push_fx_N, the push in sim:pushes() and in the figure
do
  local sim = box()
  sim:record({ every = 1 })
  sim:push({ segment = "box", force = { 40, 0 }, start = 0.005, duration = 0.02, profile = "half_sine" })
  sim:run(0.015)
  local p = sim:pushes()
  T.check("sim:pushes lists the push, acting", #p == 1 and p[1].acting and p[1].segment == "box", nms.json.encode(p))
  local fig = sim:figure()
  T.check("the figure draws the push while it acts", #fig.pushes == 1 and fig.pushes[1].f[1] > 0)
  sim:run(0.03)
  T.check("no arrow once it is over", #sim:figure().pushes == 0)
  local ix = nms.perturb.impulse(sim:series())
  -- the midpoint rule over n = 20 steps: F dt / sin(pi / 2n) (-> 2 F T / pi)
  T.rel("push_fx_N integrates to the impulse F dt / sin(pi / 2n)", ix, 40 * 0.001 / math.sin(math.pi / 40), 1e-9)
  T.rel("... and matches the momentum", 2 * sim:segment("box").vx, ix, 1e-9)
  sim = box()
  sim:push({ segment = "box", point = "b", force = { 0, -300 }, torque = 1 })
  sim:step(1)
  nms.mkdir(nms.out_dir)
  local ok, path = pcall(nms.render.figure_png, sim:figure(), nms.out_dir .. "/push.png", { width = 320, height = 240 })
  T.check("a figure with a pushes list renders", ok, tostring(path))
end

-- the human: state, hash, save and restore
do
  local a = nms.load("human")
  local fresh = a:hash()
  a:step(40)
  local b = nms.load("human")
  b:step(40)
  T.check("no perturbation: hash as without the perturbation block", a:hash() == b:hash())
  local snap0 = a:save()
  b:push({ segment = "hat", point = "top", force = { 150, 0 }, duration = 0.05, profile = "half_sine" })
  T.check("a pending push changes the hash", a:hash() ~= b:hash())
  b:step(80)
  local mid = b:save()
  b:step(400)
  local h1, x1 = b:hash(), b:segment("hat").x
  b:restore(mid)
  b:step(400)
  T.check("restore mid-pulse and re-step: bit-identical", b:hash() == h1 and b:segment("hat").x == x1)
  b:restore(snap0)
  b:step(480)
  a:step(480)
  T.check("restoring a snapshot from before the push removes it", b:hash() == a:hash())
  T.check("the hash of a fresh human did not move", nms.load("human"):hash() == fresh)
end

-- belt speed and ground during a run, saved and restored
do
  local sim = nms.load("human", { ground = { belt_speed = 0.5 } })
  sim:record({ every = 8 })
  local snap = sim:save()
  sim:step(8)
  sim:set_belt_speed(1.2)
  sim:step(8)
  local s = sim:series()
  T.check("belt_speed_mps column follows the change", s.belt_speed_mps[2] == 0.5 and s.belt_speed_mps[3] == 1.2)
  sim:set_ground({ { -10, 0 }, { 2, 0 }, { 12, -0.5 } })
  T.near("set_ground: the new profile (5 % down)", sim:ground_height(4), -0.1, 1e-12)
  T.near("com_height_m is above the local ground", s.com_height_m[1], s.com_y_m[1], 1e-12)
  sim:restore(snap)
  T.near("restore: the scene's ground again", sim:ground_height(4), 0, 1e-12)
  T.near("restore: the scene's belt again", sim:model().belt_speed, 0.5, 1e-12)
  local ok, err = pcall(sim.set_ground, sim, { { 0, 0 } })
  T.check("set_ground with one vertex: an error", not ok and tostring(err):find("2 to"), tostring(err))
end

-- velocities: a joint's rate set by turning its subtree; the others keep theirs
do
  local sim = nms.load("human", { gravity = 0, ground = { k_y = 78480, k_x = 7848 }, initial = { pos = { 0, 1 } } })
  local before = sim:joint("hip_l").rate
  sim:set_joint_rate("knee_r", 3)
  T.near("set_joint_rate: the knee's rate", sim:joint("knee_r").rate, 3, 1e-12)
  T.near("set_joint_rate: the other leg's hip keeps its rate", sim:joint("hip_l").rate, before, 1e-12)
  T.near("set_joint_rate: the foot turns with the shank (ankle rate kept)", sim:joint("ankle_r").rate, 0, 1e-9)
  sim:set_velocity("hat", { vx = 2 })
  T.near("set_velocity: the trunk's vx", sim:segment("hat").vx, 2, 1e-12)
end

-- errors name the valid choices
do
  local sim = nms.load("human")
  local ok, err = pcall(sim.push, sim, { segment = "torso", force = { 1, 0 } })
  T.check("unknown segment lists the segments", not ok and tostring(err):find("segments: hat, thigh_l", 1, true), tostring(err))
  ok, err = pcall(sim.push, sim, { segment = "hat", forse = { 1, 0 } })
  T.check("unknown field lists the fields", not ok and tostring(err):find("sim:push: unknown field 'forse'; did you mean 'force'? (fields: segment, point, force,", 1, true), tostring(err))
  ok, err = pcall(sim.push, sim, { segment = "hat", zz = 1, forse = { 1, 0 }, aa = 2 })
  T.check("unknown fields named sorted", not ok and tostring(err):find("sim:push: unknown fields 'aa', 'forse', 'zz' (fields:", 1, true), tostring(err))
  ok, err = pcall(sim.push, sim, { segment = "hat", point = "head" })
  T.check("unknown point lists the points", not ok and tostring(err):find("points: hip, top", 1, true), tostring(err))
  ok, err = pcall(sim.push, sim, { segment = "hat", profile = "square" })
  T.check("unknown profile lists the profiles", not ok and tostring(err):find('sim:push.profile: must be "constant", "half_sine" or "triangle" (got "square")', 1, true), tostring(err))
  sim:step(10)
  ok, err = pcall(sim.push, sim, { segment = "hat", start = 0 })
  T.check("a start in the past is an error", not ok and tostring(err):find("in the past", 1, true), tostring(err))
  ok, err = pcall(sim.point, sim, "foot_l", "toe")
  T.check("sim:point: unknown point lists the points", not ok and tostring(err):find("(points: ankle, ball, heel)", 1, true), tostring(err))
  ok, err = pcall(nms.load, "human", { fall = { trunk = "torso" } })
  T.check("scene: an unknown segment lists the segments", not ok and tostring(err):find("fall.trunk: unknown segment 'torso' (segments: hat,", 1, true), tostring(err))
  ok, err = pcall(sim.segment, sim, "torso")
  T.check("sim:segment: unknown segment lists the segments", not ok and tostring(err):find("segments: hat", 1, true), tostring(err))
end

-- falls relative to the terrain, trunk pitch, a script rule; the reason says which
do
  -- the passive human falls; on ground 1 m lower its CoM is still 'high' in absolute terms
  local sim = nms.load("human", { ground = { profile = { { -10, -1 }, { 10, -1 } } },
    initial = { pos = { 0, -1 } }, fall = { com_min_height = 0.7 } })
  sim:run(3)
  local st, why = sim:status()
  T.check("com_min_height: measured above the local ground", st == "fell"
    and why:find("centre of mass below 0.70 m above the ground (", 1, true), tostring(why))
  sim = nms.load("human", { fall = { trunk_pitch_max_deg = 20 } })
  sim:run(3)
  st, why = sim:status()
  T.check("trunk_pitch_max_deg: the reason names the trunk pitch", st == "fell" and why:find("^trunk pitch"), tostring(why))
  sim = nms.load("human")
  sim:fall_rule(function(s) if s:time() > 0.05 then return "after 50 ms" end end)
  sim:run(1)
  local _, reason, t = sim:status()
  T.check("a script fall rule ends the run with its reason", reason == "script rule: after 50 ms", tostring(reason))
  T.near("... at the step it said so", t, 0.051, 0.0011)
end
T.finish()
