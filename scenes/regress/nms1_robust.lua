-- Regression scene nms1_robust (NMS-1: GAS MTU replaced by a spring (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms1_robust]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms1",
  description = "NMS-1: GAS MTU replaced by a spring (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -25.52727153, 0.02 },
      ankle_e_pos_J = { 22.32999285, 0.02 },
      ankle_e_tot_J = { -3.197278679, 0.05 },
      ankle_p_max_W = { 178.7007569, 0.02 },
      ankle_p_min_W = { -107.0606033, 0.03 },
      ankle_ppa = { 1.669155145, 0.03 },
      apo_onset_pct = { 42.76315789, 0.03 },
      duty_factor = { 0.6175986842, 0.02 },
      metabolic_w_per_kg = { 4.363886708, 0.02 },
      n_steps = { 17, 0 },
      stride_time_s = { 1.216, 0.02 },
      toe_off_pct = { 61.75986842, 0.02 },
      v_hat_mps = { 1.094939387, 0.02 },
    },
    state_hash = "ed5e357c8391140f",
    walked = true,
  },
  name = "nms1_robust",
  run = {
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
