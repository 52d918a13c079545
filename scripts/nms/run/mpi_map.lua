-- nms.run.mpi_map: nms.parallel.map itself (M.install: its options checked
-- once, the backend chosen, the progress option) and its "mpi" backend (and
-- so nms.optimize's), on the primitives of nms.mpi (engine/host/lua_mpi.c).
--
--   mpirun -n N build/nms run SCRIPT.lua -D backend=mpi ...
--   (as root: mpirun --allow-run-as-root; to survive a lost rank OpenMPI 4
--    needs --enable-recovery, or OMPI_MCA_orte_enable_recovery=1)
--
-- Every rank runs the same script (SPMD). Rank 0 is the master: its
-- nms.parallel.map hands the items out one at a time to ranks 1..N-1 and
-- gathers the results in item order. A rank > 0 is a worker: its own call of
-- nms.parallel.map does not evaluate its items itself; it announces itself
-- (READY, with a hash of its items), evaluates the items the master sends
-- (each in a forked child through nms.mpi.eval, as the fork backend does: a
-- crash or a timeout is an error value with the same words), and returns the
-- master's results, so the script goes on exactly as on rank 0 and reaches
-- the same next call with the same function.
--
-- Why replicated control and not shipped functions: fn is a closure (the
-- optimiser's cost over the script's gains, terms, model); Lua cannot send
-- one. Every rank builds the same closure by running the same script, and
-- the master's results drive every rank's optimiser the same way. A rank
-- that reaches a call with other items (a script whose control flow depends
-- on something besides map results: the clock, a file only rank 0 reads) is
-- stopped with a message naming the call. Rules that follow:
--   * rank 0 alone writes: nms.optimize saves its checkpoint and logs only
--     there; nms.parallel.share(f) gives every rank rank 0's f() (the
--     optimiser reads its checkpoint through it);
--   * the master sends a call's results (DONE) only when it reaches its next
--     call or share, or ends; at the end it sends END and the workers leave
--     from inside their last call, so what a script does after its last map
--     (write best_gains.lua, plot) runs on rank 0 only.
--   * stdout of ranks > 0 goes to /dev/null (prints appear once); stderr is
--     kept for errors.
--
-- Each worker holds up to two items (option prefetch): the next waits in its
-- queue while it evaluates, so the master's reply is not on its critical path.
--
-- Lost ranks: a busy worker sends a heartbeat every lost_after_s / 5 while
-- its child evaluates; one silent for lost_after_s (default 10 s; option
-- lost_after_s, or -D mpi_lost_after_s) is given up and its item goes back
-- into the queue for another rank. A late result from it is still taken if
-- nobody has delivered that item yet (evaluations are deterministic, so it
-- is the same value). With no worker left the master evaluates the rest
-- itself (fork backend, one child at a time). The result does not depend on
-- which rank evaluated what, so losing ranks changes the time, not the
-- answer. With N = 1 the master evaluates everything itself the same way.
--
-- Messages (tags; integers little-endian int64, "<i8"):
--   1 READY  w->m  call, items hash        2 TASK  m->w  call, item, timeout, beat
--   3 RESULT w->m  call, item, ok, bytes   4 BEAT  w->m  call, item
--   5 DONE   m->w  call, ser {res, errs, nfailed}
--   6 SHARE  m->w  ser {value}             9 END   m->w  (nms.mpi: finalize, exit)
local ser = require("nms.output.serialize")
local O = require("nms.options")
local progress = require("nms.run.progress")

local M = {}
local READY, TASK, RESULT, BEAT, DONE, SHARE = 1, 2, 3, 4, 5, 6

local S = {
  started = false, rank = 0, size = 1, call = 0,
  pending_done = nil, -- {call, bytes}: results of the last call, not yet sent
  lost = {},          -- lost[r] = true: given up
  lost_after_s = 10,
  stats = { evals = 0, lost = 0, requeued = 0, local_evals = 0, t_start = nil, cpu0 = 0, eval_s = 0,
    handle_cpu_s = 0, recv_cpu_s = 0 },
}

local function mpi() return nms.mpi end

-- FNV-1a (64-bit) of a string, 8 bytes at a time folded as one word
local function hash(s)
  local h = -3750763034362895579 -- 14695981039346656037 as int64
  local n = #s
  local i = 1
  while i + 7 <= n do
    h = (h ~ string.unpack("<i8", s, i)) * 1099511628211
    i = i + 8
  end
  while i <= n do
    h = (h ~ s:byte(i)) * 1099511628211
    i = i + 1
  end
  return h
end

local function items_hash(items)
  local ok, text = pcall(ser.encode, items)
  return ok and hash(text) or 0
end

-- MPI_Init; with -D backend=mpi the library calls this before the script runs
function M.start()
  if S.started then return S.rank, S.size end
  local m = mpi()
  if not (m and m.available) then
    error("backend=mpi: this nms was built without MPI (install libopenmpi-dev and openmpi-bin, "
      .. "then rebuild: make clean && make)", 0)
  end
  S.rank, S.size = m.init({ quiet = true })
  S.started = true
  S.stats.t_start, S.stats.cpu0 = nms.parallel.now(), os.clock()
  local la = nms.params and nms.params.mpi_lost_after_s
  if la ~= nil then
    if type(la) ~= "number" or la <= 0 then
      error("-D mpi_lost_after_s=" .. tostring(la) .. ": must be a number > 0 (s)", 0)
    end
    S.lost_after_s = la
  end
  return S.rank, S.size
end

function M.rank() return S.rank end
function M.size() return S.size end
function M.is_worker() return S.started and S.rank > 0 end

-- the DONE of the last call to every worker still in it
local function flush_done()
  local d = S.pending_done
  if not d then return end
  S.pending_done = nil
  local m = mpi()
  for r = 1, S.size - 1 do
    if not S.lost[r] then m.send(r, DONE, d) end
  end
end

-- rank 0's f() on every rank (f runs on rank 0 only)
function M.share(f)
  if not S.started or S.size == 1 then return f() end
  local m = mpi()
  if S.rank == 0 then
    flush_done()
    local v = f()
    local bytes = ser.encode({ v })
    for r = 1, S.size - 1 do
      if not S.lost[r] then m.send(r, SHARE, bytes) end
    end
    return v
  end
  while true do
    local _, tag, data = m.recv(-1)
    if tag == SHARE then return (assert(ser.decode(data), "mpi: corrupt share message"))[1] end
    if tag == TASK or tag == DONE then
      error("mpi: rank " .. S.rank .. " waits in nms.parallel.share while rank 0 is in a map call: "
        .. "every rank must make the same calls in the same order", 0)
    end
  end
end

local function fork_map(fn, items, opts, workers)
  return nms.parallel.fork_map(fn, items, { workers = workers, timeout_s = opts.timeout_s })
end

-- with no other rank: the master evaluates every item itself (fork backend)
local function solo_map(fn, items, opts)
  local n = #items
  local st = S.stats
  local t0 = nms.parallel.now()
  local r, e, nf = fork_map(fn, items, opts, opts.workers or 1)
  st.evals, st.local_evals = st.evals + n, st.local_evals + n
  st.eval_s = st.eval_s + (nms.parallel.now() - t0)
  return r, e, nf
end

-- The master's state of one map call: its number, the items' hash, the
-- options' timeout, heartbeat and lost_after, the results so far (res, errs,
-- have, nfailed, ndone), the queue of items to hand out (queue from qh on)
-- and W[r] per worker: state "wait" (no READY yet) | "ready" | "lost";
-- tasks: the items sent to it and not yet answered, oldest first. Each worker
-- holds up to `depth` items (default 2): the next one waits in its queue
-- while it evaluates, so the round trip to the master is not on the critical
-- path. The DONE of the last call goes out first.
local function new_call(items, opts)
  local n = #items
  S.call = S.call + 1
  local C = { call = S.call, items = items, n = n }
  flush_done()
  C.h = items_hash(items)
  C.timeout = opts.timeout_s or 0
  C.lost_after = opts.lost_after_s or S.lost_after_s
  C.beat = C.lost_after / 5
  C.res, C.errs, C.have, C.nfailed, C.ndone = {}, {}, {}, 0, 0
  C.queue, C.qh = {}, 1
  for i = 1, n do C.queue[i] = i end
  C.depth = opts.prefetch or 2
  C.W = {}
  local t = nms.parallel.now()
  for r = 1, S.size - 1 do
    C.W[r] = { state = S.lost[r] and "lost" or "wait", heard = t, tasks = {} }
  end
  return C
end

-- item i's answer (ok: bytes are its serialised result, else the error); the
-- first answer of an item counts, a later one is the same value
local function store(C, i, ok, bytes)
  if C.have[i] then return end
  C.have[i] = true
  C.ndone = C.ndone + 1
  if ok then
    local v = ser.decode(bytes)
    if type(v) ~= "table" then
      C.res[i], C.errs[i], C.nfailed = false, "corrupt result from worker", C.nfailed + 1
    else
      C.res[i] = v[1]
    end
  else
    C.res[i], C.errs[i], C.nfailed = false, bytes, C.nfailed + 1
  end
end

-- rank r is given up: its undelivered items go back into the queue
local function give_up(C, r, why)
  local st = S.stats
  local w = C.W[r]
  for _, i in ipairs(w.tasks) do
    if not C.have[i] then
      C.queue[#C.queue + 1] = i
      st.requeued = st.requeued + 1
    end
  end
  w.state, w.tasks = "lost", {}
  S.lost[r] = true
  mpi().mark_lost(r)
  st.lost = st.lost + 1
  io.stderr:write(("mpi: rank %d lost (%s); its work goes to the others\n"):format(r, why))
end

-- hands out work: queued items nobody has delivered yet, to every ready
-- worker up to depth; returns how many workers are not lost
local function hand_out(C)
  local m, now = mpi(), nms.parallel.now
  local alive = 0
  for r = 1, S.size - 1 do
    local w = C.W[r]
    if w.state ~= "lost" then alive = alive + 1 end
    while w.state == "ready" and #w.tasks < C.depth do
      while C.qh <= #C.queue and C.have[C.queue[C.qh]] do C.qh = C.qh + 1 end
      if C.qh > #C.queue then break end
      local i = C.queue[C.qh]
      C.qh = C.qh + 1
      m.send(r, TASK, string.pack("<i8i8dd", C.call, i, C.timeout, C.beat))
      if #w.tasks == 0 then w.heard = now() end
      w.tasks[#w.tasks + 1] = i
    end
  end
  return alive
end

-- nobody left: the master evaluates what remains itself
local function finish_locally(C, fn, opts)
  local rest, idx = {}, {}
  for i = 1, C.n do
    if not C.have[i] then rest[#rest + 1], idx[#idx + 1] = C.items[i], i end
  end
  local r, e = fork_map(fn, rest, opts, 1)
  for k, i in ipairs(idx) do
    C.have[i] = true
    C.ndone = C.ndone + 1
    C.res[i], C.errs[i] = r[k], e[k]
    if e[k] ~= nil then C.nfailed = C.nfailed + 1 end
  end
  S.stats.local_evals = S.stats.local_evals + #idx
end

-- one message of rank src received at time t: READY (its items' hash must be
-- rank 0's) or RESULT; a message of another call is dropped
local function on_message(C, src, tag, data, t)
  local w = C.W[src]
  local c = string.unpack("<i8", data)
  if w and w.state ~= "lost" then w.heard = t end
  if c == C.call and w and w.state ~= "lost" then
    if tag == READY then
      local _, wh = string.unpack("<i8i8", data)
      if wh ~= C.h then
        error(("mpi: rank %d reached map call %d with other items than rank 0 (hash %d vs %d): "
          .. "every rank must make the same calls with the same items, which holds when the "
          .. "script's control flow depends only on map results"):format(src, C.call, wh, C.h), 0)
      end
      if w.state == "wait" then w.state = "ready" end
    elseif tag == RESULT then
      local _, i, ok = string.unpack("<i8i8B", data)
      store(C, i, ok == 1, data:sub(18))
      for k, j in ipairs(w.tasks) do
        if j == i then
          table.remove(w.tasks, k)
          break
        end
      end
    end
  elseif c == C.call and w and tag == RESULT then
    -- a rank given up answers after all: the value is the same
    local _, i, ok = string.unpack("<i8i8B", data)
    store(C, i, ok == 1, data:sub(18))
  end
end

-- lost at time t: silent for lost_after with work, or never ready for 6 x lost_after
local function check_lost(C, t)
  for r = 1, S.size - 1 do
    local w = C.W[r]
    if w.state == "ready" and #w.tasks > 0 and t - w.heard > C.lost_after then
      give_up(C, r, ("silent for %.1f s while evaluating item %d"):format(t - w.heard, w.tasks[1]))
    elseif w.state == "wait" and t - w.heard > 6 * C.lost_after then
      give_up(C, r, ("not at map call %d after %.1f s"):format(C.call, t - w.heard))
    end
  end
end

local function master_map(fn, items, opts)
  if S.size == 1 then return solo_map(fn, items, opts) end
  local m = mpi()
  local st = S.stats
  local C = new_call(items, opts)
  local c_map, c_recv = os.clock(), 0.0
  while C.ndone < C.n do
    if hand_out(C) == 0 then
      finish_locally(C, fn, opts)
      break
    end
    -- one message, or a look at the clock
    local c0 = os.clock()
    local src, tag, data = m.recv(math.min(0.5, C.beat))
    c_recv = c_recv + (os.clock() - c0)
    local t = nms.parallel.now()
    if src then on_message(C, src, tag, data, t) end
    check_lost(C, t)
  end
  -- the master's own CPU: handling messages and handing out work (c_map
  -- minus the waits in recv), the waits' polling separately
  st.handle_cpu_s = st.handle_cpu_s + (os.clock() - c_map) - c_recv
  st.recv_cpu_s = st.recv_cpu_s + c_recv
  st.evals = st.evals + C.n
  S.pending_done = string.pack("<i8", C.call) .. ser.encode({ res = C.res, errs = C.errs, nfailed = C.nfailed, n = C.n })
  return C.res, C.errs, C.nfailed
end

local function worker_map(fn, items, opts)
  local m = mpi()
  S.call = S.call + 1
  local call = S.call
  m.send(0, READY, string.pack("<i8i8", call, items_hash(items)))
  local function child(i)
    return ser.encode({ fn(items[i]) })
  end
  while true do
    local _, tag, data = m.recv(-1)
    if tag == TASK then
      local c, i, timeout, beat = string.unpack("<i8i8dd", data)
      if c == call then
        local ok, bytes = m.eval(child, i, timeout, 0, BEAT, string.pack("<i8i8", call, i), beat)
        m.send(0, RESULT, string.pack("<i8i8B", call, i, ok and 1 or 0) .. bytes)
      end
    elseif tag == DONE then
      local c = string.unpack("<i8", data)
      if c ~= call then
        error(("mpi: rank %d in map call %d got the results of call %d"):format(S.rank, call, c), 0)
      end
      local t = assert(ser.decode(data:sub(9)), "mpi: corrupt results from rank 0")
      local res = {}
      for i = 1, t.n do res[i] = t.res[i] end
      return res, t.errs, t.nfailed
    elseif tag == SHARE then
      error("mpi: rank " .. S.rank .. " is in a map call while rank 0 shares a value: "
        .. "every rank must make the same calls in the same order", 0)
    end
  end
end

function M.map(fn, items, opts)
  opts = opts or {}
  if not S.started then M.start() end
  if opts.inline then return nms.parallel.fork_map(fn, items, opts) end
  if type(items) ~= "table" then error("bad argument #2 to 'map' (table expected, got " .. type(items) .. ")", 2) end
  if S.rank == 0 then return master_map(fn, items, opts) end
  return worker_map(fn, items, opts)
end

-- evaluations, lost ranks, requeued items, wall time since MPI_Init, the
-- time slept in recv waiting for messages, and this process's own CPU time
-- (os.clock: not its children's; on rank 0 the master's cost)
function M.stats()
  local st = S.stats
  local wall = S.started and (nms.parallel.now() - st.t_start) or 0
  local idle = S.started and nms.mpi.idle_s() or 0
  return { evals = st.evals, lost = st.lost, requeued = st.requeued, local_evals = st.local_evals,
    wall_s = wall, idle_s = idle, cpu_s = S.started and (os.clock() - st.cpu0) or 0, ranks = S.size,
    handle_cpu_s = st.handle_cpu_s, recv_cpu_s = st.recv_cpu_s }
end

-- nms.parallel.map's options, checked once for both backends
local function check_map_opts(opts)
  local fn = "nms.parallel.map"
  opts = O.table(fn, opts)
  O.integer(fn, opts, "workers", 1, 4096)
  O.number(fn, opts, "timeout_s")
  O.kind(fn, opts, "on_done", "function", "a function(done, n)")
  O.choice(fn, opts, "backend", { "fork", "mpi" })
  if opts.progress ~= nil and type(opts.progress) ~= "string" and type(opts.progress) ~= "boolean" then
    O.fail(fn, "progress", "must be a label (a string) or a boolean", opts.progress)
  end
end

-- Puts the backend choice into nms.parallel: map(fn, items, opts) takes
-- opts.backend = "fork" | "mpi" (default: -D backend, else "fork") and
-- opts.progress (a progress line, nms.progress.for_map, on the fork backend);
-- nms.parallel.fork_map is the fork backend itself (the C map).
function M.install(P, backend)
  backend = backend or "fork"
  if backend ~= "fork" and backend ~= "mpi" then
    error("-D backend=" .. tostring(backend) .. ": must be fork or mpi", 0)
  end
  if P.fork_map then return end
  local fork = P.map
  P.fork_map = fork
  P.default_backend = backend
  P.map = function(fn, items, opts)
    check_map_opts(opts)
    local b = opts and opts.backend or P.default_backend
    if b == "mpi" then return M.map(fn, items, opts) end
    local line
    if opts and opts.progress then opts, line = progress.for_map(opts, type(items) == "table" and #items or 0) end
    local ok, r, e, n = pcall(fork, fn, items, opts)
    if line then line:finish() end
    if not ok then
      -- the C map's own errors (a bad argument, an interruption, the
      -- wall-clock budget) at the caller's line, in the map's name
      if type(r) == "string" then error((r:gsub("to 'map' %(", "to 'nms.parallel.map' (", 1)), 2) end
      error(r, 0)
    end
    return r, e, n
  end
  P.share = function(f, b)
    if (b or P.default_backend) == "mpi" then return M.share(f) end
    return f()
  end
  P.is_worker = M.is_worker
  P.mpi_stats = M.stats
  if backend == "mpi" then M.start() end
end

return M
