-- The muscle layer from scripts: parameters, scaling,
-- removal, spring replacement with its engagement rules, per-step readings
-- and the recorded columns.
local T = require("nms.test")
local W = nms.walker

local p = nms.mtu.params("SOL")
T.near("nms.mtu.params: SOL F_max (geyer2010.md 5.2)", p.F_max, 4000, 0)
T.near("nms.mtu.params: SOL l_opt + l_slack", p.l_opt + p.l_slack, 0.30, 1e-12)
local e = nms.mtu.eval("SOL", { act = 1, lce = p.l_opt, lmtu = p.l_opt + p.l_slack * 1.04 })
T.near("nms.mtu.eval: isometric at l_opt, A = 1, tendon at eps_ref gives F = F_max", e.F, 4000, 1e-6)
T.near("... and v_ce = 0 (f_v = 1)", e.vce, 0, 1e-9)

-- scale and remove
local sim = W.build({ gains = "seed_ref", muscles = { VAS = { scale = { F_max = 1.5 } }, TA = { mode = "removed" } } })
local d = nms.actuation.describe(sim:actuation())
T.near("scale = {F_max = 1.5} scales VAS on both legs", d.VAS.l.F_max + d.VAS.r.F_max, 2 * 9000, 1e-9)
sim:record({ every = 2 })
sim:run(1.0)
T.near("a removed TA makes no force", sim:muscle("TA", "l").F, 0, 0)
local cols = {}
for _, c in ipairs(sim:columns()) do cols[c] = true end
for _, c in ipairs({ "F_SOL_l_N", "act_GAS_r", "stim_VAS_l", "lmtu_HAM_r_m", "lce_GLU_l_m", "metab_W" }) do
  T.check("timeseries column " .. c, cols[c])
end

-- a spring replacing GAS after the third step: F = k (l_mtu - l0)+ while engaged, no energy
sim = W.build({ gains = "seed_ref", muscles = { GAS = nms.muscles.spring("GAS", 60e3, 0.44) } })
local checked, max_err, engaged, zero_metab = 0, 0, 0, true
sim:on_step(function(s)
  for _, side in ipairs({ "l", "r" }) do
    local g = s:muscle("GAS", side)
    if g.mode == "spring" then
      local want = g.spring_on and math.max(0, 60e3 * (g.lmtu - 0.44)) or 0
      max_err = math.max(max_err, math.abs(g.F - want))
      checked = checked + 1
      if g.spring_on then engaged = engaged + 1 end
      if g.metab ~= 0 then zero_metab = false end
    end
  end
end, 1)
sim:run(4)
local _, _, touchdowns = sim:energy()
T.check("the spring took over (after the third step)", checked > 0 and touchdowns >= 3, checked)
T.near("spring force = k (l_mtu - l0)+ while engaged", max_err, 0, 1e-9)
T.check("the spring was engaged part of the time", engaged > 0 and engaged < checked, ("%d of %d"):format(engaged, checked))
T.check("a replaced muscle costs no metabolic energy", zero_metab)

-- a Lua predicate decides engagement
local calls = 0
sim = W.build({ gains = "seed_ref", muscles = { SOL = { mode = "spring", k = 200e3, l0 = 0.29, after_steps = 0,
  engage = function(side, muscle) calls = calls + 1; return side == "l" end } } })
sim:run(0.2)
T.check("the predicate is called every step for each replaced muscle", calls == 2 * sim:steps(), calls)
T.check("the predicate's answer is used", sim:muscle("SOL", "l").spring_on and not sim:muscle("SOL", "r").spring_on)

-- fixed stimulation from a script
sim = W.build({ gains = "seed_ref" })
sim:set_stim("TA", "r", 0.7)
sim:step(10)
T.near("sim:set_stim fixes a stimulation", sim:muscle("TA", "r").stim, 0.7, 0)
-- a resolved gain set (what the optimiser passes) is a valid gains table,
-- and a table over a base leaves the model's reflex wiring to the scene
do
  local r = nms.reflex.resolve((nms.muscles.gains("seed_ref")))
  local a = nms.load("human")
  local ok, err = pcall(nms.muscles.attach, a, { gains = r })
  T.check("a resolved gain set attaches (wiring options included)", ok, tostring(err))
  T.check("... with Geyer's Simulink wiring on the human scene",
    ok and nms.actuation.describe(a:actuation()).gains.hip_wiring == "simulink")
  local b = nms.load("human_appendix")
  nms.muscles.attach(b, { gains = { base = "seed_ref", G_SOL = 1.2 } })
  local g = nms.actuation.describe(b:actuation()).gains
  T.check("a base table on the appendix model keeps its wiring (paper, body weight)",
    g.hip_wiring == "paper" and g.load_norm == "bodyweight", tostring(g.hip_wiring) .. " " .. tostring(g.load_norm))
end
T.finish()
