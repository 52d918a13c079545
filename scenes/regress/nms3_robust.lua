-- Regression scene nms3_robust (NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms3_robust]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms3",
  description = "NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 0, 0 },
      ankle_e_neg_J = { -31.65014463, 0.02 },
      ankle_e_pos_J = { 26.50049391, 0.02 },
      ankle_e_tot_J = { -5.149650718, 0.05 },
      ankle_p_max_W = { 207.7591654, 0.02 },
      ankle_p_min_W = { -558.9661419, 0.03 },
      ankle_ppa = { 0.3716847048, 0.03 },
      apo_onset_pct = { 53.62962963, 0.03 },
      duty_factor = { 0.6762962963, 0.02 },
      metabolic_w_per_kg = { 3.520364317, 0.02 },
      n_steps = { 16, 0 },
      stride_time_s = { 1.35, 0.02 },
      toe_off_pct = { 67.62962963, 0.02 },
      v_hat_mps = { 0.9435031956, 0.02 },
    },
    state_hash = "c6020c1fb2bca4cc",
    walked = true,
  },
  name = "nms3_robust",
  run = {
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
