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
      ankle_e_neg_J = { -25.37639478, 0.02 },
      ankle_e_pos_J = { 22.04123934, 0.02 },
      ankle_e_tot_J = { -3.335155441, 0.05 },
      ankle_p_max_W = { 267.4540798, 0.02 },
      ankle_p_min_W = { -654.2115821, 0.03 },
      ankle_ppa = { 0.4088189311, 0.03 },
      apo_onset_pct = { 53.78450579, 0.03 },
      duty_factor = { 0.6544968833, 0.02 },
      fall_time_s = { 8.23025, 0.02 },
      metabolic_w_per_kg = { 4.222197278, 0.02 },
      n_steps = { 17, 0 },
      stride_time_s = { 1.123, 0.02 },
      toe_off_pct = { 65.44968833, 0.02 },
      v_hat_mps = { 1.178795945, 0.02 },
    },
    state_hash = "e576deb6518d8868",
    walked = false,
  },
  name = "nms2",
  run = {
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
