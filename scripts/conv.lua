-- Error against the fine reference (15.6 us) of one numerical variant at a
-- list of steps: the largest relative error over the metrics of the sixth
-- step and of the steady gait (scripts/nms/run/convergence.lua), the CPU time per step
-- of the walk (recording on), the share of refined steps and the muscle law
-- evaluations per muscle and step.
--   nms run scripts/conv.lua [-D dts=0.001,0.0005,0.00025] [-D config=NMS-ref]
--     [-D over='{numerics={muscle_lead=1}}'] [-D ref=out/conv/ref.json] [-D duration=40]
--     [-D halving=1 (also each dt against dt/2)]
local C = require("nms.run.convergence")
local config = nms.param("config", "NMS-ref")
local duration = nms.param("duration", C.DURATION)
local dts = {}
for x in tostring(nms.param("dts", "0.001,0.0005,0.00025")):gmatch("[^,]+") do dts[#dts + 1] = tonumber(x) end
local over = {}
local extra = nms.param("over", nil)
if extra then over = assert(load("return " .. extra, "-D over", "t", {}))() end
local ref_path = nms.param("ref", nil)
local halving = nms.param("halving", false)

-- the reference: the engine's defaults at 15.6 us (-D ref_over= for others)
local ref_over = {}
local rx = nms.param("ref_over", nil)
if rx then ref_over = assert(load("return " .. rx, "-D ref_over", "t", {}))() end
local record_s = nms.param("record_s", nil) -- recording interval (default 1 ms)
local ref = C.reference(config, ref_over, ref_path, duration, record_s)
print(("reference %s dt %g us: %s at %.2f s"):format(config, C.REF_DT * 1e6, ref.status, ref.time))
print(("%-10s %9s %9s  %-28s %9s %8s %8s"):format("dt", "step6 %", "steady %", "worst", "us/step", "refined", "evals"))
local out = { config = config, over = over, runs = {} }
local prev
for i, dt in ipairs(dts) do
  local r = C.run({ dt = dt, config = config, over = over, duration = duration, record_s = record_s })
  local e = C.compare(ref, r, config)
  local nmus = 14
  print(("%-10g %9.2f %9.2f  %-28s %9.2f %7.1f%% %8.2f"):format(dt * 1e3, 100 * e.step, 100 * e.steady, e.worst,
    1e6 * r.cpu_s / r.steps, 100 * r.stats.refined_steps / r.steps, r.stats.law_evals / (nmus * r.steps)))
  if nms.param("detail", false) then
    for _, which in ipairs({ "step", "steady" }) do
      local parts = {}
      for _, k in ipairs(C.keys(config)) do
        parts[#parts + 1] = ("%s %+.2f"):format(k:gsub("_", ""):sub(1, 9), 100 * e.rel[which][k] *
          ((r[which] and ref[which] and r[which][k] < ref[which][k]) and -1 or 1))
      end
      print("  " .. which .. ": " .. table.concat(parts, ", "))
    end
  end
  out.runs[i] = { dt = dt, err_step = e.step, err_steady = e.steady, worst = e.worst, us_per_step = 1e6 * r.cpu_s / r.steps,
    status = r.status, rel = e.rel, step = r.step, steady = r.steady }
  if halving and prev then
    local h = C.compare(prev, r, config)
    print(("  halving %g -> %g ms: step6 %.2f %%, steady %.2f %% (%s)"):format(dts[i - 1] * 1e3, dt * 1e3,
      100 * h.step, 100 * h.steady, h.worst))
    out.runs[i].halving = { step = h.step, steady = h.steady, worst = h.worst }
  end
  prev = r
end
nms.mkdir(nms.out_dir)
nms.write_json(nms.out_dir .. "/conv.json", out)
return out
