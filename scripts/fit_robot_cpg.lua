-- Fits the robot's CPG patterns (issue 8 item 2): Fourier coefficients of the
-- hip and knee angle over one stride of a human NMS run, phase 0 = left heel
-- strike, averaged over the complete left strides after t_min.
--   nms run scripts/fit_robot_cpg.lua [-D source=nms_ref] [-D duration=10]
--       [-D harmonics=6] [-D t_min=3] [-D gains=seed_ref]
-- Source: NMS-ref (default) or NMS-3 (-D source=nms3, with -D gains= a set
-- that carries NMS-3, e.g. nms_ref_robust; use -D t_min=5 so the strides
-- analysed come after the springs took over).
-- Writes cpg_fit.lua (the outputs table to paste into scenes/robot.lua),
-- cpg_fit.csv (the human cycle and the fitted series) and prints both.
-- The robot scaling (amplitude factor, offset shifts) is NOT applied here:
-- the coefficients are the human's, in degrees of Geyer angles; the scene's
-- cpg.outputs[i].amp scales the harmonic part, offset_deg is set there.
package.path = nms.home .. "/scripts/?.lua;" .. package.path
local R = require("nms.robot")

local K = nms.param("harmonics", 6)
local duration = nms.param("duration", 10)
local t_min = nms.param("t_min", 3)
local gains = nms.param("gains", "seed_ref")
local source = nms.param("source", "nms_ref")

-- source nms3: both springs replace GAS and SOL after the third step (the paper's springs)
local muscles = nil
if source == "nms3" then
  muscles = { GAS = nms.muscles.spring("GAS"), SOL = nms.muscles.spring("SOL") }
elseif source ~= "nms_ref" then
  error("-D source=" .. tostring(source) .. ": must be nms_ref or nms3")
end
local sim = nms.walker_lua.build({ gains = gains, muscles = muscles })
nms.walker_lua.record(sim)
sim:run(duration)
local status = sim:status()
if status ~= "running" then error("the source run fell: " .. tostring(status)) end
local s = sim:series()
local cols = { "hip_angle_l_deg", "knee_angle_l_deg", "ankle_angle_l_deg" }
local avg = R.phase_average(s, "l", cols, { n = 200, t_min = t_min })

local fit = { source = ("%s (gains %s), %g s run, mean of %d left strides after %g s, stride %.3f s"):format(
  source, gains, duration, avg.strides, t_min, avg.stride_s), harmonics = K }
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
local text = table.concat(lines, "\n") .. "\n"
io.write(text)
nms.mkdir(nms.out_dir)
nms.write_file(nms.out_dir .. "/cpg_fit.lua", text)
nms.write_json(nms.out_dir .. "/cpg_fit.json", fit)
-- the human cycle beside the fit, for the plots of scripts/robot.lua
local f = assert(io.open(nms.out_dir .. "/cpg_fit.csv", "w"))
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
