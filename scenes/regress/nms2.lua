-- Regression scene nms2 (NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms2]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms2",
  description = "NMS-2: SOL MTU replaced by a spring (paper springs, 10 s)",
  expected = {
    metrics = {
      fall_time_s = { 4.0765, 0.02 },
      n_steps = { 7, 0 },
    },
    state_hash = "6689a718c874ca2f",
    walked = false,
  },
  name = "nms2",
  run = {
    dt = 0.0005,
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
