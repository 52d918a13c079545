-- nms.render = require("nms.output.render"): the C module nms.render
-- (engine/host/lua_render.c: figure_png, snapshot, filmstrip, info, ...) with the
-- Lua functions of this file added to it, one table under one name:
-- recording, video and filmstrips.
--
--   rec = render.record(sim, {dir=, every_ms=33.3, width=640, height=480,
--                             follow=true, scale=, center=, enabled=true})
--       writes dir/frame_00000.png (the current state) and then one frame
--       every every_ms of simulated time; rec.frames counts them. enabled=false
--       (e.g. from -D frames=0) makes it a no-op.
--   render.video(dir, {mp4=true, gif=false, fps=30, out=}) -> {mp4=, gif=} or
--       nil when ffmpeg is missing (said once; the PNGs stay).
--   figs = render.collect(sim, {every_ms=100, count=}) -> a list that fills
--       with sim:figure() tables as the sim runs.
--   render.filmstrip_from_samples(figs, path, {mode="overlay"|"side",
--       count=, spread=, width=, height=}) -> path, hash
--   render.filmstrip_rows({{label=, figs=, stride=}, ...}, path, {time="s"|"stride",
--       count=, mode=, legend=, ...}) -> path, hash: a labelled row a configuration
--   render.stride_clock(fig, stride) -> "40 % stride"
local cmod = rawget(_G, "nms") and nms.render
local M = type(cmod) == "table" and cmod or {}
-- the folders record() wrote frames to in this process (dir -> rec): the
-- report page shows frames only from these, never those of an earlier run
M.recorded = {}
local logged = false
local O = require("nms.options")

local function C()
  if not M.figure_png then
    error("nms.render: this build has no renderer (engine/host/lua_render.c)", 3)
  end
  return M
end

local function out_dir()
  return (rawget(_G, "nms") and nms.out_dir) or "out"
end

local function steps_every(sim, every_ms, what)
  if type(every_ms) ~= "number" or every_ms <= 0 then O.fail(what, "every_ms", "must be a number > 0", every_ms) end
  return math.max(1, math.floor(every_ms / 1000 / sim:dt() + 0.5))
end

function M.record(sim, opts)
  opts = opts or {}
  local rec = { dir = opts.dir or (out_dir() .. "/frames"), frames = 0 }
  if opts.enabled == false then return rec end
  local c = C()
  rec.every_steps = steps_every(sim, opts.every_ms or 1000 / 30, "nms.render.record")
  c.mkdirs(rec.dir)
  -- when the frames were taken, for the report page (scripts/nms/output/report.lua)
  rec.every_s = rec.every_steps * sim:dt()
  M.recorded[rec.dir] = rec
  if nms.write_json then
    nms.write_json(rec.dir .. "/frames.json", { every_steps = rec.every_steps, dt_s = sim:dt(), every_s = rec.every_s,
      t0_s = sim:time() })
  end
  local ropts = {
    width = opts.width or 640, height = opts.height or 480,
    follow = opts.follow ~= false, scale = opts.scale, center = opts.center,
    title = opts.title, legend = opts.legend,
  }
  -- the engine runs on_step callbacks before the step whose counter is a
  -- multiple of every_steps, so the first one comes at the current time again:
  -- one frame per simulated time (frame k is then at k * every_s)
  local last_t
  local function shoot(s)
    local t = s:time()
    if t == last_t then return end
    last_t = t
    local fig = s:figure()
    if not ropts.follow and not ropts.center then
      -- a fixed camera: where the first frame's camera was
      local cam = fig.camera and fig.camera.center or { 0, 1 }
      ropts.center = { cam[1], cam[2] }
    end
    c.figure_png(fig, ("%s/frame_%05d.png"):format(rec.dir, rec.frames), ropts)
    rec.frames = rec.frames + 1
  end
  shoot(sim)
  sim:on_step(shoot, rec.every_steps)
  if opts.log ~= false and c.info then
    local ok, info = pcall(c.info)
    if ok and not logged then
      logged = true
      print(("nms: frames to %s every %d steps (%s, EGL %s)"):format(
        rec.dir, rec.every_steps, info.renderer, info.platform))
    end
  end
  return rec
end

function M.collect(sim, opts)
  opts = opts or {}
  local figs = {}
  local n = steps_every(sim, opts.every_ms or 100, "nms.render.collect")
  sim:on_step(function(s)
    if not opts.count or #figs < opts.count then figs[#figs + 1] = s:figure() end
  end, n)
  return figs
end

-- shell quoting for paths handed to ffmpeg (nms.plot.shq)
local q = require("nms.output.plot").shq

local ffmpeg_present, ffmpeg_warned
local function has_ffmpeg()
  if ffmpeg_present == nil then
    ffmpeg_present = os.execute("command -v ffmpeg >/dev/null 2>&1") == true
  end
  return ffmpeg_present
end

-- runs ffmpeg into "<out>.tmp" and renames it into place
local function ffmpeg(args, out, fmt)
  local tmp = out .. ".tmp"
  local cmd = ("ffmpeg -y -loglevel error %s -f %s %s 2>&1"):format(args, fmt, q(tmp))
  local p = io.popen(cmd)
  local msg = p:read("a")
  local ok = p:close()
  if not ok then
    os.remove(tmp)
    error(("render.video: ffmpeg failed for %s: %s"):format(out, msg), 3)
  end
  assert(os.rename(tmp, out))
  return out
end

function M.video(dir, opts)
  opts = opts or {}
  local fps = opts.fps or 30
  if not has_ffmpeg() then
    if not ffmpeg_warned then
      ffmpeg_warned = true
      print(("nms: ffmpeg not found; kept the PNG frames in %s"):format(dir))
    end
    return nil, "ffmpeg not found"
  end
  local input = ("-framerate %s -i %s"):format(fps, q(dir .. "/frame_%05d.png"))
  local base = opts.out or dir
  local made = {}
  if opts.mp4 ~= false then
    -- even sizes for yuv420p
    made.mp4 = ffmpeg(input .. " -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2'",
                      base .. ".mp4", "mp4")
  end
  if opts.gif then
    local gfps = opts.gif_fps or math.min(fps, 15)
    made.gif = ffmpeg(input .. (" -vf 'fps=%s,split[a][b];[a]palettegen[p];[b][p]paletteuse'"):format(gfps),
                      base .. ".gif", "gif")
  end
  return made
end

function M.filmstrip_from_samples(figs, path, opts)
  opts = opts or {}
  if type(figs) ~= "table" or #figs == 0 then
    error("render.filmstrip_from_samples: expected a non-empty list of figures", 2)
  end
  local pick = figs
  if opts.count and opts.count < #figs then
    -- evenly spaced, first and last included
    pick = {}
    for i = 0, opts.count - 1 do
      local k = opts.count > 1 and math.floor(1 + i * (#figs - 1) / (opts.count - 1) + 0.5) or 1
      pick[#pick + 1] = figs[k]
    end
  end
  local copy = {}
  for k, v in pairs(opts) do if k ~= "count" then copy[k] = v end end
  return C().filmstrip(pick, path, copy)
end

-- M.stride_clock(fig, stride) -> "40 % stride": where a figure's time falls
-- in a stride {t_start_s, t_end_s} (0 % its heel strike, 100 % the next)
function M.stride_clock(fig, stride)
  local t0, t1 = stride.t_start_s or stride[1], stride.t_end_s or stride[2]
  if type(t0) ~= "number" or type(t1) ~= "number" or not (t1 > t0) then
    error("render.stride_clock: stride must be {t_start_s, t_end_s} with t_end_s > t_start_s", 2)
  end
  return ("%.0f %% stride"):format(100 * ((fig.time or 0) - t0) / (t1 - t0))
end

-- M.filmstrip_rows(rows, path, opts) -> path, hash: one row per
-- configuration, each labelled, all at one scale, one key at the bottom.
--   rows = {{label = "NMS-ref", figs = {fig, ...}, stride = {t_start_s =, t_end_s =}}, ...}
--   opts: the filmstrip's (mode, width, height, muscles, grf, legend, ...)
--         and time = "s" (the default: "t = 1.250 s") or "stride" (each
--         panel's clock in % of its row's stride, which each row must give);
--         count = n: n figures of each row, evenly spaced (first and last kept)
-- Every row must hold the same number of figures (after count).
function M.filmstrip_rows(rows, path, opts)
  opts = opts or {}
  if type(rows) ~= "table" or #rows == 0 then error("render.filmstrip_rows: rows must be a non-empty list", 2) end
  local time = O.choice("nms.render.filmstrip_rows", opts, "time", { "s", "stride" }) or "s"
  local all, labels, per = {}, {}, nil
  for r, row in ipairs(rows) do
    if type(row) ~= "table" or type(row.figs) ~= "table" or #row.figs == 0 then
      error(("render.filmstrip_rows: rows[%d].figs must be a non-empty list of figures"):format(r), 2)
    end
    local pick = row.figs
    if opts.count and opts.count < #pick then
      local n, sel = opts.count, {}
      for i = 0, n - 1 do sel[#sel + 1] = pick[n > 1 and math.floor(1 + i * (#pick - 1) / (n - 1) + 0.5) or 1] end
      pick = sel
    end
    if per and #pick ~= per then
      error(("render.filmstrip_rows: rows[%d] has %d figures, rows[1] %d: every row needs as many"):format(r, #pick, per), 2)
    end
    per = #pick
    if time == "stride" and type(row.stride) ~= "table" then
      error(("nms.render.filmstrip_rows: rows[%d].stride is needed for option time = \"stride\""):format(r), 2)
    end
    for _, f in ipairs(pick) do
      local c = {}
      for k, v in pairs(f) do c[k] = v end
      if time == "stride" then c.clock = M.stride_clock(f, row.stride) end
      -- the rows carry the labels: a title band only for opts.title
      c.title = opts.title or ""
      all[#all + 1] = c
    end
    labels[r] = tostring(row.label or "")
  end
  local copy = { rows = labels }
  for k, v in pairs(opts) do if k ~= "count" and k ~= "time" then copy[k] = v end end
  return C().filmstrip(all, path, copy)
end

return M
