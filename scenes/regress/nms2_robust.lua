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
      ankle_e_neg_J = { -26.42483289, 0.02 },
      ankle_e_pos_J = { 27.99525626, 0.02 },
      ankle_e_tot_J = { 1.570423372, 0.05 },
      ankle_p_max_W = { 186.9105748, 0.02 },
      ankle_p_min_W = { -143.3666036, 0.03 },
      ankle_ppa = { 1.303724647, 0.03 },
      apo_onset_pct = { 41.42059058, 0.03 },
      duty_factor = { 0.6049481245, 0.02 },
      metabolic_w_per_kg = { 3.983865612, 0.02 },
      n_steps = { 17, 0 },
      stride_time_s = { 1.253, 0.02 },
      toe_off_pct = { 60.49481245, 0.02 },
      v_hat_mps = { 1.222121634, 0.02 },
    },
    state_hash = "b301a71124f72394",
    walked = true,
  },
  name = "nms2_robust",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
