-- Ctrl-C (SIGINT) and SIGTERM stop nms.parallel.map, nms.optimize
-- (also with log = false) and paper.lua within a second, and every output
-- is whole or absent: each worker's streamed recording closed with a
-- summary.json saying "interrupted", no <file>.<pid>.tmp left anywhere; a
-- worker's error, a killed worker and a timed-out worker leave nothing
-- half-written; an in-memory recording is written whole when the script
-- stops; -D keys read only in workers count as read. Every child is started
-- with an argv vector (nms.core.spawn, no shell) and timed by wall clock.
local T = require("nms.test")
local core = nms.core

local bin = nms.param("nms_bin", nil)
if not bin then
  local f = io.open("/proc/self/exe")
  bin = nms.home .. "/build/nms"
  if f then f:close() end
end
local dir = nms.out_dir
nms.mkdir(dir)
-- a loaded machine (or ASan) stretches every time; the limit from the
-- signal to the exit is 1 s x SCALE
local SCALE = tonumber(os.getenv("NMS_TIMEOUT_SCALE") or "") or (os.getenv("ASAN_OPTIONS") and 10 or 1)
local LIMIT = 1.0 * SCALE
local now = core.wall_time

local function script(name, text)
  local path = dir .. "/" .. name .. ".lua"
  nms.write_file(path, text)
  return path
end

local function exists(path) return nms.core.file_type(path) ~= nil end

local function slurp(path) return nms.read_file(path) or "" end

-- runs argv to the end (find, rm): its stdout
local function run_argv(argv)
  local out = dir .. "/.argv_out"
  local pid = core.spawn(argv, { stdout = out, stderr = "/dev/null" })
  core.wait(pid, 60)
  return slurp(out)
end

local function clean(o) run_argv({ "/bin/rm", "-rf", o }) end

-- every file under o whose name holds ".tmp"
local function temporaries(o)
  local s = run_argv({ "/usr/bin/find", o, "-name", "*.tmp*" })
  return s:gsub("%s+$", "")
end

-- starts `nms run script -o o args...`; returns pid, o, log
local function start(name, text, args, setsid)
  local p = script(name, text)
  local o = dir .. "/" .. name .. ".out"
  clean(o)
  nms.mkdir(o)
  local log = dir .. "/" .. name .. ".log"
  local argv = { bin, "run", p, "-o", o }
  for _, a in ipairs(args or {}) do argv[#argv + 1] = a end
  local pid = core.spawn(argv, { stdout = log, stderr = log, setsid = setsid })
  return pid, o, log
end

-- waits until pred() holds (true) or the child exits (its code) or max_s
local function wait_until(pid, pred, max_s)
  local t_end = now() + max_s
  while now() < t_end do
    if pred() then return true end
    local rc = core.wait(pid, 0.02)
    if rc then return false, rc end
  end
  return false
end

-- sends sig (to the group with group = true) and waits: exit code, seconds
local function stop(pid, sig, group)
  local t0 = now()
  core.kill(group and -pid or pid, sig)
  local rc = core.wait(pid, 60 * SCALE)
  return rc, now() - t0
end

local function read_json(path)
  local ok, v = pcall(nms.read_json, path)
  return ok and v or nil
end

-- a CSV is whole: a header, then rows with as many fields; returns rows or nil, why
local function csv_rows(path)
  local f = io.open(path)
  if not f then return nil, "no " .. path end
  local header = f:read("l")
  if not header then f:close(); return nil, "empty" end
  local cols = select(2, header:gsub(",", ",")) + 1
  local rows = 0
  for line in f:lines() do
    rows = rows + 1
    if select(2, line:gsub(",", ",")) + 1 ~= cols then f:close(); return nil, "row " .. rows .. " is cut" end
  end
  f:close()
  return rows
end

-- a worker's folder after a stop: whole csv, summary "interrupted" by why
local function check_worker(label, w, why)
  local s = read_json(w .. "/summary.json")
  local rows, rerr = csv_rows(w .. "/timeseries.csv")
  T.check(label .. ": summary.json says interrupted (" .. why .. ")", s and s.status == "interrupted"
    and s.walked == false and tostring(s.interrupted):find(why, 1, true) ~= nil,
    s and tostring(s.interrupted) or slurp(w .. "/summary.json"))
  T.check(label .. ": timeseries.csv whole, as many rows as summary.json says", rows and rows > 50 and s
    and rows == s.timeseries_rows, ("%s rows (%s), summary %s"):format(tostring(rows), tostring(rerr),
    s and tostring(s.timeseries_rows)))
end

-- the workers' script: each item a walk streamed to w<i>/, a marker once it runs
local PAR = [[
local W = nms.walker
local function run(i)
  local dir = nms.out_dir .. "/w" .. i
  local sim = W.build({})
  nms.mkdir(dir)
  W.record(sim, dir .. "/timeseries.csv")
  local marked = false
  sim:on_step(function(s)
    if s:time() >= 0.1 and not marked then marked = true; nms.write_file(nms.out_dir .. "/started_" .. i, "1") end
  end, 400)
  sim:run(60)
  return nms.write_outputs(sim, {}, dir).sim_time_s
end
nms.parallel.map(run, { 1, 2 }, { workers = 2 })
]]
local function both_started(o)
  return function() return exists(o .. "/started_1") and exists(o .. "/started_2") end
end

-- 1. SIGTERM to the parent alone (kill PID): it passes the signal on
for _, case in ipairs({ { "SIGTERM to the parent", "TERM", false, 143, "interrupted by SIGTERM" },
  { "SIGINT to the process group (Ctrl-C)", "INT", true, 130, "interrupted by SIGINT" } }) do
  local label = "parallel.map, " .. case[1]
  local pid, o, log = start("par_" .. case[2], PAR, {}, case[3])
  local up = wait_until(pid, both_started(o), 60 * SCALE)
  T.check(label .. ": both workers started", up, slurp(log))
  local rc, dt = stop(pid, case[2], case[3])
  T.check(label .. ": exit " .. case[4], rc == case[4], "exit " .. tostring(rc) .. "\n" .. slurp(log))
  T.check(("%s: exits within %.1f s of the signal (%.2f s)"):format(label, LIMIT, dt), dt <= LIMIT)
  T.check(label .. ": says why at the script's line", slurp(log):find("par_" .. case[2] .. ".lua:14: " .. case[5], 1, true) ~= nil, slurp(log))
  for i = 1, 2 do check_worker(label .. ", worker " .. i, o .. "/w" .. i, case[5]) end
  T.check(label .. ": no temporary left", temporaries(o) == "", temporaries(o))
end

-- 1b. -D max_wall_s stops a map the same way (the workers' own budgets too)
do
  local label = "parallel.map, -D max_wall_s=3"
  local t0 = now()
  local pid, o, log = start("par_budget", PAR, { "-D", "max_wall_s=3" })
  local rc = core.wait(pid, 60 * SCALE)
  local dt = now() - t0
  T.check(label .. ": exit 1, saying the budget is used up", rc == 1
    and slurp(log):find("stopped: the wall-clock budget of 3 s (-D max_wall_s) is used up", 1, true) ~= nil,
    "exit " .. tostring(rc) .. "\n" .. slurp(log))
  T.check(("%s: ends within 3 s + %.1f s (%.2f s)"):format(label, LIMIT, dt), dt <= 3 + LIMIT)
  for i = 1, 2 do
    if exists(o .. "/w" .. i .. "/timeseries.csv") then check_worker(label .. ", worker " .. i, o .. "/w" .. i, "wall-clock budget") end
  end
  T.check(label .. ": no temporary left", temporaries(o) == "", temporaries(o))
end

-- 2. nms.optimize with log = false (the generation used to be evaluated first)
local OPT = [[
local W = nms.walker
local r = nms.optimize{
  cost = function(x)
    local sim = W.build({})
    nms.write_file(nms.out_dir .. "/started", "1")
    sim:run(4)
    return (x.a - 0.3) ^ 2 + sim:time()
  end,
  params = { { name = "a", lo = -1, hi = 1 } }, population = 4, generations = 20, workers = 2,
  log = false, checkpoint = nms.out_dir .. "/checkpoint.lua", resume = true, seed = 1 }
print("best", r.best_cost)
]]
for _, case in ipairs({ { "SIGINT to the process group", "INT", true, 130 }, { "SIGTERM to the parent", "TERM", false, 143 } }) do
  local label = "optimize log=false, " .. case[1]
  local pid, o, log = start("opt_" .. case[2], OPT, {}, case[3])
  local up = wait_until(pid, function() return exists(o .. "/started") end, 60 * SCALE)
  T.check(label .. ": an evaluation started", up, slurp(log))
  core.wait(pid, 0.3)
  local rc, dt = stop(pid, case[2], case[3])
  T.check(label .. ": exit " .. case[4], rc == case[4], "exit " .. tostring(rc) .. "\n" .. slurp(log))
  T.check(("%s: exits within %.1f s of the signal (%.2f s)"):format(label, LIMIT, dt), dt <= LIMIT)
  T.check(label .. ": no temporary left", temporaries(o) == "", temporaries(o))
  T.check(label .. ": the checkpoint is whole or absent", not exists(o .. "/checkpoint.lua")
    or require("nms.output.serialize").read_file(o .. "/checkpoint.lua") ~= nil)
end

-- 3. paper.lua (make paper's script), Ctrl-C to its group once two
-- configurations are recording
do
  local label = "paper.lua, SIGINT to the process group"
  local o = dir .. "/paper_int.out"
  clean(o)
  nms.mkdir(o)
  local log = dir .. "/paper_int.log"
  local pid = core.spawn({ bin, "run", nms.home .. "/scripts/paper.lua", "-o", o, "-D", "workers=2",
    "-D", "filmstrip=0" }, { stdout = log, stderr = log, setsid = true })
  local up = wait_until(pid, function()
    local n = 0
    for _ in temporaries(o):gmatch("timeseries%.csv%.%d+%.tmp") do n = n + 1 end
    return n >= 2
  end, 60 * SCALE)
  T.check(label .. ": two configurations recording", up, slurp(log))
  core.wait(pid, 0.3)
  local rc, dt = stop(pid, "INT", true)
  T.check(label .. ": exit 130", rc == 130, "exit " .. tostring(rc) .. "\n" .. slurp(log))
  T.check(("%s: exits within %.1f s of the signal (%.2f s)"):format(label, LIMIT, dt), dt <= LIMIT)
  T.check(label .. ": no temporary left", temporaries(o) == "", temporaries(o))
  local n = 0
  for _, key in ipairs({ "ref", "nms1", "nms2", "nms3" }) do
    local w = o .. "/" .. key
    if exists(w .. "/timeseries.csv") then
      n = n + 1
      check_worker(label .. ", " .. key, w, "interrupted by SIGINT")
    end
  end
  T.check(label .. ": the running configurations closed their recordings", n >= 2, tostring(n))
end

-- 4. a worker's error, a worker that is killed, a worker that times out
do
  local pid, o, log = start("worker_faults", ([[
local W = nms.walker
local function run(i)
  local dir = nms.out_dir .. "/w" .. i
  local sim = W.build({})
  nms.mkdir(dir)
  sim:record({ file = dir .. "/timeseries.csv" })
  sim:on_step(function(s)
    if s:time() >= 0.3 then
      if i == 1 then error("boom in worker 1") end
      if i == 2 then nms.core.kill(nms.parallel.pid(), "KILL") end
    end
  end, 80)
  sim:run(i == 3 and 3600 or 1) -- 3: far past its timeout, however fast the machine
  return nms.write_outputs(sim, {}, dir).sim_time_s
end
local res, errs = nms.parallel.map(run, { 1, 2, 3, 4 }, { workers = 2, timeout_s = %g })
for i = 1, 4 do print(i, res[i], errs[i] and errs[i]:match("^[^\n]*")) end
]]):format(6 * SCALE), { "-D", "nms_bin=" .. bin })
  local rc = core.wait(pid, 120 * SCALE)
  local out = slurp(log)
  T.check("worker faults: the map returns (exit 0)", rc == 0, "exit " .. tostring(rc) .. "\n" .. out)
  T.check("worker faults: worker 1's error is its error value", out:find("1\tfalse\t[^\n]*boom in worker 1") ~= nil, out)
  T.check("worker faults: worker 2 crashed: signal 9", out:find("2\tfalse\tcrashed: signal 9", 1, true) ~= nil, out)
  T.check("worker faults: worker 3 timed out", out:find(("3\tfalse\ttimeout after %g s"):format(6 * SCALE), 1, true) ~= nil, out)
  T.check("worker faults: worker 4 walked its second", out:find("4\t1.0", 1, true) ~= nil, out)
  check_worker("worker faults, worker 1 (error)", o .. "/w1", "boom in worker 1")
  T.check("worker faults: the killed and the timed-out worker left no file half-written",
    not exists(o .. "/w2/timeseries.csv") and not exists(o .. "/w3/timeseries.csv"))
  T.check("worker faults: no temporary left", temporaries(o) == "", temporaries(o))
  local rows = csv_rows(o .. "/w4/timeseries.csv")
  T.check("worker faults: worker 4's recording whole", rows and rows > 900, tostring(rows))
end

-- 5. a plain in-memory sim:record() is written whole when the script stops
local MEM = [[
local sim = nms.walker.build({})
sim:record({ every = 1 })
local marked = false
sim:on_step(function(s)
  if s:time() >= 0.05 and not marked then marked = true; nms.write_file(nms.out_dir .. "/started", "1") end
  %s
end, 40)
sim:run(60)
]]
for _, case in ipairs({ { "an error at 0.05 s", 'if s:time() >= 0.05 then error("boom at 0.05 s") end', nil, 1, "boom at 0.05 s" },
  { "SIGTERM", "", "TERM", 143, "interrupted by SIGTERM" } }) do
  local label = "in-memory record, " .. case[1]
  local pid, o, log = start("mem_" .. (case[3] or "error"), MEM:format(case[2]))
  local rc
  if case[3] then
    wait_until(pid, function() return exists(o .. "/started") end, 60 * SCALE)
    core.wait(pid, 0.2)
    rc = stop(pid, case[3])
  else
    rc = core.wait(pid, 60 * SCALE)
  end
  T.check(label .. ": exit " .. case[4], rc == case[4], "exit " .. tostring(rc) .. "\n" .. slurp(log))
  local s = read_json(o .. "/summary.json")
  local rows = csv_rows(o .. "/timeseries.csv")
  T.check(label .. ": summary.json says interrupted, why, and that the recording came from memory", s
    and s.status == "interrupted" and tostring(s.interrupted):find(case[5], 1, true)
    and tostring(s.timeseries_from):find("memory", 1, true) ~= nil, slurp(o .. "/summary.json"))
  T.check(label .. ": timeseries.csv whole with every recorded row", rows and rows >= 400 and s
    and rows == s.timeseries_rows, ("%s rows, summary %s"):format(tostring(rows), s and tostring(s.timeseries_rows)))
  T.check(label .. ": no temporary left", temporaries(o) == "", temporaries(o))
end

-- 6. -D keys read only in forked workers count as read
do
  local pid, o, log = start("dread_workers", [[
local r = nms.parallel.map(function(i) return nms.param("foo", 1) * i end, { 1, 2 }, { workers = 2 })
print("got", r[1], r[2])
]], { "-D", "foo=3" })
  local rc = core.wait(pid, 60 * SCALE)
  T.check("-D read only in workers: exit 0, the value used", rc == 0 and slurp(log):find("got\t3\t6", 1, true) ~= nil,
    "exit " .. tostring(rc) .. "\n" .. slurp(log))
  T.check("-D read only in workers: no temporary left", temporaries(o) == "", temporaries(o))
end

-- docs/USAGE.md's own case ("Workers"): optimize_ref.lua reads -D dt only in its workers
do
  local o = dir .. "/optimize_ref_dt.out"
  clean(o)
  local log = dir .. "/optimize_ref_dt.log"
  local pid = core.spawn({ bin, "run", nms.home .. "/scripts/optimize_ref.lua", "-o", o, "-D", "dt=0.0005",
    "-D", "generations=1", "-D", "population=2", "-D", "duration=0.5", "-D", "workers=2" }, { stdout = log, stderr = log })
  local rc = core.wait(pid, 120 * SCALE)
  T.check("optimize_ref.lua -D dt=0.0005 (read only in workers): exit 0, not 'dt was not read'", rc == 0
    and not slurp(log):find("no part of the run read", 1, true), "exit " .. tostring(rc) .. "\n" .. slurp(log))
end

T.finish()
