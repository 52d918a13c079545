-- Beyond the paper ("varying the stiffnesses for spring replacements in
-- NMS-1,2,3"): a stiffness sweep of the GAS spring (NMS-1) and of the SOL
-- spring (NMS-2), from 0.25 x to 4 x the base k (geometric; l0 kept), with
-- -D grid=1 also the 2-D grid of both springs (NMS-3). Each point runs in
-- parallel; walk or fall and the metrics of the analysed stride.
--   build/nms run scripts/sweep.lua [-D springs=paper|fit] [-D gains=NAME]
--       [-D points=9] [-D lo=0.25] [-D hi=4] [-D duration=10] [-D grid=0|1]
--       [-D only=nms1|nms2] [-D workers=N]
-- writes out/sweep/sweep.csv, sweep.json, sweep_nms1.png, sweep_nms2.png
-- (metabolic cost and Pmax against k, falls marked), sweep_grid.png
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local R = require("nms.paper.run_config")
local o = R.options()
local root = nms.out_dir
nms.mkdir(root)
local npts = nms.param("points", 9)
local lo, hi = nms.param("lo", 0.25), nms.param("hi", 4)
local grid = nms.param("grid", false)
local only = nms.params.only
local base = SF.springs(o)
local t0 = R.now()

local factors = {}
for i = 1, npts do
  factors[i] = npts == 1 and 1 or lo * (hi / lo) ^ ((i - 1) / (npts - 1))
end
local items = {}
local function add(config, fg, fs)
  local sp = { source = base.source, GAS = R.merge(base.GAS, {}), SOL = R.merge(base.SOL, {}) }
  sp.GAS.k_N_per_m = base.GAS.k_N_per_m * fg
  sp.SOL.k_N_per_m = base.SOL.k_N_per_m * fs
  items[#items + 1] = { config = config, f_GAS = fg, f_SOL = fs, springs = sp,
    id = ("%s_g%.3f_s%.3f"):format(config, fg, fs) }
end
for _, f in ipairs(factors) do if not only or only == "nms1" then add("nms1", f, 1) end end
for _, f in ipairs(factors) do if not only or only == "nms2" then add("nms2", 1, f) end end
if grid then for _, fg in ipairs(factors) do for _, fs in ipairs(factors) do add("nms3", fg, fs) end end end

print(("sweep: %d runs (%d factors %.2f..%.2f x base k%s), gains %s, springs %s (GAS %.0f N/mm, SOL %.0f N/mm), %g s each"):format(
  #items, npts, lo, hi, grid and ", with the NMS-3 grid" or "", o.gains, base.source, base.GAS.k_N_per_m / 1000,
  base.SOL.k_N_per_m / 1000, o.duration))

local KEEP = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J", "ankle_e_neg_J",
  "ankle_e_tot_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa", "apo_onset_pct", "toe_off_pct", "ankle_double_hump" }
local function one(it)
  local r = R.run(it.config, R.merge(o, { springs_table = it.springs, out = root .. "/runs/" .. it.id,
    keep_timeseries = false, filmstrip = false, frames = false }))
  local m = {}
  for _, k in ipairs(KEEP) do m[k] = r.metrics and r.metrics[k] end
  return { walked = r.walked, fall_time_s = r.fall_time_s, fall_reason = r.fall_reason, n_steps = r.n_steps,
    metrics = m, error = r.error, state_hash = r.state_hash }
end

local workers = o.workers or nms.parallel.cpu_count()
local batch = math.max(workers * 2, 4)
local results, done, fell = {}, 0, 0
for b = 1, #items, batch do
  local chunk = {}
  for i = b, math.min(#items, b + batch - 1) do chunk[#chunk + 1] = items[i] end
  local res, errs = nms.parallel.map(one, chunk, { workers = workers, timeout_s = 60 + 20 * o.duration })
  for i, it in ipairs(chunk) do
    local r = type(res[i]) == "table" and res[i] or { walked = false, metrics = {}, error = tostring(errs[i]) }
    results[b + i - 1] = r
    done = done + 1
    if not r.walked then fell = fell + 1 end
  end
  local el = R.now() - t0
  print(("sweep: %d/%d done, %d fell, %.1f s elapsed, ETA %.0f s"):format(done, #items, fell, el,
    el / done * (#items - done)))
end

-- CSV and JSON
local head = { "config", "f_GAS", "f_SOL", "k_GAS_Nmm", "k_SOL_Nmm", "l0_GAS_m", "l0_SOL_m", "walked", "fall_time_s", "n_steps" }
for _, k in ipairs(KEEP) do head[#head + 1] = k end
local lines = { table.concat(head, ",") }
local rows = {}
local function num(v) return type(v) == "number" and ("%.6g"):format(v) or "" end
for i, it in ipairs(items) do
  local r = results[i]
  local row = { config = it.config, f_GAS = it.f_GAS, f_SOL = it.f_SOL, k_GAS_Nmm = it.springs.GAS.k_N_per_m / 1000,
    k_SOL_Nmm = it.springs.SOL.k_N_per_m / 1000, l0_GAS_m = it.springs.GAS.l0_m, l0_SOL_m = it.springs.SOL.l0_m,
    walked = r.walked and true or false, fall_time_s = r.fall_time_s, fall_reason = r.fall_reason, n_steps = r.n_steps,
    metrics = r.metrics, error = r.error, state_hash = r.state_hash }
  rows[i] = row
  local l = { it.config, num(it.f_GAS), num(it.f_SOL), num(row.k_GAS_Nmm), num(row.k_SOL_Nmm), num(row.l0_GAS_m),
    num(row.l0_SOL_m), row.walked and "1" or "0", num(row.fall_time_s), num(row.n_steps) }
  for _, k in ipairs(KEEP) do l[#l + 1] = num(r.metrics and r.metrics[k]) end
  lines[#lines + 1] = table.concat(l, ",")
end
R.write_text(root .. "/sweep.csv", table.concat(lines, "\n") .. "\n")
nms.write_json(root .. "/sweep.json", { gains = o.gains, springs = base, duration_s = o.duration, factors = factors, runs = rows })

-- the table printed
print("config  k_GAS  k_SOL  outcome              E_metab  Pmax    Pmin    dE+    dE-    v_HAT  2hump")
for _, row in ipairs(rows) do
  local m = row.metrics or {}
  print(("%-6s %6.0f %6.0f  %-20s %6s  %6s  %6s  %5s  %6s  %5s  %s"):format(row.config, row.k_GAS_Nmm, row.k_SOL_Nmm,
    row.walked and "walked" or ("fell %.2f s"):format(row.fall_time_s or -1), R.fmt(m.metabolic_w_per_kg),
    R.fmt(m.ankle_p_max_W, 0), R.fmt(m.ankle_p_min_W, 0), R.fmt(m.ankle_e_pos_J, 1), R.fmt(m.ankle_e_neg_J, 1),
    R.fmt(m.v_hat_mps), m.ankle_double_hump and tostring(m.ankle_double_hump) or "-"))
end

-- plots: metabolic cost and Pmax against k, walked filled, fell crosses
-- (nms.plot's gnuplot helpers; data files with 8 significant digits)
local plot = nms.plot
local gq = plot.gq
local function write_dat(path, cols) return plot.write_dat(path, cols, "%.8g") end
local figs = {}
for _, sc in ipairs({ { "nms1", "GAS", "k_GAS_Nmm" }, { "nms2", "SOL", "k_SOL_Nmm" } }) do
  local key, mus, kcol = sc[1], sc[2], sc[3]
  local xs, ew, pw, ef, pf, ft = {}, {}, {}, {}, {}, {}
  for _, row in ipairs(rows) do
    if row.config == key then
      local m = row.metrics or {}
      xs[#xs + 1] = row[kcol]
      local e, p = m.metabolic_w_per_kg or 0 / 0, m.ankle_p_max_W or 0 / 0
      ew[#ew + 1] = row.walked and e or 0 / 0
      pw[#pw + 1] = row.walked and p or 0 / 0
      ef[#ef + 1] = row.walked and 0 / 0 or 1
      ft[#ft + 1] = row.walked and 0 / 0 or (row.fall_time_s or 0 / 0)
    end
  end
  if #xs > 0 then
    local out = root .. "/sweep_" .. key .. ".png"
    local d = write_dat(out .. ".dat", { xs, ew, pw, ef, ft })
    local kb = base[mus].k_N_per_m / 1000
    local script = table.concat({
      plot.terminal(900, 800),
      ("set multiplot layout 3,1 title %s"):format(gq(("%s: %s spring stiffness sweep (gains %s, base k %.0f N/mm, %g s runs; x: fell)"):format(
        P.config(key).name, mus, o.gains, kb, o.duration))),
      "set grid; set logscale x; set key top right",
      ("set arrow 1 from %g, graph 0 to %g, graph 1 nohead dt 2 lc rgb '#888888'"):format(kb, kb),
      "set ylabel 'metabolic (W/kg)'; set xlabel ''",
      ("plot %s using 1:2 with linespoints pt 7 lw 2 lc rgb '#27ae60' title 'walked', %s using 1:($4*0+0):(0) with points pt 2 ps 2 lc rgb '#c0392b' title 'fell' axes x1y1"):format(gq(d), gq(d)),
      "set ylabel 'Pmax (W)'",
      ("plot %s using 1:3 with linespoints pt 7 lw 2 lc rgb '#2e86c1' title 'walked', %s using 1:($4*0):(0) with points pt 2 ps 2 lc rgb '#c0392b' title 'fell'"):format(gq(d), gq(d)),
      ("set ylabel 'fall time (s)'; set xlabel '%s spring k (N/mm, log)'; set yrange [0:%g]"):format(mus, o.duration),
      ("plot %s using 1:5 with points pt 2 ps 2 lc rgb '#c0392b' title 'fell at'"):format(gq(d)),
      "unset multiplot" }, "\n")
    local ok, err = pcall(plot.run_gnuplot, out, script, { d })
    if ok then figs[#figs + 1] = out else print("plot skipped: " .. tostring(err)) end
  end
end
if grid then
  local out = root .. "/sweep_grid.png"
  local xs, ys, es, fx, fy = {}, {}, {}, {}, {}
  for _, row in ipairs(rows) do
    if row.config == "nms3" then
      if row.walked and row.metrics.metabolic_w_per_kg then
        xs[#xs + 1], ys[#ys + 1], es[#es + 1] = row.k_GAS_Nmm, row.k_SOL_Nmm, row.metrics.metabolic_w_per_kg
      else
        fx[#fx + 1], fy[#fy + 1] = row.k_GAS_Nmm, row.k_SOL_Nmm
      end
    end
  end
  local dats, items = {}, {}
  if #xs > 0 then
    dats[#dats + 1] = write_dat(out .. ".w.dat", { xs, ys, es })
    items[#items + 1] = gq(dats[#dats]) .. " using 1:2:3 with points pt 5 ps 3 palette title 'walked (colour: W/kg)'"
  end
  if #fx > 0 then
    dats[#dats + 1] = write_dat(out .. ".f.dat", { fx, fy })
    items[#items + 1] = gq(dats[#dats]) .. " using 1:2 with points pt 2 ps 2 lc rgb '#c0392b' title 'fell'"
  end
  local script = table.concat({ plot.terminal(800, 700),
    "set title " .. gq("NMS-3: GAS x SOL stiffness grid, metabolic cost"), "set logscale xy; set grid",
    "set xlabel 'GAS k (N/mm)'; set ylabel 'SOL k (N/mm)'", "plot " .. table.concat(items, ", ") }, "\n")
  local ok, err = pcall(plot.run_gnuplot, out, script, dats)
  if ok then figs[#figs + 1] = out else print("grid plot skipped: " .. tostring(err)) end
end
print("figures: " .. table.concat(figs, ", "))
print(("outputs in %s/ (%d runs, %.1f s wall)"):format(root, #items, R.now() - t0))
-- a run that could not be made (an error, a crash, a timeout) is not a
-- result: exit 1 naming it, after the outputs are written
local perr = {}
for i = 1, #items do perr[i] = results[i] and results[i].error end
nms.fail_parts("sweep", perr, #items)
