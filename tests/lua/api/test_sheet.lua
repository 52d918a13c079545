-- Geyer's thigh load sheet (scenes/human.lua, engine/sim.c apply_sheet):
-- a prismatic joint whose axial force is F = k x (1 + sgn(x) x'/v_p)
-- ([MI]/[SL], geyer2010.md 2.1).
-- 1. Statics, by hand: a 10 kg block on a sheet on a post standing on the
--    ground settles at x = m g / k, and the sheet then carries m g.
-- 2. The law in a walk: every recorded force equals the law evaluated at
--    the previous step's compression and rate (the force is applied from the
--    start-of-step state), on both legs, in stance and swing.
-- 3. The load signal is the sheet's: the split thigh's mass and geometry.
local T = require("nms.test")

-- 1. statics ------------------------------------------------------------
local K, VP, M = 2.0e5, 0.5, 10.0
local post = {
  name = "sheet_post", dt = 0.000125, gravity = 9.81,
  joint_rows = "point", planar_joints = false,
  segments = {
    -- x up the post; two feet 0.2 m apart at its bottom
    { name = "post", mass = 5, inertia = 0.05, length = 0.5, com = { 0.25, 0 },
      points = { left = { 0, 0.1 }, right = { 0, -0.1 }, cut = { 0.5, 0 } } },
    { name = "block", mass = M, inertia = 0.02, length = 0.2, com = { 0.1, 0 },
      points = { cut = { 0, 0 }, top = { 0.2, 0 } } },
  },
  joints = { { name = "sheet", type = "sheet", a = "post", pa = "cut", b = "block", pb = "cut",
    sheet = { k = K, v_p = VP } } },
  contacts = { { segment = "post", point = "left" }, { segment = "post", point = "right" } },
  ground = { model = "geyer", integration = "implicit", friction = "dragged" },
  limits = { k = 17.19, w_max = 0.01745, damping = "motor" },
  fall = { joint_ranges = false, trunk = "post" },
  initial = { root = "post", point = "left", pos = { 0, 0 }, angle_deg = 90, vx = 0, joints_deg = {} },
}
local sim = nms.load(post)
sim:record({ every = 1 })
sim:run(2.0)
local s = sim:series()
local n = #s.t_s
T.check("a sheet joint needs no initial angle and loads", sim:status() == "running")
local seg = sim:segment("block")
local base = sim:segment("post")
-- the block's CoM sits 0.1 m above the cut; the cut is 0.5 m up the post
local x = (base.y - 0.25 + 0.5) - (seg.y - 0.1)
T.near("settled compression = m g / k (hand value 0.4905 mm)", x, M * 9.81 / K, 2e-6)
T.near("the block is at rest", seg.vy, 0, 1e-4)
T.check("series length", n > 100, n)

-- 2. the law in a walk ------------------------------------------------
local walker = nms.load("human")
nms.muscles.attach(walker, {})
walker:record({ every = 1 })
walker:run(2.5)
T.check("the seed's gains walk on Geyer's model (2.5 s)", walker:status() == "running")
local w = walker:series()
local k
local scene = nms.scene("human")
for _, j in ipairs(scene.joints) do if j.type == "sheet" then k = j.sheet.k end end
T.near("sheet k = m_HAT g / 5 mm = 104 967 N/m", k, 53.5 * 9.81 / 0.005, 1e-6)
-- a step that holds a located contact switch is made of pieces, and its
-- recorded force is the last piece's: those steps (under 1 %) are left out
local checked, loaded, tension, pieces = 0, 0, 0, 0
for _, side in ipairs({ "l", "r" }) do
  local X, V, F = w["sheet_x_" .. side .. "_m"], w["sheet_v_" .. side .. "_mps"], w["sheet_F_" .. side .. "_N"]
  T.check("sheet columns recorded (" .. side .. ")", X and V and F)
  for i = 2, #X do
    local sg = X[i - 1] > 0 and 1 or (X[i - 1] < 0 and -1 or 0)
    local law = k * X[i - 1] * (1 + sg * V[i - 1] / 0.5)
    local err = math.abs(F[i] - law) / math.max(1, math.abs(law))
    if err > 1e-12 then pieces = pieces + 1 end
    checked = checked + 1
    if X[i] > 0.004 then loaded = loaded + 1 end
    if X[i] < 0 then tension = tension + 1 end
  end
end
T.check("every recorded sheet force follows the law of the previous state to 1e-12, except in the steps cut by a" ..
  " located contact switch (under 1 % of them)", checked > 10000 and pieces < 0.01 * checked,
  ("%d of %d steps off"):format(pieces, checked))
T.check("both legs load their sheets in stance (x > 4 mm, about 0.8 m_HAT g)", loaded > 1000, loaded)
T.check("the swinging leg hangs from its sheet (x < 0)", tension > 1000, tension)

-- the joint accessor tells a sheet's state; a torque on it is an error
local js = walker:joint("sheet_l")
T.check("sim:joint on a sheet: type, compression, force", js.type == "sheet" and type(js.compression) == "number"
  and type(js.force) == "number")
local ok, err = pcall(walker.set_torque, walker, "sheet_l", 1)
T.check("set_torque on a sheet is refused", not ok and tostring(err):find("takes no torque", 1, true), tostring(err))

-- 3. the split thigh -----------------------------------------------------
local model = walker:model()
T.near("total mass still 80 kg", model.mass, 80, 1e-9)
local lo, up
for _, sg in ipairs(scene.segments) do
  if sg.name == "thigh_l" then lo = sg end
  if sg.name == "thigh_top_l" then up = sg end
end
local com = (lo.mass * lo.com[1] + up.mass * (0.4 + up.com[1])) / (lo.mass + up.mass)
T.near("split thigh: combined CoM 0.284 m from the knee (geyer2010.md 2.1)", com, 0.2846, 1e-3)
local I = lo.inertia + lo.mass * (lo.com[1] - com) ^ 2 + up.inertia + up.mass * (0.4 + up.com[1] - com) ^ 2
T.near("split thigh: 0.144 kg m^2 about that CoM", I, 0.144, 1e-3)
T.finish()
