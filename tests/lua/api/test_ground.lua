-- Ground options of both contact models: slopes, steps and
-- a moving belt, on a one-segment "sled" with two contact points.
local T = require("nms.test")

local function sled(ground, pos, angle_deg)
  return {
    name = "sled", dt = 0.0005,
    segments = {
      { name = "sled", mass = 10, inertia = 0.1, length = 0.4, com = { 0.2, 0 },
        points = { back = { 0, 0 }, front = { 0.4, 0 } } },
    },
    joints = {},
    contacts = { { segment = "sled", point = "back" }, { segment = "sled", point = "front" } },
    ground = ground,
    fall = { joint_ranges = false },
    initial = { root = "sled", point = "back", pos = pos, angle_deg = angle_deg or 0, joints_deg = {} },
  }
end

local function forces(sim)
  local fx, fy = 0, 0
  for _, c in ipairs(sim:contacts()) do fx, fy = fx + c.fx, fy + c.fy end
  return fx, fy
end

local W = 10 * 9.81
for _, model in ipairs({ "geyer", "ode" }) do
  -- a 10 deg slope: at rest, the ground carries the weight, tangent force = m g sin
  local th = math.rad(10)
  local prof = { { -10, 10 * math.tan(th) }, { 10, -10 * math.tan(th) } } -- falls towards +x
  local g = { model = model, profile = prof, mu = 0.9, mu_stick = 0.9, mu_slide = 0.8,
              k_y = 1e5, stiffness = 1e5, damping = 2000 }
  local sim = nms.load(sled(g, { 0, 0.002 }, -10))
  sim:run(2)
  local n = 0
  local fxs, fys = 0, 0
  sim:on_step(function(s) local a, b = forces(s); fxs, fys, n = fxs + a, fys + b, n + 1 end, 1)
  sim:run(0.5)
  fxs, fys = fxs / n, fys / n
  T.near(model .. ": on a 10 deg slope the ground carries the weight (vertical)", fys, W, 0.01 * W)
  T.near(model .. ": and holds it against sliding (horizontal = 0)", fxs, 0, 0.01 * W)
  local s = sim:segment("sled")
  T.check(model .. ": the sled sticks on the slope (|v| < 1 mm/s)", math.abs(s.vx) < 1e-3, ("vx %.3g"):format(s.vx))
  T.near(model .. ": the sled rests on the surface (CoM height)", s.y - sim:ground_height(s.x), 0, 0.01)

  -- a 10 cm step: the sled placed on the upper level rests at its height
  local step = { model = model, profile = { { -10, 0 }, { 1, 0 }, { 1, 0.1 }, { 10, 0.1 } },
                 k_y = 1e5, stiffness = 1e5, damping = 2000 }
  sim = nms.load(sled(step, { 2, 0.102 }))
  sim:run(1.5)
  s = sim:segment("sled")
  T.near(model .. ": ground height on the step is 0.1 m", sim:ground_height(2.1), 0.1, 1e-12)
  T.near(model .. ": the sled rests on the step top", s.y, 0.1, 0.01)
  local _, fy = forces(sim)
  T.near(model .. ": the step carries the weight", fy, W, 0.02 * W)

  -- a belt moving towards -x at 0.5 m/s carries a resting sled with it
  local belt = { model = model, belt_speed = 0.5, k_y = 1e5, stiffness = 1e5, damping = 2000, mu = 0.9 }
  sim = nms.load(sled(belt, { 0, 0.001 }))
  sim:run(1.0)
  s = sim:segment("sled")
  T.near(model .. ": a sled on the belt moves with it (vx = -0.5 m/s)", s.vx, -0.5, 0.01)
end
-- Sliding to rest on Geyer's ground, both friction laws: a sled launched at
-- 1 m/s decelerates at mu_slide g = 7.85 m/s^2 (v = 1 - 7.85 t) and stops
-- after v^2 / (2 mu g) = 6.37 cm. Dragged friction leaves the stick spring
-- loaded at the bound when the sled stops, so it springs back (at most
-- mu F_n / k_x = 8 cm for this sled; measured 9 mm); the latch re-anchors
-- at the stop and stays put.
local function launched(fr, integration, dt)
  local sc = sled({ model = "geyer", friction = fr, integration = integration }, { 0, -0.0123 })
  sc.dt, sc.initial.vx = dt or 0.000125, 1.0
  return nms.load(sc)
end
do -- the dragged anchor applied as explicit forces (0.05 ms, as explicit contact needs)
  local sim = launched("dragged", "explicit", 0.00005)
  local x0 = sim:segment("sled").x
  sim:run(0.05)
  T.near("dragged, explicit: decelerates at mu_slide g", sim:segment("sled").vx, 1 - 0.8 * 9.81 * 0.05, 0.01)
  local xmax = x0
  sim:on_step(function(s) xmax = math.max(xmax, s:segment("sled").x) end, 1)
  sim:run(0.25)
  T.near("dragged, explicit: stops after 6.37 cm", xmax - x0, 1 / (2 * 0.8 * 9.81), 0.004)
end
for _, fr in ipairs({ "dragged", "latch" }) do
  local sim = launched(fr)
  local x0 = sim:segment("sled").x
  sim:run(0.05)
  T.near(fr .. ": sliding decelerates at mu_slide g (v at 50 ms)", sim:segment("sled").vx, 1 - 0.8 * 9.81 * 0.05, 0.01)
  local xmax = x0
  sim:on_step(function(s) xmax = math.max(xmax, s:segment("sled").x) end, 1)
  sim:run(0.25)
  T.near(fr .. ": stops after v^2 / (2 mu g) = 6.37 cm", xmax - x0, 1 / (2 * 0.8 * 9.81), 0.004)
  sim:run(1.7)
  local back = xmax - sim:segment("sled").x
  if fr == "latch" then
    T.check("latch: no spring-back after the stop (< 1 mm)", math.abs(back) < 0.001, ("%.4f m"):format(back))
  else
    T.check("dragged: springs back by 2 mm .. 2 cm (loaded stick spring)", back > 0.002 and back < 0.02,
      ("%.4f m"):format(back))
  end
  T.check(fr .. ": at rest after 2 s", math.abs(sim:segment("sled").vx) < 0.01, tostring(sim:segment("sled").vx))
end
T.finish()
