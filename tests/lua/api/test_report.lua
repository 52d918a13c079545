-- Tests of the report pages (scripts/nms/output/report.lua): the page's
-- data from a synthetic series, bad input, then a real run (NMS-ref, 5.2 s,
-- frames and -D report=1) opened in headless Debian chromium at #t=5.0: the
-- rendered DOM and a screenshot must show the frame at 5.0 s, the plot cursor
-- at 5.0 s and the paper's numbers in the table; the same for the paper's
-- index page (index.html) laid over that run. Without a browser the browser
-- checks are skipped with a message saying so.
local T = require("nms.test")
local report = require("nms.output.report")
local gait = nms.gait
local OUT = nms.out_dir or "out/tests/test_report"
local BIN = nms.params.nms_bin or (nms.home .. "/build/nms")
nms.mkdir(OUT)
os.execute("rm -rf '" .. OUT:gsub("'", "'\\''") .. "/drop'")

local function exists(p) local f = io.open(p, "rb"); if f then f:close() end; return f ~= nil end
local function read(p) return assert(nms.read_file(p)) end
local function shq(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

-- ---------------------------------------------------------------- data
-- a 2 s synthetic series at 1 ms: hip angle 170 deg (10 deg flexion), left
-- contact 0.1-0.7 s and 1.1-1.7 s (heel strikes at 0.1, 1.1 s)
local s = { t_s = {}, hip_angle_l_deg = {}, ankle_power_l_W = {}, grf_y_l_N = {}, contact_l = {}, contact_r = {},
  act_SOL_l = {} }
for i = 1, 2001 do
  local t = (i - 1) * 0.001
  s.t_s[i] = t
  s.hip_angle_l_deg[i] = 170
  s.ankle_power_l_W[i] = 160        -- 2 W/kg at 80 kg
  s.grf_y_l_N[i] = 784.8            -- one body weight (80 kg, 9.81)
  s.act_SOL_l[i] = 0.25
  local ph = t % 1.0
  s.contact_l[i] = (ph >= 0.1 and ph < 0.7) and 1 or 0
  s.contact_r[i] = 0
end
local d = report.series_data(s, { mass = 80, weight = 784.8 })
T.check("series: 100 Hz (every 10 ms)", d and math.abs(d.h - 0.01) < 1e-12, d and d.h)
T.check("series: 201 samples", d and d.n == 201, d and d.n)
local byid = {}
for _, p in ipairs(d.panels) do byid[p.id] = p end
T.near("hip 170 deg -> 10 deg flexion", byid.hip and byid.hip.lines[1].v[5], 10, 1e-9)
T.near("ankle power 160 W -> 2 W/kg", byid.ankle_power and byid.ankle_power.lines[1].v[5], 2, 1e-9)
T.near("GRF 784.8 N -> 100 % body weight", byid.grf_y and byid.grf_y.lines[1].v[5], 100, 1e-9)
T.near("SOL activation kept", byid.act and byid.act.lines[1].v[5], 0.25, 1e-9)
T.check("no knee panel without knee columns", byid.knee == nil)
T.check("the hip panel has the human band (100 points)", byid.hip.band and #byid.hip.band.mean == 100)
T.near("band hip mean at heel strike = the file's first row", byid.hip.band.mean[1],
  nms.plot.read_csv(nms.home .. "/" .. report.REFERENCE.file).rows[1][2], 0.05)
T.check("heel strikes of the left leg at 0.1 and 1.1 s", d.heel_strikes and #d.heel_strikes.l == 2
  and math.abs(d.heel_strikes.l[1] - 0.1) < 1e-9 and math.abs(d.heel_strikes.l[2] - 1.1) < 1e-9)
-- 60 s at 1 ms: at most R.MAX_SAMPLES per channel
local long = { t_s = {}, hip_angle_l_deg = {} }
for i = 1, 60001 do long.t_s[i] = (i - 1) * 0.001; long.hip_angle_l_deg[i] = 170 end
local dl = report.series_data(long, { mass = 80, weight = 784.8 })
T.check("60 s: at most 3000 samples per channel, 50 Hz or finer", dl.n <= report.MAX_SAMPLES and dl.h <= 0.021,
  dl.n .. " samples every " .. dl.h .. " s")

-- bad input names what is wrong
local ok, err = pcall(report.write, OUT .. "/missing")
T.check("a folder without summary.json is an error naming it", not ok and tostring(err):find("missing/summary.json", 1, true), err)
ok, err = pcall(report.write_index, OUT, {})
T.check("write_index without configs names the field", not ok and tostring(err):find("option 'configs' must list the runs", 1, true), err)

-- -D report=yes is refused before the run; another scenario (the passive
-- drop: no muscles, no paper column) writes its page too
local rc0, log0 = T.sh(("%s run %s/scripts/drop.lua -o %s/drop -D duration=0.2 -D report=yes"):format(shq(BIN),
  shq(nms.home), shq(OUT)))
T.check("-D report=yes: an error naming the flag", rc0 ~= 0 and log0:find("-D report=yes: must be 0 or 1", 1, true) ~= nil, log0:sub(1, 200))
T.check("... before the run wrote anything", not exists(OUT .. "/drop/summary.json"))
rc0, log0 = T.sh(("%s run %s/scripts/drop.lua -o %s/drop -D duration=0.2 -D report=1"):format(shq(BIN), shq(nms.home), shq(OUT)))
local dpage = exists(OUT .. "/drop/report.html") and read(OUT .. "/drop/report.html") or ""
T.check("drop.lua -D report=1 writes its page", rc0 == 0 and dpage:find("grf_over_weight", 1, true) ~= nil, log0:sub(-300))
-- frames left in the folder by an earlier run are not this run's: not shown
rc0 = T.sh(("%s run %s/scripts/drop.lua -o %s/drop -D duration=0.2 -D report=1 -D frames=1"):format(shq(BIN), shq(nms.home), shq(OUT)))
local with = rc0 == 0 and read(OUT .. "/drop/report.html") or ""
T.check("drop with frames: the page has them", with:find('"frames":{"dir":"frames"', 1, true) ~= nil)
rc0 = T.sh(("%s run %s/scripts/drop.lua -o %s/drop -D duration=0.2 -D report=1"):format(shq(BIN), shq(nms.home), shq(OUT)))
local without = rc0 == 0 and read(OUT .. "/drop/report.html") or ""
T.check("a later run without frames does not show the earlier run's", without:find('"frames":null', 1, true) ~= nil
  and exists(OUT .. "/drop/frames/frame_00000.png"))

-- ---------------------------------------------------------------- a real run
local RUN = OUT .. "/run"
os.execute("rm -rf " .. shq(RUN))
local rc, log = T.sh(("%s run %s/scripts/nms_ref.lua -o %s -D duration=5.2 -D frames=1 -D report=1"):format(shq(BIN),
  shq(nms.home), shq(RUN)))
T.check("nms_ref with -D report=1 runs", rc == 0, log:sub(-400))
T.check("it prints where the page is", log:find("report: " .. RUN .. "/report.html", 1, true) ~= nil)
local page = exists(RUN .. "/report.html") and read(RUN .. "/report.html") or ""
local summary = nms.read_json(RUN .. "/summary.json")
T.check("report.html written", #page > 10000, #page)
T.check("self-contained: no http(s) link, no external script", not page:find("https?://") and not page:find("<script src", 1, true))
T.check("the page names the state hash", page:find(summary.state_hash, 1, true) ~= nil)
T.check("... the scene, dt, seed and gain set", page:find("<th>scene</th><td>human (scenes/human.lua), 80.00 kg</td>", 1, true)
  and page:find("<th>dt</th><td>0.000125 s</td>", 1, true) and page:find("<th>seed</th><td>1</td>", 1, true)
  and page:find("<th>gain set</th><td>seed_ref</td>", 1, true))
T.check("no date in the page", not page:find("20%d%d%-%d%d%-%d%d") and not page:find("UTC", 1, true))
local fj = nms.read_json(RUN .. "/frames/frames.json")
-- the engine: frames every round(1/30 s / dt) steps from t = 0
local every = math.floor(1 / 30 / summary.dt_s + 0.5) * summary.dt_s
T.near("frames.json: one frame every round(1/30 s / dt) steps", fj.every_s, every, 1e-12)
local K = math.floor(5.0 / every + 0.5)   -- the frame at 5.0 s: 150 at dt 0.125 ms
T.check("frames are not doubled at t = 0",
  nms.render.pixels_hash(RUN .. "/frames/frame_00000.png") ~= nms.render.pixels_hash(RUN .. "/frames/frame_00001.png"))
-- the page again from the same outputs gives the same bytes (nothing time-dependent)
local again = report.write(RUN, { summary = summary })
local b1 = read(RUN .. "/report.html")
report.write(RUN, { summary = summary })
T.check("report.write returns the path", again == RUN .. "/report.html")
T.check("the same outputs give the same page, byte for byte", read(RUN .. "/report.html") == b1)
nms.write_file(RUN .. "/report.html", page) -- the run's own page (with its series) back

-- the paper's index over this one run (four links to it)
local IDX = OUT .. "/paper"
os.execute("rm -rf " .. shq(IDX) .. " && mkdir -p " .. shq(IDX))
local cfgs = {}
for _, c in ipairs({ { "ref", "NMS-ref" }, { "nms1", "NMS-1" }, { "nms2", "NMS-2" }, { "nms3", "NMS-3" } }) do
  os.execute(("ln -s ../run %s/%s"):format(shq(IDX), c[1]))
  cfgs[#cfgs + 1] = { key = c[1], name = c[2], colour = "#336699", summary = summary }
end
local F = require("nms.paper.findings")
local ipath, ibytes = report.write_index(IDX, { configs = cfgs, rows = F.TABLE_ROWS, findings = {
  { text = "a finding", held = true, detail = "why" } }, header = "test" })
T.check("index.html written", exists(ipath) and ibytes > 5000, ibytes)

-- a scenario name holding "<!--<script>" (the script-data escape state) and
-- "</script>": the data block holds no "<" at all, the title says it
-- escaped; a diverged run is titled "diverged", a refused one "refused"
local EVIL = OUT .. "/evil"
nms.mkdir(EVIL)
local evil_name = "x<!--<script>y</script>&z"
report.write(EVIL, { summary = { scenario = evil_name, walked = false, status = "diverged", fall_time_s = 2.1,
  sim_time_s = 2.1, fall_reason = "segment shank_l speed 118 m/s beyond 100 m/s", dt_s = 0.000125, metrics = {} },
  series = s, name = evil_name })
local ep = read(EVIL .. "/report.html")
local edata = ep:match('<script type="application/json" id="nms%-data">(.-)</script>') or ""
T.check("an evil scenario name: no '<' inside the data block", edata ~= "" and not edata:find("<", 1, true), edata:sub(1, 120))
T.check("... and JSON reads the name back as it was", (nms.json.decode(edata) or {}).title == evil_name .. ": diverged at 2.10 s",
  (nms.json.decode(edata) or {}).title)
T.check("a diverged run is titled 'diverged at 2.10 s', not 'fell'", ep:find("<h1>x&lt;!--&lt;script&gt;y&lt;/script&gt;&amp;z: diverged at 2.10 s</h1>",
  1, true) ~= nil and not ep:find("fell", 1, true), ep:match("<h1>.-</h1>"))
T.check("its status row says diverged and why", ep:find("<th>status</th><td>diverged at 2.10 s (segment shank_l speed 118 m/s", 1, true) ~= nil)
report.write(EVIL, { summary = { scenario = "nms2", walked = false, error = "springs: SOL.k must be > 0", metrics = {} } })
local rp = read(EVIL .. "/report.html")
T.check("a refused run is titled 'refused: <why>'", rp:find("<h1>nms2: refused: springs: SOL.k must be &gt; 0</h1>", 1, true) ~= nil,
  rp:match("<h1>.-</h1>"))
T.check("status texts: fell / interrupted / walked", report.status_text({ walked = false, status = "fell", fall_time_s = 4.567 }) ==
  "fell at 4.57 s" and report.status_text({ status = "interrupted", sim_time_s = 1 }) == "interrupted at 1.00 s"
  and report.status_text({ walked = true, sim_time_s = 10 }) == "walked 10 s" and report.status_text({}) == "did not run")
report.write(EVIL, { summary = { scenario = evil_name, walked = false, status = "diverged", fall_time_s = 2.1,
  sim_time_s = 2.1, dt_s = 0.000125, metrics = {} }, series = s, name = evil_name })

-- ---------------------------------------------------------------- the browser
-- NMS_BROWSER=none skips the browser checks; NMS_BROWSER=PATH picks one
local function find_browser()
  local env = os.getenv("NMS_BROWSER")
  if env == "none" then return nil end
  if env and env ~= "" then return env end
  for _, b in ipairs({ "chromium", "chromium-browser" }) do
    if os.execute("command -v " .. b .. " >/dev/null 2>&1") == true then return b end
  end
end
local browser = find_browser()
if not browser then
  print("skip: no chromium installed (apt-get install chromium" .. (os.getenv("NMS_BROWSER") == "none" and "; NMS_BROWSER=none" or "") ..
    "): the report pages were not opened in a browser")
  T.finish()
  return
end
local PROFILE = OUT .. "/chromium-profile"
local function chrome(url, what, extra)
  os.execute("rm -rf " .. shq(PROFILE))
  local cmd = ("%s --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking" ..
    " --disable-component-update --disable-sync --user-data-dir=%s --force-device-scale-factor=1" ..
    " --window-size=1400,1500 --virtual-time-budget=4000 --hide-scrollbars %s %s %s 2>/dev/null"):format(browser,
    shq(PROFILE), what, extra or "", shq(url))
  local p = io.popen(cmd)
  local out = p:read("a")
  p:close()
  return out
end
local function state_of(dom)
  local j = dom:match('<pre id="nms%-state"[^>]*>([^<]*)</pre>')
  if not j then return nil end
  j = j:gsub("&quot;", '"'):gsub("&amp;", "&")
  local ok2, st = pcall(nms.json.decode, j)
  return ok2 and st or nil
end
local abs = io.popen("cd " .. shq(RUN) .. " && pwd"):read("l")
local url = "file://" .. abs .. "/report.html#t=5.0"
-- one browser run: the DOM after the page's script and a screenshot of it
local shot = OUT .. "/shot.png"
os.remove(shot)
local dom = chrome(url, "--dump-dom --screenshot=" .. shq(shot))
local st = state_of(dom)
T.check("chromium renders the page (state block filled)", st ~= nil, dom:sub(1, 200))
st = st or {}
T.near("selected time from the URL: 5.0 s", st.t, 5.0, 1e-9)
T.check(("the frame shown is frame %d (the one at 5.0 s)"):format(K), st.frame == K, tostring(st.frame))
T.check("the img's src is that frame", dom:find(('<img id="frame" [^>]*src="frames/frame_%05d.png"'):format(K)) ~= nil
  or dom:find(('src="frames/frame_%05d.png"'):format(K), 1, true) ~= nil)
T.check("the time shown reads t = 5.000 s", dom:find('id="time" class="time">t = 5.000 s<', 1, true) ~= nil)
T.near("the cursor is at 5.0 s", st.cursor_t, 5.0, 1e-9)
-- the table: ours from summary.json, the paper's from nms.gait.paper. The
-- paper's ankle values are stance values (docs/RESULTS.md "The paper's experiments"):
-- they stand beside the stance rows, and the stride ankle rows have none.
-- The pairing is written out here, not taken from nms.output.report.
local paper = gait.paper["NMS-ref"]
local tbl = (dom:match('<table class="metrics" id="metrics">(.-)</table>') or ""):gsub(' class="num rel [a-z]+"', ' class="num rel"')
  :gsub(' title="[^"]*"', "")
local BESIDE = {   -- row key on the page -> the paper's key it stands beside (false: none)
  v_hat_mps = "v_hat_mps", stride_time_s = "stride_time_s", duty_factor = "duty_factor",
  metabolic_w_per_kg = "metabolic_w_per_kg", apo_onset_pct = "apo_onset_pct",
  ankle_e_pos_J = false, ankle_e_neg_J = false, ankle_e_tot_J = false, ankle_p_max_W = false,
  ankle_p_min_W = false, ankle_ppa = false,
  ankle_e_pos_stance_J = "ankle_e_pos_J", ankle_e_neg_stance_J = "ankle_e_neg_J", ankle_e_tot_stance_J = "ankle_e_tot_J",
  ankle_p_max_stance_W = "ankle_p_max_W", ankle_p_min_stance_W = "ankle_p_min_W", ankle_ppa_stance = "ankle_ppa",
}
local function cells(html, key)
  local row = html:match('<tr data%-key="' .. key:gsub("%p", "%%%0") .. '">(.-)</tr>')
  if not row then return nil end
  local c = {}
  for v in row:gmatch("<td[^>]*>([^<]*)</td>") do c[#c + 1] = v end
  return c
end
local rows_ok, rows_n, dash_ok, dash_n = 0, 0, 0, 0
for key, pk in pairs(BESIDE) do
  local c = cells(tbl, key)
  if pk then
    rows_n = rows_n + 1
    local dg = key == "apo_onset_pct" and 1 or 2
    local o, p = summary.metrics[key], paper[pk]
    -- rel. err. = (ours - paper) / |paper| (gait.compare), shown in percent;
    -- summary.json keeps 15 digits, so ours and rel. err. may round the other
    -- way at a last-digit tie: compared within half a unit of the last digit
    local rel = 100 * (o - p) / math.abs(p)
    local good = c and c[4] == ("%." .. dg .. "f"):format(p) and math.abs(tonumber(c[3]) - o) <= 0.5 * 10 ^ -dg + 1e-9
      and math.abs(tonumber((c[5]:gsub(" %%", ""))) - rel) <= 0.05 + 1e-6
    if good then rows_ok = rows_ok + 1
    else print(("  row %s: page %s; want ours %.4f, paper %." .. dg .. "f, rel %.2f %%"):format(key,
      c and table.concat(c, " | ") or "missing", o, p, rel)) end
  else
    dash_n = dash_n + 1
    if c and c[4] == "-" and c[5] == "-" and math.abs(tonumber(c[3]) - summary.metrics[key]) <= 0.005 + 1e-9 then
      dash_ok = dash_ok + 1
    else print(("  stride row %s: page %s; want ours, then - -"):format(key, c and table.concat(c, " | ") or "missing")) end
  end
end
T.check(("report: the paper's %d NMS-ref numbers beside the rows docs/RESULTS.md compares"):format(rows_n),
  rows_n == 11 and rows_ok == rows_n, rows_ok .. "/" .. rows_n)
T.check("report: the stride ankle rows (P_min -66.29 ...) have no paper value beside them", dash_n == 6 and dash_ok == 6,
  dash_ok .. "/" .. dash_n)
local pm = cells(tbl, "ankle_p_min_stance_W")
T.check("report: P_min stance reads -57.30 in the paper's column", pm and pm[4] == "-57.30", pm and table.concat(pm, " | "))
T.check("report: the figure's key says blue = left, red = right and the GRF scale",
  dom:find("= left leg", 1, true) and dom:find("= right leg", 1, true) and dom:find("1 m of arrow per 1000 N", 1, true))

-- the screenshot: the frame's pixels where the page says it is, and the cursor's
T.check("screenshot written", exists(shot))
if exists(shot) and st.frame_rect and st.cursor then
  local W, H, px = nms.render.read_png(shot)
  local function at(x, y) local i = (y * W + x) * 4; return px:byte(i + 1), px:byte(i + 2), px:byte(i + 3) end
  -- the mean absolute difference between the shown region and frame k
  local fx, fy = st.frame_rect[1], st.frame_rect[2]
  local function diff(k)
    local w, h, fp = nms.render.read_png(("%s/frames/frame_%05d.png"):format(RUN, k))
    local sum, n = 0, 0
    for y = 0, h - 1, 3 do
      for x = 0, w - 1, 3 do
        local i = (y * w + x) * 4
        local r, g, b = at(fx + x, fy + y)
        sum = sum + math.abs(r - fp:byte(i + 1)) + math.abs(g - fp:byte(i + 2)) + math.abs(b - fp:byte(i + 3))
        n = n + 3
      end
    end
    return sum / n
  end
  local best, bestd = nil, math.huge
  local ds = {}
  for k = K - 3, K + 3 do
    local dk = diff(k)
    ds[#ds + 1] = ("%d: %.3f"):format(k, dk)
    if dk < bestd then best, bestd = k, dk end
  end
  print("  mean |screenshot - frame| per channel: " .. table.concat(ds, ", "))
  T.check(("the screenshot shows frame %d (best match of %d..%d)"):format(K, K - 3, K + 3), best == K and bestd < 1.0,
    table.concat(ds, ", "))
  -- the cursor: the 2 px column the page reports, in the cursor's black (no
  -- line of the plots is black: SOL and the right leg are red), inside the plot
  local red, n = 0, 0
  for y = st.cursor.top + 2, st.cursor.bottom - 2, 4 do
    for dx = 0, 1 do
      local r, g, b = at(st.cursor.x + dx, y)
      n = n + 1
      if r < 30 and g < 30 and b < 30 then red = red + 1 end
    end
  end
  T.check("the cursor column is black over the plot's height", n > 10 and red == n, red .. "/" .. n)
  -- and it sits at 5.0 s on the plot's axis: the plot area's frame (grey
  -- border) spans [x0, x1] for the window [v0, v1] the page reports
  local a = st.cursor.area or {}
  local xb0 = a.x0 and select(1, at(a.x0, st.cursor.top + 10))
  T.check("the plot area's left border is where the page says", xb0 and xb0 > 140 and xb0 < 170, tostring(xb0))
  if a.x0 then
    local want = a.x0 + (5.0 - a.v0) / (a.v1 - a.v0) * (a.x1 - a.x0)
    T.near("the cursor column is at 5.0 s on the time axis (px)", st.cursor.x + 1, want, 1.5)
  end
end

-- keyboard stepping: two frames on, then a second back (from the frame shown)
local kdom = chrome(url .. "&keys=ArrowRight,ArrowRight,Shift+ArrowLeft", "--dump-dom")
local kst = state_of(kdom) or {}
local K2 = math.floor(((K + 2) * every - 1.0) / every + 0.5)
T.check(("keys: right, right, shift+left from frame %d show frame %d"):format(K, K2), kst.frame == K2,
  tostring(kst.frame))
T.near("keys: the cursor follows (t = frame time - 1 s)", kst.t, (K + 2) * every - 1.0, 1e-6)

-- the index: the four panels at 5.0 s, the paper's numbers of all four columns
local iabs = io.popen("cd " .. shq(IDX) .. " && pwd"):read("l")
local idom = chrome("file://" .. iabs .. "/index.html#t=5.0", "--dump-dom")
local ist = state_of(idom) or { shown = {} }
local all = #ist.shown == 4
for _, x in ipairs(ist.shown) do all = all and x.frame == K and math.abs(x.t - 5.0) < 1e-9 end
T.check(("index: the four panels show frame %d at 5.0 s"):format(K), all, idom:match('<pre id="nms%-state"[^>]*>([^<]*)') or "")
local itbl = (idom:match('<table class="metrics big" id="table">(.-)</table>') or ""):gsub(' class="num rel [a-z]+"', ' class="num rel"')
  :gsub(' title="[^"]*"', "")
local found, want = 0, 0
for ci, c in ipairs(gait.CONFIGS) do
  for key, pk in pairs(BESIDE) do
    local v = pk and gait.paper[c][pk]
    local cc = cells(itbl, key)
    local pcell = cc and cc[2 + 3 * (ci - 1) + 2]
    if type(v) == "number" then
      want = want + 1
      local dg = key == "apo_onset_pct" and 1 or 2
      if pcell == ("%." .. dg .. "f"):format(v) then found = found + 1
      else print(("  index %s row %s: paper cell %s, want %." .. dg .. "f"):format(c, key, tostring(pcell), v)) end
    elseif not pk then
      want = want + 1
      if pcell == "-" then found = found + 1 else print(("  index %s stride row %s: paper cell %s, want -"):format(c, key,
        tostring(pcell))) end
    end
  end
end
-- 4 configurations: 5 stance + 1 e_tot stance rows and 4 + 2 (APO of NMS-ref/1) others with a value, 6 stride rows each "-"
T.check(("index: the Table's paper cells beside the RESULTS.md rows (%d cells)"):format(want), want == 4 * 6 + 4 * 4 + 2 + 4 * 6
  and found == want, found .. "/" .. want)
local i2 = cells(itbl, "ankle_p_min_stance_W")
T.check("index: NMS-2's P_min stance has the paper's -109.40 beside it", i2 and i2[2 + 3 * 2 + 2] == "-109.40",
  i2 and table.concat(i2, " | "))
-- the evil name's page is not blanked: the script ran and drew its plots
local eabs = io.popen("cd " .. shq(EVIL) .. " && pwd"):read("l")
local edom = chrome("file://" .. eabs .. "/report.html#t=1.0", "--dump-dom")
local est = state_of(edom)
T.check("the evil name's page runs its script (state at t = 1.0)", est and math.abs((est.t or 0) - 1.0) < 1e-9,
  edom:sub(1, 300))
T.check("... and shows its plots", edom:find('id="plot-hip"', 1, true) ~= nil)
local pdom = chrome("file://" .. iabs .. "/index.html#phase=50", "--dump-dom")
local pst = state_of(pdom) or { shown = {} }
local st1 = summary.analysed_stride
T.near("index at #phase=50: the middle of the analysed stride", pst.shown[1] and pst.shown[1].t,
  st1.t_start_s + 0.5 * (st1.t_end_s - st1.t_start_s), 1e-6)
T.finish()
