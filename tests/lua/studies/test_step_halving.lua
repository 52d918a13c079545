-- Halving the step (0.5 ms -> 0.25 ms) changes the settled standing posture
-- (scripts/stand.lua after 5 s) by less than 1 mm at every segment.
local T = require("nms.test")

local function stand(dt, sub)
  nms.params.dt = dt
  local keep = nms.out_dir
  nms.out_dir = keep .. "/" .. sub
  local r = dofile(nms.home .. "/scripts/stand.lua")
  nms.out_dir = keep
  nms.params.dt = nil
  return r.sim, r.summary
end

local a, sa = stand(0.0005, "dt_0.5ms")
local b, sb = stand(0.00025, "dt_0.25ms")
T.near("dt 0.5 ms", a:dt(), 0.0005, 0)
T.near("dt 0.25 ms", b:dt(), 0.00025, 0)
T.check("both stand", sa.walked and sb.walked)
T.near("same simulated time", a:time(), b:time(), 1e-9)

local worst, where = 0, ""
for _, name in ipairs(a:model().segments) do
  local pa, pb = a:segment(name), b:segment(name)
  local d = math.sqrt((pa.x - pb.x) ^ 2 + (pa.y - pb.y) ^ 2)
  if d > worst then worst, where = d, name end
end
-- and the contact points (heels and balls)
for _, c in ipairs(a:contacts()) do
  local xa, ya = a:point(c.segment, c.point)
  local xb, yb = b:point(c.segment, c.point)
  local d = math.sqrt((xa - xb) ^ 2 + (ya - yb) ^ 2)
  if d > worst then worst, where = d, c.segment .. "." .. c.point end
end
print(("  largest posture change under halving: %.3g m (%s)"):format(worst, where))
T.check("settled posture changes by < 1 mm", worst < 0.001, ("%.3g m at %s"):format(worst, where))
local _, ya = a:com()
local _, yb = b:com()
T.near("CoM height agrees within 1 mm", ya, yb, 0.001)
T.finish()
