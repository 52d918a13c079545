-- nms.run.regression: the regression harness (nms regress, scripts/regress.lua,
-- scripts/regress_update.lua, tests/lua/studies/test_regress.lua): loading and
-- checking scene files, running one, comparing it with its pinned values,
-- the re-measured file, and the JUnit report. docs/REGRESSION.md is the
-- user's page.
--
--   local G = require("nms.run.regression")
--   for _, sc in ipairs(G.scenes()) do               -- scenes/regress/*.lua, sorted
--     local r = G.run(sc, "out/regress/" .. sc.name)  -- a plain result
--     for _, c in ipairs(G.compare(sc, r)) do print(c.line) end
--   end
--   G.scene_text(G.default(G.DEFAULTS[1]))           -- a new scene file's text
--   G.expected(r, sc.expected, sc)                   -- re-measured, tolerances kept
local P = require("nms.paper.data")
local R = require("nms.paper.run_config")
local W = require("nms.model.walker")
local ser = require("nms.output.serialize")

local G = {}
local now = R.now

-- ---------------------------------------------------------------- the format of a scene
-- A regression scene (a .lua file) returns
--   { name = "nms2", runner = "experiment" (default) | "script",
--     config = "nms2",                 -- runner experiment: nms.paper.data.CONFIGS key
--     script = "x.lua",                -- runner script: run as a child nms process
--                                      --   (relative to the scene's folder, else to
--                                      --   the nms home); its summary.json is the result
--     run = { gains =, springs =, duration =, dt =, integration =, ... },   -- options (-D for scripts)
--     tolerances = { default = 0.02, own_a = 0.05 },          -- optional: tol_rel by metric
--     timeout_s = 600,                 -- optional: the run's wall-clock limit
--     expected = { walked = bool, state_hash = "...",
--                  metrics = { name = { value, tol_rel }, ... } } }
-- A metric name is looked up in the result's metrics, then at its top level
-- (fall_time_s, n_steps). |got - value| <= tol_rel * |value| (an absolute
-- tol_rel when value is 0); tolerances[name] overrides the pinned tol_rel.
G.DIR = "scenes/regress"
-- the tolerance a new scene gets for a metric (nms.paper.data.REGRESS_TOL)
G.TOL = P.REGRESS_TOL
-- the paper's metric names (what an experiment scene reports among others)
G.METRICS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct",
  "toe_off_pct", "ankle_double_hump" }
-- a run's wall-clock limit unless the scene sets timeout_s
G.TIMEOUT_S = 600
local FIELDS = { name = true, description = true, runner = true, config = true, script = true, run = true,
  tolerances = true, timeout_s = true, expected = true }

local function finite(v) return type(v) == "number" and v == v and v ~= math.huge and v ~= -math.huge end
local function show(v)
  if type(v) == "string" then return ("string %q"):format(v) end
  if type(v) == "table" then return next(v) == nil and "an empty table" or "a table" end
  return ("%s %s"):format(type(v), tostring(v))
end
local function dir_of(path) return path:match("^(.*)/[^/]*$") or "." end
local function is_file(p) return nms.core.file_type(p) == "file" end
-- "a/b/../c" -> "a/c", "./x" -> "x" (a path as a person would write it)
local function tidy(p)
  p = p:gsub("/%./", "/"):gsub("^%./", "")
  local n
  repeat
    n = 0
    p = p:gsub("([^/]+)/%.%./", function(seg)
      if seg == ".." or n > 0 then return nil end
      n = 1
      return ""
    end)
  until n == 0
  return p
end

-- The checks of G.check, in its order. Each returns what is wrong, or nil;
-- bad(field, msg) is "<file>: <field>: <msg>".

-- a field a scene does not have
local function check_fields(sc, path)
  local unknown = {}
  for _, k in ipairs(nms.sorted_keys(sc)) do
    if not FIELDS[k] and k ~= "path" and k ~= "script_path" then unknown[#unknown + 1] = tostring(k) end
  end
  if #unknown > 0 then
    local known = nms.sorted_keys(FIELDS)
    return ("%s: unknown field%s %s (a scene has %s)"):format(path, #unknown > 1 and "s" or "",
      table.concat(unknown, ", "), table.concat(known, ", "))
  end
end

-- name and description
local function check_names(sc, bad)
  if sc.name ~= nil and (type(sc.name) ~= "string" or sc.name == "") then
    return bad("name", "must be a non-empty string (got " .. show(sc.name) .. ")")
  end
  if sc.description ~= nil and type(sc.description) ~= "string" then
    return bad("description", "must be a string (got " .. show(sc.description) .. ")")
  end
end

-- a script scene's script: absolute, or beside the scene file, else under the
-- nms home; found, it is sc.script_path
local function resolve_script(sc, path, bad)
  if type(sc.script) ~= "string" or sc.script == "" then
    return bad("script", ('a scene of runner "script" needs script = "path/to/script.lua" (got %s)'):format(show(sc.script)))
  end
  if sc.script:sub(1, 1) == "/" then
    if not is_file(sc.script) then return bad("script", ("no such file %s"):format(sc.script)) end
    sc.script_path = sc.script
  else
    local here, home = tidy(dir_of(path) .. "/" .. sc.script), tidy(nms.home .. "/" .. sc.script)
    if is_file(here) then sc.script_path = here
    elseif is_file(home) then sc.script_path = home
    else
      return bad("script", ("no such file %s (looked for %s and %s)"):format(sc.script, here, home))
    end
  end
end

-- the runner, and what it runs: a configuration or a script
local function check_runner(sc, path, bad)
  local runner = sc.runner or "experiment"
  if runner ~= "experiment" and runner ~= "script" then
    return bad("runner", ('must be "experiment" or "script" (got %s)'):format(show(sc.runner)))
  end
  if runner == "experiment" then
    local key = sc.config or sc.name
    if type(key) ~= "string" or not P.find(key) then
      local keys = {}
      for _, c in ipairs(P.CONFIGS) do keys[#keys + 1] = c.key end
      return bad("config", ("must name a configuration (%s) (got %s)"):format(table.concat(keys, ", "), show(key)))
    end
  else
    return resolve_script(sc, path, bad)
  end
end

-- the run's options and its wall-clock limit
local function check_run(sc, bad)
  if sc.run ~= nil then
    if type(sc.run) ~= "table" then return bad("run", "must be a table of options (got " .. show(sc.run) .. ")") end
    for _, k in ipairs(nms.sorted_keys(sc.run)) do
      local v = sc.run[k]
      if type(k) ~= "string" or not k:match("^[%a_][%w_]*$") then
        return bad("run", ("%s: an option name is a word of letters, digits and _ (it becomes -D name=value)"):format(show(k)))
      end
      if type(v) ~= "string" and type(v) ~= "boolean" and not finite(v) then
        return bad("run." .. k, "must be a string, a finite number or a boolean (got " .. show(v) .. ")")
      end
    end
    local integ = sc.run.integration
    if integ ~= nil and not W.INTEGRATIONS[integ] then
      return bad("run.integration", 'must be "implicit" or "explicit" (got ' .. show(integ) .. ")")
    end
  end
  if sc.timeout_s ~= nil and not (finite(sc.timeout_s) and sc.timeout_s > 0) then
    return bad("timeout_s", "must be a number of seconds > 0 (got " .. show(sc.timeout_s) .. ")")
  end
end

-- the tolerances by metric name
local function check_tolerances(sc, bad)
  if sc.tolerances == nil then return nil end
  if type(sc.tolerances) ~= "table" then
    return bad("tolerances", "must be a table {default = tol_rel, <metric> = tol_rel} (got " .. show(sc.tolerances) .. ")")
  end
  for _, k in ipairs(nms.sorted_keys(sc.tolerances)) do
    local v = sc.tolerances[k]
    if type(k) ~= "string" then return bad("tolerances", show(k) .. ": a key is a metric name or default") end
    if not (finite(v) and v >= 0) then
      return bad("tolerances." .. k, "must be a number >= 0 (a relative tolerance; got " .. show(v) .. ")")
    end
  end
end

-- each pinned metric of expected.metrics: {value, tol_rel}
local function check_pinned(metrics, bad)
  for _, k in ipairs(nms.sorted_keys(metrics or {})) do
    local m, f = metrics[k], "expected.metrics." .. tostring(k)
    if type(k) ~= "string" then return bad("expected.metrics", show(k) .. ": a metric name is a string") end
    if type(m) ~= "table" then return bad(f, "must be {value, tol_rel} (got " .. show(m) .. ")") end
    if not finite(m[1]) then return bad(f .. "[1]", "the pinned value must be a finite number (got " .. show(m[1]) .. ")") end
    if m[2] ~= nil and not (finite(m[2]) and m[2] >= 0) then
      return bad(f .. "[2]", "the tolerance must be a number >= 0 (got " .. show(m[2]) .. ")")
    end
    for kk in pairs(m) do
      if kk ~= 1 and kk ~= 2 then return bad(f, "must be {value, tol_rel} (has " .. show(kk) .. ")") end
    end
  end
end

-- the expected block: its fields, and at least one pinned metric unless opts.update
local function check_expected(ex, bad, opts)
  if ex == nil then return nil end
  if type(ex) ~= "table" then return bad("expected", "must be a table (got " .. show(ex) .. ")") end
  for _, k in ipairs(nms.sorted_keys(ex)) do
    if k ~= "walked" and k ~= "state_hash" and k ~= "metrics" then
      return bad("expected", ("unknown field %s (it holds walked, state_hash, metrics)"):format(show(k)))
    end
  end
  if ex.walked ~= nil and type(ex.walked) ~= "boolean" then
    return bad("expected.walked", "must be true or false (got " .. show(ex.walked) .. ")")
  end
  if ex.state_hash ~= nil and type(ex.state_hash) ~= "string" then
    return bad("expected.state_hash", "must be a string (got " .. show(ex.state_hash) .. ")")
  end
  if ex.metrics ~= nil and type(ex.metrics) ~= "table" then
    return bad("expected.metrics", "must be a table {name = {value, tol_rel}} (got " .. show(ex.metrics) .. ")")
  end
  if (ex.metrics == nil or next(ex.metrics) == nil) and not (opts and opts.update) then
    return bad(ex.metrics == nil and "expected" or "expected.metrics",
      ("pins no metric (%s); run nms regress --update on this file to pin the run's metrics"):format(
        next(ex) == nil and "an empty table" or "no metrics"))
  end
  return check_pinned(ex.metrics, bad)
end

-- what is wrong with a scene table, as "<file>: <field>: <problem>", or nil.
-- Resolves a script scene's script into sc.script_path. opts.update: an
-- expected block that pins no metric is not an error (--update pins them).
function G.check(sc, path, opts)
  path = path or sc.path or "scene"
  local function bad(field, msg) return ("%s: %s: %s"):format(path, field, msg) end
  return check_fields(sc, path) or check_names(sc, bad) or check_runner(sc, path, bad) or check_run(sc, bad)
    or check_tolerances(sc, bad) or check_expected(sc.expected, bad, opts)
end

-- one scene file: the table it returns with path and name, or
-- {name, path, load_error} when it does not load or is malformed (opts: G.check's)
function G.load(path, opts)
  local name = path:match("([^/]+)%.lua$") or path
  local chunk, err = loadfile(path)
  local ok, sc = false, err
  if chunk then ok, sc = pcall(chunk) end
  if not ok then return { name = name, path = path, load_error = tostring(sc) } end
  if type(sc) ~= "table" then
    return { name = name, path = path, load_error = ("%s: must return a scene table (got %s)"):format(path, show(sc)) }
  end
  local why = G.check(sc, path, opts)
  if why then return { name = type(sc.name) == "string" and sc.name ~= "" and sc.name or name, path = path, load_error = why } end
  sc.path, sc.name = path, sc.name or name
  return sc
end

-- the scenes of a folder (its *.lua files, sorted by name; opts: G.check's)
function G.scenes(dir, opts)
  dir = dir or (nms.home .. "/" .. G.DIR)
  local scenes = {}
  for _, f in ipairs(nms.core.dir(dir)) do
    local path = dir .. "/" .. f
    if f:match("%.lua$") and is_file(path) then scenes[#scenes + 1] = G.load(path, opts) end
  end
  return scenes
end

-- a folder name made of a scene name: letters, digits, _ and - only (no
-- "/", no ".."), so it stays inside the output root
function G.folder_name(name)
  local s = tostring(name or ""):gsub("[^%w_%-]", "_")
  return s ~= "" and s or "scene"
end

-- empties out (a folder of this run's own) and creates it: no file of an
-- earlier run can be read as this run's result
local function fresh(out)
  if out == "" or out == "/" or out:match("^%.*/?$") then error("regress: refusing to clear the folder '" .. out .. "'") end
  if nms.core.file_type(out) then
    local st, why = nms.parallel.exec({ "rm", "-rf", "--", out })
    if st ~= 0 then error(("regress: cannot clear %s: %s"):format(out, why or ("rm exited " .. tostring(st)))) end
  end
  nms.mkdir(out)
end
G.fresh = fresh

-- the first line of a log that says what went wrong: the host's "nms: ..."
-- error line, else the last line
local function error_line(log)
  local f = io.open(log)
  if not f then return nil end
  local text = f:read("a")
  f:close()
  local last
  for line in text:gmatch("[^\n]+") do
    local m = line:match("^nms: (.*)")
    if m then return m end
    if line:find("%S") then last = line end
  end
  return last
end

-- the argument vector of a script scene's child run (no shell: one element per argument)
function G.argv(scene, out)
  local bin = nms.params.nms_bin or nms.exe or (nms.home .. "/build/nms") -- the binary under test
  local argv = { bin, "run", scene.script_path or scene.script, "-o", out }
  local run = scene.run or {}
  for _, k in ipairs(nms.sorted_keys(run)) do
    argv[#argv + 1] = "-D"
    argv[#argv + 1] = k .. "=" .. tostring(run[k])
  end
  return argv
end

-- runs a scene in a fresh folder out; returns a plain result (walked,
-- state_hash, metrics, ...) or {error = why, log = path}
function G.run(scene, out)
  local t0 = now()
  if scene.load_error then return { error = scene.load_error } end
  fresh(out)
  local run = scene.run or {}
  local r
  if (scene.runner or "experiment") == "experiment" then
    r = R.run(scene.config or scene.name, R.merge(run, { out = out, keep_timeseries = false,
      springs = run.springs or "paper", gains = run.gains or R.DEFAULT_GAINS }))
  elseif scene.runner == "script" then
    if not scene.script_path then
      local why = G.check(scene, scene.path)
      if why then return { error = why, wall_s = now() - t0 } end
    end
    local log = out .. "/log.txt"
    local st, why = nms.parallel.exec(G.argv(scene, out), { stdout = log, stderr = "stdout",
      timeout_s = scene.timeout_s or G.TIMEOUT_S })
    if st ~= 0 then
      local line = error_line(log)
      r = { error = ("script %s: %s%s"):format(scene.script, st and ("exited with status " .. st) or why,
        line and (": " .. line) or ""), exit_status = st, log = log }
    else
      local ok, s = pcall(nms.read_json, out .. "/summary.json")
      if ok and type(s) == "table" then
        r = ser.plain(s)
      else
        r = { error = ("script %s exited 0 but wrote no summary.json in %s (it must call nms.write_outputs)"):format(
          scene.script, out), log = log }
      end
    end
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

-- the tolerance of metric k in scene (its tolerances, the pinned one, the
-- scene's default, the project's)
local function tol_of(scene, k, pinned)
  local t = scene and scene.tolerances or {}
  return t[k] or pinned or t.default or G.TOL[k] or G.TOL.default
end
G.tolerance = tol_of

-- G.compare(scene, r) -> list of {ok, text, line, metric, want, got, tol}; the
-- lines read like "FAIL nms2 ankle_p_max_W: 288.1 -> 301.5 (+4.6 %, band 2 %)"
-- (text: without the "ok   "/"FAIL " prefix)
function G.compare(scene, r)
  local out = {}
  local name = scene.name
  local function add(ok, metric, text)
    out[#out + 1] = { ok = ok, metric = metric, text = name .. " " .. text,
      line = (ok and "ok   " or "FAIL ") .. name .. " " .. text }
  end
  local function g(v) return type(v) == "number" and ("%.5g"):format(v) or tostring(v) end
  if r.error and not r.state_hash then add(false, "run", "did not run: " .. tostring(r.error)); return out end
  local ex = scene.expected or {}
  if ex.walked ~= nil then
    add(r.walked == ex.walked, "walked", ("walked: expected %s, got %s (%s)"):format(tostring(ex.walked),
      tostring(r.walked), R.status(r)))
  end
  for _, k in ipairs(nms.sorted_keys(ex.metrics or {})) do
    local want = ex.metrics[k][1]
    local tol = tol_of(scene, k, ex.metrics[k][2])
    local got = value_of(r, k)
    if type(got) ~= "number" then
      add(false, k, ("%s: %s -> missing"):format(k, g(want)))
    else
      local band = tol * math.abs(want)
      if want == 0 then band = tol end
      local ok = math.abs(got - want) <= band + 1e-12
      local rel = want ~= 0 and ("%+.1f %%"):format(100 * (got - want) / math.abs(want)) or ("%+g"):format(got - want)
      add(ok, k, ("%s: %s -> %s (%s, band %g %%)"):format(k, g(want), g(got), rel, 100 * tol))
    end
  end
  if ex.state_hash then
    local ok = r.state_hash == ex.state_hash
    add(ok, "state_hash", ("state_hash: %s -> %s%s"):format(ex.state_hash, tostring(r.state_hash),
      ok and "" or ("  (new hash to paste: state_hash = \"%s\", or run nms regress --update)"):format(tostring(r.state_hash))))
  end
  return out
end

-- Metrics that measure the machine, not the run: never pinned (a pinned
-- real-time factor fails whenever the machine is busy). A name is a timing
-- when it is one of these or ends in _wall_s / _cpu_s.
G.TIMING = { rtf = true, wall_s = true, cpu_s = true, us_per_step = true, steps_per_s = true }
local function timing(k) return G.TIMING[k] or k:find("_wall_s$") or k:find("_cpu_s$") end

-- the names a run reports that can be pinned: every finite number (and
-- boolean, as 0/1) among its metrics except timings, n_steps, and
-- fall_time_s after a fall
function G.pinnable(r)
  local names = {}
  for _, k in ipairs(nms.sorted_keys(r.metrics or {})) do
    local v = r.metrics[k]
    if type(k) == "string" and not timing(k) and (finite(v) or type(v) == "boolean") then names[#names + 1] = k end
  end
  local have = {}
  for _, k in ipairs(names) do have[k] = true end
  if finite(r.n_steps) and not have.n_steps then names[#names + 1] = "n_steps" end
  if not r.walked and finite(r.fall_time_s) and not have.fall_time_s then names[#names + 1] = "fall_time_s" end
  table.sort(names)
  return names
end

-- the expected block measured from r, keeping the tolerances of old (the
-- pinned block) and taking scene.tolerances; nil and why when r reports
-- nothing to pin
function G.expected(r, old, scene)
  old = old or {}
  local ex = { walked = r.walked and true or false, state_hash = r.state_hash, metrics = {} }
  local names = G.pinnable(r)
  if #names == 0 then
    return nil, "the run reports no finite numeric metric to pin (a script passes its own to " ..
      "nms.write_outputs(sim, {metrics = {name = value}}))"
  end
  for _, k in ipairs(names) do
    local pinned = old.metrics and type(old.metrics[k]) == "table" and old.metrics[k][2] or nil
    ex.metrics[k] = { value_of(r, k), tol_of(scene, k, pinned) }
  end
  return ex
end

-- the four configurations as regression scenes (regress_update.lua creates
-- missing files from these): scenes/regress/<file>.lua of nms.paper.data.CONFIGS
G.DEFAULTS = {}
for i, c in ipairs(P.CONFIGS) do G.DEFAULTS[i] = { name = c.file, config = c.key } end

function G.default(d, gains)
  local c = P.config(d.config)
  return { name = d.name, runner = "experiment", config = d.config,
    description = c.name .. ": " .. c.text .. (#c.springs == 0 and " (10 s)" or " (paper springs, 10 s)"),
    run = { gains = gains or R.DEFAULT_GAINS, springs = "paper", duration = 10 } }
end

-- the file nms regress --update writes: a header naming the command, then the
-- scene in nms.serialize's readable layout (sorted keys, one metric a line)
function G.scene_text(scene)
  local t = {}
  for _, k in ipairs({ "name", "description", "runner", "config", "script", "run", "tolerances", "timeout_s",
    "expected" }) do t[k] = scene[k] end
  local what = scene.description or (P.find(scene.config or "") and P.find(scene.config).text) or ""
  return ("-- Regression scene %s%s\n" ..
    "-- Pinned by `nms regress --update`; `nms regress` checks it: walked and the state hash must\n" ..
    "-- match and every metric stay in its band {value, tol_rel} (tolerances = {default = x,\n" ..
    "-- <metric> = x} overrides them). After an intended change, run `nms regress --update` on this\n" ..
    "-- file again and review the diff.\n" ..
    "return %s\n"):format(scene.name, what ~= "" and (": " .. what) or "",
    ser.encode(t, { pretty = true, number = "%.10g" }))
end

-- ---------------------------------------------------------------- JUnit XML
-- text safe inside an XML attribute or element: & < > " ' escaped, the
-- control characters XML 1.0 forbids dropped
function G.xml_escape(s)
  s = tostring(s):gsub("[%z\1-\8\11\12\14-\31]", "")
  return (s:gsub("[&<>\"']", { ["&"] = "&amp;", ["<"] = "&lt;", [">"] = "&gt;", ['"'] = "&quot;", ["'"] = "&apos;" }))
end

-- G.junit(rows, wall_s) -> the XML text. rows: one per scene,
-- {name, file, time, error = why (the scene did not load or run),
--  cases = {{name, ok, message}}}: one testsuite per scene, one testcase
-- per checked value (classname = the scene, name = the metric)
function G.junit(rows, wall_s)
  local x = G.xml_escape
  local tests, failures, errors = 0, 0, 0
  local body = {}
  for _, row in ipairs(rows) do
    local cases, nf, ne = {}, 0, 0
    if row.error then
      ne = 1
      cases[1] = ('    <testcase classname="%s" name="run" time="%.3f">\n      <error message="%s">%s</error>\n    </testcase>')
        :format(x(row.name), row.time or 0, x(row.error:match("^[^\n]*")), x(row.error))
    else
      for _, c in ipairs(row.cases or {}) do
        local t = ('    <testcase classname="%s" name="%s" time="0">'):format(x(row.name), x(c.name))
        if c.ok then
          cases[#cases + 1] = (t:gsub(">$", "/>"))
        else
          nf = nf + 1
          cases[#cases + 1] = ('%s\n      <failure message="%s">%s</failure>\n    </testcase>'):format(t,
            x(c.message), x(c.message))
        end
      end
    end
    tests, failures, errors = tests + #cases, failures + nf, errors + ne
    body[#body + 1] = ('  <testsuite name="%s" file="%s" tests="%d" failures="%d" errors="%d" time="%.3f">\n%s\n  </testsuite>')
      :format(x(row.name), x(row.file or ""), #cases, nf, ne, row.time or 0, table.concat(cases, "\n"))
  end
  return ('<?xml version="1.0" encoding="UTF-8"?>\n<testsuites name="nms regress" tests="%d" failures="%d" errors="%d" time="%.3f">\n%s\n</testsuites>\n')
    :format(tests, failures, errors, wall_s or 0, table.concat(body, "\n"))
end

return G
