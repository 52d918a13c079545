-- OpenSim export (scripts/nms/export.lua): the files follow OpenSim 4's
-- Storage format (read back with nms.export.read, which applies OpenSim's
-- rules: header to endheader with version=1, nRows and nColumns matching,
-- labels starting with time, time increasing), the values are the recorded
-- ones converted as documented, and the GRF file carries body weight.
local T = require("nms.test")
local X = nms.export
local sim = nms.walker.build({})
sim:record({ every = 8 })
sim:run(1.2)
local s = sim:series()
local files = X.opensim(s, nms.out_dir .. "/walk")
local ok, mot = pcall(X.read, files.mot)
T.check("coordinates .mot reads as an OpenSim Storage", ok, tostring(mot))
if ok then
  T.check(".mot: inDegrees=yes, one row per sample", mot.header.inDegrees == "yes" and #mot.rows == #s.t_s)
  T.check(".mot: OpenSim coordinate names", table.concat(mot.labels, " ") ==
    "time pelvis_tx pelvis_ty pelvis_tilt hip_flexion_r knee_angle_r ankle_angle_r hip_flexion_l knee_angle_l ankle_angle_l")
  local i = 500
  T.near(".mot: knee flexion = 180 deg - Geyer's knee angle", X.column(mot, "knee_angle_r")[i], 180 - s.knee_angle_r_deg[i], 1e-5)
  T.near(".mot: ankle dorsiflexion = 90 deg - Geyer's ankle", X.column(mot, "ankle_angle_l")[i], 90 - s.ankle_angle_l_deg[i], 1e-5)
  T.near(".mot: pelvis_tilt = HAT angle - 90 deg", X.column(mot, "pelvis_tilt")[i], s.hat_angle_deg[i] - 90, 1e-5)
end
local okm, mus = pcall(X.read, files.muscles)
T.check("muscle states .sto reads", okm, tostring(mus))
if okm then
  T.check(".sto: 14 muscles x 4 states + time", #mus.labels == 57 and mus.header.inDegrees == "no", #mus.labels)
  T.near(".sto: SOL_r activation as recorded", X.column(mus, "/forceset/SOL_r/activation")[700], s.act_SOL_r[700], 1e-7)
end
local okg, grf = pcall(X.read, files.grf)
T.check("GRF .mot reads", okg, tostring(grf))
if okg then
  T.check("GRF: the ExternalForce identifiers' columns", X.column(grf, "ground_force_r_vy") and X.column(grf, "ground_force_l_px")
    and X.column(grf, "ground_torque_l_z"))
  -- mean vertical GRF over the run = body weight (within the CoM's vertical momentum change)
  local vr, vl, sum = X.column(grf, "ground_force_r_vy"), X.column(grf, "ground_force_l_vy"), 0
  for k = 1, #vr do sum = sum + vr[k] + vl[k] end
  T.rel("GRF: mean vertical force = body weight", sum / #vr, sim:model().mass * 9.81, 0.05)
  -- the centre of pressure lies between the foot's heel and ball while loaded
  local k = 1
  while s.grf_y_l_N[k] < 300 do k = k + 1 end
  local px = X.column(grf, "ground_force_l_px")[k]
  T.check("GRF: a loaded foot's centre of pressure is under the body", math.abs(px - s.hat_x_m[k]) < 0.6,
    ("%g vs HAT x %g"):format(px, s.hat_x_m[k]))
end
local xml = assert(io.open(files.xml)):read("a")
T.check("ExternalLoads XML names the data file and both feet", xml:find("<datafile>walk_grf.mot</datafile>", 1, true)
  and xml:find("<applied_to_body>calcn_r</applied_to_body>", 1, true) and xml:find("ground_force_l_p", 1, true))
-- the reader refuses what OpenSim refuses
nms.write_file(nms.out_dir .. "/bad.sto", "x\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\ta\n0\t1\n")
local okb, err = pcall(X.read, nms.out_dir .. "/bad.sto")
T.check("reader: nRows that do not match is an error", not okb and tostring(err):find("nRows=2 but 1 rows", 1, true), tostring(err))
T.finish()
