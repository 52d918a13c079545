-- Regression scene nms2 (NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms2]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms2",
  description = "NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -26.82688729, 0.02 },
      ankle_e_pos_J = { 24.91206593, 0.02 },
      ankle_e_tot_J = { -1.914821358, 0.05 },
      ankle_p_max_W = { 222.6436554, 0.02 },
      ankle_p_min_W = { -574.737631, 0.03 },
      ankle_ppa = { 0.3873831177, 0.03 },
      apo_onset_pct = { 47.21030043, 0.03 },
      duty_factor = { 0.6592274678, 0.02 },
      metabolic_w_per_kg = { 4.040334778, 0.02 },
      n_steps = { 19, 0 },
      stride_time_s = { 1.165, 0.02 },
      toe_off_pct = { 65.92274678, 0.02 },
      v_hat_mps = { 1.127532541, 0.02 },
    },
    state_hash = "518ad2c5e6fa04b8",
    walked = true,
  },
  name = "nms2",
  run = {
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
