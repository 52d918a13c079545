-- make bench: speed and memory figures as "name: value" lines. CPU time of
-- this process (one core), so other load on the machine matters less.
-- -D what=passive|nms_ref|cost|pair|nms_ref_coarse|conv|converged|robot|rss|lua_pd|render
-- (one figure per process, for a clean RSS)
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
  -- NMS-ref 10 s at the scene's step and numerics, outputs off; the plain
  -- numerics (MTU geometry at the start of the step, bracketing solver, no
  -- refinement, delays and contact timing by whole steps) alternately in the
  -- same process for the plain/default ratio; best of 3
  local W = nms.walker
  local old = { numerics = { muscle_lead = 0, muscle_solver = "bracket", refine = 1, delays = "step",
    contact_timing = "step" } }
  local old_default = nms.merge({}, old)
  old_default.dt = 0.000125 -- the plain numerics at 0.125 ms
  local best, walked, steps, dt, evals = {}, true, 0, 0, 0
  for _ = 1, 3 do
    for _, v in ipairs({ { "new", nil }, { "old", old }, { "old_default", old_default } }) do
      local sim = W.build({ dt = v[1] ~= "old_default" and nms.params.dt or nil,
        scene_overrides = v[2] and nms.merge({}, v[2]) or nil })
      local r, c = rtf(sim, 10)
      if c < (best[v[1]] or math.huge) then best[v[1]] = c end
      if v[1] == "new" then
        walked = walked and sim:status() == "running"
        steps, dt = sim:steps(), sim:dt()
        evals = sim:stats().law_evals / (14 * steps)
      end
    end
  end
  print(("nms_ref_rtf: %.1f"):format(10 / best.new))
  print(("nms_ref_us_per_step: %.2f"):format(1e6 * best.new / steps))
  print(("nms_ref_dt_s: %g"):format(dt))
  print(("nms_ref_walked: %s"):format(walked and "true" or "false"))
  print(("nms_ref_law_evals_per_muscle_step: %.2f"):format(evals))
  print(("nms_ref_us_per_step_before: %.2f     # same step, the plain numerics"):format(1e6 * best.old / steps))
  print(("nms_ref_speedup: %.2f     # numerics before / after at the same step"):format(best.old / best.new))
  print(("nms_ref_rtf_before: %.1f     # the plain numerics at 0.125 ms"):format(
    10 / best.old_default))
elseif what == "cost" or what == "pair" then
  -- the cost of a step at the scene's step, best of 3 alternating runs of
  -- 10 s (CPU time): stepping only (no recording); as nms_ref.lua runs it
  -- (nms.walker.run: recording every ~1 ms streamed as CSV, metrics, cycle
  -- and summary files); the same with -D timeseries=npy; and (what=cost) the
  -- share of dWorldStep, timed around each call in a run of its own
  -- (sim:stats{time_ode}: wall time inside ODE over wall time of sim:run).
  -- what=pair prints the first two only, for tools/bench.sh REF=... (a build
  -- without sim:stats{time_ode})
  local W = nms.walker
  local secs = nms.param("seconds", 10)
  local dir = nms.out_dir .. "/cost"
  local best, steps = {}, 0
  local function keep(k, c) if c < (best[k] or math.huge) then best[k] = c end end
  local variants = { "step", "csv" }
  if what == "cost" then variants[#variants + 1] = "npy" end
  for _ = 1, 3 do
    for _, v in ipairs(variants) do
      if v == "step" then
        local sim = W.build({ dt = nms.params.dt })
        local _, c = rtf(sim, secs)
        steps = sim:steps()
        keep(v, c)
      else
        local c0 = core.cpu_time()
        W.run({ dt = nms.params.dt, duration = secs, out = dir .. "/" .. v, report = false, timeseries = v })
        keep(v, core.cpu_time() - c0)
      end
    end
  end
  local us = function(c) return 1e6 * c / steps end
  print(("step_us: %.2f     # stepping only, dt %g s, %d steps, best of 3 (CPU)"):format(us(best.step),
    nms.params.dt or 0.000125, steps))
  print(("nms_ref_csv_us_per_step: %.2f     # as nms_ref.lua runs it: timeseries.csv streamed, outputs"):format(
    us(best.csv)))
  print(("nms_ref_csv_rtf: %.1f"):format(secs / best.csv))
  if what == "cost" then
    print(("nms_ref_npy_us_per_step: %.2f     # the same with -D timeseries=npy"):format(us(best.npy)))
    local share, ode = math.huge, 0
    for _ = 1, 3 do
      local sim = W.build({ dt = nms.params.dt })
      sim:stats({ time_ode = true })
      local t0 = core.wall_time()
      sim:run(secs)
      local wall = core.wall_time() - t0
      local st = sim:stats()
      -- the lowest share: the run least disturbed by the machine's other load
      if st.ode_step_s / wall < share then share, ode = st.ode_step_s / wall, st.ode_step_s / st.ode_steps end
    end
    print(("dworldstep_us: %.2f     # ODE's dWorldStep alone, %.1f %% of stepping (timed around each call, wall)"):format(
      share * us(best.step), 100 * share))
    print(("dworldstep_wall_us_per_call: %.2f"):format(1e6 * ode))
    print(("step_over_dworldstep: %.2f     # stepping / dWorldStep (the aim: <= 1.5)"):format(1 / share))
  end
elseif what == "conv" then
  -- the largest relative error over the metrics of the sixth step and the
  -- steady gait (mean of 10 strides from step 14) of a 40 s NMS-ref walk at
  -- the scene's step, against the same engine at 15.6 us (scripts/nms/run/convergence.lua)
  local C = require("nms.run.convergence")
  local ref = C.run({ dt = C.REF_DT })
  local r = C.run({ dt = nms.params.dt })
  local e = C.compare(ref, r, "NMS-ref")
  print(("nms_ref_conv_err_pct: %.2f     # worst: %s"):format(100 * e.max, e.worst))
  print(("nms_ref_conv_err_step6_pct: %.2f"):format(100 * e.step))
  print(("nms_ref_conv_err_steady_pct: %.2f"):format(100 * e.steady))
elseif what == "rss" then
  -- peak resident memory of a 60 s NMS-ref walk with recording on (W.record:
  -- every ~1 ms), as nms_ref.lua runs it
  local W = nms.walker
  local sim = W.build({ dt = nms.params.dt })
  W.record(sim)
  local c0 = core.cpu_time()
  sim:run(60)
  local c = core.cpu_time() - c0
  print(("nms_ref_rss_mb: %.1f     # 60 s walk, recording on"):format(core.maxrss_mb()))
  print(("nms_ref_recording_us_per_step: %.2f     # the 60 s walk with recording, per step"):format(1e6 * c / sim:steps()))
elseif what == "nms_ref_coarse" then
  -- the same run at other steps (docs/NUMERICS.md "Step size" says which converge)
  for _, dt in ipairs({ 0.000125, 0.00025, 0.0005, 0.001 }) do
    local sim = nms.walker.build({ dt = dt })
    local r = rtf(sim, 10)
    print(("nms_ref_rtf_%gms: %.1f"):format(dt * 1e3, r))
  end
elseif what == "lua_pd" then
  -- the standing scene (scripts/stand.lua) under a PD controller written in
  -- Lua: 6 joint reads, 2 segment reads, 6 set_torque per step. Its cost per
  -- step = CPU time with the controller - without (a constant torque set once),
  -- the best of 3 alternating runs of each; the table-building accessors
  -- (sim:joint, sim:segment) for comparison
  local dur = nms.param("seconds", 4)
  local tdeg = { ankle = 85, knee = 178, hip = 180 }
  local function stand()
    local jd = {}
    for _, sd in ipairs({ "l", "r" }) do for j, v in pairs(tdeg) do jd[j .. "_" .. sd] = v end end
    return nms.load("human", { initial = { root = "foot_l", point = "ball", pos = { 0, 0 }, angle_deg = 0,
      vx = 0, vy = 0, joints_deg = jd } })
  end
  local kp, kd, kda = 3000, 40, 300
  local function fast(sim)
    local ids, tg, dm, sh = {}, {}, {}, {}
    for _, sd in ipairs({ "l", "r" }) do
      for _, j in ipairs({ "ankle", "knee", "hip" }) do
        local i = #ids + 1
        ids[i], tg[i] = sim:joint_id(j .. "_" .. sd), math.rad(tdeg[j])
        dm[i], sh[i] = j == "ankle" and kda or kd, j == "ankle" and sim:segment_id("shank_" .. sd) or false
      end
    end
    -- the methods as locals: no method lookup per call (README "A first script",
    -- docs/USAGE.md "The Lua API")
    local joint_state, segment_state, set_torque = sim.joint_state, sim.segment_state, sim.set_torque
    sim:on_step(function(s)
      for i = 1, 6 do
        local a, r = joint_state(s, ids[i])
        if sh[i] then local _; _, _, _, _, _, r = segment_state(s, sh[i]) end
        set_torque(s, ids[i], kp * (tg[i] - a) - dm[i] * r)
      end
    end, 1)
  end
  local function tables(sim)
    local names, tg, dm, sh = {}, {}, {}, {}
    for _, sd in ipairs({ "l", "r" }) do
      for _, j in ipairs({ "ankle", "knee", "hip" }) do
        local n = j .. "_" .. sd
        names[#names + 1], tg[n] = n, math.rad(tdeg[j])
        dm[n], sh[n] = j == "ankle" and kda or kd, j == "ankle" and ("shank_" .. sd) or nil
      end
    end
    sim:on_step(function(s)
      for _, n in ipairs(names) do
        local j = s:joint(n)
        local r = sh[n] and s:segment(sh[n]).omega or j.rate
        s:set_torque(n, kp * (tg[n] - j.angle) - dm[n] * r)
      end
    end, 1)
  end
  local best, steps, hash = {}, nil, {}
  for _ = 1, 3 do
    for _, v in ipairs({ { "fast", fast }, { "tables", tables } }) do
      for times = 1, 2 do
        local sim = stand()
        for _ = 1, times do v[2](sim) end
        local c0 = core.cpu_time()
        sim:run(dur)
        local c = core.cpu_time() - c0
        steps = sim:steps()
        local key = v[1] .. times
        if c < (best[key] or math.huge) then best[key] = c end
        hash[key] = sim:hash()
      end
    end
  end
  assert(hash.fast1 == hash.fast2 and hash.fast1 == hash.tables1 and hash.tables1 == hash.tables2,
    "bench lua_pd: the controllers must give the same run")
  local fast_us = 1e6 * (best.fast2 - best.fast1) / steps
  print(("lua_pd_us_per_step: %.2f"):format(fast_us))
  print(("lua_pd_tables_us_per_step: %.2f"):format(1e6 * (best.tables2 - best.tables1) / steps))
  print(("stand_physics_us_per_step: %.2f"):format(1e6 * best.fast1 / steps - fast_us))
elseif what == "converged" then
  -- NMS-ref at the converged step (make paper's: the explicit integration
  -- of the ground law at 7.8 us, docs/NUMERICS.md "Step size"), 2 s, best of
  -- 3: what a run whose numbers are the law's costs
  local W = nms.walker
  local best, steps = math.huge, 0
  for _ = 1, 3 do
    local sim = W.build({ dt = 0.0000078125, scene_overrides = { ground = { integration = "explicit" } } })
    local _, c = rtf(sim, 2)
    if c < best then best, steps = c, sim:steps() end
  end
  print(("converged_rtf: %.2f     # NMS-ref at make paper's step (explicit, 7.8 us)"):format(2 / best))
  print(("converged_us_per_step: %.2f"):format(1e6 * best / steps))
elseif what == "robot" then
  -- the robot scene at its own (converged) step, 5 s after the start, best of
  -- 3: what scripts/robot.lua and its regression scene cost
  local R = require("nms.model.biped_robot")
  local best, steps, dt = math.huge, 0, 0
  for _ = 1, 3 do
    local scene = nms.scene("robot")
    local sim = nms.load(scene)
    nms.muscles.attach(sim, { muscles = false }) -- the CPG and servos, no muscles
    R.speed_match(sim, { t_on = 5, bias_deg = 0 })
    R.start_hold(sim, scene.robot.start_hold)
    local _, c = rtf(sim, 5)
    if c < best then best, steps, dt = c, sim:steps(), sim:dt() end
  end
  print(("robot_rtf: %.2f     # the robot scene at its step (%g us)"):format(5 / best, dt * 1e6))
  print(("robot_us_per_step: %.2f"):format(1e6 * best / steps))
elseif what == "render" then
  if nms.render and nms.render.bench_fps then
    print(("render_fps: %.1f"):format(nms.render.bench_fps(640, 480, 300)))
  else
    print("render_fps: unavailable")
  end
end
