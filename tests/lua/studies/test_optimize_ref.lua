-- scripts/optimize_ref.lua end to end on a tiny budget: it writes a gain-set
-- file that loads, a history, a summary with best_cost; resuming a finished
-- run gives the same result; -D start= takes a gain set.
local T = require("nms.test")
local bin = nms.params.nms_bin or (nms.home .. "/build/nms")
local dir = nms.out_dir .. "/opt"
os.execute("rm -rf '" .. dir .. "'")
local args = "-D method=cmaes -D generations=2 -D population=4 -D workers=2 -D duration=2 -D seed=3"
local rc, out = T.sh(("%s run %s/scripts/optimize_ref.lua %s -o %s"):format(bin, nms.home, args, dir))
T.check("optimize_ref.lua exits 0", rc == 0, out)
local s = nms.read_json(dir .. "/summary.json")
T.check("summary.json has a finite best_cost", type(s.best_cost) == "number" and s.best_cost == s.best_cost
  and s.best_cost < math.huge, tostring(s.best_cost))
T.check("8 evaluations in 2 generations", s.evals == 8 and s.generations == 2, ("%s, %s"):format(s.evals, s.generations))
local ok, gains = pcall(dofile, dir .. "/best_gains.lua")
T.check("best_gains.lua is a loadable gain-set file", ok and type(gains) == "table", tostring(gains))
T.check("... that the reflex layer accepts", ok and pcall(nms.reflex.resolve, gains))
T.check("... holding the optimised gains", ok and gains.G_SOL == s.best_x.G_SOL and gains.k_phi == s.best_x.k_phi)
local h = io.open(dir .. "/history.csv")
local n = 0
for _ in h:lines() do n = n + 1 end
h:close()
T.check("history.csv: a header and one row per generation", n == 3, n)
rc, out = T.sh(("%s run %s/scripts/optimize_ref.lua %s -D resume=1 -o %s"):format(bin, nms.home, args, dir))
local s2 = nms.read_json(dir .. "/summary.json")
T.check("resuming the finished run gives the same best", rc == 0 and s2.best_cost == s.best_cost, out)
rc, out = T.sh(("%s run %s/scripts/optimize_ref.lua -D generations=1 -D population=4 -D duration=1 -D start=seed_ref -o %s/b"):format(bin, nms.home, dir))
T.check("-D start=seed_ref starts from a gain set", rc == 0, out)
T.finish()
