-- make bench: speed and memory figures as "name: value" lines. CPU time of
-- this process (one core), so other load on the machine matters less.
-- -D what=passive|nms_ref|render (one figure per process, for a clean RSS)
local what = nms.param("what", "passive")
local core = nms.core

local function rtf(sim, seconds)
  local c0 = core.cpu_time()
  sim:run(seconds)
  local c = core.cpu_time() - c0
  return sim:time() / c, c
end

if what == "passive" then
  local sim = nms.load("drop")
  local r, c = rtf(sim, 10)
  print(("passive_rtf: %.1f"):format(r))
  print(("passive_cpu_s_per_10s: %.3f"):format(c))
elseif what == "nms_ref" then
  local W = nms.walker_lua
  local sim = W.build({ dt = nms.params.dt })
  local r, c = rtf(sim, 10)
  local st = sim:status()
  print(("nms_ref_rtf: %.1f"):format(r))
  print(("nms_ref_us_per_step: %.2f"):format(1e6 * c / sim:steps()))
  print(("nms_ref_dt_s: %g"):format(sim:dt()))
  print(("nms_ref_walked: %s"):format(st == "running" and "true" or "false"))
  print(("nms_ref_rss_mb: %.1f"):format(core.maxrss_mb()))
elseif what == "nms_ref_coarse" then
  -- the same run at coarser steps (not converged: README "Step size")
  for _, dt in ipairs({ 0.00025, 0.0005, 0.001 }) do
    local sim = nms.walker_lua.build({ dt = dt })
    local r = rtf(sim, 10)
    print(("nms_ref_rtf_%gms: %.1f"):format(dt * 1e3, r))
  end
elseif what == "render" then
  if nms.render and nms.render.bench_fps then
    print(("render_fps: %.1f"):format(nms.render.bench_fps(640, 480, 300)))
  else
    print("render_fps: unavailable")
  end
end
