-- nms.paper.findings: the paper's Table and its findings from the results of the
-- four configurations ({ref = r, nms1 = r, ...} as nms.paper.run_config.run returns
-- them; any may be missing): the Table as markdown and CSV, each finding held
-- or not against the tolerances of nms.paper.data.FINDING_TOL. A finding that
-- needs a configuration which fell did not hold.
--
--   local F = require("nms.paper.findings")
--   print(F.table_markdown(results))
--   print(F.findings_text(F.findings(results)))
local P = require("nms.paper.data")
local R = require("nms.paper.run_config")

local E = {}
local fmtnum = R.fmt
local by = {}
for _, c in ipairs(P.CONFIGS) do by[c.key] = c end

-- ---------------------------------------------------------------- the Table
-- rows of the seed's table, then the push-off timing of its Results text
E.TABLE_ROWS = {}
for _, r in ipairs(P.ROWS) do E.TABLE_ROWS[#E.TABLE_ROWS + 1] = r end
E.TABLE_ROWS[#E.TABLE_ROWS + 1] = { key = "ankle_double_hump", name = "double hump", unit = "0/1" }
for _, r in ipairs(P.STANCE_ROWS) do E.TABLE_ROWS[#E.TABLE_ROWS + 1] = r end

-- relative error of ours against the paper's value, (ours - paper) / |paper|
-- as in nms.gait.compare: "+8 %", or "-"
local function relerr(ours, paper)
  if type(ours) ~= "number" or type(paper) ~= "number" or paper == 0 then return "-" end
  return ("%+.0f %%"):format(100 * (ours - paper) / math.abs(paper))
end
E.relerr = relerr

-- E.table_markdown(results) where results = {ref = r, nms1 = r, ...} (any may be missing)
function E.table_markdown(results)
  local head = { "| measure | unit |" }
  local sep = { "|---|---|" }
  for _, c in ipairs(P.CONFIGS) do
    head[#head + 1] = (" %s ours | paper | err |"):format(c.name)
    sep[#sep + 1] = "---:|---:|---:|"
  end
  local out = { table.concat(head), table.concat(sep) }
  local st = { "| status | |" }
  for _, c in ipairs(P.CONFIGS) do
    local r = results[c.key]
    local s = "not run"
    if r then
      s = r.walked and R.status(r) or (r.fall_time_s and ("fell at %.2f s"):format(r.fall_time_s) or R.status(r))
    end
    st[#st + 1] = (" %s | walked | |"):format((s:gsub("|", "/")))
  end
  out[#out + 1] = table.concat(st)
  for _, row in ipairs(E.TABLE_ROWS) do
    local line = { ("| %s | %s |"):format(row.name, row.unit) }
    for _, c in ipairs(P.CONFIGS) do
      local r = results[c.key]
      local ours = r and r.metrics and r.metrics[row.key]
      local paper = P.TABLE[c.name] and P.TABLE[c.name][row.paper or row.key]
      local d = (row.key == "apo_onset_pct" or row.key == "toe_off_pct") and 1 or 2
      if row.key == "ankle_double_hump" then d = 0 end
      line[#line + 1] = (" %s | %s | %s |"):format(fmtnum(ours, d), fmtnum(paper, d), relerr(ours, paper))
    end
    out[#out + 1] = table.concat(line)
  end
  return table.concat(out, "\n") .. "\n"
end

local function csvnum(v)
  if type(v) ~= "number" then return "" end
  if v ~= v then return "nan" end
  return ("%.6g"):format(v)
end

function E.table_csv(results)
  local head = { "key", "measure", "unit" }
  for _, c in ipairs(P.CONFIGS) do head[#head + 1] = c.key .. "_ours"; head[#head + 1] = c.key .. "_paper" end
  local out = { table.concat(head, ",") }
  local function add(key, name, unit, f)
    local line = { key, name, unit }
    for _, c in ipairs(P.CONFIGS) do
      local o, p = f(c, results[c.key])
      line[#line + 1] = csvnum(o)
      line[#line + 1] = csvnum(p)
    end
    out[#out + 1] = table.concat(line, ",")
  end
  add("walked", "walked", "0/1", function(_, r) return r and (r.walked and 1 or 0) or nil, 1 end)
  add("fall_time_s", "fall time", "s", function(_, r) return r and r.fall_time_s or nil, nil end)
  for _, row in ipairs(E.TABLE_ROWS) do
    add(row.key, row.name, row.unit, function(c, r)
      return r and r.metrics and r.metrics[row.key], P.TABLE[c.name] and P.TABLE[c.name][row.paper or row.key]
    end)
  end
  return table.concat(out, "\n") .. "\n"
end

-- ---------------------------------------------------------------- findings
-- the tolerances (nms.paper.data.FINDING_TOL)
E.FINDING_TOL = P.FINDING_TOL

-- Each finding below is a function (results, tol) -> {id, text, held = bool,
-- detail}, the list FINDINGS in the order E.findings reports them.

-- true if every configuration of keys walked with a number for every metric
-- of fields; else false and why not
local function need(results, keys, fields)
  for _, k in ipairs(keys) do
    local r = results[k]
    local name = by[k] and by[k].name or k
    if not r then return false, name .. " was not run" end
    if not r.walked then return false, name .. " " .. R.status(r) end
    for _, f in ipairs(fields or {}) do
      if type(r.metrics and r.metrics[f]) ~= "number" then return false, name .. " has no " .. f end
    end
  end
  return true
end

local function finding(id, text, ok, detail) return { id = id, text = text, held = ok and true or false, detail = detail } end

-- 1. all four walk
local function all_walk(results)
  local bad = {}
  for _, c in ipairs(P.CONFIGS) do
    local r = results[c.key]
    if not (r and r.walked) then bad[#bad + 1] = c.name .. " " .. (r and R.status(r) or "not run") end
  end
  local dur = results.ref and results.ref.duration_s
  return finding("all_walk", "all four configurations walk" .. (dur and (" the full %g s"):format(dur) or ""),
    #bad == 0, #bad == 0 and "NMS-ref, NMS-1, NMS-2, NMS-3 walked" or table.concat(bad, "; "))
end

-- 2. metabolic order
local function metab_order(results)
  local keys = { "ref", "nms1", "nms2", "nms3" }
  local ok, why = need(results, keys, { "metabolic_w_per_kg" })
  local detail = why
  if ok then
    local v = {}
    for i, k in ipairs(keys) do v[i] = results[k].metrics.metabolic_w_per_kg end
    ok = v[1] > v[2] and v[2] > v[3] and v[3] > v[4]
    detail = ("E_metab %s > %s > %s > %s W/kg (paper 5.9 > 5.5 > 5.3 > 4.7)"):format(
      fmtnum(v[1]), fmtnum(v[2]), fmtnum(v[3]), fmtnum(v[4]))
    if not ok then detail = detail .. ": order violated" end
  end
  return finding("metab_order", "metabolic cost falls NMS-ref > NMS-1 > NMS-2 > NMS-3", ok, detail)
end

-- 3. about 20 % for NMS-3
local function metab_drop_nms3(results, tol)
  local ok, why = need(results, { "ref", "nms3" }, { "metabolic_w_per_kg" })
  local detail = why
  if ok then
    local drop = 1 - results.nms3.metrics.metabolic_w_per_kg / results.ref.metrics.metabolic_w_per_kg
    ok = drop >= tol.metab_drop_nms3[1] and drop <= tol.metab_drop_nms3[2]
    detail = ("NMS-3 %.1f %% below NMS-ref (paper 20 %%; held within %.0f..%.0f %%)"):format(100 * drop,
      100 * tol.metab_drop_nms3[1], 100 * tol.metab_drop_nms3[2])
  end
  return finding("metab_drop_nms3", "metabolic cost of NMS-3 about 20 % below NMS-ref", ok, detail)
end

-- NMS-2's and NMS-3's value over NMS-ref's, get(key) the value; nil if one is missing
local function ratios(get)
  local a, b, c = get("ref"), get("nms2"), get("nms3")
  if not (a and b and c) then return nil end
  return b / a, c / a
end

-- 4. Pmax of NMS-2 and NMS-3 about 1.8 x NMS-ref, at the sixth step and in the steady gait
local function pmax_ratio(results, tol)
  local ok, why = need(results, { "ref", "nms2", "nms3" }, { "ankle_p_max_W" })
  local detail = why
  if ok then
    local lo, hi = tol.pmax_ratio[1], tol.pmax_ratio[2]
    local s2, s3 = ratios(function(k) return results[k].metrics.ankle_p_max_W end)
    local t2, t3 = ratios(function(k) return results[k].steady and results[k].steady.ankle_p_max_W end)
    local function inb(x) return x and x >= lo and x <= hi end
    ok = inb(s2) and inb(s3) and inb(t2) and inb(t3)
    detail = ("Pmax NMS-2 / NMS-ref %.2f, NMS-3 / NMS-ref %.2f at the sixth step; %s in the steady gait " ..
      "(paper 1.83, 1.93; held within %.1f..%.1f)"):format(s2, s3,
      t2 and ("%.2f, %.2f"):format(t2, t3) or "not measured (the run is too short for the steady strides)", lo, hi)
  end
  return finding("pmax_ratio", "Pmax of NMS-2 and NMS-3 about 1.8 x NMS-ref (sixth step and steady gait)", ok, detail)
end

-- 5. double hump: NMS-2 and NMS-3 only, interrupted in the first half of the final double support
local function double_hump(results)
  local ok, why = need(results, { "ref", "nms1", "nms2", "nms3" }, { "ankle_double_hump" })
  local detail = why
  if ok then
    local parts = {}
    ok = true
    for _, k in ipairs({ "ref", "nms1", "nms2", "nms3" }) do
      local m = results[k].metrics
      local want = (k == "nms2" or k == "nms3")
      local has = m.ankle_double_hump == 1
      local early = m.ankle_hump_early_ds == 1
      local good = want and (has and early) or (not want and not has)
      ok = ok and good
      local txt = has and (("yes, dip at %s %% (final double support %s..%s %%)"):format(fmtnum(m.ankle_hump_dip_pct, 1),
        fmtnum(m.contra_strike_pct, 1), fmtnum(m.toe_off_pct, 1))) or "no"
      parts[#parts + 1] = by[k].name .. " " .. txt
    end
    detail = table.concat(parts, "; ")
  end
  return finding("double_hump", "a double-hump push-off in NMS-2 and NMS-3 only, interrupted in the first half of the final double support",
    ok, detail)
end

-- 6. NMS-ref and NMS-1 push off before the human's 45 %
local function ref_apo_early(results, tol)
  local ok, why = need(results, { "ref", "nms1" }, { "apo_onset_pct" })
  local detail = why
  if ok then
    local a, b = results.ref.metrics.apo_onset_pct, results.nms1.metrics.apo_onset_pct
    ok = a < tol.ref_apo_onset_max_pct and b < tol.ref_apo_onset_max_pct
    detail = ("push-off starts at %.1f %% (NMS-ref) and %.1f %% (NMS-1) of the stride (paper 37, 40 %%; human 45 %%)"):format(a, b)
  end
  return finding("ref_apo_early", "the NMS-ref and NMS-1 push-off starts before the human's 45 % of the stride", ok, detail)
end

local FINDINGS = { all_walk, metab_order, metab_drop_nms3, pmax_ratio, double_hump, ref_apo_early }

-- E.findings(results) -> list of {id, text, held = bool, detail}
function E.findings(results, tol)
  tol = tol or E.FINDING_TOL
  local F = {}
  for _, f in ipairs(FINDINGS) do F[#F + 1] = f(results, tol) end
  return F
end

-- The Table's cells against the paper: v, t_s, DF, E_metab and the ankle's
-- dE+, dE-, Pmax, Pmin, PPA (at the stance, the reading the paper's
-- caption gives) for the four configurations, 36 in all.
E.CELL_KEYS = {
  { "v_hat_mps" }, { "stride_time_s" }, { "duty_factor" }, { "metabolic_w_per_kg" },
  { "ankle_e_pos_stance_J", "ankle_e_pos_J" }, { "ankle_e_neg_stance_J", "ankle_e_neg_J" },
  { "ankle_p_max_stance_W", "ankle_p_max_W" }, { "ankle_p_min_stance_W", "ankle_p_min_W" },
  { "ankle_ppa_stance", "ankle_ppa" },
}

-- E.cells(results, rel, which) -> n within rel (default 0.10) of the paper,
-- the total (36), and a list of {config, key, ours, paper, err} of every
-- cell; which = "metrics" (the analysed stride, default) or "steady" (the
-- steady gait's mean over both legs)
function E.cells(results, rel, which)
  rel = rel or 0.10
  which = which or "metrics"
  local n, all, list = 0, 0, {}
  for _, c in ipairs(P.CONFIGS) do
    local r = results[c.key]
    for _, kk in ipairs(E.CELL_KEYS) do
      all = all + 1
      local ours = r and r.walked and r[which] and r[which][kk[1]]
      local paper = P.TABLE[c.name] and P.TABLE[c.name][kk[2] or kk[1]]
      local err = (type(ours) == "number" and type(paper) == "number" and paper ~= 0)
        and (ours - paper) / math.abs(paper) or nil
      if err and math.abs(err) <= rel then n = n + 1 end
      list[#list + 1] = { config = c.name, key = kk[1], ours = ours, paper = paper, err = err }
    end
  end
  return n, all, list
end

function E.findings_text(F)
  local lines = {}
  for i, f in ipairs(F) do
    lines[#lines + 1] = ("%d. %-12s %s -- %s"):format(i, f.held and "held" or "did not hold", f.text, f.detail or "")
  end
  return table.concat(lines, "\n")
end

function E.findings_markdown(F, header)
  local out = { "# The paper's findings" .. (header and (" (" .. header .. ")") or ""), "",
    "| # | finding | outcome | detail |", "|---|---|---|---|" }
  for i, f in ipairs(F) do
    out[#out + 1] = ("| %d | %s | **%s** | %s |"):format(i, f.text, f.held and "held" or "did not hold", (f.detail or ""):gsub("|", "/"))
  end
  out[#out + 1] = ""
  out[#out + 1] = ("Tolerances: NMS-3 metabolic drop %.0f..%.0f %%; Pmax ratio %.1f..%.1f (sixth step and steady gait); NMS-ref and NMS-1 push-off onset < %d %%." ..
    " A finding that needs a configuration which fell did not hold."):format(100 * E.FINDING_TOL.metab_drop_nms3[1],
    100 * E.FINDING_TOL.metab_drop_nms3[2], E.FINDING_TOL.pmax_ratio[1], E.FINDING_TOL.pmax_ratio[2],
    E.FINDING_TOL.ref_apo_onset_max_pct)
  return table.concat(out, "\n") .. "\n"
end

return E
