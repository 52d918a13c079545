-- The Lua half of the nms library. The host has already filled the global
-- `nms` table with its C modules (nms.core, nms.json, nms.mtu, ...), the
-- -D parameters (nms.params) and the output folder (nms.out_dir).
local nms = nms
local core = nms.core

-- keys of a table in sorted order: never let output depend on pairs()
function nms.sorted_keys(t)
  local keys = {}
  for k in pairs(t) do keys[#keys + 1] = k end
  table.sort(keys, function(a, b)
    if type(a) == type(b) then return a < b end
    return type(a) < type(b)
  end)
  return keys
end

-- -D parameters: nms.params records every name the run asks for, so that a
-- -D key no part of the run read (a misspelling: -D durration=1) is an error
-- at the end naming the ones it did read (nms.check_params). Keys read by
-- the library in forked workers (seed: nms.summary) or by the test harness
-- (nms_bin) always count as read.
do
  local given, asked = nms.params or {}, {}
  nms._params_given, nms._params_asked = given, asked
  -- (backend, report, max_wall_s: read by the library in every run)
  nms.PARAMS_ALWAYS_READ = { nms_bin = true, seed = true, backend = true, report = true, max_wall_s = true }
  -- edit distance (insertions, deletions, substitutions), for "did you mean"
  local function distance(a, b)
    local prev = {}
    for j = 0, #b do prev[j] = j end
    for i = 1, #a do
      local cur = { [0] = i }
      for j = 1, #b do
        local c = a:sub(i, i) == b:sub(j, j) and 0 or 1
        cur[j] = math.min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + c)
      end
      prev = cur
    end
    return prev[#b]
  end
  nms._edit_distance = distance
  nms.params = setmetatable({}, {
    __index = function(_, k)
      -- in a forked worker the parent hears of it (engine/host/lua_parallel.c)
      if not asked[k] and type(k) == "string" then core.note_param_read(k) end
      asked[k] = true
      -- asked for a name not given while a given, unread key is one or two
      -- edits away: a misspelling, said now rather than after the run
      if given[k] == nil and type(k) == "string" and #k > 3 then
        for g in pairs(given) do
          if type(g) == "string" and not asked[g] and not nms.PARAMS_ALWAYS_READ[g] and distance(g, k) <= 2 then
            error(("-D %s=%s: not a parameter of this run; did you mean -D %s=?"):format(g, tostring(given[g]), k), 0)
          end
        end
      end
      return given[k]
    end,
    __newindex = function(_, k, v) given[k] = v end,
    __pairs = function()
      for k in pairs(given) do
        if not asked[k] and type(k) == "string" then core.note_param_read(k) end
        asked[k] = true
      end
      return next, given, nil
    end,
  })
end

-- nms.declare_params(names): the -D keys this script and what it calls read,
-- declared before any work: a -D key given that is not among them (nor one
-- the library reads in every run, nms.PARAMS_ALWAYS_READ) is refused now,
-- naming the nearest declared name, instead of after an hours-long run.
-- names: a list of strings, or a table whose keys are the names (values
-- ignored: { duration = 10, dt = "step" }). The declared keys count as read.
-- Returns nothing; raises at the caller's line.
function nms.declare_params(names)
  if type(names) ~= "table" then
    error(("nms.declare_params: needs a list of parameter names (got a %s)"):format(type(names)), 2)
  end
  local decl = {}
  for k, v in pairs(names) do
    local name = math.type(k) == "integer" and v or k
    if type(name) ~= "string" or name == "" then
      error(("nms.declare_params: a parameter name must be a non-empty string (got %s)"):format(tostring(name)), 2)
    end
    decl[name] = true
  end
  local bad = {}
  for _, g in ipairs(nms.sorted_keys(nms._params_given)) do
    if type(g) == "string" and not decl[g] and not nms.PARAMS_ALWAYS_READ[g] and not nms._params_asked[g] then
      bad[#bad + 1] = g
    end
  end
  local declared = nms.sorted_keys(decl)
  for _, k in ipairs(declared) do nms._params_asked[k] = true; core.note_param_read(k) end
  if #bad == 0 then return end
  local parts = {}
  for _, g in ipairs(bad) do
    local best, bd
    for _, d in ipairs(declared) do
      local dd = nms._edit_distance(g, d)
      if dd <= 2 and (not bd or dd < bd) then best, bd = d, dd end
    end
    parts[#parts + 1] = ("-D %s=%s%s"):format(g, tostring(nms._params_given[g]),
      best and ("; did you mean -D " .. best .. "=?") or "")
  end
  error(("%s: %s: not %s of this script (it declares: %s)"):format(nms.script or "nms",
    table.concat(parts, ", "), #bad == 1 and "a parameter" or "parameters",
    #declared > 0 and table.concat(declared, ", ") or "none"), 2)
end

-- the -D keys given but never read: nil, or a message naming them and the names the run read
function nms.check_params()
  local unread, asked = {}, {}
  for _, k in ipairs(nms.sorted_keys(nms._params_given)) do
    if not nms._params_asked[k] and not nms.PARAMS_ALWAYS_READ[k] then unread[#unread + 1] = k end
  end
  if #unread == 0 then return end
  for _, k in ipairs(nms.sorted_keys(nms._params_asked)) do
    if type(k) == "string" and not nms.PARAMS_ALWAYS_READ[k] then asked[#asked + 1] = k end
  end
  local parts = {}
  for _, k in ipairs(unread) do parts[#parts + 1] = ("-D %s=%s"):format(k, tostring(nms._params_given[k])) end
  return ("%s: %s: no part of the run read %s (the parameters it read: %s)"):format(nms.script or "nms",
    table.concat(parts, ", "), #unread == 1 and "this parameter" or "these parameters",
    #asked > 0 and table.concat(asked, ", ") or "none")
end

-- A study's parts that could not be run (an error, a crash, a timeout: a
-- full disk) are not results. Called after the study wrote its outputs:
-- raises (exit 1) naming every failed part, so `make paper` and the
-- sweeps do not exit 0 when their parts failed. errs: nms.parallel.map's
-- error list (or any list of error values, nil for a part that ran);
-- names[i]: part i's name (default its index); n: the number of parts.
function nms.fail_parts(label, errs, n, names)
  local bad = {}
  for i = 1, n do
    if errs[i] ~= nil then
      bad[#bad + 1] = ("%s (%s)"):format(names and tostring(names[i]) or tostring(i),
        tostring(errs[i]):match("^[^\n]*"))
    end
  end
  if #bad > 0 then
    error(("%s: %d of %d parts failed: %s"):format(label, #bad, n, table.concat(bad, "; ")), 0)
  end
end

local function deep_merge(base, over)
  if type(over) ~= "table" then return over end
  local out = {}
  for k, v in pairs(base or {}) do out[k] = v end
  for _, k in ipairs(nms.sorted_keys(over)) do
    local v = over[k]
    if type(v) == "table" and type(out[k]) == "table" and #v == 0 and next(v) ~= nil then
      out[k] = deep_merge(out[k], v)
    else
      out[k] = v
    end
  end
  return out
end
nms.merge = deep_merge

-- A scene by name ("human" -> <home>/scenes/human.lua), by path, or a table.
function nms.scene(name)
  if type(name) == "table" then return name, "scene table" end
  if type(name) ~= "string" then
    error(("a scene is a name (\"human\"), a path or a table (got a %s)"):format(type(name)), 2)
  end
  local path = name
  if not path:find("/") and not path:find("%.lua$") then
    path = nms.home .. "/scenes/" .. name .. ".lua"
  end
  local chunk, err = loadfile(path)
  if not chunk then
    -- the parser's own limits come without a position
    if not tostring(err):find(path, 1, true) then err = path .. ": cannot be compiled: " .. tostring(err) end
    error(err, 2)
  end
  local ok, scene = pcall(chunk)
  if not ok then error(scene, 2) end
  if type(scene) ~= "table" then
    error(path .. ": a scene file must return a table (got " .. type(scene) .. ")", 2)
  end
  return scene, path
end

-- nms.load(scene, overrides) -> sim. Overrides merge into the scene table
-- (e.g. {dt = 0.00025, ground = {belt_speed = 0.55}}).
function nms.load(scene, overrides)
  local okscene, tbl, source = pcall(nms.scene, scene)
  if not okscene then error("nms.load: " .. tostring(tbl), 2) end
  if overrides ~= nil and type(overrides) ~= "table" then
    error(("nms.load: overrides must be a table (got a %s)"):format(type(overrides)), 2)
  end
  if overrides then tbl = deep_merge(tbl, overrides) end
  local ok, sim = pcall(core.load, tbl, source)
  if not ok then error(sim, 2) end -- blame the script line that called nms.load
  nms._scene_tables = nms._scene_tables or setmetatable({}, { __mode = "k" })
  nms._scene_tables[sim] = tbl
  nms._scene_sources = nms._scene_sources or setmetatable({}, { __mode = "k" })
  nms._scene_sources[sim] = source
  return sim
end

-- The scene table a sim was built from (after overrides), and its file.
function nms.scene_of(sim) return nms._scene_tables and nms._scene_tables[sim] end
function nms.scene_source(sim)
  local src = nms._scene_sources and nms._scene_sources[sim]
  if src and nms.home and src:sub(1, #nms.home + 1) == nms.home .. "/" then src = src:sub(#nms.home + 2) end
  return src
end

-- The valid ranges of the -D parameters the shipped scripts read, by name:
-- {lo, hi, integer}. A value outside is an error naming the flag and the
-- range (not a run that quietly analyses something else).
nms.PARAM_RANGES = {
  step = { 1, 10000, true }, steady = { 1, 10000, true }, average = { 1, 1000, true },
  generations = { 1, 1e6, true }, stall = { 1, 1e6, true }, workers = { 1, 1024, true },
  seed = { -2 ^ 53, 2 ^ 53, true }, every = { 1, 2 ^ 31 - 1, true },
  points = { 2, 10000, true }, levels = { 1, 30, true }, harmonics = { 1, 100, true },
  duration = { 1e-9, 1e6 }, robust_duration = { 1e-9, 1e6 }, settle = { 0, 1e6 },
  dt = { 1e-6, 0.01 }, timeout_s = { 1e-3, 1e7 }, sigma0 = { 1e-9, 10 },
  kp = { 0, 1e9 }, kd = { 0, 1e9 }, kd_ankle = { 0, 1e9 }, max_wall_s = { 1e-9, 1e7 },
}

-- A -D parameter with a default; a wrong type or a value outside its range
-- (nms.PARAM_RANGES) is an error naming the flag.
function nms.param(name, default)
  local v = nms.params[name]
  if v == nil then return default end
  local r = nms.PARAM_RANGES[name]
  if r then
    if type(v) ~= "number" or v ~= v or v < r[1] or v > r[2] or (r[3] and v ~= math.floor(v)) then
      error(("-D %s=%s: must be %s in [%s, %s]"):format(name, tostring(v), r[3] and "an integer" or "a number",
        ("%.10g"):format(r[1]), ("%.10g"):format(r[2])), 2)
    end
    if r[3] then v = math.tointeger(v) or v end
  end
  if type(default) == "number" and type(v) ~= "number" then
    error(("-D %s=%s: must be a number"):format(name, tostring(v)), 2)
  end
  if type(default) == "boolean" then
    if v == 1 or v == "1" or v == "true" then return true end
    if v == 0 or v == "0" or v == "false" then return false end
    error(("-D %s=%s: must be 0 or 1"):format(name, tostring(v)), 2)
  end
  return v
end

function nms.mkdir(path) core.mkdir(path) end
-- The one writer of output files (engine/sys/outfile.c): temp name, checked
-- writes, fsync, rename; a failure (a full disk) raises naming the file and
-- leaves nothing under its name. Every library writer goes through here.
function nms.write_file(path, text) core.write_file(path, text) end
-- A file built in memory, written whole through nms.write_file on close
-- (f:write(...) and f:close() as with io.open); scratch = true: no fsync.
function nms.output(path, scratch)
  local parts, o = {}, {}
  function o:write(...)
    for i = 1, select("#", ...) do parts[#parts + 1] = tostring((select(i, ...))) end
    return self
  end
  function o:close()
    core.write_file(path, table.concat(parts), not scratch)
    return true
  end
  return o
end

function nms.write_json(path, t)
  core.write_file(path, nms.json.encode(t, true) .. "\n")
end

-- A whole file's bytes, or nil and io.open's message when it cannot be opened.
function nms.read_file(path)
  local f, err = io.open(path, "rb")
  if not f then return nil, err end
  local s = f:read("a")
  f:close()
  return s
end

function nms.read_json(path)
  return nms.json.decode(assert(nms.read_file(path)))
end

-- The standard summary of a run, merged with extra fields.
-- status: "walked" (ran to the end), "fell", "diverged" (the state blew up;
-- fall_reason says what) or "interrupted" (an error, a signal or a budget
-- stopped the script; `interrupted` says why).
function nms.summary(sim, extra)
  local status, reason, t_fall = sim:status()
  local s = {
    scenario = nms.scenario,
    status = status == "running" and "walked" or status,
    walked = status == "running",
    sim_time_s = sim:time(),
    fall_time_s = t_fall or nms.json.null,
    fall_reason = reason or nms.json.null,
    seed = nms.param("seed", 1),
    dt_s = sim:dt(),
    state_hash = sim:hash(),
    metrics = {},
  }
  -- which model: the scene's name and file (human = Geyer's Simulink model,
  -- human_appendix = the paper appendix's; docs/RESULTS.md "Model variants")
  local ok, model = pcall(sim.model, sim)
  if ok and type(model) == "table" then s.model = model.name end
  local src = nms.scene_source and nms.scene_source(sim)
  if src then s.scene_source = src end
  for k, v in pairs(extra or {}) do s[k] = v end
  return s
end

-- recordings streamed to a file (sim:record{file =}) that no summary has
-- closed yet: nms.at_exit closes them after an error or a signal
nms._streams = {}

local record = core.sim_methods.record
function core.sim_methods.record(sim, opts)
  local ok, err = pcall(record, sim, opts)
  if not ok then error((tostring(err):gsub("^[^\n]-init%.lua:%d+: ", "")), 2) end
  if sim:timeseries_file() then
    nms._streams[#nms._streams + 1] = { sim = sim, file = sim:timeseries_file(),
      dir = sim:timeseries_file():match("^(.*)/[^/]*$") or "." }
  else
    -- in memory: written whole by nms.at_exit if the script stops before
    -- writing it (weak: a sim the script drops is not kept alive)
    nms._mem_count = (nms._mem_count or 0) + 1
    nms._mem_recs[sim] = nms._mem_count
  end
end
nms._mem_recs = setmetatable({}, { __mode = "k" })

local function unregister(sim)
  for i = #nms._streams, 1, -1 do
    if nms._streams[i].sim == sim then table.remove(nms._streams, i) end
  end
  nms._mem_recs[sim] = nil
end

-- names of the metrics that are numbers but not finite (NaN, Inf)
local function nonfinite(metrics)
  local bad = {}
  for _, k in ipairs(nms.sorted_keys(metrics or {})) do
    local v = metrics[k]
    if type(v) == "number" and (v ~= v or v == math.huge or v == -math.huge) then bad[#bad + 1] = k end
  end
  return bad
end

-- Writes timeseries.csv (if recorded; timeseries.npy when the recording streams
-- there) and summary.json into the output folder,
-- and report.html beside them with -D report=1 (scripts/nms/output/report.lua) unless
-- opts.report == false (a caller that writes the report itself, later).
-- A metric that is NaN or Inf is not a result: it is written as null, listed
-- in nonfinite_metrics, the status becomes "diverged", and after the files
-- are written this raises (a non-zero exit), naming the metrics.
function nms.write_outputs(sim, extra, dir, opts)
  dir = dir or nms.out_dir
  nms.mkdir(dir)
  if #sim:columns() > 0 then
    -- a recording streamed to timeseries.npy here is committed as such (no CSV beside it)
    local path = dir .. "/timeseries.csv"
    if sim:timeseries_file() == dir .. "/timeseries.npy" then path = dir .. "/timeseries.npy" end
    local ok, err = pcall(sim.write_timeseries, sim, path)
    if not ok then error((tostring(err):gsub("^[^\n]-init%.lua:%d+: ", "")), 2) end
  end
  local s = nms.summary(sim, extra)
  local bad = nonfinite(s.metrics)
  if #bad > 0 then
    for _, k in ipairs(bad) do s.metrics[k] = nms.json.null end
    s.nonfinite_metrics = bad
    s.status, s.walked = "diverged", false
  end
  nms.write_json(dir .. "/summary.json", s)
  -- its streamed CSV is now closed (unless it streams to another folder,
  -- which nms.at_exit then closes); an in-memory one is written
  if not sim:timeseries_file() then unregister(sim) end
  nms._mem_recs[sim] = nil
  if not (opts and opts.report == false) and nms.param("report", false) then
    require("nms.output.report").write_sim(dir, sim, s)
  end
  if #bad > 0 then
    error(("%s/summary.json: metrics %s are not finite (NaN or Inf): the run is not a result"):format(dir,
      table.concat(bad, ", ")), 2)
  end
  return s
end

-- -D report=yes fails here, before the run, not when the outputs are written
if nms.params and nms.params.report ~= nil then nms.param("report", false) end

-- After an error, a signal or a budget: every streamed recording is closed
-- whole and its folder gets a summary.json saying "interrupted" and why.
-- (only_sim: just that sim's recording)
local function close_one(st, failed, why)
  -- (a stream that failed, e.g. on a full disk, is already removed)
  local ok, err = false, "the recording could not be written"
  if st.sim:timeseries_file() then
    ok, err = pcall(st.sim.write_timeseries, st.sim, st.file)
    if not ok then io.stderr:write("nms: ", tostring(err), "\n") end
  end
  if not failed then return end
  local oks, serr = pcall(function()
    local s = nms.summary(st.sim, { status = "interrupted", walked = false,
      interrupted = why or "error", timeseries_rows = ok and err or nms.json.null })
    nms.write_json(st.dir .. "/summary.json", s)
  end)
  if not oks then io.stderr:write("nms: ", tostring(serr), "\n") end
end

-- whether a path exists (a file, a folder, ...): the library's one test of it
function nms.exists(path) return nms.core.file_type(path) ~= nil end
local exists = nms.exists

-- After an error or a signal: the recordings kept in memory (sim:record
-- without file) that no nms.write_outputs wrote are written whole into the
-- output folder (timeseries.csv, or timeseries_interrupted_<k>.csv beside
-- one already there) with a summary.json saying "interrupted", why, and that
-- the recording was written from memory at the stop. (done: folders whose
-- summary.json the streamed recordings just wrote)
local function write_memory_recordings(why, done)
  local list = {}
  for sim, k in pairs(nms._mem_recs) do list[#list + 1] = { sim = sim, k = k } end
  table.sort(list, function(a, b) return a.k < b.k end)
  nms._mem_recs = setmetatable({}, { __mode = "k" })
  local dir = nms.out_dir
  for _, r in ipairs(list) do
    local sim = r.sim
    local okc, cols = pcall(sim.columns, sim)
    if okc and #cols > 0 and not sim:timeseries_file() then
      local ok, err = pcall(function()
        nms.mkdir(dir)
        local name = exists(dir .. "/timeseries.csv") and ("timeseries_interrupted_" .. r.k .. ".csv") or "timeseries.csv"
        local rows = sim:write_timeseries(dir .. "/" .. name)
        if not done[dir] then
          done[dir] = true
          nms.write_json(dir .. "/summary.json", nms.summary(sim, { status = "interrupted", walked = false,
            interrupted = why or "error", timeseries_rows = rows, timeseries_file = name,
            timeseries_from = "memory (sim:record without file), written whole when the script stopped" }))
        end
      end)
      if not ok then io.stderr:write("nms: ", tostring(err), "\n") end
    end
  end
end

local function close_streams(failed, why, only_sim, with_memory)
  local streams, keep = nms._streams, {}
  nms._streams = keep
  core.guard_hold(true) -- an interruption must not interrupt the closing
  local done = {}
  for _, st in ipairs(streams) do
    if only_sim and st.sim ~= only_sim then keep[#keep + 1] = st else
      close_one(st, failed, why)
      if failed then done[st.dir] = true end
    end
  end
  if failed and with_memory and not only_sim then write_memory_recordings(why, done) end
  core.guard_hold(false)
end

-- in a forked worker of nms.parallel.map, after its evaluation (from C):
-- its streamed recordings closed whole, and with failed a summary.json
-- saying "interrupted" and why (its in-memory ones die with it: the
-- parent's output folder is not theirs)
function nms._worker_exit(failed, why)
  nms._exit_hooks = {}
  close_streams(failed, why)
end

-- Pretty printer for the interactive prompt.
local function show_value(v, indent, seen)
  indent = indent or ""
  if type(v) ~= "table" then
    return type(v) == "string" and string.format("%q", v) or tostring(v)
  end
  seen = seen or {}
  if seen[v] then return "<cycle>" end
  seen[v] = true
  local parts = {}
  for _, k in ipairs(nms.sorted_keys(v)) do
    parts[#parts + 1] = indent .. "  " .. tostring(k) .. " = " .. show_value(v[k], indent .. "  ", seen)
    if #parts > 60 then parts[#parts + 1] = indent .. "  ..."; break end
  end
  return "{\n" .. table.concat(parts, ",\n") .. "\n" .. indent .. "}"
end
function nms.show(...)
  local out = {}
  for i = 1, select("#", ...) do out[#out + 1] = show_value((select(i, ...))) end
  print(table.concat(out, "\t"))
end

-- at_exit hooks: run when the script ends (also after an error)
nms._exit_hooks = {}
function nms.on_exit(fn) nms._exit_hooks[#nms._exit_hooks + 1] = fn end
nms.close_recordings = close_streams

function nms.at_exit(failed, why)
  local hooks = nms._exit_hooks
  nms._exit_hooks = {}
  local hook_err
  for _, fn in ipairs(hooks) do
    local ok, err = pcall(fn, failed, why)
    if not ok then hook_err = hook_err or err end
  end
  close_streams(failed or hook_err ~= nil, why or hook_err, nil, not nms.interactive)
  if hook_err then error(hook_err, 0) end
  -- -D keys that no part of the run read: an error after the outputs are whole
  if not failed and not nms.interactive then
    local msg = nms.check_params()
    if msg then
      io.stderr:write("nms: " .. msg .. "\n")
      os.exit(2)
    end
  end
end

-- the output folder exists before the script runs (a script's own
-- nms.write_json into it works from the first line)
if nms.script then core.mkdir(nms.out_dir) end

-- The Lua modules that are fields of nms, one name each: nms.gait is
-- require("nms.analysis.gait"), ... (nms.render is the C module with the Lua
-- functions of scripts/nms/output/render.lua added). The folders of
-- scripts/nms/ group the modules by concept: docs/CONVENTIONS.md.
for _, m in ipairs({ { "render", "output.render" }, { "plot", "output.plot" }, { "gait", "analysis.gait" },
  { "optimize", "optimisation.optimize" }, { "muscles", "model.muscles" }, { "walker", "model.walker" },
  { "cost", "optimisation.cost" }, { "rng", "optimisation.rng" }, { "serialize", "output.serialize" },
  { "perturb", "run.perturb" }, { "export", "output.export" }, { "progress", "run.progress" } }) do
  nms[m[1]] = require("nms." .. m[2])
end

-- The modules' names before they were grouped into folders: require of one
-- is an error that names the module it is now (no second name for a module).
local MOVED = {
  muscles = "model.muscles", walker = "model.walker", robot = "model.biped_robot",
  perturb = "run.perturb", progress = "run.progress", mpi_map = "run.mpi_map",
  conv = "run.convergence", regress = "run.regression",
  gait = "analysis.gait", robustness = "analysis.robustness_trials",
  cost = "optimisation.cost", optimize = "optimisation.optimize", rng = "optimisation.rng",
  optimize_many = "optimisation.optimize_many", eval_walker = "optimisation.eval_walker",
  export = "output.export", plot = "output.plot", render = "output.render",
  report = "output.report", serialize = "output.serialize",
  paper = "paper.data", paper_run = "paper.run_config", paper_plots = "paper.figures",
  findings = "paper.findings", spring_fit = "paper.springs",
  experiments = "paper.run_config, paper.findings, paper.springs, paper.figures, paper.data or run.regression",
}
-- (a searcher before the file searchers: the error is raised at the line of
-- the require, not buried in the list of files tried)
table.insert(package.searchers, 2, function(name)
  local old = name:match("^nms%.([%w_]+)$")
  local now = old and MOVED[old]
  if now then
    error(("module '%s' is now %s (docs/CONVENTIONS.md, \"The Lua library\")"):format(name,
      "nms." .. now:gsub(", ", ", nms."):gsub(" or ", " or nms.")), 3)
  end
end)

-- A name with a _lua suffix (nms.muscles_lua, ...) is an error that names
-- the module to use.
setmetatable(nms, { __index = function(_, k)
  local base = type(k) == "string" and k:match("^(%a+)_lua$")
  if base and rawget(nms, base) then
    error(("nms.%s is now nms.%s"):format(k, base), 2)
  end
end })

-- the backend of nms.parallel.map: -D backend=fork (default) | mpi
require("nms.run.mpi_map").install(nms.parallel, nms.params.backend)
-- help() and help(fn) from docs/API.md (the prompt's help; also in scripts)
do
  local ok, H = pcall(require, "nms.help")
  if ok then _G.help = H.help end
end

return nms
