-- Tests of nms.parallel, nms.rng, nms.serialize and nms.optimize: known
-- minima (sphere, Rosenbrock), identical results for 1 and 2 workers, and
-- evaluations that time out or crash without stopping the run.
-- (Kill-and-resume is in test_optimize_resume.lua.)
package.path = "scripts/?.lua;" .. package.path
local optimize = require("nms.optimisation.optimize")
local rng = require("nms.optimisation.rng")
local ser = require("nms.output.serialize")
local P = nms.parallel

local T = require("nms.test")
local check = T.check

local function vec_params(n, lo, hi, x0)
  local ps = {}
  for i = 1, n do ps[i] = { name = "x" .. i, lo = lo, hi = hi, x0 = x0 } end
  return ps
end
local function max_err(x, n, target)
  local e = 0
  for i = 1, n do e = math.max(e, math.abs(x["x" .. i] - target)) end
  return e
end
local function sphere(x)
  local s = 0.0
  for i = 1, 5 do s = s + (x["x" .. i] - 0.3) ^ 2 end
  return s
end
local function rosenbrock(n)
  return function(x)
    local s = 0.0
    for i = 1, n - 1 do
      local a, b = x["x" .. i], x["x" .. (i + 1)]
      s = s + 100 * (b - a * a) ^ 2 + (1 - a) ^ 2
    end
    return s
  end
end

-- ---- nms.parallel.map ------------------------------------------------------

local items = {}
for i = 1, 12 do items[i] = i end
local function f(i) return { v = i / 3, s = ("x"):rep(i), t = { i, 0.1 + 0.2, [2.5] = true } } end
local base = P.map(f, items, { workers = 1 })
local same = true
for _, k in ipairs { 2, 3, 5 } do
  local r = P.map(f, items, { workers = k })
  for i = 1, #items do
    if ser.encode(r[i]) ~= ser.encode(base[i]) then same = false end
  end
end
check("map: same results in item order for 1, 2, 3, 5 workers", same)
check("map: doubles come back bit-exact", base[3].v == 1.0 and base[7].v == 7 / 3 and base[1].t[2] == 0.1 + 0.2
  and base[1].t[2.5] == true and #base[12].s == 12)
local inl = P.map(f, items, { inline = true })
check("map: inline gives the same values", ser.encode(inl) == ser.encode(base))

-- Timeouts scale under sanitizers (make check-asan sets NMS_TIMEOUT_SCALE;
-- ASan alone defaults to 10): on a loaded 2-core machine a child that dies
-- by os.exit or a signal can need more than 0.5 s to write ASan's report.
local SCALE = tonumber(os.getenv("NMS_TIMEOUT_SCALE") or "") or (os.getenv("ASAN_OPTIONS") and 10 or 1)
local T_MAP, T_OPT = 0.5 * SCALE, 0.3 * SCALE

local function bad(i)
  if i == 1 then error("boom") end
  if i == 2 then os.exit(3) end
  if i == 3 then while true do end end
  if i == 4 then -- a real segfault-like death: SIGSEGV from outside
    local fh = io.open("/proc/self/stat")
    local pid = fh:read("n")
    fh:close()
    os.execute("kill -SEGV " .. pid)
    while true do end
  end
  if i == 5 then return print end
  return i * 2
end
local t0 = P.now()
local r, e, nf = P.map(bad, { 1, 2, 3, 4, 5, 6 }, { workers = 2, timeout_s = T_MAP })
local dt = P.now() - t0
check("map: Lua error is reported with its message", r[1] == false and e[1]:find("boom", 1, true), e[1])
check("map: os.exit(3) is reported", r[2] == false and e[2] == "exited with status 3", e[2])
check("map: a hang is killed after timeout_s", r[3] == false and e[3] == ("timeout after %g s"):format(T_MAP), e[3])
-- under AddressSanitizer (make check-asan) its SEGV handler turns the signal
-- into exit status 1; either way the death is reported, not fatal
local asan = os.getenv("ASAN_OPTIONS") ~= nil
check("map: a signal death is reported", r[4] == false and
  (e[4] == "crashed: signal 11" or (asan and e[4] == "exited with status 1")), e[4])
check("map: an unsendable value is reported", r[5] == false and e[5]:find("function", 1, true), e[5])
check("map: the good one survives its neighbours", r[6] == 12 and e[6] == nil and nf == 5)
check("map: the timeout costs about timeout_s", dt > 0.9 * T_MAP and dt < 4 * T_MAP, dt)
-- no zombies: every child was reaped
local zombies = 0
local ps = io.popen("ps -o stat= --ppid " .. P.pid() .. " 2>/dev/null")
for line in ps:lines() do
  if line:find("Z") then zombies = zombies + 1 end
end
ps:close()
check("map: no zombie children", zombies == 0, zombies)
check("cpu_count is positive", P.cpu_count() >= 1)

-- ---- rng and serialize ------------------------------------------------------

local g = rng.new(1)
g:next64()
g:next64()
-- third output of xoshiro256** seeded by splitmix64(1), from the reference C code
check("rng matches the reference xoshiro256**", g:next64() == -7856363154187860716)
local g2 = rng.new(99)
g2:normal()
local saved = ser.decode(ser.encode(g2:state()))
local a1, a2, a3 = g2:normal(), g2:uniform(), g2:int(7)
local g3 = rng.from_state(saved)
check("rng state (with the normal spare) round-trips", g3:normal() == a1 and g3:uniform() == a2 and g3:int(7) == a3)
local vals = { 0.1, 1 / 3, -0.0, 1e308, 5e-324, math.huge, -math.huge, math.mininteger, math.maxinteger, 2 ^ 53 }
local back = ser.decode(ser.encode(vals))
local exact = true
for i, v in ipairs(vals) do
  if string.pack("n", v) ~= string.pack("n", back[i]) or math.type(v) ~= math.type(back[i]) then exact = false end
end
check("serialize round-trips doubles and integers bit-exactly", exact)

-- ---- Jacobi eigendecomposition ---------------------------------------------

local A = { { 4, 1, 0.5, 0 }, { 1, 3, 0.2, 0.1 }, { 0.5, 0.2, 2, 0.3 }, { 0, 0.1, 0.3, 1 } }
local d, V = optimize.jacobi_eigen(A)
local rec_err = 0
for i = 1, 4 do
  for j = 1, 4 do
    local s = 0
    for k = 1, 4 do s = s + V[i][k] * d[k] * V[j][k] end
    rec_err = math.max(rec_err, math.abs(s - A[i][j]))
  end
end
check("jacobi: V diag(d) V^T = A", rec_err < 1e-12, rec_err)

-- ---- known minima -------------------------------------------------------------
-- (isolate = false: these test the algorithms, and a fork costs ~0.6 ms on
-- the test VM, which would dominate thousands of microsecond evaluations)

local res = optimize { cost = sphere, params = vec_params(5, -5, 5), method = "cmaes", seed = 3, log = false, isolate = false }
local err = max_err(res.best_x, 5, 0.3)
print(string.format("  info: cmaes sphere5: %d generations, %d evals, max|x-x*| %.2e, J %.2e, stopped %s",
  res.generations, res.evals, err, res.best_cost, res.stopped))
check("cmaes: sphere n=5 to 1e-3", err < 1e-3, err)

res = optimize { cost = sphere, params = vec_params(5, -5, 5), method = "ga", population = 50, generations = 200,
  seed = 3, log = false, isolate = false }
err = max_err(res.best_x, 5, 0.3)
print(string.format("  info: ga sphere5: %d generations, %d evals, max|x-x*| %.2e, J %.2e, stopped %s",
  res.generations, res.evals, err, res.best_cost, res.stopped))
check("ga: sphere n=5 to 1e-2", err < 1e-2, err)

for n = 2, 4 do
  res = optimize { cost = rosenbrock(n), params = vec_params(n, -2, 3), method = "cmaes", seed = 5, log = false,
    isolate = false }
  err = max_err(res.best_x, n, 1.0)
  print(string.format("  info: cmaes rosenbrock%d: %d generations, %d evals, max|x-x*| %.2e, stopped %s",
    n, res.generations, res.evals, err, res.stopped))
  check("cmaes: rosenbrock n=" .. n .. " to 1e-4", err < 1e-4, err)
end
res = optimize { cost = rosenbrock(2), params = vec_params(2, -2, 3), method = "ga", population = 100,
  generations = 300, seed = 5, log = false, isolate = false }
err = max_err(res.best_x, 2, 1.0)
print(string.format("  info: ga rosenbrock2: %d generations, %d evals, max|x-x*| %.2e, stopped %s",
  res.generations, res.evals, err, res.stopped))
check("ga: rosenbrock n=2 to 5e-2", err < 5e-2, err)

-- ---- the same result for 1 and 2 workers ----------------------------------------

for _, m in ipairs { "ga", "cmaes" } do
  local spec = { cost = rosenbrock(3), params = vec_params(3, -2, 3, 0.0), method = m, seed = 11, log = false,
    population = m == "ga" and 30 or nil, generations = 40 }
  spec.workers = 1
  local r1 = optimize(spec)
  spec.workers = 2
  local r2 = optimize(spec)
  check(m .. ": workers 1 and 2 give bit-identical best_x and best_cost",
    ser.encode(r1.best_x) == ser.encode(r2.best_x) and r1.best_cost == r2.best_cost
      and r1.evals == r2.evals and ser.encode(r1.best_x) ~= "{}\n",
    string.format("%.17g vs %.17g", r1.best_cost, r2.best_cost))
  local h1, h2 = {}, {}
  for i, row in ipairs(r1.history) do h1[i] = row.best .. " " .. row.median .. " " .. row.sigma end
  for i, row in ipairs(r2.history) do h2[i] = row.best .. " " .. row.median .. " " .. row.sigma end
  check(m .. ": identical histories", table.concat(h1, ";") == table.concat(h2, ";"))
end

-- ---- failing evaluations do not stop the run ------------------------------------

-- the GA's first individual is x0 (all 0.5); that one hangs forever
local hang_logged = false
local t1 = P.now()
res = optimize { cost = function(x)
    if x.x1 == 0.5 and x.x2 == 0.5 then while true do end end
    return sphere(x)
  end,
  params = vec_params(5, -5, 5, 0.5), method = "ga", population = 20, generations = 5, seed = 2, workers = 2,
  timeout_s = T_OPT,
  log = function(row, line)
    if row.failed > 0 and line:find(("timeout after %g s"):format(T_OPT), 1, true) then hang_logged = true end
  end }
check("timeout: the run completes all generations", res.generations == 5 and res.stopped == "generations",
  res.stopped)
check("timeout: counted and logged", res.failures == 1 and hang_logged, res.failures)
check("timeout: the penalised point is not the best", res.best_cost < 1e12 and P.now() - t1 < 10 * SCALE)

-- crashes: os.exit(3) for x1 < -4, SIGSEGV for x1 > 4
res = optimize { cost = function(x)
    if x.x1 < -4 then os.exit(3) end
    if x.x1 > 4 then
      local fh = io.open("/proc/self/stat")
      local pid = fh:read("n")
      fh:close()
      os.execute("kill -SEGV " .. pid)
      while true do end
    end
    return sphere(x)
  end,
  params = vec_params(5, -5, 5), method = "ga", population = 40, generations = 8, seed = 4, workers = 2,
  log = false }
print(string.format("  info: crash run: %d evaluations failed of %d", res.failures, res.evals))
check("crash: the run survives crashing evaluations", res.generations == 8 and res.failures > 0
  and res.best_cost < 1e12, res.failures)
res = optimize { cost = function(x) if x.x1 > 0 then return 0 / 0 end return sphere(x) end,
  params = vec_params(5, -5, 5), method = "cmaes", generations = 10, seed = 4, workers = 2, log = false }
check("nan cost counts as a failure", res.failures > 0 and res.best_cost < 1e12)

-- stall and budget stops, history csv
res = optimize { cost = function() return 1.0 end, params = vec_params(2, 0, 1), method = "ga", population = 10,
  stall_generations = 5, seed = 1, log = false, workers = 1 }
check("stall: stops after stall_generations without improvement", res.stopped == "stall" and res.generations == 6,
  res.generations)
-- MATLAB's stall test against the earlier one, on a best that falls by a set
-- amount each generation (the cost is the generation's scripted value; the
-- log hook counts generations; in-process so the counter is shared)
local function scripted(drop_per_gen, test, gens)
  local g = 0
  return optimize { cost = function() return 100 - drop_per_gen * g end, params = vec_params(2, 0, 1),
    method = "ga", population = 4, generations = gens, stall_generations = 5, function_tolerance = 1e-6,
    stall_test = test, seed = 1, workers = 1, isolate = false,
    log = function() g = g + 1 end }
end
-- 5e-5 per generation: 2.5e-4 over the window of 5, under 5 x 1e-6 x 100 = 5e-4,
-- so MATLAB's rule stops at generation W + 1 = 6; each step is 5e-7 relative,
-- and the reset rule's count restarts when the drops add up past 1e-4 (every
-- 3rd generation), so it runs to the cap
res = scripted(5e-5, "average", 40)
check("stall_test average: a best falling 2.5e-4 per window of 5 (< 5 tol |best|) stops at generation 6",
  res.stopped == "stall" and res.generations == 6, ("%s %d"):format(res.stopped, res.generations))
res = scripted(5e-5, "reset", 40)
check("stall_test reset: the same run never stalls (the count restarts every 3rd generation)",
  res.stopped == "generations" and res.generations == 40, ("%s %d"):format(res.stopped, res.generations))
-- 2e-4 per generation: 1e-3 per window, over 5e-4: MATLAB's rule runs on too
res = scripted(2e-4, "average", 20)
check("stall_test average: a best falling 1e-3 per window (> 5 tol |best|) runs to the cap",
  res.stopped == "generations" and res.generations == 20, ("%s %d"):format(res.stopped, res.generations))
check("stall_test: another value is refused", not pcall(optimize, { cost = sphere, params = vec_params(2, 0, 1),
  stall_test = "geometric", log = false }))
res = optimize { cost = sphere, params = vec_params(5, -5, 5), method = "cmaes", budget = 100, seed = 1, log = false,
  isolate = false }
check("budget: never exceeded", res.stopped == "budget" and res.evals <= 100 and res.evals > 100 - 8, res.evals)
local out_dir = nms.out_dir or "/tmp"
os.execute("mkdir -p '" .. out_dir .. "'")
local csv = out_dir .. "/history_test.csv"
optimize.write_history_csv(csv, res.history)
local fh = io.open(csv)
local header = fh:read("l")
local nrows = 0
for _ in fh:lines() do nrows = nrows + 1 end
fh:close()
check("history csv: header and one row per generation",
  header == "gen,evals,best,median,sigma,elapsed_s,failed" and nrows == res.generations)

T.finish()
