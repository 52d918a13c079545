-- The Geyer & Herr 2010 model as the paper's appendix prints its laws
-- (shared/model/geyer2010.md; numbers from Geyer's nms_model_MechInit.m [MI]
-- and ControlInit.m [CI]): a one-piece thigh (CoM 0.30 m, 0.15 kg m^2), the
-- leg's vertical ground force x k_bw / body weight as the load signal ([NMM])
-- and S0_BAL added outside the load product (8.1). Selectable with
-- -D model=human_appendix; scenes/human.lua (Geyer's Simulink model, the one
-- the seed ran) is the default. README "Model variants" says how they differ.
-- Segment frames: origin at the distal joint (the ball for the foot), x along
-- the segment towards its proximal end, so a segment's world angle is Geyer's
-- alpha (foot: heel -> ball; shank: ankle -> knee; thigh: knee -> hip;
-- HAT: hip -> HAT centre of mass).
local function leg(side)
  local s = side == "left" and "l" or "r"
  return {
    { name = "thigh_" .. s, mass = 8.5, inertia = 0.15, length = 0.5, com = { 0.30, 0 },
      side = side, points = { knee = { 0, 0 }, hip = { 0.5, 0 } } },
    { name = "shank_" .. s, mass = 3.5, inertia = 0.05, length = 0.5, com = { 0.30, 0 },
      side = side, points = { ankle = { 0, 0 }, knee = { 0.5, 0 } } },
    -- the foot is a line: ball 0, CoM 0.14, ankle 0.16, heel 0.20 m behind the ball
    { name = "foot_" .. s, mass = 1.25, inertia = 0.005, length = 0.2, com = { -0.14, 0 },
      side = side, points = { ball = { 0, 0 }, ankle = { -0.16, 0 }, heel = { -0.20, 0 } } },
  }
end

local segments = {
  { name = "hat", mass = 53.5, inertia = 3.0, length = 0.8, com = { 0.35, 0 }, side = "centre",
    points = { hip = { 0, 0 }, top = { 0.8, 0 } } },
}
for _, side in ipairs({ "left", "right" }) do
  for _, seg in ipairs(leg(side)) do segments[#segments + 1] = seg end
end

local joints = {}
for _, s in ipairs({ "l", "r" }) do
  local side = s == "l" and "left" or "right"
  -- angles: ankle = a_shank - a_foot; knee = 180 + a_shank - a_thigh;
  -- hip = 180 + a_hat - a_thigh. Soft limits 2.3 [MI]; fall ranges [SL].
  joints[#joints + 1] = { name = "hip_" .. s, kind = "hip", leg = side,
    a = "hat", pa = "hip", b = "thigh_" .. s, pb = "hip", offset_deg = 180,
    limits_deg = { false, 230 }, range_deg = { 10, 260 } }
  joints[#joints + 1] = { name = "knee_" .. s, kind = "knee", leg = side,
    a = "shank_" .. s, pa = "knee", b = "thigh_" .. s, pb = "knee", offset_deg = 180,
    limits_deg = { false, 175 }, range_deg = { 40, 185 } }
  joints[#joints + 1] = { name = "ankle_" .. s, kind = "ankle", leg = side,
    a = "shank_" .. s, pa = "ankle", b = "foot_" .. s, pb = "ankle", offset_deg = 0,
    limits_deg = { 70, 130 }, range_deg = { 30, 170 } }
end

return {
  name = "human_appendix",
  -- s: the step at which halving changes every NMS-ref metric by < 1 %
  -- (README "Step size"; scripts/dt_ladder.lua)
  dt = 0.000125,
  gravity = 9.81,
  -- pin joints (3 ODE rows each) plus an exact projection onto the sagittal
  -- plane after every step; joint_rows = "hinge" with planar_joints = true
  -- (5 rows + a Plane2D joint per body) gives the same gait at 1.7x the cost
  joint_rows = "point",
  planar_joints = false,
  segments = segments,
  joints = joints,
  contacts = {
    { segment = "foot_l", point = "heel", leg = "left", heel = true },
    { segment = "foot_l", point = "ball", leg = "left" },
    { segment = "foot_r", point = "heel", leg = "right", heel = true },
    { segment = "foot_r", point = "ball", leg = "right" },
  },
  -- Geyer's ground (4 in geyer2010.md): stiffnesses default to M g / 0.01 m and
  -- M g / 0.1 m; realised implicitly through ODE rows (see engine/sim.c).
  -- friction = "dragged": his sticking spring-damper bounded by mu_slide F_n,
  -- the anchor dragged when the bound is reached; Geyer's stick/slide latch
  -- ("latch") makes fixed-step results depend on the step (README "Step size").
  ground = { model = "geyer", integration = "implicit", friction = "dragged" },
  -- soft stops: Geyer's law with its damping as an implicit ODE motor row
  -- ("motor"), the setting at which all four paper configurations converge
  -- in dt (README "Step size"); "clamp" and "law" stay selectable
  limits = { k = 0.3 * 180 / math.pi, w_max = math.pi / 180, damping = "motor" },
  -- fall: the CoM less than 0.5 m above the ground under it (slopes, steps)
  fall = { joint_ranges = true, com_min_height = 0.5, trunk = "hat" },
  actuation = { load_sensor = "grf",
                wiring = { hip_wiring = "paper", load_norm = "bodyweight" } },
  -- 2.4 [CI]: left leg in stance, foot flat with the ball at the origin,
  -- everything moving forward at 1.3 m/s
  initial = {
    root = "foot_l", point = "ball", pos = { 0, 0 }, angle_deg = 0, vx = 1.3,
    joints_deg = { ankle_l = 85, knee_l = 175, hip_l = 175,
                   ankle_r = 90, knee_r = 175, hip_r = 140 },
  },
}
