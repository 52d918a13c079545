-- Tests of nms.render (C), scripts/nms/output/render.lua and scripts/nms/output/plot.lua
-- through the real host. EGL must open (llvmpipe is enough): if it cannot,
-- these fail with the EGL error rather than skip.
local T = require("nms.test")
local render = require("nms.output.render")
local plot = require("nms.output.plot")
local C = nms.render
local OUT = nms.out_dir or "out/tests/test_render"
C.mkdirs(OUT)

local function exists(p) local f = io.open(p, "rb"); if f then f:close() end; return f ~= nil end
local function png_size(p)
  local f = io.open(p, "rb"); if not f then return nil end
  local s = f:read(24); f:close()
  if not s or s:sub(1, 8) ~= "\137PNG\r\n\26\n" then return nil end
  local function be(i) local a, b, c, d = s:byte(i, i + 3); return ((a * 256 + b) * 256 + c) * 256 + d end
  return be(17), be(21)
end

-- a shank from (0,0) to (0,0.5), camera (0,0.5), 1 m per image height
local shank = {
  title = "shank", time = 0.25,
  segments = { { a = { 0, 0 }, b = { 0, 0.5 }, side = 1, thickness = 0.05 } },
  joints = { { p = { 0, 0.5 }, r = 0.02 } },
  muscles = { { points = { { 0.03, 0.45 }, { 0.03, 0.05 } }, act = 1.0, kind = "muscle" },
              { points = { { -0.05, 0.45 }, { -0.05, 0.05 } }, act = 0.2, kind = "spring" } },
  contacts = { { p = { 0, 0 }, f = { 0, 1000 } } },
  camera = { center = { 0, 0.5 }, scale = 1.0 },
}

-- the null backend, hand calculation: x = 320, y from 480 to 240
local dl = C.drawlist(shank, { width = 640, height = 480 })
local seg
for _, p in ipairs(dl.prims) do if p.tag == "segment" and p.type == "line" then seg = p; break end end
T.check("drawlist has the segment", seg ~= nil)
T.near("segment x1", seg and seg.x1, 320, 1e-4)
T.near("segment y1", seg and seg.y1, 480, 1e-4)
T.near("segment y2", seg and seg.y2, 240, 1e-4)
local nspring, red = 0, nil
for _, p in ipairs(dl.prims) do
  if p.tag == "spring" then nspring = nspring + 1 end
  if p.tag == "muscle" then red = p end
end
T.check("zigzag spring has 15 lines", nspring == 15, "got " .. nspring)
T.near("full activation is red", red and red.r, 0.80, 1e-6)

-- errors name the field
local ok, err = pcall(C.drawlist, { segments = { { a = { 0 }, b = { 1, 1 } } } })
T.check("bad point names the field", not ok and tostring(err):find("figure.segments[1].a", 1, true), err)
ok, err = pcall(C.drawlist, { muscles = { { points = { { 0, 0 }, { 1, 1 } }, kind = "rope" } } })
T.check("bad kind names the field", not ok and tostring(err):find("figure.muscles[1].kind", 1, true), err)

-- EGL: info, PNG, hashes
local info = C.info()
T.check("info names a renderer", type(info.renderer) == "string" and #info.renderer > 0, info.renderer)
print("  renderer: " .. tostring(info.renderer) .. ", platform " .. tostring(info.platform))
local path, hash = C.figure_png(shank, OUT .. "/shank.png", { width = 320, height = 240 })
local w, h = png_size(path)
T.check("figure_png writes a 320x240 PNG", w == 320 and h == 240)
T.check("no .tmp left behind", not exists(OUT .. "/shank.png.tmp"))
T.check("pixels_hash(file) = returned hash", C.pixels_hash(path) == hash)
T.check("render_hash is deterministic",
  C.render_hash(shank, { width = 320, height = 240 }) == hash and
  C.render_hash(shank, { width = 320, height = 240 }) == hash)
local moved = { segments = { { a = { 0.1, 0 }, b = { 0.1, 0.5 }, side = 1 } }, camera = shank.camera }
T.check("a different pose hashes differently", C.render_hash(moved, { width = 320, height = 240 }) ~= hash)
-- muscles / grf are switches with levels: true draws as 1 does, false as 0
T.check("opts.muscles = true draws as muscles = 1",
  C.render_hash(shank, { width = 320, height = 240, muscles = true, grf = true })
    == C.render_hash(shank, { width = 320, height = 240, muscles = 1, grf = 1 }))
T.check("opts.muscles = false draws as the default",
  C.render_hash(shank, { width = 320, height = 240, muscles = false, grf = false }) == hash)

-- filmstrips: a stride of figures walking forward
local figs = {}
for i = 0, 5 do
  local x, s = 0.25 * i, math.sin(i)
  figs[#figs + 1] = {
    time = 0.2 * i, title = "stride",
    segments = {
      { a = { x, 1.0 }, b = { x, 1.7 }, side = 2, thickness = 0.1 },
      { a = { x, 1.0 }, b = { x + 0.2 * s, 0.5 }, side = 0 },
      { a = { x + 0.2 * s, 0.5 }, b = { x + 0.1 * s, 0.05 }, side = 0 },
      { a = { x, 1.0 }, b = { x - 0.2 * s, 0.5 }, side = 1 },
      { a = { x - 0.2 * s, 0.5 }, b = { x - 0.1 * s, 0.05 }, side = 1 },
    },
    camera = { center = { x, 0.9 }, scale = 2.0 },
  }
end
local p1 = C.filmstrip(figs, OUT .. "/strip_overlay.png", { mode = "overlay", width = 800, height = 400 })
T.check("overlay filmstrip written", png_size(p1) == 800)
local p2 = render.filmstrip_from_samples(figs, OUT .. "/strip_side.png", { mode = "side", count = 4 })
T.check("side filmstrip 4 x 160 px wide", png_size(p2) == 640)
ok, err = pcall(C.filmstrip, figs, OUT .. "/x.png", { mode = "sideways" })
T.check("bad mode named", not ok and tostring(err):find("opts.mode", 1, true), err)
-- without an options table: the default 640 x 480 overlay, the same pixels as with {}
local p0, h0 = C.filmstrip(figs, OUT .. "/strip_noopts.png")
local _, h1 = C.filmstrip(figs, OUT .. "/strip_emptyopts.png", {})
T.check("filmstrip without opts: 640 px wide, as with {}", png_size(p0) == 640 and h0 == h1, h0)

-- one row per configuration, labelled, the clock in % of each row's stride
local rowsA, rowsB = {}, {}
for i = 1, 3 do rowsA[i] = figs[i]; rowsB[i] = figs[i + 3] end
local pr = render.filmstrip_rows({ { label = "NMS-ref", figs = rowsA, stride = { t_start_s = 0, t_end_s = 0.8 } },
  { label = "NMS-3", figs = rowsB, stride = { t_start_s = 0.6, t_end_s = 1.4 } } }, OUT .. "/strip_rows.png",
  { mode = "side", time = "stride", legend = true })
local rw, rh = select(2, C.pixels_hash(pr))
T.check("two rows of 3: 480 x 760 px (160 a figure, 360 a row + 40)", rw == 480 and rh == 760, rw .. "x" .. tostring(rh))
T.check("stride_clock: t 0.2 in 0..0.8 s is 25 % stride", render.stride_clock({ time = 0.2 }, { t_start_s = 0, t_end_s = 0.8 })
  == "25 % stride")
T.check("... t 1.0 in 0.6..1.4 s is 50 %", render.stride_clock({ time = 1.0 }, { 0.6, 1.4 }) == "50 % stride")
-- the clock text is what the panel shows: a figure with clock draws that text, not the time
local dlc = C.drawlist({ time = 0.4, clock = "50 % stride", segments = figs[1].segments, camera = figs[1].camera })
local clk = {}
for _, p in ipairs(dlc.prims) do if p.type == "text" then clk[#clk + 1] = p.text end end
T.check("figure.clock is drawn instead of t = ...", table.concat(clk, "|"):find("50 % stride", 1, true)
  and not table.concat(clk, "|"):find("t = 0.400 s", 1, true), table.concat(clk, "|"))
ok, err = pcall(render.filmstrip_rows, { { label = "a", figs = rowsA }, { label = "b", figs = { figs[1] } } }, OUT .. "/x.png")
T.check("rows of different lengths: an error naming the row", not ok and tostring(err):find("rows[2] has 1 figures", 1, true), err)
ok, err = pcall(render.filmstrip_rows, { { label = "a", figs = rowsA } }, OUT .. "/x.png", { time = "stride" })
T.check("time = stride without a stride: an error naming it", not ok and tostring(err):find("rows[1].stride", 1, true), err)
ok, err = pcall(C.filmstrip, figs, OUT .. "/x.png", { rows = 4 })
T.check("6 figures in 4 rows: refused", not ok and tostring(err):find("do not split into 4 rows", 1, true), err)
ok, err = pcall(C.filmstrip, figs, OUT .. "/x.png", { rows = { "a", 3 } })
T.check("a row label that is no string: refused naming it", not ok and tostring(err):find("opts.rows[2]", 1, true), err)
-- strips with a legend: one key in a band at the bottom (tests/test_filmstrip.c
-- counts its texts in the draw list); an overlay strip shows it too
local ls = C.filmstrip(figs, OUT .. "/strip_side_legend.png", { mode = "side", legend = true })
local lo = C.filmstrip(figs, OUT .. "/strip_overlay_legend.png", { mode = "overlay", legend = true, spread = 0.2 })
T.check("side and overlay strips with a legend written", exists(ls) and exists(lo))
T.check("an overlay with legend differs from one without (the key is drawn)",
  C.pixels_hash(lo) ~= C.pixels_hash(C.filmstrip(figs, OUT .. "/strip_overlay_nolegend.png", { mode = "overlay", spread = 0.2 })))

-- record() with a stand-in sim (the engine's sim has the same methods)
local fake = { t = 0, cbs = {} }
function fake:dt() return 0.001 end
function fake:time() return self.t end
function fake:on_step(fn, n) self.cbs[#self.cbs + 1] = { fn = fn, n = n } end
function fake:figure()
  local f = figs[1 + math.floor(self.t * 10) % #figs]
  return { time = self.t, title = "fake", segments = f.segments, camera = f.camera,
           treadmill = { speed = 1.2, phase = 1.2 * self.t } }
end
function fake:run(steps)
  for k = 1, steps do
    self.t = k * self:dt()
    for _, cb in ipairs(self.cbs) do if k % cb.n == 0 then cb.fn(self) end end
  end
end
local frames = OUT .. "/frames"
local rec = render.record(fake, { dir = frames, every_ms = 33.3, width = 160, height = 120, follow = false })
fake:run(200)
-- frame 0 at t = 0, then every 33 steps: 33, 66, ..., 198 -> 6 more
T.check("record every 33 steps", rec.every_steps == 33, rec.every_steps)
T.check("7 frames recorded", rec.frames == 7, rec.frames)
T.check("frame_00000.png and frame_00006.png exist",
  exists(frames .. "/frame_00000.png") and exists(frames .. "/frame_00006.png") and
  not exists(frames .. "/frame_00007.png"))
T.check("record(enabled=false) does nothing", render.record(fake, { enabled = false }).frames == 0)

-- video: an MP4 where ffmpeg is, else one message and the PNGs kept
local has_ffmpeg = os.execute("command -v ffmpeg >/dev/null 2>&1") == true
local printed, real_print = {}, print
print = function(...) printed[#printed + 1] = table.concat({ ... }, " ") end
local v1 = render.video(frames, { fps = 30, gif = true })
local v2 = render.video(frames, { fps = 30 })
print = real_print
if has_ffmpeg then
  T.check("video made an mp4 and a gif", v1 and exists(v1.mp4) and exists(v1.gif))
else
  T.check("no ffmpeg: nil and one message", v1 == nil and v2 == nil and #printed == 1 and
    printed[1]:find("ffmpeg not found; kept the PNG frames in " .. frames, 1, true), printed[1])
  T.check("PNG frames kept", exists(frames .. "/frame_00000.png"))
end

-- plot.to_clinical: straight hip/knee = 0 flexion, ankle phi 90 = neutral,
-- phi 100 = 10 deg plantar flexion = -10 dorsiflexion
T.near("hip 180 -> 0", plot.to_clinical("hip", 180), 0, 0)
T.near("knee 160 -> 20", plot.to_clinical("knee", 160), 20, 0)
T.near("ankle 100 -> -10", plot.to_clinical("ankle", 100), -10, 0)
T.near("joint index 0 is the ankle", plot.to_clinical(0, 80), 10, 0)
T.check("list form", plot.to_clinical("knee", { 180, 170 })[2] == 10)

-- plots from a synthetic stride CSV
local csvp = OUT .. "/cycle.csv"
local f = assert(io.open(csvp, "w"))
f:write("# synthetic stride for the plot test\ncycle_pct,phi_hip,phi_knee,phi_ankle,P_ankle,l_sol,F_sol,l_gas,F_gas\n")
for i = 0, 50 do
  local pc, a = 2 * i, 2 * math.pi * i / 50
  f:write(("%g,%g,%g,%g,%g,%g,%g,%g,%g\n"):format(pc, 160 + 20 * math.cos(a), 170 - 30 * math.sin(a) ^ 2,
    90 + 10 * math.sin(a), 2.5 * math.max(0, math.sin(a - 2)), 0.3 + 0.02 * math.cos(a),
    1000 + 800 * math.sin(a), 0.5 + 0.02 * math.sin(a), 600 + 400 * math.cos(a)))
end
f:close()
local gp = OUT .. "/gait.png"
plot.gait_cycle { csv = csvp, out = gp, x = "cycle_pct", geyer = true,
  columns = { hip = "phi_hip", knee = "phi_knee", ankle = "phi_ankle", ankle_power = "P_ankle" } }
T.check("gait_cycle PNG", png_size(gp) == 1000)
plot.gait_cycle { csv = csvp, out = OUT .. "/gait_winter.png", x = "cycle_pct", geyer = true,
  reference = "winter", columns = { hip = "phi_hip", knee = "phi_knee", ankle = "phi_ankle", ankle_power = "P_ankle" } }
T.check("gait_cycle with winter (no power band)", png_size(OUT .. "/gait_winter.png") == 1000)
plot.force_length { csv = csvp, out = OUT .. "/fl.png", series = {
  { x = "l_sol", y = "F_sol", label = "SOL" }, { x = "l_gas", y = "F_gas", label = "GAS" } } }
T.check("force_length PNG", png_size(OUT .. "/fl.png") == 800)
plot.lines { csv = csvp, out = OUT .. "/lines.png", x = "cycle_pct", y = { "F_sol", "F_gas" },
  labels = { "soleus", "gastrocnemius" }, title = "forces", ylabel = "N" }
T.check("lines PNG", png_size(OUT .. "/lines.png") == 800)
T.check("plot leaves no temp files", not exists(OUT .. "/lines.png.tmp") and not exists(OUT .. "/lines.png.gp"))
ok, err = pcall(plot.lines, { csv = csvp, out = OUT .. "/bad.png", x = "cycle_pct", y = { "F_nope" } })
T.check("missing column names file and column", not ok and tostring(err):find(csvp, 1, true)
  and tostring(err):find("'F_nope'", 1, true), err)

T.finish()
