-- The body standing for 5 s on PD joint torques written in Lua
-- (scripts/stand.lua), run as a user would, through the real nms binary:
-- it does not fall and its centre of mass stays within 2 cm of its start.
local T = require("nms.test")

-- the nms binary running this test (build/nms, or build/asan/nms)
local bin = T.bin()
local dir = nms.out_dir .. "/run"
local rc, out = T.sh(("%s run scripts/stand.lua -o %s"):format(bin, dir))
T.check("stand.lua exits 0", rc == 0, out)
local ok, s = pcall(nms.read_json, dir .. "/summary.json")
T.check("summary.json is valid JSON", ok, tostring(s))
if ok then
  local m = s.metrics
  T.check("does not fall", s.walked == true and s.fall_reason == nms.json.null,
          tostring(s.fall_reason))
  T.near("runs the full 5 s", s.sim_time_s, 5.0, 1e-9)
  T.check("CoM height within 2 cm of its start at every step", m.com_y_dev_max_m < 0.02,
          ("max change %.4f m"):format(m.com_y_dev_max_m))
  T.near("CoM height at the end", m.com_y_end_m, m.com_y_start_m, 0.02)
  T.check("standing still at the end (CoM speed < 1 cm/s)", m.com_speed_end_mps < 0.01,
          ("%.4g m/s"):format(m.com_speed_end_mps))
  print(("  CoM height %.4f -> %.4f m, max change %.1f mm; CoM x %.4f -> %.4f m; end speed %.2g m/s")
    :format(m.com_y_start_m, m.com_y_end_m, m.com_y_dev_max_m * 1000, m.com_x_start_m,
            m.com_x_end_m, m.com_speed_end_mps))
end
local f = io.open(dir .. "/timeseries.csv")
T.check("timeseries.csv written", f ~= nil)
if f then
  local header = f:read("l")
  local rows = 0
  for _ in f:lines() do rows = rows + 1 end
  f:close()
  T.check("timeseries has t_s and com_y_m columns", header:find("t_s", 1, true) ~= nil
          and header:find("com_y_m", 1, true) ~= nil)
  T.check("timeseries has one row per ms", rows >= 5000, tostring(rows))
end
T.finish()
