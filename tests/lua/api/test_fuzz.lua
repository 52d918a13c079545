-- The fuzz target in brief (make fuzz runs it for 10^6 inputs): a few
-- thousand mutated scenes, scene files and scripts through a child nms, and
-- the kept regression inputs (tests/fuzz/crashes/) replayed. Passes when no
-- input kills the process.
local T = require("nms.test")

local bin = T.bin()
local dir = nms.out_dir
nms.mkdir(dir)
local n = os.getenv("NMS_QUICK") and 300 or 1500

local rc, out = T.sh(("NMS_FSYNC=0 %s run tests/fuzz/fuzz.lua -D seed=20261216 -D n=%d -o %s/run"):format(bin, n, dir))
T.check("fuzz: the child survived every input", rc == 0, out:sub(-2000))
local line = out:match("fuzz: seed %d+, inputs [^\n]*")
T.check("fuzz: ran all inputs", line ~= nil and line:find("(" .. n .. ")", 1, true) ~= nil, out:sub(-500))
local errs = line and tonumber(line:match("%): (%d+) ended with a Lua error"))
-- most inputs are refused with a clear error, some run (a fuzzer that only
-- ever hits the first check would find nothing)
T.check("fuzz: some inputs are refused, some run", errs and errs > n / 10 and errs < n * 0.95, line)
print("  " .. tostring(line))

rc, out = T.sh(("NMS_FSYNC=0 %s run tests/fuzz/fuzz.lua -D replay=tests/fuzz/crashes -o %s/replay"):format(bin, dir))
T.check("fuzz: every kept regression input replays without a crash", rc == 0
  and out:find("regression inputs replayed without a crash", 1, true) ~= nil, out:sub(-2000))
print("  " .. (out:match("fuzz: %d+ regression inputs[^\n]*") or "?"))
-- the driver keeps the input that killed the process and goes on after it
rc, out = T.sh(("FUZZ_OUT=%s/drv FUZZ_CRASHES=%s/crashes FUZZ_EXTRA='-D crash_at=7' sh tools/fuzz.sh %s 20 1 20")
  :format(dir, dir, bin:gsub("/nms$", "")))
local kept = io.open(dir .. "/crashes/seed1-input7.lua")
local text = kept and kept:read("a")
if kept then kept:close() end
T.check("fuzz.sh: a crash is reported and its input kept", rc ~= 0 and out:find("input 7 (seed 1) killed the process", 1, true)
  and out:find("20 inputs (seed 1)", 1, true) and out:find("1 crash(es)", 1, true) and text and text:find("fuzz %w+ input 7"), out)
T.finish()
