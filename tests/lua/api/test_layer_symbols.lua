-- The layers of the C code (docs/CONVENTIONS.md "The layers") checked by the
-- symbols each built object needs, not by its #include lines: an object of a
-- layer may reference a symbol defined in our objects only if some object of
-- its own layer or of a layer it may see defines it (a declaration written by
-- hand, without the header, is caught here and not by test_layers.lua).
-- Lowest first:
--   sys      engine/sys/          clock, mkdir -p, writer, field reader
--   muscles  muscles/             the laws
--   render   render/              figure, draw list, filmstrip layout, GL, PNG
--   engine   engine/ (not lua_*)  the sim
--   bind     engine/lua_*         the sim's and the laws' Lua bindings
--   host     engine/host/         CLI, Lua host, pool, nms.render, the glue
-- render and the sim never see each other; only the host joins them.
-- The objects are those of the build that runs this test (the folder of
-- nms.exe, so build/asan for the sanitizer build); -D build=DIR reads another.
local T = require("nms.test")
local home = nms.home
local out = nms.out_dir
nms.mkdir(out)

local build = nms.param("build", (nms.exe:match("^(.*)/[^/]+$")))

local function layer_of(path)
  if path:find("^engine/sys/") then return "sys" end
  if path:find("^engine/host/") then return "host" end
  if path:find("^engine/lua_") then return "bind" end
  if path:find("^engine/") then return "engine" end
  if path:find("^muscles/") then return "muscles" end
  if path:find("^render/") then return "render" end
end

local may = {
  sys = { sys = true },
  muscles = { muscles = true },
  render = { render = true },
  engine = { sys = true, muscles = true, engine = true },
  bind = { sys = true, muscles = true, engine = true, bind = true },
  host = { sys = true, muscles = true, engine = true, render = true, bind = true, host = true },
}

-- objs: list of { path = "engine/sim.c", layer = ..., defined = {sym=true}, undefined = {sym=true} }
-- returns the list of upward references, "engine/sys/fields.c (sys) needs nms_x, defined only in
-- engine/host/y.c (host)"
local function upward(objs)
  local defined_in = {}
  for _, o in ipairs(objs) do
    for s in pairs(o.defined) do
      defined_in[s] = defined_in[s] or {}
      table.insert(defined_in[s], o)
    end
  end
  local bad = {}
  for _, o in ipairs(objs) do
    local syms = {}
    for s in pairs(o.undefined) do syms[#syms + 1] = s end
    table.sort(syms)
    for _, s in ipairs(syms) do
      local where = defined_in[s]
      if where then
        local seen, names = false, {}
        for _, d in ipairs(where) do
          if may[o.layer][d.layer] then seen = true end
          names[#names + 1] = ("%s (%s)"):format(d.path, d.layer)
        end
        if not seen then
          bad[#bad + 1] = ("%s (%s) needs %s, defined only in %s"):format(o.path, o.layer, s, table.concat(names, ", "))
        end
      end
    end
  end
  return bad
end

-- the checker itself: a made-up tree with one arrow up and one across, and one allowed
T.check("the checker sees sys -> host and engine -> render, and allows host -> sys", (function()
  local bad = upward({
    { path = "engine/sys/a.c", layer = "sys", defined = { a = true }, undefined = { h = true } },
    { path = "engine/b.c", layer = "engine", defined = {}, undefined = { r = true, a = true } },
    { path = "render/c.c", layer = "render", defined = { r = true }, undefined = {} },
    { path = "engine/host/d.c", layer = "host", defined = { h = true }, undefined = { a = true, r = true } },
  })
  return #bad == 2 and bad[1] == "engine/sys/a.c (sys) needs h, defined only in engine/host/d.c (host)"
    and bad[2] == "engine/b.c (engine) needs r, defined only in render/c.c (render)"
end)())

-- the sources of the tree, each with its object in the build
local sources = {}
local list = out .. "/sources.txt"
local st, why = nms.parallel.exec({ "find", home .. "/engine", home .. "/muscles", home .. "/render",
  "-name", "*.c" }, { stdout = list })
T.check("find listed the sources", st == 0, tostring(why))
for l in io.lines(list) do
  local rel = l:gsub("^" .. home:gsub("%p", "%%%0") .. "/", "")
  sources[#sources + 1] = rel
end
table.sort(sources)
T.check("the source tree is there", #sources > 40, #sources)

local objs, argv, missing = {}, { "nm", "-A", "-P" }, {}
for _, src in ipairs(sources) do
  local o = build .. "/" .. src:gsub("%.c$", ".o")
  if nms.core.file_type(o) == "file" then
    argv[#argv + 1] = o
    objs[o] = { path = src, layer = layer_of(src), defined = {}, undefined = {} }
  else
    missing[#missing + 1] = o
  end
end
T.check("every source has its object in " .. build, #missing == 0, table.concat(missing, ", "))

local syms = out .. "/nm.txt"
st, why = nms.parallel.exec(argv, { stdout = syms })
T.check("nm read the objects", st == 0, tostring(why))
local n_def, n_undef = 0, 0
for l in io.lines(syms) do
  -- "<object>: <symbol> <type> [value size]"
  local file, sym, ty = l:match("^(.-): (%S+) (%a)")
  local o = file and objs[file]
  if o then
    if ty == "U" then
      o.undefined[sym] = true
      n_undef = n_undef + 1
    elseif ty:find("%u") then
      o.defined[sym] = true
      n_def = n_def + 1
    end
  end
end
T.check(("symbols were read (%d defined, %d needed)"):format(n_def, n_undef), n_def > 200 and n_undef > 800)

local list_objs = {}
for _, o in pairs(objs) do list_objs[#list_objs + 1] = o end
table.sort(list_objs, function(a, b) return a.path < b.path end)
local bad = upward(list_objs)
T.check("no object needs a symbol defined only in a layer above it or across", #bad == 0,
  #bad .. " upward reference(s):\n  " .. table.concat(bad, "\n  "))

-- the simulation and the drawing meet only in the host: no engine or binding object needs render
local meet = {}
for _, o in ipairs(list_objs) do
  if o.layer == "render" then
    for s in pairs(o.undefined) do if s:find("^nms_") then meet[#meet + 1] = o.path .. " needs " .. s end end
  end
end
table.sort(meet)
T.check("render needs no nms_ symbol", #meet == 0, table.concat(meet, ", "))
T.finish()
