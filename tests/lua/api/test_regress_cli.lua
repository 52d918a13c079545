-- nms regress [--update] [PATH ...]: one scene or a folder of them anywhere,
-- what moved by how much, --update, and exit codes for CI (0 pass, 1 moved,
-- 2 error). On a copy of scripts/examples/regress_scenes/short_walk.lua (a
-- user's scene of runner "script": a 1.5 s NMS-ref walk).
local T = require("nms.test")
local bin = T.bin()
local dir = nms.out_dir .. "/scenes"
nms.mkdir(dir)
os.remove(dir .. "/broken.lua") -- left by an earlier version of this test
local src = assert(io.open(nms.home .. "/scripts/examples/regress_scenes/short_walk.lua")):read("a")
src = src:gsub('script = "%.%./regress_short_walk%.lua"', ('script = %q'):format(nms.home .. "/scripts/examples/regress_short_walk.lua"))
local scene = dir .. "/short_walk.lua"
nms.write_file(scene, src)
local function regress(args) return T.sh(("%s regress %s -o %s/out"):format(bin, args, nms.out_dir)) end

local rc, out = regress(scene)
T.check("a scene that holds: exit 0", rc == 0 and out:find("ok    short_walk", 1, true) ~= nil, out)
T.check("the summary line counts it", out:find("regress: 1 passed, 0 moved, 0 errors", 1, true) ~= nil, out)

-- move an expectation: exit 1 and the size of the move (the walk's distance
-- as the shipped scene pins it)
local D = dofile(nms.home .. "/scripts/examples/regress_scenes/short_walk.lua").expected.metrics.distance_m[1]
local moved = ("FAIL short_walk distance_m: 1 -> %.5g (%+.1f %%, band 2 %%)"):format(D, 100 * (D - 1))
nms.write_file(scene, (src:gsub("distance_m = { [%d%.]+,", "distance_m = { 1.0,")))
rc, out = regress(dir)
T.check("a moved metric: exit 1", rc == 1, "exit " .. tostring(rc) .. "\n" .. out)
T.check("... says what moved by how much: " .. moved, out:find(moved, 1, true) ~= nil, out)

-- --update rewrites it; then it holds again
rc, out = regress("--update " .. scene)
T.check("--update: exit 0, says what it rewrote", rc == 0 and out:find("UPDATED short_walk", 1, true) ~= nil, out)
local back = dofile(scene)
T.rel("--update wrote the measured value", back.expected.metrics.distance_m[1], D, 1e-4)
T.check("--update kept the tolerance", back.expected.metrics.distance_m[2] == 0.02)
rc, out = regress(scene)
T.check("after --update it holds: exit 0", rc == 0, out)

-- errors: exit 2
rc, out = regress(nms.out_dir .. "/nope.lua")
T.check("a missing path: exit 2, named", rc == 2 and out:find("nope.lua: no such scene file or folder", 1, true) ~= nil, out)
rc, out = regress("--frobnicate")
T.check("an unknown option: exit 2", rc == 2 and out:find("unknown option '--frobnicate'", 1, true) ~= nil, out)
nms.write_file(nms.out_dir .. "/broken.lua", "return {")
rc, out = regress(nms.out_dir .. "/broken.lua")
T.check("a scene that does not load: exit 2", rc == 2 and out:find("ERROR broken: does not load", 1, true) ~= nil, out)
T.finish()
