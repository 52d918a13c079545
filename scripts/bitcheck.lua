-- Trajectory fingerprints that do not depend on how the state is laid out in
-- memory: for a refactor that must not change one bit of any result.
--
--   nms run scripts/bitcheck.lua [-D duration=3] > new.txt
--   <old build>/nms run scripts/bitcheck.lua > old.txt ; diff old.txt new.txt
--
-- Each line is "<case> <fnv64 of every recorded value, every row, columns in
-- order> <rows> <state hash>". The fingerprint hashes the IEEE bytes of each
-- double (string.pack "<d"), so it sees the last bit; the state hash (sim:hash)
-- is the memory image and moves with the layout, the fingerprint does not.
-- Cases: the four paper configurations, the appendix model, the robot, the
-- Lua PD stand, and a walker that a script pushes, stimulates, torques and
-- restores.
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local R = require("nms.paper.run_config")
local W = nms.walker
local duration = nms.param("duration", 3)

local FNV_OFFSET, FNV_PRIME = 0xcbf29ce484222325, 0x100000001b3

-- FNV-1a 64 of the bytes of str, continuing from h
local function mix(h, str)
  for i = 1, #str do h = (h ~ str:byte(i)) * FNV_PRIME end
  return h
end

local function fingerprint(sim)
  local cols = sim:columns()
  local s = sim:series()
  local h = FNV_OFFSET
  local rows = #s[cols[1]]
  for _, c in ipairs(cols) do h = mix(h, c) end
  for r = 1, rows do
    for _, c in ipairs(cols) do h = mix(h, string.pack("<d", s[c][r])) end
  end
  return ("%016x"):format(h), rows
end

local function line(name, sim)
  local fp, rows = fingerprint(sim)
  print(("%-14s %s %6d %s"):format(name, fp, rows, sim:hash()))
end

local dir = nms.out_dir
nms.mkdir(dir)

local springs = SF.springs({ springs = "paper" })
for _, key in ipairs({ "ref", "nms1", "nms2", "nms3" }) do
  local cfg = P.config(key)
  local _, sim = W.run({ gains = R.DEFAULT_GAINS, muscles = SF.muscles(cfg, springs, {}),
    duration = duration, out = dir .. "/" .. key, report = false })
  line(key, sim)
end

do
  local _, sim = W.run({ scene = "human_appendix", gains = R.DEFAULT_GAINS,
    muscles = SF.muscles(P.config("ref"), springs, {}), duration = duration, out = dir .. "/appendix",
    report = false })
  line("appendix", sim)
end

-- a script's actions during a run, and a save/restore in the middle
do
  local sim = W.build({ gains = R.DEFAULT_GAINS, muscles = SF.muscles(P.config("ref"), springs, {}) })
  W.record(sim)
  sim:run(0.5)
  sim:set_stim("SOL", "l", 0.3)
  sim:set_torque("knee_r", 5)
  sim:push({ segment = "hat", force = { 40, 0 }, duration = 0.1 })
  sim:run(0.3)
  local snap = sim:save()
  sim:run(0.2)
  sim:restore(snap)
  sim:set_stim("SOL", "l", nil)
  sim:run(math.max(0.2, duration - 0.8))
  line("scripted", sim)
end

do
  nms.params.duration = 1
  local r = dofile(nms.home .. "/scripts/stand.lua")
  line("stand", r.sim)
end

-- the robot as a child process: its script fingerprints what it writes
do
  local out = dir .. "/robot"
  nms.mkdir(out)
  local bin = nms.params.nms_bin or nms.exe
  os.execute(("%s run %s/scripts/robot.lua -D duration=%g -o %s > %s/log.txt 2>&1"):format(
    bin, nms.home, duration, out, out))
  local f = io.open(out .. "/timeseries.csv", "rb")
  local h = FNV_OFFSET
  local rows = 0
  if f then
    local text = f:read("a")
    f:close()
    h = mix(h, text)
    for _ in text:gmatch("\n") do rows = rows + 1 end
  end
  local ok, s = pcall(nms.read_json, out .. "/summary.json")
  print(("%-14s %016x %6d %s"):format("robot(csv)", h, rows, ok and tostring(s.state_hash) or "-"))
end
