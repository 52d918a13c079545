-- Study "export": a walk as OpenSim files (coordinates .mot in degrees,
-- muscle states .sto, ground reaction forces as an external-loads .mot + .xml).
--   nms run scripts/examples/export_opensim.lua [-D duration=3]
local sim = nms.walker.build({})
sim:record({ every = 8 })                        -- one row per ms
sim:run(nms.param("duration", 3))
local files = nms.export.opensim(sim:series(), nms.out_dir .. "/walk",
  { ground_height = function(x) return sim:ground_height(x) end })
for _, k in ipairs({ "mot", "muscles", "grf", "xml" }) do print(k .. ": " .. files[k]) end
local mot = nms.export.read(files.mot)
print(("%d rows x %d columns, inDegrees=%s"):format(#mot.rows, #mot.labels, mot.header.inDegrees))
