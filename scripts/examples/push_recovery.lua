-- Study "push recovery": one push on the trunk during a walk; does NMS-ref
-- recover? (scripts/push.lua searches the largest survivable push.)
--   nms run scripts/examples/push_recovery.lua [-D force=-300 (N, + forward)]
--       [-D at=3 (s)] [-D width=0.1 (s)] [-D after=3 (s)]
local force, at = nms.param("force", -300), nms.param("at", 3)
local width, after = nms.param("width", 0.1), nms.param("after", 3)
local sim = nms.walker.build({})
sim:record({ every = 8 })
-- a half-sine pulse on the HAT's centre of mass, world frame
sim:push({ segment = "hat", force = { force, 0 }, start = at, duration = width, profile = "half_sine" })
sim:run(at + width / 2)
nms.render.snapshot(sim, nms.out_dir .. "/push.png", { width = 480, height = 360, legend = true })
sim:run(width / 2 + after)
local st, why, t = sim:status()
local ix = nms.perturb.impulse(sim:series())
print(("push %+.0f N for %.2f s at %.1f s (impulse %+.1f N s): %s"):format(force, width, at, ix,
  st == "running" and "recovered" or ("fell at %.2f s (%s)"):format(t, why)))
nms.write_outputs(sim, { push_N = force, impulse_Ns = ix, recovered = st == "running" })
