-- Bad input gets a clear error and a non-zero exit: small broken scripts
-- written to the output folder and run through the real nms binary.
local T = require("nms.test")

local bin = T.bin()
local dir = nms.out_dir
nms.mkdir(dir)

local function script(name, text)
  local path = dir .. "/" .. name
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
  return path
end

-- runs a script; returns exit code and output
local function run(path, extra)
  return T.sh(("%s run %s -o %s/%s.out %s"):format(bin, path, dir, path:match("([^/]+)%.lua$"),
                                                    extra or ""))
end

local function expect(name, rc, out, ...)
  T.check(name .. ": non-zero exit", rc ~= 0, "exit " .. tostring(rc) .. "\n" .. out)
  for _, want in ipairs({ ... }) do
    T.check(name .. ": says " .. want, out:find(want, 1, true) ~= nil, out)
  end
end

-- a syntax error names file:line
local p = script("syntax.lua", "local x = 1\nlocal y = = 2\n")
local rc, out = run(p)
expect("syntax error", rc, out, "syntax.lua:2:")

-- a runtime error names file:line and prints a traceback
p = script("runtime.lua", "local t = nil\nlocal function f() return t.x end\nprint(f())\n")
rc, out = run(p)
expect("runtime error", rc, out, "runtime.lua:2:", "stack traceback")

-- a scene with a negative mass names the scene file and the field
local scene = script("bad_scene.lua",
  "local s = dofile(nms.home .. '/scenes/human.lua')\ns.segments[2].mass = -1\nreturn s\n")
p = script("negative_mass.lua", ("nms.load(%q)\n"):format(scene))
rc, out = run(p)
expect("negative mass", rc, out, "bad_scene.lua: segments[2].mass: must be a number in [1e-06, 1e+06] kg (got -1)")

-- an unknown muscle is named
p = script("unknown_muscle.lua",
  "local sim = nms.load('human')\nnms.muscles.attach(sim, {muscles = {FOO = {}}})\n")
rc, out = run(p)
expect("unknown muscle", rc, out, "muscles: unknown field 'FOO' (fields: SOL, TA, GAS, VAS, HAM, GLU, HFL)", "unknown_muscle.lua:2:")

-- a negative spring stiffness names muscles.GAS.k
p = script("negative_k.lua",
  "local sim = nms.load('human')\n"
  .. "nms.muscles.attach(sim, {muscles = {GAS = {mode = 'spring', k = -5}}})\n")
rc, out = run(p)
expect("negative stiffness", rc, out, "muscles.GAS.k: must be a number in [0, 1e+09] N/m (got -5)", "negative_k.lua:2:")

-- -D without '=' is refused
p = script("ok.lua", "print('ran')\n")
rc, out = run(p, "-D duration")
T.check("-D without '=': non-zero exit", rc ~= 0, "exit " .. tostring(rc) .. "\n" .. out)
T.check("-D without '=': the script did not run", not out:find("ran", 1, true), out)
p = script("reads.lua", "print('ran ' .. nms.param('duration', 10))\n")
rc, out = run(p, "-D duration=3")
T.check("-D key=value: runs", rc == 0 and out:find("ran 3", 1, true) ~= nil, out)

-- a misspelt -D key is an error as soon as the run asks for the name it resembles
rc, out = run(p, "-D durration=1")
T.check("misspelt -D key: an error before the script goes on", rc ~= 0 and not out:find("ran", 1, true), "exit " .. tostring(rc) .. "\n" .. out)
T.check("misspelt -D key: did you mean", out:find("-D durration=1: not a parameter of this run; did you mean -D duration=?", 1, true) ~= nil, out)
-- a -D key no part of the run read is an error at the end naming the ones it read
rc, out = run(p, "-D colour=red")
T.check("unread -D key: exit 2", rc == 2, "exit " .. tostring(rc) .. "\n" .. out)
T.check("unread -D key: named, with the parameters the run read",
  out:find("-D colour=red: no part of the run read this parameter (the parameters it read: duration)", 1, true) ~= nil, out)

-- the output folder exists before the script's first line
p = script("writes_first.lua", "nms.write_json(nms.out_dir .. '/mine.json', {a = 1})\nprint('wrote')\n")
rc, out = run(p)
T.check("-o exists before the script runs", rc == 0 and out:find("wrote", 1, true) ~= nil, out)

-- gains: a partial table starts from its base; out of range warns, strict errors
p = script("gains_base.lua", [[
local sim = nms.load("human")
nms.muscles.attach(sim, { gains = { base = "seed_ref", G_SOL = 1.3 } })
local g = nms.actuation.describe(sim:actuation()).gains
local seed = nms.reflex.resolve((nms.muscles.gains("seed_ref")))
print(("G_SOL=%g G_VAS=%s seed_VAS=%s"):format(g.G_SOL, tostring(g.G_VAS), tostring(seed.G_VAS)))
local s2 = nms.load("human")
nms.muscles.attach(s2, {})
local d = nms.actuation.describe(s2:actuation()).gains
local def = nms.reflex.resolve((nms.muscles.gains(nms.muscles.DEFAULT_GAINS)))
print("default_same=" .. tostring(d.G_VAS == def.G_VAS and d.G_SOL == def.G_SOL))
nms.muscles.attach(nms.load("human"), { gains = { G_SOL = 5 } })
print("warned and ran")
nms.muscles.attach(nms.load("human"), { gains = { G_SOL = 5 }, strict = true })
]])
rc, out = run(p)
local g_sol, g_vas, s_vas = out:match("G_SOL=(%S+) G_VAS=(%S+) seed_VAS=(%S+)")
T.check("gains {base = 'seed_ref', G_SOL = 1.3}: G_SOL overridden", g_sol == "1.3", out)
T.check("... the rest from seed_ref", g_vas ~= nil and g_vas == s_vas, out)
T.check("attach(sim, {}) uses nms.muscles.DEFAULT_GAINS", out:find("default_same=true", 1, true) ~= nil, out)
T.check("a gain outside Table I's range warns with the range",
  out:find("G_SOL = 5 (0.97..2.17) outside Table I's range", 1, true) ~= nil and out:find("warned and ran", 1, true) ~= nil, out)
T.check("strict = true makes it an error naming the script line", rc ~= 0 and out:find("gains_base.lua:13:", 1, true) ~= nil, out)

-- an output written before a crash stays intact
p = script("crash_after_write.lua",
  "local sim = nms.load('human', { dt = 0.0005 })\nsim:record()\nsim:run(0.05)\nnms.write_outputs(sim)\n"
  .. "sim:run(0.05)\nerror('boom after writing')\n")
rc, out = run(p)
expect("crash after writing", rc, out, "boom after writing", "crash_after_write.lua:6:")
local okj, s = pcall(nms.read_json, dir .. "/crash_after_write.out/summary.json")
T.check("earlier summary.json is still valid JSON", okj and type(s) == "table", tostring(s))
if okj then
  T.near("earlier summary.json has the state at write time", s.sim_time_s, 0.05, 1e-9)
end
local f = io.open(dir .. "/crash_after_write.out/timeseries.csv")
local rows = 0
if f then
  f:read("l")
  for line in f:lines() do
    rows = rows + 1
  end
  f:close()
end
T.check("earlier timeseries.csv is whole", rows == 101, tostring(rows) .. " rows")
local _, ls = T.sh("ls -a " .. dir .. "/crash_after_write.out")
T.check("no temporary files left behind", not ls:find("tmp", 1, true), ls)
T.finish()
