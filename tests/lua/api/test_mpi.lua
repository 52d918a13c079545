-- The mpi backend (scripts/nms/run/mpi_map.lua, engine/host/lua_mpi.c) under
-- `mpirun -n 3 --oversubscribe`: nms.parallel.map gives the fork backend's
-- values and error words; optimize_ref.lua finds the fork backend's best cost
-- and gains; killing a rank mid-run (SIGKILL) changes neither; a rank whose
-- items differ stops the run with a message; bad -D backend is refused.
-- Skipped, saying why, when this nms was built without MPI or mpirun is
-- missing. The same file is the child: -D mode=map|diverge.
-- slow: check-asan (NMS_QUICK) skips it: under LeakSanitizer OpenMPI's own
-- allocations at exit would read as leaks.
local ser = require("nms.output.serialize")
local P = nms.parallel
local prm = nms.params

-- ---- children (run under mpirun, every rank) -------------------------------

local function items_fn()
  local items = {}
  for i = 1, 8 do items[i] = i end
  local function f(i)
    if i == 1 then error("boom") end
    if i == 2 then os.exit(3) end
    if i == 3 then while true do end end
    if i == 4 then
      local fh = io.open("/proc/self/stat")
      local pid = fh:read("n")
      fh:close()
      os.execute("kill -SEGV " .. pid)
      while true do end
    end
    if i == 5 then return print end
    return { v = i / 3, s = ("x"):rep(i), t = { i, 0.1 + 0.2, [2.5] = true }, z = -0.0 }
  end
  return f, items
end

if prm.mode == "map" then
  local f, items = items_fn()
  local r, e, nf = P.map(f, items, { timeout_s = 1 })
  local r2 = P.map(function(i) return i * i end, items)
  ser.write_file(prm.result, { r = r, e = e, nf = nf, r2 = r2, stats = P.mpi_stats() })
  return
elseif prm.mode == "eval" then
  -- nms.mpi.eval without a heartbeat (a singleton, no mpirun)
  nms.mpi.init({ quiet = false })
  local t = P.now()
  local ok1, why1 = nms.mpi.eval(function() while true do end end, 1, 0.3, -1)
  local dt = P.now() - t
  local ok2, v2 = nms.mpi.eval(function(a) return "got " .. a end, 7, 0, -1)
  local ok3, why3 = nms.mpi.eval(function() return 5 end, 1, 0, -1)
  print(("EVAL %s|%s|%.2f|%s|%s|%s|%s"):format(tostring(ok1), why1, dt, tostring(ok2), v2, tostring(ok3), why3))
  return
elseif prm.mode == "diverge" then
  local rank = require("nms.run.mpi_map").rank()
  P.map(function(i) return i end, { rank == 2 and 5 or 1, 2 })
  return
end

local T = require("nms.test")
local T0 = P.now()
local function check(name, ...)
  return T.check(("%s [%.1f s]"):format(name, P.now() - T0), ...)
end
local bin = prm.nms_bin or (nms.home .. "/build/nms")
local out = nms.out_dir
os.execute("rm -rf '" .. out .. "' && mkdir -p '" .. out .. "'")

-- ---- without MPI: the errors -------------------------------------------------

local rc, txt = T.sh(bin .. " run " .. nms.home .. "/scripts/nms_ref.lua -D backend=foo -o " .. out .. "/bad")
check("-D backend=foo is refused, naming the choices", rc ~= 0 and txt:find("backend=foo: must be fork or mpi", 1, true), txt)
do
  local real = nms.mpi
  nms.mpi = { available = false }
  local ok, err = pcall(require("nms.run.mpi_map").start)
  nms.mpi = real
  check("without MPI, backend=mpi says how to get it", not ok and tostring(err):find("built without MPI", 1, true)
    and tostring(err):find("libopenmpi-dev", 1, true), err)
end

local have_mpirun = os.execute("command -v mpirun > /dev/null 2>&1")
if not (nms.mpi.available and have_mpirun) then
  print("  skip: test_mpi: " .. (nms.mpi.available and "mpirun not found" or "this nms was built without MPI")
    .. " (apt-get install libopenmpi-dev openmpi-bin; make clean; make)")
  T.finish()
  return
end

-- root needs OpenMPI's two consent variables; recovery keeps the job going
-- when a rank dies
local ENV = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_orte_enable_recovery=1 "
local MPIRUN = ENV .. "mpirun --oversubscribe -n 3 "
local me = nms.home .. "/tests/lua/api/test_mpi.lua"

rc, txt = T.sh(("%s run %s -D mode=eval -o %s/eval"):format(bin, me, out))
local e1, w1, dt1, e2, v2, e3, w3 = txt:match("EVAL ([^|]*)|([^|]*)|([^|]*)|([^|]*)|([^|]*)|([^|]*)|([^\n]*)")
check("mpi.eval: a hang ends at its deadline without a heartbeat, a value comes back, a non-string is refused",
  e1 == "false" and w1 == "timeout after 0.3 s" and tonumber(dt1) and tonumber(dt1) < 1.5 and e2 == "true"
    and v2 == "got 7" and e3 == "false" and w3:find("not a string", 1, true), txt)

-- ---- map: values and error words as the fork backend ------------------------

local f, items = items_fn()
local fr, fe, fnf = P.fork_map(f, items, { workers = 2, timeout_s = 1 })
local res = out .. "/map.ser"
rc, txt = T.sh(("%s %s run %s -D backend=mpi -D mode=map -D result=%s -o %s/map"):format(MPIRUN, bin, me, res, out))
local m = ser.read_file(res)
check("map under mpirun -n 3 exits 0", rc == 0 and m ~= nil, txt)
m = m or { r = {}, e = {}, r2 = {}, stats = {} }
local same_values = true
for _, i in ipairs { 6, 7, 8 } do
  if ser.encode(m.r[i]) ~= ser.encode(fr[i]) then same_values = false end
end
check("map: values bit-identical to the fork backend (doubles, -0.0, nested keys)", same_values
  and m.r[7].v == 7 / 3 and 1 / m.r[8].z < 0, ser.encode(m.r[7]))
check("map: a Lua error comes back with its message", m.r[1] == false and tostring(m.e[1]):find("boom", 1, true), m.e[1])
check("map: os.exit, timeout and signal deaths in the fork backend's words",
  m.e[2] == fe[2] and m.e[3] == fe[3] and m.e[4] == fe[4] and m.e[2] == "exited with status 3"
    and m.e[3] == "timeout after 1 s" and m.e[4] == "crashed: signal 11",
  ("%s | %s | %s"):format(m.e[2], m.e[3], m.e[4]))
check("map: an unsendable value is an error, counted", m.r[5] == false and m.e[5] ~= nil and m.nf == fnf and fnf == 5,
  tostring(m.nf))
check("map: a second call (another function) on the same ranks", m.r2[8] == 64 and #m.r2 == 8)
check("map: the workers evaluated, not rank 0", m.stats.evals == 16 and m.stats.local_evals == 0
  and m.stats.ranks == 3, ser.encode(m.stats))

-- ---- optimize_ref.lua: fork vs mpi, then a rank killed mid-run ---------------

local args = "-D method=ga -D population=4 -D generations=4 -D duration=1 -D seed=3 -D start=seed_ref -D timeout_s=30"
local function summary(dir)
  local ok, s = pcall(nms.read_json, dir .. "/summary.json")
  return ok and s or {}
end
local function gains(dir)
  local fh = io.open(dir .. "/best_gains.lua")
  local s = fh and fh:read("a") or ""
  if fh then fh:close() end
  return (s:gsub("^[^\n]*\n[^\n]*\n", "")) -- the values, not the header
end
rc, txt = T.sh(("%s run %s/scripts/optimize_ref.lua %s -D workers=2 -o %s/fork"):format(bin, nms.home,
  args, out))
local sf = summary(out .. "/fork")
check("optimize_ref, fork backend", rc == 0 and type(sf.best_cost) == "number", txt)
rc, txt = T.sh(("%s %s run %s/scripts/optimize_ref.lua %s -D backend=mpi -o %s/mpi"):format(MPIRUN,
  bin, nms.home, args, out))
local sm = summary(out .. "/mpi")
check("optimize_ref -D backend=mpi under mpirun -n 3: the fork backend's best cost",
  rc == 0 and sm.best_cost == sf.best_cost and sm.evals == sf.evals,
  ("%s vs %s: %s"):format(tostring(sm.best_cost), tostring(sf.best_cost), txt))
check("... and the same gains, bit for bit", gains(out .. "/mpi") == gains(out .. "/fork") and #gains(out .. "/fork") > 50)
check("... the progress line printed once (rank 0)", select(2, txt:gsub("gen 1/4 ", "")) == 1, txt)

-- killed: rank 2 gets SIGKILL once the checkpoint says generation 1 is done
local kill_dir = out .. "/kill"
os.execute(("mkdir -p %s; (%s %s run %s/scripts/optimize_ref.lua %s -D backend=mpi "
  .. "-D mpi_lost_after_s=1 -o %s > %s/log.txt 2>&1; echo $? > %s/rc) & echo $! > %s/pid"):format(kill_dir, MPIRUN,
  bin, nms.home, args, kill_dir, kill_dir, kill_dir, kill_dir))
local slurp = nms.read_file
local victim, t0 = nil, P.now()
while P.now() - t0 < 60 do
  local st = ser.read_file(kill_dir .. "/checkpoint.lua")
  if st and st.gen >= 1 then
    -- mpirun's children are the ranks; rank 2 by its environment
    local sh = (slurp(kill_dir .. "/pid") or ""):match("%d+")
    local ps = io.popen("pgrep -P $(pgrep -P " .. tostring(sh) .. " -x mpirun || echo " .. tostring(sh) .. ")")
    for pid in ps:lines() do
      local env = slurp("/proc/" .. pid .. "/environ") or ""
      if env:find("OMPI_COMM_WORLD_RANK=2\0", 1, true) then victim = pid end
    end
    ps:close()
    break
  end
  os.execute("sleep 0.05")
end
if victim then os.execute("kill -9 " .. victim) end
local ckpt_at_kill = ser.read_file(kill_dir .. "/checkpoint.lua")
t0 = P.now()
while not slurp(kill_dir .. "/rc") and P.now() - t0 < 90 do os.execute("sleep 0.1") end
local krc = tonumber(slurp(kill_dir .. "/rc") or "")
local log = slurp(kill_dir .. "/log.txt") or ""
local sk = summary(kill_dir)
check("rank 2 killed mid-run (at generation " .. tostring(ckpt_at_kill and ckpt_at_kill.gen) .. " of 4)",
  victim ~= nil and ckpt_at_kill and not ckpt_at_kill.done, tostring(victim))
-- rank 0 gives a rank up only when it held an item (a silent heartbeat); a
-- rank killed between items is never asked again and never reported, which
-- one is a race of the kill against the pool (seen once in six runs), so the
-- report is not required, the finished run and its result are
check("... rank 0 finished the run" .. (log:find("mpi: rank 2 lost", 1, true) and " (and reported rank 2 lost)" or
  " (rank 2 held no item when killed: not reported)"), krc == 0 and sk.generations == 4, log)
check("... the same best cost and gains as the fork backend", sk.best_cost == sf.best_cost
  and gains(kill_dir) == gains(out .. "/fork"), ("%s vs %s"):format(tostring(sk.best_cost), tostring(sf.best_cost)))

-- resuming the finished run: rank 0 reads the checkpoint and shares it
rc, txt = T.sh(("%s %s run %s/scripts/optimize_ref.lua %s -D backend=mpi -D resume=1 -o %s"):format(MPIRUN, bin,
  nms.home, args, kill_dir))
check("-D resume=1 under mpirun: the finished checkpoint, shared by rank 0, gives the same result",
  rc == 0 and summary(kill_dir).best_cost == sf.best_cost and not txt:find("gen 1/4", 1, true), txt)

-- ---- divergence: rank 2 reaches the call with other items ---------------------

-- (without --enable-recovery: with it OpenMPI 4.1's mpirun exits 0 whatever
-- the ranks' statuses)
rc, txt = T.sh(("%s %s run %s -D backend=mpi -D mode=diverge -o %s/div"):format(
  MPIRUN:gsub("OMPI_MCA_orte_enable_recovery=1 ", ""), bin, me, out))
check("a rank with other items stops the run, saying why", rc ~= 0 and txt:find("rank 2 reached map call 1 with other items", 1,
  true), txt)

T.finish()
