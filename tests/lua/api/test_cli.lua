-- The command line: --help, --version, -D parameters, the interactive
-- prompt (with and without a script), and exit codes.
local T = require("nms.test")
local bin = "build/nms"
do -- the binary running this test (works for build/asan too)
  local f = io.popen("readlink /proc/$PPID/exe 2>/dev/null")
  local p = f:read("l"); f:close()
  if p and p:find("nms$") then bin = p end
end

local rc, out = T.sh(bin .. " --version")
T.check("--version prints the version", rc == 0 and out:find("nms " .. nms.version, 1, true) ~= nil, out)
rc, out = T.sh(bin .. " --help")
T.check("--help lists run, -i, -o and -D", rc == 0 and out:find("run SCRIPT") and out:find("%-i") and out:find("%-D key=value"), out)
rc, out = T.sh(bin)
T.check("no arguments: usage and exit 2", rc == 2 and out:find("usage"), out)
rc, out = T.sh(bin .. " frobnicate")
T.check("unknown argument: exit 2", rc == 2 and out:find("unknown argument"), out)

local dir = nms.out_dir
nms.mkdir(dir)
local script = dir .. "/params.lua"
nms.write_file(script, [[
print("n=" .. tostring(nms.params.n) .. " type=" .. type(nms.params.n))
print("s=" .. tostring(nms.params.s) .. " type=" .. type(nms.params.s))
print("out=" .. nms.out_dir)
]])
rc, out = T.sh(bin .. " run " .. script .. " -D n=2.5 -D s=hello -o " .. dir .. "/o")
T.check("-D numbers become numbers", out:find("n=2.5 type=number", 1, true) ~= nil, out)
T.check("-D strings stay strings", out:find("s=hello type=string", 1, true) ~= nil, out)
T.check("-o sets nms.out_dir", out:find("out=" .. dir .. "/o", 1, true) ~= nil, out)
rc, out = T.sh(bin .. " run " .. script)
T.check("default output folder is out/<scenario>", out:find("out=out/params", 1, true) ~= nil, out)

-- the interactive prompt reads Lua lines and prints values
rc, out = T.sh("printf 'sim = nms.load(\"human\")\\nsim:step(10)\\nsim:time()\\n' | " .. bin .. " -i")
T.check("nms -i evaluates lines and prints values", rc == 0 and out:find("0.00125", 1, true) ~= nil, out)
local pre = dir .. "/pre.lua"
nms.write_file(pre, "answer = 6 * 7\n")
rc, out = T.sh("printf 'answer\\n' | " .. bin .. " -i " .. pre)
T.check("nms -i SCRIPT runs the script first", rc == 0 and out:find("42", 1, true) ~= nil, out)
rc, out = T.sh("printf 'error(\"boom\")\\nprint(\"still here\")\\n' | " .. bin .. " -i")
T.check("an error at the prompt does not end the session", out:find("boom") and out:find("still here"), out)
T.finish()
