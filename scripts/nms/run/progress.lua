-- nms.progress: one progress line with an ETA on a terminal, nothing when
-- stderr is not a terminal (logs, CI, tests). NMS_PROGRESS=1 forces it on,
-- NMS_PROGRESS=0 off.
--   local p = nms.progress.new("sweep", 18)   -- label, total
--   p:tick()            -- one more done (or p:set(done))
--   p:finish()          -- the final line and a newline
-- Lines read "sweep: 7/18 (39 %), 4.1 s, ETA 6.4 s", rewritten in place
-- (carriage return) at most every 0.2 s.
local M = {}

local function now() return nms.parallel.now() end

local on
function M.enabled()
  if on == nil then
    local env = os.getenv("NMS_PROGRESS")
    if env == "1" then on = true
    elseif env == "0" then on = false
    else on = os.execute("test -t 2") == true end
  end
  return on
end
-- for tests: force on or off (nil: decide from the terminal again)
function M.force(v) on = v end

local function secs(t)
  if t >= 90 then return ("%.1f min"):format(t / 60) end
  return ("%.1f s"):format(t)
end

local P = {}
P.__index = P

function M.new(label, total)
  return setmetatable({ label = label, total = total, done = 0, t0 = now(), last = -1, shown = false }, P)
end

function P:line()
  local el = now() - self.t0
  local s = ("%s: %d/%d"):format(self.label, self.done, self.total)
  if self.total > 0 then s = s .. (" (%d %%)"):format(math.floor(100 * self.done / self.total)) end
  s = s .. ", " .. secs(el)
  if self.done > 0 and self.done < self.total then
    s = s .. ", ETA " .. secs(el / self.done * (self.total - self.done))
  end
  return s
end

function P:set(done)
  self.done = done
  if not M.enabled() then return end
  local t = now()
  if t - self.last < 0.2 and done < self.total then return end
  self.last = t
  io.stderr:write("\r" .. self:line() .. "   ")
  io.stderr:flush()
  self.shown = true
end

function P:tick(n) self:set(self.done + (n or 1)) end

function P:finish()
  if M.enabled() and self.shown then
    self.last = -1
    io.stderr:write("\r" .. self:line() .. "   \n")
    io.stderr:flush()
  end
end

-- nms.parallel.map with opts.progress = "label" (or true): a progress line as
-- results arrive (the C map's on_done)
local cmap = nms.parallel.map

-- the C map under this wrapper: an error it raises (a bad option, an
-- interrupt) is raised again at the line that called nms.parallel.map, in
-- its name, not at this file's
local function call(fn, items, o, p)
  local res = table.pack(pcall(cmap, fn, items, o))
  if p then p:finish() end
  if not res[1] then
    local e = res[2]
    if type(e) == "string" then
      e = e:gsub("^[^\n]-:%d+: ", "", 1):gsub("to '[^']*' %(", "to 'nms.parallel.map' (", 1)
    end
    error(e, 3)
  end
  return table.unpack(res, 2, res.n)
end

function M.map(fn, items, opts)
  -- not tail calls: call's error level counts this frame
  if not (opts and opts.progress) then
    local r, e, nf = call(fn, items, opts)
    return r, e, nf
  end
  local o = {}
  for k, v in pairs(opts) do if k ~= "progress" then o[k] = v end end
  local p = M.new(type(opts.progress) == "string" and opts.progress or "parallel map", #items)
  local user = opts.on_done
  o.on_done = function(d, n)
    p:set(d)
    if user then user(d, n) end
  end
  local r, e, nf = call(fn, items, o, p)
  return r, e, nf
end
nms.parallel.map = M.map

return M
