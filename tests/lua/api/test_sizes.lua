-- Small files with one job, in C and in Lua: no source file over 800 lines and
-- no function over 100.
--
-- C: every source and header of engine/, engine/sys/, engine/host/, muscles/
-- and render/, a function counted from the line of its opening brace to that
-- of its closing one. A function is a brace block at file level whose text
-- before the brace ends in ")" and holds no "=" (struct, enum and initialiser
-- blocks do not); comments, strings, character literals and preprocessor
-- lines are blanked first, so a brace in them does not count.
--
-- Lua: every .lua file under scripts/ (the library scripts/nms/**, the
-- scenario scripts, scripts/examples/), a function counted from the line of
-- its `function` keyword (`function f(`, `local function f(`, `f = function(`,
-- an anonymous `function(`) to that of its matching `end`; a function nested
-- in another is counted on its own and in its parent's length. Comments
-- (`--`, `--[[ ]]`, `--[==[ ]==]`), short strings with their escapes and long
-- strings (`[[ ]]`, `[=[ ]=]`) are blanked first; then `function`, `if`, `do`
-- and `repeat` open a block and `end` and `until` close one (`while` and
-- `for` open theirs with their `do`). Not a full Lua lexer (no keyword is a
-- field or a label here), but on this tree it gives the first and last line
-- Lua's compiler records for every function (linedefined, lastlinedefined of
-- string.dump, compared when this test was written).
-- scenes/ and tests/ are exempt, as the C tests are: scenes are data (a body
-- table, a gain set) and tests are lists of checks; the rule is about the
-- source a maintainer takes over (both are within it today all the same).
local T = require("nms.test")
local home = nms.home
local MAX_FILE, MAX_FUNC = 800, 100

-- The C text with comments, literals and preprocessor lines replaced by spaces
-- (newlines kept, so line numbers stay).
local function c_blank(src)
  local out, i, n = {}, 1, #src
  local bol = true -- at the start of a line (only spaces so far)
  while i <= n do
    local c = src:sub(i, i)
    local two = src:sub(i, i + 1)
    if bol and c == "#" then
      -- a preprocessor line, with its backslash continuations
      repeat
        local e = src:find("\n", i, true) or n + 1
        local cont = src:sub(e - 1, e - 1) == "\\"
        out[#out + 1] = src:sub(i, e - 1):gsub("[^\n]", " ")
        if e <= n then out[#out + 1] = "\n" end
        i = e + 1
      until not cont or i > n
    elseif two == "/*" then
      local e = src:find("*/", i + 2, true) or n - 1
      out[#out + 1] = src:sub(i, e + 1):gsub("[^\n]", " ")
      i = e + 2
      bol = false
    elseif two == "//" then
      local e = src:find("\n", i, true) or n + 1
      out[#out + 1] = string.rep(" ", e - i)
      i = e
    elseif c == '"' or c == "'" then
      local j = i + 1
      while j <= n and src:sub(j, j) ~= c do j = j + (src:sub(j, j) == "\\" and 2 or 1) end
      out[#out + 1] = c .. src:sub(i + 1, j - 1):gsub("[^\n]", " ") .. c
      i = j + 1
      bol = false
    else
      out[#out + 1] = c
      if c == "\n" then bol = true elseif not c:find("%s") then bol = false end
      i = i + 1
    end
  end
  return table.concat(out)
end

-- {name, first line, lines} of every function of the blanked C text
local function c_functions(text)
  local found, depth, line, head = {}, 0, 1, {}
  local open_line, name
  for i = 1, #text do
    local c = text:sub(i, i)
    if c == "\n" then line = line + 1 end
    if c == "{" then
      if depth == 0 then
        local h = table.concat(head)
        if h:find("%)%s*$") and not h:find("=") then
          open_line = line
          name = h:match("([%w_]+)%s*%b()%s*$") or "?"
        end
        head = {}
      end
      depth = depth + 1
    elseif c == "}" then
      depth = depth - 1
      if depth == 0 and open_line then
        found[#found + 1] = { name = name, line = open_line, lines = line - open_line + 1 }
        open_line = nil
      end
    elseif depth == 0 then
      if c == ";" then head = {} else head[#head + 1] = c end
    end
  end
  return found
end

-- The Lua text with comments and strings replaced by spaces (newlines kept, so
-- line numbers stay).
local function lua_blank(src)
  local out, i, n = {}, 1, #src
  local function spaces(j, k) out[#out + 1] = src:sub(j, k):gsub("[^\n]", " ") end
  -- the end of the long bracket opened at j with level eq ("==" of "[==[")
  local function long_end(j, eq)
    local _, e = src:find("]" .. eq .. "]", j + #eq + 2, true)
    return e or n
  end
  while i <= n do
    local c = src:sub(i, i)
    local eq = src:match("^%[(=*)%[", c == "-" and i + 2 or i)
    if src:sub(i, i + 1) == "--" then
      local e = eq and long_end(i + 2, eq) or (src:find("\n", i, true) or n + 1) - 1
      spaces(i, e)
      i = e + 1
    elseif c == "[" and eq then
      local e = long_end(i, eq)
      spaces(i, e)
      i = e + 1
    elseif c == '"' or c == "'" then
      local j = i + 1
      while j <= n and src:sub(j, j) ~= c and src:sub(j, j) ~= "\n" do
        j = j + (src:sub(j, j) == "\\" and 2 or 1)
      end
      out[#out + 1] = c
      spaces(i + 1, j - 1)
      out[#out + 1] = src:sub(j, j)
      i = j + 1
    else
      -- a run of plain text, up to the next character that may open a comment or a string
      local e = (src:find("[-%[\"']", i + 1) or n + 1) - 1
      out[#out + 1] = src:sub(i, e)
      i = e + 1
    end
  end
  return table.concat(out)
end

local OPENS = { ["function"] = true, ["if"] = true, ["do"] = true, ["repeat"] = true }
local CLOSES = { ["end"] = true, ["until"] = true }

-- The name of the function whose keyword spans s..e of the blanked text:
-- "function a.b:c(" gives a.b:c, "x.y = function(" gives x.y, else "(anonymous)"
local function lua_name(text, s, e)
  return text:match("^%s*([%w_.:]+)%s*%(", e)
    or text:sub(math.max(1, s - 120), s - 1):match("([%w_.]+)%s*=%s*$")
    or "(anonymous)"
end

-- {name, first line, lines} of every function of the blanked Lua text; nil and
-- a message if its blocks do not balance
local function lua_functions(text)
  local found, stack, line, pos = {}, {}, 1, 1
  for s, word, e in text:gmatch("()([%a_][%w_]*)()") do
    local _, nl = text:sub(pos, s - 1):gsub("\n", "")
    line, pos = line + nl, s
    if OPENS[word] then
      stack[#stack + 1] = word == "function" and { name = lua_name(text, s, e), line = line } or false
    elseif CLOSES[word] then
      local top = table.remove(stack)
      if top == nil then return nil, ("line %d: '%s' closes no block"):format(line, word) end
      if top then found[#found + 1] = { name = top.name, line = top.line, lines = line - top.line + 1 } end
    end
  end
  if #stack > 0 then return nil, ("%d blocks not closed"):format(#stack) end
  return found
end

T.check("the C counter finds a function and its length",
  (function()
    local f = c_functions(c_blank('int f(int a) {\n  /* } */ char *s = "}";\n  return a;\n}\nstruct s { int x; };\n'))
    return #f == 1 and f[1].name == "f" and f[1].lines == 4
  end)())

T.check("the Lua counter finds functions and their lengths past comments and strings",
  (function()
    local src = table.concat({
      "local function f(a)  -- end end",           -- 1
      "  local s = 'end' .. \"do \\\" if\" .. [[",    -- 2
      "  function ]] .. [==[ end ]] ]==]",          -- 3
      "  --[[ if do",                               -- 4
      "  end ]] for i = 1, 2 do a = a + i end",     -- 5
      "  M.g = function() repeat until true end",   -- 6
      "  while a do if a then return end end",      -- 7
      "end",                                        -- 8
      "return (function() end)",                    -- 9
    }, "\n")
    local f = lua_functions(lua_blank(src))
    return f and #f == 3 and f[1].name == "M.g" and f[1].line == 6 and f[1].lines == 1
      and f[2].name == "f" and f[2].line == 1 and f[2].lines == 8
      and f[3].name == "(anonymous)" and f[3].line == 9
  end)())

-- Every file that `find` lists under home: its lines and the lengths of its
-- functions against the limits; over collects "file: N lines" and
-- "file:line name: N lines"
local function survey(label, find, count)
  local p = assert(io.popen("cd '" .. home .. "' && " .. find .. " | sort"))
  local nfile, nfunc, over = 0, 0, {}
  local longest_file, longest_func = { lines = 0 }, { lines = 0 }
  for f in p:lines() do
    local fh = assert(io.open(home .. "/" .. f))
    local src = fh:read("a")
    fh:close()
    nfile = nfile + 1
    local _, lines = src:gsub("\n", "")
    if lines > longest_file.lines then longest_file = { name = f, lines = lines } end
    if lines > MAX_FILE then over[#over + 1] = ("%s: %d lines"):format(f, lines) end
    local fns, why = count(src)
    if not fns then over[#over + 1] = ("%s: not counted: %s"):format(f, why) end
    for _, fn in ipairs(fns or {}) do
      nfunc = nfunc + 1
      if fn.lines > longest_func.lines then longest_func = { name = f .. ":" .. fn.line .. " " .. fn.name, lines = fn.lines } end
      if fn.lines > MAX_FUNC then over[#over + 1] = ("%s:%d %s: %d lines"):format(f, fn.line, fn.name, fn.lines) end
    end
  end
  p:close()
  print(("%s: %d files, %d functions; longest file %s (%d lines), longest function %s (%d lines)"):format(
    label, nfile, nfunc, longest_file.name, longest_file.lines, longest_func.name, longest_func.lines))
  return nfile, nfunc, over
end

local nfile, nfunc, over = survey("C", "find engine muscles render -name '*.[ch]'",
  function(src) return c_functions(c_blank(src)) end)
T.check("the C sources were read", nfile > 60 and nfunc > 500, ("%d files, %d functions"):format(nfile, nfunc))
T.check(("no C file over %d lines, no C function over %d"):format(MAX_FILE, MAX_FUNC), #over == 0,
  table.concat(over, "; "))

nfile, nfunc, over = survey("Lua", "find scripts -name '*.lua'",
  function(src) return lua_functions(lua_blank(src)) end)
T.check("the Lua sources were read", nfile > 60 and nfunc > 400, ("%d files, %d functions"):format(nfile, nfunc))
T.check(("no Lua file under scripts/ over %d lines, no Lua function over %d"):format(MAX_FILE, MAX_FUNC),
  #over == 0, table.concat(over, "; "))
T.finish()
