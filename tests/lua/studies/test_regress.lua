-- slow: four 10 s walks (~2 s at -O2); skipped with NMS_QUICK=1 (check-asan: hashes need the release build).
-- Regression scenes in CI: every scenes/regress/*.lua (nms_ref, nms1, nms2,
-- nms3, and robot.lua once it exists) is run (in parallel), each metric is
-- checked against its band and the state hash against the pinned one. A
-- mismatch says which metric moved and by how much, e.g.
--   FAIL nms2 ankle_p_max_W: 288.1 -> 301.5 (+4.6 %, band 2 %)
-- and prints the new hash to paste; after an intended change of the science
-- run build/nms run scripts/regress_update.lua (it prints the diff and
-- rewrites the expected values). The scene format: scripts/nms/run/regression.lua
-- (its header). Budget: the whole test under 60 s (4 x 10 s walks
-- take ~2 s on 2 cores).
local T = require("nms.test")
local R = require("nms.paper.run_config")
local G = require("nms.run.regression") -- the regression harness
local out = nms.out_dir or "out/tests/test_regress"
nms.mkdir(out)
local t0 = R.now()

-- the comparison itself, on a synthetic scene
do
  local sc = { name = "syn", expected = { walked = true, state_hash = "abc",
    metrics = { ankle_p_max_W = { 288.1, 0.02 }, n_steps = { 19, 0 }, v_hat_mps = { 1.3, 0.02 } } } }
  local r = { walked = true, state_hash = "abc", n_steps = 19, metrics = { ankle_p_max_W = 301.5, v_hat_mps = 1.31 } }
  local c = G.compare(sc, r)
  local by = {}
  for _, x in ipairs(c) do by[x.text:match("^syn (%S+)") or x.text] = x end
  T.check("compare: a moved metric fails with its size and band", by["ankle_p_max_W:"] and not by["ankle_p_max_W:"].ok
    and by["ankle_p_max_W:"].line == "FAIL syn ankle_p_max_W: 288.1 -> 301.5 (+4.7 %, band 2 %)",
    by["ankle_p_max_W:"] and by["ankle_p_max_W:"].line)
  T.check("compare: a metric inside its band passes", by["v_hat_mps:"] and by["v_hat_mps:"].ok)
  T.check("compare: n_steps from the top level, exact", by["n_steps:"] and by["n_steps:"].ok)
  T.check("compare: the same hash passes", by["state_hash:"] and by["state_hash:"].ok)
  r.state_hash, r.walked = "def", false
  c = G.compare(sc, r)
  local hash_line, walked_ok
  for _, x in ipairs(c) do
    if x.text:find("state_hash", 1, true) then hash_line = x end
    if x.text:find("walked", 1, true) then walked_ok = x.ok end
  end
  T.check("compare: a new hash fails and is printed to paste", hash_line and not hash_line.ok
    and hash_line.line:find('state_hash = "def"', 1, true), hash_line and hash_line.line)
  T.check("compare: walked true -> false fails", walked_ok == false)
  local ex = G.expected({ walked = false, fall_time_s = 4.1, n_steps = 7, state_hash = "x", metrics = {} },
    { metrics = { fall_time_s = { 4, 0.05 } } })
  T.check("expected: a fall pins fall_time_s (keeping its tolerance) and n_steps",
    ex.walked == false and ex.metrics.fall_time_s[1] == 4.1 and ex.metrics.fall_time_s[2] == 0.05
    and ex.metrics.n_steps[1] == 7 and ex.metrics.v_hat_mps == nil)
  local text = G.scene_text({ name = "syn", config = "nms2", runner = "experiment",
    run = { gains = "seed_ref", duration = 10 }, expected = ex })
  local chunk = load(text)
  local back = chunk and chunk()
  T.check("scene text loads back with the same values", back and back.expected.metrics.fall_time_s[1] == 4.1
    and back.run.gains == "seed_ref" and back.expected.walked == false)
end

-- a run's integration is "implicit" or "explicit", checked when the scene loads
do
  local why = G.check({ name = "bad", config = "ref", run = { integration = "bogus" } }, "bad.lua")
  T.check("run.integration = \"bogus\" is refused, naming the field", why and why:find("run.integration", 1, true)
    and why:find('must be "implicit" or "explicit"', 1, true), why)
  T.check("run.integration = \"explicit\" loads", G.check({ name = "ok", config = "ref",
    run = { integration = "explicit" } }, "ok.lua") == nil)
end

-- the scenes
local scenes = G.scenes()
-- each file is byte for byte what the writer (nms.serialize's readable
-- layout) makes of it: regress --update changes only the values
for _, sc in ipairs(scenes) do
  local f = io.open(sc.path)
  local text = f and f:read("a")
  if f then f:close() end
  T.check(sc.name .. ": the file is what G.scene_text writes for it", text == G.scene_text(sc))
end
T.check("scenes/regress has the four configurations", #scenes >= 4, tostring(#scenes))
local res, errs = nms.parallel.map(function(sc)
  return G.run(sc, out .. "/" .. sc.name)
end, scenes, { timeout_s = 120 })
for i, sc in ipairs(scenes) do
  local r = type(res[i]) == "table" and res[i] or { error = tostring(errs[i]) }
  if sc.load_error then
    T.check(sc.name .. " scene loads", false, sc.load_error)
  elseif not sc.expected then
    T.check(sc.name .. " has expected values (run scripts/regress_update.lua -D only=" .. sc.name .. ")", false)
  else
    for _, c in ipairs(G.compare(sc, r)) do T.check(c.text, c.ok) end
    print(("  %s: %s, %.1f s wall"):format(sc.name, R.status(r), r.wall_s or 0))
  end
end
local wall = R.now() - t0
T.check(("the regression runs in under 60 s (%.1f s)"):format(wall), wall < 60)
T.finish()
