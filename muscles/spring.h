/* Passive springs that replace MTUs (seed paper, section "Muscle-Tendon-Unit
 * Replacement"): (a) a linear spring on the MTU path of the simulation, (b) a
 * cable spring on pulleys for the robot. Pure functions, SI units, no checks:
 * range validation of scene data is the engine's job (ranges are given below). */
#ifndef NMM_SPRING_H
#define NMM_SPRING_H

#include "mtu.h"

/* Force [N] of a linear tension-only spring replacing an MTU: k (lmtu - l0)
 * while stretched (lmtu > l0), else 0. k [N/m] >= 0, l0 [m] > 0, lmtu [m] from
 * nmm_geometry_length(). Its joint torques go through the muscle's
 * nmm_geometry (the paper uses r = r0 cos(phi - phi_max), r0 = 50 mm,
 * phi_max = 110 deg ankle / 140 deg knee: the default GAS/SOL geometry). */
double nmm_linear_spring_force(double k, double l0, double lmtu);

/* The paper's fit: GAS k = 60 N/mm, l0 = 0.440 m; SOL k = 200 N/mm,
 * l0 = 0.290 m (returned in N/m and m). Other muscles have no fit: k = 0 and
 * l0 = l_opt + l_slack of the muscle. */
void nmm_spring_default_paper(nmm_muscle m, double *k, double *l0);

/* A cable spring over one or two pulleys (the robot's SOL/GAS springs). The
 * cable stretch is x = sum_j r[j] (theta[joint[j]] - theta0[j]); the cable is
 * taut for x > 0. Ranges: n in {1, 2}; joint[j] in 0..2; |r[j]| [m] a pulley
 * radius (sign chooses which rotation stretches the cable: r > 0 stretches it
 * as the angle increases); theta0 [rad] the angle at which the cable becomes
 * taut; k [N/m] >= 0. POD. */
typedef struct nmm_cable {
  int n;
  int joint[2];
  double r[2];      /* m, signed */
  double theta0[2]; /* rad */
  double k;         /* N/m */
} nmm_cable;

/* Cable tension [N]: k max(0, x), theta[3] joint angles [rad]. */
double nmm_cable_force(const nmm_cable *c, const double theta[3]);

/* ADDS the joint torques [N m] of a cable tension F [N]: tau[joint[j]] -= F r[j].
 * Sign: the torque opposes the rotation that stretches the cable, so the
 * spring is conservative with potential nmm_cable_energy (tau = -dE/dtheta). */
void nmm_cable_torques(const nmm_cable *c, const double theta[3], double F, double tau[3]);

/* Elastic energy [J] stored in the cable: 0.5 k max(0, x)^2. */
double nmm_cable_energy(const nmm_cable *c, const double theta[3]);

#endif
