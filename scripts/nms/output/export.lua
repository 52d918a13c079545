-- nms.export: a recorded run as OpenSim files, for a named public model.
--
-- The target: gait10dof18musc, the planar 10-DOF, 18-muscle gait model of
-- opensim-models (Models/Gait10dof18musc/gait10dof18musc.osim, OpenSim 4
-- file format, <OpenSimDocument Version="40000">; shipped with OpenSim 4.x
-- in Resources/Models/Gait10dof18musc; "a planar reduced gait model ... by
-- Ajay Seth", closely based on Delp et al. 1990 / gait2392; the file as last
-- changed in opensim-models commit 84b487c, 2023-12-01). Its coordinate
-- conventions, read from that file (x forward, y up, z to the subject's
-- right; every rotation about z, positive counter-clockwise seen from the
-- right):
--   pelvis_tilt     rotation of the pelvis about ground z (+ = the trunk
--                   leaning back; nms: HAT angle - 90 deg; the HAT is pelvis
--                   and torso in one, so lumbar_extension = 0)
--   pelvis_tx, ty   the pelvis frame's origin in ground (m); the model's hip
--                   joints sit at (-0.0707, -0.0661) in the pelvis frame, so
--                   the origin is nms's hip + Rz(pelvis_tilt) (0.0707, 0.0661)
--                   (X.PELVIS_HIP), not the HAT's centre of mass
--   hip_flexion_<s> + = flexion (range -120..120 deg)
--   knee_angle_<s>  - = flexion (range -120..10 deg: the Delp knee's sign,
--                   not Rajagopal's): -(180 - Geyer's knee angle)
--   ankle_angle_<s> + = dorsiflexion: 90 - Geyer's ankle angle
-- Muscles (X.MUSCLE_NAMES): SOL soleus, TA tib_ant, GAS gastroc, VAS vasti,
-- HAM hamstrings, GLU glut_max, HFL iliopsoas (<name>_r, <name>_l); the
-- model's bifemsh and rect_fem have no nms counterpart (X.UNMATCHED).
--
-- Files (X.opensim(series, prefix, opts)):
--   X.mot           coordinates in degrees (inDegrees=yes), gait10dof18musc's
--                   names; also drives nms's own model (X_nms.osim, X.osim)
--   X_states.sto    per muscle /forceset/<name>/activation and
--                   /forceset/<name>/fiber_length (m): the state names of
--                   OpenSim 4 (Millard2012EquilibriumMuscle)
--   X_controls.sto  per muscle the excitation (0..1), column <name>
--   X_tendon_force.sto  per muscle the force (N), column <name>
--   X_grf.mot       ground reaction forces per leg as an external-loads data
--                   file: ground_force_<s>_vx/vy/vz (N), _px/py/pz (m, the
--                   centre of pressure), ground_torque_<s>_x/y/z (N m, 0)
--   X_grf.xml       the ExternalLoads file that applies them to calcn_<s>
--   X_nms.osim      (opts.osim ~= false) nms's own skeleton: X.osim
-- A spring-replaced (or removed) muscle has no Hill state while replaced
-- (nms records act 0 and lce 0 then): its excitation and activation are
-- written 0 and its fiber_length NaN, and the header names it. NaN is
-- written "NaN", infinities "Inf" / "-Inf" (what OpenSim's Storage reader
-- and SimTK's number parser read); never C's "-nan".
--   nms.export.read(path) -> {header = {k = v}, name, notes = {...}, labels = {...}, rows = {{...}}}
local X = {}

local SIDES = nms.mtu.SIDES
local MUSCLES = nms.mtu.MUSCLES
X.TARGET = "gait10dof18musc"
X.TARGET_SOURCE = "opensim-models Models/Gait10dof18musc/gait10dof18musc.osim (OpenSim 4 format 40000)"
X.MUSCLE_NAMES = { SOL = "soleus", TA = "tib_ant", GAS = "gastroc", VAS = "vasti", HAM = "hamstrings",
  GLU = "glut_max", HFL = "iliopsoas" }
X.UNMATCHED = { "bifemsh", "rect_fem" }
-- the pelvis origin seen from the hip joint centre, in the pelvis frame (m):
-- gait10dof18musc's hip_r/hip_l parent frames sit at (-0.0707, -0.0661, +-0.0835)
X.PELVIS_HIP = { 0.0707, 0.0661 }

-- a number as Storage text: 8 significant digits, NaN and infinities spelt
-- as OpenSim reads them
local function fmt(v)
  if v ~= v then return "NaN" end
  if v == math.huge then return "Inf" end
  if v == -math.huge then return "-Inf" end
  return ("%.8g"):format(v)
end
X.fmt = fmt

-- XML text: & < > " ' escaped
local function xesc(s)
  return (tostring(s):gsub("[&<>\"']", { ["&"] = "&amp;", ["<"] = "&lt;", [">"] = "&gt;", ['"'] = "&quot;",
    ["'"] = "&apos;" }))
end
X.xml_escape = xesc

-- writes a Storage file: name line, header (key=value lines, then free text
-- notes), endheader, labels, rows
local function write_storage(path, name, labels, cols, in_degrees, notes)
  local n = #cols[1]
  local lines = { name, "version=1", ("nRows=%d"):format(n), ("nColumns=%d"):format(#labels),
    "inDegrees=" .. (in_degrees and "yes" or "no"), "nms_target_model=" .. X.TARGET }
  for _, l in ipairs(notes or {}) do lines[#lines + 1] = l end
  lines[#lines + 1] = "endheader"
  lines[#lines + 1] = table.concat(labels, "\t")
  for i = 1, n do
    local row = {}
    for c = 1, #cols do row[c] = fmt(cols[c][i]) end
    lines[#lines + 1] = table.concat(row, "\t")
  end
  nms.write_file(path, table.concat(lines, "\n") .. "\n")
  return path
end

local function need(s, name)
  local c = s[name]
  if not c then error(("export: the series has no column '%s' (record with sim:record before running)"):format(name), 3) end
  return c
end

local function map(c, f)
  local out = {}
  for i = 1, #c do out[i] = f(c[i], i) end
  return out
end

local function zeros(n)
  local z = {}
  for i = 1, n do z[i] = 0 end
  return z
end

-- the HAT's hip point and centre-of-mass offset along its axis, from the
-- scene (scenes/<name>.lua: segment "hat", points.hip, com)
local function hat_offset(opts)
  if opts.hat_com_m then return opts.hat_com_m end
  local sc = X.scene_table(opts.scene or "human")
  for _, sg in ipairs(sc.segments) do
    if sg.name == "hat" then return sg.com[1] - ((sg.points and sg.points.hip and sg.points.hip[1]) or 0) end
  end
  error("export: the scene has no segment 'hat'", 3)
end

-- X.pelvis(series, opts) -> tx, ty, tilt_deg (lists): gait10dof18musc's pelvis
-- coordinates from the HAT's centre of mass and angle
function X.pelvis(s, opts)
  opts = opts or {}
  local d = hat_offset(opts)
  local hx, hy, ha = need(s, "hat_x_m"), need(s, "hat_y_m"), need(s, "hat_angle_deg")
  local tx, ty, tilt = {}, {}, {}
  for i = 1, #hx do
    local a = math.rad(ha[i])
    local hipx, hipy = hx[i] - d * math.cos(a), hy[i] - d * math.sin(a)
    local t = a - math.pi / 2
    local c, sn = math.cos(t), math.sin(t)
    tx[i] = hipx + c * X.PELVIS_HIP[1] - sn * X.PELVIS_HIP[2]
    ty[i] = hipy + sn * X.PELVIS_HIP[1] + c * X.PELVIS_HIP[2]
    tilt[i] = ha[i] - 90
  end
  return tx, ty, tilt
end

function X.coordinates(s, path, name, opts)
  local t = need(s, "t_s")
  local tx, ty, tilt = X.pelvis(s, opts)
  local labels, cols = { "time", "pelvis_tilt", "pelvis_tx", "pelvis_ty" }, { t, tilt, tx, ty }
  for _, sd in ipairs({ "r", "l" }) do
    labels[#labels + 1] = "hip_flexion_" .. sd
    cols[#cols + 1] = map(need(s, "hip_angle_" .. sd .. "_deg"), function(p) return 180 - p end)
    labels[#labels + 1] = "knee_angle_" .. sd
    cols[#cols + 1] = map(need(s, "knee_angle_" .. sd .. "_deg"), function(p) return -(180 - p) end)
    labels[#labels + 1] = "ankle_angle_" .. sd
    cols[#cols + 1] = map(need(s, "ankle_angle_" .. sd .. "_deg"), function(p) return 90 - p end)
  end
  labels[#labels + 1] = "lumbar_extension"
  cols[#cols + 1] = zeros(#t)
  return write_storage(path, name or "Coordinates", labels, cols, true, {
    "Units are S.I. units (second, meters, Newtons, ...)",
    "Angles are in degrees.",
    "Target model: " .. X.TARGET_SOURCE .. "; pelvis_tx/ty: the pelvis frame origin (the hips at (-0.0707, -0.0661) in it);",
    "knee_angle negative in flexion, ankle_angle positive in dorsiflexion, pelvis_tilt positive leaning back;",
    "lumbar_extension 0 (nms's HAT is pelvis and torso in one body). Written by nms (nms.export)." })
end

-- the muscles of a series: {key = "SOL_r", name = "soleus_r", replaced = bool list}
local function muscle_list(s)
  local out = {}
  for _, sd in ipairs({ "r", "l" }) do
    for _, m in ipairs(MUSCLES) do
      local key = m .. "_" .. sd
      if s["act_" .. key] then
        local lce, act = s["lce_" .. key .. "_m"], s["act_" .. key]
        -- no Hill state: a spring or a removed muscle (act 0 and lce 0)
        local rep, any = {}, false
        for i = 1, #act do
          rep[i] = lce ~= nil and lce[i] == 0 and act[i] == 0
          any = any or rep[i]
        end
        out[#out + 1] = { key = key, name = X.MUSCLE_NAMES[m] .. "_" .. sd, replaced = rep, any = any }
      end
    end
  end
  return out
end

local function replaced_note(list, t)
  local n = {}
  for _, m in ipairs(list) do
    if m.any then
      local first
      for i = 1, #t do if m.replaced[i] then first = t[i] break end end
      n[#n + 1] = ("%s (nms %s) from t = %s s"):format(m.name, m.key, fmt(first))
    end
  end
  if #n == 0 then return {} end
  return { "Spring-replaced or removed muscles (no Hill state while replaced: excitation and activation 0, " ..
    "fiber_length NaN, tendon_force the spring's): " .. table.concat(n, ", ") .. "." }
end

local function muscle_notes(list, t)
  local notes = { "Units are S.I. units (second, meters, Newtons, ...)",
    "Muscles named as in " .. X.TARGET .. ": nms SOL soleus, TA tib_ant, GAS gastroc, VAS vasti, HAM hamstrings, " ..
    "GLU glut_max, HFL iliopsoas; the model's " .. table.concat(X.UNMATCHED, " and ") .. " have no nms counterpart." }
  for _, l in ipairs(replaced_note(list, t)) do notes[#notes + 1] = l end
  return notes
end

-- X.muscles(s, prefix) -> states, controls, tendon_force paths (nil when the
-- series has no muscles)
function X.muscles(s, prefix)
  local t = need(s, "t_s")
  local list = muscle_list(s)
  if #list == 0 then return nil end
  local notes = muscle_notes(list, t)
  local sl, sc = { "time" }, { t }
  local cl, cc = { "time" }, { t }
  local fl, fc = { "time" }, { t }
  for _, m in ipairs(list) do
    local rep = m.replaced
    sl[#sl + 1] = ("/forceset/%s/activation"):format(m.name)
    sc[#sc + 1] = map(s["act_" .. m.key], function(v, i) return rep[i] and 0 or v end)
    if s["lce_" .. m.key .. "_m"] then
      sl[#sl + 1] = ("/forceset/%s/fiber_length"):format(m.name)
      sc[#sc + 1] = map(s["lce_" .. m.key .. "_m"], function(v, i) return rep[i] and 0 / 0 or v end)
    end
    if s["stim_" .. m.key] then
      cl[#cl + 1] = m.name
      cc[#cc + 1] = map(s["stim_" .. m.key], function(v, i) return rep[i] and 0 or v end)
    end
    if s["F_" .. m.key .. "_N"] then
      fl[#fl + 1] = m.name
      fc[#fc + 1] = s["F_" .. m.key .. "_N"]
    end
  end
  local states = write_storage(prefix .. "_states.sto", "MuscleStates", sl, sc, false, notes)
  local controls = #cl > 1 and write_storage(prefix .. "_controls.sto", "Controls", cl, cc, false, notes) or nil
  local forces = #fl > 1 and write_storage(prefix .. "_tendon_force.sto", "TendonForce", fl, fc, false, notes) or nil
  return states, controls, forces
end

function X.grf(s, path, name, ground_height)
  local t = need(s, "t_s")
  local n = #t
  local labels, cols = { "time" }, { t }
  for _, sd in ipairs({ "r", "l" }) do
    local p = "ground_force_" .. sd .. "_"
    local cop = need(s, "cop_x_" .. sd .. "_m")
    labels[#labels + 1] = p .. "vx"; cols[#cols + 1] = need(s, "grf_x_" .. sd .. "_N")
    labels[#labels + 1] = p .. "vy"; cols[#cols + 1] = need(s, "grf_y_" .. sd .. "_N")
    labels[#labels + 1] = p .. "vz"; cols[#cols + 1] = zeros(n)
    labels[#labels + 1] = p .. "px"; cols[#cols + 1] = cop
    labels[#labels + 1] = p .. "py"; cols[#cols + 1] = map(cop, function(x) return ground_height and ground_height(x) or 0 end)
    labels[#labels + 1] = p .. "pz"; cols[#cols + 1] = zeros(n)
    for _, a in ipairs({ "x", "y", "z" }) do
      labels[#labels + 1] = "ground_torque_" .. sd .. "_" .. a; cols[#cols + 1] = zeros(n)
    end
  end
  return write_storage(path, name or "GRF", labels, cols, false, {
    "Units are S.I. units (second, meters, Newtons, ...): forces in N, points in m (ground frame), torques in N m.",
    "The force on each foot (calcn_r, calcn_l) from the ground; point contacts: the torques are 0." })
end

-- the ExternalLoads XML that applies X_grf.mot to the feet (OpenSim 4); the
-- data file's name is XML-escaped
function X.external_loads(path, datafile)
  local forces = {}
  for _, sd in ipairs({ "r", "l" }) do
    forces[#forces + 1] = ([[
			<ExternalForce name="grf_%s">
				<applied_to_body>calcn_%s</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>ground_force_%s_v</force_identifier>
				<point_identifier>ground_force_%s_p</point_identifier>
				<torque_identifier>ground_torque_%s_</torque_identifier>
				<data_source_name>Unassigned</data_source_name>
			</ExternalForce>]]):format(sd, sd, sd, sd, sd)
  end
  local xml = ([[<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="externalloads">
		<objects>
%s
		</objects>
		<groups />
		<datafile>%s</datafile>
	</ExternalLoads>
</OpenSimDocument>
]]):format(table.concat(forces, "\n"), xesc(datafile))
  nms.write_file(path, xml)
  return path
end

-- ---------------------------------------------------------------- .osim
-- the scene table of a scene name or path (scenes/<name>.lua)
function X.scene_table(scene)
  if type(scene) == "table" then return scene end
  local path = tostring(scene)
  if not path:find("/", 1, true) then path = nms.home .. "/scenes/" .. path .. ".lua" end
  local chunk, err = loadfile(path, "t", setmetatable({}, { __index = _G }))
  if not chunk then error("export: " .. tostring(err), 3) end
  local ok, t = pcall(chunk)
  if not ok or type(t) ~= "table" or type(t.segments) ~= "table" then
    error(("export: %s: not a scene table (%s)"):format(path, tostring(ok and "no segments" or t)), 3)
  end
  return t
end

local function v3(x, y, z) return ("%s %s %s"):format(fmt(x), fmt(y), fmt(z or 0)) end

-- A segment of the scene by name (seg: name -> segment), the error blamed on
-- X.osim's caller: need_seg is called only from osim_bodies, which X.osim calls
-- (need_seg 1, osim_bodies 2, X.osim 3, its caller 4)
local function need_seg(seg, n)
  if not seg[n] then error(("export.osim: the scene has no segment '%s'"):format(n), 4) end
  return seg[n]
end

-- a segment's point as a distance along its axis from a reference point
local function along(sg, name) return (sg.points[name] or error(("export.osim: %s has no point '%s'"):format(sg.name, name)))[1] end

-- the thigh of side s: one body from the hip down to the knee (both halves of
-- a split thigh merged); its frame origin at the hip, th.knee the knee below it
local function thigh_body(seg, s)
  local lo, up = seg["thigh_" .. s], seg["thigh_top_" .. s]
  local th = { name = "femur_" .. s }
  if up then
    -- lower: knee at 0, cut at +0.4; upper: cut at 0, hip at +0.1 (along the axis, up)
    local cut_lo, knee = along(lo, "cut"), along(lo, "knee")
    local cut_up, hip = along(up, "cut"), along(up, "hip")
    local len = (cut_lo - knee) + (hip - cut_up)
    local y_lo = (lo.com[1] - knee) - len        -- CoM heights below the hip (frame origin)
    local y_up = (cut_lo - knee) + (up.com[1] - cut_up) - len
    local m = lo.mass + up.mass
    local yc = (lo.mass * y_lo + up.mass * y_up) / m
    th.mass, th.com = m, { 0, yc }
    th.I = lo.inertia + lo.mass * (y_lo - yc) ^ 2 + up.inertia + up.mass * (y_up - yc) ^ 2
    th.knee = -len
  else
    local knee, hip = along(lo, "knee"), along(lo, "hip")
    th.mass, th.I, th.com, th.knee = lo.mass, lo.inertia, { 0, (lo.com[1] - knee) - (hip - knee) }, -(hip - knee)
  end
  return th
end

-- the shank sh of side s: frame origin at the knee, tib.ankle the ankle below it
local function tibia_body(sh, s)
  local sk, sa = along(sh, "knee"), along(sh, "ankle")
  return { name = "tibia_" .. s, mass = sh.mass, I = sh.inertia, com = { 0, (sh.com[1] - sk) }, ankle = -(sk - sa) }
end

-- the foot ft of side s: frame origin at the ankle, its heel and ball forward of it
local function calcn_body(ft, s)
  local fa = along(ft, "ankle")
  return { name = "calcn_" .. s, mass = ft.mass, I = ft.inertia, com = { ft.com[1] - fa, 0 },
    heel = along(ft, "heel") - fa, ball = along(ft, "ball") - fa }
end

-- the bodies of scene table sc in the model's order (pelvis, then per side
-- femur, tibia, calcn), and legs[s] = {femur =, tibia =, calcn =}
local function osim_bodies(sc)
  local seg = {}
  for _, sg in ipairs(sc.segments) do seg[sg.name] = sg end
  local hat = need_seg(seg, "hat")
  local bodies = {}
  -- HAT: axis up from the hip; frame origin = hip + PELVIS_HIP
  local hx, hy = -X.PELVIS_HIP[1], -X.PELVIS_HIP[2]
  bodies[#bodies + 1] = { name = "pelvis", mass = hat.mass, I = hat.inertia,
    com = { hx, hy + (hat.com[1] - along(hat, "hip")) }, from = "hat" }
  local legs = {}
  for _, s in ipairs(SIDES) do
    local th = thigh_body(seg, s)
    local tib = tibia_body(need_seg(seg, "shank_" .. s), s)
    local cal = calcn_body(need_seg(seg, "foot_" .. s), s)
    bodies[#bodies + 1] = th
    bodies[#bodies + 1] = tib
    bodies[#bodies + 1] = cal
    legs[s] = { femur = th, tibia = tib, calcn = cal }
  end
  return bodies, legs
end

-- the <Body> elements of the BodySet
local function bodies_xml(bodies)
  local B = {}
  for _, b in ipairs(bodies) do
    B[#B + 1] = ([[
				<Body name="%s">
					<mass>%s</mass>
					<mass_center>%s</mass_center>
					<inertia>%s %s %s 0 0 0</inertia>
				</Body>]]):format(b.name, fmt(b.mass), v3(b.com[1], b.com[2]), fmt(b.I), fmt(b.I), fmt(b.I))
  end
  return B
end

-- a joint's <Coordinate> (range lo..hi, default_value default or 0)
local function coord_xml(name, lo, hi, default)
  return ([[
						<Coordinate name="%s">
							<default_value>%s</default_value>
							<default_speed_value>0</default_speed_value>
							<range>%s %s</range>
							<clamped>false</clamped>
							<locked>false</locked>
						</Coordinate>]]):format(name, fmt(default or 0), fmt(lo), fmt(hi))
end

-- a joint's <PhysicalOffsetFrame> at (x, y, z) in parent
local function frame_xml(name, parent, x, y, z)
  return ([[
						<PhysicalOffsetFrame name="%s">
							<socket_parent>%s</socket_parent>
							<translation>%s</translation>
							<orientation>0 0 0</orientation>
						</PhysicalOffsetFrame>]]):format(name, parent, v3(x, y, z))
end

-- a <TransformAxis> of a CustomJoint: about or along ax, linear in coordname, or constant 0
local function axis_xml(name, coordname, ax, linear)
  local fn = linear and "<LinearFunction name=\"function\">\n\t\t\t\t\t\t\t\t<coefficients>1 0</coefficients>\n\t\t\t\t\t\t\t</LinearFunction>"
    or "<Constant name=\"function\">\n\t\t\t\t\t\t\t\t<value>0</value>\n\t\t\t\t\t\t\t</Constant>"
  return ([[
						<TransformAxis name="%s">
							<coordinates>%s</coordinates>
							<axis>%s</axis>
							%s
						</TransformAxis>]]):format(name, coordname or "", ax, fn)
end

-- the ground_pelvis CustomJoint: pelvis_tilt about z, pelvis_tx and pelvis_ty along x and y
local function ground_pelvis_xml()
  local rad = math.rad
  return ([[
				<CustomJoint name="ground_pelvis">
					<socket_parent_frame>ground_offset</socket_parent_frame>
					<socket_child_frame>pelvis_offset</socket_child_frame>
					<coordinates>
%s
%s
%s
					</coordinates>
					<frames>
%s
%s
					</frames>
					<SpatialTransform>
%s
%s
%s
%s
%s
%s
					</SpatialTransform>
				</CustomJoint>]]):format(coord_xml("pelvis_tilt", rad(-90), rad(90)), coord_xml("pelvis_tx", -5, 1000),
    coord_xml("pelvis_ty", -1, 3, 1.066), frame_xml("ground_offset", "/ground", 0, 0, 0), frame_xml("pelvis_offset", "/bodyset/pelvis", 0, 0, 0),
    axis_xml("rotation1", "pelvis_tilt", "0 0 1", true), axis_xml("rotation2", nil, "1 0 0"), axis_xml("rotation3", nil, "0 1 0"),
    axis_xml("translation1", "pelvis_tx", "1 0 0", true), axis_xml("translation2", "pelvis_ty", "0 1 0", true),
    axis_xml("translation3", nil, "0 0 1"))
end

-- a PinJoint (about z) of coordinate cname, its parent frame pname at (px, py, pz) in parent
-- and its child frame at (cx, cy) in child
local function pin_xml(name, cname, lo, hi, parent, pname, px, py, pz, child, cx, cy)
  return ([[
				<PinJoint name="%s">
					<socket_parent_frame>%s_offset</socket_parent_frame>
					<socket_child_frame>%s_offset</socket_child_frame>
					<coordinates>
%s
					</coordinates>
					<frames>
%s
%s
					</frames>
				</PinJoint>]]):format(name, pname, child, coord_xml(cname, lo, hi), frame_xml(pname .. "_offset", "/bodyset/" .. parent, px, py, pz),
    frame_xml(child .. "_offset", "/bodyset/" .. child, cx, cy, 0))
end

-- the JointSet's joints: ground_pelvis, then per side (r, l) hip, knee, ankle
local function joints_xml(legs)
  local rad = math.rad
  local hx, hy = -X.PELVIS_HIP[1], -X.PELVIS_HIP[2]
  local J = { ground_pelvis_xml() }
  for _, s in ipairs({ "r", "l" }) do
    local z = s == "r" and 0.0835 or -0.0835
    local L = legs[s]
    J[#J + 1] = pin_xml("hip_" .. s, "hip_flexion_" .. s, rad(-120), rad(120), "pelvis", "pelvis_hip_" .. s, hx, hy, z, "femur_" .. s, 0, 0)
    J[#J + 1] = pin_xml("knee_" .. s, "knee_angle_" .. s, rad(-120), rad(10), "femur_" .. s, "femur_knee_" .. s, 0, L.femur.knee, 0,
      "tibia_" .. s, 0, 0)
    J[#J + 1] = pin_xml("ankle_" .. s, "ankle_angle_" .. s, rad(-90), rad(90), "tibia_" .. s, "tibia_ankle_" .. s, 0, L.tibia.ankle, 0,
      "calcn_" .. s, 0, 0)
  end
  return J
end

-- the ContactSpheres: heel and ball of each foot
local function contacts_xml(legs)
  local C = {}
  for _, s in ipairs({ "r", "l" }) do
    for _, pt in ipairs({ "heel", "ball" }) do
      C[#C + 1] = ([[
				<ContactSphere name="%s_%s">
					<socket_frame>/bodyset/calcn_%s</socket_frame>
					<location>%s</location>
					<orientation>0 0 0</orientation>
					<radius>0.01</radius>
				</ContactSphere>]]):format(pt, s, s, v3(legs[s].calcn[pt], 0))
    end
  end
  return C
end

-- X.osim(path, opts) -> path: nms's own 9-DOF skeleton as an OpenSim 4 model
-- (opts.scene = "human"): the HAT as "pelvis" (its frame origin where
-- gait10dof18musc has it, the hips at (-0.0707, -0.0661)), each leg's thigh
-- (the two halves of Geyer's split thigh welded into one body: the load
-- sheet's 5 mm is not a DOF here), shank and foot as femur_<s>, tibia_<s>,
-- calcn_<s>; joints ground_pelvis (pelvis_tilt, pelvis_tx, pelvis_ty), hip_<s>,
-- knee_<s>, ankle_<s> (PinJoints about z) with gait10dof18musc's coordinate
-- names and signs, so X.mot drives it; at all coordinates 0 the HAT, thighs
-- and shanks point straight up/down and the feet forward. Masses and Izz are
-- nms's; the model is planar, so Ixx = Iyy = Izz (a physical tensor: the
-- triangle inequality holds). The feet's contact points (heel, ball) are
-- ContactSpheres of radius 1 cm on calcn_<s>.
function X.osim(path, opts)
  opts = opts or {}
  local sc = X.scene_table(opts.scene or "human")
  local bodies, legs = osim_bodies(sc)
  local B, J, C = bodies_xml(bodies), joints_xml(legs), contacts_xml(legs)
  local xml = ([[<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<Model name="%s">
		<credits>nms (the neuromuscular walking sandbox): the 9-DOF skeleton of scene %s (Geyer and Herr 2010), written by nms.export.osim. Coordinates named and signed as in gait10dof18musc (opensim-models), so the same .mot drives both.</credits>
		<length_units>meters</length_units>
		<force_units>N</force_units>
		<gravity>0 %s 0</gravity>
		<Ground name="ground" />
		<BodySet name="bodyset">
			<objects>
%s
			</objects>
			<groups />
		</BodySet>
		<JointSet name="jointset">
			<objects>
%s
			</objects>
			<groups />
		</JointSet>
		<ContactGeometrySet name="contactgeometryset">
			<objects>
%s
			</objects>
			<groups />
		</ContactGeometrySet>
	</Model>
</OpenSimDocument>
]]):format(xesc("nms_" .. tostring(sc.name or "human")), xesc(tostring(sc.name or opts.scene or "human")),
    fmt(-(sc.gravity or 9.81)), table.concat(B, "\n"), table.concat(J, "\n"), table.concat(C, "\n"))
  nms.write_file(path, xml)
  return path
end

-- X.opensim(series, prefix[, opts]) -> {mot =, states =, controls =, tendon_force =,
--   grf =, xml =, osim =, muscles = states}
-- opts.ground_height: function(x) -> y for the centre of pressure's height
-- (sim:ground_height on uneven ground; default 0); opts.scene: the scene
-- name or table the run used (default "human": the HAT's geometry, the .osim);
-- opts.osim = false: no X_nms.osim
function X.opensim(s, prefix, opts)
  opts = opts or {}
  if type(prefix) ~= "string" or prefix == "" then error("export.opensim: prefix must be a path prefix (\"out/run/walk\")", 2) end
  local dir = prefix:match("^(.*)/[^/]*$")
  if dir then nms.mkdir(dir) end
  local out = {}
  out.mot = X.coordinates(s, prefix .. ".mot", nil, opts)
  out.states, out.controls, out.tendon_force = X.muscles(s, prefix)
  out.muscles = out.states
  out.grf = X.grf(s, prefix .. "_grf.mot", nil, opts.ground_height)
  out.xml = X.external_loads(prefix .. "_grf.xml", (out.grf:match("([^/]+)$")))
  if opts.osim ~= false then out.osim = X.osim(prefix .. "_nms.osim", { scene = opts.scene }) end
  return out
end

-- A Storage reader with OpenSim's rules (Storage::Storage, TimeSeriesTable's
-- STOFileAdapter): lines up to "endheader" are the header (the first may be
-- the name; key=value pairs are metadata, other lines free text kept in
-- notes); then one line of tab-separated labels whose first is "time"; then
-- nRows rows of nColumns numbers ("NaN", "Inf", "-Inf" as OpenSim writes
-- them), time increasing. Errors name the file and line.
local SPECIAL = { NaN = 0 / 0, nan = 0 / 0, Inf = math.huge, inf = math.huge, ["-Inf"] = -math.huge,
  ["-inf"] = -math.huge, ["+Inf"] = math.huge }
function X.read(path)
  local f, ferr = io.open(path, "r")
  if not f then error(("export.read: cannot open %s: %s"):format(tostring(path), tostring(ferr)), 2) end
  local out = { header = {}, labels = {}, rows = {}, notes = {} }
  local ln, state = 0, "header"
  for line in f:lines() do
    ln = ln + 1
    line = line:gsub("\r$", "")
    if state == "header" then
      if line == "endheader" then state = "labels"
      else
        local k, v = line:match("^([%w_]+)=(.*)$")
        if k then out.header[k] = v
        elseif ln == 1 then out.name = line
        else out.notes[#out.notes + 1] = line end
      end
    elseif state == "labels" then
      for w in (line .. "\t"):gmatch("([^\t]*)\t") do out.labels[#out.labels + 1] = w end
      state = "rows"
    else
      local row = {}
      for w in line:gmatch("%S+") do
        local v = tonumber(w)
        if v == nil then v = SPECIAL[w] end
        if v == nil then f:close(); error(("%s:%d: '%s' is not a number"):format(path, ln, w), 2) end
        row[#row + 1] = v
      end
      if #row ~= #out.labels then
        f:close(); error(("%s:%d: %d values, %d labels"):format(path, ln, #row, #out.labels), 2)
      end
      out.rows[#out.rows + 1] = row
    end
  end
  f:close()
  if state ~= "rows" then error(path .. ": no endheader and labels line", 2) end
  if out.header.version ~= "1" then error(path .. ": version must be 1 (OpenSim 4 Storage)", 2) end
  if tonumber(out.header.nRows) ~= #out.rows then
    error(("%s: nRows=%s but %d rows"):format(path, tostring(out.header.nRows), #out.rows), 2)
  end
  if tonumber(out.header.nColumns) ~= #out.labels then
    error(("%s: nColumns=%s but %d labels"):format(path, tostring(out.header.nColumns), #out.labels), 2)
  end
  if out.labels[1] ~= "time" then error(path .. ": the first label must be time", 2) end
  if out.header.inDegrees ~= "yes" and out.header.inDegrees ~= "no" then error(path .. ": inDegrees must be yes or no", 2) end
  for i = 2, #out.rows do
    if not (out.rows[i][1] > out.rows[i - 1][1]) then error(("%s: time does not increase at row %d"):format(path, i), 2) end
  end
  return out
end

-- a column of a read file by label
function X.column(t, label)
  for c, l in ipairs(t.labels) do
    if l == label then
      local v = {}
      for i, r in ipairs(t.rows) do v[i] = r[c] end
      return v
    end
  end
  return nil
end

return X
