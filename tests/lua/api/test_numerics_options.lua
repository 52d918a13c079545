-- The scene's numerics options (docs/NUMERICS.md "Step size"): every one keeps a
-- fixed-step run reproducible bit for bit, through save and restore too;
-- touch-down refinement splits only the steps around touch-downs; the
-- defaults of the engine leave a scene without the table as it was; bad
-- values are errors naming the field.
local T = require("nms.test")

local ALL = { muscle_lead = 1, muscle_solver = "newton", muscle_substeps = 2, refine = 4,
  refine_window_s = 0.01, refine_muscles = true, delays = "mid", contact_timing = "fraction" }

local function walker(numerics)
  local sim = nms.load("human", { dt = 0.0005, numerics = numerics })
  nms.muscles.attach(sim, { gains = "nms_ref_robust" })
  return sim
end

-- reproducible: two runs, and a save / restore in the middle
local a, b = walker(ALL), walker(ALL)
a:run(1.0)
b:run(0.5)
local snap = b:save()
b:run(0.5)
T.check("all options on: two runs end with the same hash", a:hash() == b:hash(), a:hash() .. " vs " .. b:hash())
local h1 = b:hash()
b:restore(snap)
b:run(0.5)
T.check("... and re-running from a restored snapshot gives it again", b:hash() == h1)
T.check("the walker is still walking", a:status() == "running")

-- refinement only around touch-downs
local st = a:stats()
T.check("some steps were refined", st.refined_steps > 0, tostring(st.refined_steps))
T.check("most steps were not (refinement stays local)", st.refined_steps < 0.5 * a:steps(),
  ("%d of %d"):format(st.refined_steps, a:steps()))
T.check("law evaluations are counted", st.law_evals > 0)

-- a scene without numerics = the engine's defaults written out
local plain = nms.load("human", { dt = 0.0005, numerics = { muscle_lead = 0, muscle_solver = "bracket" } })
nms.muscles.attach(plain, { gains = "nms_ref_robust" })
local off = nms.load("human", { dt = 0.0005, numerics = { muscle_lead = 0, muscle_solver = "bracket", refine = 1,
  delays = "step", contact_timing = "step" } })
nms.muscles.attach(off, { gains = "nms_ref_robust" })
plain:run(0.5)
off:run(0.5)
T.check("options switched off explicitly change nothing", plain:hash() == off:hash())
T.check("no step refined with refine = 1", off:stats().refined_steps == 0)

-- errors name the field
local function err(numerics)
  local ok, e = pcall(nms.load, "human", { numerics = numerics })
  return not ok and tostring(e) or ""
end
T.check("muscle_lead outside [0, 1] is an error", err({ muscle_lead = 2 }):find("numerics.muscle_lead", 1, true))
T.check("an unknown solver is an error", err({ muscle_solver = "euler" }):find("numerics.muscle_solver", 1, true))
T.check("an unknown delays value is an error", err({ delays = "late" }):find("numerics.delays", 1, true))
T.check("an unknown key is an error", err({ refine_everything = true }):find("refine_everything", 1, true))
T.finish()
