-- Regression scene nms2_robust (NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms2_robust]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms2",
  description = "NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -26.80913747, 0.02 },
      ankle_e_pos_J = { 27.82210865, 0.02 },
      ankle_e_tot_J = { 1.012971187, 0.05 },
      ankle_p_max_W = { 188.2917285, 0.02 },
      ankle_p_min_W = { -416.6109912, 0.03 },
      ankle_ppa = { 0.4519605399, 0.03 },
      apo_onset_pct = { 41.97431782, 0.03 },
      duty_factor = { 0.6091492777, 0.02 },
      metabolic_w_per_kg = { 4.001832272, 0.02 },
      n_steps = { 17, 0 },
      stride_time_s = { 1.246, 0.02 },
      toe_off_pct = { 60.91492777, 0.02 },
      v_hat_mps = { 1.228765847, 0.02 },
    },
    state_hash = "60ddbcd8f7b8ce2b",
    walked = true,
  },
  name = "nms2_robust",
  run = {
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
