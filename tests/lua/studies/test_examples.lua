-- The studies as the short scripts in scripts/examples/ (and
-- scripts/push.lua), run through the real binary with a few simulated
-- seconds each; each check reads what the script printed or wrote.
local T = require("nms.test")
local bin = T.bin()
local out = nms.out_dir
nms.mkdir(out)
local function run(script, args, name)
  return T.sh(("%s run %s/%s -o %s/%s %s"):format(bin, nms.home, script, out, name, args or ""))
end

-- push recovery: one push, and the threshold search (coarse here)
local rc, o = run("scripts/examples/push_recovery.lua", "-D at=1.5 -D after=1.5 -D force=-300", "push_recovery")
T.check("push_recovery: a 300 N backward push at 1.5 s is recovered", rc == 0 and o:find("impulse -19.1 N s): recovered", 1, true), o)
rc, o = run("scripts/push.lua", "-D at=2 -D hold=1.5 -D tol=400 -D frames=0", "push")
local okj, s = pcall(nms.read_json, out .. "/push/summary.json")
T.check("push.lua: brackets forward and backward thresholds", rc == 0 and okj and s.forward.survived_N < s.forward.fell_N
  and s.backward.survived_N < s.backward.fell_N and s.evaluations == 8, o)
if okj then T.check("push.lua: NMS-ref takes a larger push backward than forward", s.backward.survived_N > s.forward.survived_N) end

-- terrain: falls judged against the local ground
rc, o = run("scripts/examples/terrain.lua", "-D terrain=downhill -D duration=4", "downhill")
T.check("terrain downhill: walks onto a 5 % slope", rc == 0 and o:find("downhill: walked", 1, true), o)
rc, o = run("scripts/examples/terrain.lua", "-D terrain=uphill -D duration=6", "uphill")
-- Geyer's model with the seed's gains walks the 5 % slope (10 s: 9.5 m; the
-- appendix model with nms_ref_robust fell at 5.19 s); the height is reported
-- above the local ground (0.21 m up the slope after 6 s)
T.check("terrain uphill: walks, the CoM height against the local ground", rc == 0
  and o:find("uphill: walked 6.0 s", 1, true) and o:find("above the local ground at the end", 1, true), o)
rc, o = run("scripts/examples/terrain.lua", "-D terrain=step_up -D duration=4", "step_up")
T.check("terrain step_up: walks up a 2 cm step", rc == 0 and o:find("step_up: walked", 1, true), o)

-- a SOL spring with its own rule that sees the sim; the full-resolution cycle keeps the peak
rc, o = run("scripts/examples/sol_spring_predicate.lua", "-D duration=7.5", "sol")
local full, c101, metric = o:match("full%-resolution cycle: (%d+) W, of the 101%-point cycle (%d+) W %(the metric: (%d+) W%)")
T.check("sol_spring_predicate: walks with the custom rule", rc == 0 and o:find("custom rule: walked", 1, true), o)
T.check("... the full-resolution cycle's peak is the metric's", full ~= nil and full == metric, o)

-- gain study: partial tables over a base, in parallel
rc, o = run("scripts/examples/gain_study.lua", "-D duration=2 -D factors=0.95,1.05", "gains")
local G0 = nms.reflex.resolve((nms.muscles.gains(nms.muscles.DEFAULT_GAINS))).G_SOL
T.check("gain_study: one row per factor, G_SOL scaled from the default set", rc == 0
  and o:find(("| 0.95 | %.3f | "):format(0.95 * G0), 1, true) and o:find(("| 1.05 | %.3f | "):format(1.05 * G0), 1, true), o)
T.check("gain_study: with nms_ref_robust both walk 2 s", nms.muscles.DEFAULT_GAINS ~= "nms_ref_robust"
  or (o:find("| 0.95 | 1.051 | walked", 1, true) and o:find("| 1.05 | 1.162 | walked", 1, true)), o)

-- plots in the reference units, with the push marked
rc, o = run("scripts/examples/plots.lua", "-D duration=5.6", "plots")
local function exists(p) local f = io.open(p); if f then f:close() end; return f ~= nil end
T.check("plots: cycle, speed and frame written", rc == 0 and exists(out .. "/plots/cycle.png") and exists(out .. "/plots/speed.png")
  and exists(out .. "/plots/frame.png"), o)

-- the pictures of docs/img/: two configurations' cycles against the band, a
-- gain grid with points and a band, a filmstrip with a row per configuration
rc, o = run("scripts/examples/paper_figures.lua", "-D duration=6 -D frames=4", "figures")
local function png_wh(p)
  local okp, _, w, h = pcall(nms.render.pixels_hash, p)
  return okp and w or nil, h
end
local fw, fh = png_wh(out .. "/figures/filmstrip.png")
T.check("paper_figures: the filmstrip has a row per configuration (4 x 160 px wide, 2 rows: 760 px)", rc == 0
  and fw == 640 and fh == 760, o)
T.check("paper_figures: the cycles and the grid plots", png_wh(out .. "/figures/cycles.png") == 900
  and png_wh(out .. "/figures/grid.png") == 800, o)

-- export
rc, o = run("scripts/examples/export_opensim.lua", "-D duration=0.5", "export")
T.check("export_opensim: its files, the .mot read back (11 columns: gait10dof18musc's coordinates)", rc == 0
  and o:find("501 rows x 11 columns, inDegrees=yes", 1, true) and o:find("osim: ", 1, true), o)

-- the user's own regression scene
rc, o = T.sh(("%s regress %s/scripts/examples/regress_scenes -o %s/regress"):format(bin, nms.home, out))
T.check("regress_scenes: the example scene holds (exit 0)", rc == 0 and o:find("ok    short_walk", 1, true), o)

-- the prompt
rc, o = T.sh(("printf 'help(sim.push)\\nsim:run(0.2)\\nprint((\"t=%%%%.3f\"):format(sim:time()))\\n' | %s -i %s/scripts/examples/interactive.lua"):format(bin, nms.home))
T.check("interactive: help and a run at the prompt", rc == 0 and o:find("`sim:push{", 1, true) and o:find("t=0.200", 1, true), o)
T.finish()
