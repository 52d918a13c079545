-- nms.output.robustness_report: the robustness study's results
-- (nms.analysis.robustness_trials.run) written out: robustness.csv (one row
-- per bisection), robustness.md (the Table, the sentences, the answer),
-- robustness.json (read back with -D from=), one SVG per gain set and
-- configuration, the section of the paper's index page, and the measured
-- section of docs/ROBUSTNESS.md.
--
--   local RR = require("nms.output.robustness_report")
--   local paths = RR.write(res, dir)      -- the files above; RR.csv(res), RR.markdown(res)
--   RR.index_html(root)                   -- the index page's section, or nil
--   RR.update_docs("docs/ROBUSTNESS.md", res)
local P = require("nms.paper.data")
local T = require("nms.analysis.robustness_trials")
local file_exists = nms.exists
local MEASURE = T.MEASURE_BY_KEY

local M = {}

-- ---------------------------------------------------------------- outputs
local function f(v, d)
  if type(v) ~= "number" then return "-" end
  return ("%." .. (d or 2) .. "f"):format(v)
end
local DIGITS = { ["N s"] = 1, m = 3, ["-"] = 3, ["m/s"] = 2 }
local function gain_label(g) return (g:gsub("^.*/(seed%d+)/best_gains%.lua$", "%1"):gsub("^.*/", ""):gsub("%.lua$", "")) end
M.gain_label = gain_label

-- the CSV: one row per bisection (results only, no timing: the determinism check compares it)
function M.csv(res)
  local o = res.options
  local lines = { "gains,config,measure,unit,stride,phase_pct,t_s,survived,fell,open,fall_reason,fall_time_s" }
  local function esc(s) s = tostring(s or ""); if s:find('[,"]') then s = '"' .. s:gsub('"', '""') .. '"' end return s end
  local function row(r, mk, k, p, b, t)
    lines[#lines + 1] = table.concat({ esc(gain_label(r.gains)), r.name, mk, MEASURE[mk].unit, k or "", p and ("%g"):format(100 * p / o.phases) or "",
      t and ("%.6f"):format(t) or "", ("%.17g"):format(b.survived), b.fell and ("%.17g"):format(b.fell) or "",
      b.open and 1 or 0, esc(b.fall_reason), b.fall_time_s and ("%.6f"):format(b.fall_time_s) or "" }, ",")
  end
  for _, r in ipairs(res.runs) do
    if r.error then
      lines[#lines + 1] = table.concat({ esc(gain_label(r.gains)), r.name, "warmup", "", "", "", "", "", "", "", esc(r.error), "" }, ",")
    else
      for _, mk in ipairs(o.measures) do
        if MEASURE[mk].kind == "push" then
          for k = 1, o.strides do
            for p = 0, o.phases - 1 do row(r, mk, k, p, r[mk][k][p + 1], r.push_t_s[k][p + 1]) end
          end
        else
          row(r, mk, nil, nil, r[mk], nil)
        end
      end
    end
  end
  return table.concat(lines, "\n") .. "\n"
end

-- the runs of one configuration over the gain sets
local function by_config(res)
  local out, order = {}, {}
  for _, r in ipairs(res.runs) do
    if not out[r.key] then out[r.key] = {}; order[#order + 1] = r.key end
    table.insert(out[r.key], r)
  end
  return out, order
end

-- per configuration and measure: the headline value (push: the mean over
-- phases and strides, and the weakest; others: the bisection) for each gain
-- set, and its spread over the gain sets
function M.headline(res)
  local byc, order = by_config(res)
  local H = { order = order, configs = {} }
  for _, key in ipairs(order) do
    local walked = 0
    for _, r in ipairs(byc[key]) do if not r.error then walked = walked + 1 end end
    local h = { key = key, name = P.config(key).name, n_gains = walked, fell = {}, m = {} }
    for _, mk in ipairs(res.options.measures) do
      local med, mins, by_gain = {}, {}, {}
      for _, r in ipairs(byc[key]) do
        local s = r.summary[mk]
        if s then med[#med + 1] = s.mean; mins[#mins + 1] = s.min; by_gain[r.gains] = s.mean end
      end
      local open = false
      for _, r in ipairs(byc[key]) do
        local b = r[mk]
        if type(b) == "table" and b.open then open = true end
        if type(b) == "table" and b[1] and b[1][1] then
          for _, st in ipairs(b) do for _, x in ipairs(st) do if x.open then open = true end end end
        end
      end
      -- value: per gain set the mean over phases x strides (pushes; the
      -- thresholds by phase are bimodal, so a median would jump between
      -- the modes) or the one bisection; then its spread over the gain sets
      h.m[mk] = { value = T.stats(med), min = T.stats(mins), open = open, by_gain = by_gain }
    end
    for _, r in ipairs(byc[key]) do if r.error then h.fell[#h.fell + 1] = gain_label(r.gains) .. ": " .. r.error end end
    H.configs[key] = h
  end
  return H
end

local function spread_text(s, d)
  if not s then return "-" end
  if s.n == 1 or s.min == s.max then return f(s.mean, d) end
  return ("%s (%s..%s)"):format(f(s.mean, d), f(s.min, d), f(s.max, d))
end

-- one sentence per configuration: what the springs cost or buy against NMS-ref
function M.sentences(res)
  local H = M.headline(res)
  local ref = H.configs.ref
  local out = {}
  local ms = res.options.measures
  local function val(h, mk) return h.m[mk] and h.m[mk].value and h.m[mk].value.mean end
  for _, key in ipairs(H.order) do
    local h = H.configs[key]
    local parts = {}
    local spread = h.n_gains > 1 and ("mean over %d gain sets, their range in brackets"):format(h.n_gains)
      or ("%d gain set"):format(h.n_gains)
    if key == "ref" or not ref then
      for _, mk in ipairs(ms) do
        local mm = MEASURE[mk]
        parts[#parts + 1] = ("%s %s %s%s%s"):format(mm.name, mm.kind == "push" and "(mean over the stride)" or "",
          h.m[mk].open and ">= " or "", spread_text(h.m[mk].value, DIGITS[mm.unit]),
          mm.unit == "-" and "" or (" " .. mm.unit)):gsub("  ", " ")
      end
      out[#out + 1] = { key = key, text = ("**%s** (%s) withstands: %s."):format(h.name, spread, table.concat(parts, "; ")) }
    else
      local costs, buys, same, class = {}, {}, {}, {}
      for _, mk in ipairs(ms) do
        local mm = MEASURE[mk]
        -- NMS-ref over the same gain sets as this configuration (those it walked with)
        local a, b = val(h, mk), nil
        if h.m[mk] and ref.m[mk] then
          local sum, n = 0, 0
          for g in pairs(h.m[mk].by_gain) do
            local v = ref.m[mk].by_gain[g]
            if v then sum, n = sum + v, n + 1 end
          end
          if n > 0 then b = sum / n end
        end
        if a and b then
          local tol = res.options[mm.kind .. "_tol"]
          local d = DIGITS[mm.unit]
          local txt = ("%s %s%s vs %s%s%s"):format(mm.name, h.m[mk].open and ">= " or "", spread_text(h.m[mk].value, d),
            ref.m[mk].open and ">= " or "", f(b, d),
            mm.unit == "-" and "" or (" " .. mm.unit))
          -- an open bracket is a lower bound: the difference is then "at least"
          local oa, ob = h.m[mk].open, ref.m[mk].open
          local bound = (oa and a > b) or (ob and a < b)
          if b > 0 and math.abs(a - b) > tol and not (oa and ob) then
            txt = txt .. (" (%+.0f %%%s)"):format(100 * (a - b) / b, bound and " or more" or "")
          end
          if oa and ob then same[#same + 1] = txt .. " (both at the top of the range)"; class[mk] = "same"
          elseif math.abs(a - b) <= tol then same[#same + 1] = txt; class[mk] = "same"
          elseif (oa and a < b) or (ob and a > b) then same[#same + 1] = txt .. " (not resolved: a bound against a value)"; class[mk] = "same"
          elseif a < b then costs[#costs + 1] = txt; class[mk] = "cost" else buys[#buys + 1] = txt; class[mk] = "buy" end
        end
      end
      local s = ("**%s** (%s; %s) against NMS-ref with the same gain sets: "):format(h.name, P.config(key).text, spread)
      local seg = {}
      if #costs > 0 then seg[#seg + 1] = "the springs cost " .. table.concat(costs, ", ") end
      if #buys > 0 then seg[#seg + 1] = "they buy " .. table.concat(buys, ", ") end
      if #same > 0 then seg[#seg + 1] = "within the resolution: " .. table.concat(same, ", ") end
      if #h.fell > 0 then seg[#seg + 1] = "no steady gait with " .. table.concat(h.fell, "; ") end
      out[#out + 1] = { key = key, text = s .. table.concat(seg, "; ") .. ".", class = class }
    end
  end
  return out
end

-- M.answer(res) -> one line: which measures the springs cost / buy in every
-- spring configuration, and which are mixed (from M.sentences' classes)
function M.answer(res)
  local sent = M.sentences(res)
  local n, count = 0, {}
  for _, s in ipairs(sent) do
    if s.class then
      n = n + 1
      for mk, c in pairs(s.class) do
        count[mk] = count[mk] or { cost = 0, buy = 0, same = 0 }
        count[mk][c] = count[mk][c] + 1
      end
    end
  end
  if n == 0 then return nil end
  local cost, buy, mixed = {}, {}, {}
  for _, m in ipairs(T.MEASURES) do
    local c = count[m.key]
    if c then
      local txt = m.name
      if c.cost == n then cost[#cost + 1] = txt
      elseif c.buy == n then buy[#buy + 1] = txt
      else mixed[#mixed + 1] = ("%s (cost in %d, buy in %d, same in %d)"):format(txt, c.cost, c.buy, c.same) end
    end
  end
  local parts = {}
  if #cost > 0 then parts[#parts + 1] = "in all " .. n .. " spring configurations the springs cost " .. table.concat(cost, ", ") end
  if #buy > 0 then parts[#parts + 1] = "in all " .. n .. " they buy " .. table.concat(buy, ", ") end
  if #mixed > 0 then parts[#parts + 1] = "mixed: " .. table.concat(mixed, "; ") end
  return "Against NMS-ref with the same gain sets, " .. table.concat(parts, "; ") .. "."
end

function M.options_text(o)
  return ("push: half-sine %.0f ms on the HAT's centre of mass, bisection on [0, %g] N s to %g N s, %d phases x %d strides "
    .. "after a %g s warm-up, survived = walking %g s after the push began; steps and slopes: bisection on [0, %g] m to %g m "
    .. "and [0, %g] to %g (grade), starting %g m ahead of the HAT at a left heel strike, walked = the HAT %g m past the edge "
    .. "(at least 0.3 m/s on average); belt: a sudden held change on [0, %g] m/s to %g m/s at a left heel strike, "
    .. "survived = walking %g s later; springs: %s; gain sets: %s"):format(
    1000 * o.width, o.push_max, o.push_tol, o.phases, o.strides, o.warmup, o.hold, o.step_max, o.step_tol, o.slope_max,
    o.slope_tol, o.edge_m, o.walk_m, o.belt_max, o.belt_tol, o.hold, o.springs,
    table.concat((function() local t = {} for i, g in ipairs(o.gain_sets) do t[i] = gain_label(g) end return t end)(), ", "))
end

-- the markdown: the headline table, the sentences, the per-phase pushes
function M.markdown(res)
  local o = res.options
  local H = M.headline(res)
  local L = {}
  local function add(s) L[#L + 1] = s end
  add("# What do the springs cost in robustness?")
  add("")
  add("`build/nms run scripts/robustness.lua` (`make robustness`). " .. M.options_text(o) .. ".")
  add("")
  local head = { "measure", "unit" }
  for _, key in ipairs(H.order) do head[#head + 1] = H.configs[key].name end
  add("| " .. table.concat(head, " | ") .. " |")
  local al = { "---", "---" }
  for _ in ipairs(H.order) do al[#al + 1] = "---:" end
  add("|" .. table.concat(al, "|") .. "|")
  for _, mk in ipairs(o.measures) do
    local mm = MEASURE[mk]
    local rows = mm.kind == "push" and { { "mean", "value" }, { "weakest", "min" } } or { { nil, "value" } }
    for _, rw in ipairs(rows) do
      local cells = { mm.name .. (rw[1] and (" (" .. rw[1] .. " over phases x strides)") or ""), mm.unit }
      for _, key in ipairs(H.order) do
        local s = H.configs[key].m[mk] and H.configs[key].m[mk][rw[2]]
        local open = H.configs[key].m[mk] and H.configs[key].m[mk].open
        cells[#cells + 1] = (open and ">= " or "") .. spread_text(s, DIGITS[mm.unit])
      end
      add("| " .. table.concat(cells, " | ") .. " |")
    end
  end
  add("")
  if #o.gain_sets > 1 then add(("Each cell: the mean over the %d gain sets, their range in brackets."):format(#o.gain_sets)); add("") end
  add("Values are the largest survived at the stated resolution (the first fall is one resolution above); "
    .. "\">=\": the top of the range was survived by at least one gain set (column open in the CSV).")
  add("")
  local ans = M.answer(res)
  if ans then add("**In short:** " .. ans); add("") end
  for _, s in ipairs(M.sentences(res)) do add("* " .. s.text) end
  add("")
  add("Human reference (lower bounds: the subjects were not pushed to failure):")
  add("")
  for _, l in ipairs(T.LITERATURE) do
    add(("* %s: %s, %.1f N s; %s."):format(MEASURE[l.measure].name, l.text, l.value, l.cite))
  end
  add("")
  add("## Pushes by phase (N s; min over the strides / median / max)")
  add("")
  for _, r in ipairs(res.runs) do
    if not r.error and r.summary.push_fwd then
      add(("### %s, gains %s"):format(r.name, gain_label(r.gains)))
      add("")
      local hd = { "phase % of stride" }
      for p = 0, o.phases - 1 do hd[#hd + 1] = ("%g"):format(100 * p / o.phases) end
      add("| " .. table.concat(hd, " | ") .. " |")
      local al2 = { "---" }
      for _ = 1, o.phases do al2[#al2 + 1] = "---:" end
      add("|" .. table.concat(al2, "|") .. "|")
      for _, mk in ipairs({ "push_fwd", "push_bwd" }) do
        if r.summary[mk] then
          local c = { MEASURE[mk].name }
          for p = 1, o.phases do
            local s = r.summary[mk].per_phase[p]
            c[#c + 1] = ("%s / %s / %s"):format(f(s.min, 1), f(s.median, 1), f(s.max, 1))
          end
          add("| " .. table.concat(c, " | ") .. " |")
        end
      end
      add("")
      add(("Strides (s): %s."):format(table.concat((function() local t = {} for i, v in ipairs(r.stride_s) do t[i] = f(v, 3) end return t end)(), ", ")))
      add("")
    elseif r.error then
      add(("### %s, gains %s: %s"):format(r.name, gain_label(r.gains), r.error))
      add("")
    end
  end
  local tm = res.timing
  if tm then
    add(("Run time: %.0f s wall with %d workers (%s backend): %d bisections of %d trials, %.0f s of CPU in the "
      .. "trials (%.2f s per trial), warm-ups %.0f s wall in the parent; on a 2-core VM shared with other developers' "
      .. "runs, so the wall time is inflated (ideal: CPU / workers = %.0f s)."):format(
      tm.wall_s, tm.workers, tostring(tm.backend), res.jobs, tm.trials or 0, tm.trials_cpu_s or 0,
      (tm.trials_cpu_s or 0) / math.max(1, tm.trials or 1), tm.warmup_wall_s, (tm.trials_cpu_s or 0) / tm.workers))
  end
  return table.concat(L, "\n") .. "\n"
end

-- ---------------------------------------------------------------- the plot
-- A polar plot (SVG, written here: no child process) of the push thresholds
-- of one run: angle = phase of the stride (0 = left heel strike, clockwise
-- from the top), radius = impulse (N s); forward outward in blue, backward in
-- red (median over strides, the band = min..max); the human lower bounds as
-- dashed circles / markers at their phase.
function M.svg(res, r)
  local o = res.options
  local S, cx, cy, R = 560, 280, 300, 210
  -- one radial scale for every plot of the study, so that they compare by eye
  local rmax = 0
  for _, rr in ipairs(res.runs) do
    for _, mk in ipairs({ "push_fwd", "push_bwd" }) do
      if rr.summary and rr.summary[mk] then rmax = math.max(rmax, rr.summary[mk].max) end
    end
  end
  for _, l in ipairs(T.LITERATURE) do rmax = math.max(rmax, l.value) end
  local step = rmax > 60 and 20 or rmax > 40 and 10 or 5
  rmax = math.ceil((rmax + 1e-9) / step) * step
  local out = {}
  local function add(s) out[#out + 1] = s end
  local function xy(phase_frac, v)
    local a = 2 * math.pi * phase_frac
    local rr = R * v / rmax
    return cx + rr * math.sin(a), cy - rr * math.cos(a)
  end
  add(('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" font-family="DejaVu Sans, sans-serif" font-size="12">')
    :format(S, S + 76, S, S + 76))
  add(('<rect width="%d" height="%d" fill="white"/>'):format(S, S + 76))
  add(('<text x="%d" y="22" text-anchor="middle" font-size="15">%s, gains %s: largest survived trunk push</text>'):format(
    S / 2, r.name, gain_label(r.gains)))
  for v = step, rmax, step do
    add(('<circle cx="%d" cy="%d" r="%.2f" fill="none" stroke="#ccc"/>'):format(cx, cy, R * v / rmax))
    add(('<text x="%.1f" y="%.1f" fill="#666" font-size="10">%g N s</text>'):format(cx + 4 + R * v / rmax * 0.2588,
      cy - R * v / rmax * 0.9659 - 2, v))
  end
  for p = 0, 9 do
    local x, y = xy(p / 10, rmax)
    add(('<line x1="%d" y1="%d" x2="%.1f" y2="%.1f" stroke="#eee"/>'):format(cx, cy, x, y))
    local lx, ly = xy(p / 10, rmax * 1.08)
    add(('<text x="%.1f" y="%.1f" text-anchor="middle" dominant-baseline="middle" fill="#444">%d %%</text>'):format(lx, ly, p * 10))
  end
  local colours = { push_fwd = "#1f77b4", push_bwd = "#d62728" }
  for _, mk in ipairs({ "push_fwd", "push_bwd" }) do
    local s = r.summary[mk]
    if s then
      local band_o, band_i, med = {}, {}, {}
      for p = 1, o.phases + 1 do
        local pp = (p - 1) % o.phases + 1
        local ph = s.per_phase[pp]
        local fr = (p - 1) / o.phases
        local x, y = xy(fr, ph.max); band_o[#band_o + 1] = ("%.1f,%.1f"):format(x, y)
        x, y = xy(fr, ph.min); band_i[#band_i + 1] = ("%.1f,%.1f"):format(x, y)
        x, y = xy(fr, ph.median); med[#med + 1] = ("%.1f,%.1f"):format(x, y)
      end
      local rev = {}
      for i = #band_i, 1, -1 do rev[#rev + 1] = band_i[i] end
      add(('<polygon points="%s %s" fill="%s" fill-opacity="0.18" stroke="none"/>'):format(
        table.concat(band_o, " "), table.concat(rev, " "), colours[mk]))
      add(('<polyline points="%s" fill="none" stroke="%s" stroke-width="2.5"/>'):format(table.concat(med, " "), colours[mk]))
      for p = 1, o.phases do
        local x, y = xy((p - 1) / o.phases, s.per_phase[p].median)
        add(('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"/>'):format(x, y, colours[mk]))
      end
    end
  end
  local drawn = {}
  for _, l in ipairs(T.LITERATURE) do
    -- one dashed circle (and diamonds) per distinct value: forward and backward share it
    local key = ("%.6g"):format(l.value)
    if drawn[key] then goto continue end
    drawn[key] = true
    local c = "#333333"
    add(('<circle cx="%d" cy="%d" r="%.1f" fill="none" stroke="%s" stroke-dasharray="5,4" stroke-width="1.2"/>'):format(
      cx, cy, R * l.value / rmax, c))
    for _, ph in ipairs(l.phases_pct) do
      local x, y = xy(ph / 100, l.value)
      add(('<polygon points="%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f" fill="white" stroke="%s" stroke-width="2"/>'):format(
        x, y - 6, x + 6, y, x, y + 6, x - 6, y, c))
    end
    ::continue::
  end
  local ly = S + 2
  add(('<line x1="20" y1="%d" x2="45" y2="%d" stroke="#1f77b4" stroke-width="2.5"/><text x="50" y="%d">forward push (median over %d strides, band: min..max)</text>')
    :format(ly, ly, ly + 4, o.strides))
  add(('<line x1="20" y1="%d" x2="45" y2="%d" stroke="#d62728" stroke-width="2.5"/><text x="50" y="%d">backward push</text>')
    :format(ly + 18, ly + 18, ly + 22))
  add(('<line x1="20" y1="%d" x2="45" y2="%d" stroke="#555" stroke-dasharray="5,4"/><text x="50" y="%d">human lower bound, forward and backward: 16 %% BW x 150 ms at toe-off, all recovered</text>')
    :format(ly + 36, ly + 36, ly + 40))
  add(('<text x="50" y="%d" fill="#555">Vlutters et al. 2016, J Exp Biol 219:1514 (diamonds: right / left toe-off)</text>'):format(ly + 54))
  add(('<text x="%d" y="%d" text-anchor="end" fill="#666" font-size="10">angle: %% of the stride from the left heel strike</text>'):format(S - 8, 44))
  add("</svg>")
  return table.concat(out, "\n") .. "\n"
end

-- a file name for a run's plot
function M.plot_name(r)
  return ("push_%s_%s.svg"):format(gain_label(r.gains):gsub("[^%w_%-]", "_"), r.key)
end

-- M.write(res, dir) -> the paths written
function M.write(res, dir)
  nms.mkdir(dir)
  local paths = {}
  local function put(name, text) nms.write_file(dir .. "/" .. name, text); paths[#paths + 1] = dir .. "/" .. name end
  put("robustness.csv", M.csv(res))
  put("robustness.md", M.markdown(res))
  local H = M.headline(res)
  local plots = {}
  for _, r in ipairs(res.runs) do
    if not r.error and r.summary.push_fwd then
      local n = M.plot_name(r)
      put(n, M.svg(res, r))
      plots[#plots + 1] = { config = r.name, gains = gain_label(r.gains), file = n }
    end
  end
  local o = {}
  for k, v in pairs(res.options) do o[k] = v end
  put("robustness.json", nms.json.encode({ options = o, options_text = M.options_text(res.options), runs = res.runs,
    answer = M.answer(res) or nms.json.null,
    headline = H, sentences = M.sentences(res), literature = T.LITERATURE, plots = plots, timing = res.timing, jobs = res.jobs }))
  return paths
end

-- M.load(path) -> the results of a written robustness.json (to re-write the
-- outputs and docs without re-running the study: -D from=PATH)
function M.load(path)
  local ok, j = pcall(nms.read_json, path)
  if not ok or type(j) ~= "table" or type(j.runs) ~= "table" or type(j.options) ~= "table" then
    error(("-D from=%s: not a robustness.json (%s)"):format(tostring(path), ok and "no runs or options" or tostring(j)), 0)
  end
  return { options = j.options, runs = j.runs, timing = j.timing, jobs = j.jobs }
end

-- ---------------------------------------------------------------- the index page
-- M.index_html(root, sub) -> an HTML section for the paper's index page
-- (root = out/paper) when root/sub/robustness.json exists (sub default
-- "../robustness": out/robustness, where scripts/robustness.lua writes), else
-- nil; the table and plots are linked relative to root.
function M.index_html(root, sub)
  sub = sub or "../robustness"
  local path = root .. "/" .. sub .. "/robustness.json"
  if not file_exists(path) then return nil end
  local ok, j = pcall(nms.read_json, path)
  if not ok or type(j) ~= "table" or type(j.sentences) ~= "table" then return nil end
  local function esc(s) return (tostring(s):gsub("&", "&amp;"):gsub("<", "&lt;"):gsub(">", "&gt;")) end
  local h = { '<section id="robustness"><h2>What the springs cost in robustness</h2>' }
  if type(j.answer) == "string" then h[#h + 1] = "<p><b>In short:</b> " .. esc(j.answer) .. "</p>" end
  h[#h + 1] = "<p>" .. esc(j.options_text or "") .. '. <a href="' .. sub .. '/robustness.md">Table</a>, <a href="'
    .. sub .. '/robustness.csv">every bisection</a>.</p><ul>'
  for _, s in ipairs(j.sentences) do
    h[#h + 1] = "<li>" .. esc(s.text):gsub("%*%*(.-)%*%*", "<b>%1</b>") .. "</li>"
  end
  h[#h + 1] = "</ul><p>"
  for _, p in ipairs(j.plots or {}) do
    h[#h + 1] = ('<img src="%s/%s" alt="%s, %s" width="280">'):format(sub, esc(p.file), esc(p.config), esc(p.gains))
  end
  h[#h + 1] = "</p></section>"
  return table.concat(h, "\n")
end

-- ---------------------------------------------------------------- the docs
M.DOC_BEGIN = "<!-- robustness:begin (written by scripts/robustness.lua -D docs=1; do not edit by hand) -->"
M.DOC_END = "<!-- robustness:end -->"

-- the measured section of docs/ROBUSTNESS.md: the study's markdown minus its
-- title, with the plots linked from out/robustness
function M.docs_section(res)
  local md = M.markdown(res):gsub("^# [^\n]*\n\n", "")
  md = md:gsub("\n## ", "\n### "):gsub("\n### ([^\n]*, gains)", "\n#### %1")
  return md
end

-- M.update_docs(path, res) -> path: replaces the text between the markers
-- (the whole file's end when they are missing)
-- The polar plots go to docs/img/robustness/ (next to path), linked from the
-- section.
function M.update_docs(path, res)
  local f = io.open(path, "rb")
  local text = f and f:read("a") or ""
  if f then f:close() end
  local docdir = path:match("^(.*)/[^/]*$") or "."
  nms.mkdir(docdir .. "/img/robustness")
  local imgs = {}
  for _, r in ipairs(res.runs) do
    if not r.error and r.summary.push_fwd then
      local n = M.plot_name(r)
      nms.write_file(docdir .. "/img/robustness/" .. n, M.svg(res, r))
      imgs[#imgs + 1] = ("![%s, %s](img/robustness/%s)"):format(r.name, gain_label(r.gains), n)
    end
  end
  local body = M.DOC_BEGIN .. "\n" .. M.docs_section(res)
    .. (#imgs > 0 and ("\nThe pushes as polar plots (angle: phase of the stride from the left heel strike; radius: "
      .. "the largest survived impulse; forward blue, backward red, median over the strides with the min..max band; "
      .. "dashed: the human lower bound):\n\n" .. table.concat(imgs, "\n") .. "\n") or "") .. M.DOC_END
  local a = text:find(M.DOC_BEGIN, 1, true)
  local _, b = text:find(M.DOC_END, 1, true)
  if a and b then
    text = text:sub(1, a - 1) .. body .. text:sub(b + 1)
  else
    text = text .. (text == "" and "" or "\n") .. body .. "\n"
  end
  nms.write_file(path, text)
  return path
end

return M
