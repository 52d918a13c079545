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
      ankle_e_neg_J = { -19.22091547, 0.02 },
      ankle_e_pos_J = { 19.76414001, 0.02 },
      ankle_e_tot_J = { 0.5432245346, 0.05 },
      ankle_p_max_W = { 193.4678507, 0.02 },
      ankle_p_min_W = { -74.54433441, 0.03 },
      ankle_ppa = { 2.595339434, 0.03 },
      apo_onset_pct = { 55.65648225, 0.03 },
      duty_factor = { 0.6432700248, 0.02 },
      metabolic_w_per_kg = { 4.313556998, 0.02 },
      n_steps = { 18, 0 },
      stride_time_s = { 1.211, 0.02 },
      toe_off_pct = { 64.32700248, 0.02 },
      v_hat_mps = { 0.9732220672, 0.02 },
    },
    state_hash = "74a010e5f068e16b",
    walked = true,
  },
  name = "nms1",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
