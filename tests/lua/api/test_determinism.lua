-- Two runs of the same scenario give the same state_hash: the drop scenario
-- (scripts/drop.lua) twice in this process, and once more as a separate
-- `nms run` process, compared through their summary.json.
local T = require("nms.test")

local function drop_here(sub)
  local keep = nms.out_dir
  nms.out_dir = keep .. "/" .. sub
  dofile(nms.home .. "/scripts/drop.lua")
  local s = nms.read_json(nms.out_dir .. "/summary.json")
  nms.out_dir = keep
  return s
end

local a = drop_here("first")
local b = drop_here("second")
T.check("hash is 16 hex digits", type(a.state_hash) == "string" and #a.state_hash == 16
        and a.state_hash:match("^%x+$") ~= nil, tostring(a.state_hash))
T.check("same hash twice in one process", a.state_hash == b.state_hash,
        a.state_hash .. " vs " .. b.state_hash)
T.near("same simulated time", a.sim_time_s, b.sim_time_s, 0)

-- a separate process (the nms binary running this test)
local bin = T.bin()
local dir = nms.out_dir .. "/process"
local rc, out = T.sh(("%s run scripts/drop.lua -o %s"):format(bin, dir))
T.check("separate drop run exits 0", rc == 0, out)
local ok, c = pcall(nms.read_json, dir .. "/summary.json")
T.check("its summary.json reads", ok, tostring(c))
if ok then
  T.check("same hash in a separate process", c.state_hash == a.state_hash,
          c.state_hash .. " vs " .. a.state_hash)
  T.check("same metrics", c.metrics.grf_y_total_N == a.metrics.grf_y_total_N)
end
print("  state_hash " .. a.state_hash)

-- a different input gives a different hash (the hash sees the state)
local sim = nms.load("drop")
sim:run(0.2)
local h1 = sim:hash()
local sim2 = nms.load("drop", { dt = 0.00025 })
sim2:run(0.2)
T.check("a different step gives a different hash", sim2:hash() ~= h1)
T.finish()
