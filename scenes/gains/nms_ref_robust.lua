-- Reflex gains that carry NMS-ref AND NMS-1/2/3 (the paper's springs) in this
-- engine. Found by: nms run scripts/optimize_ref.lua -D method=cmaes -D robust=1
--   -D start=seed_ref -D generations=60 -D population=12 -D workers=2 -D seed=1
-- (the seed's cost J on NMS-ref, tuned w4, plus the seed's fall penalty for
-- each of NMS-1/2/3 that falls within 10 s; see README "Gains").
return {
  G_GAS = 1.1911619981245933,
  G_GLU = 0.11072836541380615,
  G_HAM = 0.66613231204230217,
  G_HAMHFL = 11.635216569340296,
  G_HFL = 0.57112152803765204,
  G_SOL = 1.1852182331188141,
  G_SOLTA = 0.23555750863445468,
  G_TA = 1.3017670304044908,
  G_VAS = 1.5959012140572901,
  S0 = 0.01,
  S0_BAL = 0.050000000000000003,
  S0_VAS = 0.089999999999999997,
  delta_S = 0.25,
  k_bw = 1.2,
  k_d = 0.25,
  k_lean = 1.1499999999999999,
  k_p = 1.9099999999999999,
  k_phi = 4.7062430585262032,
  l_off_HAM = 0.84999999999999998,
  l_off_HFL = 0.59999999999999998,
  l_off_TA = 0.70999999999999996,
  load_tau = 0.02,
  phi_k_off = 2.9700000000000002,
  stance_delay = 0.01,
  t_l = 0.02,
  t_m = 0.01,
  t_s = 0.0050000000000000001,
  theta_ref = 0.105,
}
