-- What moves the paper's Table: the four configurations (NMS-ref, NMS-1/2/3,
-- the seed's gains, the paper's springs) under each candidate model change,
-- one at a time against the default (Geyer's Simulink model), measured on
-- the paper's sixth step and on the steady gait (mean of -D average=6
-- strides from -D steady=14). Every number is a measurement; none is tuned.
--   build/nms run scripts/model_gap.lua [-D duration=30] [-D gains=seed_ref]
--     [-D only=default,latch,...] [-D workers=2] [-D integration=implicit|explicit] [-D dt=S]
-- (-D integration=explicit -D dt=0.0000078125: the converged step; a variant
-- that sets its own ground integration keeps it)
-- Writes gap.json and gap.md to the output folder.
local W = nms.walker
local gait = nms.gait
local duration = nms.param("duration", 30)
local gains = nms.param("gains", W.DEFAULT_GAINS)
local steady, navg = nms.param("steady", 14), nms.param("average", 6)

-- each variant: a name, what it changes, and how (scene overrides / options)
local VARIANTS = {
  { name = "default", text = "Geyer's Simulink model (scenes/human.lua): Geyer's friction with located switches" },
  { name = "dragged", text = "the dragged-anchor friction (a stick spring bounded by 0.8 F_n) instead of Geyer's law",
    over = { ground = { friction = "dragged" } } },
  { name = "latch", text = "the per-step latch (switches at step ends, an implicit Coulomb slide) instead of Geyer's law",
    over = { ground = { friction = "latch" } } },
  { name = "table_I", text = "the reflex constants the seed does not list from Table I (gains seed_ref_table1)",
    gains = "seed_ref_table1" },
  { name = "stops_law", text = "soft stops: Geyer's law as explicit torques (no implicit motor row)",
    over = { limits = { damping = "law" } } },
  { name = "grf_load", text = "leg load from the vertical ground force (/ m_HAT g) instead of the sheet",
    actuation = { load_sensor = "grf" } },
  { name = "pe_subtracted", text = "Hill MTU: PE force not scaled by f_v (the form the appendix may print)",
    all_muscles = { pe_mode = "subtracted" } },
  { name = "fv_song", text = "Hill MTU: Song's eccentric f_v inverse instead of Geyer's (N - 1) form",
    all_muscles = { fv_inverse = "song" } },
  { name = "appendix", text = "the paper appendix's model (scenes/human_appendix.lua)", scene = "human_appendix" },
}
local only = nms.params.only
if only then
  local keep = {}
  for n in tostring(only):gmatch("[^,]+") do keep[n] = true end
  local v2 = {}
  for _, v in ipairs(VARIANTS) do if keep[v.name] then v2[#v2 + 1] = v end end
  VARIANTS = v2
end

local KEYS = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_stance_J",
  "ankle_e_neg_stance_J", "ankle_p_max_stance_W", "ankle_p_min_stance_W", "ankle_ppa_stance" }
local SHORT = { "v", "t_s", "DF", "E_met", "dE+", "dE-", "Pmax", "Pmin", "PPA" }
local PAPER = { "v_hat_mps", "stride_time_s", "duty_factor", "metabolic_w_per_kg", "ankle_e_pos_J",
  "ankle_e_neg_J", "ankle_p_max_W", "ankle_p_min_W", "ankle_ppa" }

local jobs = {}
for _, v in ipairs(VARIANTS) do
  for _, c in ipairs(W.configs()) do jobs[#jobs + 1] = { variant = v, config = c.name } end
end

local function one(job)
  local v = job.variant
  local over = {}
  for k, x in pairs(v.over or {}) do over[k] = x end
  local sim = nms.load(v.scene or W.scene(), W.overrides({ scene_overrides = over, dt = nms.params.dt }))
  local cfg = { gains = v.gains or gains, muscles = W.config_muscles(job.config) }
  if v.all_muscles then
    -- the variant's Hill options on every muscle the configuration keeps
    local m = {}
    for k, x in pairs(cfg.muscles or {}) do m[k] = x end
    for _, name in ipairs(gait.MUSCLES) do
      if m[name] == nil then m[name] = v.all_muscles end
    end
    cfg.muscles = m
  end
  for k, x in pairs(v.actuation or {}) do cfg[k] = x end
  nms.muscles.attach(sim, cfg)
  W.record(sim)
  sim:run(duration)
  local st, why, tf = sim:status()
  local m6 = W.measure(sim, { step = 6 })
  local ms, n = W.measure_steady(sim, { from = steady, average = navg })
  local function pick(m)
    if not m then return nil end
    local r = {}
    for _, k in ipairs(KEYS) do r[k] = m[k] end
    return r
  end
  return { variant = v.name, config = job.config, status = st, fall_time_s = tf, fall_reason = why,
    step6 = pick(m6), steady = n == navg and pick(ms) or nil }
end

local res, errs = nms.parallel.map(one, jobs, { workers = nms.params.workers, timeout_s = 60 + 20 * duration })

local lines = { ("# Model changes and the paper's Table (gains %s, %g s runs; ankle values over the stance)"):format(gains, duration), "" }
for _, v in ipairs(VARIANTS) do lines[#lines + 1] = ("* **%s**: %s"):format(v.name, v.text) end
lines[#lines + 1] = ""
for _, which in ipairs({ "step6", "steady" }) do
  lines[#lines + 1] = ("## %s"):format(which == "step6" and "the sixth step" or ("steady: mean of %d strides from step %d"):format(navg, steady))
  lines[#lines + 1] = ""
  local head = "| variant | config | status |"
  local sep = "|---|---|---|"
  for _, s in ipairs(SHORT) do head = head .. " " .. s .. " |"; sep = sep .. "---:|" end
  lines[#lines + 1] = head
  lines[#lines + 1] = sep
  for c = 1, 4 do
    local name = W.configs()[c].name
    local p = gait.paper[name]
    local row = ("| paper | %s | walked |"):format(name)
    for _, k in ipairs(PAPER) do row = row .. (" %.2f |"):format(p[k]) end
    lines[#lines + 1] = row
  end
  for i, r in ipairs(res) do
    if type(r) ~= "table" then
      lines[#lines + 1] = ("| %s | %s | error: %s |"):format(jobs[i].variant.name, jobs[i].config, tostring(errs[i]))
    else
      local st = r.status == "running" and "walked" or ("fell %.2f s"):format(r.fall_time_s or -1)
      local row = ("| %s | %s | %s |"):format(r.variant, r.config, st)
      local m = r[which]
      for _, k in ipairs(KEYS) do
        local x = m and m[k]
        row = row .. (type(x) == "number" and (" %.2f |"):format(x) or " - |")
      end
      lines[#lines + 1] = row
    end
  end
  lines[#lines + 1] = ""
end
local md = table.concat(lines, "\n") .. "\n"
print(md)
nms.mkdir(nms.out_dir)
nms.write_file(nms.out_dir .. "/gap.md", md)
nms.write_json(nms.out_dir .. "/gap.json", { gains = gains, duration_s = duration, results = res })
-- a run that could not be made is not a result: exit 1 naming it
local names = {}
for i, j in ipairs(jobs) do names[i] = j.variant.name .. "/" .. j.config end
nms.fail_parts("model_gap", errs, #jobs, names)
