-- Reflex gains of the seed paper's NMS-ref (table "Muscle reflex gains for
-- NMS-ref", Buchmann et al.); every other parameter from Geyer & Herr 2010
-- Table I. Force gains are per F_max of the muscle.
return {
  k_phi = 4.25, G_HAMHFL = 3, G_GAS = 1.10, G_TA = 1.10, G_VAS = 1.15,
  G_SOLTA = 0.3, G_SOL = 1.2, G_HFL = 0.35, G_HAM = 0.65, G_GLU = 0.4,
}
