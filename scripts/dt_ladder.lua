-- Convergence in the step size: NMS-ref at a ladder of dt (each half the last),
-- the metrics of the analysed stride (-D step=6) and of the steady gait (mean of
-- -D average=10 strides of one leg from -D steady=14 on), and the change per halving.
-- Writes ladder.json to the output folder.
--   nms run scripts/dt_ladder.lua [-D gains=seed_ref] [-D model=human] [-D dt=0.0005] [-D levels=4]
--     [-D duration=40] [-D limit_damping=clamp|motor|law] [-D over='{ground={mu_stick=5}}']
local W = nms.walker
local dt0 = nms.param("dt", 0.0005)
local levels = nms.param("levels", 4)
local gains = nms.param("gains", W.DEFAULT_GAINS)
local duration = nms.param("duration", 40)
local step, steady, navg = nms.param("step", 6), nms.param("steady", 14), nms.param("average", 10)
local KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "ankle_p_min_stance_W", "ankle_ppa_stance",
  "apo_onset_pct", "toe_off_pct" }

local over = {}
local ld = nms.param("limit_damping", nil)
if ld then over.limits = { damping = ld } end
-- -D over='{ground={mu_stick=5}}': any further scene overrides, as a Lua table
local extra = nms.param("over", nil)
if extra then
  local chunk = assert(load("return " .. extra, "-D over", "t", {}))
  for k, v in pairs(chunk()) do
    if type(v) == "table" and type(over[k]) == "table" then
      for kk, vv in pairs(v) do over[k][kk] = vv end
    else
      over[k] = v
    end
  end
end

local function copy(t) local r = {} for k, v in pairs(t) do r[k] = v end return r end

-- -D config=NMS-1|NMS-2|NMS-3: the paper's spring replacements (default NMS-ref)
local config = nms.param("config", "NMS-ref")
local muscles = W.config_muscles(config, "-D config")

local function run(h)
  local o = copy(over)
  o.fall = W.SEED_FALL
  local sim = W.build({ gains = gains, dt = h, muscles = muscles, scene_overrides = o })
  W.record(sim)
  sim:run(duration)
  local one = W.measure(sim, { step = step })
  local mean, n = W.measure_steady(sim, { from = steady, average = navg })
  return { step = one, steady = n == navg and mean or nil, status = (sim:status()), time = sim:time() }
end

local res, dts = {}, {}
for i = 1, levels do
  dts[i] = dt0 / 2 ^ (i - 1)
  res[i] = run(dts[i])
  io.write(("dt %.6g ms: %s at %.2f s\n"):format(dts[i] * 1e3, res[i].status, res[i].time))
end
local out = { config = config, gains = gains, dt_s = dts, runs = res, overrides = over }
for _, which in ipairs({ "step", "steady" }) do
  io.write(("\n%s %s\n%-20s"):format(which, which == "step" and step or ("mean of " .. navg .. " from " .. steady), "metric"))
  for i = 1, levels do io.write(("%11s"):format(("%gms"):format(dts[i] * 1e3))) end
  io.write("   change per halving (%)\n")
  for _, k in ipairs(KEYS) do
    io.write(("%-20s"):format(k))
    for i = 1, levels do
      local m = res[i][which]
      io.write(("%11.4f"):format(m and m[k] or 0 / 0))
    end
    for i = 2, levels do
      local a, b = res[i - 1][which], res[i][which]
      local x, y = a and a[k], b and b[k]
      io.write(("%8.2f"):format((x and y and x ~= 0) and 100 * (y - x) / math.abs(x) or 0 / 0))
    end
    io.write("\n")
  end
end
nms.mkdir(nms.out_dir)
nms.write_json(nms.out_dir .. "/ladder.json", out)
return out
