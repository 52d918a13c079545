-- Beyond the paper ("eliminating GAS and/or SOL in the NMS"): elimination
-- scenarios, walk or fall and the metrics of the analysed stride.
--   GAS removed / SOL removed / both removed: mode = "removed" from t = 0 (the
--     muscle is absent; its reflexes see zero force)
--   GAS off / SOL off / both off after step 3: the paper's protocol with a
--     zero-stiffness "spring" (starts as NMS-ref, the MTU is gone from the
--     fourth step on)
--   build/nms run scripts/eliminate.lua [-D gains=NAME] [-D duration=10] [-D workers=N]
-- writes out/eliminate/eliminate.csv, eliminate.json and a folder per scenario
local R = require("nms.paper.run_config")
local gait = nms.gait
local o = R.options()
local root = nms.out_dir
nms.mkdir(root)
local t0 = R.now()
local off = function() return { mode = "spring", k = 0, l0 = 1, engage = "always", after_steps = o.after_steps } end
local removed = function() return { mode = "removed" } end
local SC = {
  { id = "ref", text = "NMS-ref (nothing removed)", extra = {} },
  { id = "gas_removed", text = "GAS removed from t = 0", extra = { GAS = removed() } },
  { id = "sol_removed", text = "SOL removed from t = 0", extra = { SOL = removed() } },
  { id = "both_removed", text = "GAS and SOL removed from t = 0", extra = { GAS = removed(), SOL = removed() } },
  { id = "gas_off3", text = "GAS off after step " .. o.after_steps, extra = { GAS = off() } },
  { id = "sol_off3", text = "SOL off after step " .. o.after_steps, extra = { SOL = off() } },
  { id = "both_off3", text = "GAS and SOL off after step " .. o.after_steps, extra = { GAS = off(), SOL = off() } },
}
local list, errs = nms.parallel.map(function(sc)
  return R.run("ref", R.merge(o, { extra = sc.extra, out = root .. "/" .. sc.id, springs = "paper", filmstrip = false }))
end, SC, { workers = o.workers, timeout_s = 60 + 20 * o.duration, progress = "eliminate" })
local KEEP = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J", "ankle_e_neg_J",
  "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct", "toe_off_pct", "ankle_double_hump" }
local head = { "scenario", "walked", "fall_time_s", "n_steps" }
for _, k in ipairs(KEEP) do head[#head + 1] = k end
local lines, out = { table.concat(head, ",") }, {}
local function num(v) return type(v) == "number" and ("%.6g"):format(v) or "" end
print(("eliminate: gains %s, %g s runs"):format(o.gains, o.duration))
print("scenario       outcome                                   E_metab  Pmax   Pmin   dE+    dE-    v_HAT  t_s")
for i, sc in ipairs(SC) do
  local r = type(list[i]) == "table" and list[i] or { walked = false, metrics = {}, error = tostring(errs[i]) }
  local m = r.metrics or {}
  out[#out + 1] = { id = sc.id, text = sc.text, walked = r.walked, fall_time_s = r.fall_time_s,
    fall_reason = r.fall_reason, n_steps = r.n_steps, metrics = m, metrics_error = r.metrics_error,
    state_hash = r.state_hash, error = r.error }
  local l = { sc.id, r.walked and "1" or "0", num(r.fall_time_s), num(r.n_steps) }
  for _, k in ipairs(KEEP) do l[#l + 1] = num(m[k]) end
  lines[#lines + 1] = table.concat(l, ",")
  print(("%-14s %-41s %6s %6s %6s %6s %6s %6s %5s"):format(sc.id, R.status(r), R.fmt(m.metabolic_w_per_kg),
    R.fmt(m.ankle_p_max_W, 0), R.fmt(m.ankle_p_min_W, 0), R.fmt(m.ankle_e_pos_J, 1), R.fmt(m.ankle_e_neg_J, 1),
    R.fmt(m.v_hat_mps), R.fmt(m.stride_time_s)))
end
R.write_text(root .. "/eliminate.csv", table.concat(lines, "\n") .. "\n")
nms.write_json(root .. "/eliminate.json", { gains = o.gains, duration_s = o.duration, scenarios = out })
print(("outputs in %s/ (%.1f s wall)"):format(root, R.now() - t0))
-- a scenario that could not be run is not a result: exit 1 naming it
local names, perr = {}, {}
for i, sc in ipairs(SC) do
  names[i] = sc.id
  perr[i] = errs[i] or (type(list[i]) == "table" and list[i].error) or nil
end
nms.fail_parts("eliminate", perr, #SC, names)
