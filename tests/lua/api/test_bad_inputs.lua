-- One row per case: an input that could crash, hang
-- or give a silently wrong result, and the clear error (file, line, field,
-- valid range) or the correct result it gets. Each input is a small
-- script run through the real nms binary (a child process), so a crash, an
-- abort or a hang would show as such.
local T = require("nms.test")

local bin = T.bin()
local dir = nms.out_dir
nms.mkdir(dir)

local function script(name, text)
  local path = dir .. "/" .. name .. ".lua"
  nms.write_file(path, text)
  return path
end

-- runs a script (cmd_prefix: e.g. "ulimit -f 100;"); returns exit code, output, its -o folder
local function run(name, text, extra, prefix)
  local p = script(name, text)
  local o = dir .. "/" .. name .. ".out"
  T.sh("rm -rf " .. o)
  local rc, out = T.sh(("%s %s run %s -o %s %s"):format(prefix or "", bin, p, o, extra or ""))
  return rc, out, o
end

-- a row whose answer is a clear error: non-zero exit, no crash, every
-- expected piece of text in the message
local function refused(row, name, text, wants, extra)
  local rc, out = run(name, text, extra)
  T.check(row .. ": refused (exit 1, no crash)", rc == 1, "exit " .. tostring(rc) .. "\n" .. out)
  for _, w in ipairs(wants) do
    T.check(row .. ": says " .. w, out:find(w, 1, true) ~= nil, out)
  end
end

local function read_json(path)
  local ok, v = pcall(nms.read_json, path)
  return ok and v or nil
end

local function ls(d)
  local _, o = T.sh("ls -a " .. d .. " 2>/dev/null")
  return o
end

-- 1. sim:set_torque("hip_l", 1e300) on the drop scene
refused("set_torque 1e300", "torque_1e300", 'local sim = nms.load("drop")\nsim:set_torque("hip_l", 1e300)\n',
  { "torque_1e300.lua:2:", "set_torque", "torque must be in [-1e7, 1e7] N m", "1e+300" })

-- 1b. a torque the engine accepts but the body cannot take: the run ends as
-- diverged, saying what diverged; the summary is not "walked"
local rc, out, o = run("torque_diverges", [[
local sim = nms.load("drop")
sim:set_torque("hip_l", 1e6)
sim:run(0.1)
nms.write_outputs(sim, { metrics = { hip_power_W = sim:joint("hip_l").power } })
]])
local s = read_json(o .. "/summary.json")
T.check("torque 1e6 on drop: exit 0, a summary", rc == 0 and s ~= nil, out)
T.check("torque 1e6 on drop: status diverged, not walked", s and s.status == "diverged" and s.walked == false,
  s and tostring(s.status))
T.check("torque 1e6 on drop: says what diverged", s and tostring(s.fall_reason):find("^segment %w+_l speed ")
  and tostring(s.fall_reason):find("beyond 100 m/s", 1, true), s and tostring(s.fall_reason))
T.check("torque 1e6 on drop: metrics finite", s and type(s.metrics.hip_power_W) == "number")

-- 2. the same on human and robot: "diverged" with the diverged quantity,
-- not a joint "leaving its range"
for _, sc in ipairs({ "human", "robot" }) do
  rc, out = run("torque_" .. sc, ([[
local sim = nms.load("%s")
sim:set_torque("hip_l", 1e6)
print(sim:run(0.1), sim:status())
]]):format(sc))
  T.check("torque 1e6 on " .. sc .. ": diverged", rc == 0 and out:find("false\tdiverged\tsegment ", 1, true) ~= nil
    and out:find(" beyond ", 1, true) ~= nil, out)
end

-- 3. SOL scale = {F_max = 0} or {l_opt = 0}
for _, f in ipairs({ "F_max", "l_opt" }) do
  refused("scale " .. f .. " = 0", "scale_" .. f, ([[
local sim = nms.load("human")
nms.muscles.attach(sim, { muscles = { SOL = { scale = { %s = 0 } } } })
]]):format(f), { "scale_" .. f .. ".lua:2:", "muscles.SOL.scale." .. f .. ": must be a number in [0.001, 1000] (got 0)" })
end

-- 4. nms.load("human", {gravity = 0}): refused, not an ODE abort
refused("gravity 0", "gravity_0", 'local sim = nms.load("human", { gravity = 0 })\n',
  { "gravity_0.lua:1:", "scenes/human.lua: gravity:", "weight-scaled ground", "ground.k_y", "[1, 1e9] N/m" })
-- ... and with a ground that does not scale with weight it is a valid scene
rc, out = run("gravity_0_ok", [[
local sim = nms.load("human", { gravity = 0, ground = { k_y = 78480, k_x = 7848 }, initial = { pos = { 0, 1 } } })
print(sim:run(0.01), sim:status())
]])
T.check("gravity 0 with an explicit ground: runs", rc == 0 and out:find("true\trunning", 1, true) ~= nil, out)

-- 5. a segment CoM 1e8 m away: refused (the scene's size), not an ODE abort
refused("CoM 1e8 m", "com_far", [[
local s = nms.scene("human")
s.segments[2].com = { 1e8, 0 }
local sim = nms.load(s)
]], { "com_far.lua:3:", "segments[2].com: x must be in [-100, 100] m (got 1e+08)" })
refused("initial.pos 1e8 m", "pos_far", 'local sim = nms.load("drop", { initial = { pos = { 0, 1e8 } } })\n',
  { "pos_far.lua:1:", "initial.pos: y must be in [-1000, 1000] m" })

-- 6. sim:record{channels = {[{}] = fn}}
refused("channel keyed by a table", "chan_table",
  'local sim = nms.load("drop")\nsim:record{ channels = { [{}] = function() return 1 end } }\n',
  { "chan_table.lua:2:", "sim:record: channels: each key is a column name, a string (got a table)" })

-- 7. a channel named with a comma or a newline
refused("channel name with a comma", "chan_comma",
  'local sim = nms.load("drop")\nsim:record{ channels = { ["a,b"] = function() return 1 end } }\n',
  { "chan_comma.lua:2:", "column name 'a,b' must be non-empty without a comma, quote or line break" })
refused("channel name with a newline", "chan_newline",
  'local sim = nms.load("drop")\nsim:record{ channels = { ["a\\nb"] = function() return 1 end } }\n',
  { "chan_newline.lua:2:", "without a comma, quote or line break" })

-- 8. a channel returning a string; every = 2^32 + 1
refused("channel returning a string", "chan_string",
  'local sim = nms.load("drop")\nsim:record{ channels = { x = function() return "3" end } }\n',
  { "chan_string.lua:2:", "channel 'x' returned a string (it must return a number)" })
refused("every = 2^32 + 1", "every_big", 'local sim = nms.load("drop")\nsim:record{ every = 2^32 + 1 }\n',
  { "every_big.lua:2:", "every must be an integer in [1, 2147483647]" })
refused("on_step every = 2^32 + 1", "onstep_big",
  'local sim = nms.load("drop")\nsim:on_step(function() end, 2^32 + 1)\n',
  { "onstep_big.lua:2:", "every must be an integer in [1, 2147483647] steps" })

-- 9. sim:run(1e300)
refused("sim:run(1e300)", "run_huge", 'local sim = nms.load("drop")\nprint(sim:run(1e300))\n',
  { "run_huge.lua:2:", "duration must be in [0, 1e9] s (got 1e+300)" })

-- 10. -D step=-3, generations = -1, a 200-character -D key
refused("-D step=-3", "param_step", 'local step = nms.param("step", 6)\nprint("analysed step", step)\n',
  { "param_step.lua:1:", "-D step=-3: must be an integer in [1, 10000]" }, "-D step=-3")
refused("-D generations=-1", "param_gen", 'local g = nms.param("generations", 40)\n',
  { "param_gen.lua:1:", "-D generations=-1: must be an integer in [1, 1000000]" }, "-D generations=-1")
rc, out = run("param_long", 'print("ran")\n', "-D " .. ("k"):rep(200) .. "=1")
T.check("200-character -D key: refused (exit 2) before running", rc == 2 and not out:find("ran", 1, true)
  and out:find("a parameter name has at most 127 characters (got 200)", 1, true) ~= nil, out)

-- 11. resume = 1 with a corrupt checkpoint: refused, the file left alone
local ck = dir .. "/corrupt.ckpt"
nms.write_file(ck, "-- nms checkpoint\n{gen = 3, history = {\n")
refused("resume from a corrupt checkpoint", "resume_corrupt", ([[
local opt = nms.optimize
opt { cost = function(x) return x.a ^ 2 end, params = { { name = "a", lo = -1, hi = 1 } },
  method = "ga", population = 4, generations = 2, seed = 1, workers = 1, log = false,
  checkpoint = %q, resume = true }
]]):format(ck), { "cannot resume: checkpoint " .. ck .. " is unreadable" })
local f = io.open(ck, "rb")
local kept = f and f:read("a")
if f then f:close() end
T.check("resume from a corrupt checkpoint: the checkpoint is not overwritten", kept == "-- nms checkpoint\n{gen = 3, history = {\n")

-- 12. restore of a robot snapshot into a human sim
refused("restore across scenes", "restore_scene", [[
local robot, human = nms.load("robot"), nms.load("human")
human:restore(robot:save())
]], { "restore_scene.lua:2:", "the snapshot is of scene 'robot' (8 segments), this sim of 'human' (9 segments)" })
rc, out = run("restore_same", [[
local a, b = nms.load("drop"), nms.load("drop")
a:run(0.01)
b:restore(a:save())
print(a:hash() == b:hash())
]])
T.check("restore within the same scene still works", rc == 0 and out:find("true", 1, true) ~= nil, out)

-- 13. a full disk (here a file-size limit, ulimit -f in 512-byte blocks):
-- an error naming the file; nothing truncated under a real name, no temporary left
rc, out, o = run("disk_full", [[
nms.walker.run({ duration = 2.5 })
]], nil, "ulimit -f 200;")
T.check("file-size limit: exit 1", rc == 1, "exit " .. tostring(rc) .. "\n" .. out)
T.check("file-size limit: names the file and the reason", out:find(o .. "/timeseries.csv: write failed: File too large", 1, true) ~= nil, out)
local listing = ls(o)
T.check("file-size limit: no timeseries.csv, cycle.csv or temporary", not listing:find("timeseries.csv", 1, true)
  and not listing:find("cycle.csv", 1, true) and not listing:find("tmp", 1, true), listing)
s = read_json(o .. "/summary.json")
T.check("file-size limit: summary.json says interrupted and why", s and s.status == "interrupted"
  and tostring(s.interrupted):find("File too large", 1, true), s and tostring(s.interrupted))
-- the Lua writers (cycle.csv, history.csv, E.write_text) go through the same writer
rc, out, o = run("disk_full_lua", ([[
nms.mkdir(nms.out_dir)
nms.write_file(nms.out_dir .. "/big.csv", ("x"):rep(400000))
]]), nil, "ulimit -f 200;")
T.check("file-size limit, Lua writer: an error naming the file", rc == 1
  and out:find("big.csv: write failed: File too large", 1, true) ~= nil, out)
T.check("file-size limit, Lua writer: nothing left", not ls(o):find("big", 1, true), ls(o))

-- 14. an error in on_step, SIGINT, SIGTERM: the recording closed whole,
-- summary.json says interrupted and why
local STOP = [[
local fh = io.open("/proc/self/stat"); local pid = fh:read("n"); fh:close()
nms.mkdir(nms.out_dir)
local sim = nms.walker.build({})
nms.walker.record(sim, nms.out_dir .. "/timeseries.csv")
local sent = false
sim:on_step(function(s)
  if s:time() >= 0.2 and not sent then
    sent = true
    %s
  end
end, 100)
sim:run(60)
]]
local stops = {
  { "error in on_step", "stop_error", 'error("boom in on_step")', 1, "stop_error.lua:9: boom in on_step" },
  { "SIGINT", "stop_int", 'os.execute("(sleep 0.3; kill -INT " .. pid .. ") &")', 130, "interrupted by SIGINT" },
  { "SIGTERM", "stop_term", 'os.execute("(sleep 0.3; kill -TERM " .. pid .. ") &")', 143, "interrupted by SIGTERM" },
}
for _, st in ipairs(stops) do
  rc, out, o = run(st[2], STOP:format(st[3]))
  T.check(st[1] .. ": exit " .. st[4], rc == st[4], "exit " .. tostring(rc) .. "\n" .. out)
  s = read_json(o .. "/summary.json")
  T.check(st[1] .. ": summary.json status interrupted, why", s and s.status == "interrupted" and s.walked == false
    and tostring(s.interrupted):find(st[5], 1, true), s and tostring(s.interrupted))
  -- the CSV is whole: a header and complete rows up to the stop, as many as the summary says
  local fcsv = io.open(o .. "/timeseries.csv")
  local rows, cols, whole = 0, nil, true
  if fcsv then
    local header = fcsv:read("l")
    cols = select(2, header:gsub(",", ",")) + 1
    for line in fcsv:lines() do
      rows = rows + 1
      if select(2, line:gsub(",", ",")) + 1 ~= cols then whole = false end
    end
    fcsv:close()
  end
  T.check(st[1] .. ": timeseries.csv whole (every row complete)", fcsv ~= nil and whole and rows > 100
    and s and rows == s.timeseries_rows, ("%d rows, summary %s"):format(rows, s and tostring(s.timeseries_rows)))
  T.check(st[1] .. ": stopped near the stop", s and s.sim_time_s >= 0.2 and s.sim_time_s < 60, s and tostring(s.sim_time_s))
  T.check(st[1] .. ": no temporary left", not ls(o):find("tmp", 1, true), ls(o))
end

-- 14b. Ctrl-C reaches forked workers too (paper.lua runs its configurations
-- in nms.parallel workers): each closes its own recording whole. setsid: the
-- child is its own process group, which the script signals like a terminal.
local SCALE = tonumber(os.getenv("NMS_TIMEOUT_SCALE") or "") or (os.getenv("ASAN_OPTIONS") and 10 or 1)
-- The signal comes once both workers have started writing (their folders have
-- a file), then 0.5 s (x SCALE) later: on a loaded machine a fixed delay could fire
-- before a worker began, and there would be nothing of it to close.
rc, out, o = run("stop_workers", ([[
local fh = io.open("/proc/self/stat"); local pid = fh:read("n"); fh:close()
local d = nms.out_dir
os.execute(("(for i in $(seq 1200); do [ -n \"$(ls %%s/w1 2>/dev/null)\" ] && [ -n \"$(ls %%s/w2 2>/dev/null)\" ] && break; "
  .. "sleep 0.05; done; sleep %g; kill -INT -%%d) &"):format(d, d, pid))
nms.parallel.map(function(i) return nms.walker.run({ duration = 60, out = nms.out_dir .. "/w" .. i }) end,
  { 1, 2 }, { workers = 2 })
]]):format(0.5 * SCALE), nil, "setsid")
T.check("SIGINT to workers: exit 130", rc == 130, "exit " .. tostring(rc) .. "\n" .. out)
for i = 1, 2 do
  local w = o .. "/w" .. i
  s = read_json(w .. "/summary.json")
  T.check("SIGINT to workers: worker " .. i .. " summary interrupted by SIGINT", s and s.status == "interrupted"
    and s.interrupted == "interrupted by SIGINT" and (s.timeseries_rows or 0) > 100, ls(w))
  T.check("SIGINT to workers: worker " .. i .. " left no temporary", not ls(w):find("tmp", 1, true), ls(w))
end

-- 15. an endless loop in on_step: -D max_wall_s stops it with a clear message
rc, out, o = run("endless", STOP:format("while true do end"), "-D max_wall_s=2")
T.check("endless on_step: stopped by the wall-clock budget", rc == 1
  and out:find("endless.lua:9: stopped: the wall-clock budget of 2 s (-D max_wall_s) is used up", 1, true) ~= nil, out)
s = read_json(o .. "/summary.json")
T.check("endless on_step: summary.json says interrupted by the budget", s and s.status == "interrupted"
  and tostring(s.interrupted):find("wall-clock budget", 1, true), s and tostring(s.interrupted))
refused("-D max_wall_s=abc", "budget_bad", 'print("ran")\n', { "-D max_wall_s=abc: must be a number of seconds" },
  "-D max_wall_s=abc")

-- 16. error({}), a 300-deep table constructor, nms.load(42)
refused("error({})", "error_table", 'local x = 1\nerror({})\n', { "error_table.lua:2: (error object is a table value)" })
refused("300-deep constructor", "deep", "return " .. ("{"):rep(300) .. ("}"):rep(300) .. "\n",
  { "deep.lua: cannot be compiled: C stack overflow" })
refused("nms.load(42)", "load_42", 'local sim = nms.load(42)\n',
  { "load_42.lua:1:", "nms.load: a scene is a name (\"human\"), a path or a table (got a number)" })

-- NaN in a metric is never a result with exit 0
rc, out, o = run("nan_metric", 'local sim = nms.load("drop")\nsim:run(0.01)\nnms.write_outputs(sim, { metrics = { x = 0/0 } })\n')
s = read_json(o .. "/summary.json")
T.check("NaN metric: exit 1, named", rc == 1 and out:find("metrics x are not finite", 1, true) ~= nil, out)
T.check("NaN metric: summary says diverged, the metric null", s and s.status == "diverged" and (s.metrics.x == nil or s.metrics.x == nms.json.null)
  and s.nonfinite_metrics and s.nonfinite_metrics[1] == "x", s and tostring(s.status))

-- Interruption and bounds cases, one row each.
-- time overflow in sim:push; set_ground beyond a scene's bounds
refused("push start 2e15", "push_start_2e15", 'local sim = nms.load("drop")\nsim:push{ segment = "hat", force = { 10, 0 }, start = 2e15 }\n',
  { "push_start_2e15.lua:2:", "sim:push.start: must be a number in [0, 1e+07] (got 2e+15)" })
refused("push start 1e300", "push_start_1e300", 'local sim = nms.load("drop")\nsim:push{ segment = "hat", force = { 10, 0 }, start = 1e300 }\n',
  { "push_start_1e300.lua:2:", "sim:push.start: must be a number in [0, 1e+07] (got 1e+300)" })
refused("push duration 1e300", "push_dur_1e300", 'local sim = nms.load("drop")\nsim:push{ segment = "hat", force = { 10, 0 }, duration = 1e300 }\n',
  { "push_dur_1e300.lua:2:", "sim:push.duration: must be a number in [0, 1e+07] (got 1e+300)" })
-- a long push still lasts as long as asked: 1e6 s at the sim's dt
rc, out = run("push_long", [[
local sim = nms.load("drop")
local id = sim:push{ segment = "hat", force = { 10, 0 }, start = 0.5, duration = 1e6 }
local p = sim:pushes()[1]
print(("start %.6f duration %.3f acting %s"):format(p.start, p.duration, tostring(p.acting)))
]])
T.check("push duration 1e6 s: kept whole, starts at 0.5 s, not acting yet", rc == 0
  and out:find("start 0.500000 duration 1000000.000 acting false", 1, true) ~= nil, out)
refused("set_ground y = 1e300", "ground_y_1e300", 'local sim = nms.load("drop")\nsim:set_ground{ { -1, 0 }, { 1, 1e300 } }\n',
  { "ground_y_1e300.lua:2:", "sim:set_ground: profile[2][2] (y): must be a finite number in [-1000, 1000] m", "1e+300" })
refused("set_ground x = +-1e300", "ground_x_1e300", 'local sim = nms.load("drop")\nsim:set_ground{ { -1e300, 0 }, { 1e300, 0 } }\n',
  { "ground_x_1e300.lua:2:", "sim:set_ground: profile[1][1] (x): must be a finite number in [-1000, 1000] m" })

-- errors that name their source: a gains file's wrong type and unknown
-- key (file and line), a gains file with base, the NaN gain (script line)
nms.write_file(dir .. "/gains_type.lua", 'return {\n  G_SOL = 1.2,\n  G_VAS = "x",\n}\n')
nms.write_file(dir .. "/gains_unknown.lua", 'return {\n  G_SOL = 1.2,\n  G_SLO = 1,\n}\n')
nms.write_file(dir .. "/gains_base.lua", 'return {\n  base = "seed_ref",\n  G_SOL = 1.3,\n}\n')
refused("gains file, wrong type", "gains_file_type", ('local sim = nms.load("human")\nnms.muscles.attach(sim, { gains = %q })\n'):format(dir .. "/gains_type.lua"),
  { "gains_file_type.lua:2:", dir .. "/gains_type.lua:3: gains.G_VAS: must be a number (got string)" })
refused("gains file, unknown key", "gains_file_unknown", ('local sim = nms.load("human")\nnms.muscles.attach(sim, { gains = %q })\n'):format(dir .. "/gains_unknown.lua"),
  { "gains_file_unknown.lua:2:", dir .. "/gains_unknown.lua:3: gains: unknown field 'G_SLO'; did you mean 'G_SOL'?" })
rc, out = run("gains_file_base", ([[
local sim = nms.load("human")
nms.muscles.attach(sim, { gains = %q })
local g = nms.actuation.describe(sim:actuation()).gains
local seed = nms.muscles.gains("seed_ref")
print(("G_SOL %%.3f G_VAS %%s"):format(g.G_SOL, tostring(g.G_VAS == seed.G_VAS)))
]]):format(dir .. "/gains_base.lua"))
T.check("gains file with base: its gain over the base's others", rc == 0 and out:find("G_SOL 1.300 G_VAS true", 1, true) ~= nil, out)
refused("NaN gain in a table", "gain_nan", 'local sim = nms.load("human")\nnms.muscles.attach(sim, { gains = { G_SOL = 0/0 } })\n',
  { "gain_nan.lua:2:", "gains.G_SOL: must be a finite number (got nan)" })

-- stepping a sim from its own step callback
refused("sim:step(1) inside on_step", "step_in_on_step",
  'local sim = nms.load("drop")\nsim:on_step(function(s)\n  s:step(1)\nend)\nsim:run(0.1)\n',
  { "step_in_on_step.lua:3:", "sim:step: called inside a step callback (sim:on_step) of the same sim" })
refused("sim:run inside on_step", "run_in_on_step",
  'local sim = nms.load("drop")\nsim:on_step(function(s)\n  s:run(0.01)\nend)\nsim:run(0.1)\n',
  { "run_in_on_step.lua:3:", "sim:run: called inside a step callback (sim:on_step) of the same sim" })
rc, out = run("step_other_in_on_step", [[
local sim, other = nms.load("drop"), nms.load("drop")
sim:on_step(function() other:step(1) end)
sim:run(0.01)
print(("steps %d %d"):format(math.floor(sim:time() / sim:dt() + 0.5), math.floor(other:time() / other:dt() + 0.5)))
]])
T.check("another sim may be stepped from a callback", rc == 0 and out:match("steps (%d+) (%d+)") ~= nil
  and out:match("steps (%d+) %d+") == out:match("steps %d+ (%d+)"), out)

-- -D parameters: declared up front, an unknown key refused before any work
rc, out, o = run("declare_params", 'nms.declare_params{ "duration", "dt" }\nnms.write_file(nms.out_dir .. "/worked", "1")\n',
  "-D durration=1")
T.check("declare_params: unknown -D key refused, exit 1", rc == 1
  and out:find("declare_params.lua:1:", 1, true) ~= nil
  and out:find("-D durration=1; did you mean -D duration=?", 1, true) ~= nil
  and out:find("it declares: dt, duration", 1, true) ~= nil, out)
T.check("declare_params: refused before any work", not ls(o):find("worked", 1, true), ls(o))
rc, out = run("declare_params_ok", 'nms.declare_params{ "duration", "dt" }\nprint("duration", nms.param("duration", 1))\n',
  "-D duration=2 -D dt=0.0005")
T.check("declare_params: declared keys pass and count as read (dt never read: exit 0)", rc == 0
  and out:find("duration\t2", 1, true) ~= nil, out)

-- resume: more generations continue, generations = -1 refused, a
-- checkpoint with a loop in it is refused as not data (quickly)
local OPT = [[
local r = nms.optimize{ cost = function(x) return (x.a - 0.3) ^ 2 + (x.b + 0.2) ^ 2 end,
  params = { { name = "a", lo = -1, hi = 1 }, { name = "b", lo = -1, hi = 1 } },
  population = 8, generations = %s, workers = 1, log = false,
  checkpoint = %q, resume = true, seed = 3 }
print(("gens %%d best %%.17g stopped %%s"):format(r.generations, r.best_cost, r.stopped))
if r.note then print(r.note) end
]]
local ck = dir .. "/resume_ck.lua"
os.remove(ck)
local _, out3 = run("resume_3", OPT:format("3", ck))
local rc6, out6 = run("resume_6", OPT:format("6", ck))
local ck2 = dir .. "/resume_fresh_ck.lua"
os.remove(ck2)
local _, fresh6 = run("resume_fresh6", OPT:format("6", ck2))
T.check("resume with more generations: goes on to 6", rc6 == 0 and out3:find("gens 3 ", 1, true) ~= nil
  and out6:find("gens 6 ", 1, true) ~= nil, out3 .. out6)
T.check("resume 3 -> 6 gives the fresh 6-generation result bit for bit",
  out6:match("best (%S+)") ~= nil and out6:match("best (%S+)") == fresh6:match("best (%S+)"), out6 .. fresh6)
local _, again = run("resume_6b", OPT:format("6", ck))
T.check("resume of a finished run with no more generations: says why", again:find("is of a finished run: it ran its 6 generations", 1, true) ~= nil, again)
refused("generations = -1", "gens_minus1", OPT:format("-1", dir .. "/gm1_ck.lua"),
  { "gens_minus1.lua:1:", "gens_minus1.lua:1: nms.optimize: option 'generations' must be an integer >= 1 (got -1)" })
nms.write_file(dir .. "/loop_ck.lua", "-- nms checkpoint (nms.serialize)\n(function() while true do end end)()\n")
local t0 = nms.core.wall_time()
rc, out = run("resume_loop", OPT:format("3", dir .. "/loop_ck.lua"))
T.check("a checkpoint with a loop: refused as not data, at once", rc == 1
  and out:find("is unreadable", 1, true) ~= nil and out:find("not data", 1, true) ~= nil
  and nms.core.wall_time() - t0 < 20, out)

-- a study whose parts fail exits non-zero (paper.lua: every
-- configuration's gains file is bad; then a full disk)
rc, out = run("paper_parts_fail", ('dofile(%q)\n'):format(nms.home .. "/scripts/paper.lua"),
  ("-D duration=1 -D filmstrip=0 -D gains=%s"):format(dir .. "/gains_type.lua"))
T.check("paper.lua, every configuration failed: exit 1 naming them", rc == 1
  and out:find("paper: 4 of 4 parts failed: ref (", 1, true) ~= nil, out)
rc, out = run("paper_full_disk", ('dofile(%q)\n'):format(nms.home .. "/scripts/paper.lua"),
  "-D duration=1 -D filmstrip=0", "ulimit -f 200;")
T.check("paper.lua on a full disk: exit non-zero, saying so", rc ~= 0 and rc ~= nil
  and (out:find("parts failed", 1, true) ~= nil or out:find("write failed", 1, true) ~= nil), "exit " .. tostring(rc) .. "\n" .. out)

for _, st in ipairs({ { "sweep", "-D points=2", "sweep: 4 of 4 parts failed: 1 (" }, { "eliminate", "", "eliminate: 7 of 7 parts failed: " } }) do
  rc, out = run(st[1] .. "_parts_fail", ('dofile(%q)\n'):format(nms.home .. "/scripts/" .. st[1] .. ".lua"),
    ("-D duration=1 %s -D gains=%s"):format(st[2], dir .. "/gains_type.lua"))
  T.check(st[1] .. ".lua, every part failed: exit 1 naming them", rc == 1 and out:find(st[3], 1, true) ~= nil, out)
end

-- robot.lua -D duration=5: the drift trend needs samples after the
-- settling time; null with a note, not diverged
rc, out, o = run("robot_short", ('dofile(%q)\n'):format(nms.home .. "/scripts/robot.lua"), "-D duration=5")
s = read_json(o .. "/summary.json")
T.check("robot.lua 5 s: exit 0, not diverged", rc == 0 and s and s.status ~= "diverged", "exit " .. tostring(rc) .. "\n" .. out)
T.check("robot.lua 5 s: drift trend null with a note", s and s.metrics.drift_trend_m_per_10s == nms.json.null
  and s.metrics_notes and tostring(s.metrics_notes.drift_trend_m_per_10s):find("settling time", 1, true) ~= nil,
  s and nms.json.encode(s.metrics_notes or {}))

T.finish()
