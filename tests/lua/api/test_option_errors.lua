-- One error format for a bad option table (scripts/nms/options.lua):
--   <caller's file>:<line>: <function>: option '<key>' must be <what> (got <value>)
-- Each case calls a library function with one bad option and expects that
-- exact message, the line being the one of the call here, however deep in
-- the library the check runs. Also: a module's old name (before the library
-- was grouped into folders) names its new one, and no module of the library
-- shares its file name with another Lua file of scripts/ or scenes/.
local T = require("nms.test")
local SRC = debug.getinfo(1, "S").short_src

-- fn is defined on one line and calls the library on that line
local function case(label, want, fn)
  local line = debug.getinfo(fn, "S").linedefined
  local ok, err = pcall(fn)
  local exp = ("%s:%d: %s"):format(SRC, line, want)
  T.check(label, not ok and err == exp, ("expected\n  %s\ngot\n  %s"):format(exp, tostring(err)))
end
local function id(x) return x end

case("nms.parallel.map: workers", "nms.parallel.map: option 'workers' must be an integer in [1, 4096] (got -1)",
  function() nms.parallel.map(id, { 1 }, { workers = -1 }) end)
case("nms.parallel.map: a string for workers is shown quoted",
  "nms.parallel.map: option 'workers' must be an integer in [1, 4096] (got \"2\")",
  function() nms.parallel.map(id, { 1 }, { workers = "2" }) end)
case("nms.parallel.map: on_done", "nms.parallel.map: option 'on_done' must be a function(done, n) (got a table)",
  function() nms.parallel.map(id, { 1 }, { on_done = {} }) end)
case("nms.parallel.map: backend", "nms.parallel.map: option 'backend' must be \"fork\" or \"mpi\" (got \"threads\")",
  function() nms.parallel.map(id, { 1 }, { backend = "threads" }) end)
case("nms.parallel.map: the options themselves", "nms.parallel.map: options must be a table (got 5)",
  function() nms.parallel.map(id, { 1 }, 5) end)
case("nms.walker.run: timeseries", "nms.walker.run: option 'timeseries' must be \"csv\" or \"npy\" (got \"hdf5\")",
  function() nms.walker.run({ duration = 0.01, out = nms.out_dir .. "/w", timeseries = "hdf5", report = false }) end)
case("nms.optimize: generations (checked deep inside the optimiser)",
  "nms.optimize: option 'generations' must be an integer >= 1 (got -1)",
  function() nms.optimize({ cost = id, params = { { name = "a", lo = 0, hi = 1 } }, generations = -1, log = false }) end)
case("nms.optimize: a parameter's field", "nms.optimize: option 'params[1].x0' must lie in [lo, hi] = [0, 1] (a) (got 2)",
  function() nms.optimize({ cost = id, params = { { name = "a", lo = 0, hi = 1, x0 = 2 } }, log = false }) end)
case("nms.cost.evaluate: metab_norm", "nms.cost.evaluate: option 'metab_norm' must be \"cot\", \"W_per_kg\" or \"W\" (got \"J\")",
  function() nms.cost.evaluate({ t_s = { 0, 1 } }, { metab_norm = "J" }) end)
case("nms.gait.stride: side", "nms.gait.stride: option 'side' must be \"l\" or \"r\" (got \"left\")",
  function() nms.gait.stride({}, { side = "left" }) end)
case("nms.plot.lines: a missing option", "nms.plot.lines: option 'csv' must be given (got nil)",
  function() nms.plot.lines({ out = nms.out_dir .. "/x.png" }) end)
case("nms.paper.springs.springs: the source", "nms.paper.springs.springs: option 'springs' must be \"paper\" or \"fit\" (got \"bogus\")",
  function() require("nms.paper.springs").springs({ springs = "bogus" }) end)
case("nms.output.report.write: summary", "nms.output.report.write: option 'summary' must be a table (got \"x\")",
  function() require("nms.output.report").write(nms.out_dir, { summary = "x" }) end)

-- the helper itself: a check called through a library frame blames the first frame outside it
local O = require("nms.options")
case("nms.options: an absent option passes, a present one is checked",
  "f: option 'n' must be an integer >= 2 (got 1)",
  function() O.integer("f", { m = 1 }, "m", 1); O.integer("f", {}, "n", 2); O.integer("f", { n = 1 }, "n", 2) end)

-- the modules' old names: require names the new one, at the line of the require
case("require of an old module name names the new one",
  "module 'nms.gait' is now nms.analysis.gait (docs/CONVENTIONS.md, \"The Lua library\")",
  function() require("nms.gait") end)

-- every module's file name is its own: none repeats a script's, a scene's or another module's
local p = assert(io.popen("cd '" .. nms.home .. "' && find scripts scenes -name '*.lua' | sort"))
local where, clash, nlib = {}, {}, 0
for path in p:lines() do
  local base = path:match("([^/]+)%.lua$")
  where[base] = where[base] or {}
  table.insert(where[base], path)
end
p:close()
for base, paths in pairs(where) do
  local lib = false
  for _, path in ipairs(paths) do if path:find("^scripts/nms/") then lib = true end end
  if lib then
    nlib = nlib + 1
    if #paths > 1 then clash[#clash + 1] = table.concat(paths, " ~ ") end
  end
end
table.sort(clash)
T.check("the library's modules are found", nlib > 25, tostring(nlib))
T.check("no library module shares its file name with another Lua file of scripts/ or scenes/", #clash == 0,
  table.concat(clash, "\n"))
T.finish()
