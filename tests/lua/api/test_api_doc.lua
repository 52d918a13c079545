-- docs/API.md covers every registered function and module field: walks the
-- global nms (modules two levels deep, the sim's methods as sim:name) and
-- requires an entry "### `<name>" for each; help() at the prompt reads the
-- same file (engine/host/repl.c, scripts/nms/help.lua).
local T = require("nms.test")
local f = assert(io.open(nms.home .. "/docs/API.md"))
local doc = f:read("a")
f:close()
local H = require("nms.help")

local function has(key)
  local i = 1
  while true do
    local a, b = doc:find("### `" .. key, i, true)
    if not a then return false end
    local c = doc:sub(b + 1, b + 1)
    if c == "(" or c == "{" or c == "`" or c == " " then return true end
    i = b + 1
  end
end

local names = H.names()
T.check("the walk finds the API (> 150 functions)", #names > 150, tostring(#names))
local missing = {}
for _, n in ipairs(names) do if not has(n.key) then missing[#missing + 1] = n.key end end
T.check("every registered function has an entry in docs/API.md", #missing == 0, "missing: " .. table.concat(missing, ", "))

local fields = H.fields()
local mf = {}
for _, k in ipairs(fields) do if not has(k) then mf[#mf + 1] = k end end
T.check("every module field has an entry", #mf == 0, "missing: " .. table.concat(mf, ", "))

-- help(fn) finds the entry of a function value and of a name
local text = H.text(nms.load)
T.check("help(nms.load) prints its entry", text and text:find("nms.load(scene, overrides)", 1, true), tostring(text))
local sim = nms.load("human")
text = H.text(sim.push)
T.check("help(sim.push) finds the method's entry", text and text:find("half_sine", 1, true), tostring(text))
text = H.text("set_belt")
T.check("help('set_belt') searches names", text and text:find("sim:set_belt_speed", 1, true), tostring(text))
T.check("help() lists the sections", H.text():find("Perturbations", 1, true))
-- every section help() lists is found by its name (help("Perturbations") found nothing)
local secs, bad = {}, {}
for sname in doc:gmatch("\n## ([^\n]+)") do secs[#secs + 1] = sname end
for _, sname in ipairs(secs) do
  local t = H.text(sname)
  if not (t and t:find("## " .. sname, 1, true)) then bad[#bad + 1] = sname end
end
T.check(("help(section) finds each of the %d sections"):format(#secs), #secs >= 10 and #bad == 0, table.concat(bad, ", "))
local pt = H.text("Perturbations")
T.check("help('Perturbations') lists its entries (sim:push ...)", pt:find("sim:push", 1, true) and pt:find("sim:set_ground", 1, true), pt)
T.check("help('perturbations'): any case", H.text("perturbations"):find("## Perturbations", 1, true) ~= nil)
-- one name per module: the *_lua aliases are gone, and using one names the module
local PATH = { render = "output.render", plot = "output.plot", gait = "analysis.gait", optimize = "optimisation.optimize",
  muscles = "model.muscles", walker = "model.walker" }
for _, m in ipairs({ "render", "plot", "gait", "optimize", "muscles", "walker" }) do
  local okx, err = pcall(function() return nms[m .. "_lua"] end)
  T.check(("nms.%s_lua is gone, the error names nms.%s"):format(m, m), not okx
    and tostring(err):find(("nms.%s_lua is now nms.%s"):format(m, m), 1, true) ~= nil, tostring(err))
  T.check("nms." .. m .. " is the module require returns", nms[m] == require("nms." .. PATH[m]))
end
T.check("nms.render holds the C functions and the Lua ones", type(nms.render.figure_png) == "function"
  and type(nms.render.record) == "function" and type(nms.render.recorded) == "table")
T.check("a missing field of nms is still nil", nms.no_such_field == nil)
-- the C error for a sim without muscles names the module's one name
local bare = nms.load("human")
local okm, merr = pcall(nms.actuation.muscle, bare, "SOL", "l")
T.check("no muscles: the error says nms.muscles.attach", not okm
  and tostring(merr):find("nms.muscles.attach", 1, true) ~= nil and not tostring(merr):find("_lua", 1, true), tostring(merr))
T.finish()
