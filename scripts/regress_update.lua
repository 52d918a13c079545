-- Re-measures the regression scenes (scenes/regress/*.lua) and rewrites their
-- expected values (walked, every finite metric the run reports, state hash;
-- tolerances are kept) the way nms regress --update does, for when
-- the science changes on purpose. Prints what moved (the lines
-- tests/lua/studies/test_regress.lua would fail on) before writing.
--   build/nms run scripts/regress_update.lua [-D only=nms2] [-D dry=1]
--       [-D gains=NAME (also switches the scenes' gain set)] [-D workers=N]
-- Missing scenes of the four configurations (nms_ref, nms1, nms2, nms3) are
-- created. Scenes of other runners (e.g. robot.lua, runner = "script") are
-- re-measured the same way.
local R = require("nms.paper.run_config")
local G = require("nms.run.regression") -- the regression harness
local only, dry = nms.params.only, nms.param("dry", false)
local gains = nms.params.gains
local dir = nms.home .. "/" .. G.DIR
nms.mkdir(dir)
local scenes = G.scenes(dir, { update = true })
local have = {}
for _, sc in ipairs(scenes) do have[sc.name] = true end
for _, d in ipairs(G.DEFAULTS) do
  if not have[d.name] then
    local sc = G.default(d, gains)
    sc.path = dir .. "/" .. d.name .. ".lua"
    sc.new = true
    scenes[#scenes + 1] = sc
  end
end
table.sort(scenes, function(a, b) return a.name < b.name end)
local todo = {}
for _, sc in ipairs(scenes) do
  if sc.load_error then print(("skip %s: %s"):format(sc.name, sc.load_error))
  elseif not only or only == sc.name then
    if gains and sc.run then sc.run.gains = gains end
    todo[#todo + 1] = sc
  end
end
local t0 = R.now()
local res, errs = nms.parallel.map(function(sc)
  return G.run(sc, nms.out_dir .. "/" .. G.folder_name(sc.name))
end, todo, { workers = nms.params.workers, timeout_s = 600 })
local changed = 0
for i, sc in ipairs(todo) do
  local r = type(res[i]) == "table" and res[i] or { error = tostring(errs[i]) }
  if r.error and not r.state_hash then
    print(("%s: did not run (%s); file left as it is"):format(sc.name, r.error))
  else
    local moved = {}
    if sc.expected then
      for _, c in ipairs(G.compare(sc, r)) do if not c.ok then moved[#moved + 1] = "  " .. c.line end end
    end
    local ex, why = G.expected(r, sc.expected, sc)
    if not ex then
      print(("%s: %s; file left as it is"):format(sc.name, why))
    elseif not sc.expected then
      print(("%s: new scene, %s, hash %s"):format(sc.name, R.status(r), tostring(r.state_hash)))
    elseif #moved == 0 then
      print(("%s: unchanged (%s, hash %s)"):format(sc.name, R.status(r), tostring(r.state_hash)))
    else
      print(("%s: %d changes:"):format(sc.name, #moved))
      for _, l in ipairs(moved) do print(l) end
    end
    -- metrics that appear or disappear
    if ex and sc.expected then
      for _, k in ipairs(nms.sorted_keys(ex.metrics)) do
        if not (sc.expected.metrics or {})[k] then print(("  + %s %s = %.5g"):format(sc.name, k, ex.metrics[k][1])) end
      end
      for _, k in ipairs(nms.sorted_keys(sc.expected.metrics or {})) do
        if not ex.metrics[k] then print(("  - %s %s (no longer measured)"):format(sc.name, k)) end
      end
    end
    if ex and (sc.new or #moved > 0 or not sc.expected) then changed = changed + 1 end
    if ex then sc.expected = ex end
    if ex and not dry then
      local path = sc.path
      sc.path, sc.new = nil, nil
      R.write_text(path, G.scene_text(sc))
    end
  end
end
print(("%s %d of %d scenes in %s (%.1f s)"):format(dry and "would rewrite" or "rewrote", dry and changed or #todo,
  #todo, G.DIR, R.now() - t0))
