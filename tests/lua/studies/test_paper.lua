-- The paper's Table writer and the findings logic (scripts/nms/paper/findings.lua)
-- on synthetic metric sets: one where every finding holds (the paper's own
-- numbers), one with the metabolic order violated, one where NMS-2 falls,
-- tolerance edges; the spring sources; nothing raises for a missing or fallen
-- configuration.
local T = require("nms.test")
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local findings = require("nms.paper.findings")
local gait = nms.gait

-- a result set from the paper's table (NMS-ref push-off 37 %, double hump in 2 and 3)
local function paper_set()
  local res = {}
  for _, c in ipairs(P.CONFIGS) do
    local m = {}
    for k, v in pairs(gait.paper[c.name]) do m[k] = v end
    m.ankle_double_hump = (c.key == "nms2" or c.key == "nms3") and 1 or 0
    m.apo_onset_pct = m.apo_onset_pct or 45
    -- the paper's ankle values are stance values
    for _, k in ipairs({ "ankle_e_pos", "ankle_e_neg", "ankle_e_tot" }) do m[k .. "_stance_J"] = m[k .. "_J"] end
    m.ankle_p_max_stance_W, m.ankle_p_min_stance_W, m.ankle_ppa_stance = m.ankle_p_max_W, m.ankle_p_min_W, m.ankle_ppa
    -- the hump's dip in the first half of the final double support (50..60 %)
    if m.ankle_double_hump == 1 then
      m.contra_strike_pct, m.toe_off_pct, m.ankle_hump_dip_pct, m.ankle_hump_early_ds = 50, 60, 53, 1
    end
    local steady = {}
    for k, v in pairs(m) do steady[k] = v end
    res[c.key] = { config = c.key, name = c.name, walked = true, sim_time_s = 20, duration_s = 20, metrics = m,
      steady = steady, has_metrics = true }
  end
  return res
end
local function by_id(F) local t = {} for _, f in ipairs(F) do t[f.id] = f end return t end

-- 1. all hold
local F = findings.findings(paper_set())
T.check("six findings", #F == 6, tostring(#F))
for _, f in ipairs(F) do T.check("paper numbers: " .. f.id .. " held", f.held, f.detail) end
local text = findings.findings_text(F)
T.check("printed as held", select(2, text:gsub("held ", "")) >= 6 and not text:find("did not hold", 1, true))
T.check("the Pmax ratios are stated", by_id(F).pmax_ratio.detail:find("1.83", 1, true)
  and by_id(F).pmax_ratio.detail:find("1.93", 1, true), by_id(F).pmax_ratio.detail)
T.check("the NMS-3 drop is stated (20.3 %)", by_id(F).metab_drop_nms3.detail:find("20.3 %", 1, true), by_id(F).metab_drop_nms3.detail)

-- 2. metabolic order violated (NMS-1 below NMS-2)
local res = paper_set()
res.nms1.metrics.metabolic_w_per_kg = 5.2
local f2 = by_id(findings.findings(res))
T.check("order violated: metab_order did not hold", not f2.metab_order.held and f2.metab_order.detail:find("violated", 1, true),
  f2.metab_order.detail)
T.check("order violated: the others still hold", f2.all_walk.held and f2.metab_drop_nms3.held and f2.pmax_ratio.held
  and f2.double_hump.held and f2.ref_apo_early.held)
res.nms1.metrics.metabolic_w_per_kg = 5.3 -- equal is not "falls"
T.check("equal costs: the order did not hold", not by_id(findings.findings(res)).metab_order.held)

-- 3. NMS-2 falls: everything that needs it did not hold, with the fall named
res = paper_set()
res.nms2.walked, res.nms2.fall_time_s, res.nms2.fall_reason = false, 4.1, "centre of mass below 0.50 m"
local f3 = by_id(findings.findings(res))
for _, id in ipairs({ "all_walk", "metab_order", "pmax_ratio", "double_hump" }) do
  T.check("NMS-2 fell: " .. id .. " did not hold", not f3[id].held and f3[id].detail:find("NMS-2 fell at 4.10 s", 1, true),
    f3[id].detail)
end
T.check("NMS-2 fell: findings without NMS-2 still hold", f3.metab_drop_nms3.held and f3.ref_apo_early.held)
T.check("did not hold is printed", findings.findings_text(findings.findings(res)):find("did not hold", 1, true) ~= nil)

-- 4. tolerance edges
res = paper_set()
res.nms2.metrics.ankle_p_max_W = 2.2 * res.ref.metrics.ankle_p_max_W
T.check("Pmax ratio 2.2: did not hold", not by_id(findings.findings(res)).pmax_ratio.held)
res = paper_set()
res.nms3.metrics.metabolic_w_per_kg = 0.95 * res.ref.metrics.metabolic_w_per_kg
T.check("NMS-3 only 5 % cheaper: the 20 % finding did not hold", not by_id(findings.findings(res)).metab_drop_nms3.held)
res = paper_set()
res.ref.metrics.apo_onset_pct = 46
T.check("NMS-ref push-off at 46 %: did not hold", not by_id(findings.findings(res)).ref_apo_early.held)
res = paper_set()
res.nms3.metrics.ankle_double_hump = 0
T.check("no double hump in NMS-3: did not hold", not by_id(findings.findings(res)).double_hump.held)
res = paper_set()
res.nms3.metrics.metabolic_w_per_kg = nil
local ok, f5 = pcall(findings.findings, res)
T.check("a missing metric does not raise and did not hold", ok and not by_id(f5).metab_order.held
  and by_id(f5).metab_order.detail:find("has no metabolic_w_per_kg", 1, true))
res = paper_set()
res.nms3 = nil
ok, f5 = pcall(findings.findings, res)
T.check("a configuration not run does not raise", ok and not by_id(f5).all_walk.held
  and by_id(f5).all_walk.detail:find("NMS-3 not run", 1, true))

-- 5. the Table: Markdown
res = paper_set()
res.nms2 = { config = "nms2", name = "NMS-2", walked = false, fall_time_s = 4.1, fall_reason = "x", metrics = {} }
local md = findings.table_markdown(res)
local lines = {}
for l in md:gmatch("[^\n]+") do lines[#lines + 1] = l end
T.check("markdown: header, rule, status and one line per row", #lines == 3 + #findings.TABLE_ROWS, tostring(#lines))
T.check("markdown: the four configurations, ours beside the paper", lines[1]:find("NMS-ref ours | paper", 1, true)
  and lines[1]:find("NMS-3 ours | paper", 1, true))
T.check("markdown: v_HAT row ours = paper = 1.30 for NMS-ref", md:find("| v_HAT | m/s | 1.30 | 1.30 | +0 % |", 1, true) ~= nil)
T.check("markdown: the fallen NMS-2 shows its fall and dashes", lines[3]:find("fell at 4.10 s", 1, true)
  and md:find("| P_max | W | 157.50 | 157.50 | +0 % | 142.00 | 142.00 | +0 % | - | 288.80 | - |", 1, true), lines[3])
T.check("markdown: the relative error of a cell, by hand: 1.30 against 1.20 is +8 %",
  findings.relerr(1.3, 1.2) == "+8 %" and findings.relerr(-14.7, -10.8) == "-36 %" and findings.relerr(nil, 1) == "-"
  and findings.relerr(1, 0) == "-", findings.relerr(1.3, 1.2))
for _, r in ipairs({ "v_HAT", "t_s", "DF", "E_metab", "dE+", "dE-", "dE_tot", "P_max", "P_min", "P_PA" }) do
  T.check("markdown: row " .. r, md:find("| " .. r .. " |", 1, true) ~= nil)
end
local cols = select(2, lines[1]:gsub("|", "")) - 1
local same = true
for _, l in ipairs(lines) do if select(2, l:gsub("|", "")) - 1 ~= cols then same = false end end
T.check("markdown: every line has the same number of cells", same)

-- 6. the Table: CSV
local csv = findings.table_csv(res)
local rows = {}
for l in csv:gmatch("[^\n]+") do rows[#rows + 1] = l end
T.check("csv: header + walked + fall time + rows", #rows == 3 + #findings.TABLE_ROWS, tostring(#rows))
T.check("csv: header", rows[1] == "key,measure,unit,ref_ours,ref_paper,nms1_ours,nms1_paper,nms2_ours,nms2_paper,nms3_ours,nms3_paper", rows[1])
local nf = true
for _, l in ipairs(rows) do if select(2, (l .. ","):gsub(",", "")) ~= 11 then nf = false end end
T.check("csv: 11 fields on every line", nf)
T.check("csv: walked 1,1,1,1,0,1,1,1", rows[2] == "walked,walked,0/1,1,1,1,1,0,1,1,1", rows[2])
T.check("csv: P_max numbers", csv:find("ankle_p_max_W,P_max,W,157.5,157.5,142,142,,288.8,304.7,304.7", 1, true) ~= nil)

-- 7. findings markdown
local fm = findings.findings_markdown(findings.findings(res), "synthetic")
T.check("findings.md: a table with held and did not hold", fm:find("**held**", 1, true) and fm:find("**did not hold**", 1, true))

-- 8. springs: paper, overrides, a fit table
local sp = SF.springs({ springs = "paper" })
T.check("paper springs 60 N/mm 0.440 m, 200 N/mm 0.290 m", sp.GAS.k_N_per_m == 60e3 and sp.GAS.l0_m == 0.440
  and sp.SOL.k_N_per_m == 200e3 and sp.SOL.l0_m == 0.290)
sp = SF.springs({ springs = "paper", override = { SOL = { k_N_per_m = 600e3 } } })
T.check("an override changes one value", sp.SOL.k_N_per_m == 600e3 and sp.SOL.l0_m == 0.290 and sp.GAS.k_N_per_m == 60e3)
local m = SF.muscles(P.config("nms3"), SF.springs({ springs = "paper" }), { after_steps = 3 })
T.check("NMS-3 muscles: both springs, after the third step", m.GAS.mode == "spring" and m.SOL.mode == "spring"
  and m.SOL.k == 200e3 and m.GAS.after_steps == 3 and m.SOL.engage == "paper")
T.check("NMS-ref muscles: no override", next(SF.muscles(P.config("ref"), sp)) == nil)
ok = pcall(SF.springs, { springs = "bogus" })
T.check("an unknown spring source is an error", not ok)

-- 9. the readable Lua source of a value (as regression scenes are written) round trip
local t = { a = 1.25, b = { 1, 2, 3 }, c = "x\"y", d = { e = { 0.1, 0.02 } }, f = false }
local back = load("return " .. nms.serialize.encode(t, { pretty = true, number = "%.10g" }))()
T.check("to_lua round trip", back.a == 1.25 and back.b[3] == 3 and back.c == "x\"y" and back.d.e[2] == 0.02 and back.f == false)
-- the findings in the paper's own terms
res = paper_set()
res.nms1.metrics.ankle_double_hump = 1
T.check("finding 5: a double hump in NMS-1 too breaks its specificity", not by_id(findings.findings(res)).double_hump.held,
  by_id(findings.findings(res)).double_hump.detail)
res = paper_set()
res.nms3.metrics.ankle_hump_dip_pct, res.nms3.metrics.ankle_hump_early_ds = 57, 0
T.check("finding 5: NMS-3's dip in the second half of the double support did not hold",
  not by_id(findings.findings(res)).double_hump.held)
res = paper_set()
res.nms3.steady.ankle_p_max_W = 2.2 * res.ref.steady.ankle_p_max_W
T.check("finding 4: a steady-gait ratio of 2.2 did not hold (the sixth step alone is not enough)",
  not by_id(findings.findings(res)).pmax_ratio.held)
res = paper_set()
res.ref.steady = nil
local f4 = by_id(findings.findings(res)).pmax_ratio
T.check("finding 4: no steady gait measured did not hold, and says so", not f4.held and f4.detail:find("not measured", 1, true),
  f4.detail)
res = paper_set()
res.nms3.metrics.metabolic_w_per_kg = 0.72 * res.ref.metrics.metabolic_w_per_kg
T.check("finding 3: a 28 % drop is outside the paper's 20 +- 5", not by_id(findings.findings(res)).metab_drop_nms3.held)
res.nms3.metrics.metabolic_w_per_kg = 0.78 * res.ref.metrics.metabolic_w_per_kg
T.check("finding 3: a 22 % drop holds", by_id(findings.findings(res)).metab_drop_nms3.held)
res = paper_set()
res.nms1.metrics.apo_onset_pct = 46
T.check("finding 6: NMS-1's push-off at 46 % did not hold", not by_id(findings.findings(res)).ref_apo_early.held)
-- the Table's cells within 10 %: the paper's own numbers are all 36
local n, all = findings.cells(paper_set(), 0.10)
T.check("the paper's own numbers: 36 of 36 cells within 10 %", n == 36 and all == 36, ("%d of %d"):format(n, all))
res = paper_set()
res.ref.metrics.v_hat_mps = 1.3 * 1.11
T.check("an 11 % error takes a cell out", (findings.cells(res, 0.10)) == 35)
T.check("the steady gait's cells are counted from its own values", (findings.cells(res, 0.10, "steady")) == 36)
res.nms2.steady.ankle_p_max_stance_W = 288.8 * 0.85
res.nms2.steady.duty_factor = 0.6 * 1.2
T.check("two steady cells off: 34 of 36", (findings.cells(res, 0.10, "steady")) == 34)
res.nms3.steady = nil
T.check("no steady gait measured: its 9 cells count as off", (findings.cells(res, 0.10, "steady")) == 25)
T.finish()
