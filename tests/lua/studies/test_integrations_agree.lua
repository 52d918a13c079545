-- One law, one answer: the implicit (ODE contact rows) and explicit (forces)
-- integrations of Geyer's ground law walk NMS-ref along the same trajectory
-- as the step shrinks. The largest difference of any segment's position
-- (m) or angle (rad) between the two at t = 0.25 and 0.5 s must shrink by at
-- least 1.5x each time the step halves from 15.6 us (first order: 2x), and
-- be under 1e-4 at 3.9 us (measured: 2.5e-4, 1.3e-4, 7.6e-5 at 0.5 s).
local T = require("nms.test")
local W = require("nms.model.walker")

local function diffs(dt)
  local function mk(integ)
    return W.build({ gains = W.DEFAULT_GAINS, dt = dt, scene_overrides = { ground = { integration = integ } } })
  end
  local a, b = mk("implicit"), mk("explicit")
  local n = #a:model().segments
  local out = {}
  for _, t in ipairs({ 0.25, 0.5 }) do
    local k = math.floor((t - a:time()) / dt + 0.5)
    a:step(k)
    b:step(k)
    local d = 0
    for s = 1, n do
      local x1, y1, _, _, p1 = a:segment_state(s)
      local x2, y2, _, _, p2 = b:segment_state(s)
      d = math.max(d, math.abs(x1 - x2), math.abs(y1 - y2), math.abs(p1 - p2))
    end
    out[#out + 1] = d
  end
  return out
end

local dts = { 0.000015625, 0.0000078125, 0.00000390625 }
local d = {}
for i, dt in ipairs(dts) do
  d[i] = diffs(dt)
  print(("dt %.2f us: |implicit - explicit| %.3e at 0.25 s, %.3e at 0.5 s"):format(dt * 1e6, d[i][1], d[i][2]))
end
for i = 2, #dts do
  for j, t in ipairs({ 0.25, 0.5 }) do
    T.check(("halving to %.2f us shrinks the difference at %.2f s by >= 1.5x"):format(dts[i] * 1e6, t),
      d[i][j] * 1.5 <= d[i - 1][j], ("%.3e -> %.3e"):format(d[i - 1][j], d[i][j]))
  end
end
T.check("at 3.9 us the two are within 1e-4 at 0.5 s", d[3][2] < 1e-4, ("%.3e"):format(d[3][2]))
T.check("and they are not identical (two integrations)", d[3][2] > 0)
T.finish()
