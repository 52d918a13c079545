-- The walking scenario shared by nms_ref.lua, nms1/2/3.lua, paper.lua and
-- the optimiser: build the human, attach muscles and reflexes, run, measure
-- one stride as the seed paper does, and write the outputs.
local W = {}

-- W.build{gains =, muscles =, dt =, scene_overrides =} -> sim
function W.build(opts)
  opts = opts or {}
  local over = opts.scene_overrides or {}
  if opts.dt then over.dt = opts.dt end
  local sim = nms.load(opts.scene or "human", over)
  nms.muscles_lua.attach(sim, { gains = opts.gains or "seed_ref", muscles = opts.muscles })
  return sim
end

-- record every ~1 ms of simulated time (every step at dt >= 1 ms)
function W.record(sim)
  sim:record({ every = math.max(1, math.floor(0.001 / sim:dt() + 0.5)) })
end

-- Metrics of the analysed stride (default: the paper's sixth step).
function W.measure(sim, opts)
  opts = opts or {}
  local gait = nms.gait_lua
  local s = sim:series()
  local ok, stride = pcall(gait.stride, s, { step = opts.step or 6, side = opts.side })
  if not ok or not stride then return nil, nil, s, tostring(stride) end
  local m = gait.metrics(s, stride, { mass = sim:model().mass })
  return m, stride, s
end

-- W.run{name =, gains =, muscles =, duration = 10, dt =, frames = bool,
--       step = 6, out = dir, quiet = bool} -> summary table
function W.run(opts)
  local dir = opts.out or nms.out_dir
  local sim = W.build(opts)
  W.record(sim)
  nms.mkdir(dir)
  if opts.frames and nms.render_lua then
    nms.render_lua.record(sim, { dir = dir .. "/frames", every_ms = 1000 / 30, follow = true })
  end
  sim:run(opts.duration or 10)
  local metrics, stride, series, why = W.measure(sim, opts)
  local extra = { metrics = metrics or {}, gains = nms.actuation.describe(sim:actuation()).gains }
  if stride then
    extra.analysed_stride = { t_start_s = stride.t_start_s, t_end_s = stride.t_end_s, side = stride.side }
    local cyc = nms.gait_lua.cycle(series, stride)
    nms.gait_lua.write_cycle_csv(dir .. "/cycle.csv", cyc)
  else
    extra.analysed_stride = nms.json.null
    extra.metrics_error = why
  end
  local summary = nms.write_outputs(sim, extra, dir)
  if opts.frames and nms.render_lua and nms.render_lua.video then
    nms.render_lua.video(dir .. "/frames", { mp4 = true, fps = 30 })
  end
  return summary, sim, series, stride
end

-- The metrics table beside the paper's column `col` ("ref", "nms1", ...).
function W.report(summary, col)
  local gait = nms.gait_lua
  local rows = gait.compare(summary.metrics, gait.paper[col or "ref"])
  return gait.markdown_table(rows)
end

return W
