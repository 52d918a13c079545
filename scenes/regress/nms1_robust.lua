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
      ankle_e_neg_J = { -26.45389403, 0.02 },
      ankle_e_pos_J = { 23.34571592, 0.02 },
      ankle_e_tot_J = { -3.108178111, 0.05 },
      ankle_p_max_W = { 159.4624322, 0.02 },
      ankle_p_min_W = { -124.476136, 0.03 },
      ankle_ppa = { 1.281068302, 0.03 },
      apo_onset_pct = { 42.18623482, 0.03 },
      duty_factor = { 0.6129554656, 0.02 },
      metabolic_w_per_kg = { 4.37028374, 0.02 },
      n_steps = { 17, 0 },
      stride_time_s = { 1.235, 0.02 },
      toe_off_pct = { 61.29554656, 0.02 },
      v_hat_mps = { 1.097950465, 0.02 },
    },
    state_hash = "3ba0443ca01fc59b",
    walked = true,
  },
  name = "nms1_robust",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
