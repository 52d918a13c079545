-- Regression scene nms_ref (NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms_ref]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "ref",
  description = "NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -16.39078909, 0.02 },
      ankle_e_pos_J = { 19.9713703, 0.02 },
      ankle_e_tot_J = { 3.580581209, 0.05 },
      ankle_p_max_W = { 216.8176562, 0.02 },
      ankle_p_min_W = { -73.862913, 0.03 },
      ankle_ppa = { 2.935406247, 0.03 },
      apo_onset_pct = { 43.59698682, 0.03 },
      duty_factor = { 0.6346516008, 0.02 },
      metabolic_w_per_kg = { 4.945333239, 0.02 },
      n_steps = { 19, 0 },
      stride_time_s = { 1.062, 0.02 },
      toe_off_pct = { 63.46516008, 0.02 },
      v_hat_mps = { 1.270672123, 0.02 },
    },
    state_hash = "78b5028a915ca576",
    walked = true,
  },
  name = "nms_ref",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
