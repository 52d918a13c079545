-- Small files with one job: no C source or header of engine/, engine/sys/,
-- engine/host/, muscles/ or render/ over 800 lines, and no function over 100
-- (counted from the line of its opening brace to that of its closing one).
-- A function is a brace block at file level whose text before the brace ends
-- in ")" and holds no "=" (struct, enum and initialiser blocks do not);
-- comments, strings, character literals and preprocessor lines are blanked
-- first, so a brace in them does not count.
local T = require("nms.test")
local home = nms.home
local MAX_FILE, MAX_FUNC = 800, 100

-- The text with comments, literals and preprocessor lines replaced by spaces
-- (newlines kept, so line numbers stay).
local function blank(src)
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

-- {name, first line, lines} of every function of the blanked text
local function functions(text)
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

T.check("the counter finds a function and its length",
  (function()
    local f = functions(blank('int f(int a) {\n  /* } */ char *s = "}";\n  return a;\n}\nstruct s { int x; };\n'))
    return #f == 1 and f[1].name == "f" and f[1].lines == 4
  end)())

local p = assert(io.popen("cd '" .. home .. "' && find engine muscles render -name '*.[ch]' | sort"))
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
  for _, fn in ipairs(functions(blank(src))) do
    nfunc = nfunc + 1
    if fn.lines > longest_func.lines then longest_func = { name = f .. ":" .. fn.line .. " " .. fn.name, lines = fn.lines } end
    if fn.lines > MAX_FUNC then over[#over + 1] = ("%s:%d %s: %d lines"):format(f, fn.line, fn.name, fn.lines) end
  end
end
p:close()
T.check("the sources were read", nfile > 60 and nfunc > 500, ("%d files, %d functions"):format(nfile, nfunc))
print(("longest file %s (%d lines), longest function %s (%d lines)"):format(longest_file.name,
  longest_file.lines, longest_func.name, longest_func.lines))
T.check(("no file over %d lines, no function over %d"):format(MAX_FILE, MAX_FUNC), #over == 0,
  table.concat(over, "; "))
T.finish()
