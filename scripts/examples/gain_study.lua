-- Study "a gain study": NMS-ref with G_SOL scaled, every other gain from the
-- named base set, the runs in parallel with a progress line on a terminal.
--   nms run scripts/examples/gain_study.lua [-D base=nms_ref_robust] [-D duration=10]
--       [-D factors=0.8,0.9,1,1.1,1.2] [-D workers=2]
local base = nms.param("base", nms.muscles.DEFAULT_GAINS)
local duration = nms.param("duration", 10)
local factors = {}
for f in tostring(nms.param("factors", "0.8,0.9,1,1.1,1.2")):gmatch("[^,]+") do factors[#factors + 1] = tonumber(f) end
local G0 = nms.reflex.resolve((nms.muscles.gains(base))).G_SOL
local res, errs = nms.parallel.map(function(f)
  local sim = nms.walker.build({ gains = { base = base, G_SOL = G0 * f } })
  nms.walker.record(sim)
  sim:run(duration)
  local m = nms.walker.measure(sim)
  local st, why, t = sim:status()
  return { f = f, G_SOL = G0 * f, walked = st == "running", fall_time_s = t, fall_reason = why,
    v = m and m.v_hat_mps, metab = m and m.metabolic_w_per_kg, pmax = m and m.ankle_p_max_W }
end, factors, { workers = nms.param("workers", 2), progress = "gain study" })
print(("G_SOL over %s (%.3f), %g s each:"):format(base, G0, duration))
print("| factor | G_SOL | outcome | v_HAT (m/s) | E_metab (W/kg) | P_max (W) |")
print("|---:|---:|---|---:|---:|---:|")
for i, r in ipairs(res) do
  if not r then error(errs[i]) end
  local function f2(v) return v and ("%.2f"):format(v) or "-" end
  print(("| %.2f | %.3f | %s | %s | %s | %s |"):format(r.f, r.G_SOL,
    r.walked and "walked" or ("fell at %.2f s"):format(r.fall_time_s), f2(r.v), f2(r.metab), f2(r.pmax)))
end
nms.write_json(nms.out_dir .. "/gain_study.json", { base = base, duration_s = duration, runs = res })
