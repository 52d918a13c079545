-- nms.paper.data: the seed paper's experiments as data, defined once. Its four
-- configurations (NMS-ref and the spring replacements NMS-1, NMS-2, NMS-3),
-- its springs, when they engage, its Table (rows and printed values) and the
-- tolerances the findings and the regression scenes are held to.
--
-- Pure data (no other module is required here), so every layer can use it:
-- nms.gait (gait.paper, gait.paper_springs, gait.ROWS, gait.CONFIGS are these
-- tables), nms.muscles (muscles.spring's defaults), nms.walker (W.configs),
-- nms.paper.springs, nms.paper.run_config, nms.paper.findings, nms.run.regression and the scripts.
--
--   local P = require("nms.paper.data")
--   P.SPRINGS.GAS.k_N_per_m        -- 60e3 (N/m)
--   P.config("nms2").springs       -- {"SOL"}
--   P.TABLE["NMS-3"].ankle_p_max_W -- 304.7
local P = {}

-- The four configurations. key: the name scripts and -D flags use (also the
-- nms.paper.run_config.run key); name: the paper's; springs: the MTUs replaced by springs;
-- file: the scenario script scripts/<file>.lua and the regression scene
-- scenes/regress/<file>.lua of the configuration.
P.CONFIGS = {
  { key = "ref", name = "NMS-ref", file = "nms_ref", springs = {}, text = "the Geyer & Herr reflex walker" },
  { key = "nms1", name = "NMS-1", file = "nms1", springs = { "GAS" }, text = "GAS MTU replaced by a spring" },
  { key = "nms2", name = "NMS-2", file = "nms2", springs = { "SOL" }, text = "SOL MTU replaced by a spring" },
  { key = "nms3", name = "NMS-3", file = "nms3", springs = { "GAS", "SOL" }, text = "GAS and SOL MTUs replaced by springs" },
}

-- the paper's names in its column order ("NMS-ref", "NMS-1", ...)
P.NAMES = {}
local by = {}
for i, c in ipairs(P.CONFIGS) do
  P.NAMES[i] = c.name
  by[c.key] = c
  by[c.name] = c
end

-- P.config(key or name) -> the configuration; an unknown one is an error
-- naming the valid keys
function P.config(key)
  local c = by[key]
  if not c then
    error(("paper: unknown configuration '%s' (ref, nms1, nms2, nms3 or NMS-ref, NMS-1, NMS-2, NMS-3)"):format(
      tostring(key)), 2)
  end
  return c
end

-- P.find(key or name) -> the configuration or nil
function P.find(key) return by[key] end

-- The paper's springs (Methods, "Muscle-Tendon-Unit Replacement": its spring
-- fit of NMS-ref): F = k (l_mtu - l0)+.
P.SPRINGS = {
  GAS = { k_N_per_m = 60e3, l0_m = 0.440 },
  SOL = { k_N_per_m = 200e3, l0_m = 0.290 },
}
-- the springs take over after the third step
P.AFTER_STEPS = 3
-- the paper's analysed stride: the sixth step
P.STEP = 6

-- The seed's table "Global gait measures and ankle power analysis" (sixth
-- step, 80 kg) and the push-off onsets of its Results text: the rows ...
P.ROWS = {
  { key = "v_hat_mps", name = "v_HAT", unit = "m/s" },
  { key = "stride_time_s", name = "t_s", unit = "s" },
  { key = "duty_factor", name = "DF", unit = "-" },
  { key = "metabolic_w_per_kg", name = "E_metab", unit = "W/kg" },
  { key = "ankle_e_pos_J", name = "dE+", unit = "J" },
  { key = "ankle_e_neg_J", name = "dE-", unit = "J" },
  { key = "ankle_e_tot_J", name = "dE_tot", unit = "J" },
  { key = "ankle_p_max_W", name = "P_max", unit = "W" },
  { key = "ankle_p_min_W", name = "P_min", unit = "W" },
  { key = "ankle_ppa", name = "P_PA", unit = "-" },
  { key = "apo_onset_pct", name = "APO onset", unit = "% stride" },
  { key = "toe_off_pct", name = "toe-off", unit = "% stride" },
}

-- the ankle rows over the stance only (nms.gait.ankle_way: the caption says
-- stance, the text says stride), each against the same printed number
P.STANCE_ROWS = {
  { key = "ankle_e_pos_stance_J", name = "dE+ stance", unit = "J", paper = "ankle_e_pos_J" },
  { key = "ankle_e_neg_stance_J", name = "dE- stance", unit = "J", paper = "ankle_e_neg_J" },
  { key = "ankle_e_tot_stance_J", name = "dE_tot stance", unit = "J", paper = "ankle_e_tot_J" },
  { key = "ankle_p_max_stance_W", name = "P_max stance", unit = "W", paper = "ankle_p_max_W" },
  { key = "ankle_p_min_stance_W", name = "P_min stance", unit = "W", paper = "ankle_p_min_W" },
  { key = "ankle_ppa_stance", name = "P_PA stance", unit = "-", paper = "ankle_ppa" },
}

-- ... and the values it prints, per configuration name
local function col(v, t, df, e, ep, en, et, pmax, pmin, ppa, apo)
  return { v_hat_mps = v, stride_time_s = t, duty_factor = df, metabolic_w_per_kg = e,
    ankle_e_pos_J = ep, ankle_e_neg_J = en, ankle_e_tot_J = et, ankle_p_max_W = pmax,
    ankle_p_min_W = pmin, ankle_ppa = ppa, apo_onset_pct = apo }
end
P.TABLE = {
  ["NMS-ref"] = col(1.3, 1.2, 0.6, 5.9, 15.9, -10.8, 5.2, 157.5, -57.3, 2.8, 37),
  ["NMS-1"] = col(1.3, 1.2, 0.6, 5.5, 18.6, -13.1, 5.5, 142.0, -51.8, 2.7, 40),
  ["NMS-2"] = col(1.3, 1.2, 0.6, 5.3, 18.8, -21.3, -2.5, 288.8, -109.4, 2.6, nil),
  ["NMS-3"] = col(1.2, 1.1, 0.6, 4.7, 17.8, -23.1, -5.3, 304.7, -93.0, 3.2, nil),
  -- human: APO onset 45 % (Results); dE+ 14.6 J at 1.3 m/s for 70.9 kg
  -- (Lipfert 2014, quoted in the Results)
  human = { apo_onset_pct = 45, ankle_e_pos_J = 14.6, v_hat_mps = 1.3, mass_kg = 70.9 },
}

-- Tolerances of the findings (nms.paper.findings; stated in findings.md)
P.FINDING_TOL = {
  metab_drop_nms3 = { 0.15, 0.25 },   -- "by max. 20 %": the paper's 20 % +- 5 points
  pmax_ratio = { 1.5, 2.1 },          -- "1.8 times higher": held when Pmax/Pmax_ref is 1.5..2.1,
                                      -- at the sixth step and in the steady gait
  ref_apo_onset_max_pct = 45,         -- NMS-ref and NMS-1 push-off before the human's 45 % (paper: 37, 40 %)
}

-- Relative tolerances a regression scene gets for a metric when it is
-- created (nms.run.regression; an existing scene keeps its own)
P.REGRESS_TOL = {
  default = 0.02, ankle_e_tot_J = 0.05, ankle_ppa = 0.03, ankle_p_min_W = 0.03,
  apo_onset_pct = 0.03, toe_off_pct = 0.02, fall_time_s = 0.02, n_steps = 0, ankle_double_hump = 0,
}

return P
