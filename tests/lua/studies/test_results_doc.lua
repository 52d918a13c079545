-- docs/RESULTS.md "NMS-ref (make demo)" says what make demo prints: its two
-- tables (the sixth step at the converged step and at the default step, and
-- the converged run step by step) are re-measured here, number for number,
-- so the page cannot go stale. One 16 s run at the converged step (explicit,
-- 7.8 us: about 16 s) and one 10 s run at the scene's step.
local T = require("nms.test")
local W = nms.walker
local gait = nms.gait

local f = assert(io.open(nms.home .. "/docs/RESULTS.md"))
local text = f:read("a")
f:close()

-- the rows of the markdown table whose header line starts with `header`
local function table_rows(head)
  local at = text:find(head, 1, true)
  if not at then return nil end
  local rows, first = {}, true
  for line in text:sub(at):gmatch("([^\n]*)\n") do
    if not line:match("^|") then break end
    if not first and not line:match("^|%-") then
      local cells = {}
      for c in line:gmatch("|%s*([^|]-)%s*%f[|]") do cells[#cells + 1] = c end
      rows[#rows + 1] = cells
    end
    first = false
  end
  return rows
end

-- the command make demo runs (tools/demo.sh) is the one README.md names,
-- and its step is the converged one this page's first column is measured at
local function read(path)
  local h = assert(io.open(nms.home .. "/" .. path))
  local all = h:read("a")
  h:close()
  return all
end
local demo_args = read("tools/demo.sh"):match('"%$B/nms" run (scripts/nms_ref%.lua[^|\n]-) ||')
local readme = read("README.md"):gsub("%s+", " ")
T.check("README.md names make demo's command: " .. tostring(demo_args),
  demo_args and readme:find("`build/nms run " .. demo_args .. "`", 1, true), demo_args)
T.check("make demo runs the converged step (explicit, 7.8125 us)",
  demo_args and demo_args:find("-D integration=explicit -D dt=0.0000078125", 1, true), demo_args)

local function run(opts, seconds, name)
  local sim = W.build(opts)
  W.record(sim, nms.out_dir .. "/" .. name .. ".csv") -- the series W.measure reads
  sim:run(seconds)
  return sim
end
local conv = run({ integration = "explicit", dt = 0.0000078125 }, 16, "converged")
local default = run({}, 10, "default")
T.check("both runs walk", conv:status() == "running" and default:status() == "running")

-- table 1: measure | unit | converged | default step | paper | rel. err.
local rows = table_rows("| measure | unit | converged (`make demo`) | default step | paper |")
T.check("RESULTS.md has the make demo table", rows and #rows == #gait.ROWS, rows and #rows)
local mc = W.measure(conv, { step = 6 })
local md = W.measure(default, { step = 6 })
local cmp_c = gait.compare(mc, gait.paper["NMS-ref"])
local cmp_d = gait.compare(md, gait.paper["NMS-ref"])
for i, r in ipairs(cmp_c) do
  local doc = rows and rows[i] or {}
  local rel = r.rel_err and ("%+.1f %%"):format(100 * r.rel_err) or "-"
  T.check(("make demo table, %s: converged %s, default %s, paper %s, %s"):format(r.name, gait.fmt(r.ours),
    gait.fmt(cmp_d[i].ours), gait.fmt(r.paper), rel),
    doc[1] == r.name and doc[3] == gait.fmt(r.ours) and doc[4] == gait.fmt(cmp_d[i].ours)
      and doc[5] == gait.fmt(r.paper) and doc[6] == rel,
    table.concat(doc, " | "))
end

-- table 2: the converged run step by step (stance ankle values)
local steps = table_rows("| step | leg | v (m/s) |")
T.check("RESULTS.md has the step-by-step table (steps 3-14)", steps and #steps == 12, steps and #steps)
for _, doc in ipairs(steps or {}) do
  local k = tonumber((doc[1]:gsub("%*", "")))
  local m, st = W.measure(conv, { step = k })
  local want = m and {
    st.side, ("%.3f"):format(m.v_hat_mps), ("%.3f"):format(m.stride_time_s), ("%.1f"):format(m.ankle_p_max_stance_W),
    ("%.1f"):format(m.ankle_p_min_stance_W), ("%.2f"):format(m.ankle_ppa_stance),
    ("%.2f"):format(m.ankle_e_pos_stance_J), ("%.2f"):format(m.ankle_e_neg_stance_J) } or {}
  local same = m ~= nil
  for j = 1, 8 do same = same and doc[j + 1] == want[j] end
  T.check(("step %d: %s"):format(k or -1, table.concat(want, " | ")), same, table.concat(doc, " | "))
end
T.finish()
