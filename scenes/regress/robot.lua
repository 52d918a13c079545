-- Regression scene robot: the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)
-- Pinned by `nms regress --update`; `nms regress` checks it: walked and the state hash must
-- match and every metric stay in its band {value, tol_rel} (tolerances = {default = x,
-- <metric> = x} overrides them). After an intended change, run `nms regress --update` on this
-- file again and review the diff.
return {
  description = "the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)",
  expected = {
    metrics = {
      ankle_max_deg = { 135.0862462, 0.02 },
      ankle_min_deg = { 62.56924621, 0.02 },
      ankle_p_max_W_per_kg = { 3.000712545, 0.02 },
      ankle_p_min_W_per_kg = { -1.070311392, 0.02 },
      ankle_p_min_pct = { 47.75371373, 0.02 },
      ankle_peak_pct = { 56.8562027, 0.02 },
      ankle_ppa = { 2.803588345, 0.02 },
      ankle_stop_hi_time_pct = { 29.45410918, 0.02 },
      ankle_stop_lo_time_pct = { 0, 0.02 },
      ankle_stop_time_pct = { 29.45410918, 0.02 },
      ankle_stop_torque_max_Nm = { 6.185907905, 0.02 },
      drift_max_from_t0_m_per_10s = { 0, 0.02 },
      drift_max_m_per_10s = { 0, 0.02 },
      drift_trend_m_per_10s = { 0.03950049029, 0.5 },
      engine_ankle_p_max_W_per_kg = { 3.005178795, 0.02 },
      engine_ankle_p_min_W_per_kg = { -1.070034126, 0.02 },
      engine_ankle_peak_pct = { 56.8562027, 0.02 },
      engine_ankle_ppa = { 2.808488741, 0.02 },
      froude = { 0.0894606034, 0.02 },
      mass_kg = { 2.22, 0.02 },
      speed_mps = { 0.5542228629, 0.02 },
      stride_time_s = { 1.0025, 0.02 },
      strides = { 4, 0.02 },
      toe_off_pct = { 64.81215259, 0.02 },
    },
    state_hash = "b20bbd94bb5dfc56",
    walked = true,
  },
  name = "robot",
  run = {
    duration = 10,
    frames = 0,
    plots = 0,
  },
  runner = "script",
  script = "scripts/robot.lua",
}
