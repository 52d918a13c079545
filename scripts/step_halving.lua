-- Numerical soundness: NMS-ref at dt and at dt/2, the metrics of the paper's
-- analysed stride (the sixth step) and of a steady stride (-D steady=14), and
-- their relative change. Writes halving.json to the output folder.
--   nms run scripts/step_halving.lua [-D gains=seed_ref] [-D dt=0.0005] [-D duration=20]
local W = nms.walker
local dt = nms.param("dt", 0.0005)
local gains = nms.param("gains", "seed_ref")
local duration = nms.param("duration", 20)
local steps = { nms.param("step", 6), nms.param("steady", 14) }
local KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct" }

local function run(h)
  local sim = W.build({ gains = gains, dt = h })
  W.record(sim)
  sim:run(duration)
  local out = {}
  for _, st in ipairs(steps) do out[st] = (W.measure(sim, { step = st })) end
  return out, sim:status()
end

local a, sa = run(dt)
local b, sb = run(dt / 2)
local result = { dt_s = dt, gains = gains, walked = { sa == "running", sb == "running" }, strides = {} }
print(("%-20s %8s %12s %12s %9s"):format("metric", "stride", ("dt=%g"):format(dt), ("dt=%g"):format(dt / 2), "change"))
for _, st in ipairs(steps) do
  local rows = {}
  for _, k in ipairs(KEYS) do
    local x, y = a[st] and a[st][k], b[st] and b[st][k]
    local rel = (x and y and x ~= 0) and (y - x) / math.abs(x) or nil
    rows[k] = { dt = x, half = y, rel = rel }
    print(("%-20s %8s %12.4f %12.4f %8.2f %%"):format(k, "step " .. st, x or 0 / 0, y or 0 / 0, 100 * (rel or 0 / 0)))
  end
  result.strides["step_" .. st] = rows
end
nms.mkdir(nms.out_dir)
nms.write_json(nms.out_dir .. "/halving.json", result)
return result
