-- The state's size as sim:stats().state reports it: the bytes by part (the
-- field list of engine/state.c and the tail of delay samples), what
-- sim:hash() reads, and the reflexes' delay lines: the samples the model's
-- delays need at its dt, which is all the tail holds.
-- The samples used, by hand (the seed's delays: t_l 20 ms on 3 lines a leg,
-- t_m 10 ms on 2 and the stance delay 10 ms on 1, t_s 5 ms on 5 and on the
-- 2 trunk lines): 2 (3 * 160 + 2 * 80 + 80 + 5 * 40) + 2 * 40 = 1920 at
-- 0.125 ms, a quarter of that (480) at 0.5 ms.
local T = require("nms.test")

local sim = nms.load("human")
nms.muscles.attach(sim, {})
local st = sim:stats().state
local sum = 0
for _, p in ipairs({ "time", "physics", "warm", "inputs", "cache", "run" }) do
  T.check("part " .. p .. " has bytes", math.type(st.parts[p]) == "integer" and st.parts[p] > 0, tostring(st.parts[p]))
  sum = sum + (st.parts[p] or 0)
end
T.check(("the parts (%d bytes) are the snapshot (%d) but its padding"):format(sum, st.snapshot_bytes),
  sum <= st.snapshot_bytes and st.snapshot_bytes - sum < 8 * 32)
T.check("the time is one int64", st.parts.time == 8, tostring(st.parts.time))
T.check("the state is in the snapshot, the hash reads less than all of it while unperturbed",
  st.bytes < st.hashed_bytes and st.hashed_bytes < st.snapshot_bytes, ("%d %d %d"):format(st.bytes, st.hashed_bytes, st.snapshot_bytes))
T.check("the tail is what the delays use", st.delay_samples.capacity == st.delay_samples.used,
  ("%d %d"):format(st.delay_samples.capacity, st.delay_samples.used))
T.check("the seed's delays use 1920 samples at 0.125 ms", st.delay_samples.used == 1920, tostring(st.delay_samples.used))
-- the fixed part: nms_state without samples (4032 bytes: the 24 lines are
-- their heads, 8 bytes each), and the tail of 1920 doubles (15,360 bytes)
T.check("the state is 4032 + 8 x 1920 = 19,392 bytes", st.bytes == 4032 + 8 * 1920, tostring(st.bytes))
T.check("the delay samples are most of the state", st.delay_samples.used * 8 > 0.75 * st.bytes)

local coarse = nms.load("human", { dt = 0.0005 })
nms.muscles.attach(coarse, {})
local cs = coarse:stats().state
T.check("480 samples at 0.5 ms", cs.delay_samples.used == 480, tostring(cs.delay_samples.used))
T.check("... in 8 x 1440 bytes less (the state is sized by the model)", st.bytes - cs.bytes == 8 * 1440,
  tostring(st.bytes - cs.bytes))

local bare = nms.load("human")
local bs = bare:stats().state
T.check("no muscles: no delay sample", bs.delay_samples.used == 0 and bs.delay_samples.capacity == 0)
T.check("... and the fixed part alone", bs.bytes == 4032, tostring(bs.bytes))

-- a step below the old limit of 2048 samples a line (t_l 20 ms at 9.8 us):
-- 7.8125 us builds and runs, its lines 16 times those at 0.125 ms
local fine = nms.load("human", { dt = 7.8125e-6 })
nms.muscles.attach(fine, {})
T.check("dt 7.8125 us: 16 x 1920 samples", fine:stats().state.delay_samples.used == 16 * 1920,
  tostring(fine:stats().state.delay_samples.used))
T.check("... and it runs 40 steps", fine:step(40) and fine:status() == "running" and fine:steps() == 40,
  fine:status())

sim:push({ segment = "hat", force = { 10, 0 }, duration = 0.01 })
-- the hash walks the field list (no padding) and the tail; the perturbation
-- block only once used
local pst = sim:stats().state
T.check("once perturbed the hash reads the perturbation block too", pst.hashed_bytes > st.hashed_bytes
  and pst.hashed_bytes <= pst.snapshot_bytes, ("%d %d %d"):format(st.hashed_bytes, pst.hashed_bytes, pst.snapshot_bytes))
T.finish()
