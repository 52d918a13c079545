-- Regression scene robot (the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=robot]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  description = "the biped robot, CPG hips and knees, passive cable ankles, belt 0.55 m/s (10 s)",
  expected = {
    metrics = {
      ankle_p_max_W_per_kg = { 3.539568405, 0.02 },
      ankle_p_min_W_per_kg = { -1.378012066, 0.02 },
      ankle_peak_pct = { 52.87552633, 0.02 },
      ankle_ppa = { 2.568604799, 0.02 },
      drift_trend_m_per_10s = { -0.02022442867, 0.5 },
      froude = { 0.08822715571, 0.02 },
      speed_mps = { 0.5503888981, 0.02 },
      stride_time_s = { 0.99425, 0.02 },
    },
    state_hash = "7115825c3176d360",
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
