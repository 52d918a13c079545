-- Regression scene nms1 (NMS-1: GAS MTU replaced by a spring (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms1]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms1",
  description = "NMS-1: GAS MTU replaced by a spring (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -17.99434184, 0.02 },
      ankle_e_pos_J = { 20.00891163, 0.02 },
      ankle_e_tot_J = { 2.014569793, 0.05 },
      ankle_p_max_W = { 203.8950539, 0.02 },
      ankle_p_min_W = { -67.29287912, 0.03 },
      ankle_ppa = { 3.029964783, 0.03 },
      apo_onset_pct = { 44.41558442, 0.03 },
      duty_factor = { 0.6372294372, 0.02 },
      metabolic_w_per_kg = { 4.466582716, 0.02 },
      n_steps = { 19, 0 },
      stride_time_s = { 1.155, 0.02 },
      toe_off_pct = { 63.72294372, 0.02 },
      v_hat_mps = { 1.086983979, 0.02 },
    },
    state_hash = "f8739d8ad4e91c25",
    walked = true,
  },
  name = "nms1",
  run = {
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
