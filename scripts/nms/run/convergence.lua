-- Convergence against a fine reference: a walk at a given step and scene
-- numerics, its metrics of the analysed stride (step 6) and of the steady
-- gait (the mean of 10 strides of one leg from step 14), and the largest
-- relative error of those metrics against the same walk at C.REF_DT.
-- Used by scripts/conv.lua (the ladder of variants), scripts/bench.lua
-- (nms_ref_conv_err_pct) and the numerics tests.
local W = require("nms.model.walker")
local C = {}

-- the metrics compared (the net ankle work, a near-cancellation of dE+ and
-- dE-, is left out; its parts are in)
C.KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct", "toe_off_pct" }
-- NMS-2/3: the stride's Pmin is the swing-phase impulse of the foot into its
-- dorsiflexion stop, which grows as the step shrinks (docs/NUMERICS.md "Step size");
-- the stance-only Pmin and PPA stand in for it
C.STANCE_KEYS = { ankle_p_min_W = "ankle_p_min_stance_W", ankle_ppa = "ankle_ppa_stance" }
C.REF_DT = 0.000015625
C.DURATION = 40

function C.keys(config)
  local out = {}
  for i, k in ipairs(C.KEYS) do
    out[i] = (config == "NMS-2" or config == "NMS-3") and C.STANCE_KEYS[k] or k
  end
  return out
end

-- C.run{dt =, config = "NMS-ref", over = scene overrides, duration = 40,
--       gains =, step = 6, steady = 14, average = 10}
-- -> {step = metrics, steady = metrics, status =, time =, cpu_s =, steps =, stats =}
function C.run(o)
  local over = nms.merge({}, o.over or {})
  local sim = W.build({ gains = o.gains or W.DEFAULT_GAINS, dt = o.dt,
    muscles = W.config_muscles(o.config or "NMS-ref", "config"), scene_overrides = over })
  W.record(sim, nil, o.record_s)
  local c0 = nms.core.cpu_time()
  sim:run(o.duration or C.DURATION)
  local cpu = nms.core.cpu_time() - c0
  local one = W.measure(sim, { step = o.step or 6 })
  local navg = o.average or 10
  local mean, n = W.measure_steady(sim, { from = o.steady or 14, average = navg })
  return { step = one, steady = n == navg and mean or nil, status = (sim:status()), time = sim:time(),
    cpu_s = cpu, steps = sim:steps(), stats = sim:stats(), dt = sim:dt() }
end

-- relative changes of b against a over the keys of `config`, for the stride
-- and the steady gait: {step = max |rel|, steady = max |rel|, worst = "key (which)",
-- rel = {step = {key = rel}, steady = {...}}}; a missing side counts as infinite
function C.compare(a, b, config)
  local out = { rel = { step = {}, steady = {} }, step = 0, steady = 0 }
  local worst, wv = nil, -1
  for _, which in ipairs({ "step", "steady" }) do
    for _, k in ipairs(C.keys(config)) do
      local x, y = a[which] and a[which][k], b[which] and b[which][k]
      local r = (x and y and x ~= 0) and math.abs(y - x) / math.abs(x) or math.huge
      out.rel[which][k] = r
      if r > out[which] then out[which] = r end
      if r > wv then wv, worst = r, k .. " (" .. which .. ")" end
    end
  end
  out.max = math.max(out.step, out.steady)
  out.worst = worst
  return out
end

-- the reference walk of `config` under scene overrides `over`, cached in a
-- JSON file when `path` is given (delete it after the model changes)
function C.reference(config, over, path, duration, record_s)
  if path then
    local f = io.open(path, "r")
    if f then
      local txt = f:read("a")
      f:close()
      local ok, r = pcall(nms.json.decode, txt)
      if ok and type(r) == "table" and r.step then return r end
    end
  end
  local r = C.run({ dt = C.REF_DT, config = config, over = over, duration = duration, record_s = record_s })
  if path then nms.write_json(path, { step = r.step, steady = r.steady, status = r.status, time = r.time }) end
  return r
end

return C
