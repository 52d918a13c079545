-- Every code block of docs/API.md runs as written: the blocks are
-- extracted here, each must be a ```lua block, and each runs in its own
-- output folder (nms.out_dir) with its own globals; a documented call that
-- fails, or one of the blocks' asserts that does not hold, is a failure
-- naming the block's line in docs/API.md. The images the file shows exist.
local T = require("nms.test")
local path = nms.home .. "/docs/API.md"
local f = assert(io.open(path))
local text = f:read("a")
f:close()

local blocks, ln, cur = {}, 0, nil
for line in (text .. "\n"):gmatch("([^\n]*)\n") do
  ln = ln + 1
  if cur then
    if line:match("^```%s*$") then blocks[#blocks + 1] = cur; cur = nil
    else cur.code[#cur.code + 1] = line end
  else
    local lang = line:match("^```(%S*)")
    if lang then cur = { line = ln, lang = lang, code = {} } end
  end
end
T.check("docs/API.md: every fence is closed", cur == nil, cur and ("open at line " .. cur.line))
T.check("docs/API.md has its examples (>= 8 code blocks)", #blocks >= 8, #blocks)
local base = nms.out_dir
local saved = nms.out_dir
for k, b in ipairs(blocks) do
  local where = ("docs/API.md:%d"):format(b.line)
  T.check(where .. ": a ```lua block (every block runs)", b.lang == "lua", b.lang)
  if b.lang == "lua" then
    local dir = ("%s/block_%02d_line_%d"):format(base, k, b.line)
    nms.mkdir(dir)
    nms.out_dir = dir
    local env = setmetatable({}, { __index = _G })
    local chunk, err = load(table.concat(b.code, "\n"), "=" .. where, "t", env)
    local ok, e = false, err
    if chunk then ok, e = pcall(chunk) end
    nms.out_dir = saved
    T.check(where .. ": runs and its asserts hold", ok, tostring(e))
  end
end
-- the images it shows
local missing = {}
for img in text:gmatch("!%[[^%]]*%]%(([^)]+)%)") do
  local p = io.open(nms.home .. "/docs/" .. img, "rb")
  if p then p:close() else missing[#missing + 1] = img end
end
T.check("docs/API.md: every image it shows exists in docs/", #missing == 0, table.concat(missing, ", "))
T.finish()
