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
  nms.PARAMS_ALWAYS_READ = { nms_bin = true, seed = true }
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
  nms.params = setmetatable({}, {
    __index = function(_, k)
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
      for k in pairs(given) do asked[k] = true end
      return next, given, nil
    end,
  })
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
  local path = name
  if not path:find("/") and not path:find("%.lua$") then
    path = nms.home .. "/scenes/" .. name .. ".lua"
  end
  local chunk, err = loadfile(path)
  if not chunk then error(err, 2) end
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
  local tbl, source = nms.scene(scene)
  if overrides then tbl = deep_merge(tbl, overrides) end
  local ok, sim = pcall(core.load, tbl, source)
  if not ok then error(sim, 2) end -- blame the script line that called nms.load
  nms._scene_tables = nms._scene_tables or setmetatable({}, { __mode = "k" })
  nms._scene_tables[sim] = tbl
  return sim
end

-- The scene table a sim was built from (after overrides).
function nms.scene_of(sim) return nms._scene_tables and nms._scene_tables[sim] end

-- A -D parameter with a default; a wrong type is an error naming the flag.
function nms.param(name, default)
  local v = nms.params[name]
  if v == nil then return default end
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
function nms.write_file(path, text) core.write_file(path, text) end

function nms.write_json(path, t)
  core.write_file(path, nms.json.encode(t, true) .. "\n")
end

function nms.read_json(path)
  local f = assert(io.open(path, "r"))
  local s = f:read("a")
  f:close()
  return nms.json.decode(s)
end

-- The standard summary of a run (issue 2 item 7), merged with extra fields.
function nms.summary(sim, extra)
  local status, reason, t_fall = sim:status()
  local s = {
    scenario = nms.scenario,
    walked = status == "running",
    sim_time_s = sim:time(),
    fall_time_s = t_fall or nms.json.null,
    fall_reason = reason or nms.json.null,
    seed = nms.param("seed", 1),
    dt_s = sim:dt(),
    state_hash = sim:hash(),
    metrics = {},
  }
  for k, v in pairs(extra or {}) do s[k] = v end
  return s
end

-- Writes timeseries.csv (if recorded) and summary.json into the output folder.
function nms.write_outputs(sim, extra, dir)
  dir = dir or nms.out_dir
  nms.mkdir(dir)
  if #sim:columns() > 0 then sim:write_timeseries(dir .. "/timeseries.csv") end
  local s = nms.summary(sim, extra)
  nms.write_json(dir .. "/summary.json", s)
  return s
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
function nms.at_exit(failed)
  for _, fn in ipairs(nms._exit_hooks) do fn(failed) end
  nms._exit_hooks = {}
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

-- optional Lua modules (present once written)
for _, name in ipairs({ "render", "plot", "gait", "optimize", "muscles", "walker" }) do
  local ok, mod = pcall(require, "nms." .. name)
  if ok then
    nms[name .. "_lua"] = mod
  elseif not tostring(mod):find("module 'nms." .. name .. "' not found", 1, true) then
    error(mod, 0)
  end
end

-- the public names of the Lua modules
nms.optimize = nms.optimize_lua
nms.gait = nms.gait_lua
nms.walker = nms.walker_lua
nms.muscles = nms.muscles_lua
for _, name in ipairs({ "cost", "rng", "serialize", "perturb", "export", "progress" }) do
  local ok, mod = pcall(require, "nms." .. name)
  if ok then nms[name] = mod end
end

-- help() and help(fn) from docs/API.md (the prompt's help; also in scripts)
do
  local ok, H = pcall(require, "nms.help")
  if ok then _G.help = H.help end
end

return nms
