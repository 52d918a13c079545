-- nms.paper.figures: the paper's figures from the outputs of the four
-- configurations (nms.paper.run_config.run's folders), drawn with nms.plot's gnuplot
-- helpers: Figure 2 (force-length loops), Figures 3 and 4 (joint angles and
-- ankle power over the gait cycle against a human band).
--
--   local PP = require("nms.paper.figures")
--   PP.plot_cycles{out = "fig3.png", runs = {{key, label, cycle = PP.read_cycle(dir), side}}, panels = {"hip", "knee", "ankle"}}
local plot = require("nms.output.plot")

local E = {}
local gq, run_gnuplot = plot.gq, plot.run_gnuplot

-- the data files: 8 significant digits
local function write_dat(path, cols) return plot.write_dat(path, cols, "%.8g") end

-- a configuration's colour in every figure
E.COLOURS = { ref = "#e67e22", nms1 = "#2e86c1", nms2 = "#27ae60", nms3 = "#8e44ad" }

-- cycle.csv (or another CSV file name) of a run as {col = list}
function E.read_cycle(dir, file)
  local path = dir .. "/" .. (file or "cycle.csv")
  local f = io.open(path, "rb")
  if not f then return nil end
  f:close()
  local csv = plot.read_csv(path)
  local t = {}
  for i, name in ipairs(csv.header) do
    local c = {}
    for k, row in ipairs(csv.rows) do c[k] = row[i] end
    t[name] = c
  end
  return t
end

-- Figure 3 / 4: panels over the gait cycle, every configuration's line over
-- the human mean +- SD band (plot.references.falisse).
--   E.plot_cycles{out=, title=, runs = {{key, label, dir, side}}, panels = {"hip","knee","ankle"} or {"ankle_power"}, mass = 80}
function E.plot_cycles(opts)
  local ref = plot.references[opts.reference or "falisse"]
  local refcsv = plot.read_csv(nms.home .. "/" .. ref.file)
  local function col(csv, name)
    local i = csv.index[name]
    local out = {}
    for k, row in ipairs(csv.rows) do out[k] = row[i] end
    return out
  end
  local ylabels = { hip = "hip flexion (deg)", knee = "knee flexion (deg)", ankle = "ankle dorsiflexion (deg)",
    ankle_power = "ankle power (W/kg)" }
  local dats, lines = {}, {}
  local n = #opts.panels
  lines[#lines + 1] = plot.terminal(opts.width or 900, opts.height or 300 * n)
  lines[#lines + 1] = ("set multiplot layout %d,1 title %s"):format(n, gq(opts.title or ""))
  lines[#lines + 1] = "set grid; set xrange [0:100]; set key outside right font ',9'"
  for pi, panel in ipairs(opts.panels) do
    local items = {}
    local rs = ref[panel]
    if rs then
      local m, s, sc = col(refcsv, rs.mean), col(refcsv, rs.sd), rs.sd_scale or 1
      local lo, hi = {}, {}
      for i = 1, #m do lo[i], hi[i] = m[i] - s[i] * sc, m[i] + s[i] * sc end
      local d = write_dat(("%s.ref%d.dat"):format(opts.out, pi), { col(refcsv, "gait_cycle_pct"), lo, hi, m })
      dats[#dats + 1] = d
      items[#items + 1] = ("%s using 1:2:3 with filledcurves fc rgb '#d5dbe3' fs solid 1.0 noborder title %s"):format(gq(d), gq("human " .. ref.label:gsub(", mean.*", "")))
      items[#items + 1] = ("%s using 1:4 with lines lw 1.5 dt 2 lc rgb '#5a6b80' notitle"):format(gq(d))
    end
    for ri, run in ipairs(opts.runs) do
      local cyc = run.cycle
      local side = run.side
      local y
      if cyc then
        if panel == "ankle_power" then
          local p = cyc["ankle_power_" .. side .. "_W"]
          if p then y = {}; for i = 1, #p do y[i] = p[i] / (opts.mass or 80) end end
        else
          local a = cyc[panel .. "_angle_" .. side .. "_deg"]
          if a then y = plot.to_clinical(panel, a) end
        end
      end
      if y then
        local d = write_dat(("%s.%d.%d.dat"):format(opts.out, pi, ri), { cyc.gait_cycle_pct, y })
        dats[#dats + 1] = d
        items[#items + 1] = ("%s using 1:2 with lines lw 2.2 lc rgb '%s' title %s"):format(gq(d),
          E.COLOURS[run.key] or "#000000", gq(run.label))
        local to = run.toe_off_pct
        if to then
          lines[#lines + 1] = ("set arrow %d from %.3f, graph 0 to %.3f, graph 1 nohead lc rgb '%s' dt 3"):format(ri, to, to,
            E.COLOURS[run.key] or "#000000")
        end
      end
    end
    lines[#lines + 1] = "set ylabel " .. gq(ylabels[panel] or panel)
    lines[#lines + 1] = "set xlabel " .. gq(pi == n and "gait cycle (% of the analysed stride; dotted: toe-off)" or "")
    if #items > 0 then lines[#lines + 1] = "plot " .. table.concat(items, ", ") end
    lines[#lines + 1] = "unset arrow"
  end
  lines[#lines + 1] = "unset multiplot"
  return run_gnuplot(opts.out, table.concat(lines, "\n"), dats)
end

-- Figure 2: force-length loops of one muscle over the analysed stride,
-- NMS-ref in orange, the spring configuration's curve and the ideal spring
-- line F = k (l - l0)+ in black; triangles at touch-down (first sample) and
-- toe-off.
--   E.plot_force_length{out=, muscle="GAS", ref={fl, toe_off_pct}, spring_run={fl, label, toe_off_pct} or nil,
--       spring={k_N_per_m, l0_m}}   (fl = E.read_cycle(dir, "force_length.csv"))
function E.plot_force_length(opts)
  local mus = opts.muscle
  local dats, items = {}, {}
  local lines = { plot.terminal(800, 550), "set grid; set key top left",
    "set title " .. gq(opts.title or (mus .. " force-length over the analysed stride")),
    "set xlabel 'MTU length (m)'", "set ylabel 'force (N)'" }
  local lmin, lmax = math.huge, -math.huge
  local function add_run(run, colour, label, idx)
    local cyc = run and run.fl
    if not cyc then return end
    local l, F = cyc["lmtu_" .. mus .. "_m"], cyc["F_" .. mus .. "_N"]
    if not (l and F) then return end
    for i = 1, #l do lmin = math.min(lmin, l[i]); lmax = math.max(lmax, l[i]) end
    local d = write_dat(("%s.%d.dat"):format(opts.out, idx), { l, F })
    dats[#dats + 1] = d
    items[#items + 1] = ("%s using 1:2 with lines lw 2.2 lc rgb '%s' title %s"):format(gq(d), colour, gq(label))
    items[#items + 1] = ("%s every ::0::0 using 1:2 with points pt 9 ps 1.6 lc rgb '%s' notitle"):format(gq(d), colour)
    local to = run.toe_off_pct
    if to then
      local k = #l
      for i = 1, #l do if cyc.pct[i] >= to - 1e-9 then k = i; break end end
      local dt = write_dat(("%s.%d.to.dat"):format(opts.out, idx), { { l[k] }, { F[k] } })
      dats[#dats + 1] = dt
      items[#items + 1] = ("%s using 1:2 with points pt 11 ps 1.6 lc rgb '%s' notitle"):format(gq(dt), colour)
    end
  end
  add_run(opts.ref, E.COLOURS.ref, "NMS-ref (MTU)", 1)
  if opts.spring_run then add_run(opts.spring_run, "#000000", opts.spring_run.label, 2) end
  if opts.spring and lmin < lmax then
    local k, l0 = opts.spring.k_N_per_m, opts.spring.l0_m
    local xs, ys = {}, {}
    for i = 0, 50 do
      local l = lmin + (lmax - lmin) * i / 50
      xs[#xs + 1] = l
      ys[#ys + 1] = l > l0 and k * (l - l0) or 0
    end
    local d = write_dat(opts.out .. ".line.dat", { xs, ys })
    dats[#dats + 1] = d
    items[#items + 1] = ("%s using 1:2 with lines lw 1.2 dt 2 lc rgb '#000000' title %s"):format(gq(d),
      gq(("spring k %.0f N/mm, l0 %.4f m"):format(k / 1000, l0)))
  end
  if #items == 0 then return nil, "no force-length data" end
  lines[#lines + 1] = "plot " .. table.concat(items, ", ")
  return run_gnuplot(opts.out, table.concat(lines, "\n"), dats)
end

return E
