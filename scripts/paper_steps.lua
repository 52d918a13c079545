-- The paper's Table step by step: the four configurations of make paper
-- (NMS-ref, NMS-1, NMS-2, NMS-3; the paper's springs on after the third
-- step), each run once, then every step from -D from to -D to taken as the
-- analysed stride in place of the sixth: how many of the Table's 36 cells
-- are within 10 % of the paper there, and each configuration's stance Pmax.
-- Shows where the start-up transient ends (docs/RESULTS.md "NMS-ref").
--   build/nms run scripts/paper_steps.lua [-D from=3] [-D to=13] [-D duration=16]
--       [-D gains=NAME] [-D after_steps=3] [-D integration=implicit|explicit] [-D dt=S] [-D workers=2]
--       [-D model=NAME|path] (the human scene, nms.walker.scene())
-- (-D integration=explicit -D dt=0.0000078125: the converged step, as make paper)
-- Writes steps.csv (step, cells, and per configuration v, Pmax, dE+) and prints it.
local P = require("nms.paper.data")
local SF = require("nms.paper.springs")
local F = require("nms.paper.findings")
local W = nms.walker
nms.declare_params({ "from", "to", "duration", "gains", "after_steps", "integration", "dt", "workers", "model" })
local from, to = nms.param("from", 3), nms.param("to", 13)
local o = { gains = nms.param("gains", W.DEFAULT_GAINS), after_steps = nms.param("after_steps", P.AFTER_STEPS) }
local duration = nms.param("duration", 16)
local springs = SF.springs(o)

local runs, errs = nms.parallel.map(function(c)
  local _, sim = W.run({ gains = o.gains, muscles = SF.muscles(c, springs, o), duration = duration,
    dt = nms.params.dt, out = nms.out_dir .. "/" .. c.key })
  local per = {}
  for k = from, to do per[k] = W.measure(sim, { step = k }) or false end
  return { walked = sim:status() == "running", per = per }
end, P.CONFIGS, { workers = nms.params.workers, timeout_s = 60 + 20 * duration })
local names = {}
for i, c in ipairs(P.CONFIGS) do
  names[i] = c.key
  if type(runs[i]) ~= "table" then runs[i] = { walked = false, per = {} } end
end

local head = { "step", "cells_within_10pct" }
for _, c in ipairs(P.CONFIGS) do
  for _, k in ipairs({ "v", "pmax_W", "e_pos_J" }) do head[#head + 1] = c.key .. "_" .. k end
end
local lines = { table.concat(head, ",") }
print(("paper_steps: gains %s, springs on after step %d, %g s, ground integration %s, dt %s"):format(o.gains,
  o.after_steps, duration, W.integration() or "the scene's", tostring(nms.params.dt or "the scene's")))
local columns = {}
for _, c in ipairs(P.CONFIGS) do columns[#columns + 1] = ("%-8s"):format(c.name) end
print("step  cells  " .. table.concat(columns, " ") .. "  (stance Pmax, W)")
for k = from, to do
  local res, row, pm = {}, { tostring(k) }, {}
  for i, c in ipairs(P.CONFIGS) do res[c.key] = { walked = runs[i].walked, metrics = runs[i].per[k] or {} } end
  local n = F.cells(res, 0.10)
  row[2] = tostring(n)
  for _, c in ipairs(P.CONFIGS) do
    local m = res[c.key].metrics
    for _, key in ipairs({ "v_hat_mps", "ankle_p_max_stance_W", "ankle_e_pos_stance_J" }) do
      row[#row + 1] = m[key] and ("%.4g"):format(m[key]) or ""
    end
    pm[#pm + 1] = ("%-8s"):format(m.ankle_p_max_stance_W and ("%.1f"):format(m.ankle_p_max_stance_W) or "-")
  end
  lines[#lines + 1] = table.concat(row, ",")
  print(("%4d  %2d/36  %s"):format(k, n, table.concat(pm, " ")))
end
nms.write_file(nms.out_dir .. "/steps.csv", table.concat(lines, "\n") .. "\n")
print("outputs in " .. nms.out_dir .. "/")
nms.fail_parts("paper_steps", errs, #P.CONFIGS, names)
