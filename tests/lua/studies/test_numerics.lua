-- Numerical soundness: halving the step from the default
-- (0.125 ms) changes every metric of NMS-ref's analysed stride (the paper's
-- sixth step) by less than 2 %. docs/NUMERICS.md has the whole ladder
-- (scripts/dt_ladder.lua) and why the default step is this small.
local T = require("nms.test")
nms.params.duration, nms.params.dt = 6, nil
local r = dofile(nms.home .. "/scripts/step_halving.lua")
local six = r.strides.step_6
T.check("both runs walk 6 s", r.walked[1] and r.walked[2])
T.near("the default step is 0.125 ms", r.dt_s, 0.000125, 0)
for _, k in ipairs(nms.sorted_keys(six)) do
  local row = six[k]
  T.check(("%s changes by less than 2 %% when dt halves"):format(k),
    row and row.rel and math.abs(row.rel) < 0.02, row and row.rel and ("%.3f %%"):format(100 * row.rel))
end
T.finish()
