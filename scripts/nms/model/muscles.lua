-- Attaching the muscle layer to a sim: the scene's `actuation` table merged
-- with a script's options, checked in C (engine/lua_actuation.c).
local M = {}

-- The gain set used when none is named: by nms.muscles.attach(sim, {}), the
-- walker (nms.walker.DEFAULT_GAINS), the experiment scripts and the optimiser's
-- start. The one definition; docs/OPTIMISATION.md "Gains" says why it is this one.
M.DEFAULT_GAINS = "seed_ref"

-- Table I of Geyer & Herr 2010 as a base set name
M.TABLE_I = "table_I"

-- the model options a gain set may name; unnamed, the scene's wiring decides
-- (scenes/human.lua actuation.wiring), so they are not filled in from defaults
local MODEL_KEYS = { "hip_wiring", "load_norm" }
local function strip_model_keys(out, ...)
  for _, k in ipairs(MODEL_KEYS) do
    local named = false
    for i = 1, select("#", ...) do if (select(i, ...))[k] ~= nil then named = true end end
    if not named then out[k] = nil end
  end
  return out
end

local function gain_names()
  local names = {}
  for _, i in ipairs(nms.reflex.info()) do names[#names + 1] = i.name end
  return names
end

-- "path:LINE: <problem>" for an error about a gain of the file at path: the
-- line is the first that assigns the gain it names (KEY = or ["KEY"] =);
-- "path: <problem>" when none does
local function locate_gain_error(path, msg)
  msg = tostring(msg):gsub("^[^\n]-reflex%.resolve: ", ""):gsub("^gains: unknown gain", "unknown gain")
  local key = msg:match("^gains%.([%w_]+):") or msg:match("unknown field '([%w_]+)'") or msg:match("unknown gain '([%w_]+)'")
  if key then
    local f = io.open(path, "rb")
    if f then
      local n = 0
      for line in f:lines() do
        n = n + 1
        if line:find("^%s*" .. key .. "%s*=") or line:find("[,{]%s*" .. key .. "%s*=") or line:find('%["' .. key .. '"%]%s*=') then
          f:close()
          return ("%s:%d: %s"):format(path, n, msg)
        end
      end
      f:close()
    end
  end
  return path .. ": " .. msg
end

-- A gain set: a table, a name in scenes/gains/ ("seed_ref"), "table_I", or a
-- path. A table starts from its `base` set (a name or path; default
-- M.DEFAULT_GAINS) and overrides the gains it names:
--   {base = "seed_ref", G_SOL = 1.2}
-- A gain-set file's own table is complete over Table I (what it does not name
-- is Table I's). Returns the table and where it came from (for messages).
function M.gains(g)
  if g == nil then g = M.DEFAULT_GAINS end
  if g == M.TABLE_I then return strip_model_keys(nms.reflex.defaults()), "Table I (Geyer & Herr 2010)" end
  if type(g) == "table" then
    -- the Table I rows and the wiring options (a resolved set carries them)
    local known = { hip_wiring = true, load_norm = true, delay_prefill = true }
    for _, n in ipairs(gain_names()) do known[n] = true end
    local base_name = g.base or M.DEFAULT_GAINS
    for _, k in ipairs(nms.sorted_keys(g)) do
      if k ~= "base" and not known[k] then
        error(("gains: unknown gain '%s' (gains: %s; base = a set name)"):format(tostring(k),
          table.concat(gain_names(), ", ")), 0)
      end
    end
    local base = M.gains(base_name)
    local out = strip_model_keys(nms.reflex.resolve(base), base, g)
    for k, v in pairs(g) do if k ~= "base" then out[k] = v end end
    return out, ("gains table over %s"):format(type(base_name) == "table" and "a table" or tostring(base_name))
  end
  local path = g
  if not g:find("/") and not g:find("%.lua$") then path = nms.home .. "/scenes/gains/" .. g .. ".lua" end
  local chunk, err = loadfile(path)
  if not chunk then
    local have = {}
    local p = io.popen("ls '" .. nms.home .. "/scenes/gains' 2>/dev/null")
    for f in p:lines() do have[#have + 1] = (f:gsub("%.lua$", "")) end
    p:close()
    error(("unknown gain set '%s' (%s; the sets in scenes/gains: %s, or %s)"):format(g, err, table.concat(have, ", "),
      M.TABLE_I), 0)
  end
  local okc, t = pcall(chunk)
  if not okc then error(t, 0) end
  if type(t) ~= "table" then error(path .. ": a gain-set file must return a table", 2) end
  -- a file may start from a base set, as a table can: {base = "seed_ref", G_SOL = 1.2}
  if t.base ~= nil then
    local okb, out, src = pcall(M.gains, t)
    if not okb then error(locate_gain_error(path, out), 0) end
    local okr, rerr = pcall(nms.reflex.resolve, out)
    if not okr then error(locate_gain_error(path, rerr), 0) end
    return out, path .. " (" .. src:gsub("^gains table ", "") .. ")"
  end
  -- checked here, so a wrong type or an unknown key names this file and line
  local okr, rerr = pcall(nms.reflex.resolve, t)
  if not okr then error(locate_gain_error(path, rerr), 0) end
  return t, path
end



-- the gains of table g outside Table I's ranges, as "G_SOL = 5 (0.97..2.17)"
function M.out_of_range(g)
  local full = nms.reflex.resolve(g)
  local bad = {}
  for _, i in ipairs(nms.reflex.info()) do
    local v = full[i.name]
    if type(v) == "number" and ((i.lo and v < i.lo) or (i.hi and v > i.hi)) then
      bad[#bad + 1] = ("%s = %g (%s..%s)"):format(i.name, v, tostring(i.lo or "-inf"), tostring(i.hi or "inf"))
    end
  end
  return bad
end

-- M.attach(sim, {gains = ..., muscles = {GAS = {mode = "spring", ...}}, ...}) -> actuation
function M.attach(sim, opts)
  opts = opts or {}
  local scene = nms.scene_of(sim) or {}
  local cfg = nms.merge(scene.actuation or {}, opts)
  if cfg.muscles == nil then cfg.muscles = {} end
  local strict = cfg.strict
  cfg.strict = nil
  -- engagement predicates get the sim as a third argument, fn(side, muscle,
  -- sim), and each muscle its own (the engine keeps one Lua predicate: a
  -- dispatcher by muscle name)
  if type(cfg.muscles) == "table" then
    local mus, preds = {}, {}
    local function dispatch(side, muscle) return preds[muscle](side, muscle, sim) end
    for k, v in pairs(cfg.muscles) do
      if type(v) == "table" and type(v.engage) == "function" then
        local c = {}
        for kk, vv in pairs(v) do c[kk] = vv end
        preds[k], c.engage = v.engage, dispatch
        v = c
      end
      mus[k] = v
    end
    cfg.muscles = mus
  end
  if cfg.muscles ~= false then
    local ok, g, src = pcall(M.gains, cfg.gains)
    if not ok then error(g, 2) end
    cfg.gains, cfg.gains_source = g, src
    -- a wrong value in a table of the script: its line, and where the set came from
    local okr, bad = pcall(M.out_of_range, g)
    if not okr then
      error(("gains (%s): %s"):format(src, (tostring(bad):gsub("^[^\n]-reflex%.resolve: ", ""))), 2)
    end
    if #bad > 0 then
      local msg = ("gains (%s): %s outside Table I's range%s"):format(src, table.concat(bad, "; "),
        strict and "" or " (strict = true makes this an error)")
      if strict then error(msg, 2) end
      io.stderr:write("nms: warning: " .. msg .. "\n")
    end
  end
  -- the scene's reflex wiring (hip_wiring, load_norm: a property of the
  -- model, scenes/human.lua) unless the gain set names its own
  local wiring = cfg.wiring
  cfg.wiring = nil
  if wiring ~= nil and type(wiring) ~= "table" then
    error("actuation.wiring must be a table {hip_wiring = ..., load_norm = ...}", 2)
  end
  if wiring and type(cfg.gains) == "table" then
    local g2 = {}
    for k, v in pairs(cfg.gains) do g2[k] = v end
    for _, k in ipairs({ "hip_wiring", "load_norm" }) do
      if g2[k] == nil then g2[k] = wiring[k] end
    end
    cfg.gains = g2
  end
  local ok, act = pcall(nms.actuation.new, sim, cfg, "muscle layer (scene actuation + options)")
  if not ok then error(act, 2) end -- blame the script line that called attach
  sim:set_actuation(act)
  return act
end

-- The paper's spring replacement of a muscle (NMS-1: GAS, NMS-2: SOL):
-- F = k (l_mtu - l0)+ while heel and ball are down, after the third step;
-- k and l0 default to the paper's springs (nms.paper.data.SPRINGS).
function M.spring(name, k, l0, opts)
  opts = opts or {}
  local paper = require("nms.paper.data")
  local d = paper.SPRINGS[name] or {}
  return {
    mode = "spring", k = k or d.k_N_per_m, l0 = l0 or d.l0_m,
    engage = opts.engage or "paper", after_steps = opts.after_steps or paper.AFTER_STEPS,
  }
end

-- sim:muscle(name, side) and friends, as methods
local methods = nms.core.sim_methods
function methods.muscle(sim, name, side) return nms.actuation.muscle(sim, name, side) end
function methods.energy(sim) return nms.actuation.energy(sim) end
function methods.set_stim(sim, name, side, v) return nms.actuation.set_stim(sim, name, side, v) end

return M
