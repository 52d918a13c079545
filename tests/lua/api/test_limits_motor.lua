-- limits.damping = "motor": the soft stops' damping as an implicit ODE
-- motor row. The passive drop still settles with the ground carrying the
-- weight, and a joint held against its stop by a constant torque creeps at
-- the law's rate w_max (T / (k d) - 1) once it is quasi-static.
local T = require("nms.test")
local sim = nms.load("drop", { limits = { damping = "motor" } })
sim:run(4.5)
local sum, n = 0, 0
sim:on_step(function(s)
  for _, c in ipairs(s:contacts()) do sum = sum + c.fy end
  n = n + 1
end, 1)
sim:run(0.5)
T.near("drop with motor-damped stops: mean vertical GRF = weight within 1 %", sum / n, 784.8, 7.848)

-- one hinge: a light rod pushed into its upper stop by a constant torque
local rod = {
  name = "rod", dt = 0.0005, gravity = 0,
  segments = {
    { name = "base", mass = 100, inertia = 100, length = 0.1, com = { 0, 0 }, points = { o = { 0, 0 } } },
    { name = "arm", mass = 1, inertia = 0.01, length = 0.3, com = { 0.15, 0 }, points = { o = { 0, 0 } } },
  },
  joints = { { name = "j", a = "arm", pa = "o", b = "base", pb = "o", offset_deg = 180,
               limits_deg = { false, 190 } } },
  fall = { joint_ranges = false },
  limits = { damping = "motor" },
  initial = { root = "base", point = "o", joints_deg = { j = 189.9 } },
}
sim = nms.load(rod)
local torque = 5 -- N m into the stop
sim:set_torque("j", torque)
sim:run(1.0)
local k, w = 0.3 * 180 / math.pi, math.pi / 180
local j = sim:joint("j")
local d = j.angle - math.rad(190)
local want = w * (torque / (k * d) - 1)
T.check("the joint is held in the stop", d > 0 and d < math.rad(30), ("%.2f deg"):format(math.deg(d)))
T.rel("it creeps at the law's rate w_max (T / (k d) - 1)", j.rate, want, 0.05)
T.near("the recorded stop torque balances the push", j.limit_torque, -torque, 0.05 * torque)
T.finish()
