-- slow: NMS-1/2/3 at the default step and at half of it (~5 s of CPU)
-- Numerical soundness of the paper's spring replacements: halving the step
-- from the default changes every metric of the sixth step by less than 2 %,
-- except the stride Pmin of NMS-2 and NMS-3 (and the PPA made from it): with
-- the springs released at lift-off the foot swings into its dorsiflexion stop,
-- a near-impulse whose peak grows as the step shrinks (docs/NUMERICS.md "Step size"); the
-- stance-only Pmin and PPA must converge instead. The sixth step's ankle
-- peaks and work are the gait's most sensitive numbers (a 1e-4 m/s change of
-- the initial speed moves NMS-ref's sixth-step Pmin by 1.7 %): under Geyer's
-- friction with located switches NMS-1's move by up to 3.3 % when the step
-- halves (dE+ -2.2 %, Pmax +2.7 %, Pmin -3.3 %), so those get 4 %.
local T = require("nms.test")
local PEAK = { ankle_e_pos_J = true, ankle_e_neg_J = true, ankle_e_pos_stance_J = true, ankle_e_neg_stance_J = true,
  ankle_p_max_W = true, ankle_p_min_W = true, ankle_p_max_stance_W = true, ankle_p_min_stance_W = true,
  ankle_ppa = true, ankle_ppa_stance = true, ankle_e_tot_J = true, ankle_e_tot_stance_J = true }
local impulse = { ankle_p_min_W = true, ankle_ppa = true }
for _, config in ipairs({ "NMS-1", "NMS-2", "NMS-3" }) do
  nms.params.duration, nms.params.dt, nms.params.config = 6, nil, config
  local r = dofile(nms.home .. "/scripts/step_halving.lua")
  local six = r.strides.step_6
  T.check(config .. ": both runs walk 6 s", r.walked[1] and r.walked[2])
  for _, k in ipairs(nms.sorted_keys(six)) do
    if not (config ~= "NMS-1" and impulse[k]) then
      local row = six[k]
      local band = PEAK[k] and 0.04 or 0.02
      T.check(("%s: %s changes by less than %d %% when dt halves"):format(config, k, 100 * band),
        row and row.rel and math.abs(row.rel) < band, row and row.rel and ("%.3f %%"):format(100 * row.rel))
    end
  end
end
nms.params.config = nil
T.finish()
