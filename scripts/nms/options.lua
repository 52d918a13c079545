-- nms.options: the one check of a function's option table, and the one
-- format of its errors:
--
--   <caller's file>:<line>: <function>: option '<key>' must be <what> (got <value>)
--   walk.lua:12: nms.parallel.map: option 'workers' must be an integer in [1, 4096] (got -1)
--
-- The line is the user's: the first function on the stack outside the
-- library (scripts/nms/), however deep inside it the check runs, so a
-- library module that passes a user's options on is not blamed.
--
--   local O = require("nms.options")
--   opts = O.table("nms.walker.run", opts)             -- nil -> {}; not a table: an error
--   O.integer("nms.parallel.map", opts, "workers", 1, 4096)
--   O.number("nms.render.record", opts, "every_ms", 0)    -- a number > 0
--   O.choice("nms.walker.run", opts, "timeseries", { "csv", "npy" })
--   O.kind("nms.parallel.map", opts, "on_done", "function", "a function(done, n)")
--   O.fail("nms.plot.cycles", "runs[2].side", 'must be "l" or "r"', side)   -- any other rule
-- Each check passes when the option is absent (nil) unless it is
-- O.required's; each returns the value.
local M = {}

-- a library file: its chunk name is a file under <nms.home>/scripts/nms/
-- (or scripts/nms/ relative, as tests that put scripts/?.lua on
-- package.path load it)
local LIB = "@" .. ((rawget(_G, "nms") and nms.home) or ".") .. "/scripts/nms/"
local function in_library(source)
  return source:sub(1, #LIB) == LIB or source:sub(1, 13) == "@scripts/nms/"
end

-- The level, as error() counts it in the function that calls user_level
-- (M.fail, M.table), of the first Lua function outside the library (0 when
-- there is none: no position). debug.getinfo counts one more: 1 is
-- user_level itself.
local function user_level()
  local level = 3
  while true do
    local info = debug.getinfo(level, "S")
    if not info then return 0 end
    if info.what ~= "C" and not in_library(info.source) then return level - 1 end
    level = level + 1
  end
end

-- how a bad value is shown: strings quoted, other types named
function M.show(v)
  if type(v) == "string" then return ("%q"):format(v) end
  if v == nil or type(v) == "number" or type(v) == "boolean" then return tostring(v) end
  return "a " .. type(v)
end

-- raises "<fn>: option '<key>' <must> (got <v>)" at the user's line
function M.fail(fn, key, must, v)
  error(("%s: option '%s' %s (got %s)"):format(fn, key, must, M.show(v)), user_level())
end

-- the option table itself: nil is {} (unless required), anything else but
-- a table an error
function M.table(fn, opts, required)
  if opts == nil and not required then return {} end
  if type(opts) ~= "table" then
    error(("%s: options must be a table (got %s)"):format(fn, M.show(opts)), user_level())
  end
  return opts
end

-- an integer (math.type) in [lo, hi] (either bound may be nil)
function M.integer(fn, opts, key, lo, hi)
  local v = opts[key]
  if v ~= nil and not (math.type(v) == "integer" and (not lo or v >= lo) and (not hi or v <= hi)) then
    local range = lo and hi and (" in [%d, %d]"):format(lo, hi) or lo and (" >= %d"):format(lo)
      or hi and (" <= %d"):format(hi) or ""
    M.fail(fn, key, "must be an integer" .. range, v)
  end
  return v
end

-- a number (or a string that reads as one, as Lua's C API takes it), not
-- NaN, and > lo when lo is given
function M.number(fn, opts, key, lo)
  local v = opts[key]
  local x = tonumber(v)
  if v ~= nil and not (x and x == x and (not lo or x > lo)) then
    M.fail(fn, key, "must be a number" .. (lo and (" > %s"):format(lo) or ""), v)
  end
  return v
end

-- one of the names
function M.choice(fn, opts, key, names)
  local v = opts[key]
  if v == nil then return v end
  for _, n in ipairs(names) do if v == n then return v end end
  local q = {}
  for i, n in ipairs(names) do q[i] = ("%q"):format(n) end
  local list = #q == 1 and q[1] or table.concat(q, ", ", 1, #q - 1) .. " or " .. q[#q]
  M.fail(fn, key, "must be " .. list, v)
end

-- a value of a Lua type ("function", "table", "string", ...); what: how the docs call it
function M.kind(fn, opts, key, ty, what)
  local v = opts[key]
  if v ~= nil and type(v) ~= ty then M.fail(fn, key, "must be " .. (what or ("a " .. ty)), v) end
  return v
end

-- present (not nil)
function M.required(fn, opts, key, what)
  local v = opts[key]
  if v == nil then M.fail(fn, key, "must be given" .. (what and (": " .. what) or ""), v) end
  return v
end

return M
