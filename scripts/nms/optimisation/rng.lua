-- nms.rng: a seeded, deterministic PRNG in pure Lua 5.4 (xoshiro256**, seeded
-- through splitmix64), for everything in the optimiser that needs chance.
-- math.random is never used: its state cannot be saved, and it is shared.
--
--   local rng = require("nms.optimisation.rng")
--   local r = rng.new(42)        -- seed: any integer (or a float, truncated)
--   r:uniform()                  -- float in [0, 1), 53 random bits
--   r:uniform(a, b)              -- float in [a, b)
--   r:normal()                   -- standard normal (Box-Muller, spare cached)
--   r:int(n)                     -- integer in 1..n, unbiased (rejection)
--   local s = r:state()          -- plain table: {s = {4 ints}, spare = x|nil}
--   local r2 = rng.from_state(s) -- continues exactly where r was
--   r:set_state(s)
--
-- Lua 5.4 integers are 64-bit two's complement with wrapping + and *, and
-- >> is a logical shift, which is exactly what xoshiro needs.
local M = {}
local Rng = {}
Rng.__index = Rng

local function rotl(x, k) return (x << k) | (x >> (64 - k)) end

-- splitmix64: expands one seed into the four state words
local function splitmix(x)
  x = x + 0x9E3779B97F4A7C15
  local z = x
  z = (z ~ (z >> 30)) * 0xBF58476D1CE4E5B9
  z = (z ~ (z >> 27)) * 0x94D049BB133111EB
  return x, z ~ (z >> 31)
end

function M.new(seed)
  seed = seed or 0
  if math.type(seed) ~= "integer" then
    assert(type(seed) == "number" and seed == seed, "rng.new: seed must be a number")
    seed = math.tointeger(seed) or math.floor(seed) // 1 | 0
  end
  local r = setmetatable({ s = {}, spare = nil }, Rng)
  local x = seed
  for i = 1, 4 do
    local z
    x, z = splitmix(x)
    r.s[i] = z
  end
  if r.s[1] | r.s[2] | r.s[3] | r.s[4] == 0 then r.s[1] = 1 end
  return r
end

-- next 64-bit output (xoshiro256**, Blackman & Vigna 2018)
function Rng:next64()
  local s = self.s
  local s0, s1, s2, s3 = s[1], s[2], s[3], s[4]
  local result = rotl(s1 * 5, 7) * 9
  local t = s1 << 17
  s2 = s2 ~ s0
  s3 = s3 ~ s1
  s1 = s1 ~ s2
  s0 = s0 ~ s3
  s2 = s2 ~ t
  s3 = rotl(s3, 45)
  s[1], s[2], s[3], s[4] = s0, s1, s2, s3
  return result
end

local TWO_M53 = 2.0 ^ -53

function Rng:uniform(a, b)
  local u = (self:next64() >> 11) * TWO_M53
  if a then return a + (b - a) * u end
  return u
end

function Rng:int(n)
  assert(math.type(n) == "integer" and n >= 1, "rng:int: n must be a positive integer")
  -- rejection on the top bits: unbiased for any n
  local lim = (0x7FFFFFFFFFFFFFFF // n) * n
  while true do
    local v = self:next64() >> 1
    if v < lim then return v % n + 1 end
  end
end

-- Box-Muller: two normals from two uniforms; the second is kept as the
-- spare, which is part of the state (saved and restored with it).
function Rng:normal()
  local sp = self.spare
  if sp then
    self.spare = nil
    return sp
  end
  local u1 = 1.0 - self:uniform() -- (0, 1]: log is finite
  local u2 = self:uniform()
  local r = math.sqrt(-2.0 * math.log(u1))
  local th = 2.0 * math.pi * u2
  self.spare = r * math.sin(th)
  return r * math.cos(th)
end

function Rng:state()
  return { s = { self.s[1], self.s[2], self.s[3], self.s[4] }, spare = self.spare }
end

function Rng:set_state(st)
  assert(type(st) == "table" and type(st.s) == "table" and #st.s == 4, "rng:set_state: bad state")
  for i = 1, 4 do
    assert(math.type(st.s[i]) == "integer", "rng:set_state: state words must be integers")
    self.s[i] = st.s[i]
  end
  self.spare = st.spare
end

function M.from_state(st)
  local r = setmetatable({ s = {}, spare = nil }, Rng)
  r:set_state(st)
  return r
end

return M
