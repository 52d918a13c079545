-- The seed paper's experiments in one command (make paper): NMS-ref, NMS-1
-- (GAS spring), NMS-2 (SOL spring), NMS-3 (both) in parallel, each in its own
-- folder out/paper/<config>/ (summary.json, timeseries.csv, cycle.csv,
-- gait_cycle.png, filmstrip.png), then
--   table.md, table.csv      the Table "Global gait measures and ankle power
--                            analysis", ours beside the paper's numbers
--   findings.md, findings.json  the paper's findings, held / did not hold
--   fig2_gas.png, fig2_sol.png  force-length loops of GAS and SOL (NMS-ref)
--                            with the NMS-1 / NMS-2 springs in black
--   fig3_kinematics.png      hip, knee, ankle over the analysed (sixth-step)
--                            stride, human mean +- SD band
--   fig4_ankle_power.png     ankle power (W/kg), human band
--   paper.json               every result and the springs used
--   index.html, <config>/report.html  with -D report=1: pages to look at (nms.output.report)
-- make paper runs it at the converged step (-D integration=explicit
-- -D dt=0.0000078125: docs/NUMERICS.md "Step size"); plain, at the scene's.
--   build/nms run scripts/paper.lua [-D gains=NAME] [-D springs=paper|fit]
--       [-D integration=implicit|explicit] [-D dt=S]
--       [-D duration=20|60] [-D filmstrip=0|1] [-D frames=0|1] [-D report=0|1] [-D workers=N]
--       [-D k_GAS= -D l0_GAS= -D k_SOL= -D l0_SOL=]
-- A configuration that falls is reported (walked = false, fall time and
-- reason); its findings did not hold; nothing else stops.
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local R = require("nms.paper.run_config")
local findings = require("nms.paper.findings")
local PP = require("nms.paper.figures")
local gait = nms.gait
local plot = nms.plot
local o = R.options({ filmstrip = true })
local root = nms.out_dir
nms.mkdir(root)
local t0 = R.now()

local springs = SF.springs(o)
print(("paper: gains %s, springs %s, %g s per configuration, springs on after step %d"):format(o.gains,
  springs.source, o.duration, o.after_steps))
local ps = P.SPRINGS
print(("  GAS spring k %.0f N/mm l0 %.4f m; SOL spring k %.0f N/mm l0 %.4f m (paper %.0f/%.3f, %.0f/%.3f)"):format(
  springs.GAS.k_N_per_m / 1000, springs.GAS.l0_m, springs.SOL.k_N_per_m / 1000, springs.SOL.l0_m,
  ps.GAS.k_N_per_m / 1000, ps.GAS.l0_m, ps.SOL.k_N_per_m / 1000, ps.SOL.l0_m))
if springs.note then print("  note: " .. springs.note) end

local list, errs = nms.parallel.map(function(c)
  return R.run(c.key, R.merge(o, { out = root .. "/" .. c.key, springs_table = springs, report_index = "../index.html" }))
end, P.CONFIGS, { workers = o.workers, timeout_s = 60 + 20 * o.duration, progress = "paper: configurations" })
local results = {}
for i, c in ipairs(P.CONFIGS) do
  local r = list[i]
  if type(r) ~= "table" then
    r = { config = c.key, name = c.name, walked = false, metrics = {}, error = tostring(errs[i]) }
  end
  results[c.key] = r
  print(("  %-7s %-48s %2d steps  %5.1f s wall  hash %s"):format(c.name, R.status(r), r.n_steps or 0,
    r.wall_s or 0, tostring(r.state_hash)))
  if r.metrics_error and not r.has_metrics then print("          no metrics: " .. r.metrics_error) end
end
local t_runs = R.now() - t0

-- the Table
local header = ("Gains %s, springs %s (GAS %.0f N/mm / %.4f m, SOL %.0f N/mm / %.4f m), %g s runs, analysed stride: step %d."):format(
  o.gains, springs.source, springs.GAS.k_N_per_m / 1000, springs.GAS.l0_m, springs.SOL.k_N_per_m / 1000,
  springs.SOL.l0_m, o.duration, o.step) .. (" Ground law integration %s, step %s."):format(
  nms.walker.integration() or "implicit (the scene's)", o.dt and ("%g us"):format(o.dt * 1e6) or "the scene's (125 us)")
local md = findings.table_markdown(results)
-- which reading of the ankle columns is the paper's: stride or stance
local by = {}
for _, c in ipairs(P.CONFIGS) do if results[c.key].has_metrics then by[c.name] = results[c.key].metrics end end
local way = gait.ankle_way(by)
local way_line = way.best and ("Ankle columns: mean |rel. err.| of dE+, dE-, Pmax, Pmin, PPA against the paper's" ..
  " Table is %.1f %% over the stride and %.1f %% over the stance (%d cells): the paper's numbers read as %s values" ..
  " (its caption: \"ankle power analysis for stance phase\").\n"):format(100 * way.stride, 100 * way.stance, way.n, way.best)
  or "Ankle columns: no configuration has both readings.\n"
local ncell, allcell = findings.cells(results, 0.10)
local nsteady = findings.cells(results, 0.10, "steady")
local cell_line = ("Table cells within 10 %% of the paper: %d of %d (v, t_s, DF, E_metab and the stance ankle columns of the four configurations); in the steady gait (both legs from step %d): %d of %d.\n"):format(
  ncell, allcell, o.steady_step, nsteady, allcell)
md = md .. "\n" .. way_line .. cell_line
R.write_text(root .. "/table.md", "# Global gait measures and ankle power analysis\n\n" .. header .. "\n\n" .. md)
R.write_text(root .. "/table.csv", findings.table_csv(results))

-- the findings
local F = findings.findings(results)
-- the same findings read on the steady gait (its both-leg mean in place of
-- the sixth step; a double hump counts where every steady step has one)
local steady_results = {}
for _, c in ipairs(P.CONFIGS) do
  local r, copy = results[c.key], {}
  for k, v in pairs(r) do copy[k] = v end
  copy.metrics = r.steady or {}
  steady_results[c.key] = copy
end
local F_steady = findings.findings(steady_results)
R.write_text(root .. "/findings.md", findings.findings_markdown(F, header) .. "\n" ..
  findings.findings_markdown(F_steady, header .. " Read on the steady gait, both legs from step " .. o.steady_step))
nms.write_json(root .. "/findings.json", { header = header, findings = F, findings_steady = F_steady, tolerances = findings.FINDING_TOL,
  cells_within_10pct = ncell, cells_within_10pct_steady = nsteady, cells = allcell })

-- figures
local figs, skipped = {}, {}
local function try(name, fn)
  local ok, p, why = pcall(fn)
  if ok and p then figs[#figs + 1] = p else skipped[#skipped + 1] = name .. ": " .. tostring(ok and why or p) end
end
local runs = {}
for _, c in ipairs(P.CONFIGS) do
  local r = results[c.key]
  -- the full-resolution cycle (true peaks; cycle.csv is the 101-point table)
  local full = R.file_exists(root .. "/" .. c.key .. "/cycle_full.csv") and "cycle_full.csv" or nil
  local cyc = r.has_metrics and PP.read_cycle(root .. "/" .. c.key, full) or nil
  if cyc then
    runs[#runs + 1] = { key = c.key, label = c.name .. (r.walked and "" or " (fell)"), cycle = cyc,
      fl = R.file_exists(root .. "/" .. c.key .. "/force_length.csv") and PP.read_cycle(root .. "/" .. c.key, "force_length.csv") or nil,
      side = r.metrics.side, toe_off_pct = r.metrics.toe_off_pct }
    -- the one-configuration gait-cycle plot of nms.plot (clinical angles, W/kg)
    try(c.key .. "/gait_cycle.png", function()
      local sd = r.metrics.side
      local dst = root .. "/" .. c.key .. "/cycle_plot.csv"
      local lines = { "gait_cycle_pct,hip_deg,knee_deg,ankle_deg,ankle_power_Wkg" }
      local mass = 80
      for i = 1, #cyc.gait_cycle_pct do
        lines[#lines + 1] = ("%.6g,%.6g,%.6g,%.6g,%.6g"):format(cyc.gait_cycle_pct[i], cyc["hip_angle_" .. sd .. "_deg"][i],
          cyc["knee_angle_" .. sd .. "_deg"][i], cyc["ankle_angle_" .. sd .. "_deg"][i], cyc["ankle_power_" .. sd .. "_W"][i] / mass)
      end
      R.write_text(dst, table.concat(lines, "\n") .. "\n")
      return plot.gait_cycle({ csv = dst, out = root .. "/" .. c.key .. "/gait_cycle.png", geyer = true,
        columns = { hip = "hip_deg", knee = "knee_deg", ankle = "ankle_deg", ankle_power = "ankle_power_Wkg" },
        label = c.name, title = c.name .. ": analysed stride (step " .. o.step .. ") vs human" })
    end)
  end
end
local function run_of(key) for _, x in ipairs(runs) do if x.key == key then return x end end end
for _, fl in ipairs({ { "GAS", "nms1", "fig2_gas.png" }, { "SOL", "nms2", "fig2_sol.png" } }) do
  local mus, key, file = fl[1], fl[2], fl[3]
  try(file, function()
    local sr = run_of(key)
    if sr then sr = R.merge(sr, { label = P.config(key).name .. " spring" }) end
    return PP.plot_force_length({ out = root .. "/" .. file, muscle = mus, ref = run_of("ref"), spring_run = sr,
      spring = springs[mus], title = ("Fig. 2: %s force-length, analysed stride (up triangle: touch-down, down triangle: toe-off)"):format(mus) })
  end)
end
if #runs > 0 then
  try("fig3_kinematics.png", function()
    return PP.plot_cycles({ out = root .. "/fig3_kinematics.png", runs = runs, panels = { "hip", "knee", "ankle" },
      title = "Fig. 3: kinematics, analysed stride (step " .. o.step .. ")" })
  end)
  try("fig4_ankle_power.png", function()
    return PP.plot_cycles({ out = root .. "/fig4_ankle_power.png", runs = runs, panels = { "ankle_power" }, height = 420,
      title = "Fig. 4: ankle power, analysed stride (step " .. o.step .. ")" })
  end)
else
  skipped[#skipped + 1] = "fig3/fig4: no configuration has an analysed stride"
end
for _, c in ipairs(P.CONFIGS) do
  local r = results[c.key]
  if r.filmstrip then figs[#figs + 1] = r.filmstrip
  elseif o.filmstrip then skipped[#skipped + 1] = c.key .. "/filmstrip.png: " .. tostring(r.filmstrip_skipped) end
end
-- all configurations in one filmstrip, a labelled row each (% of each stride)
if o.filmstrip then
  local keys = {}
  for _, c in ipairs(P.CONFIGS) do keys[#keys + 1] = c.key end
  local p, why = R.filmstrip_rows(root, keys, root .. "/filmstrip_all.png")
  if p then figs[#figs + 1] = p else skipped[#skipped + 1] = "filmstrip_all.png: " .. tostring(why) end
end

-- index.html: the four runs side by side, the Table and the findings (-D report=1)
local report = require("nms.output.report")
local index
if report.enabled() then
  local cfgs = {}
  for _, c in ipairs(P.CONFIGS) do
    local r = results[c.key]
    cfgs[#cfgs + 1] = { key = c.key, name = c.name, colour = PP.COLOURS[c.key], summary = r,
      cycle = r.has_metrics and PP.read_cycle(root .. "/" .. c.key) or nil }
  end
  local bytes
  index, bytes = report.write_index(root, { configs = cfgs, rows = findings.TABLE_ROWS, findings = F, header = header,
    frames = o.frames and true or false })
  figs[#figs + 1] = ("%s (%.0f kB)"):format(index, bytes / 1000)
end

nms.write_json(root .. "/paper.json", { options = R.plain(o), springs = springs, results = results, findings = F,
  ankle_way = way,
  wall_s = R.now() - t0, runs_wall_s = t_runs })

print()
print("# Global gait measures and ankle power analysis")
print(header)
print(md)
print("The paper's findings:")
print(findings.findings_text(F))
print(("The paper's findings read on the steady gait (both legs from step %d):"):format(o.steady_step))
print(findings.findings_text(F_steady))
print()
print("figures: " .. table.concat(figs, ", "))
for _, s in ipairs(skipped) do print("skipped " .. s) end
print(("outputs in %s/ (runs %.1f s, total %.1f s wall)"):format(root, t_runs, R.now() - t0))
if index then print("report: " .. index) end
-- a configuration that could not be run (an error, a crash, a timeout, a
-- full disk) is not a result: exit 1 naming it, after every output is written
local names, perr = {}, {}
for i, c in ipairs(P.CONFIGS) do names[i], perr[i] = c.key, errs[i] or results[c.key].error end
nms.fail_parts("paper", perr, #P.CONFIGS, names)
