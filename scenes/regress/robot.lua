-- Regression scene robot: the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)
-- Pinned by `nms regress --update`; `nms regress` checks it: walked and the state hash must
-- match and every metric stay in its band {value, tol_rel} (tolerances = {default = x,
-- <metric> = x} overrides them). After an intended change, run `nms regress --update` on this
-- file again and review the diff.
return {
  description = "the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)",
  expected = {
    metrics = {
      ankle_max_deg = { 135.9426061, 0.02 },
      ankle_min_deg = { 66.04596838, 0.02 },
      ankle_p_max_W_per_kg = { 2.814288032, 0.02 },
      ankle_p_min_W_per_kg = { -1.223751102, 0.02 },
      ankle_p_min_pct = { 19.93795826, 0.02 },
      ankle_peak_pct = { 56.22958446, 0.02 },
      ankle_ppa = { 2.299722572, 0.02 },
      ankle_stop_hi_time_pct = { 14.33713257, 0.02 },
      ankle_stop_lo_time_pct = { 0, 0.02 },
      ankle_stop_time_pct = { 14.33713257, 0.02 },
      ankle_stop_torque_max_Nm = { 3.909487732, 0.02 },
      drift_max_from_t0_m_per_10s = { 0, 0.02 },
      drift_max_m_per_10s = { 0, 0.02 },
      drift_trend_m_per_10s = { -0.07581206838, 0.5 },
      engine_ankle_p_max_W_per_kg = { 2.86337546, 0.02 },
      engine_ankle_p_min_W_per_kg = { -1.20612224, 0.02 },
      engine_ankle_peak_pct = { 56.25458446, 0.02 },
      engine_ankle_ppa = { 2.374034211, 0.02 },
      froude = { 0.08542517414, 0.02 },
      mass_kg = { 2.22, 0.02 },
      speed_mps = { 0.5415785588, 0.02 },
      stride_time_s = { 1.003, 0.02 },
      strides = { 4, 0.02 },
      toe_off_pct = { 58.12394179, 0.02 },
    },
    state_hash = "bd9623e219defa83",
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
