-- The fuzz target: a mutation fuzzer over the shipped scenes and scripts,
-- run inside one nms process (make fuzz; tools/fuzz.sh drives it).
--
-- Input i of seed S is a small Lua script, generated deterministically from
-- (S, i) by nms.rng, one of:
--   scene  a shipped scene (human, drop, robot) with 0-2 fields replaced by
--          hostile values (0, -0, NaN, +-Inf, 1e300, 1e8, wrong types,
--          deleted, duplicated array items), loaded, then 0-6 API calls with
--          hostile arguments (run, step, set_torque, record with channels,
--          muscles, save/restore, series, write_timeseries, status, ...);
--   text   a shipped scene file's text with byte and token mutations, run
--          (with an instruction budget) and loaded if it returns a table;
--   script a shipped script's text with byte and token mutations, compiled.
-- Each input runs under pcall in its own environment: a Lua error is the
-- expected, clear outcome; what the fuzzer hunts is the process dying (a
-- signal, an abort, a sanitizer report). Before running input i its index
-- is written to the progress file, so the driver can name and keep the input
-- that killed the process (-D save=: write input i's text).
--
-- -D seed=S -D start=I -D n=N [-D progress=FILE] [-D save=PATH -D only=I]
-- [-D replay=DIR]: run the inputs saved in DIR (the regression corpus);
-- -D profile=1: CPU seconds per kind of input, and how the loaded sims ended;
-- -D crash_at=I: die by SIGSEGV at input I (a test of tools/fuzz.sh).
local rng_mod = require("nms.optimisation.rng")
local ser = require("nms.output.serialize")

local seed = math.tointeger(nms.params.seed or 1) or 1
local start = math.tointeger(nms.params.start or 1) or 1
local n = math.tointeger(nms.params.n or 1000) or 1000
local progress_path = nms.params.progress
local home = nms.home
local out = nms.out_dir
nms.mkdir(out)

local function slurp(p)
  local f = assert(io.open(p, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

local SCENES = { "human", "drop", "robot" }
local SCENE_TEXT, SCENE_TBL = {}, {}
for _, s in ipairs(SCENES) do
  SCENE_TEXT[s] = slurp(home .. "/scenes/" .. s .. ".lua")
  SCENE_TBL[s] = (nms.scene(s))
end
local SCRIPTS = {}
for _, s in ipairs({ "drop", "nms_ref", "robot", "stand", "optimize_ref", "sweep", "paper" }) do
  local ok, t = pcall(slurp, home .. "/scripts/" .. s .. ".lua")
  if ok then SCRIPTS[#SCRIPTS + 1] = t end
end

-- ---- hostile values -----------------------------------------------------
local NUMS = { 0, -0.0, -1, 1, 1e-300, 1e300, -1e300, 0 / 0, math.huge, -math.huge, 2 ^ 53, 2 ^ 63,
  1e8, -1e8, 0.5, 1e-9, 100, 1e4, math.maxinteger, math.mininteger, 2 ^ 32 + 1, 0.001 }

local function num(r, base)
  local k = r:int(#NUMS + 4)
  if k <= #NUMS then return NUMS[k] end
  base = type(base) == "number" and base or 1
  if k == #NUMS + 1 then return base * 10 end
  if k == #NUMS + 2 then return -base end
  if k == #NUMS + 3 then return base * (1 + 1e-9) end
  return base * 1e6
end

local function value(r, old)
  if type(old) == "number" and r:int(10) <= 7 then return num(r, old) end -- mostly: same type, hostile value
  local k = r:int(10)
  if k <= 5 then return num(r, old) end
  if k == 6 then return ({ "", "x", "human", "hat", "thigh_l", ("a"):rep(300), "1e9", "nan" })[r:int(8)] end
  if k == 7 then return r:int(2) == 1 end
  if k == 8 then return {} end
  if k == 9 then return { num(r), num(r) } end
  return nil
end

-- every path to a leaf (or a table) of t, sorted (not pairs() order)
local function paths(t, prefix, acc, depth)
  acc = acc or {}
  depth = depth or 0
  for _, k in ipairs(nms.sorted_keys(t)) do
    local p = { table.unpack(prefix or {}) }
    p[#p + 1] = k
    acc[#acc + 1] = p
    if type(t[k]) == "table" and depth < 6 then paths(t[k], p, acc, depth + 1) end
  end
  return acc
end

local function deepcopy(v)
  if type(v) ~= "table" then return v end
  local c = {}
  for k, x in pairs(v) do c[k] = deepcopy(x) end
  return c
end

local function shallow(t)
  local c = {}
  for k, v in pairs(t) do c[k] = v end
  return c
end

-- the mutated scene shares every table it does not change with the shipped
-- one: only the tables on a mutated path are copied (cheap per input)
local PATHS = {}
local function mutate_table(r, name)
  PATHS[name] = PATHS[name] or paths(SCENE_TBL[name])
  local ps = PATHS[name]
  local t = shallow(SCENE_TBL[name])
  for _ = 1, r:int(3) - 1 do -- 0 (a valid scene: the calls are the input), 1 or 2
    local p = ps[r:int(#ps)]
    local parent = t
    for i = 1, #p - 1 do
      local c = parent[p[i]]
      if type(c) ~= "table" then parent = nil; break end
      c = shallow(c)
      parent[p[i]] = c
      parent = c
    end
    if type(parent) == "table" then
      local k = p[#p]
      local kind = r:int(6)
      if kind == 1 and math.type(k) == "integer" and k <= #parent + 1 then
        table.insert(parent, k, deepcopy(parent[k])) -- duplicate an array item
      elseif kind == 2 and math.type(k) == "integer" and k <= #parent then
        table.remove(parent, k)
      else
        parent[k] = value(r, parent[k])
      end
    end
  end
  return t
end

-- ---- byte and token mutations of text ----------------------------------
local TOKENS = { "{", "}", "(", ")", ",", "=", "nil", "0", "-1", "1e309", "0/0", "..", "\"", "[[", "end",
  "function", "local", "return", "#", "~", "{{{{{{{{", "}}}}" }

local function mutate_text(r, s)
  for _ = 1, r:int(8) do
    local pos = r:int(#s + 1)
    local kind = r:int(4)
    if kind == 1 then -- delete a run
      s = s:sub(1, pos - 1) .. s:sub(pos + r:int(16))
    elseif kind == 2 then -- insert a token
      s = s:sub(1, pos - 1) .. TOKENS[r:int(#TOKENS)] .. s:sub(pos)
    elseif kind == 3 then -- replace a byte
      s = s:sub(1, pos - 1) .. string.char(r:int(256) - 1) .. s:sub(pos + 1)
    else -- a number in the text gets a hostile value
      local i = 0
      local target = r:int(40)
      local v = string.format("%.17g", num(r))
      s = s:gsub("%-?%d+%.?%d*", function(m)
        i = i + 1
        if i == target then return v end
      end)
    end
  end
  return s
end

-- ---- API calls ------------------------------------------------------------
local function lit(v)
  if type(v) == "table" then return ser.encode(v) end
  if type(v) == "number" or type(v) == "string" then return string.format("%q", v) end
  return tostring(v)
end

local JOINTS = { "hip_l", "knee_l", "ankle_r", "hip", "nope", "" }
local CALLS = {
  function(r) return ("sim:run(%s)"):format(lit(({ 0, 0.001, 0.004, -1, 0 / 0, math.huge, 1e300, 2 ^ 63, "0.002", {} })[r:int(10)])) end,
  function(r) return ("sim:step(%s)"):format(lit(({ 1, 10, 0, -5, 2 ^ 63, 0.5, "3" })[r:int(7)])) end,
  function(r) return ("sim:set_torque(%s, %s)"):format(lit(JOINTS[r:int(#JOINTS)]), lit(num(r, 10))) end,
  function(r)
    local ch = ({ "", "channels = {x = function(s) return %s end},", "channels = {[%s] = function() return 1 end},",
      "channels = {t_s = function() return 1 end}," })[r:int(4)]
    return ("sim:record{every = %s, %s}"):format(lit(({ 1, 2, 0, -1, 2 ^ 32 + 1, 0.5, "2" })[r:int(7)]),
      ch:format(lit(value(r, 1))))
  end,
  function(r)
    local mus = ({ "SOL", "GAS", "TA", "VAS", "FOO" })[r:int(5)]
    local field = ({ "F_max", "l_opt", "v_max", "l_slack", "k" })[r:int(5)]
    return ("nms.muscles.attach(sim, {muscles = {%s = {scale = {%s = %s}}}})"):format(mus, field, lit(num(r, 1)))
  end,
  function(r)
    local mus = ({ "SOL", "GAS" })[r:int(2)]
    return ("nms.muscles.attach(sim, {muscles = {%s = {mode = %s, k = %s}}})"):format(mus,
      lit(({ "spring", "removed", "hill", "x" })[r:int(4)]), lit(num(r, 1e5)))
  end,
  function() return "local snap = sim:save(); sim:run(0.001); sim:restore(snap)" end,
  function() return "local other = nms.load('drop'); other:restore(sim:save())" end,
  function() return "local s = sim:series(); local _ = s.t_s and #s.t_s; for k in pairs(s) do end" end,
  function() return "sim:write_timeseries(OUT .. '/ts.csv')" end,
  function() return "local _ = {sim:status()}; local _ = sim:hash(); local _ = sim:contacts(); local _ = sim:com()" end,
  function(r) return ("local _ = sim:joint(%s)"):format(lit(JOINTS[r:int(#JOINTS)])) end,
  function() return "sim:on_step(function(s) return s:time() > 0.002 and 'stop' or nil end, 1)" end,
  function() return "local _ = sim:figure()" end,
}

-- the text of input i
local function generate(i)
  local r = rng_mod.new(seed * 1000003 + i)
  local kind = r:int(10)
  if kind <= 7 then
    local name = SCENES[r:int(#SCENES)]
    local scene = mutate_table(r, name)
    local calls = { "local sim = nms.load(S)" }
    for _ = 1, r:int(7) - 1 do calls[#calls + 1] = CALLS[r:int(#CALLS)](r) end
    -- run as is; written out as text (the scene serialized) only when kept
    return { scene = scene, code = table.concat(calls, "\n") .. "\n",
      header = "-- fuzz scene input " .. i .. " (seed " .. seed .. ", from " .. name .. ")\n" }
  elseif kind <= 9 then
    local name = SCENES[r:int(#SCENES)]
    return "-- fuzz text input " .. i .. " (seed " .. seed .. ", from scenes/" .. name .. ".lua)\n"
      .. "local chunk = load(" .. string.format("%q", mutate_text(r, SCENE_TEXT[name])) .. ", '=scene', 't', _ENV)\n"
      .. "if chunk then local S = chunk(); if type(S) == 'table' then local sim = nms.load(S); sim:run(0.002) end end\n"
  else
    local text = mutate_text(r, SCRIPTS[r:int(#SCRIPTS)])
    return "-- fuzz script input " .. i .. " (seed " .. seed .. ")\n"
      .. "local _ = load(" .. string.format("%q", text) .. ", '=script', 't', {})\n"
  end
end

-- runs one input: its own globals (reads fall through to the real ones),
-- an instruction budget so a mutated loop ends
local function text_of(input)
  if type(input) == "string" then return input end
  local ok, s = pcall(ser.encode, input.scene)
  return input.header .. "local S = " .. (ok and s or "nil -- " .. tostring(s)) .. "\n" .. input.code
end

local function execute(input, name)
  local env = setmetatable({ OUT = out }, { __index = _G })
  local sims
  if PROFILE then -- count how the loaded sims ended (diverged, ODE errors)
    sims = {}
    env.nms = setmetatable({ load = function(...)
      local sim = nms.load(...)
      sims[#sims + 1] = sim
      return sim
    end }, { __index = nms })
  end
  local text = input
  if type(input) == "table" then env.S, text = input.scene, input.code end
  local chunk, err = load(text, "=" .. name, "t", env)
  if not chunk then return false, err end
  local budget = 0
  debug.sethook(function()
    budget = budget + 1
    if budget > 200 then error("fuzz: instruction budget", 0) end
  end, "", 10000)
  local ok, e = pcall(chunk)
  debug.sethook()
  for _, sim in ipairs(sims or {}) do
    local st, why = sim:status()
    local k = st == "diverged" and (tostring(why):find("^ODE") and "ended_ode_error" or "ended_diverged")
      or ("ended_" .. st)
    PROFILE[k] = (PROFILE[k] or 0) + 1
  end
  return ok, e
end

-- ---- modes ----------------------------------------------------------------
if nms.params.save then
  local i = math.tointeger(nms.params.only) or start
  nms.write_file(nms.params.save, text_of(generate(i)))
  print(("fuzz: input %d of seed %d written to %s"):format(i, seed, nms.params.save))
  return
end

if nms.params.replay then
  local p = io.popen("ls " .. nms.params.replay .. "/*.lua 2>/dev/null")
  local files = {}
  for l in p:lines() do files[#files + 1] = l end
  p:close()
  table.sort(files)
  for _, f in ipairs(files) do
    local ok, e = execute(slurp(f), f)
    print(("fuzz: replayed %s: %s"):format(f, ok and "ran" or ("error: " .. tostring(e):sub(1, 120))))
    collectgarbage()
  end
  print(("fuzz: %d regression inputs replayed without a crash"):format(#files))
  return
end

local prog = progress_path and assert(io.open(progress_path, "w"))
-- -D crash_at=I: die by SIGSEGV at input I (tests the driver's keeping of crashes)
local crash_at = math.tointeger(nms.params.crash_at or -1)
local t0 = nms.core.wall_time()
local errors, generr, tgen = 0, 0, 0
PROFILE = nms.params.profile and {} or nil
for i = start, start + n - 1 do
  if prog then
    prog:seek("set")
    prog:write(("%d          \n"):format(i))
    prog:flush()
  end
  if i == crash_at then
    local fh = io.open("/proc/self/stat")
    local pid = fh:read("n")
    fh:close()
    os.execute("kill -SEGV " .. pid)
    while true do end
  end
  local c0 = os.clock()
  local okg, text = pcall(generate, i)
  tgen = tgen + os.clock() - c0
  if not okg then
    generr = generr + 1 -- the generator's own slip: no input, not a finding
  else
    local c1 = os.clock()
    local ok = execute(text, "fuzz" .. i)
    if not ok then errors = errors + 1 end
    if PROFILE then
      local k = type(text) == "table" and "scene" or text:match("^%-%- fuzz (%w+)")
      PROFILE[k] = (PROFILE[k] or 0) + os.clock() - c1
      PROFILE[k .. "_n"] = (PROFILE[k .. "_n"] or 0) + 1
    end
  end
  if i % 50 == 0 then collectgarbage() end
end
if PROFILE then for _, k in ipairs(nms.sorted_keys(PROFILE)) do print("profile", k, PROFILE[k]) end end
if prog then
  prog:seek("set")
  prog:write(("done %d\n"):format(start + n - 1))
  prog:close()
end
print(("fuzz: seed %d, inputs %d..%d (%d): %d ended with a Lua error, none killed the process, %.1f s"
  .. " (%.1f s CPU generating; %d generator slips)")
  :format(seed, start, start + n - 1, n, errors, nms.core.wall_time() - t0, tgen, generr))
