-- The paper's spring fit from our own NMS-ref (Methods, "Muscle-Tendon-Unit
-- Replacement"): on the stance-phase force-length curves of GAS and SOL take
-- the MTU length at minimum and maximum force of the ascending slope, fit a
-- line, round the stiffness up to the next full 10 N/mm (gait.spring_fit).
-- Done on the analysed stride (the sixth step, as the paper) and on a steady
-- stride (step 14; the ref is still speeding up at step 6). springs=fit in
-- the other scripts uses the steady one: k rounded, l0 = the line's zero.
--   build/nms run scripts/spring_fit.lua [-D gains=seed_ref] [-D step=6]
--       [-D steady_step=14] [-D duration=10] [-D dt=0.000125]
-- writes out/spring_fit/springs.json (and summary.json)
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local R = require("nms.paper.run_config")
local o = R.options()
local fit = SF.fit({ gains = o.gains, dt = o.dt, step = o.step, steady_step = o.steady_step,
  fit_duration = math.max(o.duration, 8) })
print(("NMS-ref (gains %s, dt %g s): %s, %d steps, state hash %s"):format(fit.gains, fit.dt_s,
  fit.ref.walked and "walked" or ("fell at %.2f s (%s)"):format(fit.ref.fall_time_s or -1, tostring(fit.ref.fall_reason)),
  fit.ref.n_steps, fit.ref.state_hash))
local ps = P.SPRINGS
print(("spring fits (ours beside the paper's l0,GAS %.3f m, k_GAS %.0f N/mm, l0,SOL %.3f m, k_SOL %.0f N/mm):"):format(
  ps.GAS.l0_m, ps.GAS.k_N_per_m / 1000, ps.SOL.l0_m, ps.SOL.k_N_per_m / 1000))
print(SF.fit_report(fit))
if fit.springs then
  print(("springs=fit uses the %s stride (step %d): GAS k %.0f N/mm l0 %.4f m, SOL k %.0f N/mm l0 %.4f m"):format(
    fit.use, fit[fit.use].step, fit.springs.GAS.k_N_per_m / 1000, fit.springs.GAS.l0_m,
    fit.springs.SOL.k_N_per_m / 1000, fit.springs.SOL.l0_m))
else
  print("no usable fit: " .. tostring(fit.error) .. " (springs=fit falls back to the paper's springs)")
end
nms.mkdir(nms.out_dir)
nms.write_json(nms.out_dir .. "/springs.json", fit)
print("wrote " .. nms.out_dir .. "/springs.json")
