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
T.finish()
