-- Study "paper figures": the pictures of docs/img/ a paper can use, from two
-- configurations run here (NMS-ref and NMS-3, the seed's gains, 8 s):
--   cycles.png        both analysed strides against the human band (nms.plot.cycles)
--   grid.png          a gain grid's speed with markers (a fallen cell is a gap
--                     between two points, not a line drawn through it) and a
--                     shaded band (nms.plot.lines{points, bands})
--   filmstrip.png     one labelled row per configuration, the clock in % of
--                     each row's analysed stride, one key (render.filmstrip_rows)
--   nms run scripts/examples/paper_figures.lua [-D duration=8] [-D frames=8]
--   (-D docs=1 copies the three PNGs to docs/img/)
local E = require("nms.paper.run_config")
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local duration, count = nms.param("duration", 8), nms.param("frames", 8)
local springs = SF.springs({})
local runs, rows = {}, {}
for _, key in ipairs({ "ref", "nms3" }) do
  local cfg = P.config(key)
  local dir = nms.out_dir .. "/" .. key
  local r = E.run(key, { out = dir, duration = duration, springs_table = springs, report = false })
  assert(r.walked and r.analysed_stride, cfg.name .. ": " .. E.status(r))
  local st = r.analysed_stride
  runs[#runs + 1] = { csv = dir .. "/cycle.csv", side = st.side, label = cfg.name .. " (" .. E.status(r) .. ")",
    colour = require("nms.paper.figures").COLOURS[key], toe_off_pct = r.metrics.toe_off_pct }
  -- the stride's figures: count evenly spaced from its heel strike to the next
  local sim = nms.walker.build({ muscles = SF.muscles(cfg, springs, {}) })
  local figs = {}
  sim:run(st.t_start_s)
  figs[1] = sim:figure()
  for k = 1, count - 1 do
    sim:run(st.t_start_s + k * (st.t_end_s - st.t_start_s) / (count - 1) - sim:time())
    figs[#figs + 1] = sim:figure()
  end
  rows[#rows + 1] = { label = cfg.name, figs = figs, stride = st }
end
local out = {}
out.cycles = nms.plot.cycles({ out = nms.out_dir .. "/cycles.png", runs = runs, mass = 80,
  title = "NMS-ref and NMS-3, the analysed stride (step 6) against the human band" })
-- a gain grid of 7 cells, the 5th fell: NaN is a gap between the points
local g = { scale = {}, v = {}, lo = {}, hi = {} }
for i, sc in ipairs({ 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3 }) do
  g.scale[i], g.v[i] = sc, i == 5 and 0 / 0 or 1.25 - 0.3 * (sc - 1) ^ 2
  g.lo[i], g.hi[i] = 1.1, 1.4
end
out.grid = nms.plot.lines({ csv = g, out = nms.out_dir .. "/grid.png", x = "scale", y = { "v" }, labels = { "NMS-ref, v_HAT (the 1.1 cell fell)" },
  points = true, bands = { { lo = "lo", hi = "hi", label = "human walking speed 1.1-1.4 m/s" } }, key = "bottom center",
  xlabel = "G_SOL scale", ylabel = "v_HAT (m/s)", title = "a gain grid: one point a cell" })
out.filmstrip = nms.render.filmstrip_rows(rows, nms.out_dir .. "/filmstrip.png", { mode = "side", time = "stride",
  legend = true, muscles = true, grf = true, title = "the analysed stride (step 6), the seed's gains" })
for _, k in ipairs({ "cycles", "grid", "filmstrip" }) do print(k .. ": " .. tostring(out[k])) end
if nms.param("docs", false) then
  for _, k in ipairs({ "cycles", "grid", "filmstrip" }) do
    local f = assert(io.open(out[k], "rb"))
    nms.write_file(nms.home .. "/docs/img/" .. k .. ".png", f:read("a"))
    f:close()
  end
end
