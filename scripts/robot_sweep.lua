-- A sweep of the robot's levers: each point is a variant of scenes/robot.lua
-- with some of its `local NAME = <number>` lines replaced (written to
-- <out>/scenes/), run by scripts/robot.lua (speed matching on, -D compare=0:
-- no NMS-3 run) in a separate process, in parallel (nms.parallel.map).
--   build/nms run scripts/robot_sweep.lua [-D hip_amp=LIST] [-D knee_amp=LIST]
--       [-D hip_shift=LIST] [-D knee_shift=LIST] [-D set="NAME=LIST;NAME=LIST"]
--       [-D oat=0|1] [-D point_file=FILE.csv] [-D duration=20] [-D settle=5]
--       [-D around=0|1] [-D workers=2] [-D base=scenes/robot.lua]
-- LIST: one value, "a,b,c", or "lo:step:hi"; a missing list is the scene's
-- value. The four CPG scalings (HIP_AMP, KNEE_AMP, HIP_SHIFT, KNEE_SHIFT)
-- have their own keys; -D set= names any other line of the scene (ANKLE_X,
-- ANKLE_STOP_LO, PHI_K0, TAU_MAX, ...). Without oat the points are the grid
-- of all lists; -D oat=1 (one at a time, for sensitivities): the base point
-- and each value of each list with every other lever at the base.
-- -D point_file=FILE.csv: the points listed, one a row, under a header of lever
-- names (hip_amp, knee_amp, hip_shift, knee_shift or scene names); a lever
-- not in the header stays at the base (a sample drawn elsewhere).
-- -D around=1: the point given (one value each) and its 8 nearest
-- neighbours on the grid (HIP_AMP +-0.025, KNEE_AMP +-0.05, shifts +-0.5 deg;
-- -D d_amp_hip=, d_amp_knee=, d_shift= change the steps).
-- A point walks when scripts/robot.lua reports no fall for the whole duration
-- and its drift on the belt after the settling time stays below 0.1 m per
-- 10 s: both the worst change of the trunk's 10 s mean position (needs two
-- complete windows: duration >= settle + 20 s) and the least-squares trend.
-- Writes sweep.csv and sweep.json; prints the points that did not fall (least
-- drift first).
local duration = nms.param("duration", 20)
local settle = nms.param("settle", 5)
local around = nms.param("around", false)
local oat = nms.param("oat", false)
local set = nms.param("set", "")
local points = nms.param("point_file", "")
local workers = nms.param("workers", 2)
local base = nms.param("base", nms.home .. "/scenes/robot.lua")
local bin = nms.params.nms_bin or nms.exe
local root = nms.out_dir
nms.mkdir(root)
nms.mkdir(root .. "/scenes")
nms.mkdir(root .. "/runs")

local f = assert(io.open(base))
local text = f:read("a")
f:close()
local rb = nms.scene(base).robot
local KEYS = { { "hip_amp", "HIP_AMP", rb.hip_amp }, { "knee_amp", "KNEE_AMP", rb.knee_amp },
               { "hip_shift", "HIP_SHIFT", rb.hip_shift }, { "knee_shift", "KNEE_SHIFT", rb.knee_shift } }

local EXTRA = {} -- {name, values} of -D set=, in the order given
local function base_value(name)
  local v = text:match("\nlocal " .. name .. " = ([%-%d%.]+)")
  return assert(tonumber(v), "robot_sweep: no line 'local " .. name .. " = <number>' in " .. base)
end

local function list(v, default)
  if v == nil then return { default } end
  if type(v) == "number" then return { v } end
  local lo, st, hi = tostring(v):match("^([%-%d%.]+):([%-%d%.]+):([%-%d%.]+)$")
  local out = {}
  if lo then
    lo, st, hi = tonumber(lo), tonumber(st), tonumber(hi)
    local n = math.floor((hi - lo) / st + 1e-9)
    for i = 0, n do out[#out + 1] = tonumber(("%.6g"):format(lo + i * st)) end
  else
    for x in tostring(v):gmatch("[^,]+") do out[#out + 1] = assert(tonumber(x), "bad list " .. tostring(v)) end
  end
  return out
end

for part in tostring(set):gmatch("[^;]+") do
  local name, l = part:match("^%s*([%w_]+)%s*=%s*(.-)%s*$")
  assert(name, "robot_sweep: -D set: expected NAME=LIST, got " .. part)
  local b = base_value(name)
  EXTRA[#EXTRA + 1] = { name = name, base = b, values = list(l, b) }
end

local prow = {}
if points ~= "" then
  local lines = {}
  for ln in nms.read_file(points):gmatch("[^\r\n]+") do lines[#lines + 1] = ln end
  local head = {}
  for h in lines[1]:gmatch("[^,]+") do head[#head + 1] = h:match("^%s*(.-)%s*$") end
  local cpg = {}
  for _, k in ipairs(KEYS) do cpg[k[1]] = true end
  for _, h in ipairs(head) do
    if not cpg[h] then
      local known = false
      for _, e in ipairs(EXTRA) do known = known or e.name == h end
      if not known then EXTRA[#EXTRA + 1] = { name = h, base = base_value(h), values = { base_value(h) } } end
    end
  end
  for i = 2, #lines do
    local r, j = {}, 0
    for v in lines[i]:gmatch("[^,]+") do j = j + 1; r[head[j]] = assert(tonumber(v), points .. ": bad number " .. v) end
    prow[#prow + 1] = r
  end
end

local items = {}
local function add(p)
  local id = ("ha%.3f_ka%.3f_hs%.2f_ks%.2f"):format(p.hip_amp, p.knee_amp, p.hip_shift, p.knee_shift)
  p.extra = p.extra or {}
  for _, e in ipairs(EXTRA) do
    p.extra[e.name] = p.extra[e.name] or e.base
    id = id .. ("_%s%.6g"):format(e.name, p.extra[e.name])
  end
  p.id = id
  items[#items + 1] = p
end
if #prow > 0 then
  for _, r in ipairs(prow) do
    local p = { extra = {} }
    for _, k in ipairs(KEYS) do p[k[1]] = r[k[1]] or k[3] end
    for _, e in ipairs(EXTRA) do p.extra[e.name] = r[e.name] or e.base end
    add(p)
  end
elseif oat then
  local c = {}
  for _, k in ipairs(KEYS) do c[k[1]] = k[3] end
  local function centre()
    return { hip_amp = c.hip_amp, knee_amp = c.knee_amp, hip_shift = c.hip_shift, knee_shift = c.knee_shift, extra = {} }
  end
  local p0 = centre()
  p0.centre = true
  add(p0)
  for _, k in ipairs(KEYS) do
    if nms.params[k[1]] ~= nil then
      for _, v in ipairs(list(nms.params[k[1]], k[3])) do
        if v ~= k[3] then local p = centre(); p[k[1]] = v; p.lever = k[2]; add(p) end
      end
    end
  end
  for _, e in ipairs(EXTRA) do
    for _, v in ipairs(e.values) do
      if v ~= e.base then local p = centre(); p.extra[e.name] = v; p.lever = e.name; add(p) end
    end
  end
elseif around then
  local c = {}
  for _, k in ipairs(KEYS) do c[k[1]] = list(nms.params[k[1]], k[3])[1] end
  local d = { hip_amp = nms.param("d_amp_hip", 0.025), knee_amp = nms.param("d_amp_knee", 0.05),
              hip_shift = nms.param("d_shift", 0.5), knee_shift = nms.param("d_shift", 0.5) }
  add({ hip_amp = c.hip_amp, knee_amp = c.knee_amp, hip_shift = c.hip_shift, knee_shift = c.knee_shift, centre = true })
  for _, k in ipairs(KEYS) do
    for _, sgn in ipairs({ -1, 1 }) do
      local p = { hip_amp = c.hip_amp, knee_amp = c.knee_amp, hip_shift = c.hip_shift, knee_shift = c.knee_shift }
      p[k[1]] = tonumber(("%.6g"):format(p[k[1]] + sgn * d[k[1]]))
      add(p)
    end
  end
else
  local L = {}
  for _, k in ipairs(KEYS) do L[k[1]] = list(nms.params[k[1]], k[3]) end
  for _, ha in ipairs(L.hip_amp) do
    for _, ka in ipairs(L.knee_amp) do
      for _, hs in ipairs(L.hip_shift) do
        for _, ks in ipairs(L.knee_shift) do
          -- the grid of the extra levers under each CPG point
          local function rec(i, extra)
            if i > #EXTRA then
              local e = {}
              for kk, vv in pairs(extra) do e[kk] = vv end
              add({ hip_amp = ha, knee_amp = ka, hip_shift = hs, knee_shift = ks, extra = e })
              return
            end
            for _, v in ipairs(EXTRA[i].values) do extra[EXTRA[i].name] = v; rec(i + 1, extra) end
          end
          rec(1, {})
        end
      end
    end
  end
end

-- the variant scene of a point: the four scaling lines of the base replaced
local function variant(p)
  local s = text
  for _, k in ipairs(KEYS) do
    local n
    s, n = s:gsub("\nlocal " .. k[2] .. " = [%-%d%.]+", ("\nlocal %s = %.6g"):format(k[2], p[k[1]]), 1)
    assert(n == 1, "robot_sweep: no line 'local " .. k[2] .. " = <number>' in " .. base)
  end
  for name, v in pairs(p.extra or {}) do
    local n
    s, n = s:gsub("\nlocal " .. name .. " = [%-%d%.]+", ("\nlocal %s = %.6g"):format(name, v), 1)
    assert(n == 1, "robot_sweep: no line 'local " .. name .. " = <number>' in " .. base)
  end
  local path = ("%s/scenes/%s.lua"):format(root, p.id)
  nms.write_file(path, s)
  return path
end

local MET = { "speed_mps", "froude", "stride_time_s", "ankle_p_max_W_per_kg", "ankle_p_min_W_per_kg", "ankle_ppa",
  "ankle_peak_pct", "ankle_p_min_pct", "toe_off_pct", "ankle_min_deg", "ankle_max_deg", "ankle_stop_time_pct", "ankle_stop_lo_time_pct",
  "ankle_stop_hi_time_pct", "ankle_stop_torque_max_Nm",
  "drift_max_m_per_10s", "drift_trend_m_per_10s" }
local function one(p)
  local path = variant(p)
  local dir = ("%s/runs/%s"):format(root, p.id)
  local cmd = ("%s run %s/scripts/robot.lua -o %s -D scene=%s -D duration=%g -D settle=%g -D plots=0 -D compare=0 >/dev/null 2>&1")
    :format(bin, nms.home, dir, path, duration, settle)
  os.execute(cmd)
  local ok, s = pcall(nms.read_json, dir .. "/summary.json")
  if not ok then return { error = tostring(s) } end
  local m = {}
  for _, k in ipairs(MET) do m[k] = type(s.metrics[k]) == "number" and s.metrics[k] or nil end
  local walked = s.walked == true
  local drift_ok = walked and m.drift_max_m_per_10s ~= nil and m.drift_max_m_per_10s < 0.1
    and m.drift_trend_m_per_10s ~= nil and math.abs(m.drift_trend_m_per_10s) < 0.1
  return { walked = walked, walks = drift_ok, fall_time_s = type(s.fall_time_s) == "number" and s.fall_time_s or nil,
    fall_reason = type(s.fall_reason) == "string" and s.fall_reason or nil, metrics = m,
    boom_tilt_deg = s.robot and s.robot.final_boom_tilt_deg, state_hash = s.state_hash }
end

print(("robot_sweep: %d points, %g s each (settle %g s), %d workers, base %s"):format(#items, duration, settle, workers, base))
local res, errs = nms.parallel.map(one, items, { workers = workers, timeout_s = 120 + 5 * duration })

local rows, nwalk, nfell, nstop = {}, 0, 0, 0
local enames = {}
for _, e in ipairs(EXTRA) do enames[#enames + 1] = e.name end
local csv = { "hip_amp,knee_amp,hip_shift,knee_shift," .. (#enames > 0 and table.concat(enames, ",") .. "," or "")
  .. "walks,walked,fall_time_s," .. table.concat(MET, ",") }
for i, p in ipairs(items) do
  local r = res[i]
  if type(r) ~= "table" or r.error then r = { error = tostring(type(r) == "table" and r.error or errs[i]) } end
  r.point = p
  rows[#rows + 1] = r
  if r.walks then nwalk = nwalk + 1 elseif r.walked then nstop = nstop + 1 else nfell = nfell + 1 end
  local c = { p.hip_amp, p.knee_amp, p.hip_shift, p.knee_shift }
  for _, e in ipairs(EXTRA) do c[#c + 1] = p.extra[e.name] end
  c[#c + 1] = r.walks and 1 or 0
  c[#c + 1] = r.walked and 1 or 0
  c[#c + 1] = r.fall_time_s and ("%.3f"):format(r.fall_time_s) or ""
  for _, k in ipairs(MET) do local v = r.metrics and r.metrics[k]; c[#c + 1] = v and ("%.5g"):format(v) or "" end
  csv[#csv + 1] = table.concat(c, ",")
end
nms.write_file(root .. "/sweep.csv", table.concat(csv, "\n") .. "\n")
nms.write_json(root .. "/sweep.json", { duration_s = duration, settle_s = settle, base = base, points = rows })

local function fmt(v, f) return type(v) == "number" and f:format(v) or "-" end
print(("%d points: %d walk (no fall, drift < 0.1 m per 10 s), %d stand but drift, %d fall"):format(#items, nwalk, nstop, nfell))
local walkers = {}
for _, r in ipairs(rows) do if r.walked then walkers[#walkers + 1] = r end end
local function dscore(r) return math.max(r.metrics.drift_max_m_per_10s or 9, math.abs(r.metrics.drift_trend_m_per_10s or 9)) end
table.sort(walkers, function(a, b) return dscore(a) < dscore(b) end)
-- one table row per point that did not fall: least drift first, or in the
-- order run (oat: base, then lever by lever)
local eh = #enames > 0 and (" " .. table.concat(enames, " | ") .. " |") or ""
print("| HIP_AMP | KNEE_AMP | HIP_SHIFT | KNEE_SHIFT |" .. eh
  .. " walks | v | Fr | T | Pmax | Pmin | PPA | peak | ankle min..max | stop % | drift | trend | tilt |")
if oat then walkers = {}; for _, r in ipairs(rows) do if r.walked then walkers[#walkers + 1] = r end end end
for _, r in ipairs(walkers) do
  local p, m = r.point, r.metrics
  local ev = ""
  for _, e in ipairs(EXTRA) do ev = ev .. (" %.6g |"):format(p.extra[e.name]) end
  print(("| %.3f | %.3f | %.2f | %.2f |%s %s | %s | %s | %s | %s | %s | %s | %s | %s..%s | %s | %s | %s | %s |"):format(p.hip_amp,
    p.knee_amp, p.hip_shift, p.knee_shift, ev, r.walks and "yes" or "drift", fmt(m.speed_mps, "%.3f"), fmt(m.froude, "%.3f"),
    fmt(m.stride_time_s, "%.3f"), fmt(m.ankle_p_max_W_per_kg, "%.2f"), fmt(m.ankle_p_min_W_per_kg, "%.2f"),
    fmt(m.ankle_ppa, "%.2f"), fmt(m.ankle_peak_pct, "%.1f"), fmt(m.ankle_min_deg, "%.1f"), fmt(m.ankle_max_deg, "%.1f"),
    fmt(m.ankle_stop_time_pct, "%.1f"), fmt(m.drift_max_m_per_10s, "%.3f"),
    fmt(m.drift_trend_m_per_10s, "%.3f"), fmt(r.boom_tilt_deg, "%.2f")))
end
if around then
  local c = rows[1]
  local nn = 0
  for i = 2, #rows do if rows[i].walks then nn = nn + 1 end end
  print(("centre %s: %s; %d of %d neighbours walk"):format(c.point.id, c.walks and "walks" or "does not walk", nn, #rows - 1))
  for i = 2, #rows do
    local r = rows[i]
    print(("  %s: %s"):format(r.point.id, r.walks and "walks" or (r.walked and ("drift %s"):format(fmt(r.metrics.drift_max_m_per_10s, "%.3f"))
      or ("falls at %s s (%s)"):format(fmt(r.fall_time_s, "%.2f"), tostring(r.fall_reason or r.error)))))
  end
end
print("outputs in " .. root .. "/")
-- a point that could not be run (an error, a crash, a timeout) is not a
-- result: exit 1 naming it, after the outputs are written
local perr, pnames = {}, {}
for i, r in ipairs(rows) do perr[i], pnames[i] = r.error, r.point.id end
nms.fail_parts("robot_sweep", perr, #rows, pnames)
