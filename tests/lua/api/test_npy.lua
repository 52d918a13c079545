-- The binary recording (sim:record{file = "x.npy"}, sim:write_timeseries
-- with a .npy path; engine/recorder.h): a NumPy format 1.0 file whose header
-- parses (read here by a small reader of our own, written from the format's
-- specification, numpy.org/doc/stable/reference/generated/numpy.lib.format.html)
-- and whose values are the recorded doubles bit for bit, the CSV's numbers
-- when written with "%.10g", and the column names beside it.
local T = require("nms.test")

local dir = nms.out_dir
local function slurp(path) return assert(nms.read_file(path)) end

-- the reader: magic, version, header length, the dict as a Python literal
local function read_npy(path)
  local b = slurp(path)
  assert(b:sub(1, 6) == "\x93NUMPY", path .. ": no NumPy magic")
  local major, minor, hl = string.unpack("<BBI2", b, 7)
  local header = b:sub(11, 10 + hl)
  local descr = header:match("'descr'%s*:%s*'([^']*)'")
  local fortran = header:match("'fortran_order'%s*:%s*(%a+)")
  local r, c = header:match("'shape'%s*:%s*%(%s*(%d+)%s*,%s*(%d+)%s*%)")
  local rows, cols = tonumber(r), tonumber(c)
  local data = {}
  local off = 11 + hl
  for i = 1, (rows or 0) * (cols or 0) do
    data[i], off = string.unpack("<d", b, off)
  end
  return { major = major, minor = minor, header_len = hl, header = header, descr = descr,
    fortran = fortran, rows = rows, cols = cols, data = data, size = #b, data_off = 10 + hl } -- 0-based
end

local function split(line)
  local t = {}
  for f in (line .. ","):gmatch("([^,]*),") do t[#t + 1] = f end
  return t
end

-- a short walk recorded three ways: streamed to .npy, written from the
-- spill to .npy and to .csv after the run
local sim = nms.walker.build({})
sim:record({ every = 8, file = dir .. "/stream.npy", channels = { huge = function() return 1e300 end,
  tiny = function() return -5e-324 end } })
sim:run(0.3)
sim:write_timeseries(dir .. "/after.npy")
sim:write_timeseries(dir .. "/after.csv")
sim:write_timeseries(dir .. "/stream.npy") -- the streamed file: commits it
local cols, series = sim:columns(), sim:series()
local nrow = #series[cols[1]]

for _, name in ipairs({ "stream", "after" }) do
  local a = read_npy(dir .. "/" .. name .. ".npy")
  T.check(name .. ": version 1.0", a.major == 1 and a.minor == 0, ("%s.%s"):format(a.major, a.minor))
  T.check(name .. ": header padded to 64 bytes and ended by a newline",
    a.data_off % 64 == 0 and a.header:sub(-1) == "\n", ("data at %d"):format(a.data_off))
  T.check(name .. ": descr '<f8', fortran_order False", a.descr == "<f8" and a.fortran == "False",
    a.header)
  T.check(name .. ": shape (rows, cols) of the recording", a.rows == nrow and a.cols == #cols,
    ("(%s, %s) for (%d, %d)"):format(a.rows, a.cols, nrow, #cols))
  T.check(name .. ": size = header + 8 rows cols", a.size == a.data_off + 8 * nrow * #cols,
    ("%d bytes"):format(a.size))
  local diff
  for r = 1, nrow do
    for c = 1, #cols do
      local v = a.data[(r - 1) * #cols + c]
      if string.pack("<d", v) ~= string.pack("<d", series[cols[c]][r]) then
        diff = diff or ("row %d %s: %.17g, recorded %.17g"):format(r, cols[c], v, series[cols[c]][r])
      end
    end
  end
  T.check(name .. ": every value the recorded double, bit for bit", diff == nil, diff)
  local names = split((slurp(dir .. "/" .. name .. ".columns.csv"):gsub("\n$", "")))
  T.check(name .. ": the sidecar names the columns in order", #names == #cols and names[1] == "t_s" and
    names[#names] == cols[#cols] and table.concat(names, ",") == table.concat(cols, ","), names[1])
end

-- the CSV's text is "%.10g" of the .npy's values
local a = read_npy(dir .. "/after.npy")
local lines = {}
for l in slurp(dir .. "/after.csv"):gmatch("([^\n]*)\n") do lines[#lines + 1] = l end
T.check("csv: header + one line a row", #lines == nrow + 1, #lines)
T.check("csv: its header is the sidecar's line", lines[1] .. "\n" == slurp(dir .. "/after.columns.csv"))
local diff, n = nil, 0
for r = 1, nrow do
  local f = split(lines[r + 1])
  for c = 1, #cols do
    n = n + 1
    local want = ("%.10g"):format(a.data[(r - 1) * #cols + c])
    if f[c] ~= want then diff = diff or ("row %d %s: csv '%s', %%.10g of npy '%s'"):format(r, cols[c], f[c], want) end
  end
end
T.check(("csv: all %d numbers are %%.10g of the npy's"):format(n), diff == nil and n > 10000, diff)
T.check("the channels' extreme values went through (1e+300, -4.940656458e-324)",
  lines[2]:find(",1e%+300,") and lines[2]:find("%-4%.940656458e%-324"), lines[2]:sub(-60))
sim:write_timeseries(dir .. "/UPPER.NPY")
T.check("a .NPY path (any case) is binary too", slurp(dir .. "/UPPER.NPY"):sub(1, 6) == "\x93NUMPY" and
  read_npy(dir .. "/UPPER.NPY").rows == nrow)

-- nms.walker.run{timeseries = "npy"} (nms_ref.lua -D timeseries=npy): the
-- .npy and its names, no CSV text
local wdir = dir .. "/walk"
local _, wsim = nms.walker.run({ duration = 0.2, out = wdir, timeseries = "npy", report = false })
local w = read_npy(wdir .. "/timeseries.npy")
T.check("walker.run timeseries=npy: timeseries.npy with every row", w.rows == #wsim:series().t_s and
  w.cols == #wsim:columns(), ("%s x %s"):format(w.rows, w.cols))
T.check("walker.run timeseries=npy: no timeseries.csv", io.open(wdir .. "/timeseries.csv") == nil)
local ok, err = pcall(nms.walker.run, { duration = 0.01, out = dir .. "/bad", timeseries = "hdf5" })
T.check("walker.run timeseries=hdf5 is an error naming the choices", not ok and
  tostring(err):find('must be "csv" or "npy"', 1, true), tostring(err))
T.finish()
