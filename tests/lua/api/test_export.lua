-- OpenSim export (scripts/nms/output/export.lua) for gait10dof18musc. The files are
-- read by a reader written here from OpenSim's documentation of its formats,
-- not by nms.export.read: a Storage file (.sto/.mot) is a header of lines
-- ending with the line "endheader" (the first line may be the file's name;
-- "key=value" lines carry version, nRows, nColumns, inDegrees; other lines
-- are free text), then one line of tab-separated column labels, the first
-- "time", then nRows lines of nColumns numbers; a model (.osim) and an
-- ExternalLoads file are XML under <OpenSimDocument Version="40000">. The
-- .osim is checked element by element for what OpenSim 4 needs to build a
-- model: every body's mass, mass_center and a physical inertia; every joint's
-- parent and child frames, each a PhysicalOffsetFrame whose socket_parent is
-- /ground or an existing body; a tree (each body the child of one joint);
-- unique coordinates with a range holding the default; a CustomJoint's six
-- TransformAxis; contact geometry on existing frames.
local T = require("nms.test")
local X = nms.export

-- ---------------------------------------------------------------- readers
local function read_storage(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("a")
  f:close()
  local lines = {}
  for l in (text:gsub("\r\n", "\n") .. (text:sub(-1) == "\n" and "" or "\n")):gmatch("([^\n]*)\n") do lines[#lines + 1] = l end
  local t = { meta = {}, free = {}, labels = {}, rows = {} }
  local i = 1
  while lines[i] and lines[i] ~= "endheader" do
    local k, v = lines[i]:match("^([%w_]+)=(.*)$")
    if k then t.meta[k] = v elseif i == 1 then t.name = lines[i] else t.free[#t.free + 1] = lines[i] end
    i = i + 1
  end
  if not lines[i] then return nil, "no endheader" end
  i = i + 1
  for w in (lines[i] .. "\t"):gmatch("([^\t]*)\t") do t.labels[#t.labels + 1] = w end
  for k = i + 1, #lines do
    if lines[k] ~= "" then
      local row = {}
      for w in lines[k]:gmatch("[^\t ]+") do
        -- OpenSim's number parser (SimTK): decimal numbers, NaN, Inf, -Inf
        local v = w == "NaN" and 0 / 0 or (w == "Inf" and math.huge or (w == "-Inf" and -math.huge or tonumber(w)))
        if v == nil then return nil, ("line %d: '%s' is not a number"):format(k, w) end
        row[#row + 1] = v
      end
      if #row ~= #t.labels then return nil, ("line %d: %d numbers, %d labels"):format(k, #row, #t.labels) end
      t.rows[#t.rows + 1] = row
    end
  end
  if tonumber(t.meta.nRows) ~= #t.rows then return nil, ("nRows=%s, %d rows"):format(tostring(t.meta.nRows), #t.rows) end
  if tonumber(t.meta.nColumns) ~= #t.labels then return nil, "nColumns does not match the labels" end
  if t.labels[1] ~= "time" then return nil, "the first label is not time" end
  function t.col(name)
    for c, l in ipairs(t.labels) do
      if l == name then
        local v = {}
        for r, row in ipairs(t.rows) do v[r] = row[c] end
        return v
      end
    end
  end
  return t, text
end

-- a small XML reader: elements {tag, attr = {}, kids = {}, text}; comments,
-- the declaration and self-closing tags; the five predefined entities
local function xml_unescape(s)
  return (s:gsub("&(%a+);", { lt = "<", gt = ">", amp = "&", quot = '"', apos = "'" }))
end
local function parse_xml(text)
  text = text:gsub("<%?.-%?>", ""):gsub("<!%-%-.-%-%->", "")
  local root = { tag = "#root", kids = {}, attr = {} }
  local stack, pos = { root }, 1
  while true do
    local a, b, close, tag, attrs, selfc = text:find("<(/?)([%w_:%.%-]+)(.-)(/?)>", pos)
    if not a then break end
    local between = text:sub(pos, a - 1)
    local top = stack[#stack]
    if between:find("%S") then top.text = (top.text or "") .. xml_unescape(between) end
    if close == "/" then
      if top.tag ~= tag then error(("XML: </%s> closes <%s>"):format(tag, top.tag)) end
      stack[#stack] = nil
    else
      local el = { tag = tag, attr = {}, kids = {} }
      for k, v in attrs:gmatch('([%w_:]+)%s*=%s*"([^"]*)"') do el.attr[k] = xml_unescape(v) end
      top.kids[#top.kids + 1] = el
      if selfc ~= "/" then stack[#stack + 1] = el end
    end
    pos = b + 1
  end
  if #stack ~= 1 then error("XML: unclosed <" .. stack[#stack].tag .. ">") end
  return root
end
local function kid(el, tag)
  for _, k in ipairs(el and el.kids or {}) do if k.tag == tag then return k end end
end
local function kids(el, tag)
  local out = {}
  for _, k in ipairs(el and el.kids or {}) do if tag == nil or k.tag == tag then out[#out + 1] = k end end
  return out
end
local function nums(el)
  local v = {}
  for w in ((el and el.text) or ""):gmatch("%S+") do v[#v + 1] = tonumber(w) end
  return v
end

-- ---------------------------------------------------------------- a walk
local sim = nms.walker.build({})
sim:record({ every = 8 })
sim:run(1.2)
local s = sim:series()
local files = X.opensim(s, nms.out_dir .. "/walk")
local mot, err = read_storage(files.mot)
T.check("coordinates .mot: a Storage file by the format's rules", mot ~= nil, err)
mot = mot or { meta = {}, labels = {}, rows = {}, free = {}, col = function() return {} end }
T.check(".mot: inDegrees=yes, one row per sample", mot.meta.inDegrees == "yes" and #mot.rows == #s.t_s)
T.check(".mot: gait10dof18musc's coordinate names", table.concat(mot.labels, " ") ==
  "time pelvis_tilt pelvis_tx pelvis_ty hip_flexion_r knee_angle_r ankle_angle_r hip_flexion_l knee_angle_l ankle_angle_l lumbar_extension")
T.check(".mot: the header names the target model and the units", mot.meta.nms_target_model == "gait10dof18musc"
  and table.concat(mot.free, "\n"):find("Angles are in degrees.", 1, true) ~= nil
  and table.concat(mot.free, "\n"):find("knee_angle negative in flexion", 1, true) ~= nil)
local i = 500
-- gait10dof18musc: knee_angle range -120..10 deg, flexion negative (Delp)
T.near(".mot: knee_angle = -(180 deg - Geyer's knee angle): flexion negative", mot.col("knee_angle_r")[i],
  -(180 - s.knee_angle_r_deg[i]), 1e-5)
T.check(".mot: the knee is flexed (negative) in swing, inside the model's -120..10 deg", (function()
  local lo, hi = math.huge, -math.huge
  for _, v in ipairs(mot.col("knee_angle_r")) do lo, hi = math.min(lo, v), math.max(hi, v) end
  return lo < -30 and lo > -120 and hi <= 10
end)())
T.near(".mot: ankle dorsiflexion = 90 deg - Geyer's ankle", mot.col("ankle_angle_l")[i], 90 - s.ankle_angle_l_deg[i], 1e-5)
T.near(".mot: hip flexion = 180 deg - Geyer's hip", mot.col("hip_flexion_l")[i], 180 - s.hip_angle_l_deg[i], 1e-5)
T.near(".mot: pelvis_tilt = HAT angle - 90 deg", mot.col("pelvis_tilt")[i], s.hat_angle_deg[i] - 90, 1e-5)
-- the pelvis origin: the sim's own hip point (not the recorded CoM) plus
-- gait10dof18musc's hip offset (0.0707, 0.0661) turned by the tilt
local n = #mot.rows
T.near("the last row is the sim's present time", mot.rows[n][1], sim:time(), 1e-9)
local hipx, hipy = sim:point("hat", "hip")
local tilt = math.rad(mot.col("pelvis_tilt")[n])
T.near("pelvis_tx = hip x + Rz(tilt) (0.0707, 0.0661)", mot.col("pelvis_tx")[n],
  hipx + 0.0707 * math.cos(tilt) - 0.0661 * math.sin(tilt), 1e-6)
T.near("pelvis_ty = hip y + Rz(tilt) (0.0707, 0.0661)", mot.col("pelvis_ty")[n],
  hipy + 0.0707 * math.sin(tilt) + 0.0661 * math.cos(tilt), 1e-6)
T.check("pelvis_ty is near the hip (1.0-1.15 m), not the HAT's centre of mass (1.3 m)",
  mot.col("pelvis_ty")[n] > 1.0 and mot.col("pelvis_ty")[n] < 1.15 and s.hat_y_m[n] > 1.25,
  ("%g vs CoM %g"):format(mot.col("pelvis_ty")[n], s.hat_y_m[n]))

local st = read_storage(files.states)
T.check("muscle states .sto reads", st ~= nil)
st = st or { labels = {}, meta = {}, free = {}, col = function() return {} end }
T.check(".sto: 14 muscles x (activation, fiber_length) + time, OpenSim 4 state names", #st.labels == 29
  and st.col("/forceset/soleus_r/activation") and st.col("/forceset/iliopsoas_l/fiber_length"), #st.labels)
T.near(".sto: soleus_r activation is SOL_r's", st.col("/forceset/soleus_r/activation")[700], s.act_SOL_r[700], 1e-7)
T.check(".sto: the header says how the names correspond and which do not",
  table.concat(st.free, " "):find("GAS gastroc", 1, true) and table.concat(st.free, " "):find("bifemsh and rect_fem", 1, true))
local ctl = read_storage(files.controls)
T.near("controls .sto: tib_ant_l excitation is TA_l's stimulation", ctl and ctl.col("tib_ant_l")[300], s.stim_TA_l[300], 1e-7)
local tf = read_storage(files.tendon_force)
T.near("tendon force .sto: vasti_r is VAS_r's force (N)", tf and tf.col("vasti_r")[300], s.F_VAS_r_N[300], 1e-3)

local grf = read_storage(files.grf)
T.check("GRF .mot reads", grf ~= nil)
if grf then
  T.check("GRF: the ExternalForce identifiers' columns", grf.col("ground_force_r_vy") and grf.col("ground_force_l_px")
    and grf.col("ground_torque_l_z"))
  -- mean vertical GRF over the run = body weight (within the CoM's vertical momentum change)
  local vr, vl, sum = grf.col("ground_force_r_vy"), grf.col("ground_force_l_vy"), 0
  for k = 1, #vr do sum = sum + vr[k] + vl[k] end
  T.rel("GRF: mean vertical force = body weight", sum / #vr, sim:model().mass * 9.81, 0.05)
end
local xml = parse_xml(assert(io.open(files.xml)):read("a"))
local el = kid(kid(xml, "OpenSimDocument"), "ExternalLoads")
T.check("ExternalLoads: Version 40000, the data file and both feet", kid(xml, "OpenSimDocument").attr.Version == "40000"
  and kid(el, "datafile").text == "walk_grf.mot" and #kids(kid(el, "objects"), "ExternalForce") == 2
  and kid(kids(kid(el, "objects"), "ExternalForce")[1], "applied_to_body").text == "calcn_r")
-- a data file name with XML's special characters is escaped (and reads back)
local ep = X.external_loads(nms.out_dir .. "/amp.xml", "a&b<c>'d\".mot")
local raw = assert(io.open(ep)):read("a")
T.check("ExternalLoads: '&' and '<' in the data file's name are escaped", raw:find("<datafile>a&amp;b&lt;c&gt;&apos;d&quot;.mot</datafile>",
  1, true) ~= nil)
T.check("... and an XML reader reads the name back", kid(kid(kid(parse_xml(raw), "OpenSimDocument"), "ExternalLoads"), "datafile").text
  == "a&b<c>'d\".mot")

-- ---------------------------------------------------------------- NaN
local nan_series = { t_s = { 0, 0.01, 0.02 }, hat_x_m = { 0, 0 / 0, 0.02 }, hat_y_m = { 1.3, 1.3, 1.3 },
  hat_angle_deg = { 90, 90, 90 } }
for _, sd in ipairs({ "l", "r" }) do
  nan_series["hip_angle_" .. sd .. "_deg"] = { 180, 180, 180 }
  nan_series["knee_angle_" .. sd .. "_deg"] = { 180, 1 / 0, 180 }
  nan_series["ankle_angle_" .. sd .. "_deg"] = { 90, 90, 90 }
end
local np = X.coordinates(nan_series, nms.out_dir .. "/nan.mot")
local ntext = assert(io.open(np)):read("a")
T.check("NaN is written 'NaN' (never '-nan' or 'nan')", ntext:find("\tNaN\t", 1, true) ~= nil
  and not ntext:find("nan", 1, true) and not ntext:find("-nan", 1, true))
T.check("an infinity is written 'Inf'", ntext:find("\tInf\t", 1, true) ~= nil and not ntext:find("inf", 1, true))
local nr = read_storage(np)
T.check("the independent reader reads it", nr ~= nil and nr.col("pelvis_tx")[2] ~= nr.col("pelvis_tx")[2])
local okr, rr = pcall(X.read, np)
T.check("nms.export.read reads what the writer writes (NaN, Inf)", okr and rr.rows[2][3] ~= rr.rows[2][3], tostring(rr))

-- ---------------------------------------------------------------- a spring
-- SOL replaced by the paper's spring from the start: no Hill state, so
-- excitation and activation 0 and fiber_length NaN while replaced, and the
-- header says so (it exported the reflex excitation, 0.58, beside activation 0)
local ssim = nms.walker.build({ muscles = { SOL = { mode = "spring", k = 200e3, l0 = 0.290, after_steps = 0 } } })
ssim:record({ every = 8 })
ssim:run(0.6)
local ss = ssim:series()
local sf = X.opensim(ss, nms.out_dir .. "/spring", { osim = false })
local sst, sctl = read_storage(sf.states), read_storage(sf.controls)
local k = #ss.t_s
T.check("spring run: SOL's recorded stimulation is the reflex's (> 0)", ss.stim_SOL_r[k] > 0 and ss.act_SOL_r[k] == 0,
  ss.stim_SOL_r[k])
T.check("spring run: soleus_r excitation exported 0", sctl and sctl.col("soleus_r")[k] == 0)
T.check("spring run: soleus_r activation 0 and fiber_length NaN", sst and sst.col("/forceset/soleus_r/activation")[k] == 0
  and sst.col("/forceset/soleus_r/fiber_length")[k] ~= sst.col("/forceset/soleus_r/fiber_length")[k])
T.check("spring run: the header names the replaced muscle", sst and table.concat(sst.free, " "):find("soleus_r (nms SOL_r) from t = 0.001 s",
  1, true) ~= nil, sst and table.concat(sst.free, " "))
T.near("spring run: gastroc_r (a Hill muscle) keeps its excitation", sctl and sctl.col("gastroc_r")[k], ss.stim_GAS_r[k], 1e-7)

-- ---------------------------------------------------------------- .osim
local doc = parse_xml(assert(io.open(files.osim)):read("a"))
local od = kid(doc, "OpenSimDocument")
local model = kid(od, "Model")
T.check(".osim: <OpenSimDocument Version=\"40000\"><Model name=...>", od and od.attr.Version == "40000" and model
  and model.attr.name == "nms_human")
T.check(".osim: Ground, gravity (0, -9.81, 0), length and force units", kid(model, "Ground") and nums(kid(model, "gravity"))[2] == -9.81
  and kid(model, "length_units").text == "meters" and kid(model, "force_units").text == "N")
local bodies = {}
local mass = 0
local phys = true
for _, b in ipairs(kids(kid(kid(model, "BodySet"), "objects"), "Body")) do
  local m, c, I = nums(kid(b, "mass"))[1], nums(kid(b, "mass_center")), nums(kid(b, "inertia"))
  bodies[b.attr.name] = { mass = m, com = c, I = I }
  mass = mass + (m or 0)
  phys = phys and m and m > 0 and #c == 3 and #I == 6 and I[1] > 0 and I[2] > 0 and I[3] > 0
    and I[1] + I[2] >= I[3] and I[2] + I[3] >= I[1] and I[1] + I[3] >= I[2]
end
local names = {}
for nm in pairs(bodies) do names[#names + 1] = nm end
table.sort(names)
T.check(".osim: 7 bodies (pelvis = HAT, femur, tibia, calcn per side)", table.concat(names, " ") ==
  "calcn_l calcn_r femur_l femur_r pelvis tibia_l tibia_r", table.concat(names, " "))
T.check(".osim: every body has mass > 0, a mass_center and a physical inertia (triangle inequality)", phys)
T.near(".osim: the masses sum to the scene's 80 kg", mass, 80, 1e-9)
T.near(".osim: the thigh (both halves) is 8.5 kg", bodies.femur_r and bodies.femur_r.mass, 8.5, 1e-12)
-- Geyer's split thigh: CoM 0.284 m above the knee, 0.144 kg m^2 (docs/RESULTS.md "Model variants"): 0.5 - 0.284 below the hip
T.near(".osim: the thigh's CoM 0.216 m below the hip", bodies.femur_r and bodies.femur_r.com[2], -(0.5 - 0.284), 1e-9)
T.near(".osim: the thigh's Izz about its CoM 0.144 kg m^2", bodies.femur_r and bodies.femur_r.I[3], 0.144, 5e-4)
T.near(".osim: the HAT's CoM 0.35 m above the hips", bodies.pelvis and bodies.pelvis.com[2], -0.0661 + 0.35, 1e-9)
-- joints: frames, sockets, a tree, coordinates
local joints = kids(kid(kid(model, "JointSet"), "objects"))
local child_of, coords, problems = {}, {}, {}
for _, j in ipairs(joints) do
  local fr = {}
  for _, f in ipairs(kids(kid(j, "frames"), "PhysicalOffsetFrame")) do
    local parent = kid(f, "socket_parent") and kid(f, "socket_parent").text
    local body = parent and parent:match("^/bodyset/(.+)$")
    if not (parent == "/ground" or (body and bodies[body])) then problems[#problems + 1] = j.attr.name .. ": frame " .. f.attr.name .. " on " .. tostring(parent) end
    if #nums(kid(f, "translation")) ~= 3 or #nums(kid(f, "orientation")) ~= 3 then problems[#problems + 1] = j.attr.name .. ": frame vectors" end
    fr[f.attr.name] = parent
  end
  local p, c = kid(j, "socket_parent_frame"), kid(j, "socket_child_frame")
  if not (p and c and fr[p.text] and fr[c.text]) then
    problems[#problems + 1] = j.attr.name .. ": parent/child frames not among its frames"
  else
    local cb = fr[c.text]:match("^/bodyset/(.+)$")
    if cb then
      if child_of[cb] then problems[#problems + 1] = cb .. " is the child of two joints" end
      child_of[cb] = j.attr.name
    else problems[#problems + 1] = j.attr.name .. ": the child is not a body" end
  end
  for _, co in ipairs(kids(kid(j, "coordinates"), "Coordinate")) do
    local r, d = nums(kid(co, "range")), nums(kid(co, "default_value"))[1]
    if coords[co.attr.name] then problems[#problems + 1] = "coordinate " .. co.attr.name .. " twice" end
    coords[co.attr.name] = true
    if #r ~= 2 or not (r[1] < r[2]) or not d or d < r[1] or d > r[2] then problems[#problems + 1] = co.attr.name .. ": range/default" end
  end
  if j.tag == "CustomJoint" then
    local axes = kids(kid(j, "SpatialTransform"), "TransformAxis")
    local want = { "rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3" }
    for q, a in ipairs(axes) do
      if a.attr.name ~= want[q] or #nums(kid(a, "axis")) ~= 3 or not (kid(a, "LinearFunction") or kid(a, "Constant")) then
        problems[#problems + 1] = j.attr.name .. ": TransformAxis " .. tostring(a.attr.name)
      end
    end
    if #axes ~= 6 then problems[#problems + 1] = j.attr.name .. ": " .. #axes .. " TransformAxis" end
  elseif j.tag ~= "PinJoint" then problems[#problems + 1] = "unexpected joint type " .. j.tag end
end
for nm in pairs(bodies) do if not child_of[nm] then problems[#problems + 1] = nm .. " is no joint's child" end end
for _, c in ipairs(kids(kid(kid(model, "ContactGeometrySet"), "objects"), "ContactSphere")) do
  local b = kid(c, "socket_frame") and kid(c, "socket_frame").text:match("^/bodyset/(.+)$")
  if not (b and bodies[b]) or not ((nums(kid(c, "radius"))[1] or 0) > 0) then problems[#problems + 1] = "contact " .. c.attr.name end
end
T.check(".osim: joints, frames, sockets, coordinates and contact geometry as OpenSim 4 needs them", #problems == 0,
  table.concat(problems, "; "))
-- the .mot's coordinates are the model's (the same file drives it), except
-- lumbar_extension (nms's HAT is one body)
local missing = {}
for c = 2, #mot.labels do if not coords[mot.labels[c]] and mot.labels[c] ~= "lumbar_extension" then missing[#missing + 1] = mot.labels[c] end end
T.check(".osim: 9 coordinates, each a column of the .mot", #missing == 0 and (function()
  local n9 = 0
  for _ in pairs(coords) do n9 = n9 + 1 end
  return n9 == 9
end)(), table.concat(missing, ", "))
T.check(".osim: heel and ball contact spheres on both feet", #kids(kid(kid(model, "ContactGeometrySet"), "objects"), "ContactSphere") == 4)

-- nms.export.read refuses what OpenSim refuses
nms.write_file(nms.out_dir .. "/bad.sto", "x\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\ta\n0\t1\n")
local okb, berr = pcall(X.read, nms.out_dir .. "/bad.sto")
T.check("reader: nRows that do not match is an error", not okb and tostring(berr):find("nRows=2 but 1 rows", 1, true), tostring(berr))
T.finish()
