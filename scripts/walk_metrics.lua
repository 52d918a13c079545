-- Demo: walk the default gains (-D gains=seed_ref for the seed's) 10 s,
-- analyse the paper's sixth step with nms.gait and print ours beside the
-- paper's NMS-ref values.
--   build/nms run scripts/walk_metrics.lua [-D duration=10] [-D step=6] [-D side=l|r]
--     [-D dt=0.000125] [-D integration=implicit|explicit] [-D every=8] [-D cycle=1 (writes cycle.csv to the output folder)]
local gait = nms.gait or require("nms.analysis.gait")
local sim = nms.load(nms.walker.scene(), nms.walker.overrides({ dt = nms.params.dt }))
nms.muscles.attach(sim, { gains = nms.param("gains", nms.walker.DEFAULT_GAINS) })
sim:record({ every = nms.param("every", math.max(1, math.floor(0.001 / sim:dt() + 0.5))) })
sim:run(nms.param("duration", 10))
print(("run: t = %.3f s, status %s"):format(sim:time(), tostring(sim:status())))
local s = sim:series()

local side = nms.params.side
local ev = gait.events(s)
local line = {}
for _, st in ipairs(ev.steps) do line[#line + 1] = ("%d%s@%.3f"):format(st.n, st.side, st.t_s) end
print("steps: " .. table.concat(line, " "))

local m, st = gait.analyse(s, { step = nms.param("step", 6), side = side, mass = 80 })
print(("analysed stride: step %d, side %s, %.3f .. %.3f s (toe-off %.3f s)"):format(
  st.step, st.side, st.t_start_s, st.t_end_s, m.toe_off_s or -1))
print(gait.markdown_table(gait.compare(gait.table_row(m), gait.paper["NMS-ref"]),
  { ours = "ours", paper = "NMS-ref (paper)" }))
local extra = { "stance_time_s", "ankle_peak_pct", "ankle_p_min_pct", "apo_onset_thresh_pct",
  "ankle_e_pos_stance_J", "ankle_e_neg_stance_J", "ankle_double_hump" }
for _, k in ipairs(extra) do print(("  %-22s %s"):format(k, tostring(m[k]))) end

for _, mus in ipairs({ "GAS", "SOL" }) do
  local f = gait.spring_fit(s, st, mus)
  local p = gait.paper_springs[mus]
  print(("spring fit %s: k_raw %.1f N/mm -> k %.0f N/mm (paper %.0f), l0_raw %.4f m (paper %.3f), " ..
    "l0 at rounded k %.4f m; F %.0f N @ l %.4f m -> F %.0f N @ l %.4f m"):format(mus,
    f.k_raw_N_per_mm, f.k_N_per_mm, p.k_N_per_m / 1000, f.l0_raw_m, p.l0_m, f.l0_kround_m,
    f.f_min_N, f.l_at_f_min_m, f.f_max_N, f.l_at_f_max_m))
end

-- the other strides, to see how steady the walk is
print("all strides (step: side t0 T DF v metab dE+ dE- Pmax Pmin APO):")
for n = 1, #ev.steps do
  local ok, mm, ss = pcall(gait.analyse, s, { step = n })
  if ok and ss.step == n then
    print(("  %2d %s %.3f %.3f %.3f %.3f %.2f %.1f %.1f %.1f %.1f %.1f"):format(n, ss.side, ss.t_start_s,
      mm.stride_time_s, mm.duty_factor or 0 / 0, mm.v_hat_mps, mm.metabolic_w_per_kg, mm.ankle_e_pos_J,
      mm.ankle_e_neg_J, mm.ankle_p_max_W, mm.ankle_p_min_W, mm.apo_onset_pct or 0 / 0))
  end
end

if nms.param("cycle", false) then
  local dir = nms.out_dir or "."
  nms.mkdir(dir)
  local path = dir .. "/cycle.csv"
  gait.write_cycle_csv(path, gait.cycle(s, st))
  print("wrote " .. path)
end
