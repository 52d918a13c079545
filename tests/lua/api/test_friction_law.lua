-- Geyer's ground law (engine/contact.h, ground.friction = "geyer") reduced to
-- one body: a 1 kg puck whose one contact point is its centre of mass (so
-- the ground never turns it) dropped from 2 mm while moving at 1.5 m/s. It
-- lands (touch-down), sticks at the landing point, slips at once (the stick
-- force passes 0.9 F_n while F_n is still small), slides at 0.8 F_n until
-- |v| < 0.01 m/s, sticks again at a new anchor and settles; at 0.5 s a push
-- of twice its weight for 50 ms unloads it (it slips as F_n falls) and lifts
-- it off (lift-off), and it lands again.
-- The implicit (ODE rows) and explicit (forces) integrations of the engine
-- are checked against each other and against the same law integrated here by
-- hand (RK4 at 2 us, every switch located by bisection to 1e-10 s).
local T = require("nms.test")

local M, G = 1.0, 9.81
local K_Y, VY_MAX = M * G / 0.01, 0.03
local K_X, VX_MAX = M * G / 0.1, 0.03
local MU_SLIDE, MU_STICK, V_LIM = 0.8, 0.9, 0.01
local X0, Y0, VX0 = 0, 0.002, 1.5
local PUSH_T, PUSH_D, PUSH_F = 0.5, 0.05, 2 * M * G
local T_END = 1.0

local function puck(integration, dt, friction)
  return {
    name = "puck", dt = dt,
    segments = { { name = "puck", mass = M, inertia = 0.01, length = 0.1, com = { 0, 0 },
      points = { c = { 0, 0 } } } },
    joints = {},
    contacts = { { segment = "puck", point = "c" } },
    ground = { model = "geyer", integration = integration, friction = friction or "geyer" },
    fall = { joint_ranges = false },
    initial = { root = "puck", point = "c", pos = { X0, Y0 }, angle_deg = 0, vx = VX0, joints_deg = {} },
  }
end

local function sgn(v) return v > 0 and 1 or (v < 0 and -1 or 0) end
local function normal(y, vy)
  local d = -y
  if d <= 0 or vy >= VY_MAX then return 0 end
  return K_Y * d * (1 - vy / VY_MAX)
end
local function stick_force(dx, vx, fn)
  if fn <= 0 then return 0 end
  return -K_X * dx * (1 + sgn(dx) * vx / VX_MAX)
end

-- the law integrated by hand: state {x, y, vx, vy}, contact {touch, mode, anchor, slow}
local function reference()
  local c = { touch = false, mode = "air", anchor = 0, slow = false }
  local function accel(s, t)
    local fy = -M * G
    if t >= PUSH_T and t < PUSH_T + PUSH_D then fy = fy + PUSH_F end
    local fx = 0
    if c.touch then
      local fn = normal(s[2], s[4])
      fy = fy + fn
      if c.mode == "stick" then fx = stick_force(s[1] - c.anchor, s[3], fn)
      else fx = -sgn(s[3]) * MU_SLIDE * fn end
    end
    return fx / M, fy / M
  end
  local function rk4(s, t, h)
    local function f(u, tt) local ax, ay = accel(u, tt) return { u[3], u[4], ax, ay } end
    local function add(u, k, a) return { u[1] + a * k[1], u[2] + a * k[2], u[3] + a * k[3], u[4] + a * k[4] } end
    local k1 = f(s, t)
    local k2 = f(add(s, k1, h / 2), t + h / 2)
    local k3 = f(add(s, k2, h / 2), t + h / 2)
    local k4 = f(add(s, k3, h), t + h)
    local o = {}
    for i = 1, 4 do o[i] = s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) end
    return o
  end
  -- the switching function of the current mode (> 0: switch), as in contact.c
  local function events(s)
    if not c.touch then return { contact = -s[2] } end
    local e = { contact = s[2] }
    local fn = normal(s[2], s[4])
    if c.mode == "stick" then -- the ungated stick force (contact.c stick_excess)
      e.friction = math.abs(stick_force(s[1] - c.anchor, s[3], 1)) - MU_STICK * fn
    elseif not c.slow then
      e.friction = V_LIM - math.abs(s[3])
    end
    return e
  end
  local function switch(which, s, t, log)
    if which == "contact" then
      if c.touch then c.touch, c.mode = false, "air"
      else c.touch, c.mode, c.anchor, c.slow = true, "stick", s[1], false end -- the touch-down step has no length here
    elseif c.mode == "stick" then c.mode, c.slow = "slide", math.abs(s[3]) < V_LIM
    else c.mode, c.anchor, c.slow = "stick", s[1], true end
    log[#log + 1] = { t = t, mode = c.mode }
  end
  local s, t, h, log, samples = { X0, Y0, VX0, 0 }, 0, 2e-6, {}, {}
  local want = { 0.05, 0.1, 0.3, 0.5, 0.6, 0.8, 1.0 }
  local wi = 1
  -- the push switches on and off at these times: step exactly onto them
  local stops = { PUSH_T, PUSH_T + PUSH_D }
  while t < T_END - 1e-12 do
    local hh = math.min(h, want[wi] - t)
    for _, st in ipairs(stops) do if st > t + 1e-12 and st - t < hh then hh = st - t end end
    local e0 = events(s)
    local s1 = rk4(s, t, hh)
    local e1 = events(s1)
    local which
    for k, g1 in pairs(e1) do if e0[k] and e0[k] <= 0 and g1 > 0 then which = k end end
    if which then
      local lo, hi = 0, hh
      while hi - lo > 1e-10 do
        local mid = 0.5 * (lo + hi)
        if events(rk4(s, t, mid))[which] > 0 then hi = mid else lo = mid end
      end
      s, t = rk4(s, t, hi), t + hi
      switch(which, s, t, log)
    else
      s, t = s1, t + hh
      if c.touch and c.mode == "slide" then c.slow = math.abs(s[3]) < V_LIM end
    end
    if wi <= #want and math.abs(t - want[wi]) < 1e-12 then
      samples[wi] = { t = t, x = s[1], y = s[2], vx = s[3], vy = s[4] }
      wi = wi + 1
    end
  end
  return { log = log, samples = samples }
end

-- the engine's run: the same samples and the mode changes it went through
local function engine(integration, dt, friction)
  local sim = nms.load(puck(integration, dt, friction))
  sim:push({ segment = "puck", force = { 0, PUSH_F }, start = PUSH_T, duration = PUSH_D })
  local want = { 0.05, 0.1, 0.3, 0.5, 0.6, 0.8, 1.0 }
  local samples, log, prev = {}, {}, "air"
  for i, tw in ipairs(want) do
    local n = math.floor(tw / dt + 0.5) - sim:steps()
    for _ = 1, n do
      sim:step(1)
      local ct = sim:contacts()[1]
      local mode = ct.touching and ct.mode or "air"
      if mode == "touchdown" then mode = "stick" end -- its one step of no friction
      if mode ~= prev then log[#log + 1] = { t = sim:time(), mode = mode } end
      prev = mode
    end
    local b = sim:segment("puck")
    samples[i] = { t = sim:time(), x = b.x, y = b.y, vx = b.vx, vy = b.vy }
  end
  return { log = log, samples = samples }
end

local ref = reference()
-- the reference's switches as a fixed step sees them: a mode that lasted
-- less than a microsecond (the landing's stick that slips at once) is not
local function visible(log)
  local out = {}
  for i, e in ipairs(log) do
    if not (log[i + 1] and log[i + 1].t - e.t < 1e-6) then out[#out + 1] = e end
  end
  return out
end
local function modes(log)
  local s = {}
  for _, e in ipairs(log) do s[#s + 1] = e.mode end
  return table.concat(s, ",")
end
local STORY = "slide,stick,slide,air,stick"
T.check("reference: lands sticking and slips at once, slides, sticks, slips as the push unloads it, flies, lands",
  modes(ref.log) == "stick," .. STORY, modes(ref.log))
local slid = ref.samples[4].x - X0
T.check("reference: it slid about v^2 / (2 0.8 g) = 14 cm", slid > 0.12 and slid < 0.16, ("%.4f m"):format(slid))
local seen = visible(ref.log)

local DT_FINE = 0.000015625
local runs = {
  explicit = engine("explicit", DT_FINE),
  implicit = engine("implicit", DT_FINE),
  implicit_default = engine("implicit", 0.000125),
}
for _, name in ipairs({ "explicit", "implicit", "implicit_default" }) do
  T.check(name .. ": the reference's switches, in its order", modes(runs[name].log) == STORY, modes(runs[name].log))
end
-- each switch within two steps of the reference's
for _, c in ipairs({ { "explicit", DT_FINE }, { "implicit", DT_FINE }, { "implicit_default", 0.000125 } }) do
  local r, worst = runs[c[1]], 0
  for i = 1, math.min(#seen, #r.log) do worst = math.max(worst, math.abs(r.log[i].t - seen[i].t)) end
  T.check(("%s at %g us: every switch within 2 steps of the reference's"):format(c[1], c[2] * 1e6),
    #r.log == #seen and worst <= 2 * c[2] + 1e-12, ("worst %.2g s"):format(worst))
end
-- positions: against the hand integration, and the two integrations against each other
local function worst_d(a, b, k)
  local w = 0
  for i = 1, #a.samples do w = math.max(w, math.abs(a.samples[i][k] - b.samples[i][k])) end
  return w
end
T.check("explicit at 15.6 us: x within 0.05 % of the slide (70 um) of the hand integration",
  worst_d(runs.explicit, ref, "x") < 5e-4 * slid, ("%.3g m"):format(worst_d(runs.explicit, ref, "x")))
T.check("implicit at 15.6 us: x within 0.05 % of the slide of the hand integration",
  worst_d(runs.implicit, ref, "x") < 5e-4 * slid, ("%.3g m"):format(worst_d(runs.implicit, ref, "x")))
T.check("implicit and explicit at 15.6 us: x within 0.05 % of the slide (70 um) of each other",
  worst_d(runs.implicit, runs.explicit, "x") < 5e-4 * slid, ("%.3g m"):format(worst_d(runs.implicit, runs.explicit, "x")))
T.check("implicit at 0.125 ms: x within 0.5 % of the slide of the hand integration",
  worst_d(runs.implicit_default, ref, "x") < 5e-3 * slid, ("%.3g m"):format(worst_d(runs.implicit_default, ref, "x")))
T.check("implicit and explicit at 15.6 us: y within 10 um of the hand integration (depth 9 mm at rest)",
  worst_d(runs.implicit, ref, "y") < 1e-5 and worst_d(runs.explicit, ref, "y") < 1e-5,
  ("%.3g / %.3g m"):format(worst_d(runs.implicit, ref, "y"), worst_d(runs.explicit, ref, "y")))
T.check("the push lifts it off: in the air at 0.6 s in every run and the reference",
  ref.samples[5].y > 0 and runs.explicit.samples[5].y > 0 and runs.implicit.samples[5].y > 0,
  ("ref %.4f explicit %.4f implicit %.4f"):format(ref.samples[5].y, runs.explicit.samples[5].y, runs.implicit.samples[5].y))
-- the dragged law (its bound tested on the law at the end-of-step state, the
-- same return mapping for both integrations): the two integrations of it
-- agree as those of Geyer's law do
local dr_e, dr_i = engine("explicit", DT_FINE, "dragged"), engine("implicit", DT_FINE, "dragged")
local slid_d = dr_e.samples[4].x - X0
T.check("dragged: it slides too (10-16 cm)", slid_d > 0.10 and slid_d < 0.16, ("%.4f m"):format(slid_d))
T.check("dragged: implicit and explicit at 15.6 us: x within 0.05 % of the slide of each other",
  worst_d(dr_i, dr_e, "x") < 5e-4 * slid_d, ("%.3g m"):format(worst_d(dr_i, dr_e, "x")))
T.finish()
