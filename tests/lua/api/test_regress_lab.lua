-- Regression scenes as a lab uses them in CI (docs/REGRESSION.md): nms is
-- installed into a temporary prefix (make install PREFIX=..., and once with
-- DESTDIR), and from a folder outside the repository (its name has a space)
-- the installed nms pins a new scene's own metrics with --update, passes,
-- fails with exit 1 when an own metric moves and with exit 2 when the script
-- errors (showing the error), runs no command from a run value with ";" or
-- spaces, takes -o before or after the paths, writes JUnit XML naming each
-- scene; the reproducers of a stale summary.json, equal scene names, a name
-- that climbs out of the output root, malformed expected blocks and a
-- missing script give their clear result. The installed nms also runs the
-- shipped script scene (robot.lua, its script found in share/nms), help()
-- and the examples.
local T = require("nms.test")
local built = T.bin()
local function shq(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end
local function exists(p) return nms.core.file_type(p) ~= nil end
local read = nms.read_file

-- a temporary root outside the repository: prefix/ and "lab dir/"
local _, tmp = T.sh("mktemp -d /tmp/nms_regress_lab.XXXXXX")
tmp = tmp:gsub("%s+$", "")
local prefix, lab = tmp .. "/prefix", tmp .. "/lab dir"
T.check("a temporary root outside the repository", tmp:find("^/tmp/nms_regress_lab") and nms.home:sub(1, 5) ~= "/tmp/", tmp)

-- make install PREFIX=... with the binary under test (its build folder: no rebuild)
local build_dir = built:match("^(.*)/[^/]+$")
local rc, out = T.sh(("make -s --no-print-directory -C %s install PREFIX=%s BUILD=%s"):format(shq(nms.home),
  shq(prefix), shq(build_dir)))
T.check("make install PREFIX=<tmp>: exit 0", rc == 0, out)
local nmsx = prefix .. "/bin/nms"
local share = prefix .. "/share/nms"
for _, p in ipairs({ nmsx, share .. "/scripts/nms/init.lua", share .. "/scripts/regress.lua",
  share .. "/scripts/examples/regress_short_walk.lua", share .. "/scenes/human.lua", share .. "/scenes/gains/seed_ref.lua",
  share .. "/scenes/regress/robot.lua", share .. "/data/gait", share .. "/docs/API.md", share .. "/docs/REGRESSION.md" }) do
  T.check("installed: " .. p:sub(#prefix + 2), exists(p))
end
T.check("installed: no build/ in share/nms (the binary is bin/nms)", not exists(share .. "/build"))

-- the installed nms, run from the lab folder with no NMS_HOME
nms.mkdir(lab .. "/scenes")
nms.mkdir(lab .. "/scripts")
local function inst(args) return T.sh(("cd %s && env -u NMS_HOME %s %s"):format(shq(lab), shq(nmsx), args)) end
local function regress(args) return inst("regress " .. args) end

nms.write_file(lab .. "/where.lua", 'print("home=" .. nms.home); print("exe=" .. nms.exe)\n')
rc, out = inst("run where.lua -o out/where")
local _, real_share = T.sh("realpath " .. shq(share))
T.check("installed nms: its home is share/nms, its exe bin/nms", rc == 0
  and out:find("home=" .. real_share:gsub("%s+$", ""), 1, true) ~= nil and out:find("exe=", 1, true) ~= nil, out)
rc, out = T.sh(("printf 'help(nms.load)\\n' | (cd %s && env -u NMS_HOME %s -i)"):format(shq(lab), shq(nmsx)))
T.check("installed nms: help(fn) prints docs/API.md's entry", rc == 0 and out:find("nms.load(scene, overrides)", 1, true) ~= nil, out)
rc, out = inst(("run %s/scripts/examples/export_opensim.lua -D duration=0.3 -o out/export"):format(shq(share)))
T.check("installed nms: an example runs (export_opensim: 11 coordinate columns, pelvis and lumbar included)", rc == 0 and out:find("rows x 11 columns", 1, true) ~= nil, out)
-- (the shipped scenes pin the release build's state hashes: NMS_QUICK, the
-- sanitizer build of check-asan, only checks that they run)
local quick = os.getenv("NMS_QUICK") ~= nil
rc, out = regress(shq(share .. "/scripts/examples/regress_scenes") .. " -o out/example")
T.check("installed nms: the example regression scene holds", (rc == 0 and out:find("ok    short_walk", 1, true) ~= nil)
  or (quick and out:find("short_walk", 1, true) ~= nil and not out:find("ERROR", 1, true)), out)
rc, out = regress(shq(share .. "/scenes/regress/robot.lua") .. " -o out/robot")
T.check("installed nms: the shipped script scene (robot.lua, its script in share/nms) holds", (rc == 0
  and out:find("ok    robot", 1, true) ~= nil) or (quick and out:find("robot", 1, true) ~= nil and not out:find("ERROR", 1, true)), out)

-- DESTDIR staging: the staged binary finds the staged share/nms
rc, out = T.sh(("make -s --no-print-directory -C %s install DESTDIR=%s PREFIX=/opt/nms BUILD=%s"):format(shq(nms.home),
  shq(tmp .. "/stage"), shq(build_dir)))
local staged = tmp .. "/stage/opt/nms"
local rc2, out2 = T.sh(("cd %s && env -u NMS_HOME %s run where.lua -o out/where2"):format(shq(lab), shq(staged .. "/bin/nms")))
T.check("make install DESTDIR=<tmp>: the staged nms finds its staged home", rc == 0 and rc2 == 0
  and out2:find("home=" .. tmp .. "/stage/opt/nms/share/nms", 1, true) ~= nil, out .. out2)

-- ------------------------------------------------------------ the lab's own scene
-- the script: a short NMS-ref walk; own_a and own_b its own metrics; the
-- run's values echoed into summary.json
local function script(body_a, fail)
  return ([[
local sim = nms.walker.build({})
local x0 = sim:segment("hat").x
sim:run(nms.param("duration", 0.3))
local tag, note, c = nms.param("tag", ""), nms.param("note", ""), nms.param("c", 0)
%s
nms.write_outputs(sim, { metrics = { own_a = %s, own_b = sim:segment("hat").vx, own_c = c },
  tag = tag, note = note })
]]):format(fail or "", body_a)
end
local walk_script = lab .. "/scripts/walk.lua"
nms.write_file(walk_script, script("sim:segment('hat').x - x0"))
local scene_src = [[
return {
  name = "walk",
  description = "the lab's short walk",
  runner = "script",
  script = "../scripts/walk.lua",
  run = { duration = 0.3 },
  tolerances = { own_b = 0.1 },
}
]]
local scene = lab .. "/scenes/walk.lua"
nms.write_file(scene, scene_src)

rc, out = regress("scenes -o out/r")
T.check("a scene with no expected block: exit 2, says how to pin it", rc == 2
  and out:find("ERROR walk: no expected values: pin them with nms regress --update", 1, true) ~= nil, out)

-- --update with the options before the path (-o first)
rc, out = regress("-o out/r --update -j 2 scenes")
local pinned = dofile(scene)
T.check("--update (-o before the path): exit 0, PINNED with its own metrics", rc == 0
  and out:find("PINNED  walk: 3 metrics pinned", 1, true) ~= nil, out)
local m = pinned.expected and pinned.expected.metrics or {}
local s1 = nms.read_json(lab .. "/out/r/walk/summary.json")
T.check("--update pinned own_a, own_b, own_c with the run's values", m.own_a and m.own_b and m.own_c
  and math.abs(m.own_a[1] - s1.metrics.own_a) <= 1e-9 * math.abs(s1.metrics.own_a)
  and math.abs(m.own_b[1] - s1.metrics.own_b) <= 1e-9 * math.abs(s1.metrics.own_b) and m.own_c[1] == 0,
  nms.json.encode(m))
T.check("... and what the summary reports at its top level (n_steps not, it has none)", m.n_steps == nil and m.sim_time_s == nil)
T.check("... the default tolerance 2 %, the scene's override 10 % for own_b", m.own_a and m.own_a[2] == 0.02
  and m.own_b and m.own_b[2] == 0.1)
T.check("... the state hash and walked", pinned.expected and pinned.expected.state_hash == s1.state_hash
  and pinned.expected.walked == true)
local text = read(scene)
T.check("the file: a header naming the command", text:find("^%-%- Regression scene walk: the lab's short walk\n%-%- Pinned by `nms regress %-%-update`") ~= nil, text)
T.check("the file: no project-only paths, no path of this machine", not text:find("regress_update", 1, true)
  and not text:find("tests/lua", 1, true) and not text:find("scripts/nms", 1, true) and not text:find(tmp, 1, true)
  and not text:find(nms.home, 1, true), text)
local lines = {}
for l in text:gmatch("[^\n]+") do if l:find("^      own_") then lines[#lines + 1] = l end end
T.check("the file: one metric a line, sorted", #lines == 3 and lines[1]:find("^      own_a = { [%d%.e%-]+, 0%.02 },$")
  and lines[2]:find("^      own_b = ") and lines[3] == "      own_c = { 0, 0.02 },", table.concat(lines, "\n"))
T.check("the file keeps its own fields", pinned.tolerances and pinned.tolerances.own_b == 0.1
  and pinned.script == "../scripts/walk.lua" and pinned.run.duration == 0.3)
local before = text
rc, out = regress("--update scenes -o out/r")
T.check("a second --update of an unchanged run: same, the file byte for byte", rc == 0
  and out:find("same    walk", 1, true) ~= nil and read(scene) == before, out)

-- it passes (-o after the path)
rc, out = regress("scenes -o out/r2")
T.check("pinned, it passes (-o after the path): exit 0", rc == 0
  and out:find("ok    walk: walked 0.3 s, 3 metrics in their bands", 1, true) ~= nil, out)
T.check("... a summary line", out:find("regress: 1 passed, 0 moved, 0 errors (1 scenes,", 1, true) ~= nil, out)
T.check("... in the -o folder given after the path", exists(lab .. "/out/r2/walk/summary.json"))

-- an own metric moves: exit 1, what moved by how much (the state hash is the same)
nms.write_file(walk_script, script("(sim:segment('hat').x - x0) * 1.1"))
rc, out = regress("scenes -o out/r --junit junit_moved.xml")
local want = ("FAIL walk own_a: %.5g -> %.5g (+10.0 %%, band 2 %%)"):format(m.own_a[1], m.own_a[1] * 1.1)
T.check("an own metric moved: exit 1", rc == 1, out)
T.check("... says what moved by how much", out:find(want, 1, true) ~= nil, want .. "\n" .. out)
T.check("... only that value (the hash held)", out:find("MOVED walk: 1 of its values", 1, true) ~= nil, out)
T.check("... the summary line counts it", out:find("regress: 0 passed, 1 moved, 0 errors", 1, true) ~= nil, out)
local xml = read(lab .. "/junit_moved.xml") or ""
T.check("JUnit: the moved metric is a failure of testcase walk/own_a", xml:find(
  '<testcase classname="walk" name="own_a" time="0">\n      <failure message="walk own_a: ', 1, true) ~= nil, xml)
T.check("JUnit: the metrics that held pass", xml:find('<testcase classname="walk" name="own_b" time="0"/>', 1, true) ~= nil
  and xml:find('<testcase classname="walk" name="state_hash" time="0"/>', 1, true) ~= nil, xml)
T.check("JUnit: counts", xml:find('<testsuites name="nms regress" tests="5" failures="1" errors="0"', 1, true) ~= nil, xml)

-- the script errors: exit 2 and the error on the screen, never the old summary
T.check("(a summary.json of the last run is in the scene's folder)", exists(lab .. "/out/r/walk/summary.json"))
nms.write_file(walk_script, script("0", 'error("broken: <x> & \\"y\\"")'))
rc, out = regress("scenes -o out/r --junit junit_err.xml")
T.check("a script that fails: exit 2, ERROR, not ok from the stale summary.json", rc == 2
  and out:find("ERROR walk: did not run: script ../scripts/walk.lua: exited with status 1", 1, true) ~= nil
  and not out:find("ok    walk", 1, true), out)
T.check("... its first error line on the screen", out:find('walk.lua:5: broken: <x> & "y"', 1, true) ~= nil, out)
T.check("... and where the log is", out:find("log: out/r/walk/log.txt", 1, true) ~= nil, out)
T.check("... the old summary.json is gone (a fresh folder)", not exists(lab .. "/out/r/walk/summary.json"))
xml = read(lab .. "/junit_err.xml") or ""
T.check("JUnit: an error element, escaped", xml:find('<testcase classname="walk" name="run"', 1, true) ~= nil
  and xml:find('broken: &lt;x&gt; &amp; &quot;y&quot;', 1, true) ~= nil and not xml:find('<x>', 1, true), xml)

-- a script that exits 0 without writing its summary
nms.write_file(walk_script, "print('no outputs', nms.param('duration', 0))\n")
rc, out = regress("scenes -o out/r")
T.check("a script that writes no summary.json: exit 2, says so", rc == 2
  and out:find("exited 0 but wrote no summary.json", 1, true) ~= nil, out)

-- nothing to pin: an error, the file left alone
nms.write_file(walk_script, "local sim = nms.walker.build({}); sim:run(nms.param('duration', 0.1)); nms.write_outputs(sim)\n")
local held = read(scene)
rc, out = regress("--update scenes -o out/r")
T.check("--update of a run with no metric: exit 2, nothing to pin", rc == 2
  and out:find("ERROR walk: nothing to pin: the run reports no finite numeric metric", 1, true) ~= nil, out)
T.check("... the scene file is unchanged", read(scene) == held)
nms.write_file(walk_script, script("sim:segment('hat').x - x0"))

-- ------------------------------------------------------------ reproducers
local function scene_file(name, body)
  local p = lab .. "/" .. name
  nms.write_file(p, body)
  return p
end
nms.mkdir(lab .. "/rep")
-- equal names: two files named "same", each its own folder, each its own result
scene_file("rep/a.lua", 'return { name = "same", runner = "script", script = "../scripts/walk.lua", run = { duration = 0.1, c = 1 } }')
scene_file("rep/b.lua", 'return { name = "same", runner = "script", script = "../scripts/walk.lua", run = { duration = 0.1, c = 2 } }')
rc, out = regress("--update -j 2 rep -o out/same")
local a, b = dofile(lab .. "/rep/a.lua"), dofile(lab .. "/rep/b.lua")
T.check("equal names: --update pins each from its own run", rc == 0 and a.expected and b.expected
  and a.expected.metrics.own_c[1] == 1 and b.expected.metrics.own_c[1] == 2, out)
local sa = exists(lab .. "/out/same/same/summary.json") and nms.read_json(lab .. "/out/same/same/summary.json")
local sb = exists(lab .. "/out/same/same-2/summary.json") and nms.read_json(lab .. "/out/same/same-2/summary.json")
T.check("equal names: two folders, same/ and same-2/", sa and sb and sa.metrics.own_c == 1 and sb.metrics.own_c == 2)
T.check("equal names: the lines name the files", out:find("same (rep/a.lua)", 1, true) ~= nil
  and out:find("same (rep/b.lua)", 1, true) ~= nil, out)
os.remove(lab .. "/rep/a.lua"); os.remove(lab .. "/rep/b.lua")

-- a name that climbs out of the output root stays inside it
scene_file("rep/esc.lua", 'return { name = "../../escape", runner = "script", script = "../scripts/walk.lua", run = { duration = 0.1 } }')
rc, out = regress("--update rep/esc.lua -o out/esc")
T.check("name ../../escape: runs inside the output root", rc == 0 and exists(lab .. "/out/esc/______escape/summary.json"), out)
T.check("... nothing written outside it", not exists(tmp .. "/escape") and not exists(lab .. "/escape")
  and not exists(lab .. "/out/escape"))
os.remove(lab .. "/rep/esc.lua")

-- run values with ";" and spaces reach the script as they are, and run nothing;
-- the output root has a space too
scene_file("rep/inj.lua", 'return { name = "inj", runner = "script", script = "../scripts/walk.lua",\n' ..
  '  run = { duration = 0.1, tag = "a; touch INJECTED", note = "two words $(touch INJECTED2) `touch INJECTED3`" } }')
rc, out = regress("--update rep/inj.lua -o 'out/with space'")
local si = exists(lab .. "/out/with space/inj/summary.json") and nms.read_json(lab .. "/out/with space/inj/summary.json")
T.check("run values with ; and spaces: the run works (output root with a space)", rc == 0 and si ~= false, out)
T.check("... the script got each value whole", si and si.tag == "a; touch INJECTED"
  and si.note == "two words $(touch INJECTED2) `touch INJECTED3`", si and (tostring(si.tag) .. " | " .. tostring(si.note)))
local found = false
for _, d in ipairs({ lab, lab .. "/rep", lab .. "/out", lab .. "/out/with space", lab .. "/out/with space/inj", tmp }) do
  for _, n in ipairs({ "INJECTED", "INJECTED2", "INJECTED3" }) do if exists(d .. "/" .. n) then found = d .. "/" .. n end end
end
T.check("... and no command ran (no INJECTED file anywhere)", not found, tostring(found))
os.remove(lab .. "/rep/inj.lua")

-- malformed expected blocks: exit 2, the file and the field named, never Lua internals
local bad = {
  { 'metrics = { own_a = { "abc", 0.02 } }', "expected.metrics.own_a[1]: the pinned value must be a finite number (got string \"abc\")" },
  { 'metrics = { own_a = { 1.5, "x" } }', "expected.metrics.own_a[2]: the tolerance must be a number >= 0 (got string \"x\")" },
  { 'metrics = { own_a = {} }', "expected.metrics.own_a[1]: the pinned value must be a finite number (got nil nil)" },
  { 'metrics = { own_a = 1.5 }', "expected.metrics.own_a: must be {value, tol_rel} (got number 1.5)" },
  { '', "expected: pins no metric (an empty table)" },
  { 'metrics = {}', "expected.metrics: pins no metric (no metrics)" },
  { 'walked = "yes", metrics = { own_a = { 1, 0.02 } }', "expected.walked: must be true or false (got string \"yes\")" },
}
for i, c in ipairs(bad) do
  local p = scene_file("rep/bad.lua", ('return { name = "bad", runner = "script", script = "../scripts/walk.lua", expected = { %s } }'):format(c[1]))
  rc, out = regress("rep/bad.lua -o out/bad")
  T.check(("malformed expected %d: exit 2, names file and field (%s)"):format(i, c[2]), rc == 2
    and out:find("ERROR bad: does not load: " .. p:sub(#lab + 2) .. ": " .. c[2], 1, true) ~= nil
    and not out:find("bad argument", 1, true), out)
end
scene_file("rep/bad.lua", 'return { name = "bad", runner = "script", script = "../scripts/walk.lua", run = { duration = 0.1 }, expected = {} }')
rc, out = regress("--update rep/bad.lua -o out/bad")
T.check("an empty expected block is what --update fills: exit 0, pinned", rc == 0
  and out:find("UPDATED bad: 3 metrics pinned", 1, true) ~= nil and dofile(lab .. "/rep/bad.lua").expected.metrics.own_a ~= nil, out)
scene_file("rep/bad.lua", 'return { name = "bad", runner = "script", script = "../scripts/walk.lua", expected = "x" }')
rc, out = regress("rep/bad.lua -o out/bad")
T.check("expected = \"x\": exit 2, named", rc == 2 and out:find("rep/bad.lua: expected: must be a table (got string \"x\")", 1, true) ~= nil, out)
scene_file("rep/bad.lua", 'return { name = "bad", runner = "script", script = "../scripts/walk.lua", run = { tag = {} } }')
rc, out = regress("--update rep/bad.lua -o out/bad")
T.check("a run value that is a table: exit 2, named", rc == 2 and out:find("rep/bad.lua: run.tag: must be a string, a finite number or a boolean", 1, true) ~= nil, out)
scene_file("rep/bad.lua", 'return { name = "bad", runner = "script", script = "../scripts/walk.lua", expectd = {} }')
rc, out = regress("rep/bad.lua -o out/bad")
T.check("a misspelt field: exit 2, named", rc == 2 and out:find("rep/bad.lua: unknown field expectd", 1, true) ~= nil, out)
os.remove(lab .. "/rep/bad.lua")

-- a missing script
scene_file("rep/miss.lua", 'return { name = "miss", runner = "script", script = "nope.lua" }')
rc, out = regress("--update rep/miss.lua -o out/miss")
T.check("a missing script: exit 2, the file, the field and where it looked", rc == 2
  and out:find("ERROR miss: does not load: rep/miss.lua: script: no such file nope.lua (looked for rep/nope.lua and " .. share, 1, true) ~= nil, out)
os.remove(lab .. "/rep/miss.lua")

-- several scenes at once (-j 2): an error beats a move (exit 2), the JUnit file names each scene
scene_file("rep/good.lua", 'return { name = "good", runner = "script", script = "../scripts/walk.lua", run = { duration = 0.1 } }')
scene_file("rep/broken.lua", 'return {')
rc, out = regress("--update rep/good.lua -o out/many")
nms.write_file(lab .. "/rep/moved.lua", (read(lab .. "/rep/good.lua"):gsub('name = "good"', 'name = "moved"')
  :gsub("own_a = { [^,]+,", "own_a = { 99,")))
rc, out = regress("-j 2 --junit report.xml rep -o out/many")
T.check("three scenes, -j 2: exit 2 (an error and a move)", rc == 2
  and out:find("regress: 1 passed, 1 moved, 1 errors (3 scenes,", 1, true) ~= nil, out)
T.check("... each said: ERROR broken, ok good, MOVED moved", out:find("ERROR broken: does not load", 1, true)
  and out:find("ok    good", 1, true) and out:find("MOVED moved", 1, true), out)
xml = read(lab .. "/report.xml") or ""
T.check("JUnit names each scene", xml:find('<testsuite name="broken"', 1, true) and xml:find('<testsuite name="good"', 1, true)
  and xml:find('<testsuite name="moved"', 1, true), xml)
local ncase = select(2, xml:gsub("<testcase ", ""))
T.check("JUnit: one testcase per scene and checked value (1 + 5 + 5)", ncase == 11, tostring(ncase))
if os.execute("command -v xmllint >/dev/null 2>&1") then
  rc, out = T.sh("xmllint --noout " .. shq(lab .. "/report.xml"))
  local rc3, out3 = T.sh("xmllint --noout " .. shq(lab .. "/junit_err.xml"))
  T.check("JUnit: well-formed XML (xmllint)", rc == 0 and rc3 == 0, out .. out3)
else
  print("skip: xmllint not installed (apt-get install libxml2-utils): the XML's well-formedness is not checked")
end

-- bad command lines: exit 2
rc, out = regress("-j rep")
T.check("-j without a number: exit 2", rc == 2 and out:find("-j needs a number", 1, true) ~= nil, out)
rc, out = regress("rep --junit")
T.check("--junit without a file: exit 2", rc == 2 and out:find("--junit needs a file name", 1, true) ~= nil, out)
rc, out = regress("rep -o")
T.check("-o without a folder: exit 2", rc == 2 and out:find("-o needs a folder", 1, true) ~= nil, out)

-- ------------------------------------------------------------ docs/REGRESSION.md as printed
-- its files are written as the page prints them, its commands run with the
-- installed nms in a fresh lab folder, and each output it shows must match
-- the real one line by line (numbers, times and hashes aside: the model may
-- move them; the exit codes are checked exactly)
do
  local doc = read(nms.home .. "/docs/REGRESSION.md") or ""
  local blocks = {}
  for kind, arg, body in doc:gmatch("<!%-%- regress%-doc: (%a+) ([^\n]-) %-%->\n```%a*\n(.-)```") do
    blocks[kind .. " " .. arg] = body
  end
  local function pattern(line)
    local p = line:gsub("%x%x%x%x%x%x%x%x%x%x%x%x%x%x%x%x", "\1"):gsub("%d+%.?%d*", "\2")
    p = p:gsub("[%^%$%(%)%%%.%[%]%*%+%-%?]", "%%%0")
    return "^" .. p:gsub("\1", "%%x+"):gsub("\2", "[%%d%%.]+") .. "$"
  end
  local function lines_of(text, trim)
    local t = {}
    for l in (text .. "\n"):gmatch("([^\n]*)\n") do
      if trim then l = l:match("^%s*(.-)%s*$") end
      if l ~= "" and not l:find("^%$ ") then t[#t + 1] = l end
    end
    return t
  end
  local function same(doc_text, got, trim)
    local want, have = lines_of(doc_text or "", trim), lines_of(got or "", trim)
    if #want == 0 or #want ~= #have then return false end
    for i, l in ipairs(want) do if not have[i]:find(pattern(l)) then return false end end
    return true
  end
  local my = tmp .. "/my-lab"
  nms.mkdir(my .. "/regress")
  nms.mkdir(my .. "/scripts")
  local scene_doc, script_doc = blocks["file regress/walk.lua"], blocks["file scripts/walk.lua"]
  T.check("REGRESSION.md: has the scene and its script", scene_doc and script_doc)
  nms.write_file(my .. "/regress/walk.lua", scene_doc or "")
  nms.write_file(my .. "/scripts/walk.lua", script_doc or "")
  local function doc_run(args) return T.sh(("cd %s && env -u NMS_HOME %s regress %s"):format(shq(my), shq(nmsx), args)) end
  local ci = "-j 2 --junit regress.xml -o ci-out regress"
  rc, out = doc_run("regress")
  T.check("REGRESSION.md: before the first --update, exit 2 as shown", rc == 2 and same(blocks["output of nms regress regress"], out), out)
  rc, out = doc_run("--update regress")
  T.check("REGRESSION.md: the first --update, exit 0 as shown", rc == 0 and same(blocks["output of nms regress --update regress"], out), out)
  T.check("REGRESSION.md: the pinned file as shown", same(blocks["pinned regress/walk.lua"], read(my .. "/regress/walk.lua")),
    read(my .. "/regress/walk.lua"))
  rc, out = doc_run(ci)
  T.check("REGRESSION.md: the CI command passes as shown", rc == 0 and same(blocks["output of nms regress " .. ci], out), out)
  local src = script_doc or ""
  local moved_src = src:gsub('  distance_m = sim:segment%("hat"%)%.x %- x0,', '  distance_m = 1.05 * (sim:segment("hat").x - x0),')
  T.check("(the page's diff applies to its script)", moved_src ~= src)
  nms.write_file(my .. "/scripts/walk.lua", moved_src)
  rc, out = doc_run(ci)
  T.check("REGRESSION.md: a moved metric, exit 1 as shown", rc == 1 and same(blocks["output of a moved metric"], out), out)
  local x = read(my .. "/regress.xml") or ""
  local xl, found_all = lines_of(blocks["xml regress.xml"] or "", true), true
  local have = lines_of(x, true)
  for _, l in ipairs(xl) do
    local hit = false
    for _, h in ipairs(have) do if h:find(pattern(l)) then hit = true end end
    found_all = found_all and hit
  end
  T.check("REGRESSION.md: its JUnit lines are in the file", #xl == 3 and found_all, x)
  nms.write_file(my .. "/scripts/walk.lua", (moved_src:gsub("\nsim:run", '\nerror("the lab broke this")\nsim:run')))
  rc, out = doc_run(ci)
  T.check("REGRESSION.md: a failing script, exit 2 as shown", rc == 2 and same(blocks["output of a failing script"], out), out)
  nms.write_file(my .. "/scripts/walk.lua", src)
  local pinned_text = read(my .. "/regress/walk.lua") or ""
  nms.write_file(my .. "/regress/walk.lua", (pinned_text:gsub("distance_m = { [^,]+,", 'distance_m = { "2.25",')))
  rc, out = doc_run(ci)
  local shown = lines_of(blocks["output of a malformed scene"] or "")[1] or "?"
  T.check("REGRESSION.md: a malformed scene, exit 2 as shown", rc == 2 and out:find(shown, 1, true) ~= nil, shown .. "\n" .. out)
end

if T.failed == 0 then nms.parallel.exec({ "rm", "-rf", "--", tmp }) else print("kept for a look: " .. tmp) end
-- timings are never pinned: a pinned real-time factor fails on a busy machine
do
  local names = require("nms.run.regression").pinnable({ metrics = { rtf = 20.9, v = 1.2, foo_wall_s = 3, run_cpu_s = 1, x = 2 },
    n_steps = 5, walked = true })
  T.check("--update pins no timing (rtf, *_wall_s, *_cpu_s)", table.concat(names, ",") == "n_steps,v,x", table.concat(names, ","))
end
T.finish()
