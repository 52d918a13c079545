-- The seed paper's bipedal robot (EcoWalker-1, Kiss et al. 2022) as data
-- (shared/model/robot.md; issue 8). Known: 2.22 kg, 0.49 m tall, 0.35 m leg
-- length (hip to sole), hips and knees position-controlled by an open-loop
-- CPG at 1.0 Hz, passive ankles with SOL (4.5 N/mm) and GAS (1.4 N/mm) cable
-- springs on 13 mm pulleys engaging at -22 deg plantar flexion, 0.55 m/s on a
-- treadmill, planar. Every other number below is a choice of this project,
-- stated once here with its reason.
--
-- Frames and angles as in scenes/human.lua: a segment's x axis runs from its
-- distal joint to its proximal end (foot: heel -> ball, i.e. forward), its
-- world angle is Geyer's alpha; joints are Geyer's inner angles (ankle =
-- a_shank - a_foot, 90 neutral, larger = plantar flexion; knee = 180 +
-- a_shank - a_thigh, 180 straight; hip = 180 + a_hat - a_thigh, 180 straight,
-- smaller = flexion).
local D2R = math.pi / 180

-- ---------------------------------------------------------------- geometry
local R_C = 0.055          -- m, radius of curvature of the heel and ball pads: rounded rubber rockers whose centres
                           --    sit 25 mm above the ankle axis (the soles ANKLE_H below it). The foot rolls over
                           --    them instead of pivoting on a 5 mm pad (the engine's default, used until the ankle
                           --    was re-fitted): the springs unload into the roll-off, not into a free flick of the
                           --    light foot, which lowers Pmax (by ~0.015 W/kg per mm here) and leaves Pmin alone
                           --    (scripts/robot_sweep.lua sensitivities: docs/RESULTS.md "The robot"). 55 mm with
                           --    the 28 mm toe lever (was 28 mm with 25 mm at the 0.5 ms step): the re-fit at the
                           --    converged step (62.5 us)
local ANKLE_H = 0.030      -- m, ankle axis above the sole: room for the 13 mm pulley (26 mm diameter) + 2 mm
local L_SHANK = (0.35 - ANKLE_H) / 2 -- m, ankle -> knee (0.16 m): thigh = shank as in Geyer's model (0.5/0.5 m)
local L_THIGH = L_SHANK    -- m, knee -> hip: same reason
local L_TRUNK = 0.140      -- m, hip -> top of the trunk: 0.49 m height - 0.35 m leg length
local FOOT_L = 0.100       -- m, heel -> ball contact centres: 0.29 leg lengths (human 0.20 / 0.9 = 0.22);
                           --    a longer foot widens the support under a passive ankle
local ANKLE_X = 0.028      -- m, ankle behind the ball: the toe lever, 28 % of the foot (human 0.16 / 0.20 =
                           --    80 %). It sets how much ankle moment the ball can ask of the springs: with the
                           --    heel up, the body's weight on the ball (~22-28 N) needs 22-28 N x ANKLE_X from
                           --    SOL + GAS (~1 N m/rad): at 50 mm that is beyond them, and the ankle went onto
                           --    its 60 deg dorsiflexion stop in every stride (55.8 deg, 4.7 % of the time, up
                           --    to 5.6 N m); at 28 mm it stays above 62 deg. A longer lever loads the springs
                           --    harder in late stance: Pmax and |Pmin| both rise (27 / 29 mm: Pmax 2.90 / 3.05,
                           --    Pmin -1.06 / -1.10 W/kg, PPA 2.73 / 2.76, ankle down to 63.5 / 61.7 deg; at
                           --    27 mm Pmin moves to the heel's second touch-down at 23 % of the stride); at
                           --    30 mm the ankle comes within 0.6 deg of the stop
local LEG = L_THIGH + L_SHANK + ANKLE_H -- 0.35 m, hip to sole (checked by tests/lua/studies/test_robot.lua)

-- ---------------------------------------------------------------- masses
-- Total 2.22 kg (seed), most of it in the trunk: two hip servos
-- (Dynamixel-class, ~0.08 kg each), controller, battery and frame.
local M_THIGH = 0.25   -- kg: the knee servo (~0.08 kg, mounted high on the thigh) + frame
local M_SHANK = 0.12   -- kg: frame, the SOL/GAS springs and cable guides
local M_FOOT = 0.06    -- kg: a light foot plate with the ankle pulley
local M_TRUNK = 2.22 - 2 * (M_THIGH + M_SHANK + M_FOOT) -- kg: the rest (1.36 kg)
-- centres of mass (local x, m) and inertias about them (kg m^2): slender rods
-- m l^2 / 12 for thigh and shank, a plate m (l^2 + h^2) / 12 for the foot
-- (h = ANKLE_H), a box m (h^2 + d^2) / 12 for the trunk (d = 0.10 m deep)
local C_TRUNK = 0.05   -- m above the hip: servos and battery sit low in the trunk
local C_THIGH = 0.10   -- m above the knee: the knee servo sits high on the thigh
local C_SHANK = 0.08   -- m above the ankle: mid-shank (springs spread along it)
local I_TRUNK = M_TRUNK * (L_TRUNK ^ 2 + 0.10 ^ 2) / 12
local I_THIGH = M_THIGH * L_THIGH ^ 2 / 12
local I_SHANK = M_SHANK * L_SHANK ^ 2 / 12
local I_FOOT = M_FOOT * (FOOT_L ^ 2 + ANKLE_H ^ 2) / 12

local function leg(side)
  local s = side == "left" and "l" or "r"
  return {
    { name = "thigh_" .. s, mass = M_THIGH, inertia = I_THIGH, length = L_THIGH, com = { C_THIGH, 0 },
      side = side, points = { knee = { 0, 0 }, hip = { L_THIGH, 0 } } },
    { name = "shank_" .. s, mass = M_SHANK, inertia = I_SHANK, length = L_SHANK, com = { C_SHANK, 0 },
      side = side, points = { ankle = { 0, 0 }, knee = { L_SHANK, 0 } } },
    -- foot: ball (toe contact) at the origin, heel FOOT_L behind, the ankle
    -- ANKLE_X behind the ball and ANKLE_H - R_C above the contact centres
    { name = "foot_" .. s, mass = M_FOOT, inertia = I_FOOT, length = FOOT_L,
      com = { -ANKLE_X, 0.5 * (ANKLE_H - R_C) }, side = side, -- under the ankle: the free foot hangs level
      points = { ball = { 0, 0 }, heel = { -FOOT_L, 0 }, ankle = { -ANKLE_X, ANKLE_H - R_C } } },
  }
end

local segments = {
  { name = "hat", mass = M_TRUNK, inertia = I_TRUNK, length = L_TRUNK, com = { C_TRUNK, 0 },
    side = "centre", points = { hip = { 0, 0 }, top = { L_TRUNK, 0 }, boom = { C_TRUNK, 0 } } },
}
for _, side in ipairs({ "left", "right" }) do
  for _, seg in ipairs(leg(side)) do segments[#segments + 1] = seg end
end

-- ---------------------------------------------------------------- joints
-- Mechanical stops (limits_deg, soft stops of stiffness limits.k):
--   hip   {90, 220}: 90 deg flexion .. 40 deg extension; the CPG's targets
--         (123 .. 223 deg) touch it, the servo reaches 125 .. 192: silent in walking
--   knee  {false, 180}: a stop at full extension (no hyperextension); targets 81 .. 169 deg
--         (reached 90 .. 172), silent in walking
--   ankle {60, 135}: 30 deg dorsiflexion .. 45 deg plantar flexion, the
--         travel of a cable-driven ankle with its pulley. In stance the ankle
--         stays above 62 deg (ANKLE_X): the dorsiflexion stop is silent, so
--         the seed's spring formula sees all of the stance ankle torque. In
--         swing both cables are slack (ankle > 112 deg) and nothing holds the
--         light foot: the springs' release throws it onto the plantar flexion
--         stop, where it rests through the swing (29 % of the time; 13 % at
--         the 0.5 ms point before) and the foot lands ball first (the seed's
--         robot lacks swing dorsiflexion too). Moving that stop out does not free the foot, it
--         only lets the toe hang lower: at 145/155/165 deg the foot reaches that stop too
--         (27/24/20 % of the time), the push-off peak comes late (64/67/67 % of the stride)
--         and at 165 deg the robot falls behind the belt (0.524 m/s; 60 s runs)
-- range_deg: leaving it ends the run as a fall (a broken pose).
local ANKLE_STOP_LO = 60  -- deg
local ANKLE_STOP_HI = 135 -- deg
local joints = {}
for _, s in ipairs({ "l", "r" }) do
  local side = s == "l" and "left" or "right"
  joints[#joints + 1] = { name = "hip_" .. s, kind = "hip", leg = side,
    a = "hat", pa = "hip", b = "thigh_" .. s, pb = "hip", offset_deg = 180,
    limits_deg = { 90, 220 }, range_deg = { 60, 250 } }
  joints[#joints + 1] = { name = "knee_" .. s, kind = "knee", leg = side,
    a = "shank_" .. s, pa = "knee", b = "thigh_" .. s, pb = "knee", offset_deg = 180,
    limits_deg = { false, 180 }, range_deg = { 40, 195 } }
  joints[#joints + 1] = { name = "ankle_" .. s, kind = "ankle", leg = side,
    a = "shank_" .. s, pa = "ankle", b = "foot_" .. s, pb = "ankle", offset_deg = 0,
    limits_deg = { ANKLE_STOP_LO, ANKLE_STOP_HI }, range_deg = { 30, 170 } }
end

-- ---------------------------------------------------------------- boom
-- The real robot walks on a boom that keeps it in the sagittal plane; the
-- engine is planar already. BOOM_PITCH adds the boom's pitch constraint
-- (the robot cannot balance its trunk open-loop on passive ankles): the
-- engine has no external torque on a segment, so the boom is a "segment" of
-- negligible mass and huge inertia (a pitch reference that barely turns)
-- joined to the trunk at its centre of mass by a hinge whose servo holds the
-- trunk upright: P = kp kv = 50 N m/rad, D = kv = 1 N m s/rad (2.3 deg under
-- a 2 N m disturbance: a stiff but not rigid boom). It adds no force, only a
-- pitch torque, and 1e-4 kg.
local BOOM_PITCH = true
-- The operator holds the robot on the running belt and lets it go: a
-- horizontal spring-damper (200 N/m, 20 N s/m) on the trunk towards its
-- starting place for HOLD_S, faded out over 1 s (scripts/nms/model/biped_robot.lua
-- R.start_hold). 0 = released at once.
local HOLD_S = 3 -- s
local BOOM_MASS, BOOM_INERTIA = 1e-4, 1e6 -- kg, kg m^2 (the engine's maximum): 60 s of a 1 N m mean torque turn it 0.1 deg
if BOOM_PITCH then
  segments[#segments + 1] = { name = "boom", mass = BOOM_MASS, inertia = BOOM_INERTIA, length = 0.05,
    com = { 0, 0 }, side = "centre", points = { pivot = { 0, 0 } } }
  joints[#joints + 1] = { name = "boom", kind = "other", a = "hat", pa = "boom", b = "boom", pb = "pivot",
    offset_deg = 90 } -- angle = 90 + a_hat - a_boom: 180 with the trunk upright and the boom at 0
end

-- ---------------------------------------------------------------- CPG
-- Patterns: Fourier series (6 harmonics) of the NMS-3 hip and knee angles
-- (the paper's NMS-3: GAS and SOL MTUs replaced by springs) over one stride,
-- phase 0 = left heel strike. Source run (= a plain scripts/fit_robot_cpg.lua):
--   build/nms run scripts/fit_robot_cpg.lua -D source=nms3 -D gains=seed_ref -D duration=30 -D t_min=10
-- NMS-3 of Geyer's Simulink model (scenes/human.lua at its defaults: split thigh with
-- the load sheet, Simulink hip wiring, Geyer's friction with located switches, dt
-- 0.125 ms; no scene overrides), the seed's gains with the init file's constants
-- (seed_ref), the paper's springs on after the third step; 30 s run, mean of
-- 16 left strides after 10 s, stride 1.203 s; fit rms 0.47 deg hip, 0.93 deg knee.
-- The patterns before the init-file constants and Geyer's friction (the dragged
-- law, stride 1.259 s) differed from these by up to 5.02 deg. Earlier still: NMS-ref's (8725aa4, gains seed_ref, when NMS-3 did not
-- walk), then NMS-3 of the old model (until 8c37c0a: gains nms_ref_robust, dt 0.5 ms,
-- latch friction, clamped stops; its coefficients differ from these by up to 5.69 deg),
-- scaled hip x1.5, knee x1.3, hip shift 0, knee shift -20.5. With that scaling the
-- new patterns fall at 1.1 s, so the scaling below was re-tuned (scripts/robot_sweep.lua).
-- Time-normalised to the robot's 1.0 Hz (the oscillator's phase replaces time).
-- Scaling to the robot: `amp` multiplies the harmonic part (HIP_AMP, KNEE_AMP),
-- `offset_deg` is the NMS-3 mean plus a shift (HIP_SHIFT, KNEE_SHIFT).
local CPG_FIT = { source = "nms3", gains = "seed_ref", duration_s = 30, t_min_s = 10, harmonics = 6,
  text = "NMS-3 (gains seed_ref, the paper's springs, scenes/human.lua defaults), 30 s run, "
    .. "mean of 16 left strides after 10 s" }
local NMS_HIP = { offset_deg = 161.513, a = { -19.312, 8.122, 1.232, -0.461, 0.444, 0.078 },
                  b = { 2.284, 4.718, -2.133, 0.860, -0.134, -0.458 } }
local NMS_KNEE = { offset_deg = 159.479, a = { -3.204, 18.215, 2.621, 0.454, 1.061, -0.243 },
                   b = { 26.423, 2.106, -5.935, -0.356, -0.783, -0.927 } }
local HIP_AMP = 2.05    -- x the NMS-3 hip excursion (141 .. 196 deg): the robot's stride (0.55 m = 1.57 leg
                        --    lengths) is relatively longer than the human model's, and more swing hip
                        --    flexion lifts the plantar-flexed swing foot (targets 123 .. 223 deg)
local KNEE_AMP = 1.30   -- x the NMS-3 knee excursion (115 .. 180 deg): swing flexion to ~90 deg for toe
                        --    clearance (targets 81 .. 169 deg)
local HIP_SHIFT = 3.25  -- deg added to the NMS-3 hip offset (164 deg); 2.75 (the value before) walks as well
                        --    but faster than the belt: the speed-matching rule needs 0.9 deg of boom tilt
                        --    to hold it (0.4 deg here)
local KNEE_SHIFT = -15.0 -- deg added to the NMS-3 knee offset (161 deg, straighter than NMS-ref's 154): a
                        --    flexed-knee gait clears the toe.
                        -- Re-fitted at the converged step (dt 62.5 us, below) with the foot (ANKLE_X, R_C)
                        -- and the pads' damping (ground.damping) for the seed's ankle power; see
                        -- docs/RESULTS.md "The robot" for the numbers at dt, dt/2 and dt/4 and the
                        -- one-step neighbours. The point before (x2.00, x1.20, +2.75, -15 deg, 25 mm toe
                        -- lever, 28 mm pads, 300 N s/m) matched the seed only at its 0.5 ms step: at
                        -- 0.125 ms and below it trailed the belt (0.457 m/s) with Pmax 3.44, Pmin -0.88,
                        -- PPA 3.93. It had been found by 200 + 150 Latin-hypercube points (25 s, 0.5 ms)
                        -- over the CPG scaling, ANKLE_X, R_C, KNEE_LAG, OMEGA_MAX, TAU_MAX, M_FOOT, PHI_K0
                        -- and FOOT_L; before it (5 mm pads, 50 mm toe lever) the scaling was x1.90,
                        -- x1.25, +2, -14.5 deg: 0.537 m/s, Pmax 4.30, Pmin -1.72 W/kg, PPA 2.49, peak
                        -- 53.4 %, the ankle on both stops (56 .. 136 deg).
local CPG_FREQ = 1.0    -- Hz (seed)
local KNEE_LAG = 0      -- deg, the knees' phase lag behind the hips on top of the lag inside the knee pattern
                        --    (+2 / -2 deg: Pmin -1.07 / -1.08 W/kg, PPA 2.86 / 2.84, peak 61.8 / 55.8 %; the fit's
                        --    own lag is kept)

local function pattern(p, amp, shift)
  return { amp = amp, offset_deg = p.offset_deg + shift, a = p.a, b = p.b }
end
local function eval_pattern(p, amp, shift, th)
  local v = p.offset_deg + shift
  for k = 1, #p.a do v = v + amp * (p.a[k] * math.cos(k * th) + p.b[k] * math.sin(k * th)) end
  return v
end

-- ---------------------------------------------------------------- servos
-- Small Dynamixel-class servos (e.g. MX-28: 2.5 N m stall, 55 rpm = 5.8 rad/s
-- no load at 12 V). The engine's servo: commanded rate w = kp (target - angle)
-- clamped to omega_max, torque = kv (w - rate) clamped to tau_max.
local TAU_MAX = 2.0     -- N m, stall torque
local OMEGA_MAX = 6.0   -- rad/s, no-load speed
local KV = TAU_MAX / OMEGA_MAX -- 0.33 N m s/rad, rate loop: a DC motor at full voltage (torque falls
                        --    linearly from stall at rest to 0 at the no-load speed)
local KP = 40           -- 1/s, position loop: stiffness kp kv = 13 N m/rad (2 N m at 9 deg error; the
                        --    Dynamixel default P gain saturates within ~10 deg), time constant 25 ms
local servos = {}
for i, j in ipairs({ "hip_l", "knee_l", "hip_r", "knee_r" }) do
  servos[i] = { joint = j, kp = KP, kv = KV, tau_max = TAU_MAX, omega_max = OMEGA_MAX, cpg = i }
end
if BOOM_PITCH then
  servos[#servos + 1] = { joint = "boom", kp = 50, kv = 1.0, tau_max = 20, omega_max = 100, target_deg = 180 }
end

-- ---------------------------------------------------------------- cables
-- SOL: 4.5 N/mm on a 13 mm ankle pulley, taut below phi_A = 112 deg (-22 deg
-- plantar flexion, seed): stretch x = -r (phi_A - 112 deg), r < 0 on the ankle.
-- GAS: 1.4 N/mm on 13 mm pulleys at ankle and knee: x = -r (phi_A - 112) +
-- r (phi_K - 180): taut when the ankle dorsiflexes past 112 deg by more than
-- the knee is flexed. Knee reference 180 deg (straight): GAS stays slack while
-- the knee is flexed in swing, loads in stance (knee ~170 deg), and knee
-- flexion at push-off releases it (the catapult release).
local K_SOL = 4500     -- N/m (seed)
local K_GAS = 1400     -- N/m (seed)
local R_PULLEY = 0.013 -- m, ankle and knee pulleys (seed)
local PHI_A0 = 112     -- deg, both cables taut below it (seed: -22 deg plantar flexion)
local PHI_K0 = 180     -- deg, the GAS cable's knee reference (not in the seed: a choice)
local cables = {}
for _, s in ipairs({ "l", "r" }) do
  cables[#cables + 1] = { name = "SOL", leg = s, k = K_SOL,
    joints = { { joint = "ankle", r = -R_PULLEY, theta0_deg = PHI_A0 } } }
  cables[#cables + 1] = { name = "GAS", leg = s, k = K_GAS,
    joints = { { joint = "ankle", r = -R_PULLEY, theta0_deg = PHI_A0 },
               { joint = "knee", r = R_PULLEY, theta0_deg = PHI_K0 } } }
end

-- ---------------------------------------------------------------- initial
-- The CPG starts locked at theta_l = 0 (left heel strike), theta_r = pi: the
-- servo targets of that instant are the initial hip and knee angles, the
-- trunk is upright and each foot is flat unless that would put its ankle
-- past a stop (the trailing right foot at the left heel strike: its shank
-- leans forward by more than the 30 deg dorsiflexion room), then it is
-- tilted toe-down onto the stop. The lowest contact point (forward
-- kinematics below) stands on the belt, 1 mm up; the other foot hangs above
-- and lands within the first step.
local TH = { l = 0, r = math.pi }
local init_j, low = {}, {}
for _, s in ipairs({ "l", "r" }) do
  local hip = eval_pattern(NMS_HIP, HIP_AMP, HIP_SHIFT, TH[s])
  local knee = eval_pattern(NMS_KNEE, KNEE_AMP, KNEE_SHIFT, TH[s] - KNEE_LAG * D2R) -- the knee lags its hip
  -- trunk upright (a_hat = 90): a_thigh = 270 - hip, a_shank = a_thigh - 180 + knee;
  -- foot flat (a_foot = 0) within the stops: ankle = a_shank - a_foot
  local a_th = 270 - hip
  local a_sh = a_th - 180 + knee
  local ankle = math.max(ANKLE_STOP_LO, math.min(ANKLE_STOP_HI, a_sh))
  local a_ft = a_sh - ankle
  init_j["hip_" .. s], init_j["knee_" .. s], init_j["ankle_" .. s] = hip, knee, ankle
  -- heights of the ankle and the contact centres relative to the hip (m)
  local ay = -L_THIGH * math.sin(a_th * D2R) - L_SHANK * math.sin(a_sh * D2R)
  local c, sn = math.cos(a_ft * D2R), math.sin(a_ft * D2R)
  local function pt(px, py) return ay + sn * (px + ANKLE_X) + c * (py - (ANKLE_H - R_C)) end -- foot frame: ball at 0
  local yb, yh = pt(0, 0), pt(-FOOT_L, 0)
  low[s] = yb <= yh and { y = yb, point = "ball", angle = a_ft } or { y = yh, point = "heel", angle = a_ft }
end
if BOOM_PITCH then init_j.boom = 180 end
local ROOT = low.l.y <= low.r.y and "l" or "r"

return {
  name = "robot",
  dt = 0.0000625,       -- s: the converged step. The gait at dt, dt/2 and dt/4 (60 s each, the scene with only
                        --    dt changed): 0.551 / 0.551 / 0.548 m/s, Pmax 2.98 / 2.97 / 3.00 W/kg, Pmin -1.07 /
                        --    -1.07 / -1.07 (at 48 / 47 / 46 % of the stride: the springs' loading every time),
                        --    PPA 2.78 / 2.77 / 2.82, peak 57.3 / 56.5 / 55.6 %. At 0.125 ms the same robot
                        --    has Pmin -1.32 at 24 % (the heel's second touch-down), PPA 2.31, peak 62.6 %, and
                        --    runs ahead of the belt (drift 0.11 m per 10 s); at 0.25 ms peak 65.8 %.
                        --    Cost: 8x the 0.5 ms step (a 60 s run ~18 s, real-time factor ~3.4).
                        --    The servo loop (sqrt(kp kv / I) ~ 90 rad/s) and the pads (sqrt(k / m) ~ 700
                        --    rad/s for the foot on one pad) get > 100 steps per period
  gravity = 9.81,
  segments = segments,
  joints = joints,
  contacts = {
    { segment = "foot_l", point = "heel", leg = "left", heel = true },
    { segment = "foot_l", point = "ball", leg = "left" },
    { segment = "foot_r", point = "heel", leg = "right", heel = true },
    { segment = "foot_r", point = "ball", leg = "right" },
  },
  -- ODE contact rows with softness in physical units: stiffness 3e4 N/m per
  -- contact point (0.7 mm static sink in single support on two points: a
  -- rubber pad on a belt); damping 600 N s/m, 1.7x critical 2 sqrt(k m) =
  -- 2 sqrt(3e4 * 1.1 kg) = 360 N s/m for half the robot on one point (7x for
  -- the 0.06 kg foot alone): a well-damped (lossy) rubber pad on which the
  -- landing foot does not rebound. At 300 N s/m (near critical, the value
  -- before the re-fit) the gait is not converged: at dt and dt/2 it walks
  -- as this one does, at dt/4 it trails the belt (0.519 m/s, drift 0.34 m
  -- per 10 s; measured with HIP_SHIFT 2.75); 450 .. 800 N s/m change Pmax
  -- and Pmin by < 1 % at dt.
  -- mu 0.8, rubber on a belt. (The Geyer ground, scaled to 2.22 kg by the
  -- engine's defaults, would do as well; the ODE rows are the hardware-like
  -- contact.)
  ground = { model = "ode", belt_speed = 0.55, stiffness = 3e4, damping = 600, mu = 0.8, radius = R_C },
  -- soft stops: 10 N m/rad, a stiff plastic stop on a 2 kg robot (the human's
  -- 17 N m/rad carries 80 kg); damping scale 1 deg/s as the human's
  limits = { k = 10, w_max = math.pi / 180 },
  fall = { joint_ranges = true, com_min_height = 0.18, trunk = "hat" }, -- half the standing CoM height (~0.36 m)
  actuation = {
    muscles = false,
    servos = servos,
    cpg = {
      freq = CPG_FREQ,
      knee_lag_deg = KNEE_LAG, -- extra to the lag inside the knee's Fourier pattern (same phase origin as the hip)
      coupling = 4,       -- 1/s, the engine's default: a locked pair converges at 8 /s
      conv = 2,           -- 1/s, amplitude/offset glide (only matters if they are changed)
      outputs = {
        pattern(NMS_HIP, HIP_AMP, HIP_SHIFT), pattern(NMS_KNEE, KNEE_AMP, KNEE_SHIFT),
        pattern(NMS_HIP, HIP_AMP, HIP_SHIFT), pattern(NMS_KNEE, KNEE_AMP, KNEE_SHIFT),
      },
    },
    cables = cables,
  },
  -- robot data for scripts and tests (not read by the engine)
  robot = { mass = 2.22, leg_length = LEG, height = LEG + L_TRUNK, contact_radius = R_C,
            k_sol = K_SOL, k_gas = K_GAS, r_pulley = R_PULLEY, phi_a0_deg = PHI_A0, phi_k0_deg = PHI_K0,
            boom_segment = BOOM_PITCH and "boom" or nil, cpg_freq = CPG_FREQ, cpg_fit = CPG_FIT,
            hip = NMS_HIP, knee = NMS_KNEE, hip_amp = HIP_AMP, knee_amp = KNEE_AMP,
            hip_shift = HIP_SHIFT, knee_shift = KNEE_SHIFT, servo_kp = KP, servo_kv = KV,
            servo_tau_max = TAU_MAX, servo_omega_max = OMEGA_MAX,
            start_hold = { t_s = HOLD_S, ramp_s = 1, k = 200, c = 20 } },
  initial = {
    root = "foot_" .. ROOT, point = low[ROOT].point, pos = { 0, R_C + 0.001 }, angle_deg = low[ROOT].angle, vx = 0,
    joints_deg = init_j,
  },
}
