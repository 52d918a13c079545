-- Regression scene short_walk (NMS-ref, 1.5 s from the initial state: distance and speed): checked by nms regress (the project's scenes also by
-- tests/lua/test_regress.lua); every metric must stay in its band {value, tol_rel} and the state
-- hash must match. Re-measure after an intended change with: nms regress --update <this file>
-- (or build/nms run scripts/regress_update.lua [-D only=short_walk])
-- (the format is described in scripts/nms/regress.lua)
return {
  description = "NMS-ref, 1.5 s from the initial state: distance and speed",
  expected = {
    metrics = {
      distance_m = { 1.632750027, 0.02 },
      hat_vx_end_mps = { 1.315953854, 0.02 },
    },
    state_hash = "1bae582f7cd3e90a",
    walked = true,
  },
  name = "short_walk",
  run = {
    duration = 1.5,
  },
  runner = "script",
  script = "../regress_short_walk.lua",
}
