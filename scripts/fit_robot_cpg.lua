-- Fits the robot's CPG patterns (scenes/robot.lua cpg): Fourier coefficients of the
-- hip and knee angle over one stride of a human NMS run, phase 0 = left heel
-- strike, averaged over the complete left strides after t_min.
--   nms run scripts/fit_robot_cpg.lua [-D source=nms3|nms_ref] [-D gains=NAME]
--       [-D duration=S] [-D t_min=S] [-D harmonics=6] [-D integration=implicit|explicit] [-D dt=S]
-- Defaults: the run recorded in scenes/robot.lua (robot.cpg_fit: NMS-3, gains
-- seed_ref, scenes/human.lua at its defaults, 30 s, strides after 10 s, 6
-- harmonics), so a plain run
-- reproduces the scene's coefficients and prints how far they are from them.
-- -D source=nms_ref defaults to gains seed_ref, 10 s, t_min 3 (the robot's
-- first patterns). NMS-3: the paper's springs replace GAS and SOL after the
-- third step (scripts/nms3.lua); a t_min well after that (10 s) analyses the
-- steady strides only (a 10 s run with t_min 5 has just 2 left strides).
-- Writes cpg_fit.lua (the coefficients to paste into scenes/robot.lua),
-- cpg_fit.json, cpg_fit.csv (the human cycle and the fitted series) and
-- prints them.
-- The robot scaling (amplitude factor, offset shifts) is NOT applied here:
-- the coefficients are the human's, in degrees of Geyer angles; the scene's
-- cpg.outputs[i].amp scales the harmonic part, offset_deg is set there.
package.path = nms.home .. "/scripts/?.lua;" .. package.path
local R = require("nms.model.biped_robot")

local rec = nms.scene("robot").robot.cpg_fit
local source = nms.param("source", rec.source)
local d = source == rec.source and rec or { gains = "seed_ref", duration_s = 10, t_min_s = 3, harmonics = 6 }
local K = nms.param("harmonics", d.harmonics)
local duration = nms.param("duration", d.duration_s)
local t_min = nms.param("t_min", d.t_min_s)
local gains = nms.param("gains", d.gains)

-- -D integration / -D dt: the human run at another step (the recorded
-- run's own scene_overrides otherwise; -D integration=explicit -D
-- dt=0.0000078125 is the converged step)
local over = nms.walker.overrides({ scene_overrides = d.scene_overrides, dt = nms.params.dt })
local sim = R.source_run({ source = source, gains = gains, duration_s = duration, scene_overrides = over })
local s = sim:series()
local cols = { "hip_angle_l_deg", "knee_angle_l_deg", "ankle_angle_l_deg" }
local avg = R.phase_average(s, "l", cols, { n = 200, t_min = t_min })

local fit = { source = ("%s (gains %s), %g s run, mean of %d left strides after %g s, stride %.3f s"):format(
  source, gains, duration, avg.strides, t_min, avg.stride_s), harmonics = K, scene_overrides = over }
local lines = { "-- " .. fit.source, "-- phase 0 = left heel strike; degrees of Geyer angles" }
for _, c in ipairs({ "hip", "knee", "ankle" }) do
  local y = avg[c .. "_angle_l_deg"]
  local a0, a, b = R.fourier(y, K)
  local rms = 0
  for i = 1, #y do rms = rms + (R.eval_fourier(a0, a, b, avg.theta[i]) - y[i]) ^ 2 end
  rms = math.sqrt(rms / #y)
  fit[c] = { offset_deg = a0, a = a, b = b, rms_deg = rms }
  local fa, fb = {}, {}
  for k = 1, K do fa[k], fb[k] = ("%.3f"):format(a[k]), ("%.3f"):format(b[k]) end
  lines[#lines + 1] = ("%s = { offset_deg = %.3f, a = { %s }, b = { %s } }, -- fit rms %.3f deg"):format(
    c, a0, table.concat(fa, ", "), table.concat(fb, ", "), rms)
end
-- how far the scene's stored patterns are from this fit (deg, max over coefficients)
local rb = nms.scene("robot").robot
local same = source == rec.source and gains == rec.gains and duration == rec.duration_s and t_min == rec.t_min_s
  and nms.params.dt == nil and nms.params.integration == nil
local dmax = 0
for _, c in ipairs({ "hip", "knee" }) do
  dmax = math.max(dmax, math.abs(rb[c].offset_deg - fit[c].offset_deg))
  for k = 1, math.max(#rb[c].a, K) do
    dmax = math.max(dmax, math.abs((rb[c].a[k] or 0) - (fit[c].a[k] or 0)), math.abs((rb[c].b[k] or 0) - (fit[c].b[k] or 0)))
  end
end
fit.scene_max_diff_deg = dmax
lines[#lines + 1] = ("-- scenes/robot.lua hip/knee patterns differ from this fit by at most %.4f deg%s"):format(dmax,
  same and " (the scene's recorded run)" or " (not the scene's recorded run)")
local text = table.concat(lines, "\n") .. "\n"
io.write(text)
nms.mkdir(nms.out_dir)
nms.write_file(nms.out_dir .. "/cpg_fit.lua", text)
nms.write_json(nms.out_dir .. "/cpg_fit.json", fit)
-- the human cycle beside the fit, for the plots of scripts/robot.lua
local f = nms.output(nms.out_dir .. "/cpg_fit.csv")
f:write("gait_cycle_pct,hip_nms_deg,knee_nms_deg,ankle_nms_deg,hip_fit_deg,knee_fit_deg,ankle_fit_deg\n")
for i = 1, #avg.theta + 1 do
  local j = (i - 1) % #avg.theta + 1
  local th = 2 * math.pi * (i - 1) / #avg.theta
  local row = { ("%.3f"):format(100 * (i - 1) / #avg.theta) }
  for _, c in ipairs({ "hip", "knee", "ankle" }) do row[#row + 1] = ("%.4f"):format(avg[c .. "_angle_l_deg"][j]) end
  for _, c in ipairs({ "hip", "knee", "ankle" }) do
    row[#row + 1] = ("%.4f"):format(R.eval_fourier(fit[c].offset_deg, fit[c].a, fit[c].b, th))
  end
  f:write(table.concat(row, ","), "\n")
end
f:close()
print("outputs in " .. nms.out_dir .. "/")
