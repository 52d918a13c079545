-- Regression scene short_walk (NMS-ref, 1.5 s from the initial state: distance and speed): run by tests/lua/test_regress.lua; every metric must stay in
-- its band {value, tol_rel} and the state hash must match. Re-measure after an intended change
-- of the science with: build/nms run scripts/regress_update.lua [-D only=short_walk]
-- (the format is described in scripts/nms/experiments.lua, section regression)
return {
  description = "NMS-ref, 1.5 s from the initial state: distance and speed",
  expected = {
    metrics = {
      distance_m = { 1.611909203, 0.02 },
      hat_vx_end_mps = { 1.211461059, 0.02 },
    },
    state_hash = "7ba3869ccbdaaf54",
    walked = true,
  },
  name = "short_walk",
  run = {
    duration = 1.5,
  },
  runner = "script",
  script = "../regress_short_walk.lua",
}
