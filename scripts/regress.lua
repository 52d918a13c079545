-- nms regress [--update] [-j N] [--junit FILE] [-o DIR] [PATH ...]  (any order)
-- Runs regression scenes and says what moved by how much. PATH is a scene
-- file, or a folder whose *.lua files are scenes; no PATH: the shipped
-- scenes/regress/. The scene format is in scripts/nms/run/regression.lua (its
-- header) and docs/REGRESSION.md; a scene of runner = "script" runs its
-- script as a child nms (fork + exec, an argument vector: no shell) and
-- compares the metrics of the summary.json it writes.
--   --update      re-measure and rewrite each scene's expected block: every
--                 finite numeric metric the run reports, tolerances kept
--   -j N          N scenes at once (default: the CPUs; -D workers=N too)
--   --junit FILE  a JUnit XML report: one testsuite per scene, one testcase
--                 per checked value
--   -o DIR        the output root (default out/regress): each scene runs in a
--                 fresh folder of its own inside it
-- Exit codes (for CI): 0 every scene passed (or was pinned), 1 a scene moved
-- outside its bands (and no error), 2 an error (a bad argument, a scene that
-- does not load or has a malformed expected block, a script that failed, a
-- scene that pins nothing or has nothing to pin).
local R = require("nms.paper.run_config")
local G = require("nms.run.regression") -- the regression harness

local USAGE = [[
usage: nms regress [--update] [-j N] [--junit FILE] [-o DIR] [PATH ...]   (any order)
  PATH          a scene file or a folder of them (default: the shipped scenes/regress/)
  --update      pin every finite numeric metric each run reports (tolerances kept)
  -j N          N scenes at once (default: the CPUs)
  --junit FILE  a JUnit XML report (a testsuite per scene, a testcase per value)
  -o DIR        the output root (default out/regress; a fresh folder per scene)
exit 0 all passed, 1 a value moved, 2 an error (docs/REGRESSION.md)]]
local function die(msg)
  io.stderr:write("nms regress: ", msg, "\n")
  os.exit(2)
end

local update, paths, jobs, junit = false, {}, nil, nil
do
  local args, i = nms.args or {}, 1
  while i <= #args do
    local a = args[i]
    if a == "--update" then update = true
    elseif a == "-j" or a:match("^%-j%d") or a:match("^%-%-jobs") then
      local v = a:match("^%-j(%d+)$") or a:match("^%-%-jobs=(.+)$")
      if not v then i = i + 1; v = args[i] end
      jobs = tonumber(v)
      if not (jobs and math.type(jobs) == "integer" and jobs >= 1 and jobs <= 4096) then
        die(("-j needs a number of scenes at once in 1..4096 (got %s)"):format(v and ("'" .. v .. "'") or "nothing"))
      end
    elseif a == "--junit" then
      i = i + 1
      junit = args[i]
      if not junit or junit == "" then die("--junit needs a file name") end
    elseif a:match("^%-%-junit=") then
      junit = a:match("^%-%-junit=(.*)$")
      if junit == "" then die("--junit needs a file name") end
    elseif a == "--help" or a == "-h" then
      print(USAGE)
      os.exit(0)
    elseif a:sub(1, 1) == "-" then
      die(("unknown option '%s'\n%s"):format(a, USAGE))
    else paths[#paths + 1] = a end
    i = i + 1
  end
end
local workers = jobs or nms.param("workers", nil)

local scenes = {}
if #paths == 0 then paths = { nms.home .. "/" .. G.DIR } end
for _, p in ipairs(paths) do
  local kind = nms.core.file_type(p)
  if kind == "dir" then
    local list = G.scenes(p, { update = update })
    if #list == 0 then die(("%s: no *.lua scenes in this folder"):format(p)) end
    for _, sc in ipairs(list) do scenes[#scenes + 1] = sc end
  elseif kind == "file" then
    scenes[#scenes + 1] = G.load(p, { update = update })
  else
    die(("%s: no such scene file or folder"):format(p))
  end
end

-- each scene's label (its name; its file too when names repeat) and its own
-- fresh folder inside the output root (a name made safe, numbered when
-- names repeat, so equal names never share one and none leaves the root)
local count, seen_folder = {}, {}
for _, sc in ipairs(scenes) do count[sc.name] = (count[sc.name] or 0) + 1 end
for _, sc in ipairs(scenes) do
  sc.label = count[sc.name] > 1 and ("%s (%s)"):format(sc.name, sc.path) or sc.name
  local base = G.folder_name(sc.name)
  local folder, k = base, 1
  while seen_folder[folder] do k = k + 1; folder = base .. "-" .. k end
  seen_folder[folder] = true
  sc.out = nms.out_dir .. "/" .. folder
end

-- the pool's limit per scene: the longest run a scene allows, plus a margin
local limit = G.TIMEOUT_S
for _, sc in ipairs(scenes) do limit = math.max(limit, tonumber(sc.timeout_s) or 0) end
nms.mkdir(nms.out_dir)
local t0 = R.now()
local res, errs = nms.parallel.map(function(sc)
  return G.run(sc, sc.out)
end, scenes, { workers = workers, timeout_s = limit + 60, progress = "regress" })

local n_pass, n_moved, n_error = 0, 0, 0
local rows = {}
local function first_line(s) return tostring(s):match("^[^\n]*") end
for i, sc in ipairs(scenes) do
  local r = type(res[i]) == "table" and res[i] or { error = tostring(errs[i]) }
  local row = { name = sc.label, file = sc.path, time = r.wall_s or 0, cases = {} }
  rows[#rows + 1] = row
  local function err(msg, extra)
    n_error = n_error + 1
    row.error = msg .. (extra and ("\n" .. extra) or "")
    print(("ERROR %s: %s"):format(sc.label, msg))
    if extra then print("  " .. extra) end
  end
  if sc.load_error then
    err("does not load: " .. first_line(sc.load_error))
  elseif r.error and not r.state_hash then
    err("did not run: " .. first_line(r.error), r.log and ("log: " .. r.log) or nil)
  elseif update then
    local moved = {}
    if sc.expected then
      for _, c in ipairs(G.compare(sc, r)) do if not c.ok then moved[#moved + 1] = c.line end end
    end
    local ex, why = G.expected(r, sc.expected, sc)
    if not ex then
      err("nothing to pin: " .. why)
    else
      local added, gone = {}, {}
      for _, k in ipairs(nms.sorted_keys(ex.metrics)) do
        if not (sc.expected and sc.expected.metrics and sc.expected.metrics[k]) then added[#added + 1] = ("  + %s = %.5g"):format(k, ex.metrics[k][1]) end
      end
      for _, k in ipairs(nms.sorted_keys(sc.expected and sc.expected.metrics or {})) do
        if not ex.metrics[k] then gone[#gone + 1] = ("  - %s (no longer reported)"):format(k) end
      end
      local keep = {}
      for k, v in pairs(sc) do keep[k] = v end
      keep.expected = ex
      R.write_text(sc.path, G.scene_text(keep))
      local n = #nms.sorted_keys(ex.metrics)
      local word = not sc.expected and "PINNED " or ((#moved + #added + #gone > 0) and "UPDATED" or "same   ")
      print(("%s %s: %d metrics pinned, %s, hash %s%s"):format(word, sc.label, n, R.status(r),
        tostring(r.state_hash), #moved > 0 and (", " .. #moved .. " values moved") or ""))
      for _, l in ipairs(moved) do print("  " .. l) end
      for _, l in ipairs(added) do print(l) end
      for _, l in ipairs(gone) do print(l) end
      row.cases[1] = { name = "update", ok = true }
      n_pass = n_pass + 1
    end
  elseif not sc.expected then
    err(("no expected values: pin them with nms regress --update %s"):format(sc.path))
  else
    local moved = {}
    for _, c in ipairs(G.compare(sc, r)) do
      row.cases[#row.cases + 1] = { name = c.metric, ok = c.ok, message = c.text }
      if not c.ok then moved[#moved + 1] = c.line end
    end
    if #moved == 0 then
      n_pass = n_pass + 1
      print(("ok    %s: %s, %d metrics in their bands, hash %s (%.1f s)"):format(sc.label, R.status(r),
        #nms.sorted_keys(sc.expected.metrics), tostring(r.state_hash), r.wall_s or 0))
    else
      n_moved = n_moved + 1
      print(("MOVED %s: %d of its values:"):format(sc.label, #moved))
      for _, l in ipairs(moved) do print("  " .. l) end
    end
  end
end
local wall = R.now() - t0
print(("regress: %d passed, %d moved, %d errors (%d scenes, %.1f s)%s"):format(n_pass, n_moved, n_error, #scenes,
  wall, n_error > 0 and " -> exit 2" or n_moved > 0 and " -> exit 1" or ""))
if junit then
  local ok, why = pcall(R.write_text, junit, G.junit(rows, wall))
  if not ok then io.stderr:write("nms regress: --junit ", junit, ": ", tostring(why), "\n"); n_error = n_error + 1 end
end
io.stdout:flush()
if n_error > 0 then os.exit(2) end
if n_moved > 0 then os.exit(1) end
