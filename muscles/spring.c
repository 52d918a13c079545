/* Passive MTU replacements of the seed paper ("Power to the springs", section
 * "Muscle-Tendon-Unit Replacement" for the simulation springs, "robot" section
 * for the cable springs).
 *
 * Design notes
 * - Both springs are tension-only (a spring on a cable cannot push): force is
 *   k max(0, stretch). The paper's simulation spring is switched on and off
 *   with the foot's ground contact; that switching is the engine's job.
 * - The cable's stretch is linear in the joint angles (fixed pulley radii), so
 *   its torque -F r_j is exactly -dE/dtheta_j of E = 0.5 k x^2: the cable
 *   stores and returns energy without loss, which test_spring checks. The
 *   paper's robot ankle-power formula, P = phi_dot (k_SOL r^2 alpha_A +
 *   k_GAS r^2 (alpha_A - alpha_K)), has this form (torque k r^2 times the
 *   stretch angle, GAS with equal ankle and knee pulleys); its angle signs are
 *   the robot's, so map them onto r[j] and theta0[j] when building a cable. */
#include "spring.h"

/* seed paper, MTU replacement: F_s = k (l_mtu - l0) when stretched */
double nmm_linear_spring_force(double k, double l0, double lmtu) {
  double x = lmtu - l0;
  return x > 0.0 ? k * x : 0.0;
}

void nmm_spring_default_paper(nmm_muscle m, double *k, double *l0) {
  /* seed paper: l0,GAS = 0.440 m, k_GAS = 60 N/mm, l0,SOL = 0.290 m, k_SOL = 200 N/mm */
  if (m == NMM_GAS) {
    *k = 60e3;
    *l0 = 0.440;
  } else if (m == NMM_SOL) {
    *k = 200e3;
    *l0 = 0.290;
  } else {
    nmm_mtu_params p;
    nmm_mtu_default_params(m, &p);
    *k = 0.0;
    *l0 = p.l_opt + p.l_slack;
  }
}

/* cable stretch x = sum_j r_j (theta_j - theta0_j) */
static double cable_stretch(const nmm_cable *c, const double theta[3]) {
  double x = 0.0;
  for (int j = 0; j < c->n && j < 2; j++) x += c->r[j] * (theta[c->joint[j]] - c->theta0[j]);
  return x;
}

double nmm_cable_force(const nmm_cable *c, const double theta[3]) {
  double x = cable_stretch(c, theta);
  return x > 0.0 ? c->k * x : 0.0;
}

void nmm_cable_torques(const nmm_cable *c, const double theta[3], double F, double tau[3]) {
  (void)theta; /* fixed pulley radii: the arm does not depend on the angle */
  for (int j = 0; j < c->n && j < 2; j++) tau[c->joint[j]] -= F * c->r[j];
}

double nmm_cable_energy(const nmm_cable *c, const double theta[3]) {
  double x = cable_stretch(c, theta);
  return x > 0.0 ? 0.5 * c->k * x * x : 0.0;
}
