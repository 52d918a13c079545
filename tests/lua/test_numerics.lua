-- Numerical soundness (issue 5 item 5): halving the step (0.5 -> 0.25 ms)
-- on NMS-ref with the seed's gains. On the steady gait (the mean of 10
-- strides from step 14) every global measure and the ankle work move by
-- well under 2.5 %; the README lists the figures, and why the sixth step
-- (still a transient here) moves more.
local T = require("nms.test")
nms.params.gains, nms.params.duration = "seed_ref", 30
local r = dofile(nms.home .. "/scripts/step_halving.lua")
local steady = r.strides.step_14
T.check("both runs walk 30 s", r.walked[1] and r.walked[2])
local bands = {
  v_hat_mps = 0.01, stride_time_s = 0.01, duty_factor = 0.01, metabolic_w_per_kg = 0.01,
  ankle_e_pos_J = 0.02, ankle_e_neg_J = 0.025, ankle_p_max_W = 0.025, ankle_p_min_W = 0.025,
  ankle_ppa = 0.01, apo_onset_pct = 0.01,
}
for _, k in ipairs(nms.sorted_keys(bands)) do
  local row = steady[k]
  T.check(("steady %s changes by less than %.1f %% when dt halves"):format(k, bands[k] * 100),
    row and row.rel and math.abs(row.rel) < bands[k], row and ("%.3f %%"):format(100 * row.rel))
end
T.finish()
