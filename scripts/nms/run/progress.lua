-- nms.progress: one progress line with an ETA on a terminal, nothing when
-- stderr is not a terminal (logs, CI, tests). NMS_PROGRESS=1 forces it on,
-- NMS_PROGRESS=0 off.
--   local p = nms.progress.new("sweep", 18)   -- label, total
--   p:tick()            -- one more done (or p:set(done))
--   p:finish()          -- the final line and a newline
-- Lines read "sweep: 7/18 (39 %), 4.1 s, ETA 6.4 s", rewritten in place
-- (carriage return) at most every 0.2 s. nms.parallel.map's progress option
-- is M.for_map (called by the map, scripts/nms/run/mpi_map.lua).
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

-- A map's progress line (nms.parallel.map's option progress = "label" or
-- true): the options without `progress`, their on_done also moving the line,
-- and the line (to finish when the map returns).
function M.for_map(opts, n)
  local o = {}
  for k, v in pairs(opts) do if k ~= "progress" then o[k] = v end end
  local p = M.new(type(opts.progress) == "string" and opts.progress or "parallel map", n)
  local user = opts.on_done
  o.on_done = function(d, total)
    p:set(d)
    if user then user(d, total) end
  end
  return o, p
end

return M
