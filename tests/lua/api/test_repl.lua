-- The prompt (nms -i, engine/host/repl.c): help and help(fn) from docs/API.md,
-- continuation lines for incomplete chunks, completion of names and fields
-- (nms.complete, what Tab offers), and Ctrl-C: it interrupts sim:run (and a
-- Lua loop) and returns to the prompt with the sim intact.
local T = require("nms.test")
local bin = T.bin()
local dir = nms.out_dir
nms.mkdir(dir)

local rc, out = T.sh("printf 'for i = 1,\\n 2 do\\n  print(\"i=\" .. i)\\nend\\nhelp(nms.load)\\nhelp(\"set_joint\")\\nhelp()\\n' | " .. bin .. " -i")
T.check("continuation: a chunk over several lines runs once complete", rc == 0 and out:find("i=1\ni=2", 1, true) ~= nil, out)
T.check("help(fn) prints the API entry", out:find("`nms.load(scene, overrides) -> sim`", 1, true) ~= nil, out)
T.check("help('word') finds by name", out:find("`sim:set_joint_rate(joint, rad_per_s)`", 1, true) ~= nil, out)
T.check("help() lists the sections", out:find("Perturbations, Muscles and reflexes", 1, true) ~= nil, out)

local rce, oute = T.sh("printf 'error({})\\nprint(\"after\")\\n' | " .. bin .. " -i")
T.check("error({}) at the prompt names the object, not (null), and the prompt goes on", oute:find("stdin:1: (error object is a table value)",
  1, true) ~= nil and not oute:find("(null)", 1, true) and oute:find("after", 1, true) ~= nil, oute)

sim = nms.load("human") -- a global, as at the prompt
local c = nms.complete("sim:set_")
T.check("completion: a userdata's methods", table.concat(c, " "):find("sim:set_belt_speed sim:set_ground", 1, true) ~= nil,
  table.concat(c, " "))
c = nms.complete("nms.gait.cyc")
T.check("completion: a module's fields", table.concat(c, " ") == "nms.gait.cycle nms.gait.cycle_columns", table.concat(c, " "))
c = nms.complete("nms.load")
T.check("completion: globals' fields by prefix", c[1] == "nms.load", table.concat(c, " "))


-- Ctrl-C during a long sim:run and during a Lua loop
local sh = dir .. "/ctrlc.sh"
nms.write_file(sh, [[
BIN=$1; OUT=$2; D=$3
rm -f "$D/fifo"; mkfifo "$D/fifo"
"$BIN" -i < "$D/fifo" > "$OUT" 2>&1 &
PID=$!
exec 3> "$D/fifo"
printf 'sim = nms.walker.build({})\nsim:run(1000)\n' >&3
sleep 1.5; kill -INT $PID; sleep 0.5
printf 'print("back", sim:time() > 0.01, sim:status())\nt1 = sim:time(); sim:run(0.01)\nprint(("ran on %%.3f"):format(sim:time() - t1))\nx = 0; while true do x = x + 1 end\n' >&3
sleep 1; kill -INT $PID; sleep 0.5
printf 'print("loop stopped", x > 0)\n' >&3
exec 3>&-
wait $PID
echo "rc=$?" >> "$OUT"
rm -f "$D/fifo"
]])
os.execute(("sh %s %s %s/ctrlc.out %s"):format(sh, bin, dir, dir))
out = assert(io.open(dir .. "/ctrlc.out")):read("a")
T.check("Ctrl-C interrupts sim:run with a message", out:find("interrupted (Ctrl-C) at t = ", 1, true) ~= nil, out)
T.check("... back at the prompt, the sim still running", out:find("back\ttrue\trunning", 1, true) ~= nil, out)
T.check("... and it runs on from there", out:find("ran on 0.010", 1, true) ~= nil, out)
T.check("Ctrl-C interrupts a Lua loop too", out:find("loop stopped\ttrue", 1, true) ~= nil, out)
T.check("the session ends normally", out:find("rc=0", 1, true) ~= nil, out)

-- Ctrl-C at the prompt itself, on a terminal (tmux): at a continuation line
-- and at a half-typed idle line it cancels the line, the session and its
-- variables stay; the history is on disk before the session ends; an error
-- object that is no string is named, not printed as (null)
local function shq(x) return "'" .. tostring(x):gsub("'", "'\\''") .. "'" end
if os.execute("command -v tmux >/dev/null 2>&1") ~= true then
  print("skip: no tmux (apt-get install tmux): Ctrl-C at the prompt was not tested on a terminal")
  T.finish()
  return
end
local home = dir .. "/home"
os.execute("rm -rf " .. shq(home) .. " && mkdir -p " .. shq(home))
local absdir = io.popen("cd " .. shq(home) .. " && pwd"):read("l")
local sock = "nms_test_repl_" .. tostring(os.time()) .. "_" .. tostring(math.random(1e6))
local function tmux(args) return os.execute("tmux -L " .. sock .. " " .. args .. " >/dev/null 2>&1") end
local function keys(...)
  local a = {}
  for i, k in ipairs({ ... }) do a[i] = shq(k) end
  tmux("send-keys -t r " .. table.concat(a, " "))
  os.execute("sleep 0.4")
end
local function pane()
  local p = io.popen("tmux -L " .. sock .. " capture-pane -p -t r -S -100 2>/dev/null")
  local txt = p:read("a")
  p:close()
  return txt
end
tmux(("new-session -d -s r -x 160 -y 50 %s"):format(shq(("env HOME=%s %s -i; echo rc=$? > %s/rc; sleep 20"):format(shq(absdir),
  shq(bin), shq(absdir)))))
os.execute("sleep 1")
keys("x = 42", "Enter")
keys("for i = 1, 2 do", "Enter")
keys("C-c")
local p1 = pane()
T.check("Ctrl-C at a continuation (>>) line cancels it", p1:find(">>%s*\n%(Ctrl%-C: line cancelled") ~= nil, p1)
keys("half typed")
keys("C-c")
keys("print('x is', x)", "Enter")
local p2 = pane()
T.check("Ctrl-C at the idle prompt cancels the half-typed line", select(2, p2:gsub("line cancelled", "")) == 2, p2)
T.check("... and the session goes on with its variables (x is 42)", p2:find("x is\t42", 1, true) ~= nil
  or p2:find("x is%s+42") ~= nil, p2)
keys("error({})", "Enter")
local p3 = pane()
T.check("an error object that is a table is named, not (null)", p3:find("(error object is a table value)", 1, true) ~= nil
  and not p3:find("(null)", 1, true), p3)
local hf = io.open(home .. "/.nms_history")
local htxt = hf and hf:read("a") or ""
if hf then hf:close() end
T.check("the history is written as the session goes (before it ends)", htxt:find("x\\040=\\04042") ~= nil
  or htxt:find("x = 42", 1, true) ~= nil, htxt)
T.check("... without the cancelled half-typed line", not htxt:find("half", 1, true), htxt)
keys("C-d")
os.execute("sleep 0.5")
local rcf = io.open(home .. "/rc")
T.check("Ctrl-D ends the session with exit 0", rcf and rcf:read("a"):find("rc=0", 1, true) ~= nil)
if rcf then rcf:close() end
tmux("kill-server")
T.finish()
