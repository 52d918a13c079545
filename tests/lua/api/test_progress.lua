-- Progress lines (scripts/nms/run/progress.lua): on a terminal (forced here with
-- NMS_PROGRESS=1) nms.parallel.map{progress = label} writes "label: d/n (p %),
-- elapsed, ETA" lines as results arrive; not on a terminal, nothing.
local T = require("nms.test")
local bin = T.bin()
nms.mkdir(nms.out_dir)
local script = nms.out_dir .. "/map.lua"
nms.write_file(script, [[
local r = nms.parallel.map(function(x)
  local t = nms.parallel.now(); while nms.parallel.now() - t < 0.25 do end
  return x * 2
end, { 1, 2, 3, 4 }, { workers = 2, progress = "demo" })
print("sum=" .. (r[1] + r[2] + r[3] + r[4]))
local p = nms.progress.new("loop", 3)
for i = 1, 3 do p:tick() end
p:finish()
]])
local rc, out = T.sh("NMS_PROGRESS=1 " .. bin .. " run " .. script .. " -o " .. nms.out_dir .. "/o")
T.check("forced on: results still right", rc == 0 and out:find("sum=20", 1, true) ~= nil, out)
T.check("forced on: a line per result with d/n and %", out:find("demo: 4/4 (100 %)", 1, true) ~= nil, out)
T.check("forced on: an ETA while running", out:find("demo: [123]/4 %(%d+ %%%), [%d.]+ s, ETA [%d.]+ s") ~= nil, out)
T.check("forced on: nms.progress for own loops", out:find("loop: 3/3 (100 %)", 1, true) ~= nil, out)
rc, out = T.sh(bin .. " run " .. script .. " -o " .. nms.out_dir .. "/o")
T.check("not a terminal: quiet", rc == 0 and not out:find("demo:", 1, true) and not out:find("loop:", 1, true), out)
-- a bad option is the caller's error, at the caller's line, in the map's name
for _, o in ipairs({ { workers = "two" }, { workers = "two", progress = "p" } }) do
  local ok, e = pcall(function() local r = nms.parallel.map(function(x) return x end, { 1 }, o); return r end)
  local line = debug.getinfo(1, "l").currentline - 1
  T.check(("a bad workers option%s names the caller's line and nms.parallel.map"):format(o.progress and " (with progress)" or ""),
    not ok and tostring(e):find("test_progress.lua:" .. line .. ": nms.parallel.map: option 'workers' must be an integer in [1, 4096] (got \"two\")", 1, true) ~= nil,
    tostring(e))
end
T.finish()
