-- Regression scene nms3_robust (NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms3_robust]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms3",
  description = "NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)",
  expected = {
    metrics = {
      ankle_double_hump = { 1, 0 },
      ankle_e_neg_J = { -31.89395188, 0.02 },
      ankle_e_pos_J = { 26.76189494, 0.02 },
      ankle_e_tot_J = { -5.132056944, 0.05 },
      ankle_p_max_W = { 187.0015175, 0.02 },
      ankle_p_min_W = { -303.1865059, 0.03 },
      ankle_ppa = { 0.6167870727, 0.03 },
      apo_onset_pct = { 53.7037037, 0.03 },
      duty_factor = { 0.682962963, 0.02 },
      metabolic_w_per_kg = { 3.518114305, 0.02 },
      n_steps = { 16, 0 },
      stride_time_s = { 1.35, 0.02 },
      toe_off_pct = { 68.2962963, 0.02 },
      v_hat_mps = { 0.9034024727, 0.02 },
    },
    state_hash = "3b85bfc39e966137",
    walked = true,
  },
  name = "nms3_robust",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "nms_ref_robust",
    springs = "paper",
  },
  runner = "experiment",
}
