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
      ankle_e_neg_J = { -17.34194418, 0.02 },
      ankle_e_pos_J = { 19.9392404, 0.02 },
      ankle_e_tot_J = { 2.597296224, 0.05 },
      ankle_p_max_W = { 213.290648, 0.02 },
      ankle_p_min_W = { -65.25075961, 0.03 },
      ankle_ppa = { 3.268784137, 0.03 },
      apo_onset_pct = { 44.15127529, 0.03 },
      duty_factor = { 0.6332453826, 0.02 },
      metabolic_w_per_kg = { 4.528876763, 0.02 },
      n_steps = { 20, 0 },
      stride_time_s = { 1.137, 0.02 },
      toe_off_pct = { 63.32453826, 0.02 },
      v_hat_mps = { 1.127212174, 0.02 },
    },
    state_hash = "e972eac35b6521c4",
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
