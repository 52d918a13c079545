-- Regression scene robot: the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)
-- Pinned by `nms regress --update`; `nms regress` checks it: walked and the state hash must
-- match and every metric stay in its band {value, tol_rel} (tolerances = {default = x,
-- <metric> = x} overrides them). After an intended change, run `nms regress --update` on this
-- file again and review the diff.
return {
  description = "the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)",
  expected = {
    metrics = {
      ankle_max_deg = { 135.8633788, 0.02 },
      ankle_min_deg = { 66.02320047, 0.02 },
      ankle_p_max_W_per_kg = { 2.969225381, 0.02 },
      ankle_p_min_W_per_kg = { -1.124796739, 0.02 },
      ankle_p_min_pct = { 19.08533854, 0.02 },
      ankle_peak_pct = { 55.81225668, 0.02 },
      ankle_ppa = { 2.639788396, 0.02 },
      ankle_stop_hi_time_pct = { 12.90741852, 0.02 },
      ankle_stop_lo_time_pct = { 0, 0.02 },
      ankle_stop_time_pct = { 12.90741852, 0.02 },
      ankle_stop_torque_max_Nm = { 4.016381644, 0.02 },
      drift_max_from_t0_m_per_10s = { 0, 0.02 },
      drift_max_m_per_10s = { 0, 0.02 },
      drift_trend_m_per_10s = { 0.006053780789, 0.5 },
      engine_ankle_p_max_W_per_kg = { 3.020988687, 0.02 },
      engine_ankle_p_min_W_per_kg = { -1.108289915, 0.02 },
      engine_ankle_peak_pct = { 55.81225668, 0.02 },
      engine_ankle_ppa = { 2.725810861, 0.02 },
      froude = { 0.08821728474, 0.02 },
      mass_kg = { 2.22, 0.02 },
      speed_mps = { 0.5503581081, 0.02 },
      stride_time_s = { 1.002, 0.02 },
      strides = { 4, 0.02 },
      toe_off_pct = { 57.70849624, 0.02 },
    },
    state_hash = "c895544c29cb4cd8",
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
