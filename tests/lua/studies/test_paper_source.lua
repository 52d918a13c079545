-- The paper's configurations, springs, Table and tolerances have one source,
-- nms.paper.data (scripts/nms/paper/data.lua): every module that names them shows the
-- same tables or reads them when called, and no other Lua file of the
-- library writes the numbers again.
local T = require("nms.test")
local P = require("nms.paper.data")
local G = require("nms.run.regression")
local SF = require("nms.paper.springs")
local F = require("nms.paper.findings")
local W = nms.walker
local gait = nms.gait

-- 1. the same tables (identity)
T.check("the report page's stance rows are nms.paper.data.STANCE_ROWS",
  require("nms.output.report").STANCE_ROWS == P.STANCE_ROWS)
T.check("gait.paper_springs is nms.paper.data.SPRINGS", gait.paper_springs == P.SPRINGS)
local okm, em = pcall(require, "nms.experiments")
T.check("the old facade nms.experiments is gone; its require names the modules", not okm
  and tostring(em):find("nms.paper.run_config", 1, true) ~= nil and tostring(em):find("nms.paper.data", 1, true) ~= nil, tostring(em))
T.check("gait.paper is nms.paper.data.TABLE", gait.paper == P.TABLE)
T.check("gait.ROWS is nms.paper.data.ROWS", gait.ROWS == P.ROWS)
T.check("gait.CONFIGS is nms.paper.data.NAMES", gait.CONFIGS == P.NAMES)
T.check("nms.paper.data.config finds a configuration by key or name", P.config("nms2") == P.CONFIGS[3] and P.config("NMS-2") == P.CONFIGS[3])
T.check("the findings' tolerances are nms.paper.data.FINDING_TOL", F.FINDING_TOL == P.FINDING_TOL)
T.check("the regression tolerances are nms.paper.data.REGRESS_TOL", G.TOL == P.REGRESS_TOL)
T.check("nms.paper.data.AFTER_STEPS is 3", P.AFTER_STEPS == 3)
T.check("the paper's springs: 60 N/mm 0.440 m, 200 N/mm 0.290 m", P.SPRINGS.GAS.k_N_per_m == 60e3
  and P.SPRINGS.GAS.l0_m == 0.440 and P.SPRINGS.SOL.k_N_per_m == 200e3 and P.SPRINGS.SOL.l0_m == 0.290)

-- 2. the same values where a module builds its own table
local function springs_equal(a)
  for _, mus in ipairs({ "GAS", "SOL" }) do
    if not (a[mus] and a[mus].k_N_per_m == P.SPRINGS[mus].k_N_per_m and a[mus].l0_m == P.SPRINGS[mus].l0_m) then
      return false
    end
  end
  return true
end
local function check_all(tag)
  local sp = SF.springs({ springs = "paper" })
  T.check(tag .. "nms.paper.springs.springs('paper') has nms.paper.data.SPRINGS' values", springs_equal(sp))
  T.check(tag .. "nms.paper.springs.springs() (the default source) has them too", springs_equal(SF.springs({})))
  for _, mus in ipairs({ "GAS", "SOL" }) do
    local m = nms.muscles.spring(mus)
    T.check(tag .. "nms.muscles.spring('" .. mus .. "') defaults to nms.paper.data.SPRINGS",
      m.k == P.SPRINGS[mus].k_N_per_m and m.l0 == P.SPRINGS[mus].l0_m and m.after_steps == P.AFTER_STEPS,
      ("k %s l0 %s after %s"):format(tostring(m.k), tostring(m.l0), tostring(m.after_steps)))
  end
  -- the walker's configurations: nms.paper.data.CONFIGS in order, a spring for each replaced MTU
  local wc = W.configs()
  local ok = #wc == #P.CONFIGS
  for i, c in ipairs(P.CONFIGS) do
    local w = wc[i] or {}
    ok = ok and w.name == c.name and w.key == c.key
    local n = 0
    for mus, m in pairs(w.muscles or {}) do
      n = n + 1
      ok = ok and m.mode == "spring" and m.k == P.SPRINGS[mus].k_N_per_m and m.l0 == P.SPRINGS[mus].l0_m
    end
    ok = ok and n == #c.springs
  end
  T.check(tag .. "nms.walker.configs() is nms.paper.data.CONFIGS with the paper's springs", ok)
  -- an experiment's muscles
  local m3 = SF.muscles(P.config("nms3"), sp)
  T.check(tag .. "SF.muscles(NMS-3) uses the springs it is given", m3.GAS.k == P.SPRINGS.GAS.k_N_per_m
    and m3.SOL.l0 == P.SPRINGS.SOL.l0_m and m3.SOL.after_steps == P.AFTER_STEPS)
end
check_all("")

-- the regression defaults: one scene per configuration, named by its file
local okd = #G.DEFAULTS == #P.CONFIGS
for i, c in ipairs(P.CONFIGS) do
  local d = G.DEFAULTS[i]
  okd = okd and d.config == c.key and d.name == c.file
  local sc = G.default(d)
  okd = okd and sc.config == c.key and sc.description:find(c.name, 1, true) == 1 and sc.run.springs == "paper"
end
T.check("the regression defaults are nms.paper.data.CONFIGS", okd)
for _, d in ipairs(G.DEFAULTS) do
  local f = io.open(nms.home .. "/scenes/regress/" .. d.name .. ".lua")
  T.check("scenes/regress/" .. d.name .. ".lua exists and runs configuration " .. d.config,
    f and f:read("a"):find('config = "' .. d.config .. '"', 1, true) ~= nil)
  if f then f:close() end
end

-- 3. a change in nms.paper.data reaches every user (they read it, not a copy)
do
  local k0, l0 = P.SPRINGS.GAS.k_N_per_m, P.SPRINGS.SOL.l0_m
  P.SPRINGS.GAS.k_N_per_m, P.SPRINGS.SOL.l0_m = 61e3, 0.291
  check_all("changed: ")
  T.check("changed: the walker's NMS-1 spring follows", W.configs()[2].muscles.GAS.k == 61e3)
  P.SPRINGS.GAS.k_N_per_m, P.SPRINGS.SOL.l0_m = k0, l0
end

-- 4. no other Lua file of the library writes the springs or a configuration table again
local p = io.popen("cd '" .. nms.home .. "' && ls scripts/*.lua scripts/nms/*.lua scripts/nms/*/*.lua scripts/examples/*.lua")
local files = {}
for line in p:lines() do files[#files + 1] = line end
p:close()
T.check("the library's Lua files are found", #files > 40, tostring(#files))
local found = {}
for _, path in ipairs(files) do
  if path ~= "scripts/nms/paper/data.lua" then
    local f = assert(io.open(nms.home .. "/" .. path))
    local n = 0
    for line in f:lines() do
      n = n + 1
      local code = line:gsub("%-%-.*$", "") -- the code of the line, not its comment
      if code:find("60e3", 1, true) or code:find("200e3", 1, true) or code:find("0%.44%f[^%d]") or code:find("0%.440")
        or code:find("0%.290") or code:find('name = "NMS%-[123]"') or code:find('springs = { "GAS"', 1, true) or code:find('springs = { "SOL"', 1, true) then
        found[#found + 1] = ("%s:%d: %s"):format(path, n, line)
      end
    end
    f:close()
  end
end
T.check("no copy of the paper's springs or configurations outside scripts/nms/paper/data.lua", #found == 0,
  table.concat(found, "\n"))
T.finish()
