-- Tests of the bipedal robot: scenes/robot.lua geometry and mass,
-- the cable springs against a hand calculation, the CPG patterns against a
-- refit of the NMS-3 run the scene records, and a 10 s treadmill run.
package.path = nms.home .. "/scripts/?.lua;" .. package.path
local T = require("nms.test")
local R = require("nms.model.biped_robot")
local D2R = math.pi / 180

local scene = nms.scene("robot")
local rb = scene.robot

-- 1. mass: the robot's segments (the boom's pitch reference excluded) = 2.22 kg (seed)
local m = 0
for _, s in ipairs(scene.segments) do if s.name ~= rb.boom_segment then m = m + s.mass end end
T.near("robot mass 2.22 kg", m, 2.22, 1e-9)
T.check("boom adds < 1 g", (nms.load("robot"):model().mass - m) < 1e-3)

-- 2. leg length and height from the geometry: stand the robot straight
-- (hips and knees 180, ankles 90, feet flat, contact spheres on the ground)
-- and read the hip and the trunk top from the engine
local straight = { hip_l = 180, knee_l = 180, ankle_l = 90, hip_r = 180, knee_r = 180, ankle_r = 90 }
if rb.boom_segment then straight.boom = 180 end
local sim = nms.load("robot", { initial = { root = "foot_l", point = "ball", pos = { 0, rb.contact_radius },
  angle_deg = 0, vx = 0, joints_deg = straight } })
local _, hip_y = sim:point("hat", "hip")
local _, top_y = sim:point("hat", "top")
T.near("leg length hip to sole 0.35 m", hip_y, 0.35, 1e-9)
T.near("height 0.49 m", top_y, 0.49, 1e-9)
T.near("scene.robot.leg_length", rb.leg_length, 0.35, 1e-12)

-- 3. cable springs: ankle 100 deg (12 deg dorsiflexed from the 112 deg
-- engagement), knee 170 deg (10 deg flexed from the 180 deg GAS reference);
-- hand calculation, k r^2 dtheta:
--   SOL: 4500 * 0.013^2 * 12 deg = 0.15925 N m (plantar flexing: + on the ankle)
--   GAS: 1400 * 0.013^2 * (12 - 10) deg = 0.0082565 N m on the ankle, the
--        same with - on the knee (the cable pulls the knee into flexion)
local pose = { hip_l = 180, knee_l = 170, ankle_l = 100, hip_r = 180, knee_r = 180, ankle_r = 90 }
if rb.boom_segment then pose.boom = 180 end
local s2 = nms.load("robot", { initial = { root = "hat", point = "hip", pos = { 0, 1.0 }, angle_deg = 90,
  vx = 0, joints_deg = pose } })
local act = nms.actuation.new(s2, { muscles = false, cables = scene.actuation.cables })
s2:set_actuation(act)
s2:step(1) -- torques come from the start-of-step kinematics (no contact, 1 m up)
local r = 0.013
local sol = 4500 * r * r * 12 * D2R
local gas = 1400 * r * r * 2 * D2R
T.near("ankle torque = SOL + GAS (N m)", s2:joint("ankle_l").torque, sol + gas, 1e-9)
T.near("knee torque = -GAS (N m)", s2:joint("knee_l").torque, -gas, 1e-9)
T.near("right ankle at 90: SOL 22 deg, GAS 22 deg", s2:joint("ankle_r").torque,
  (4500 + 1400) * r * r * 22 * D2R, 1e-9)
T.near("right knee at 180: -GAS 22 deg", s2:joint("knee_r").torque, -1400 * r * r * 22 * D2R, 1e-9)
-- the seed's power formula uses the same moments: P / phi_dot
local eng = R.engagement(scene)
T.near("seed formula moment, GAS taut", R.ankle_power(1, 12 * D2R, 10 * D2R, eng), sol + gas, 1e-12)
T.near("seed formula moment, GAS slack", R.ankle_power(1, 12 * D2R, 15 * D2R, eng), sol, 1e-12)

-- 4. the CPG patterns come from the run the scene records (robot.cpg_fit:
-- NMS-3, gains seed_ref, the human scene's defaults): scripts/fit_robot_cpg.lua with its defaults
-- refits that run; the scene stores the coefficients to 3 decimals, so they
-- agree to 0.0005 deg plus the run's sensitivity to engine changes (if this
-- fails after a change of the walker, refit, paste and re-check the robot walks)
T.check("CPG source is NMS-3 with the seed's gains, no scene overrides",
  rb.cpg_fit.source == "nms3" and rb.cpg_fit.gains == "seed_ref" and rb.cpg_fit.scene_overrides == nil,
  tostring(rb.cpg_fit.source) .. " / " .. tostring(rb.cpg_fit.gains))
local fdir = nms.out_dir .. "/robot_fit"
-- the binary under test (tests/run.sh passes it; build/asan under check-asan)
local bin = nms.params.nms_bin or (nms.home .. "/build/nms")
local frc, fout = T.sh(("%s run %s/scripts/fit_robot_cpg.lua -o %s"):format(bin, nms.home, fdir))
T.check("scripts/fit_robot_cpg.lua exits 0", frc == 0, fout)
local okf, fit = pcall(nms.read_json, fdir .. "/cpg_fit.json")
T.check("cpg_fit.json", okf, tostring(fit))
if okf then
  T.check("scene patterns = the NMS-3 refit within 0.01 deg", fit.scene_max_diff_deg < 0.01, tostring(fit.scene_max_diff_deg))
  T.check("fit over >= 10 steady NMS-3 strides", fit.source:find("mean of 1%d left strides") ~= nil, fit.source)
end

-- 5. a 10 s treadmill run through scripts/robot.lua
local dir = nms.out_dir .. "/robot_run"
local rc, out = T.sh(("%s run %s/scripts/robot.lua -o %s -D duration=10 -D settle=5 -D plots=0"):format(
  bin, nms.home, dir))
T.check("scripts/robot.lua exits 0", rc == 0, out)
local ok, summary = pcall(nms.read_json, dir .. "/summary.json")
T.check("summary.json", ok, tostring(summary))
if ok then
  local mt = summary.metrics
  T.check("walks 10 s", summary.walked == true, tostring(summary.fall_reason))
  T.check("drift trend < 0.1 m per 10 s after the 5 s start-up", math.abs(mt.drift_trend_m_per_10s or 1e9) < 0.1,
    tostring(mt.drift_trend_m_per_10s))
  for _, k in ipairs({ "speed_mps", "froude", "stride_time_s", "ankle_p_max_W_per_kg", "ankle_p_min_W_per_kg",
    "ankle_ppa", "ankle_peak_pct" }) do
    local v = mt[k]
    T.check("finite " .. k, type(v) == "number" and v == v and math.abs(v) < 1e6, tostring(v))
  end
  T.check("ankle PPA > 1", (mt.ankle_ppa or 0) > 1, tostring(mt.ankle_ppa))
  T.check("speed within 0.05 m/s of the belt", math.abs((mt.speed_mps or 0) - 0.55) < 0.05, tostring(mt.speed_mps))
  -- the paper's robot (seed): Pmax 3.0 W/kg, Pmin -1.1 W/kg, PPA 2.7, peak at
  -- 55 % of the stride, Fr 0.09; the bands are the seed's +-10 %. Measured
  -- (scenes/robot.lua at its 62.5 us step, 10 s run, 4 strides after the 5 s
  -- start-up): Pmax 3.00, Pmin -1.07, PPA 2.80, peak 56.9 %, Froude 0.089,
  -- 0.554 m/s, ankle 62.6 .. 135.1 deg (60 s: 2.98, -1.07, 2.78, 57.3 %,
  -- 0.551 m/s). The point before (fitted at 0.5 ms), run at this step, trails
  -- the belt at 0.457 m/s with Pmax 3.44, Pmin -0.88, PPA 3.9 and fails
  -- three of them; the scaling before the ankle re-fit (Pmax 4.15, Pmin
  -- -1.73, PPA 2.40, ankle down to 55.8 deg on its stop) fails four.
  T.check("ankle Pmax 2.7 .. 3.3 W/kg (paper 3.0)",
    mt.ankle_p_max_W_per_kg > 2.7 and mt.ankle_p_max_W_per_kg < 3.3, tostring(mt.ankle_p_max_W_per_kg))
  T.check("ankle Pmin -1.21 .. -0.99 W/kg (paper -1.1)",
    mt.ankle_p_min_W_per_kg > -1.21 and mt.ankle_p_min_W_per_kg < -0.99, tostring(mt.ankle_p_min_W_per_kg))
  T.check("ankle PPA 2.43 .. 2.97 (paper 2.7)", mt.ankle_ppa > 2.43 and mt.ankle_ppa < 2.97, tostring(mt.ankle_ppa))
  T.check("ankle peak 49.5 .. 60.5 % of the stride (paper 55)", mt.ankle_peak_pct > 49.5 and mt.ankle_peak_pct < 60.5,
    tostring(mt.ankle_peak_pct))
  T.check("Froude 0.08 .. 0.10 (paper 0.09)", mt.froude > 0.08 and mt.froude < 0.10, tostring(mt.froude))
  -- the seed's formula counts the springs only: in stance the ankle must
  -- stay off its dorsiflexion stop (60 deg), so that no stop torque carries
  -- load the formula does not see
  T.check("ankle stays above 62 deg (dorsiflexion stop 60)", (mt.ankle_min_deg or 0) > 62, tostring(mt.ankle_min_deg))
  T.check("no time on the dorsiflexion stop", mt.ankle_stop_lo_time_pct == 0, tostring(mt.ankle_stop_lo_time_pct))
  T.near("engine ankle Pmax = the seed formula's within 5 % (no stop torque in stance)",
    mt.engine_ankle_p_max_W_per_kg, mt.ankle_p_max_W_per_kg, 0.05 * mt.ankle_p_max_W_per_kg)
  T.check("summary names the CPG source", tostring(summary.robot.cpg_source):find("NMS%-3") ~= nil,
    tostring(summary.robot.cpg_source))
  T.check("summary carries NMS-3's stride", type(summary.nms3) == "table" and (summary.nms3.strides or 0) >= 10,
    tostring(summary.nms3))
  local okc, cyc = pcall(nms.plot.read_csv, dir .. "/cycle.csv")
  T.check("cycle.csv has NMS-3 columns", okc and cyc.index.nms3_knee_flex_deg ~= nil and cyc.index.nms3_ankle_power_W_per_kg ~= nil)
end

-- 6. step convergence: the same 10 s run with the scene's dt halved (a copy of
-- scenes/robot.lua with only its dt line changed) gives the same gait, the
-- ankle-power numbers within 3 % (measured 10 s: Pmax 3.00 / 2.98, Pmin
-- -1.070 / -1.069, PPA 2.80 / 2.79, peak 56.9 / 56.4 %, 0.554 / 0.552 m/s;
-- the point fitted at 0.5 ms, before, 60 s at 0.5 / 0.25 ms: PPA 2.62 /
-- 3.13, Pmin -1.13 / -0.86)
if ok then
  local f = assert(io.open(nms.home .. "/scenes/robot.lua"))
  local text = f:read("a")
  f:close()
  local half, n = text:gsub("\n  dt = [%d%.e%-]+,", ("\n  dt = %.10g,"):format(scene.dt / 2), 1)
  T.check("scenes/robot.lua has one `  dt = <number>,` line", n == 1)
  local hpath = nms.out_dir .. "/robot_half_dt.lua"
  local hf = assert(io.open(hpath, "w"))
  hf:write(half)
  hf:close()
  local hdir = nms.out_dir .. "/robot_run_half_dt"
  local hrc, hout = T.sh(("%s run %s/scripts/robot.lua -o %s -D scene=%s -D duration=10 -D settle=5 -D plots=0 -D compare=0")
    :format(bin, nms.home, hdir, hpath))
  T.check("scripts/robot.lua at dt/2 exits 0", hrc == 0, hout)
  local hok, hs = pcall(nms.read_json, hdir .. "/summary.json")
  T.check("dt/2 summary.json", hok, tostring(hs))
  if hok then
    T.near("dt/2 run steps half the scene's dt", hs.dt_s, scene.dt / 2, 1e-12)
    T.check("walks 10 s at dt/2", hs.walked == true, tostring(hs.fall_reason))
    local mt, mh = summary.metrics, hs.metrics
    for _, k in ipairs({ "ankle_p_max_W_per_kg", "ankle_p_min_W_per_kg", "ankle_ppa", "ankle_peak_pct", "speed_mps" }) do
      T.rel(k .. " at dt/2 = at dt within 3 %", mh[k], mt[k] or 0, 0.03)
    end
  end
end
T.finish()
