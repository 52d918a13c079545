-- nms.parallel.exec (a program with an argument vector, no shell), and
-- nms.core.dir / nms.core.file_type / nms.exe, which nms regress is built on.
local T = require("nms.test")
local out = nms.out_dir
nms.mkdir(out)
local read = nms.read_file

-- every element is one argument, passed as it is: nothing is parsed by a shell
local words = { "a; touch " .. out .. "/INJECTED", "two words", "$(touch " .. out .. "/INJECTED2)", "`id`", "" }
local argv = { "printf", "[%s]\n" }
for _, w in ipairs(words) do argv[#argv + 1] = w end
local st, why = nms.parallel.exec(argv, { stdout = out .. "/args.txt" })
T.check("exec: exit status 0", st == 0, tostring(why))
T.check("exec: each argument whole, as given", read(out .. "/args.txt") ==
  "[a; touch " .. out .. "/INJECTED]\n[two words]\n[$(touch " .. out .. "/INJECTED2)]\n[`id`]\n[]\n", read(out .. "/args.txt"))
T.check("exec: no command ran from an argument", nms.core.file_type(out .. "/INJECTED") == nil
  and nms.core.file_type(out .. "/INJECTED2") == nil)

-- exit status, stderr into stdout, stdin from /dev/null
st = nms.parallel.exec({ "sh", "-c", "echo out; echo err >&2; cat; exit 3" }, { stdout = out .. "/both.txt", stderr = "stdout" })
T.check("exec: the exit status (3)", st == 3, tostring(st))
T.check("exec: stderr = \"stdout\" joins them; stdin is empty", read(out .. "/both.txt") == "out\nerr\n", read(out .. "/both.txt"))
st = nms.parallel.exec({ "sh", "-c", "echo e >&2" }, { stdout = out .. "/o.txt", stderr = out .. "/e.txt" })
T.check("exec: stderr to its own file", st == 0 and read(out .. "/e.txt") == "e\n" and read(out .. "/o.txt") == "")
st = nms.parallel.exec({ "sh", "-c", "ls /proc/$$/fd" }, { stdout = out .. "/fds.txt" })
local fds = {}
for n in (read(out .. "/fds.txt") or ""):gmatch("%d+") do fds[#fds + 1] = tonumber(n) end
-- (ls itself holds one more: the folder it lists)
T.check("exec: only 0, 1, 2 inherited", st == 0 and #fds <= 4 and fds[1] == 0 and fds[2] == 1 and fds[3] == 2,
  table.concat(fds, " "))

-- failures are values
st, why = nms.parallel.exec({ out .. "/no_such_program" })
T.check("exec: a missing program: nil and why", st == nil and why == "cannot run " .. out .. "/no_such_program: No such file or directory", why)
st, why = nms.parallel.exec({ "sh", "-c", "kill -9 $$" })
T.check("exec: killed by a signal: nil and why", st == nil and why == "crashed: signal 9", why)
local t0 = nms.parallel.now()
st, why = nms.parallel.exec({ "sleep", "10" }, { timeout_s = 0.3 })
local dt = nms.parallel.now() - t0
T.check(("exec: timeout_s kills it (%.2f s)"):format(dt), st == nil and why == "timeout after 0.3 s" and dt < 2, why)
local ok, err = pcall(nms.parallel.exec, { "echo", 3 })
T.check("exec: a non-string argument is an error naming it", not ok and tostring(err):find("argv[2] must be a string, got number", 1, true) ~= nil, tostring(err))
ok, err = pcall(nms.parallel.exec, {})
T.check("exec: an empty argv is an error", not ok and tostring(err):find("argv must be a list of 1..4096 strings", 1, true) ~= nil, tostring(err))

-- inside a worker of nms.parallel.map (how nms regress runs script scenes)
local res = nms.parallel.map(function(i)
  return nms.parallel.exec({ "sh", "-c", "exit " .. i })
end, { 0, 1, 2 }, { workers = 2 })
T.check("exec inside map workers: each its own status", res[1] == 0 and res[2] == 1 and res[3] == 2)

-- the folder functions and nms.exe
nms.mkdir(out .. "/d/sub")
for _, n in ipairs({ "b.lua", "a.lua", "C.txt" }) do nms.write_file(out .. "/d/" .. n, "") end
T.check("core.dir: sorted bytewise, no . or ..", table.concat(nms.core.dir(out .. "/d"), " ") == "C.txt a.lua b.lua sub",
  table.concat(nms.core.dir(out .. "/d"), " "))
ok, err = pcall(nms.core.dir, out .. "/nope")
T.check("core.dir: a missing folder raises, named", not ok and tostring(err):find(out .. "/nope: No such file or directory", 1, true) ~= nil, tostring(err))
local ft, fwhy = nms.core.file_type(out .. "/nope")
T.check("core.file_type: file, dir, nil and why", nms.core.file_type(out .. "/d/a.lua") == "file"
  and nms.core.file_type(out .. "/d") == "dir" and ft == nil and fwhy:find("No such file", 1, true) ~= nil)
T.check("nms.exe is this binary", type(nms.exe) == "string" and nms.exe:find("/nms$") ~= nil
  and nms.core.file_type(nms.exe) == "file", tostring(nms.exe))
T.finish()
