-- The field lists of docs/SCENES.md (and the render options of docs/API.md)
-- are the reader's field tables: every block "<!-- fields: GROUP -->" ...
-- "<!-- /fields -->" must equal nms.fields.markdown(GROUP), and every group
-- has one block, so the docs cannot drift from the code. -D update=1 rewrites
-- the blocks from the tables.
local T = require("nms.test")

local seen, blocks = {}, 0
local update = tostring(nms.param("update", 0)) == "1"
for _, doc in ipairs({ "docs/SCENES.md", "docs/API.md" }) do
local path = nms.home .. "/" .. doc
local f = assert(io.open(path))
local text = f:read("a")
f:close()

local new = text:gsub("(<!%-%- fields: (%S+) %-%->\n)(.-)(<!%-%- /fields %-%->)", function(open, name, body, close)
  blocks = blocks + 1
  T.check(doc .. ": group " .. name .. " appears once in the docs", not seen[name], name)
  seen[name] = true
  local ok, want = pcall(nms.fields.markdown, name)
  T.check(doc .. ": " .. name .. " is a field group", ok, tostring(want))
  if not ok then return open .. body .. close end
  T.check(doc .. ": the " .. name .. " table equals its field table", body == want,
    "run: build/nms run tests/lua/api/test_fields_doc.lua -D update=1\n--- docs\n" .. body .. "--- table\n" .. want)
  return open .. want .. close
end)
if update and new ~= text then
  local w = assert(io.open(path, "w"))
  w:write(new)
  w:close()
  print("rewrote " .. path)
end
end

local groups = nms.fields.groups()
T.check("the reader has the scene, actuation and gain groups (>= 20)", #groups >= 20, tostring(#groups))
for _, g in ipairs(groups) do
  T.check("the docs list group " .. g, seen[g] == true)
end
T.check("as many blocks as groups", blocks == #groups, blocks .. " blocks, " .. #groups .. " groups")

-- the rows say what the reader does: a few spot checks against loaded values
local rows = {}
for _, r in ipairs(nms.fields.list("ground")) do rows[r.key] = r end
T.check("ground.damping row: default 2000 N s/m, range [0, 1e9]",
  rows.damping.default == 2000 and rows.damping.lo == 0 and rows.damping.hi == 1e9 and rows.damping.unit == "N s/m")
T.check("ground.model row: names geyer, ode; default geyer",
  rows.model.names[1] == "geyer" and rows.model.names[2] == "ode" and rows.model.default == "geyer")
local ok, err = pcall(nms.load, "drop", { ground = { damping = rows.damping.hi * 2 } })
T.check("a value past the row's hi is refused with the row's range",
  not ok and tostring(err):find("ground.damping: must be a number in [0, 1e+09] N s/m (got 2e+09)", 1, true), tostring(err))
ok = pcall(nms.load, "drop", { ground = { damping = rows.damping.hi } })
T.check("the row's hi itself is accepted", ok)

T.finish()
