-- nms.output.report = require("nms.output.report"): a run's outputs as one page to look
-- at. report.html beside summary.json: the stick-figure frames with a
-- slider, play/pause and keyboard stepping, the main time series with a
-- cursor that follows the slider and the human reference bands, the metrics
-- beside the paper's with the relative error of each cell, and the run's
-- parameters. No server and no network: the data are inlined, the frames are
-- relative links (frames/frame_00000.png ...) that the page loads one at a
-- time, as they are shown (lazily), so a 60 s run at 30 fps stays light.
--
--   local report = require("nms.output.report")
--   report.enabled()                       -- -D report=1 (default off)
--   report.write(dir, {summary =, series =, mass =, gravity =, name =,
--                      title =, index = "../index.html"}) -> path, bytes
--   report.write_index(root, {configs = {{key, name, colour, summary, dir}},
--                      table = {...}, findings = {...}, header =, figures = {...}}) -> path, bytes
--
-- The viewer's code is scripts/nms/output/report/report.js and report.css, inlined
-- into each page. Everything on the page comes from the run's outputs: no
-- dates, no host names, so the same run gives the same bytes.
-- In the page: #t=5.0 in the URL selects a time; the hidden pre element
-- nms-state holds what is shown (time, frame, cursor position) for tests.
local R = {}

local gait = nms.gait or require("nms.analysis.gait")
local O = require("nms.options")

-- the human reference (data/gait/, plot.references.falisse): mean and SD
-- over 100 points of the gait cycle from heel strike
R.REFERENCE = {
  file = "data/gait/falisse2019_subject1_100pt.csv",
  label = "human (Falisse 2019, 1 adult, mean +- SD)",
  mass_kg = 62, -- the file's W/kg columns divide by 62 kg; its power SD is in W
}

-- The panels of the time series: columns of timeseries.csv, converted to the
-- clinical signs of the reference (docs/CONVENTIONS.md: Geyer's inner angles
-- -> flexion / dorsiflexion), a reference column pair where one exists.
-- unit: what the page shows; digits: what the page keeps (the data's size).
R.PANELS = {
  { id = "hip", title = "hip flexion", unit = "deg", col = "hip_angle_%s_deg", digits = 1,
    conv = function(v) return 180 - v end, band = { "hip_flexion_deg_mean", "hip_flexion_deg_sd" } },
  { id = "knee", title = "knee flexion", unit = "deg", col = "knee_angle_%s_deg", digits = 1,
    conv = function(v) return 180 - v end, band = { "knee_flexion_deg_mean", "knee_flexion_deg_sd" } },
  { id = "ankle", title = "ankle dorsiflexion", unit = "deg", col = "ankle_angle_%s_deg", digits = 1,
    conv = function(v) return 90 - v end, band = { "ankle_dorsiflexion_deg_mean", "ankle_dorsiflexion_deg_sd" } },
  { id = "ankle_power", title = "ankle power", unit = "W/kg", col = "ankle_power_%s_W", digits = 2,
    conv = function(v, c) return v / c.mass end,
    band = { "ankle_power_Wkg_mean", "ankle_power_W_sd", sd_scale = 1 / 62 } },
  { id = "grf_y", title = "vertical ground reaction force", unit = "% body weight", col = "grf_y_%s_N", digits = 1,
    conv = function(v, c) return 100 * v / c.weight end, band = { "grf_vertical_pctBW_mean", "grf_vertical_pctBW_sd" } },
  { id = "grf_x", title = "fore-aft ground reaction force", unit = "% body weight", col = "grf_x_%s_N", digits = 1,
    conv = function(v, c) return 100 * v / c.weight end, band = { "grf_foreaft_pctBW_mean", "grf_foreaft_pctBW_sd" } },
  { id = "act", title = "muscle activations, left leg", unit = "-", digits = 3, muscles = true },
}
R.MUSCLE_COLOURS = { SOL = "#c0392b", TA = "#2980b9", GAS = "#e67e22", VAS = "#27ae60", HAM = "#8e44ad",
  GLU = "#7f8c8d", HFL = "#d4ac0d" }
-- the stick figure's side colours (render/drawlist.c nmv_side_color): blue left, red right
R.SIDE_COLOURS = { l = "#3366cc", r = "#cc4033" }
R.MAX_SAMPLES = 3000   -- per channel: 100 Hz up to 30 s, then coarser (60 s: 50 Hz)
R.MIN_INTERVAL_S = 0.01

function R.enabled() return nms.param("report", false) end
-- an explicit true/false wins over -D report
function R.wanted(flag)
  if flag ~= nil then return flag and true or false end
  return R.enabled()
end

-- ---------------------------------------------------------------- helpers
local exists = nms.exists

local function read_all(p)
  local f, err = io.open(p, "rb")
  if not f then error("report: cannot read " .. tostring(p) .. ": " .. tostring(err), 3) end
  local s = f:read("a")
  f:close()
  return s
end

-- the one checked writer (temporary name, renamed onto path)
local function write_atomic(path, text)
  nms.write_file(path, text)
  return path
end

local function esc(s)
  return (tostring(s):gsub("&", "&amp;"):gsub("<", "&lt;"):gsub(">", "&gt;"):gsub('"', "&quot;"))
end
R.esc = esc

local function round(v, d)
  if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then return nms.json.null end
  local s = 10 ^ d
  local r = math.floor(v * s + 0.5) / s
  if r == 0 then r = 0.0 end -- no "-0"
  if d == 0 then return math.tointeger(r) or r end
  return r
end

-- JSON for a <script type="application/json"> block: no "<" at all (as
-- \u003c, and ">" and "&" as \u003e, \u0026), so neither "</script" nor
-- "<!--" in a string (a scenario's name) can end the block or put the parser
-- into the script-data escape state; JSON.parse reads them back as they were
local function json(v)
  return (nms.json.encode(v):gsub("[<>&]", { ["<"] = "\\u003c", [">"] = "\\u003e", ["&"] = "\\u0026" }))
end
R.json = json

local fmt = gait.fmt
R.fmt = fmt

local function rel_text(o, p)
  if type(o) ~= "number" or type(p) ~= "number" or p == 0 then return "-", nil end
  local r = (o - p) / math.abs(p)
  return ("%+.1f %%"):format(100 * r), r
end
R.rel_text = rel_text

-- a cell's class by |relative error|: within 15 %, within 50 %, beyond
local function rel_class(r)
  if not r then return "na" end
  r = math.abs(r)
  return r <= 0.15 and "good" or (r <= 0.5 and "fair" or "poor")
end
R.rel_class = rel_class

local asset_cache = {}
local function asset(name)
  if not asset_cache[name] then
    asset_cache[name] = read_all(nms.home .. "/scripts/nms/output/report/" .. name)
  end
  return asset_cache[name]
end

-- PNG width and height from the IHDR chunk (nil when no PNG)
local function png_size(p)
  local f = io.open(p, "rb")
  if not f then return nil end
  local s = f:read(24)
  f:close()
  if not s or #s < 24 or s:sub(1, 8) ~= "\137PNG\r\n\26\n" then return nil end
  local function be(i) local a, b, c, d = s:byte(i, i + 3); return ((a * 256 + b) * 256 + c) * 256 + d end
  return be(17), be(21)
end

-- the frames of a run folder: {dir = "frames", n, every_s, width, height} or nil.
-- The interval comes from frames/frames.json (nms.render.record writes it),
-- else from the 30 fps rule of the scenarios (round(1/30 s / dt) steps).
-- Frames past the run's end (left by an earlier, longer run in the same
-- folder) are not counted when duration is given.
function R.frames(dir, dt, duration)
  local fdir = dir .. "/frames"
  if not exists(fdir .. "/frame_00000.png") then return nil end
  local n = 0
  while exists(("%s/frame_%05d.png"):format(fdir, n)) do n = n + 1 end
  local every
  if exists(fdir .. "/frames.json") then
    local ok, j = pcall(nms.read_json, fdir .. "/frames.json")
    if ok and type(j) == "table" and type(j.every_s) == "number" then every = j.every_s end
  end
  if not every then
    if type(dt) ~= "number" or dt <= 0 then return nil end
    every = math.max(1, math.floor(1 / 30 / dt + 0.5)) * dt
  end
  if type(duration) == "number" and duration >= 0 then n = math.min(n, math.floor(duration / every + 1e-9) + 1) end
  local w, h = png_size(fdir .. "/frame_00000.png")
  return { dir = "frames", n = n, every_s = every, width = w or 640, height = h or 480 }
end

-- the human reference: {pct, [mean_col] = list, ...} or nil
local ref_cache
local function reference()
  if ref_cache == nil then
    local plot = nms.plot or require("nms.output.plot")
    local ok, csv = pcall(plot.read_csv, nms.home .. "/" .. R.REFERENCE.file)
    ref_cache = ok and csv or false
  end
  return ref_cache or nil
end

local function ref_band(spec, digits)
  local csv = reference()
  if not (csv and spec) then return nil end
  local im, is, ip = csv.index[spec[1]], csv.index[spec[2]], csv.index.gait_cycle_pct
  if not (im and is and ip) then return nil end
  local sc = spec.sd_scale or 1
  local b = { pct = {}, mean = {}, lo = {}, hi = {} }
  for k, row in ipairs(csv.rows) do
    b.pct[k] = round(row[ip], 2)
    b.mean[k] = round(row[im], digits)
    b.lo[k] = round(row[im] - sc * row[is], digits)
    b.hi[k] = round(row[im] + sc * row[is], digits)
  end
  return b
end

-- ---------------------------------------------------------------- series
-- R.series_data(series, {mass, weight}) -> {t0, h, n, panels = {...}, heel_strikes = {l, r}}
function R.series_data(s, c)
  local t = s and s.t_s
  if not t or #t < 2 then return nil end
  local n = #t
  local dt_rec = (t[n] - t[1]) / (n - 1)
  local k = math.max(1, math.floor(R.MIN_INTERVAL_S / dt_rec + 0.5))
  if (n - 1) / k + 1 > R.MAX_SAMPLES then k = math.ceil((n - 1) / (R.MAX_SAMPLES - 1)) end
  local idx = {}
  for i = 1, n, k do idx[#idx + 1] = i end
  local out = { t0 = round(t[1], 6), h = round(k * dt_rec, 9), n = #idx, panels = {} }
  local function take(col, conv, d)
    local src = s[col]
    if not src then return nil end
    local v = {}
    for j, i in ipairs(idx) do v[j] = round(conv(src[i], c), d) end
    return v
  end
  for _, p in ipairs(R.PANELS) do
    local panel = { id = p.id, title = p.title, unit = p.unit, lines = {} }
    if p.muscles then
      for _, mus in ipairs(gait.MUSCLES) do
        local v = take("act_" .. mus .. "_l", function(x) return x end, p.digits)
        if v then panel.lines[#panel.lines + 1] = { label = mus, colour = R.MUSCLE_COLOURS[mus], v = v } end
      end
    else
      for _, sd in ipairs({ "l", "r" }) do
        local v = take(p.col:format(sd), p.conv, p.digits)
        if v then
          panel.lines[#panel.lines + 1] = { label = sd == "l" and "left" or "right", colour = R.SIDE_COLOURS[sd],
            dash = sd == "r", v = v }
        end
      end
      panel.band = ref_band(p.band, p.digits)
      if panel.band then panel.band.label = R.REFERENCE.label .. ", over each left stride" end
    end
    if #panel.lines > 0 then out.panels[#out.panels + 1] = panel end
  end
  local ok, ev = pcall(gait.events, s)
  if ok then
    out.heel_strikes = {}
    for _, sd in ipairs({ "l", "r" }) do
      local hs = {}
      for j, x in ipairs(ev[sd].heel_strike_s) do hs[j] = round(x, 4) end
      out.heel_strikes[sd] = hs
    end
  end
  return out
end

-- ---------------------------------------------------------------- tables
-- the paper's column of a run: gait.paper[name] for the human walker
local function paper_column(summary, name)
  name = name or summary.name
  if not name and summary.scenario == "nms_ref" then name = "NMS-ref" end
  if name and gait.paper[name] then return name, gait.paper[name] end
  return nil
end

-- The paper's ankle values are stance values (its Table's caption: "ankle
-- power analysis for stance phase"; docs/RESULTS.md quotes them beside our stance
-- rows): its number stands beside the stance row, and the stride row's paper
-- cell is "-" (R.ANKLE_STANCE: stride key -> {stance key, name}).
R.ANKLE_STANCE = {}
for i, k in ipairs(gait.ANKLE_PAPER_KEYS) do R.ANKLE_STANCE[k] = gait.ANKLE_WAYS.stance[i] end
R.ANKLE_STANCE.ankle_e_tot_J = "ankle_e_tot_stance_J"
-- the rows of a paper configuration's page, in the index's order (the Table's
-- rows, the double hump, then the stance rows): {key, name, unit, paper = key
-- of the paper's value or false, digits}
R.STANCE_ROWS = require("nms.paper.data").STANCE_ROWS
local function digits_of(key)
  if key == "apo_onset_pct" or key == "toe_off_pct" then return 1 end
  if key == "ankle_double_hump" then return 0 end
  return 2
end
-- the key of the paper's value a row stands beside (nil: none): a stride
-- ankle row has none (its value is a stance value), a stance row the
-- paper's ankle key, any other row its own key
function R.paper_key(row)
  if row.paper ~= nil then return row.paper or nil end
  if R.ANKLE_STANCE[row.key] then return nil end
  return row.key
end
R.PAGE_ROWS = {}
for _, r in ipairs(gait.ROWS) do R.PAGE_ROWS[#R.PAGE_ROWS + 1] = r end
R.PAGE_ROWS[#R.PAGE_ROWS + 1] = { key = "ankle_double_hump", name = "double hump", unit = "0/1" }
for _, r in ipairs(R.STANCE_ROWS) do R.PAGE_ROWS[#R.PAGE_ROWS + 1] = r end
R.STANCE_NOTE = "the paper's ankle values (dE+, dE-, dE_tot, P_max, P_min, P_PA) are stance values " ..
  "(its Table's caption: \"ankle power analysis for stance phase\"): they stand beside the stance rows; " ..
  "the stride rows have no paper value"

-- "walked 10 s", "fell at 4.57 s", "diverged at 2.10 s", "interrupted at 1.00 s",
-- "refused: <error>" (a run that did not start), "did not run"
function R.status_text(s)
  s = type(s) == "table" and s or {}
  local function at(t) return type(t) == "number" and (" at %s s"):format(fmt(t, 2)) or "" end
  if s.walked then return ("walked %g s"):format(round(s.sim_time_s or 0, 2)) end
  local st = s.status
  if st == "diverged" then return "diverged" .. at(s.fall_time_s or s.sim_time_s) end
  if st == "interrupted" then return "interrupted" .. at(s.sim_time_s) end
  if s.error and type(s.sim_time_s) ~= "number" then
    return "refused: " .. tostring(s.error):match("^[^\n]*")
  end
  if st == "fell" or (st == nil and type(s.fall_time_s) == "number") then return "fell" .. at(s.fall_time_s) end
  if type(st) == "string" and st ~= "" then return st .. at(s.sim_time_s) end
  return "did not run"
end

-- rows {name, unit, ours, paper, rel, cls, digits} of one run
function R.metrics_rows(summary, name)
  local m = type(summary.metrics) == "table" and summary.metrics or {}
  local col, paper = paper_column(summary, name)
  local rows = {}
  if paper then
    for _, r in ipairs(R.PAGE_ROWS) do
      local d = digits_of(r.key)
      local pk = R.paper_key(r)
      local pv = pk and paper[pk]
      if r.paper == nil or type(m[r.key]) == "number" then
        local txt, rel = rel_text(m[r.key], pv)
        rows[#rows + 1] = { key = r.key, name = r.name, unit = r.unit, ours = fmt(m[r.key], d), paper = fmt(pv, d),
          rel = txt, cls = rel_class(rel), stance = R.ANKLE_STANCE[r.key] }
      end
    end
    return rows, col
  end
  -- any other scenario: its metrics, beside summary.paper where it has the key
  local pp = type(summary.paper) == "table" and summary.paper or {}
  for _, k in ipairs(nms.sorted_keys(m)) do
    local v = m[k]
    -- wall-clock figures (real-time factor) differ from run to run: not on the page
    if type(v) == "number" and k ~= "rtf" and not k:find("wall") then
      local p = type(pp[k]) == "number" and pp[k] or nil
      local txt, rel = rel_text(v, p)
      rows[#rows + 1] = { name = k, unit = "", ours = ("%.4g"):format(v), paper = p and ("%.4g"):format(p) or "-",
        rel = txt, cls = rel_class(rel) }
    end
  end
  return rows, next(pp) and "paper" or nil
end

local function metrics_html(rows, col)
  if #rows == 0 then return "<p class=\"note\">no metrics (no complete analysed stride)</p>" end
  local h = { "<table class=\"metrics\" id=\"metrics\"><thead><tr><th>measure</th><th>unit</th><th>ours</th>" }
  if col then h[#h + 1] = ("<th>%s</th><th>rel. err.</th>"):format(col == "paper" and "paper" or ("paper (" .. esc(col) .. ")")) end
  h[#h + 1] = "</tr></thead><tbody>"
  for _, r in ipairs(rows) do
    h[#h + 1] = ("<tr%s><td>%s</td><td>%s</td><td class=\"num ours\">%s</td>"):format(
      r.key and (" data-key=\"%s\""):format(esc(r.key)) or "", esc(r.name), esc(r.unit), esc(r.ours))
    if col then
      local title = r.stance and " title=\"the paper's value is a stance value: see the stance row\"" or ""
      h[#h + 1] = ("<td class=\"num paper\"%s>%s</td><td class=\"num rel %s\">%s</td>"):format(title, esc(r.paper), r.cls,
        esc(r.rel))
    end
    h[#h + 1] = "</tr>"
  end
  h[#h + 1] = "</tbody></table>"
  return table.concat(h)
end

-- the run's parameters: scene, status, dt, seed, hash, -D flags, springs, gains
local function params_html(summary, scene)
  local rows = {}
  local function add(k, v) if v ~= nil and type(v) ~= "userdata" then rows[#rows + 1] = { k, tostring(v) } end end
  add("scenario", summary.scenario)
  add("scene", scene)
  if summary.name then add("configuration", summary.name .. (summary.description and (": " .. summary.description) or "")) end
  add("status", R.status_text(summary) .. ((not summary.walked and summary.fall_reason ~= nil
    and summary.fall_reason ~= nms.json.null) and (" (%s)"):format(tostring(summary.fall_reason)) or ""))
  add("simulated time", summary.sim_time_s and ("%.4f s"):format(summary.sim_time_s))
  add("dt", summary.dt_s and ("%.6g s"):format(summary.dt_s))
  add("seed", summary.seed)
  add("state hash", summary.state_hash)
  -- the gain set's name: nms.paper.run_config.run records it; a walker run of its own
  -- (nms_ref.lua) took -D gains or the walker's default
  local gname = summary.gains_name
  if not gname and type(summary.gains) == "table" then
    gname = nms.params.gains or (nms.walker and nms.walker.DEFAULT_GAINS)
  end
  add("gain set", gname)
  local st = summary.analysed_stride
  if type(st) == "table" and st.t_start_s then
    add("analysed stride", ("%.3f-%.3f s, %s leg"):format(st.t_start_s, st.t_end_s, st.side == "l" and "left" or "right"))
  end
  if type(summary.springs) == "table" then
    for _, mus in ipairs(nms.sorted_keys(summary.springs)) do
      local sp = summary.springs[mus]
      if type(sp) == "table" and sp.k_N_per_m then
        add(mus .. " spring", ("k %.0f N/mm, l0 %.4f m, on after step %s (%s)"):format(sp.k_N_per_m / 1000, sp.l0_m,
          tostring(summary.after_steps or "?"), tostring(summary.springs_source or "")))
      end
    end
  end
  local flags = {}
  for _, k in ipairs(nms.sorted_keys(nms.params or {})) do
    if k ~= "nms_bin" then flags[#flags + 1] = ("-D %s=%s"):format(k, tostring(nms.params[k])) end
  end
  add("flags", #flags > 0 and table.concat(flags, " ") or "(none)")
  local h = { "<table class=\"params\" id=\"params\"><tbody>" }
  for _, r in ipairs(rows) do h[#h + 1] = ("<tr><th>%s</th><td>%s</td></tr>"):format(esc(r[1]), esc(r[2])) end
  h[#h + 1] = "</tbody></table>"
  if type(summary.gains) == "table" then
    local keys = nms.sorted_keys(summary.gains)
    local g = {}
    for _, k in ipairs(keys) do
      local v = summary.gains[k]
      if type(v) == "number" then g[#g + 1] = ("<tr><td>%s</td><td class=\"num\">%.6g</td></tr>"):format(esc(k), v) end
    end
    if #g > 0 then
      h[#h + 1] = ("<details><summary>reflex gains (%d)</summary><table class=\"gains\"><tbody>%s</tbody></table></details>"):format(#g,
        table.concat(g))
    end
  end
  return table.concat(h)
end

-- the PNG figures of a folder (not the frames), sorted by name
local function figures(dir)
  local list = {}
  local p = io.popen("ls -1 " .. require("nms.output.plot").shq(dir) .. " 2>/dev/null")
  if p then
    for line in p:lines() do
      if line:match("%.png$") then list[#list + 1] = line end
    end
    p:close()
  end
  table.sort(list)
  return list
end
R.figures = figures

local function figures_html(list, prefix)
  if #list == 0 then return "" end
  local h = { "<section><h2>Figures</h2><div class=\"figs\">" }
  for _, f in ipairs(list) do
    local src = (prefix or "") .. f
    h[#h + 1] = ("<figure><a href=\"%s\"><img loading=\"lazy\" src=\"%s\" alt=\"%s\"></a><figcaption>%s</figcaption></figure>"):format(
      esc(src), esc(src), esc(f), esc(f))
  end
  h[#h + 1] = "</div></section>"
  return table.concat(h)
end

local function page(title, body, data, entry)
  return table.concat({
    "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">",
    "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">",
    "<title>", esc(title), "</title>\n<style>\n", asset("report.css"), "</style></head>\n<body>\n",
    body,
    "\n<pre id=\"nms-state\" hidden></pre>\n",
    "<script type=\"application/json\" id=\"nms-data\">", json(data), "</script>\n",
    "<script>\n", asset("report.js"), "\n", entry, "(JSON.parse(document.getElementById('nms-data').textContent));\n</script>\n",
    "</body></html>\n",
  })
end

local VIEWER = [[
<div class="viewer">
 <div class="stage"><div class="framebox" id="framebox"><img id="frame" alt="stick figure at the selected time"><div id="noframes" class="note" hidden>no frames in this run (-D frames=1 records them)</div></div>
  <div class="controls">
   <button id="play" type="button" title="play / pause (space)">&#9654; play</button>
   <input id="slider" type="range" min="0" max="1" step="0.001" value="0" aria-label="simulated time">
   <span id="time" class="time">t = 0.000 s</span>
  </div>
  <div class="controls small">
   <label>speed <select id="speed"><option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option></select></label>
   <label>plot window <select id="window"><option value="3">3 s</option><option value="6" selected>6 s</option><option value="20">20 s</option><option value="0">whole run</option></select></label>
   <span class="keys">keys: &larr; &rarr; one frame, shift or PgUp/PgDn 1 s, space play, Home/End</span>
  </div>
  <div id="frameinfo" class="note"></div>
  %s
]]
-- the key of the stick figures: sides, muscles, the ground force's scale
-- (render/drawlist.h NMV_GRF_M_PER_N: 1 m per 1000 N)
function R.frame_key(weight)
  return ('<p class="note key" id="framekey"><b style="color:#3366cc">blue</b> = left leg, ' ..
    '<b style="color:#cc4033">red</b> = right leg (segments and plot lines); muscles coloured by activation ' ..
    '(pale 0, orange 0.5, red 1); <b style="color:#1a8c33">green</b> arrows: ground reaction force, ' ..
    '1 m of arrow per 1000 N (one body weight, %.0f N, is %.2f m)</p>'):format(weight, weight / 1000)
end
-- after the frame, in its column: the metrics; then the plots beside
local VIEWER_END = [[
 </div>
 <div class="plots" id="plots"></div>
</div>]]

-- ---------------------------------------------------------------- one run
-- R.write(dir, opts) -> path, bytes. opts.summary (default dir/summary.json),
-- opts.series (a series table; default: none, no plots), opts.mass (kg),
-- opts.gravity (m/s^2), opts.name (the paper's column), opts.title,
-- opts.index (a link to the page this run belongs to, e.g. "../index.html"),
-- opts.scene (a line naming the scene, R.scene_text), opts.frames = false (do
-- not show the frames in dir/frames, e.g. an earlier run's).
function R.write(dir, opts)
  opts = opts or {}
  if type(dir) ~= "string" or dir == "" then error("report.write: dir must be a folder name", 2) end
  local summary = opts.summary
  if summary == nil then
    local ok, s = pcall(nms.read_json, dir .. "/summary.json")
    if not ok then error(("report.write: %s/summary.json: %s"):format(dir, tostring(s)), 2) end
    summary = s
  end
  if type(summary) ~= "table" then O.fail("nms.output.report.write", "summary", "must be a table", summary) end
  local mass = opts.mass or 80
  local weight = mass * (opts.gravity or 9.81)
  local frames = opts.frames ~= false and R.frames(dir, summary.dt_s, summary.sim_time_s) or nil
  local name = opts.name or summary.name
  local rows, col = R.metrics_rows(summary, name)
  local duration = type(summary.sim_time_s) == "number" and summary.sim_time_s or 0
  -- "NMS-ref: walked 10 s", "robot: walked 60 s", "drop: ran 4 s", "NMS-3: fell at 4.57 s"
  local who = name or (col ~= "paper" and col) or summary.scenario or "run"
  local title = opts.title or ("%s: %s"):format(who, summary.walked and ((col and "walked %g s" or "ran %g s"):format(round(duration, 2)))
    or R.status_text(summary))
  local data = {
    title = title, duration_s = round(duration, 6), frames = frames or nms.json.null,
    series = (opts.series and R.series_data(opts.series, { mass = mass, weight = weight })) or nms.json.null,
    stride = type(summary.analysed_stride) == "table" and summary.analysed_stride or nms.json.null,
  }
  local body = {
    ("<header><h1>%s</h1><p class=\"sub\">%s%s</p></header>"):format(esc(title),
      esc(summary.description or (summary.scenario and ("scenario " .. summary.scenario) or "")),
      opts.index and (" &middot; <a href=\"%s\">all configurations, the Table and the findings</a>"):format(esc(opts.index)) or ""),
    VIEWER:format(R.frame_key(weight)),
    "<section class=\"metricsbox\"><h2>Metrics",
    col and (col == "paper" and " beside the paper's" or (" beside the paper's (%s)"):format(esc(col))) or "", "</h2>",
    summary.analysed_stride and type(summary.analysed_stride) == "table"
      and ("<p class=\"note\">analysed stride: step %s, the paper's sixth step; cells: |rel. err.| &le; 15 %%, &le; 50 %%, more</p>")
        :format(tostring(nms.param("step", 6))) or "",
    metrics_html(rows, col), col and col ~= "paper" and ("<p class=\"note\">" .. esc(R.STANCE_NOTE) .. "</p>") or "",
    "</section>", VIEWER_END,
    "<div class=\"cols\"><section><h2>Parameters</h2>", params_html(summary, opts.scene), "</section></div>",
    figures_html(figures(dir)),
  }
  local text = page(title, table.concat(body), data, "nmsReport")
  local path = write_atomic(dir .. "/report.html", text)
  return path, #text
end

-- "human (scenes/human.lua), 80 kg": the scene's name and file (relative to
-- the nms home, so the page does not depend on where the tree is)
function R.scene_text(model)
  local src = tostring(model.source or "")
  local home = nms.home and (nms.home .. "/") or nil
  if home and src:sub(1, #home) == home then src = src:sub(#home + 1) end
  return ("%s (%s), %.2f kg"):format(tostring(model.name or "?"), src, model.mass or 0)
end

-- R.write_sim(dir, sim, summary, opts) -> path: the report of a sim that has
-- just written its outputs (nms.write_outputs, nms.paper.run_config.run): its series,
-- mass and gravity; prints where the page is.
function R.write_sim(dir, sim, summary, opts)
  opts = opts or {}
  local model = sim:model()
  local c0 = os.clock()
  -- frames only when this run recorded them (a folder may hold an earlier run's)
  local rl = nms.render
  local recorded = rl and rawget(rl, "recorded") and rl.recorded[dir .. "/frames"] ~= nil
  local path, bytes = R.write(dir, { summary = summary, series = sim:series(), mass = model.mass, frames = recorded,
    gravity = type(model.gravity) == "number" and model.gravity or nil, index = opts.index, name = opts.name,
    scene = R.scene_text(model) })
  print(("report: %s (%.0f kB, written in %.2f s CPU)"):format(path, bytes / 1000, os.clock() - c0))
  return path, bytes
end

-- ---------------------------------------------------------------- the paper
-- R.write_index(root, opts) -> path, bytes: the four configurations side by
-- side (frames in step by simulated time or by gait phase), the analysed
-- strides' ankle power, the Table with the relative error per cell, the
-- findings and the figures.
--   opts.configs = {{key, name, colour, summary, cycle = {col = list}}} (summary.analysed_stride, dt_s, sim_time_s)
--   opts.rows = {{key, name, unit}} (the Table's rows), opts.paper = gait.paper,
--   opts.findings = {{text, held, detail}}, opts.header = text, opts.title,
--   opts.frames = false: the runs recorded none (frames in the folders are older)
function R.write_index(root, opts)
  opts = opts or {}
  if type(opts.configs) ~= "table" or #opts.configs == 0 then
    O.fail("nms.output.report.write_index", "configs", "must list the runs", opts.configs)
  end
  local paper = opts.paper or gait.paper
  local cfgs = {}
  local band = ref_band(R.PANELS[4].band, 2)
  for _, c in ipairs(opts.configs) do
    local s = c.summary or {}
    local fr = opts.frames ~= false and R.frames(root .. "/" .. c.key, s.dt_s, s.sim_time_s) or nil
    local st = type(s.analysed_stride) == "table" and s.analysed_stride.t_start_s and s.analysed_stride or nil
    local cyc
    if c.cycle and st then
      local pw = c.cycle["ankle_power_" .. st.side .. "_W"]
      local pct = c.cycle.gait_cycle_pct
      if pw and pct then
        cyc = { pct = {}, p = {} }
        for i = 1, #pct do cyc.pct[i] = round(pct[i], 2); cyc.p[i] = round(pw[i] / (opts.mass or 80), 3) end
      end
    end
    local status = R.status_text(s)
    cfgs[#cfgs + 1] = { key = c.key, name = c.name, colour = c.colour or "#000000", status = status,
      link = c.key .. "/report.html", frames = fr or nms.json.null, duration_s = round(s.sim_time_s or 0, 6),
      stride = st or nms.json.null, cycle = cyc or nms.json.null }
  end
  -- the Table
  local t = { "<table class=\"metrics big\" id=\"table\"><thead><tr><th rowspan=\"2\">measure</th><th rowspan=\"2\">unit</th>" }
  for _, c in ipairs(opts.configs) do
    t[#t + 1] = ("<th colspan=\"3\" class=\"cfg\" style=\"border-top:3px solid %s\">%s</th>"):format(esc(c.colour or "#000"), esc(c.name))
  end
  t[#t + 1] = "</tr><tr>"
  for _ = 1, #opts.configs do t[#t + 1] = "<th>ours</th><th>paper</th><th>rel. err.</th>" end
  t[#t + 1] = "</tr></thead><tbody><tr><td>status</td><td></td>"
  for i = 1, #opts.configs do t[#t + 1] = ("<td colspan=\"2\">%s</td><td>walked</td>"):format(esc(cfgs[i].status)) end
  t[#t + 1] = "</tr>"
  for _, row in ipairs(opts.rows or gait.ROWS) do
    local d = digits_of(row.key)
    t[#t + 1] = ("<tr data-key=\"%s\"><td>%s</td><td>%s</td>"):format(esc(row.key), esc(row.name), esc(row.unit))
    local pk = R.paper_key(row)
    local title = R.ANKLE_STANCE[row.key] and " title=\"the paper's value is a stance value: see the stance row\"" or ""
    for _, c in ipairs(opts.configs) do
      local m = c.summary and type(c.summary.metrics) == "table" and c.summary.metrics or {}
      local p = pk and paper[c.name] and paper[c.name][pk]
      local txt, rel = rel_text(m[row.key], p)
      t[#t + 1] = ("<td class=\"num ours\">%s</td><td class=\"num paper\"%s>%s</td><td class=\"num rel %s\">%s</td>"):format(
        fmt(m[row.key], d), title, fmt(p, d), rel_class(rel), txt)
    end
    t[#t + 1] = "</tr>"
  end
  t[#t + 1] = "</tbody></table>"
  -- the findings
  local f = { "<ol class=\"findings\" id=\"findings\">" }
  for _, x in ipairs(opts.findings or {}) do
    f[#f + 1] = ("<li class=\"%s\"><b>%s</b>: %s<br><span class=\"note\">%s</span></li>"):format(x.held and "held" or "nothold",
      x.held and "held" or "did not hold", esc(x.text), esc(x.detail or ""))
  end
  f[#f + 1] = "</ol>"
  -- the panels of the four runs
  local g = { "<div class=\"grid\" id=\"grid\">" }
  for i, c in ipairs(cfgs) do
    g[#g + 1] = ("<div class=\"cell\" style=\"border-color:%s\"><div class=\"cellhead\"><a href=\"%s\"><b>%s</b></a> <span class=\"note\">%s</span></div>" ..
      "<img id=\"frame%d\" alt=\"%s\"><div class=\"note\" id=\"info%d\"></div></div>"):format(esc(c.colour), esc(c.link),
      esc(c.name), esc(c.status), i, esc(c.name), i)
  end
  g[#g + 1] = "</div>"
  local title = opts.title or "The paper's experiments: NMS-ref, NMS-1, NMS-2, NMS-3"
  local body = {
    ("<header><h1>%s</h1><p class=\"sub\">%s</p><p class=\"sub\">each run's own page: %s</p></header>"):format(esc(title),
      esc(opts.header or ""), (function()
        local l = {}
        for _, c in ipairs(cfgs) do l[#l + 1] = ("<a href=\"%s\">%s</a>"):format(esc(c.link), esc(c.name)) end
        return table.concat(l, ", ")
      end)()),
    "<div class=\"controls\"><button id=\"play\" type=\"button\">&#9654; play</button>",
    "<input id=\"slider\" type=\"range\" min=\"0\" max=\"1\" step=\"0.001\" value=\"0\" aria-label=\"time or phase\">",
    "<span id=\"time\" class=\"time\"></span></div>",
    "<div class=\"controls small\"><label>frames in step by <select id=\"mode\"><option value=\"time\">simulated time</option>",
    "<option value=\"phase\">gait phase of the analysed stride</option></select></label>",
    "<label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option><option value=\"1\" selected>1x</option></select></label>",
    "<span class=\"keys\">keys: &larr; &rarr; one frame (or 1 %), shift 1 s (10 %), space play</span></div>",
    table.concat(g),
    R.frame_key((opts.mass or 80) * (opts.gravity or 9.81)),
    "<section><h2>Ankle power over the analysed stride</h2><div class=\"plots wide\"><canvas id=\"cycleplot\" height=\"260\"></canvas>",
    "<div class=\"legend\" id=\"cyclelegend\"></div></div></section>",
    "<div class=\"cols\"><section><h2>Global gait measures and ankle power analysis</h2>", table.concat(t),
    "<p class=\"note\">rel. err. = (ours - paper) / |paper|; cells: |rel. err.| &le; 15 %, &le; 50 %, more; ", esc(R.STANCE_NOTE),
    "</p></section></div>",
    "<section><h2>The paper's findings</h2>", table.concat(f), "</section>",
    figures_html(figures(root)),
    -- the robustness study's section, when out/robustness/robustness.json exists
    require("nms.output.robustness_report").index_html(root) or "",
  }
  local data = { title = title, configs = cfgs, band = band or nms.json.null }
  local text = page(title, table.concat(body), data, "nmsIndex")
  local path = write_atomic(root .. "/index.html", text)
  return path, #text
end

return R
