-- Regression scene nms_ref (NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms_ref]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "ref",
  description = "NMS-ref: the Geyer & Herr reflex walker (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 0, 0 },
      ankle_e_neg_J = { -8.286987127, 0.02 },
      ankle_e_pos_J = { 12.83159708, 0.02 },
      ankle_e_tot_J = { 4.544609958, 0.05 },
      ankle_p_max_W = { 281.0637212, 0.02 },
      ankle_p_min_W = { -58.44100459, 0.03 },
      ankle_ppa = { 4.80935814, 0.03 },
      apo_onset_pct = { 55.17241379, 0.03 },
      duty_factor = { 0.7131034483, 0.02 },
      fall_time_s = { 3.653125, 0.02 },
      metabolic_w_per_kg = { 7.485515233, 0.02 },
      n_steps = { 9, 0 },
      stride_time_s = { 0.725, 0.02 },
      toe_off_pct = { 71.31034483, 0.02 },
      v_hat_mps = { 1.717404836, 0.02 },
    },
    state_hash = "f6f38bbb3d0d0524",
    walked = false,
  },
  name = "nms_ref",
  run = {
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
