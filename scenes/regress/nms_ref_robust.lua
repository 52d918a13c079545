-- Regression scene nms_ref_robust (NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms_ref_robust]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "ref",
  description = "NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -23.08114767, 0.02 },
      ankle_e_pos_J = { 23.02145555, 0.02 },
      ankle_e_tot_J = { -0.05969212493, 0.05 },
      ankle_p_max_W = { 186.7539786, 0.02 },
      ankle_p_min_W = { -99.24076711, 0.03 },
      ankle_ppa = { 1.881827237, 0.03 },
      apo_onset_pct = { 44.98207885, 0.03 },
      duty_factor = { 0.6191756272, 0.02 },
      metabolic_w_per_kg = { 4.934613947, 0.02 },
      n_steps = { 19, 0 },
      stride_time_s = { 1.116, 0.02 },
      toe_off_pct = { 61.91756272, 0.02 },
      v_hat_mps = { 1.280566625, 0.02 },
    },
    state_hash = "db58fdf436cbbb2d",
    walked = true,
  },
  name = "nms_ref_robust",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
