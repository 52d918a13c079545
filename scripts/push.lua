-- Push recovery: the largest forward and backward push NMS-ref survives.
-- A horizontal force on the trunk (HAT) at its centre of mass, a half-sine
-- pulse of `width` s starting at t = `at` s; the walker "survives" when it is
-- still walking `hold` s after the push began. The threshold is found by
-- parallel bisection (each round evaluates `workers` forces per direction
-- through nms.parallel.map and keeps the bracket between the last survived
-- and the first fallen force), from one shared warm-up: the walk up to the
-- push is run once and every evaluation forks from it.
--   nms run scripts/push.lua [-D gains=NAME] [-D at=4] [-D width=0.1]
--       [-D hold=4] [-D max=1500 (N)] [-D tol=10 (N)] [-D workers=2] [-D frames=1]
-- Outputs: out/push/summary.json ({forward = {survived_N, fell_N, ...},
-- backward = ...}), push_forward.png / push_backward.png (a frame of the
-- largest survived push while it acts, with its arrow).
-- Bisection assumes survival is monotone in the force; it reports the
-- bracket it found, not a proof that no larger force is survived.
local W = nms.walker
local gains = nms.param("gains", W.DEFAULT_GAINS)
local at, width, hold = nms.param("at", 4), nms.param("width", 0.1), nms.param("hold", 4)
local fmax, tol = nms.param("max", 1500), nms.param("tol", 10)
local workers = nms.param("workers", 2)
local frames = nms.param("frames", true)
nms.mkdir(nms.out_dir)

-- the warm-up, shared by every evaluation (the children fork from here)
local sim = W.build({ gains = gains })
sim:run(at)
if sim:status() ~= "running" then error("NMS-ref fell before the push: " .. tostring(select(2, sim:status()))) end
local warm = sim:save()
local stance = sim:contacts()
local in_stance = {}
for _, c in ipairs(stance) do if c.touching then in_stance[c.leg] = true end end

-- one trial: force f (N, + forward) -> survived, time of the fall, reason
local function trial(f)
  sim:restore(warm)
  sim:push({ segment = "hat", force = { f, 0 }, start = at, duration = width, profile = "half_sine" })
  sim:run(hold)
  local st, why, t = sim:status()
  return { force_N = f, survived = st == "running", fall_time_s = t, fall_reason = why }
end

-- parallel bisection in both directions at once
local br = { forward = { lo = 0, hi = fmax, sign = 1 }, backward = { lo = 0, hi = fmax, sign = -1 } }
local dirs = { "forward", "backward" }
local n_eval, rounds, t0 = 0, 0, nms.parallel.now()
local top = { forward = {}, backward = {} }
-- first make sure the top of the bracket falls
while true do
  local items = {}
  for _, d in ipairs(dirs) do
    local b = br[d]
    if b.hi - b.lo > tol then
      for k = 1, workers do items[#items + 1] = { dir = d, f = b.lo + (b.hi - b.lo) * k / (workers + 1) } end
    end
  end
  if #items == 0 then break end
  rounds = rounds + 1
  local res, errs = nms.parallel.map(function(it) return trial(br[it.dir].sign * it.f) end, items,
    { workers = workers, timeout_s = 120, progress = "push bisection round " .. rounds })
  n_eval = n_eval + #items
  for _, d in ipairs(dirs) do
    local b = br[d]
    local lo, hi = b.lo, b.hi
    for i, it in ipairs(items) do
      if it.dir == d then
        local r = res[i]
        if not r then error("trial failed: " .. tostring(errs[i])) end
        if r.survived and it.f > lo and it.f < hi then lo = it.f; top[d].survived = r end
        if not r.survived and it.f < hi then hi = it.f; top[d].fell = r end
      end
    end
    -- a survived force above a fallen one (not monotone): keep the lowest fall
    if lo > hi then lo = b.lo end
    b.lo, b.hi = lo, hi
  end
end
local wall = nms.parallel.now() - t0

local out = { gains = gains, at_s = at, width_s = width, hold_s = hold, profile = "half_sine",
  segment = "hat (centre of mass)", tol_N = tol, evaluations = n_eval, rounds = rounds, wall_s = wall,
  stance_at_push = { l = in_stance.l or false, r = in_stance.r or false } }
for _, d in ipairs(dirs) do
  local b = br[d]
  local fell = top[d].fell
  out[d] = { survived_N = b.lo, fell_N = b.hi, impulse_Ns = b.lo * width * 2 / math.pi,
    fall_reason = fell and fell.fall_reason or nms.json.null,
    fall_time_s = fell and fell.fall_time_s or nms.json.null,
    bracket_open = b.hi >= fmax and not fell }
  print(("%-8s push: survives %4.0f N (impulse %.1f N s), falls at %4.0f N%s"):format(d, b.lo,
    b.lo * width * 2 / math.pi, b.hi, fell and (" (" .. tostring(fell.fall_reason) .. " at " ..
    ("%.2f"):format(fell.fall_time_s) .. " s)") or " (no fall found below max)"))
end
print(("%d evaluations in %d rounds, %.1f s wall"):format(n_eval, rounds, wall))

-- a picture of the largest survived push in each direction, while it acts
if frames and nms.render then
  for _, d in ipairs(dirs) do
    sim:restore(warm)
    sim:push({ segment = "hat", force = { br[d].sign * br[d].lo, 0 }, start = at, duration = width,
      profile = "half_sine" })
    sim:run(width / 2)
    local fig = sim:figure()
    fig.title = ("NMS-ref, %s push %.0f N"):format(d, br[d].lo)
    nms.render.figure_png(fig, nms.out_dir .. "/push_" .. d .. ".png", { width = 480, height = 360, legend = true })
  end
end
nms.write_json(nms.out_dir .. "/summary.json", out)
