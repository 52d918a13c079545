-- The layers of the C code (docs/CONVENTIONS.md "The layers") have no arrow back up: every
-- #include "x.h" of a source file names a header of its own layer or of one
-- below it. Lowest first:
--   muscles  muscles/              the laws (plain C: no Lua, nothing of the engine)
--   render   render/               figure, draw list, filmstrip layout, GL, PNG
--                                  encoding (plain C: no Lua, nothing of the engine)
--   sys      engine/sys            system helpers (clock, mkdir -p, writer, field reader)
--   engine   engine/ (not lua_*)   the sim
--   bind     engine/lua_*          the sim's and the laws' Lua bindings
--   host     engine/host/          CLI, Lua host, pool, nms.render, the sim->figure glue
-- muscles and engine may not see render, render may see nothing outside
-- itself, and no folder below engine/ includes anything of engine/.
local T = require("nms.test")
local home = nms.home

local function layer_of(path)
  if path:find("^engine/sys/") then return "sys" end
  if path:find("^engine/host/") then return "host" end
  if path:find("^engine/lua_") then return "bind" end
  if path:find("^engine/") then return "engine" end
  if path:find("^muscles/") then return "muscles" end
  if path:find("^render/") then return "render" end
end

local may = {
  muscles = { muscles = true },
  render = { render = true },
  sys = { sys = true },
  engine = { sys = true, muscles = true, engine = true },
  bind = { sys = true, muscles = true, engine = true, bind = true },
  host = { sys = true, muscles = true, engine = true, render = true, bind = true, host = true },
}

local files, where = {}, {}
local p = assert(io.popen("cd '" .. home .. "' && find engine muscles render -name '*.[ch]' | sort"))
for f in p:lines() do
  files[#files + 1] = f
  local base = f:match("[^/]+$")
  T.check("one header named " .. base, not (base:find("%.h$") and where[base]), where[base])
  where[base] = f
end
p:close()
T.check("the source tree is there", #files > 40, #files)

local arrows, bad = 0, {}
for _, f in ipairs(files) do
  local from = layer_of(f)
  local fh = assert(io.open(home .. "/" .. f))
  for line in fh:lines() do
    local h = line:match('^%s*#%s*include%s+"([^"]+)"')
    local target = h and where[h]
    if h and not target then bad[#bad + 1] = f .. " includes " .. h .. ", which is no header of the tree" end
    if target then
      arrows = arrows + 1
      local to = layer_of(target)
      if not may[from][to] then bad[#bad + 1] = ("%s (%s) includes %s (%s)"):format(f, from, target, to) end
    end
  end
  fh:close()
end
T.check("includes were read", arrows > 100, arrows)
T.check("no include points up a layer or across (render <-> muscles/engine)", #bad == 0, table.concat(bad, "; "))

-- the laws and the drawing are plain C: their Lua bindings live in engine/
local lua_in = {}
for _, f in ipairs(files) do
  if f:find("^muscles/") or f:find("^render/") then
    local fh = assert(io.open(home .. "/" .. f))
    for line in fh:lines() do
      local sys_h = line:match('^%s*#%s*include%s+<([%w_]+)%.h>')
      if sys_h == "lua" or sys_h == "lauxlib" or sys_h == "lualib" then
        lua_in[#lua_in + 1] = f
        break
      end
    end
    fh:close()
  end
end
T.check("muscles/ and render/ include no Lua header", #lua_in == 0, table.concat(lua_in, ", "))

-- the checker sees a wrong arrow: render including the sim would be one
T.check("the rule refuses render -> engine", not may.render.engine and not may.engine.render
  and not may.engine.host and not may.bind.host and not may.muscles.sys and not may.render.sys)
T.finish()
