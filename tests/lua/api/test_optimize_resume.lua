-- Kill-and-resume: an optimisation run in a child `nms run` process is killed
-- with SIGKILL after some generations, resumed from its checkpoint, and must
-- end bit-identical (best_x, best_cost, history) to an uninterrupted run.
-- The same file is the child: `-D mode=child -D method=.. -D ckpt=..`.
package.path = "scripts/?.lua;" .. package.path
local optimize = require("nms.optimisation.optimize")
local ser = require("nms.output.serialize")
local P = nms.parallel
local params = nms.params or {}

local function spec_for(method)
  local ps = {}
  for i = 1, 4 do ps[i] = { name = "x" .. i, lo = -2, hi = 3, x0 = 0.5 } end
  return {
    cost = function(x)
      local t = P.now() -- ~2 ms of work per evaluation, so the run lasts a few seconds
      while P.now() - t < 0.002 do end
      local s = 0.0
      for i = 1, 3 do s = s + 100 * (x["x" .. (i + 1)] - x["x" .. i] ^ 2) ^ 2 + (1 - x["x" .. i]) ^ 2 end
      return s, { note = "rosenbrock4" }
    end,
    params = ps, method = method, seed = 21, workers = 2, log = false,
    population = method == "ga" and 16 or nil, generations = method == "ga" and 60 or 120,
  }
end

if params.mode == "child" then
  local spec = spec_for(params.method)
  spec.checkpoint, spec.resume = params.ckpt, true
  optimize(spec)
  return
end

local T = require("nms.test")
local check = T.check

local bin = params.nms_bin or "build/nms"
local out = nms.out_dir or "/tmp"
os.execute("mkdir -p '" .. out .. "'")
local script = "tests/lua/api/test_optimize_resume.lua"

for _, method in ipairs { "cmaes", "ga" } do
  -- the uninterrupted reference
  local ref = optimize(spec_for(method))

  -- a child that checkpoints, killed with -9 in the middle
  local ckpt = out .. "/resume_" .. method .. ".ckpt"
  os.remove(ckpt)
  local pidfile = out .. "/resume_" .. method .. ".pid"
  os.execute(string.format("%s run %s -o %s -D mode=child -D method=%s -D ckpt=%s > %s/resume_child.log 2>&1 & echo $! > %s",
    bin, script, out, method, ckpt, out, pidfile))
  local fh = io.open(pidfile)
  local pid = fh and fh:read("n")
  if fh then fh:close() end
  local kill_at = math.floor(ref.generations / 3)
  local gen_seen, t0 = 0, P.now()
  while P.now() - t0 < 30 do
    local st = ser.read_file(ckpt)
    if st and st.gen >= kill_at then
      gen_seen = st.gen
      break
    end
    os.execute("sleep 0.02")
  end
  os.execute("kill -9 " .. tostring(pid) .. " 2>/dev/null")
  os.execute("sleep 0.2")
  local st = ser.read_file(ckpt)
  check(method .. ": child killed mid-run (checkpoint at gen " .. tostring(st and st.gen) .. " of "
    .. ref.generations .. ")", pid and gen_seen > 0 and st and not st.done and st.gen < ref.generations,
    string.format("pid %s gen %s", tostring(pid), tostring(st and st.gen)))
  -- gone, or a zombie waiting for a reaper that is not us (it was started by
  -- a shell that has exited)
  local sf = io.open("/proc/" .. tostring(pid) .. "/stat")
  local stat = sf and sf:read("a") or ""
  if sf then sf:close() end
  local state = stat:match("%) (%a)")
  check(method .. ": the killed process is gone", state == nil or state == "Z", state)

  -- resume, in this process
  local spec = spec_for(method)
  spec.checkpoint, spec.resume = ckpt, true
  local res = optimize(spec)
  print(string.format("  info: %s: killed at gen %d, resumed to gen %d (%s); best %.17g", method, st.gen,
    res.generations, res.stopped, res.best_cost))
  check(method .. ": resumed best_x and best_cost bit-identical to the uninterrupted run",
    ser.encode(res.best_x) == ser.encode(ref.best_x) and res.best_cost == ref.best_cost,
    string.format("%.17g vs %.17g", res.best_cost, ref.best_cost))
  local same = #res.history == #ref.history and res.evals == ref.evals and res.stopped == ref.stopped
  for i = 1, math.min(#res.history, #ref.history) do
    if res.history[i].best ~= ref.history[i].best or res.history[i].median ~= ref.history[i].median then same = false end
  end
  check(method .. ": identical history, evals and stop reason", same)
  check(method .. ": best_info comes through", res.best_info and res.best_info.note == "rosenbrock4")
  -- resuming a finished run returns the same result again
  local again = optimize(spec)
  check(method .. ": resuming a finished checkpoint returns its result", again.best_cost == ref.best_cost
    and again.generations == ref.generations)
  -- a checkpoint of another problem is refused
  local other = spec_for(method)
  other.seed, other.checkpoint, other.resume = 22, ckpt, true
  local ok, err = pcall(optimize, other)
  check(method .. ": a checkpoint of another problem is refused", not ok and tostring(err):find("different problem"),
    err)
end

T.finish()
