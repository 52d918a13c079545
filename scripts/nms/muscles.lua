-- Attaching the muscle layer to a sim: the scene's `actuation` table merged
-- with a script's options, checked in C (engine/lua_actuation.c).
local M = {}

-- A gain set: a table, a name in scenes/gains/ ("seed_ref"), or a path.
-- Returns the table and where it came from (for messages).
function M.gains(g)
  if g == nil then g = "seed_ref" end
  if type(g) == "table" then return g, "gains table" end
  local path = g
  if not g:find("/") and not g:find("%.lua$") then path = nms.home .. "/scenes/gains/" .. g .. ".lua" end
  local chunk, err = loadfile(path)
  if not chunk then
    local have = {}
    local p = io.popen("ls '" .. nms.home .. "/scenes/gains' 2>/dev/null")
    for f in p:lines() do have[#have + 1] = (f:gsub("%.lua$", "")) end
    p:close()
    error(("unknown gain set '%s' (%s; the sets in scenes/gains: %s)"):format(g, err, table.concat(have, ", ")), 2)
  end
  local t = chunk()
  if type(t) ~= "table" then error(path .. ": a gain-set file must return a table", 2) end
  return t, path
end

-- M.attach(sim, {gains = ..., muscles = {GAS = {mode = "spring", ...}}, ...}) -> actuation
function M.attach(sim, opts)
  opts = opts or {}
  local scene = nms.scene_of(sim) or {}
  local cfg = nms.merge(scene.actuation or {}, opts)
  if cfg.muscles == nil then cfg.muscles = {} end
  if cfg.muscles ~= false then cfg.gains, cfg.gains_source = M.gains(cfg.gains) end
  -- the scene's reflex wiring (hip_wiring, load_norm: a property of the
  -- model, scenes/human.lua) unless the gain set names its own
  local wiring = cfg.wiring
  cfg.wiring = nil
  if wiring ~= nil and type(wiring) ~= "table" then
    error("actuation.wiring must be a table {hip_wiring = ..., load_norm = ...}", 2)
  end
  if wiring and type(cfg.gains) == "table" then
    local g = {}
    for k, v in pairs(cfg.gains) do g[k] = v end
    for _, k in ipairs({ "hip_wiring", "load_norm" }) do
      if g[k] == nil then g[k] = wiring[k] end
    end
    cfg.gains = g
  end
  local ok, act = pcall(nms.actuation.new, sim, cfg, "muscle layer (scene actuation + options)")
  if not ok then error(act, 2) end -- blame the script line that called attach
  sim:set_actuation(act)
  return act
end

-- The paper's spring replacement of a muscle (NMS-1: GAS, NMS-2: SOL):
-- F = k (l_mtu - l0)+ while heel and ball are down, after the third step.
function M.spring(name, k, l0, opts)
  opts = opts or {}
  local defaults = { GAS = { 60e3, 0.440 }, SOL = { 200e3, 0.290 } }
  local d = defaults[name] or {}
  return {
    mode = "spring", k = k or d[1], l0 = l0 or d[2],
    engage = opts.engage or "paper", after_steps = opts.after_steps or 3,
  }
end

-- sim:muscle(name, side) and friends, as methods
local methods = nms.core.sim_methods
function methods.muscle(sim, name, side) return nms.actuation.muscle(sim, name, side) end
function methods.energy(sim) return nms.actuation.energy(sim) end
function methods.set_stim(sim, name, side, v) return nms.actuation.set_stim(sim, name, side, v) end

return M
