-- A variable-step reference run of NMS-ref and what it changes in the
-- sixth step: Geyer's friction with the explicit ground law under an
-- adaptive, error-controlled step (numerics.adaptive, RelTol 1e-3 and
-- AbsTol 1e-4 as the seed's Simulink ode15s runs), against fixed steps of
-- the same law and the implicit default at 0.125 ms (docs/NUMERICS.md "A
-- variable-step reference run").
--
--   nms run scripts/adaptive_ref.lua [-D duration=10] [-D only=1,2,...]
--     [-D table=1 (only print the table of the runs in the output folder)]
--
-- Each run writes run_<i>.json into the output folder (out/adaptive_ref/),
-- so runs can be split over processes (-D only=) and the table printed from
-- the folder (-D table=1); the table goes to adaptive_ref.md too.
local W = nms.walker
local duration = nms.param("duration", 10)
local TICK = 0.000125 / 1024 -- the adaptive grid: h = TICK 2^k, k = 0 ... 9
local EXPLICIT = { ground = { integration = "explicit" } }

local function adaptive(rtol, atol, integration, h_max)
  return { ground = { integration = integration or "explicit" },
    numerics = { adaptive = { rtol = rtol, atol = atol, h_max = h_max or TICK * 512 } } }
end

local RUNS = {
  { name = "implicit 125 us", dt = 1.25e-4, over = {} },
  { name = "explicit 15.6 us", dt = 1.5625e-5, over = EXPLICIT },
  { name = "explicit 7.8 us", dt = 7.8125e-6, over = EXPLICIT },
  { name = "explicit 3.9 us", dt = 3.90625e-6, over = EXPLICIT },
  { name = "explicit 1.95 us", dt = 1.953125e-6, over = EXPLICIT },
  { name = "adaptive 1e-3/1e-4", dt = TICK, over = adaptive(1e-3, 1e-4), adaptive = true },
  { name = "adaptive 1e-4/1e-5", dt = TICK, over = adaptive(1e-4, 1e-5), adaptive = true },
  { name = "implicit 15.6 us", dt = 1.5625e-5, over = {} },
  { name = "implicit 3.9 us", dt = 3.90625e-6, over = {} },
  { name = "adaptive implicit 1e-3/1e-4", dt = TICK, over = adaptive(1e-3, 1e-4, "implicit", TICK * 1024), adaptive = true },
}
local KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa" }

-- touch-downs of any contact point (rising edges of the recorded flags)
local function touchdowns(s)
  local out = {}
  for _, c in ipairs({ "contact_heel_l", "contact_ball_l", "contact_heel_r", "contact_ball_r" }) do
    local f = s[c]
    for i = 2, #f do if f[i] > 0.5 and f[i - 1] <= 0.5 then out[#out + 1] = s.t_s[i] end end
  end
  table.sort(out)
  return out
end

-- where the step is small: the accepted steps (t at their end, h) inside a
-- window from 2 ms before to 10 ms after a touch-down, and the others
local function step_places(log_t, log_h, tds)
  local inw = { n = 0, min = math.huge, time = 0, shrinks = 0 }
  local out = { n = 0, min = math.huge, time = 0, shrinks = 0 }
  local j = 1
  for i = 1, #log_t do
    local t, h = log_t[i], log_h[i]
    while j <= #tds and tds[j] + 0.010 < t do j = j + 1 end
    local w = (j <= #tds and t >= tds[j] - 0.002) and inw or out
    w.n, w.time = w.n + 1, w.time + 2 * h
    if h < w.min then w.min = h end
    if i > 1 and h < log_h[i - 1] then w.shrinks = w.shrinks + 1 end
  end
  inw.mean = inw.n > 0 and inw.time / (2 * inw.n) or 0
  out.mean = out.n > 0 and out.time / (2 * out.n) or 0
  return { touchdown = inw, elsewhere = out }
end

-- the accepted steps by how many of the four foot points touch the ground
-- (at the recorded row at or after the step's end): n, mean and smallest h
local function by_points(log_t, log_h, s)
  local cols = { s.contact_heel_l, s.contact_ball_l, s.contact_heel_r, s.contact_ball_r }
  local out = {}
  for k = 0, 4 do out[k + 1] = { points = k, n = 0, time = 0, min = math.huge } end
  local j = 1
  for i = 1, #log_t do
    while j < #s.t_s and s.t_s[j] < log_t[i] - 1e-12 do j = j + 1 end
    local k = 0
    for _, c in ipairs(cols) do if c[j] > 0.5 then k = k + 1 end end
    local b = out[k + 1]
    b.n, b.time, b.min = b.n + 1, b.time + 2 * log_h[i], math.min(b.min, log_h[i])
  end
  for _, b in ipairs(out) do b.mean = b.n > 0 and b.time / (2 * b.n) or 0 end
  return out
end

local function run(i)
  local r = RUNS[i]
  local over = nms.merge({}, r.over)
  local sim = W.build({ gains = W.DEFAULT_GAINS, dt = r.dt, scene_overrides = over })
  W.record(sim)
  local log_t, log_h = {}, {}
  if r.adaptive then
    -- before each accepted step: the one before it (its end and its h)
    sim:on_step(function(s)
      local n = #log_t + 1
      log_t[n], log_h[n] = s:time(), s:step_size()
    end, 1)
  end
  local c0 = nms.core.cpu_time()
  sim:run(duration)
  local cpu = nms.core.cpu_time() - c0
  local m = W.measure(sim, { step = 6 })
  local out = { name = r.name, dt = r.dt, status = (sim:status()), time = sim:time(), cpu_s = cpu,
    steps = sim:steps(), step6 = {} }
  for _, k in ipairs(KEYS) do out.step6[k] = m and m[k] end
  -- the other strides of the 10 s: is the run on the same gait before and after step 6?
  out.by_step = {}
  for k = 3, 9 do
    local mk = W.measure(sim, { step = k })
    out.by_step[k - 2] = { step = k, e_pos = mk and mk.ankle_e_pos_J, stride = mk and mk.stride_time_s }
  end
  if r.adaptive then
    local st = sim:stats().adaptive
    table.remove(log_t, 1)
    table.remove(log_h, 1)
    local hist = {}
    for k, n in ipairs(st.accepted_at) do hist[#hist + 1] = { h_us = TICK * 2 ^ (k - 1) * 1e6, steps = n } end
    local hmin, hmax = math.huge, 0
    for k, n in ipairs(st.accepted_at) do
      if n > 0 then
        hmin = math.min(hmin, TICK * 2 ^ (k - 1))
        hmax = math.max(hmax, TICK * 2 ^ (k - 1))
      end
    end
    out.adaptive = { accepted = st.accepted, rejected = st.rejected, forced = st.forced,
      rejected_touchdown = st.rejected_touchdown, rejected_switch = st.rejected_switch,
      single = st.single, physics_steps = st.physics_steps, max_err = st.max_err,
      h_min_used = hmin, h_max_used = hmax, mean_h = duration / (2 * st.accepted), histogram = hist,
      places = step_places(log_t, log_h, touchdowns(sim:series())),
      by_points = by_points(log_t, log_h, sim:series()) }
  end
  nms.write_json(("%s/run_%d.json"):format(nms.out_dir, i), out)
  print(("%-20s %s at %.2f s, %.1f s CPU"):format(r.name, out.status, out.time, cpu))
  return out
end

local function fmt(v)
  if type(v) ~= "number" then return "-" end
  if math.abs(v) >= 100 then return ("%.1f"):format(v) end
  if math.abs(v) >= 10 then return ("%.2f"):format(v) end
  return ("%.4f"):format(v)
end

-- the table of the runs found in the output folder, as markdown
local function table_md()
  local have = {}
  for i = 1, #RUNS do
    local f = io.open(("%s/run_%d.json"):format(nms.out_dir, i), "r")
    if f then
      have[#have + 1] = nms.json.decode(f:read("a"))
      f:close()
    end
  end
  local L = {}
  local head, rule = { "sixth step" }, { "---" }
  for _, r in ipairs(have) do head[#head + 1], rule[#rule + 1] = r.name, "---:" end
  L[#L + 1] = "| " .. table.concat(head, " | ") .. " |"
  L[#L + 1] = "|" .. table.concat(rule, "|") .. "|"
  for _, k in ipairs(KEYS) do
    local row = { k }
    for _, r in ipairs(have) do row[#row + 1] = fmt(r.step6[k]) end
    L[#L + 1] = "| " .. table.concat(row, " | ") .. " |"
  end
  local row, srow = { "CPU s (" .. duration .. " s)" }, { "physics steps" }
  for _, r in ipairs(have) do
    row[#row + 1] = ("%.1f"):format(r.cpu_s)
    srow[#srow + 1] = ("%d"):format(r.adaptive and r.adaptive.physics_steps or r.steps)
  end
  L[#L + 1] = "| " .. table.concat(row, " | ") .. " |"
  L[#L + 1] = "| " .. table.concat(srow, " | ") .. " |"
  L[#L + 1] = ""
  L[#L + 1] = "| dE+ J (stride s) of step | " .. table.concat(head, " | ", 2) .. " |"
  L[#L + 1] = "|" .. table.concat(rule, "|") .. "|"
  for k = 3, 9 do
    local r = { tostring(k) }
    for _, run in ipairs(have) do
      local b = run.by_step and run.by_step[k - 2]
      r[#r + 1] = (b and b.e_pos) and ("%.2f (%.3f)"):format(b.e_pos, b.stride) or "-"
    end
    L[#L + 1] = "| " .. table.concat(r, " | ") .. " |"
  end
  for _, r in ipairs(have) do
    local a = r.adaptive
    if a then
      L[#L + 1] = ""
      L[#L + 1] = ("%s: %d accepted steps (%d rejected: %d with a touch-down, %d whose two solutions ended in other contact modes; %d forced at h_min), %d physics steps, h %.3g-%.3g us, mean %.3g us, largest accepted error %.3f"):format(
        r.name, a.accepted, a.rejected, a.rejected_touchdown, a.rejected_switch, a.forced, a.physics_steps,
        a.h_min_used * 1e6, a.h_max_used * 1e6, a.mean_h * 1e6, a.max_err)
      local parts = {}
      for _, b in ipairs(a.histogram) do
        if b.steps > 0 then parts[#parts + 1] = ("%.3g us: %d"):format(b.h_us, b.steps) end
      end
      L[#L + 1] = "  steps by h: " .. table.concat(parts, ", ")
      for _, w in ipairs({ "touchdown", "elsewhere" }) do
        local p = a.places[w]
        L[#L + 1] = ("  %s: %d steps over %.3f s, mean h %.3g us, smallest %.3g us, %d shrinks"):format(
          w == "touchdown" and "from 2 ms before to 10 ms after a touch-down" or "elsewhere", p.n, p.time,
          p.mean * 1e6, p.min * 1e6, p.shrinks)
      end
      local parts = {}
      for _, b in ipairs(a.by_points or {}) do
        if b.n > 0 then
          parts[#parts + 1] = ("%d: %.3f s, mean h %.3g us, smallest %.3g us"):format(b.points, b.time, b.mean * 1e6, b.min * 1e6)
        end
      end
      if #parts > 0 then L[#L + 1] = "  by foot points on the ground: " .. table.concat(parts, "; ") end
    end
  end
  return table.concat(L, "\n")
end

nms.mkdir(nms.out_dir)
if not nms.param("table", false) then
  local only = nms.param("only", nil)
  if only then
    for x in tostring(only):gmatch("[^,]+") do run(assert(tonumber(x), "-D only: run numbers")) end
  else
    for i = 1, #RUNS do run(i) end
  end
end
local md = table_md()
print(md)
nms.write_file(nms.out_dir .. "/adaptive_ref.md", md .. "\n")
