-- The two larger optimisation studies end to end on a tiny budget (1 s walks,
-- population 3, one generation): scripts/sweep_reopt.lua re-optimises the
-- gains at each stiffness, scripts/findings_seeds.lua over several seeds. Both
-- build their problem with nms.walker.gain_problem, as optimize_ref.lua does.
local T = require("nms.test")
local W = nms.walker
local bin = nms.params.nms_bin or (nms.home .. "/build/nms")
local small = "-D population=3 -D generations=1 -D duration=1 -D workers=2"

-- the shared problem: ten gains, Table I bounds, x0 inside them, full() = start + x
do
  local params, start, full = W.gain_problem("seed_ref")
  T.check("gain_problem: the ten OPT_GAINS in order", #params == 10 and params[1].name == "k_phi"
    and params[10].name == "G_GLU")
  local inside = true
  for _, p in ipairs(params) do inside = inside and p.lo <= p.x0 and p.x0 <= p.hi and p.x0 == start[p.name] end
  T.check("gain_problem: x0 is the start's value, inside the bounds", inside)
  local g = full({ G_SOL = 0.5 })
  T.check("gain_problem: full(x) is the start with x over it, a fresh table",
    g.G_SOL == 0.5 and g.G_GAS == start.G_GAS and start.G_SOL ~= 0.5)
  local _, t1 = W.gain_problem("table1")
  T.check("gain_problem: table1 is Table I", t1.G_SOL == nms.reflex.defaults().G_SOL)
end

local dir = nms.out_dir .. "/sweep"
os.execute("rm -rf '" .. dir .. "'")
local rc, out = T.sh(("%s run %s/scripts/sweep_reopt.lua -D points=2 -D lo=0.5 -D hi=2 %s -o %s"):format(
  bin, nms.home, small, dir))
T.check("sweep_reopt.lua exits 0", rc == 0, out)
local ok, s = pcall(nms.read_json, dir .. "/sweep_reopt.json")
local pts = ok and s.points or {}
T.check("sweep_reopt: two points at 0.5x and 2x the paper's GAS spring (60 N/mm)", #pts == 2
  and pts[1].factor == 0.5 and pts[2].factor == 2
  and math.abs(pts[1].k_N_per_m.GAS - 30000) < 1e-6 and math.abs(pts[2].k_N_per_m.GAS - 120000) < 1e-6,
  ok and #pts or s)
for i, p in ipairs(pts) do
  -- the GA's first population holds the start, so re-optimising never ends worse
  T.check(("sweep_reopt: point %d re-optimised J <= J with the start gains"):format(i),
    p.reopt.J <= p.start.J, ("%s vs %s"):format(p.reopt.J, p.start.J))
end

dir = nms.out_dir .. "/seeds"
os.execute("rm -rf '" .. dir .. "'")
rc, out = T.sh(("%s run %s/scripts/findings_seeds.lua -D seeds=2 -D check_duration=1 %s -o %s"):format(
  bin, nms.home, small, dir))
T.check("findings_seeds.lua exits 0", rc == 0, out)
ok, s = pcall(nms.read_json, dir .. "/findings_seeds.json")
local seeds = ok and s.seeds or {}
T.check("findings_seeds: two seeds, each with its ten optimised gains", #seeds == 2
  and seeds[1].best_x and seeds[1].best_x.k_phi and seeds[2].best_x and seeds[2].best_x.G_GLU, ok and #seeds or s)
local held = {}
for _, f in ipairs(ok and s.held or {}) do held[f.id] = f end
T.check("findings_seeds: each finding counted over both seeds; all four walk 1 s with both",
  held.all_walk and held.all_walk.of == 2 and held.all_walk.held == 2, held.all_walk and held.all_walk.held)
T.check("findings_seeds: the table is written", io.open(dir .. "/findings_seeds.md") ~= nil)
T.finish()
