-- The bipedal robot on the treadmill: scenes/robot.lua, CPG-driven
-- hip and knee servos, passive SOL/GAS cable ankles, belt 0.55 m/s, the
-- boom's pitch constraint, the speed-matching rule and the operator's hand at
-- the start (scenes/robot.lua robot.start_hold) of scripts/nms/model/biped_robot.lua.
--   nms run scripts/robot.lua [-D duration=60] [-D frames=0|1] [-D speed_match=1]
--                             [-D tilt_deg=0] [-D settle=5] [-D plots=1] [-D scene=robot|PATH]
--                             [-D compare=1]
-- Writes summary.json (metrics beside the seed's), timeseries.csv,
-- cycle.csv (the robot's mean stride beside NMS-3's, the run its CPG patterns
-- were fitted from: scenes/robot.lua robot.cpg_fit), plots (*.png: the
-- paper's Figure 3 and 4 bottom rows, NMS-3 and the robot over human data),
-- sticks.png (a stick-figure sequence of one stride) and frames/ (frames=1).
-- -D compare=0 skips the NMS-3 source run (cycle.csv, the plots against
-- NMS-3 and summary.nms3): the robot's metrics are the same, for sweeps
-- (scripts/robot_sweep.lua).
package.path = nms.home .. "/scripts/?.lua;" .. package.path
local R = require("nms.model.biped_robot")

local duration = nms.param("duration", 60)
local frames = nms.param("frames", false)
local matching = nms.param("speed_match", true)
local tilt0 = nms.param("tilt_deg", 0)
local settle = nms.param("settle", 5)
local plots = nms.param("plots", true)
local compare = nms.param("compare", true)
local dir = nms.out_dir
nms.mkdir(dir)

local scene_name = nms.param("scene", "robot") -- a variant scene file (path) for sweeps
local scene = nms.scene(scene_name)
local rb = scene.robot
local sim = nms.load(scene)
nms.muscles.attach(sim, { muscles = false })
local belt = scene.ground.belt_speed
local g = scene.gravity
local eng = R.engagement(scene)
local mass = 0
for _, sg in ipairs(scene.segments) do if sg.name ~= rb.boom_segment then mass = mass + sg.mass end end

-- the boom's pitch set point: the speed-matching rule, or a fixed tilt
local sm
if rb.boom_segment then
  sm = R.speed_match(sim, matching and { t_on = settle, bias_deg = tilt0 }
    or { t_on = math.huge, bias_deg = tilt0, lo = tilt0, hi = tilt0 })
end

-- the operator's hand at the start (scenes/robot.lua robot.start_hold)
R.start_hold(sim, rb.start_hold)

-- the seed's ankle power from the cable springs (alpha from the engagement
-- configuration: ankle dorsiflexion below 112 deg, knee flexion below 180 deg)
local function seed_power(side)
  local a = sim:joint("ankle_" .. side)
  local k = sim:joint("knee_" .. side)
  local alpha_A = eng.phiA0 - a.angle
  local alpha_K = eng.phiK0 - k.angle
  return R.ankle_power(a.rate, alpha_A, alpha_K, eng)
end
nms.mkdir(nms.out_dir)
sim:record({ every = math.max(1, math.floor(0.001 / sim:dt() + 0.5)), file = nms.out_dir .. "/timeseries.csv", channels = {
  ankle_power_seed_l_W = function() return seed_power("l") end,
  ankle_power_seed_r_W = function() return seed_power("r") end,
  boom_tilt_deg = function() return sm and sm.tilt_deg or 0 end,
} })

-- poses for the stick figures (every 33.3 ms of simulated time)
local CHAIN = {
  { "hat", "top" }, { "hat", "hip" },
  { "thigh_l", "knee" }, { "shank_l", "ankle" }, { "foot_l", "heel" }, { "foot_l", "ball" },
  { "thigh_r", "knee" }, { "shank_r", "ankle" }, { "foot_r", "heel" }, { "foot_r", "ball" },
}
local poses = {}
local every_pose = math.max(1, math.floor(1 / 30 / sim:dt() + 0.5))
sim:on_step(function(s)
  local p = { t = s:time() }
  for i, c in ipairs(CHAIN) do
    local x, y = s:point(c[1], c[2])
    p[2 * i - 1], p[2 * i] = x, y
  end
  poses[#poses + 1] = p
end, every_pose)
local render_ok = frames and nms.render.record ~= nil
if render_ok then
  nms.render.record(sim, { dir = dir .. "/frames", every_ms = 1000 / 30, follow = true })
end

local c0 = os.clock()
sim:run(duration)
local cpu = os.clock() - c0
local s = sim:series()
local status, reason = sim:status()

-- ---------------------------------------------------------------- metrics
local function stride_stats(col, side, hs)
  local t, p = s.t_s, s[col]
  local acc = { pmax = 0, pmin = 0, peak = 0, trough = 0, ppa = 0, n = 0, T = 0 }
  local j = 1
  for k = 1, #hs - 1 do
    while t[j] < hs[k] do j = j + 1 end
    local i0 = j
    local imax, imin = i0, i0
    local i = i0
    while t[i] <= hs[k + 1] do
      if p[i] > p[imax] then imax = i end
      if p[i] < p[imin] then imin = i end
      i = i + 1
    end
    local T = hs[k + 1] - hs[k]
    acc.n = acc.n + 1
    acc.T = acc.T + T
    acc.pmax = acc.pmax + p[imax] / mass
    acc.pmin = acc.pmin + p[imin] / mass
    acc.peak = acc.peak + 100 * (t[imax] - hs[k]) / T
    acc.trough = acc.trough + 100 * (t[imin] - hs[k]) / T
  end
  for _, key in ipairs({ "pmax", "pmin", "peak", "trough", "T" }) do acc[key] = acc[key] / math.max(acc.n, 1) end
  acc.ppa = math.abs(acc.pmax / acc.pmin) -- |mean Pmax / mean Pmin|
  return acc
end

local metrics = {}
local hs = R.heel_strikes(s, "l", settle)
local n = #s.t_s
if #hs >= 2 then
  local a = stride_stats("ankle_power_seed_l_W", "l", hs)
  local e = stride_stats("ankle_power_l_W", "l", hs)
  metrics.strides = a.n
  metrics.stride_time_s = a.T
  metrics.ankle_p_max_W_per_kg = a.pmax
  metrics.ankle_p_min_W_per_kg = a.pmin
  metrics.ankle_ppa = a.ppa
  metrics.ankle_peak_pct = a.peak
  metrics.ankle_p_min_pct = a.trough -- when Pmin falls (% of the stride): the catapult's loading, or a foot slap
  metrics.engine_ankle_p_max_W_per_kg = e.pmax
  metrics.engine_ankle_p_min_W_per_kg = e.pmin
  metrics.engine_ankle_ppa = e.ppa
  metrics.engine_ankle_peak_pct = e.peak
  -- walking speed over the belt, between the first and last analysed heel strikes
  local function xat(tq) for i = 1, n do if s.t_s[i] >= tq then return s.hat_x_m[i] end end return s.hat_x_m[n] end
  metrics.speed_mps = belt + (xat(hs[#hs]) - xat(hs[1])) / (hs[#hs] - hs[1])
  metrics.froude = metrics.speed_mps ^ 2 / (g * rb.leg_length)
  metrics.toe_off_pct = R.toe_off_pct(s, "l", hs)
end
local worst, slope10 = R.drift(s.t_s, s.hat_x_m, 10, settle)
metrics.drift_max_m_per_10s = worst
metrics.drift_trend_m_per_10s = slope10
local metrics_notes = {}
if slope10 == nil then
  -- a run no longer than the settling time has no samples to fit a trend to:
  -- null with a note, not a NaN that would make the run "diverged"
  metrics.drift_trend_m_per_10s = nms.json.null
  metrics_notes.drift_trend_m_per_10s = ("needs samples after the settling time (-D settle=%g s): the run is %g s"):format(
    settle, sim:time())
end
-- the ankles' travel after the settling time (both legs) and their stops:
-- the seed's formula counts the springs only, so a stop that engages in
-- stance carries ankle torque the formula does not see (engine_ankle_*
-- includes it). The dorsiflexion stop (lo) can only engage in stance; the
-- plantar flexion stop (hi) is where the unloaded foot ends up in swing.
do
  local lo, hi
  for _, j in ipairs(scene.joints) do
    if j.name == "ankle_l" and j.limits_deg then lo, hi = j.limits_deg[1], j.limits_deg[2] end
  end
  local amin, amax, nall, nlo, nhi, tstop = math.huge, -math.huge, 0, 0, 0, 0
  for _, sd in ipairs({ "l", "r" }) do
    local a, lt = s["ankle_angle_" .. sd .. "_deg"], s["ankle_limit_torque_" .. sd .. "_Nm"]
    for i = 1, n do
      if s.t_s[i] >= settle then
        amin, amax = math.min(amin, a[i]), math.max(amax, a[i])
        nall = nall + 1
        if lo and a[i] < lo then nlo = nlo + 1 end
        if hi and a[i] > hi then nhi = nhi + 1 end
        tstop = math.max(tstop, math.abs(lt[i]))
      end
    end
  end
  if nall > 0 then
    metrics.ankle_min_deg, metrics.ankle_max_deg = amin, amax
    metrics.ankle_stop_time_pct = 100 * (nlo + nhi) / nall
    metrics.ankle_stop_lo_time_pct = 100 * nlo / nall
    metrics.ankle_stop_hi_time_pct = 100 * nhi / nall
    metrics.ankle_stop_torque_max_Nm = tstop
  end
end
local worst0 = R.drift(s.t_s, s.hat_x_m, 10, 0)
metrics.drift_max_from_t0_m_per_10s = worst0
metrics.rtf = sim:time() / cpu
metrics.mass_kg = mass

local paper = { ankle_p_max_W_per_kg = 3.0, ankle_p_min_W_per_kg = -1.1, ankle_ppa = 2.7,
  ankle_peak_pct = 55, froude = 0.09, speed_mps = 0.55, stride_time_s = 1.0 }

-- ---------------------------------------------------------------- cycles
-- The robot's mean stride after the settling time beside NMS-3's mean stride
-- in the run its CPG patterns come from (R.source_run(robot.cpg_fit); the
-- strides after its t_min): phase 0 = left heel strike for both.
local cycle_path, nms3 = nil, nil
if #hs >= 2 and compare then
  local cols = { "hip_angle_l_deg", "knee_angle_l_deg", "ankle_angle_l_deg", "ankle_power_seed_l_W", "ankle_power_l_W" }
  local rc = R.phase_average(s, "l", cols, { n = 100, t_min = settle })
  local fit = rb.cpg_fit
  local nsim = R.source_run(fit)
  local ns = nsim:series()
  local nc = R.phase_average(ns, "l", { "hip_angle_l_deg", "knee_angle_l_deg", "ankle_angle_l_deg", "ankle_power_l_W" },
    { n = 100, t_min = fit.t_min_s })
  local nmass = nsim:model().mass
  nms3 = { mass_kg = nmass, stride_time_s = nc.stride_s, strides = nc.strides,
           toe_off_pct = R.toe_off_pct(ns, "l", R.heel_strikes(ns, "l", fit.t_min_s)) }
  local clin = nms.plot and nms.plot.to_clinical or function(j, p)
    return (j == "ankle") and 90 - p or 180 - p end
  cycle_path = dir .. "/cycle.csv"
  local f = nms.output(cycle_path)
  f:write("gait_cycle_pct,hip_angle_l_deg,knee_angle_l_deg,ankle_angle_l_deg,ankle_power_W_per_kg,"
    .. "engine_ankle_power_W_per_kg,robot_hip_flex_deg,robot_knee_flex_deg,robot_ankle_dorsi_deg,"
    .. "nms3_hip_angle_l_deg,nms3_knee_angle_l_deg,nms3_ankle_angle_l_deg,"
    .. "nms3_hip_flex_deg,nms3_knee_flex_deg,nms3_ankle_dorsi_deg,nms3_ankle_power_W_per_kg\n")
  for i = 1, 101 do
    local j = (i - 1) % 100 + 1
    f:write(table.concat({ ("%.1f"):format(i - 1),
      ("%.4f"):format(rc.hip_angle_l_deg[j]), ("%.4f"):format(rc.knee_angle_l_deg[j]),
      ("%.4f"):format(rc.ankle_angle_l_deg[j]),
      ("%.5f"):format(rc.ankle_power_seed_l_W[j] / mass), ("%.5f"):format(rc.ankle_power_l_W[j] / mass),
      ("%.4f"):format(clin("hip", rc.hip_angle_l_deg[j])), ("%.4f"):format(clin("knee", rc.knee_angle_l_deg[j])),
      ("%.4f"):format(clin("ankle", rc.ankle_angle_l_deg[j])),
      ("%.4f"):format(nc.hip_angle_l_deg[j]), ("%.4f"):format(nc.knee_angle_l_deg[j]), ("%.4f"):format(nc.ankle_angle_l_deg[j]),
      ("%.4f"):format(clin("hip", nc.hip_angle_l_deg[j])), ("%.4f"):format(clin("knee", nc.knee_angle_l_deg[j])),
      ("%.4f"):format(clin("ankle", nc.ankle_angle_l_deg[j])), ("%.5f"):format(nc.ankle_power_l_W[j] / nmass),
    }, ","), "\n")
  end
  f:close()
end

-- ---------------------------------------------------------------- plots
-- robot_fig3_kinematics.png / robot_fig4_ankle_power.png: the paper's Figure
-- 3 right column and Figure 4 bottom row (NMS-3 and the robot), drawn as the
-- project's Figures 3 and 4 (E.plot_cycles: the human mean +- SD band of
-- plot.references.falisse, the same as for the NMS figures; dotted: toe-off).
-- The robot's ankle power is the seed's spring formula, in W/kg of 2.22 kg;
-- NMS-3's is its ankle joint power in W/kg of its mass.
local made = {}
if plots and cycle_path and nms.plot then
  local P = nms.plot
  local E = require("nms.paper.figures")
  local c = E.read_cycle(dir)
  local robot_run = { key = "robot", label = "robot (mean stride)", side = "l", toe_off_pct = metrics.toe_off_pct,
    cycle = { gait_cycle_pct = c.gait_cycle_pct, hip_angle_l_deg = c.hip_angle_l_deg, knee_angle_l_deg = c.knee_angle_l_deg,
              ankle_angle_l_deg = c.ankle_angle_l_deg, ankle_power_l_W = c.ankle_power_W_per_kg } }
  local nms3_run = { key = "nms3", label = "NMS-3 (CPG source, mean stride)", side = "l", toe_off_pct = nms3.toe_off_pct,
    cycle = { gait_cycle_pct = c.gait_cycle_pct, hip_angle_l_deg = c.nms3_hip_angle_l_deg,
              knee_angle_l_deg = c.nms3_knee_angle_l_deg, ankle_angle_l_deg = c.nms3_ankle_angle_l_deg,
              ankle_power_l_W = c.nms3_ankle_power_W_per_kg } }
  local figs = {
    { "robot_fig3_kinematics.png", { "hip", "knee", "ankle" }, "Figure 3 (right column): kinematics, NMS-3 and the robot" },
    { "robot_fig4_ankle_power.png", { "ankle_power" }, "Figure 4 (bottom): ankle power, NMS-3 and the robot" },
  }
  for _, fg in ipairs(figs) do
    -- powers are per kg already (mass = 1)
    local ok, err = pcall(E.plot_cycles, { out = dir .. "/" .. fg[1], title = fg[3], runs = { nms3_run, robot_run },
      panels = fg[2], mass = 1, height = #fg[2] == 1 and 380 or nil })
    if ok then made[#made + 1] = fg[1] else print("plot: " .. tostring(err)) end
  end
  local ok, err = pcall(P.gait_cycle, { csv = cycle_path, out = dir .. "/robot_gait_cycle.png", geyer = true,
    columns = { hip = "hip_angle_l_deg", knee = "knee_angle_l_deg", ankle = "ankle_angle_l_deg",
                ankle_power = "ankle_power_W_per_kg" },
    reference = "winter", label = "robot (left, mean stride)", title = "robot vs human data (Winter 2009, mean +- SD)" })
  if ok then made[#made + 1] = "robot_gait_cycle.png" else print("plot: " .. tostring(err)) end
  for _, jn in ipairs({ { "hip", "hip flexion" }, { "knee", "knee flexion" }, { "ankle", "ankle dorsiflexion" } }) do
    local suffix = jn[1] == "ankle" and "_dorsi_deg" or "_flex_deg"
    local ok2, err2 = pcall(P.lines, { csv = cycle_path, out = dir .. "/robot_vs_nms3_" .. jn[1] .. ".png",
      x = "gait_cycle_pct", y = { "robot_" .. jn[1] .. suffix, "nms3_" .. jn[1] .. suffix },
      labels = { "robot", "NMS-3 (CPG source)" }, title = "robot vs NMS-3: " .. jn[2],
      xlabel = "gait cycle (%)", ylabel = jn[2] .. " (deg)" })
    if ok2 then made[#made + 1] = "robot_vs_nms3_" .. jn[1] .. ".png" else print("plot: " .. tostring(err2)) end
  end
  local ok3, err3 = pcall(P.lines, { csv = cycle_path, out = dir .. "/robot_ankle_power.png", x = "gait_cycle_pct",
    y = { "ankle_power_W_per_kg", "engine_ankle_power_W_per_kg", "nms3_ankle_power_W_per_kg" },
    labels = { "robot, seed formula (springs)", "robot, engine torque x rate", "NMS-3" },
    title = "ankle power", xlabel = "gait cycle (%)", ylabel = "W/kg" })
  if ok3 then made[#made + 1] = "robot_ankle_power.png" else print("plot: " .. tostring(err3)) end
end

-- stick-figure sequence of the last complete stride (gnuplot, through
-- nms.plot's helpers)
local function gp_sticks(path, list, spread)
  local plot = nms.plot
  local dat = path .. ".dat"
  local f = nms.output(dat, true)
  for k, p in ipairs(list) do
    local dx = spread and (k - 1) * spread - p[3] or 0
    local segs = { { 1, 2 }, { 2, 3 }, { 3, 4 }, { 4, 5 }, { 5, 6 }, { 6, 4 }, { 2, 7 }, { 7, 8 }, { 8, 9 }, { 9, 10 }, { 10, 8 } }
    for _, sg in ipairs(segs) do
      f:write(("%.4f %.4f %d\n%.4f %.4f %d\n\n"):format(p[2 * sg[1] - 1] + dx, p[2 * sg[1]], sg[1] >= 7 and 1 or 0,
        p[2 * sg[2] - 1] + dx, p[2 * sg[2]], sg[2] >= 7 and 1 or 0))
    end
  end
  f:close()
  local xr = spread and ("[-0.4:%g]"):format(#list * spread) or "[-0.6:0.6]"
  local script = table.concat({ plot.terminal(spread and 1400 or 400, 300), "set size ratio -1", "unset key",
    "set xrange " .. xr, "set yrange [-0.02:0.52]",
    "set title 'robot stick figures, one stride (left leg dark, right red)'",
    ("plot %s using 1:2:($3 == 1 ? 0xc0392b : 0x222222) with lines lw 2 lc rgb variable, 0 with lines lc rgb '#888888'"):format(
      plot.gq(dat)) }, "\n")
  return (pcall(plot.run_gnuplot, path, script, { dat }))
end
if #hs >= 2 then
  local t0, t1 = hs[#hs - 1], hs[#hs]
  local list = {}
  for _, p in ipairs(poses) do if p.t >= t0 and p.t < t1 then list[#list + 1] = p end end
  local pick = {}
  for k = 1, 12 do pick[k] = list[math.floor((k - 1) * #list / 12) + 1] end
  if #list >= 12 and gp_sticks(dir .. "/sticks.png", pick, 0.3) then made[#made + 1] = "sticks.png" end
end
local summary = nms.write_outputs(sim, {
  metrics = metrics,
  paper = paper,
  robot = { mass_kg = mass, leg_length_m = rb.leg_length, height_m = rb.height, belt_speed_mps = belt,
            cpg_freq_hz = rb.cpg_freq, settle_s = settle, speed_match = matching and true or false,
            boom_pitch = rb.boom_segment ~= nil, final_boom_tilt_deg = sm and sm.tilt_deg or 0,
            cpg_source = rb.cpg_fit and rb.cpg_fit.text or nms.json.null },
  nms3 = nms3 or nms.json.null,
  plots = made,
  frames = render_ok and "render" or nms.json.null,
  metrics_notes = next(metrics_notes) and metrics_notes or nil,
}, dir)

print(("robot: %s%s, %.1f s simulated, RTF %.1f, state hash %s"):format(status,
  reason and (" (" .. reason .. ")") or "", sim:time(), metrics.rtf, summary.state_hash))
local rows = { { "metric", "robot", "paper" } }
for _, k in ipairs({ "speed_mps", "froude", "stride_time_s", "ankle_p_max_W_per_kg", "ankle_p_min_W_per_kg",
  "ankle_ppa", "ankle_peak_pct", "ankle_p_min_pct", "engine_ankle_p_max_W_per_kg", "engine_ankle_p_min_W_per_kg", "engine_ankle_ppa",
  "engine_ankle_peak_pct", "toe_off_pct", "ankle_min_deg", "ankle_max_deg", "ankle_stop_time_pct",
  "ankle_stop_lo_time_pct", "ankle_stop_hi_time_pct", "ankle_stop_torque_max_Nm", "drift_max_m_per_10s", "drift_trend_m_per_10s", "drift_max_from_t0_m_per_10s" }) do
  local v = metrics[k]
  rows[#rows + 1] = { k, type(v) == "number" and ("%.3f"):format(v) or "-", paper[k] and tostring(paper[k]) or "" }
end
for _, r in ipairs(rows) do print(("| %-32s | %10s | %6s |"):format(r[1], r[2], r[3])) end
print("outputs in " .. dir .. "/")
