-- nms regress [--update] [PATH ...] [-o DIR] [-D workers=N]
-- Runs regression scenes and says what moved by how much. PATH is a scene
-- file, or a folder whose *.lua files are scenes; no PATH: the project's
-- scenes/regress/. The scene format is in scripts/nms/regress.lua
-- (its header); a scene of runner = "script" runs any script
-- (`script` relative to the scene file's folder, or to the project) and
-- compares the metrics of the summary.json it writes.
-- Exit codes (for CI): 0 every scene passed (or was updated), 1 a scene
-- moved outside its bands, 2 an error (a scene that does not load or run,
-- a bad argument).
local E = require("nms.experiments")
local G = require("nms.regress") -- the regression harness
local update, paths = false, {}
for _, a in ipairs(nms.args or {}) do
  if a == "--update" then update = true
  elseif a:sub(1, 1) == "-" then
    io.stderr:write(("nms regress: unknown option '%s' (--update, -o DIR, -D workers=N)\n"):format(a))
    os.exit(2)
  else paths[#paths + 1] = a end
end
local workers = nms.param("workers", nil)

local function is_dir(p) return os.execute("test -d " .. nms.plot.shq(p)) == true end
local function is_file(p) return os.execute("test -f " .. nms.plot.shq(p)) == true end

-- one scene file, loaded as G.scenes does
local function load_scene(path)
  local chunk, err = loadfile(path)
  local ok, sc = false, err
  if chunk then ok, sc = pcall(chunk) end
  local name = path:match("([^/]+)%.lua$") or path
  if not ok or type(sc) ~= "table" then return { name = name, path = path, load_error = tostring(sc) } end
  sc.path, sc.name = path, sc.name or name
  return sc
end

local scenes = {}
if #paths == 0 then paths = { nms.home .. "/" .. G.DIR } end
for _, p in ipairs(paths) do
  if is_dir(p) then
    local list = G.scenes(p)
    if #list == 0 then io.stderr:write(("nms regress: %s: no *.lua scenes in this folder\n"):format(p)); os.exit(2) end
    for _, sc in ipairs(list) do scenes[#scenes + 1] = sc end
  elseif is_file(p) then
    scenes[#scenes + 1] = load_scene(p)
  else
    io.stderr:write(("nms regress: %s: no such scene file or folder\n"):format(p))
    os.exit(2)
  end
end

-- a script scene's script: relative to its own folder first, then the project
for _, sc in ipairs(scenes) do
  if sc.runner == "script" and sc.script and sc.script:sub(1, 1) ~= "/" then
    local here = (sc.path:match("^(.*)/[^/]+$") or ".") .. "/" .. sc.script
    if is_file(here) then sc.script_path = here end
  end
end

nms.mkdir(nms.out_dir)
local t0 = E.now()
local res, errs = nms.parallel.map(function(sc)
  return G.run(sc, nms.out_dir .. "/" .. sc.name)
end, scenes, { workers = workers, timeout_s = 600, progress = "regress" })

local n_pass, n_moved, n_error = 0, 0, 0
for i, sc in ipairs(scenes) do
  local r = type(res[i]) == "table" and res[i] or { error = tostring(errs[i]) }
  if sc.load_error then
    n_error = n_error + 1
    print(("ERROR %s: does not load: %s"):format(sc.name, sc.load_error))
  elseif r.error and not r.state_hash then
    n_error = n_error + 1
    print(("ERROR %s: did not run: %s"):format(sc.name, tostring(r.error):match("^[^\n]*")))
  else
    local moved = {}
    if sc.expected then
      for _, c in ipairs(G.compare(sc, r)) do if not c.ok then moved[#moved + 1] = c.line end end
    end
    if update then
      local old = sc.expected and E.merge(sc.expected, { runner_script = sc.runner == "script" }) or nil
      sc.expected = G.expected(r, old)
      local path = sc.path
      local keep = {}
      for k, v in pairs(sc) do keep[k] = v end
      keep.path, keep.script_path = nil, nil
      E.write_text(path, G.scene_text(keep))
      print(("%s %s: %s (%s, hash %s)"):format(#moved > 0 and "UPDATED" or "same   ", sc.name,
        #moved > 0 and (#moved .. " values rewritten") or "unchanged", E.status(r), tostring(r.state_hash)))
      for _, l in ipairs(moved) do print("  " .. l) end
      n_pass = n_pass + 1
    elseif not sc.expected then
      n_error = n_error + 1
      print(("ERROR %s: no expected values (run nms regress --update %s)"):format(sc.name, sc.path))
    elseif #moved == 0 then
      n_pass = n_pass + 1
      print(("ok    %s: %s, %d values in their bands, hash %s (%.1f s)"):format(sc.name, E.status(r),
        #nms.sorted_keys(sc.expected.metrics or {}), tostring(r.state_hash), r.wall_s or 0))
    else
      n_moved = n_moved + 1
      print(("MOVED %s: %d of its values:"):format(sc.name, #moved))
      for _, l in ipairs(moved) do print("  " .. l) end
    end
  end
end
print(("regress: %d passed, %d moved, %d errors (%d scenes, %.1f s)"):format(n_pass, n_moved, n_error, #scenes,
  E.now() - t0))
io.stdout:flush()
if n_error > 0 then os.exit(2) end
if n_moved > 0 then os.exit(1) end
