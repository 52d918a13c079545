-- nms.serialize: Lua values <-> Lua source text: the library's one encoder
-- of Lua values (besides JSON). Exact for optimiser checkpoints and the
-- process pool; readable (opts.pretty) for regression scenes and gain sets.
--
--   local ser = require("nms.output.serialize")
--   local text = ser.encode(value)            -- "return { ... }\n"-free body
--   local text = ser.encode(value, {pretty = true, number = "%.17g"})
--   local value = ser.decode(text)            -- loads in an empty env
--   ser.write_file(path, value)               -- the checked writer: temp name, renamed onto path
--   local value, err = ser.read_file(path)    -- nil, err when missing/bad
--
-- Numbers go through string.format("%q"): integers as decimal, floats as
-- hex floats (0x1.999999999999ap-4), inf as 1e9999, nan as (0/0), and
-- math.mininteger as 0x8000000000000000, so every value comes back
-- bit-identical and keeps its integer/float subtype. Table keys are written
-- in sorted order (numbers, then strings, then booleans) so the same value
-- always gives the same text. Only nil, booleans, numbers, strings and
-- acyclic tables of them are accepted.
local M = {}

local fmt = string.format

local function key_rank(k)
  local t = type(k)
  if t == "number" then return 0 elseif t == "string" then return 1 elseif t == "boolean" then return 2 end
  error("serialize: cannot encode a key of type " .. t, 3)
end

local function key_less(a, b)
  local ra, rb = key_rank(a), key_rank(b)
  if ra ~= rb then return ra < rb end
  if ra == 2 then return (not a) and b end
  return a < b
end

local function is_ident(s)
  return type(s) == "string" and s:match("^[%a_][%w_]*$") ~= nil and load("local " .. s) ~= nil
end

local function enc(v, out, depth, seen)
  local t = type(v)
  if t == "number" or t == "string" or t == "boolean" or t == "nil" then
    out[#out + 1] = fmt("%q", v)
    return
  end
  if t ~= "table" then error("serialize: cannot encode a value of type " .. t, 0) end
  if seen[v] then error("serialize: cycle in value", 0) end
  if depth > 100 then error("serialize: nesting deeper than 100", 0) end
  seen[v] = true
  local n = #v
  out[#out + 1] = "{"
  for i = 1, n do
    enc(v[i], out, depth + 1, seen)
    out[#out + 1] = ","
  end
  local keys = {}
  for k in pairs(v) do
    if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
  end
  table.sort(keys, key_less)
  for _, k in ipairs(keys) do
    if is_ident(k) then
      out[#out + 1] = k .. "="
    else
      out[#out + 1] = "["
      enc(k, out, depth + 1, seen)
      out[#out + 1] = "]="
    end
    enc(v[k], out, depth + 1, seen)
    out[#out + 1] = ","
  end
  out[#out + 1] = "}\n"
  seen[v] = nil
end

-- the readable layout (opts.pretty): what a person edits or reviews
-- (regression scenes, gain-set files). Numbers with an integer value print
-- as integers, others with opts.number ("%.17g", which round-trips; the
-- regression scenes use "%.10g"); inf and nan as %q does. A list of at most
-- 80 characters stays on one line; keys are sorted as above, two spaces per
-- level.
local function pretty(v, indent, nfmt, depth, seen)
  local t = type(v)
  if t == "number" then
    if v ~= v or v == math.huge or v == -math.huge then return fmt("%q", v) end
    if v == math.floor(v) and math.abs(v) < 1e15 then return fmt("%d", v) end
    return fmt(nfmt, v)
  elseif t == "string" or t == "boolean" or t == "nil" then
    return fmt("%q", v)
  elseif t ~= "table" then
    error("serialize: cannot encode a value of type " .. t, 0)
  end
  if seen[v] then error("serialize: cycle in value", 0) end
  if depth > 100 then error("serialize: nesting deeper than 100", 0) end
  seen[v] = true
  local inner = indent .. "  "
  local n = #v
  local keys = {}
  for k in pairs(v) do
    if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
  end
  table.sort(keys, key_less)
  local parts = {}
  for i = 1, n do parts[i] = pretty(v[i], inner, nfmt, depth + 1, seen) end
  if n > 0 and #keys == 0 then
    local one = "{ " .. table.concat(parts, ", ") .. " }"
    if #one < 80 then seen[v] = nil; return one end
  end
  for i = 1, n do parts[i] = inner .. parts[i] .. "," end
  for _, k in ipairs(keys) do
    local key = is_ident(k) and k or ("[" .. pretty(k, inner, nfmt, depth + 1, seen) .. "]")
    parts[#parts + 1] = inner .. key .. " = " .. pretty(v[k], inner, nfmt, depth + 1, seen) .. ","
  end
  seen[v] = nil
  if #parts == 0 then return "{}" end
  return "{\n" .. table.concat(parts, "\n") .. "\n" .. indent .. "}"
end

-- M.encode(v) -> compact text, exact (every double bit-identical);
-- M.encode(v, {pretty = true, number = "%.17g"}) -> the readable layout
function M.encode(v, opts)
  if opts and opts.pretty then return pretty(v, opts.indent or "", opts.number or "%.17g", 0, {}) end
  local out = {}
  enc(v, out, 0, {})
  return table.concat(out)
end

-- M.plain(v) -> a deep copy holding only numbers, strings, booleans and
-- tables of them (no json.null, functions or userdata): what encode, JSON and
-- nms.parallel can carry
function M.plain(v)
  local t = type(v)
  if t == "table" then
    local out = {}
    for k, x in pairs(v) do
      local tx = type(x)
      if tx == "table" then out[k] = M.plain(x)
      elseif tx == "number" or tx == "string" or tx == "boolean" then out[k] = x end
    end
    return out
  end
  if t == "number" or t == "string" or t == "boolean" then return v end
  return nil
end

-- The text is data, not a program: before it is loaded, every token outside
-- the string literals must be one the encoder writes (braces, brackets, "=",
-- ",", a sign, a number, true/false/nil, (0/0), or a name followed by "=" as
-- a key). No call, loop, function or field access can get through, so a
-- checkpoint cannot run code or loop forever. Returns nil or why (with the
-- byte offset).
local KEYWORD = { ["true"] = true, ["false"] = true, ["nil"] = true }
local function not_data(text)
  local i, n = 1, #text
  while i <= n do
    local c = text:sub(i, i)
    if c:find("^[%s{}%[%],=]") then
      i = i + 1
    elseif c == '"' then
      -- a %q string: backslash escapes, ends at the next unescaped quote
      local j = i + 1
      while true do
        local a = text:find('[\\"]', j)
        if not a then return ("an unterminated string at byte %d"):format(i) end
        if text:sub(a, a) == "\\" then j = a + 2 else i = a + 1; break end
      end
    elseif c == "-" or c == "+" then
      if text:sub(i, i + 1) == "--" then return ("a comment at byte %d"):format(i) end
      i = i + 1
    elseif c:find("^%d") or (c == "." and text:sub(i + 1, i + 1):find("^%d")) then
      local _, e = text:find("^[%w%.]*", i)
      -- an exponent's sign (1e-5, 0x1p-4) belongs to the number
      while text:sub(e, e):find("^[eEpP]") and text:sub(e + 1, e + 1):find("^[%+%-]") do
        _, e = text:find("^[%w%.]*", e + 2)
      end
      i = e + 1
    elseif text:sub(i, i + 4) == "(0/0)" then
      i = i + 5
    elseif c:find("^[%a_]") then
      local _, e = text:find("^[%w_]*", i)
      local word = text:sub(i, e)
      if not KEYWORD[word] and not text:find("^%s*=[^=]", e + 1) then
        return ("'%s' at byte %d (only data: numbers, strings, true/false/nil, tables)"):format(word, i)
      end
      i = e + 1
    else
      return ("'%s' at byte %d (only data: numbers, strings, true/false/nil, tables)"):format(c, i)
    end
  end
end

function M.decode(text)
  local bad = not_data(text)
  if bad then return nil, "not data: " .. bad end
  local f, err = load("return " .. text, "=serialized", "t", {})
  if not f then return nil, err end
  local ok, v = pcall(f)
  if not ok then return nil, v end
  return v
end

-- writes to path..".tmp.<n>" and renames over path, so a crash never leaves a
-- half-written file under the real name
function M.write_file(path, v)
  local text = "-- nms checkpoint (nms.serialize)\n" .. M.encode(v)
  -- the checked writer (engine/sys/outfile.c): fsync'd, so a checkpoint that
  -- was written survives a crash of the machine, not only of the process
  local ok, err = pcall(nms.core.write_file, path, text)
  if not ok then error("serialize: " .. tostring(err), 2) end
end

function M.read_file(path)
  local f = io.open(path, "rb")
  if not f then return nil, "no such file: " .. path end
  local text = f:read("a")
  f:close()
  text = text:gsub("^%-%-[^\n]*\n", "")
  local v, err = M.decode(text)
  if v == nil then return nil, path .. ": " .. tostring(err) end
  return v
end

return M
