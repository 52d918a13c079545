-- The prompt (nms -i, engine/host/repl.c): help and help(fn) from docs/API.md,
-- continuation lines for incomplete chunks, completion of names and fields
-- (nms.complete, what Tab offers), and Ctrl-C: it interrupts sim:run (and a
-- Lua loop) and returns to the prompt with the sim intact.
local T = require("nms.test")
local _, exe = T.sh("readlink /proc/$PPID/exe")
local bin = nms.param("nms_bin", nil) or exe:gsub("%s+$", "")
local dir = nms.out_dir
nms.mkdir(dir)

local rc, out = T.sh("printf 'for i = 1,\\n 2 do\\n  print(\"i=\" .. i)\\nend\\nhelp(nms.load)\\nhelp(\"set_joint\")\\nhelp()\\n' | " .. bin .. " -i")
T.check("continuation: a chunk over several lines runs once complete", rc == 0 and out:find("i=1\ni=2", 1, true) ~= nil, out)
T.check("help(fn) prints the API entry", out:find("`nms.load(scene, overrides) -> sim`", 1, true) ~= nil, out)
T.check("help('word') finds by name", out:find("`sim:set_joint_rate(joint, rad_per_s)`", 1, true) ~= nil, out)
T.check("help() lists the sections", out:find("Perturbations, Muscles and reflexes", 1, true) ~= nil, out)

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
T.finish()
