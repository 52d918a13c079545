-- nms.regress: the regression harness (nms regress, scripts/regress.lua,
-- scripts/regress_update.lua, tests/lua/test_regress.lua): the scene files of
-- scenes/regress/, running one, comparing it with its pinned values and
-- writing the re-measured file.
--
--   local G = require("nms.regress")
--   for _, sc in ipairs(G.scenes()) do               -- scenes/regress/*.lua, sorted
--     local r = G.run(sc, "out/regress/" .. sc.name)  -- a plain result
--     for _, c in ipairs(G.compare(sc, r)) do print(c.line) end
--   end
--   G.scene_text(G.default(G.DEFAULTS[1]))           -- a new scene file's text
--   G.expected(r, sc.expected)                       -- re-measured, tolerances kept
-- (nms.experiments shows these as E.regress_scenes, E.regress_run, ...)
local P = require("nms.paper")
local R = require("nms.paper_run")
local plot = require("nms.plot")
local ser = require("nms.serialize")

local G = {}
local shq, now = plot.shq, R.now

-- ---------------------------------------------------------------- the format of a scene
-- A regression scene (scenes/regress/<name>.lua) returns
--   { name = "nms2", runner = "experiment" (default) | "script",
--     config = "nms2",                 -- runner experiment: nms.paper.CONFIGS key
--     script = "scripts/x.lua",        -- runner script: run as a child nms process,
--                                      --   its summary.json is the result
--     run = { gains =, springs =, duration =, dt =, ... },   -- options (-D for scripts)
--     expected = { walked = bool, state_hash = "...",
--                  metrics = { name = { value, tol_rel }, ... } } }
-- A metric name is looked up in the result's metrics, then at its top level
-- (fall_time_s, sim_time_s, n_steps). |got - value| <= tol_rel * |value|
-- (an absolute tol_rel when value is 0).
G.DIR = "scenes/regress"
-- the tolerance a new scene gets for a metric (nms.paper.REGRESS_TOL)
G.TOL = P.REGRESS_TOL
G.METRICS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct",
  "toe_off_pct", "ankle_double_hump" }

function G.scenes(dir)
  dir = dir or (nms.home .. "/" .. G.DIR)
  local p = io.popen("ls " .. shq(dir) .. "/*.lua 2>/dev/null")
  local files = {}
  for line in p:lines() do files[#files + 1] = line end
  p:close()
  table.sort(files)
  local scenes = {}
  for _, path in ipairs(files) do
    local chunk, err = loadfile(path)
    local ok, sc = false, err
    if chunk then ok, sc = pcall(chunk) end
    if ok and type(sc) == "table" then
      sc.path = path
      sc.name = sc.name or path:match("([^/]+)%.lua$")
      scenes[#scenes + 1] = sc
    else
      scenes[#scenes + 1] = { name = path:match("([^/]+)%.lua$"), path = path, load_error = tostring(sc) }
    end
  end
  return scenes
end

-- runs a scene; returns a plain result (walked, state_hash, metrics, ...)
function G.run(scene, out)
  local t0 = now()
  if scene.load_error then return { error = scene.load_error } end
  local run = scene.run or {}
  local r
  if (scene.runner or "experiment") == "experiment" then
    r = R.run(scene.config or scene.name, R.merge(run, { out = out, keep_timeseries = false,
      springs = run.springs or "paper", gains = run.gains or R.DEFAULT_GAINS }))
  elseif scene.runner == "script" then
    local args = {}
    for _, k in ipairs(nms.sorted_keys(run)) do args[#args + 1] = ("-D %s=%s"):format(k, tostring(run[k])) end
    local bin = nms.params.nms_bin or (nms.home .. "/build/nms") -- the binary under test
    local script = scene.script_path or (scene.script:sub(1, 1) == "/" and scene.script) or (nms.home .. "/" .. scene.script)
    local cmd = ("%s run %s -o %s %s > %s/log.txt 2>&1"):format(bin, shq(script), out,
      table.concat(args, " "), out)
    nms.mkdir(out)
    os.execute(cmd)
    local ok, s = pcall(nms.read_json, out .. "/summary.json")
    r = ok and ser.plain(s) or { error = "script wrote no summary.json: " .. tostring(s) }
    os.remove(out .. "/timeseries.csv")
  else
    r = { error = "unknown runner " .. tostring(scene.runner) }
  end
  r.wall_s = now() - t0
  return r
end

local function value_of(r, name)
  local v = r.metrics and r.metrics[name]
  if v == nil then v = r[name] end
  if type(v) == "boolean" then v = v and 1 or 0 end
  return v
end
G.value = value_of

-- G.compare(scene, r) -> list of {ok, text, line}; the lines read like
--   "FAIL nms2 ankle_p_max_W: 288.1 -> 301.5 (+4.6 %, band 2 %)" (text: without
--   the "ok   "/"FAIL " prefix)
function G.compare(scene, r)
  local out = {}
  local name = scene.name
  local function add(ok, text)
    out[#out + 1] = { ok = ok, text = name .. " " .. text, line = (ok and "ok   " or "FAIL ") .. name .. " " .. text }
  end
  local function g(v) return type(v) == "number" and ("%.5g"):format(v) or tostring(v) end
  if r.error and not r.state_hash then add(false, "did not run: " .. tostring(r.error)); return out end
  local ex = scene.expected or {}
  add(r.walked == ex.walked, ("walked: expected %s, got %s (%s)"):format(tostring(ex.walked), tostring(r.walked), R.status(r)))
  for _, k in ipairs(nms.sorted_keys(ex.metrics or {})) do
    local want, tol = ex.metrics[k][1], ex.metrics[k][2] or G.TOL.default
    local got = value_of(r, k)
    if type(got) ~= "number" then
      add(false, ("%s: %s -> missing"):format(k, g(want)))
    else
      local band = tol * math.abs(want)
      if want == 0 then band = tol end
      local ok = math.abs(got - want) <= band + 1e-12
      local rel = want ~= 0 and ("%+.1f %%"):format(100 * (got - want) / math.abs(want)) or ("%+g"):format(got - want)
      add(ok, ("%s: %s -> %s (%s, band %g %%)"):format(k, g(want), g(got), rel, 100 * tol))
    end
  end
  if ex.state_hash then
    local ok = r.state_hash == ex.state_hash
    add(ok, ("state_hash: %s -> %s%s"):format(ex.state_hash, tostring(r.state_hash),
      ok and "" or ("  (new hash to paste: state_hash = \"%s\", or run nms regress --update)"):format(tostring(r.state_hash))))
  end
  return out
end

-- the expected block measured from r, keeping the tolerances of old
function G.expected(r, old)
  old = old or {}
  local ex = { walked = r.walked and true or false, state_hash = r.state_hash, metrics = {} }
  local names = {}
  if old.metrics and old.runner_script then
    -- a script scene pins its own metrics: re-measure those
    names = nms.sorted_keys(old.metrics)
  else
    if r.walked or r.has_metrics then for _, k in ipairs(G.METRICS) do names[#names + 1] = k end end
    if not r.walked then names[#names + 1] = "fall_time_s" end
    names[#names + 1] = "n_steps"
  end
  for _, k in ipairs(names) do
    local v = value_of(r, k)
    if type(v) == "number" then
      local tol = old.metrics and old.metrics[k] and old.metrics[k][2] or G.TOL[k] or G.TOL.default
      ex.metrics[k] = { v, tol }
    end
  end
  return ex
end

-- the four configurations as regression scenes (regress_update.lua creates
-- missing files from these): scenes/regress/<file>.lua of nms.paper.CONFIGS
G.DEFAULTS = {}
for i, c in ipairs(P.CONFIGS) do G.DEFAULTS[i] = { name = c.file, config = c.key } end

function G.default(d, gains)
  local c = P.config(d.config)
  return { name = d.name, runner = "experiment", config = d.config,
    description = c.name .. ": " .. c.text .. (#c.springs == 0 and " (10 s)" or " (paper springs, 10 s)"),
    run = { gains = gains or R.DEFAULT_GAINS, springs = "paper", duration = 10 } }
end

function G.scene_text(scene)
  local t = {}
  for _, k in ipairs({ "name", "description", "runner", "config", "script", "run", "expected" }) do t[k] = scene[k] end
  return ("-- Regression scene %s (%s): checked by nms regress (the project's scenes also by\n" ..
    "-- tests/lua/test_regress.lua); every metric must stay in its band {value, tol_rel} and the state\n" ..
    "-- hash must match. Re-measure after an intended change with: nms regress --update <this file>\n" ..
    "-- (or build/nms run scripts/regress_update.lua [-D only=%s])\n" ..
    "-- (the format is described in scripts/nms/regress.lua)\n" ..
    "return %s\n"):format(scene.name, scene.description or (P.find(scene.config or "") and P.find(scene.config).text) or "",
    scene.name, ser.encode(t, { pretty = true, number = "%.10g" }))
end

return G
