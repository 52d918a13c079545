-- Numerical soundness: NMS-ref at dt and at dt/2, the metrics of the paper's
-- analysed stride (the sixth step) and of the steady gait (the mean of
-- -D average=10 strides from -D steady=14 on), and their relative change.
-- Writes halving.json to the output folder. dt defaults to the scene's.
-- (scripts/dt_ladder.lua goes further down, to see convergence.)
--   nms run scripts/step_halving.lua [-D gains=seed_ref] [-D model=human] [-D dt=0.000125] [-D duration=30]
--                                    [-D config=NMS-ref|NMS-1|NMS-2|NMS-3]
local W = nms.walker
local dt = nms.param("dt", nms.scene(nms.walker.scene()).dt)
local gains = nms.param("gains", W.DEFAULT_GAINS)
local duration = nms.param("duration", 30)
local steps = { nms.param("step", 6), nms.param("steady", 14) }
local navg = nms.param("average", 10) -- the steady figure: mean over this many strides
local KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "ankle_p_min_stance_W",
  "ankle_ppa_stance", "apo_onset_pct", "toe_off_pct" }
-- -D config=NMS-1|NMS-2|NMS-3: the paper's spring replacements (default NMS-ref)
local config = nms.param("config", "NMS-ref")
local muscles = W.config_muscles(config, "-D config")

local function run(h)
  local sim = W.build({ gains = gains, dt = h, muscles = muscles })
  W.record(sim)
  sim:run(duration)
  local out = {}
  out[steps[1]] = (W.measure(sim, { step = steps[1] }))
  out[steps[2]] = (W.measure_steady(sim, { from = steps[2], average = navg }))
  return out, sim:status()
end

local a, sa = run(dt)
local b, sb = run(dt / 2)
local result = { dt_s = dt, config = config, gains = gains, walked = { sa == "running", sb == "running" }, strides = {} }
print(("%-20s %8s %12s %12s %9s"):format("metric", "stride", ("dt=%g"):format(dt), ("dt=%g"):format(dt / 2), "change"))
for _, st in ipairs(steps) do
  local rows = {}
  for _, k in ipairs(KEYS) do
    local x, y = a[st] and a[st][k], b[st] and b[st][k]
    -- the net ankle work is a near-cancellation of dE+ and dE-: its change is
    -- measured against the gross work |dE+| + |dE-| instead of itself
    local ref = x and math.abs(x)
    if k == "ankle_e_tot_J" and a[st] then ref = math.abs(a[st].ankle_e_pos_J) + math.abs(a[st].ankle_e_neg_J) end
    local rel = (x and y and ref ~= 0) and (y - x) / ref or nil
    rows[k] = { dt = x, half = y, rel = rel }
    print(("%-20s %8s %12.4f %12.4f %8.2f %%"):format(k, st == steps[1] and ("step " .. st) or ("mean " .. navg),
      x or 0 / 0, y or 0 / 0, 100 * (rel or 0 / 0)))
  end
  result.strides["step_" .. st] = rows
end
nms.mkdir(nms.out_dir)
nms.write_json(nms.out_dir .. "/halving.json", result)
return result
