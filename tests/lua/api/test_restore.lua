-- Restore undoes every script action: after save, act, step, restore the
-- hash is the saved one, and the run from there is bit-identical to a run
-- that never acted (set_stim, set_torque, push, set_velocity,
-- set_joint_rate, set_belt_speed, set_ground, fall). The state holds no
-- model constants: sims of models that differ only in constants (muscle
-- F_max, reflex gains, segment masses) start from the same state bytes.
local T = require("nms.test")

local N, M, K = 60, 40, 120 -- steps before the save, while acting, after the restore

-- the human with its muscle layer (scene overrides, muscle options)
local function human(over, opts)
  local s = type(over) == "table" and over.name and nms.load(over) or nms.load("human", over)
  nms.muscles.attach(s, opts or {})
  return s
end

-- reference: an unperturbed human run of N + K steps
local ref = human()
ref:step(N)
local h_saved_ref = ref:hash()
ref:step(K)
local h_ref, x_ref = ref:hash(), ref:segment("hat").x

local actions = {
  set_stim = function(s) s:set_stim("SOL", "l", 0.9); s:set_stim("VAS", "r", 0.02) end,
  set_stim_release = function(s) s:set_stim("TA", "l", 0.5); s:step(5); s:set_stim("TA", "l", nil) end,
  set_torque = function(s) s:set_torque("hip_l", 25) end,
  push = function(s)
    s:push({ segment = "hat", point = "top", force = { 120, 0 }, duration = 0.2, profile = "half_sine" })
  end,
  set_velocity = function(s) s:set_velocity("hat", { vx = 1.7 }) end,
  set_joint_rate = function(s) s:set_joint_rate("knee_r", 2) end,
  set_belt_speed = function(s) s:set_belt_speed(0.8) end,
  set_ground = function(s) s:set_ground({ { -10, 0 }, { 0.5, 0 }, { 10, 0.3 } }) end,
  fall = function(s) s:fall("a script said so") end,
}
local names = {}
for k in pairs(actions) do names[#names + 1] = k end
table.sort(names)

for _, name in ipairs(names) do
  local s = human()
  s:step(N)
  local snap = s:save()
  local h0 = s:hash()
  T.check(name .. ": the saved hash is the unperturbed one", h0 == h_saved_ref, h0 .. " vs " .. h_saved_ref)
  actions[name](s)
  s:step(M)
  T.check(name .. ": the action changed the run", s:hash() ~= h0)
  s:restore(snap)
  T.check(name .. ": restore gives the saved hash", s:hash() == h0, s:hash() .. " vs " .. h0)
  s:step(K)
  T.check(name .. ": the continued run equals an unperturbed one", s:hash() == h_ref,
          s:hash() .. " vs " .. h_ref)
  T.check(name .. ": the same trunk position, bit for bit", s:segment("hat").x == x_ref)
end

-- a stimulation fixed in the scene (muscles.<NAME>.stim) is the run's start
-- value: set_stim changes it and restore puts it back
do
  local opts = { muscles = { SOL = { stim = 0.3 } } }
  local a, b = human(nil, opts), human(nil, opts)
  local snap = a:save()
  a:set_stim("SOL", "l", nil) -- release the scene's fixed stimulation
  a:step(30)
  a:restore(snap)
  a:step(30)
  b:step(30)
  T.check("scene stim: restore undoes a release", a:hash() == b:hash())
  T.near("scene stim: held at the scene's value", b:muscle("SOL", "l").stim, 0.3, 0)
end

-- a script's hook into the step (a spring engagement predicate) that fails
-- ends the run as diverged, before the physics of that step
do
  local s = human(nil, { muscles = { GAS = { mode = "spring", k = 60e3, l0 = 0.44, after_steps = 0,
    engage = function() error("boom") end } } })
  T.check("failing hook: step reports the end", s:step(10) == false)
  local st, why = s:status()
  T.check("failing hook: diverged, the hook's message", st == "diverged"
          and tostring(why):find("spring engagement predicate: .*boom") ~= nil, tostring(why))
  T.check("failing hook: no step was taken", s:steps() == 0, tostring(s:steps()))
end

-- no constants in the state: models that differ only in constants start
-- from the same state bytes (and their runs then part): nothing of a
-- model (muscle constants, gains, delay lengths, dt, masses) is in the state.
-- The delays and dt size the state's tail (the delay samples, zeros at the
-- start): those two variants start from the same bytes but a tail of their
-- own length, so their hashes differ and a snapshot of one is refused by
-- the other, naming the sample counts.
do
  local base = human()
  -- what refuses: the same scene with other delays, its tail length; another dt, the scene
  local sized = { ["reflex delays and load filter"] = "tail", ["the step (dt 0.1 ms: every delay line longer)"] = "scene" }
  local variants = {
    ["muscle F_max of GAS, HAM, GLU, HFL"] = { muscles = { GAS = { F_max = 1800 }, HAM = { F_max = 3500 },
                                             GLU = { F_max = 1700 }, HFL = { F_max = 2500 } } },
    ["reflex gains"] = { gains = { G_SOL = 1.5, k_p = 3.0, S0 = 0.02, G_VAS = 2.0 } },
    ["reflex delays and load filter"] = { gains = { t_l = 0.025, t_m = 0.012, t_s = 0.004, load_tau = 0.01 } },
    ["the step (dt 0.1 ms: every delay line longer)"] = { scene = { dt = 0.0001 } },
    ["gravity and the trunk's mass (body and HAT weight)"] = { scene = "heavy" },
  }
  local vn = {}
  for k in pairs(variants) do vn[#vn + 1] = k end
  table.sort(vn)
  for _, k in ipairs(vn) do
    local v = variants[k]
    local scene = v.scene
    v.scene = nil
    if scene == "heavy" then
      scene = dofile(nms.home .. "/scenes/human.lua")
      scene.gravity = 9.7
      scene.segments[1].mass = 60
    end
    local ok, s = pcall(human, scene, v)
    T.check(k .. ": the variant loads", ok, tostring(s))
    if ok and sized[k] then
      local n, nb = s:stats().state.delay_samples.used, base:stats().state.delay_samples.used
      T.check(k .. ": a tail of its own length", n ~= nb, n .. " vs " .. nb)
      local okr, err = pcall(base.restore, base, s:save())
      local want = sized[k] == "tail" and ("the snapshot holds %d reflex delay samples, this sim %d"):format(n, nb)
        or "the snapshot is of scene 'human' (9 segments), this sim of 'human' (9 segments) with other parameters"
      T.check(k .. ": its snapshot is refused by the base model", not okr and tostring(err):find(want, 1, true) ~= nil,
              tostring(err))
    elseif ok then
      T.check(k .. ": same initial state hash as the base model", s:hash() == base:hash(),
              s:hash() .. " vs " .. base:hash())
      s:step(200)
      local b2 = human()
      b2:step(200)
      T.check(k .. ": a different model (the run parts)", s:hash() ~= b2:hash())
    end
  end
end
T.finish()
