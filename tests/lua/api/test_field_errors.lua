-- One error format for every config reader (engine/sys/fields.h): "<file>:
-- <path>: <problem>" with the range and unit, through the real loaders.
-- NaN, a negative stiffness and the like are refused by each reader, and the
-- unknown keys of a table are named sorted, the same message every time.
local T = require("nms.test")

local function err_of(f, ...)
  local ok, e = pcall(f, ...)
  return not ok and tostring(e) or ("no error: " .. tostring(e))
end

local function says(label, msg, want)
  T.check(label .. ": " .. want, msg:find(want, 1, true) ~= nil, msg)
end

local src = nms.home .. "/scenes/human.lua"
local robot_src = nms.home .. "/scenes/robot.lua"

-- a joint named at run time: the same resolver and words as the scene's, the
-- calling line as the file
do
  local sim = nms.load("human")
  local line = debug.getinfo(1, "l").currentline + 1
  local e = err_of(function() return sim:joint("elbow") end)
  says("sim:joint unknown joint", e, ("test_field_errors.lua:%d: joint: unknown joint 'elbow' (joints: hip_l, sheet_l, knee_l"):format(line))
  says("sim:joint_id unknown joint", err_of(function() return sim:joint_id("kne_l") end), ": joint: unknown joint 'kne_l' (joints: ")
end

-- scene fields: NaN, a negative stiffness, a nested path, an enum, a pair
local s = nms.scene("human")
for _, j in ipairs(s.joints) do if j.type == "sheet" then j.sheet.k = 0 / 0 end end
says("scene sheet k NaN", err_of(nms.load, s), ": joints[2].sheet.k: must be a finite number in [1, 1e+09] N/m (got nan)")
says("scene negative ground stiffness", err_of(nms.load, "human", { ground = { k_y = -5 } }),
  src .. ": ground.k_y: must be a number in [1, 1e+09] N/m (got -5)")
says("scene enum", err_of(nms.load, "human", { ground = { model = "soft" } }),
  src .. ': ground.model: must be "geyer" or "ode" (got "soft")')
says("scene numerics integer", err_of(nms.load, "human", { numerics = { refine = 65 } }),
  src .. ": numerics.refine: must be an integer in [1, 64] (got 65)")
says("scene unknown joint angle, sorted, did you mean", err_of(nms.load, "human", { initial = { joints_deg = { knee_ll = 170, aa = 1 } } }),
  src .. ": initial.joints_deg: unknown fields 'aa', 'knee_ll' (fields: hip_l,")

-- two unknown top-level keys: the same message whatever the insertion order
local msgs = {}
for i = 1, 12 do
  local over = {}
  local keys = { "zz_extra", "aa_extra" }
  if i % 2 == 0 then keys = { "aa_extra", "zz_extra" } end
  for k = 1, i do over["meta"] = { k } end -- a different table history each time
  for _, k in ipairs(keys) do over[k] = i end
  msgs[err_of(nms.load, "drop", over)] = true
end
local n, one = 0, nil
for m in pairs(msgs) do n, one = n + 1, m end
T.check("two unknown scene keys: one message in 12 runs", n == 1, tostring(n))
says("two unknown scene keys", one or "", "drop.lua: unknown fields 'aa_extra', 'zz_extra' (fields: name, description, dt,")

-- actuation: muscles, servos, cables, cpg, gains
local sim = nms.load("human")
says("muscle negative k", err_of(nms.actuation.new, sim, { muscles = { GAS = { mode = "spring", k = -5 } } }),
  src .. ": muscles.GAS.k: must be a number in [0, 1e+09] N/m (got -5)")
says("muscle NaN F_max", err_of(nms.actuation.new, sim, { muscles = { SOL = { F_max = 0 / 0 } } }),
  src .. ": muscles.SOL.F_max: must be a finite number > 0 N (got nan)")
says("muscle unknown key, did you mean", err_of(nms.actuation.new, sim, { muscles = { SOL = { F_mx = 1 } } }),
  src .. ": muscles.SOL: unknown field 'F_mx'; did you mean 'F_max'?")
says("unknown muscles sorted", err_of(nms.actuation.new, sim, { muscles = { ZZZ = {}, AAA = {} } }),
  src .. ": muscles: unknown fields 'AAA', 'ZZZ' (fields: SOL, TA, GAS, VAS, HAM, GLU, HFL)")
says("gains NaN", err_of(nms.actuation.new, sim, { gains = { G_SOL = 0 / 0 } }), "gains: gains.G_SOL: must be a finite number (got nan)")
says("load_sensor enum", err_of(nms.actuation.new, sim, { load_sensor = "foot" }),
  src .. ': load_sensor: must be "grf" or "sheet" (got "foot")')
local rsim = nms.load("robot")
local function robot_cfg(edit)
  local ra = nms.scene("robot").actuation -- a fresh table each time
  local c = { muscles = false, servos = ra.servos, cables = ra.cables, cpg = ra.cpg }
  edit(c)
  return c
end
says("servo kp NaN", err_of(nms.actuation.new, rsim, robot_cfg(function(c) c.servos[1].kp = 0 / 0 end)),
  robot_src .. ": servos[1].kp: must be a finite number in [0, 1e+06] 1/s (got nan)")
says("servo unknown joint", err_of(nms.actuation.new, rsim, robot_cfg(function(c) c.servos[1].joint = "elbow" end)),
  robot_src .. ": servos[1].joint: unknown joint 'elbow' (joints: ")
says("cable negative k", err_of(nms.actuation.new, rsim, robot_cfg(function(c) c.cables[1].k = -1 end)),
  robot_src .. ": cables[1].k: must be a number in [0, 1e+09] N/m (got -1)")
says("cable joint enum", err_of(nms.actuation.new, rsim, robot_cfg(function(c) c.cables[1].joints[1].joint = "toe" end)),
  robot_src .. ': cables[1].joints[1].joint: must be "ankle", "knee" or "hip" (got "toe")')
-- nms.mtu.cable_force reads the same cable table: the same checks
says("cable_force negative k (the same reader)", err_of(nms.mtu.cable_force, { k = -1, joints = { { joint = "ankle", r = 0.01, theta0_deg = 90 } } }, { ankle = 90 }),
  "cable.k: must be a number in [0, 1e+09] N/m (got -1)")
says("cpg freq", err_of(nms.actuation.new, rsim, robot_cfg(function(c) c.cpg = nms.merge(c.cpg, { freq = 200 }) end)),
  robot_src .. ": cpg.freq: must be a number in [0, 100] Hz (got 200)")

-- nms.mtu and nms.render options
says("mtu c open range", err_of(nms.mtu.eval, "SOL", { act = 0.5, lce = 0.05, lmtu = 0.3, c = 1 }), "c: must be a number in (0, 1) (got 1)")
says("render width", err_of(nms.render.drawlist, { segments = {} }, { width = 0 }), "opts.width: must be an integer in [1, 8192] px (got 0)")
says("render unknown opts sorted", err_of(nms.render.drawlist, { segments = {} }, { wdth = 3, zoom = 2 }), "opts: unknown fields 'wdth', 'zoom'; did you mean 'width'? (fields: width, height,")
T.finish()
