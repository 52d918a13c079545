-- Regression scene nms3 (NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=nms3]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  config = "nms3",
  description = "NMS-3: GAS and SOL MTUs replaced by springs (paper springs, 10 s)",
  expected = {
    metrics = {
      fall_time_s = { 4.567875, 0.02 },
      n_steps = { 8, 0 },
    },
    state_hash = "e4c983b7854c2d13",
    walked = false,
  },
  name = "nms3",
  run = {
    duration = 10,
    gains = "seed_ref",
    springs = "paper",
  },
  runner = "experiment",
}
