-- The variable, error-controlled step (scene field numerics.adaptive,
-- engine/sim_adaptive.c; docs/NUMERICS.md "A variable-step reference run"):
-- a controller that cannot change h (h_max = dt) gives the fixed-step run
-- bit for bit; one that never wants to (tolerances far above its errors)
-- the fixed-step run at its h to rounding; on a puck under Geyer's explicit
-- ground law the adaptive run agrees with a fine fixed-step run within what
-- its tolerances promise, closer when they are tighter; save and restore
-- repeat it; recordings land on their grid; bad options are refused naming
-- the field.
local T = require("nms.test")

local bin = T.bin()
local dir = nms.out_dir
nms.mkdir(dir)

-- every recorded value of two sims: the largest relative difference (0: the same bits)
local function series_diff(a, b)
  local sa, sb, worst, n = a:series(), b:series(), 0, 0
  for _, c in ipairs(a:columns()) do
    local x, y = sa[c], sb[c]
    if #x ~= #y then return math.huge, 0 end
    for i = 1, #x do
      n = n + 1
      if x[i] ~= y[i] then
        local d = math.abs(x[i] - y[i]) / math.max(math.abs(x[i]), math.abs(y[i]), 1e-9)
        if not (d <= worst) then worst = d end
      end
    end
  end
  return worst, n
end

local function walker(dt, over, duration, gains)
  local o = nms.merge({ dt = dt }, over or {})
  local sim = nms.load("human", o)
  nms.muscles.attach(sim, { gains = gains })
  sim:record({ every = math.max(1, math.floor(0.001 / dt + 0.5)) })
  sim:run(duration)
  return sim
end

local EXPLICIT = { ground = { integration = "explicit" } }

-- 1. h_max = dt: every step is two steps of dt, checked against one of 2 dt
-- and kept: the fixed-step run's calls in its order
for _, c in ipairs({ { "explicit law at 15.6 us", 1.5625e-5, EXPLICIT }, { "the implicit default at 0.125 ms", 1.25e-4, {} } }) do
  local fixed = walker(c[2], c[3], 0.4)
  local ad = walker(c[2], nms.merge({ numerics = { adaptive = { h_max = c[2] } } }, c[3]), 0.4)
  local d, n = series_diff(fixed, ad)
  T.check(("h_max = dt, %s: the fixed-step run bit for bit (%d values)"):format(c[1], n), d == 0 and n > 0,
    ("largest relative difference %.3g"):format(d))
  T.check("... the same steps of dt", fixed:steps() == ad:steps(), ("%d %d"):format(fixed:steps(), ad:steps()))
  local st = ad:stats().adaptive
  T.check("... every step accepted at h = dt, three physics steps each", st.accepted == ad:steps() // 2 and
    st.accepted_at[1] == st.accepted and st.physics_steps == 3 * st.accepted + st.single, nms.json.encode(st))
end

-- 2. tolerances far above the errors: the controller keeps h = h_max = 4 dt;
-- the reflexes run on the dt grid with held sensors, which pops the values
-- the fixed step at 4 dt pops; their load filter takes four steps of dt
-- (the same filter, other rounding), so without it (load_tau = 0) the run is
-- the fixed-step run at 4 dt bit for bit, with it to rounding
do
  local h = 1.5625e-5
  local ad_over = nms.merge({ numerics = { adaptive = { rtol = 1, atol = 1000, h_max = h } } }, EXPLICIT)
  local fixed = walker(h, EXPLICIT, 0.4, { load_tau = 0 })
  local ad = walker(h / 4, ad_over, 0.4, { load_tau = 0 })
  local st = ad:stats().adaptive
  T.check("h_max = 4 dt, loose tolerances: h never changes", st.rejected == 0 and st.accepted_at[3] == st.accepted,
    nms.json.encode(st.accepted_at))
  local d, n = series_diff(fixed, ad)
  T.check(("... without the load filter: the fixed-step run at 4 dt bit for bit (%d values)"):format(n), d == 0 and n > 0,
    ("%.3g"):format(d))
  -- (the walk amplifies a difference in the last bit to 1e-8 in 36 ms, to
  -- 0.3 of a value in 0.1 s: compared over the first 20 ms)
  local fixed_f = walker(h, EXPLICIT, 0.02)
  local ad_f = walker(h / 4, ad_over, 0.02)
  local df = series_diff(fixed_f, ad_f)
  T.check("... with it (20 ms): the same to rounding over 20 ms (1e-9 of every value)", df < 1e-9, ("%.3g"):format(df))
end

-- the robot: its CPG on the dt grid too, the servos on its output after the
-- step's last step of dt (as the fixed step's after its one)
do
  local function robot(dt, ad)
    local sim = nms.load("robot", { dt = dt, numerics = ad and { adaptive = ad } or nil })
    nms.muscles.attach(sim, { muscles = false })
    sim:run(1)
    return sim:segment(sim:model().segments[1])
  end
  local dt = nms.load("robot"):dt()
  local a, b = robot(dt), robot(dt / 8, { rtol = 1, atol = 1000, h_max = dt })
  T.check("robot, h_max = 8 dt, loose tolerances: the fixed-step run at 8 dt to rounding after 1 s",
    math.abs(a.x - b.x) < 1e-9 and math.abs(a.vx - b.vx) < 1e-9, ("%.17g %.17g"):format(a.x, b.x))
end

-- 3. a puck under Geyer's explicit law, on the human's ground constants
-- (k_y = 80 kg g / 1 cm, k_x a tenth) with 1 kg: dropped from 2 mm at
-- 1.5 m/s it lands, sticks, slips, slides 14 cm and sticks again
-- (tests/lua/api/test_friction_law.lua)
local function puck(dt, adaptive, y0, vy0)
  local scene = {
    name = "puck", dt = dt,
    segments = { { name = "puck", mass = 1, inertia = 0.01, length = 0.1, com = { 0, 0 }, points = { c = { 0, 0 } } } },
    joints = {},
    contacts = { { segment = "puck", point = "c" } },
    ground = { model = "geyer", integration = "explicit", friction = "geyer", k_y = 78480, k_x = 7848 },
    fall = { joint_ranges = false },
    initial = { root = "puck", point = "c", pos = { 0, y0 or 0.002 }, angle_deg = 0, vx = 1.5, vy = vy0 or 0, joints_deg = {} },
    numerics = adaptive and { adaptive = adaptive } or nil,
  }
  return nms.load(scene)
end
local function sample(sim)
  local p = sim:segment("puck")
  return { t = sim:time(), x = p.x, y = p.y, vx = p.vx, vy = p.vy }
end
local function walk(dt, adaptive)
  local sim, out, c0 = puck(dt, adaptive), {}, nms.core.cpu_time()
  for _, t in ipairs({ 0.02, 0.05, 0.1, 0.15, 0.2, 0.3 }) do
    sim:run(t - sim:time())
    out[#out + 1] = sample(sim)
  end
  out.cpu, out.stats, out.steps = nms.core.cpu_time() - c0, sim:stats().adaptive, sim:steps()
  return out
end
-- the largest error over x, y, vx, vy in units of rtol |y| + atol
local function in_tol(a, ref, rtol, atol)
  local w = 0
  for i, r in ipairs(ref) do
    for _, k in ipairs({ "x", "y", "vx", "vy" }) do
      w = math.max(w, math.abs(a[i][k] - r[k]) / (rtol * math.abs(r[k]) + atol))
    end
  end
  return w
end
local TICK = 1.5625e-5 / 64
local H_MAX = TICK * 256 -- 62.5 us
-- the promise of the error control is per step: an accepted step's error
-- is about |y2 - y1| <= rtol |y| + atol (the two-step solution's error is
-- half the one step's, whose difference the controller measures). Checked
-- on the first accepted step from hard landings (into the ground at 0.3 and
-- 1 m/s, from above it or already 2 and 5 mm in), the controller starting
-- at h_max, against the fine fixed-step run over the same time.
for _, tol in ipairs({ { 1e-3, 1e-4 }, { 1e-5, 1e-6 } }) do
  local worst, hmin = 0, math.huge
  for _, y0 in ipairs({ 0.0002, 0, -0.002, -0.005 }) do
    for _, vy in ipairs({ -1, -0.3 }) do
      local a = puck(TICK, { rtol = tol[1], atol = tol[2], h_max = H_MAX }, y0, vy)
      local f = puck(TICK, nil, y0, vy)
      a:step(1)
      f:run(a:time())
      worst = math.max(worst, in_tol({ sample(a) }, { sample(f) }, tol[1], tol[2]))
      hmin = math.min(hmin, a:step_size())
    end
  end
  T.check(("puck landing, rtol %g, atol %g: the first accepted step within 2 (rtol |y| + atol) of the fine run"):format(tol[1], tol[2]),
    worst < 2, ("%.3g"):format(worst))
  T.check(("... with steps below h_max / 4 (smallest %.3g us)"):format(hmin * 1e6), hmin < H_MAX / 4)
end
local fine = walk(TICK)
T.check("puck: the fine fixed-step run slides about 14 cm", fine[#fine].x > 0.12 and fine[#fine].x < 0.16,
  ("%.4f m"):format(fine[#fine].x))
local loose = walk(TICK, { rtol = 1e-3, atol = 1e-4, h_max = H_MAX })
local e_loose = in_tol(loose, fine, 1e-3, 1e-4)
-- over the whole run the errors of the steps add up: the flight before the
-- landing takes h_max (its local error is far below the tolerance) and
-- lands 6 um low (g h t / 2)
T.check("puck, rtol 1e-3, atol 1e-4, 0.3 s: x, y, vx, vy within (rtol |y| + atol) of the fine run",
  e_loose < 1, ("%.3g"):format(e_loose))
T.check("puck: the adaptive run takes under a hundredth of the fine run's steps",
  loose.stats.physics_steps < fine.steps / 100, ("%d %d"):format(loose.stats.physics_steps, fine.steps))
local sum = 0
for _, n in ipairs(loose.stats.accepted_at) do sum = sum + n end
T.check("stats: accepted_at sums to accepted", sum == loose.stats.accepted, ("%d %d"):format(sum, loose.stats.accepted))
print(("  puck: fine %d steps %.2f s CPU; rtol 1e-3: %d physics steps, %.2f s CPU, error %.3g of the tolerance")
  :format(fine.steps, fine.cpu, loose.stats.physics_steps, loose.cpu, e_loose))

-- 4. save and restore repeat an adaptive run (the controller is in the snapshot)
do
  local sim = nms.load("human", nms.merge({ dt = 1.25e-4 / 1024, numerics = { adaptive = { h_max = 6.25e-5 } } }, EXPLICIT))
  nms.muscles.attach(sim, {})
  sim:record({ every = 8192 })
  sim:run(0.05)
  local snap = sim:save()
  sim:run(0.05)
  local h1, n1 = sim:hash(), sim:steps()
  sim:restore(snap)
  sim:run(0.05)
  T.check("save, run, restore, run: the same hash and steps", sim:hash() == h1 and sim:steps() == n1,
    ("%s %s"):format(h1, sim:hash()))
  local t = sim:series().t_s
  local grid = true
  for i = 1, #t do
    local k = t[i] / 0.001
    if math.abs(k - math.floor(k + 0.5)) > 1e-9 then grid = false end
  end
  T.check("recorded every 8192 ticks: every row on the 1 ms grid", grid and #t >= 100, tostring(#t))
  T.check("sim:step_size() is a rung of the ladder", (function()
    local k = math.log(sim:step_size() / sim:dt(), 2)
    return math.abs(k - math.floor(k + 0.5)) < 1e-9 and k >= 0 and k <= 9
  end)(), tostring(sim:step_size()))
end

-- 5. bad options: exit 1, the field named
local function refused(name, numerics, wants)
  local path = dir .. "/" .. name .. ".lua"
  nms.write_file(path, ("local sim = nms.load('human', { numerics = %s })\n"):format(numerics))
  local rc, out = T.sh(("%s run %s -o %s/%s.out"):format(bin, path, dir, name))
  T.check(name .. ": refused (exit 1)", rc == 1, "exit " .. tostring(rc) .. "\n" .. out)
  for _, w in ipairs(wants) do T.check(name .. ": says " .. w, out:find(w, 1, true) ~= nil, out) end
end
refused("negative_rtol", "{ adaptive = { rtol = -1, h_max = 0.0005 } }", { "numerics.adaptive.rtol", "(0, 1]" })
refused("nan_atol", "{ adaptive = { atol = 0/0, h_max = 0.0005 } }", { "numerics.adaptive.atol", "nan" })
refused("h_min_above_h_max", "{ adaptive = { h_min = 0.000125, h_max = 0.0000625 } }", { "numerics.adaptive.h_max", "must not be below h_min" })
refused("h_min_not_dt", "{ adaptive = { h_min = 0.00025, h_max = 0.0005 } }", { "numerics.adaptive.h_min", "scene's dt" })
refused("h_max_not_dyadic", "{ adaptive = { h_max = 0.0003 } }", { "numerics.adaptive.h_max", "power of 2" })
refused("h_max_missing", "{ adaptive = { rtol = 1e-3 } }", { "numerics.adaptive.h_max" })
refused("with_refine", "{ refine = 4, adaptive = { h_max = 0.0005 } }", { "numerics.refine", "numerics.adaptive" })
refused("unknown_key", "{ adaptive = { rtoll = 1e-3, h_max = 0.0005 } }", { "rtoll", "rtol" })
T.finish()
