-- The passive body (scenes/drop.lua) dropped from 5 cm settles, and once
-- settled the summed vertical ground force equals its weight, 80 kg x 9.81
-- m/s^2, within 1 %.
local T = require("nms.test")

local duration, window = 5.0, 0.5 -- s; settled = the last 0.5 s
local sim = nms.load("drop")
local model = sim:model()
T.near("total mass 80 kg", model.mass, 80, 1e-9)
local weight = model.mass * model.gravity

local function fy_total()
  local f = 0
  for _, c in ipairs(sim:contacts()) do f = f + c.fy end
  return f
end

local function max_speed()
  local v, which = 0, ""
  for _, name in ipairs(model.segments) do
    local g = sim:segment(name)
    local s = math.sqrt(g.vx ^ 2 + g.vy ^ 2)
    if s > v then v, which = s, name end
  end
  return v, which
end

-- joint angles come from body orientations: a continuous motion must give a
-- continuous angle, otherwise the soft limits act on a wrong reading
local last, jump = {}, nil
local ratio_lo, ratio_hi, vmax, vmax_seg, com_v = math.huge, -math.huge, 0, "", 0
-- the mean over every step of the window: a joint resting against Geyer's
-- soft stop (a collapsed ankle) switches its damped stop torque on and off
-- from step to step, so single samples alternate around the weight
local fsum, fn = 0, 0
sim:on_step(function(s)
  if s:time() >= duration - window - 1e-9 then
    fsum, fn = fsum + fy_total(), fn + 1
  end
end, 1)
local every = math.floor(0.005 / sim:dt() + 0.5)
sim:on_step(function(s)
  for _, j in ipairs(model.joints) do
    local a = s:joint(j).angle_deg
    if last[j] and math.abs(a - last[j]) > 90 and not jump then
      jump = ("%s jumped %.1f -> %.1f deg at t = %.3f s"):format(j, last[j], a, s:time())
    end
    last[j] = a
  end
  if s:time() >= duration - window - 1e-9 then
    local r = fy_total() / weight
    ratio_lo, ratio_hi = math.min(ratio_lo, r), math.max(ratio_hi, r)
    local v, which = max_speed()
    if v > vmax then vmax, vmax_seg = v, which end
    local _, _, cvx, cvy = s:com()
    com_v = math.max(com_v, math.sqrt(cvx ^ 2 + cvy ^ 2))
  end
end, every)

local running = sim:run(duration)
T.check("runs without a fall or a NaN", running, tostring((select(2, sim:status()))))
print(("  last %.1f s: force / weight in [%.4f, %.4f]; max segment speed %.3g m/s (%s);"
  .. " max CoM speed %.3g m/s"):format(window, ratio_lo, ratio_hi, vmax, vmax_seg, com_v))
local _, cy = sim:com()
print(("  at %.1f s: force / weight %.4f, CoM height %.4f m"):format(sim:time(), fy_total() / weight, cy))

T.check("settled: CoM speed < 5 mm/s over the last 0.5 s", com_v < 0.005, ("%.3g m/s"):format(com_v))
-- quasi-static: Geyer's soft limits let a loaded joint creep at about
-- w_max = 1 deg/s, a few cm/s at the end of a limb
T.check("settled: every segment slower than 3 cm/s over the last 0.5 s", vmax < 0.03,
        ("%.3g m/s (%s)"):format(vmax, vmax_seg))
local mean = fsum / fn / weight
print(("  mean force / weight over the last %.1f s (%d steps): %.5f"):format(window, fn, mean))
T.near("summed vertical ground force = weight within 1 % (mean over the last 0.5 s)", mean, 1.0, 0.01)
T.check("joint angles are continuous", jump == nil, jump)
T.finish()
