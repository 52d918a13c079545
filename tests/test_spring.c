/* Tests of muscles/spring.c: the seed paper's linear MTU-replacement springs
 * and the robot's cable springs (force, torque sign, energy conservation). */
#include <math.h>
#include <stdio.h>

#include "geometry.h"
#include "spring.h"
#include "test.h"

#define DEG (3.14159265358979323846 / 180.0)

NMT_TEST(spring_linear_paper_fit) {
  double k, l0;
  /* seed paper: GAS 60 N/mm, 0.440 m; SOL 200 N/mm, 0.290 m */
  nmm_spring_default_paper(NMM_GAS, &k, &l0);
  CHECK(k == 60e3 && l0 == 0.440);
  /* 1 cm stretch: 60 000 N/m * 0.01 m = 600 N; tension only */
  CHECK_NEAR(nmm_linear_spring_force(k, l0, 0.450), 600.0, 1e-9);
  CHECK(nmm_linear_spring_force(k, l0, 0.430) == 0.0);
  CHECK(nmm_linear_spring_force(k, l0, 0.440) == 0.0);
  nmm_spring_default_paper(NMM_SOL, &k, &l0);
  CHECK(k == 200e3 && l0 == 0.290);
  /* no fit for other muscles: k = 0, l0 = l_opt + l_slack (VAS 0.08 + 0.23) */
  nmm_spring_default_paper(NMM_VAS, &k, &l0);
  CHECK(k == 0.0);
  CHECK_NEAR(l0, 0.31, 1e-15);
}

NMT_TEST(spring_linear_through_geometry) {
  /* SOL spring at ankle 70 deg through the default SOL geometry (r0 50 mm,
   * phi_max 110 deg, rho 0.5, l0_mtu 0.30): l = 0.30 + 0.025 (sin(-30) - sin(-40))
   * = 0.30 + 0.025*(-0.5 + 0.6427876) = 0.3035697 m; F = 200e3*(0.3035697 - 0.290)
   * = 2713.94 N; torque = F*0.05*cos(-40 deg) = 103.950 N m (plantar-flexing) */
  double k, l0, tau[3] = {0, 0, 0}, phi[3] = {70 * DEG, 0, 0};
  nmm_geometry g;
  nmm_spring_default_paper(NMM_SOL, &k, &l0);
  nmm_geometry_default(NMM_SOL, &g);
  double l = nmm_geometry_length(&g, 0.30, phi);
  CHECK_NEAR(l, 0.3035697, 1e-7);
  double F = nmm_linear_spring_force(k, l0, l);
  CHECK_NEAR(F, 2713.94, 0.01);
  nmm_geometry_torques(&g, phi, F, tau);
  CHECK_NEAR(tau[0], 103.950, 0.001);
}

NMT_TEST(spring_cable_robot_values) {
  /* robot SOL: k = 4.5 N/mm, pulley 13 mm, stretched by dorsiflexion (r < 0),
   * taut below 90 deg. At 80 deg: x = -0.013 * (-10 deg = -0.1745329 rad)
   * = 2.268928 mm, F = 4500 * 0.002268928 = 10.21018 N, torque = -F r = +0.1327323 N m
   * (plantar-flexing: it resists the dorsiflexion that stretched it) */
  nmm_cable sol = {1, {0, 0}, {-0.013, 0}, {90 * DEG, 0}, 4500};
  double th[3] = {80 * DEG, 180 * DEG, 180 * DEG}, tau[3] = {0, 0, 0};
  double F = nmm_cable_force(&sol, th);
  CHECK_NEAR(F, 10.21018, 1e-5);
  nmm_cable_torques(&sol, th, F, tau);
  CHECK_NEAR(tau[0], 0.1327323, 1e-7);
  CHECK(tau[1] == 0 && tau[2] == 0);
  CHECK_NEAR(nmm_cable_energy(&sol, th), 0.5 * 4500 * 0.002268928 * 0.002268928, 1e-9);
  th[0] = 95 * DEG; /* plantar-flexed past theta0: slack */
  CHECK(nmm_cable_force(&sol, th) == 0.0 && nmm_cable_energy(&sol, th) == 0.0);

  /* robot GAS: k = 1.4 N/mm, 13 mm at ankle (r < 0) and knee (r > 0: knee
   * extension stretches it). Ankle 80, knee 170 (theta0 90/180): x = 0.002268928 -
   * 0.002268928 = 0 -> slack. Knee 180: x = 2.268928 mm, F = 3.176499 N,
   * torques ankle +F*0.013 = 0.04129449, knee -0.04129449 */
  nmm_cable gas = {2, {0, 1}, {-0.013, 0.013}, {90 * DEG, 180 * DEG}, 1400};
  double t2[3] = {80 * DEG, 170 * DEG, 0}, tq[3] = {0, 0, 0};
  CHECK_NEAR(nmm_cable_force(&gas, t2), 0.0, 1e-12);
  t2[1] = 180 * DEG;
  F = nmm_cable_force(&gas, t2);
  CHECK_NEAR(F, 3.176499, 1e-6);
  nmm_cable_torques(&gas, t2, F, tq);
  CHECK_NEAR(tq[0], 0.04129449, 1e-8);
  CHECK_NEAR(tq[1], -0.04129449, 1e-8);
  /* conservative: tau_j = -dE/dtheta_j (central difference) */
  t2[0] = 75 * DEG;
  double t[3] = {0, 0, 0};
  nmm_cable_torques(&gas, t2, nmm_cable_force(&gas, t2), t);
  for (int j = 0; j < 2; j++) {
    double a[3] = {t2[0], t2[1], t2[2]}, b[3] = {t2[0], t2[1], t2[2]}, h = 1e-6;
    a[j] -= h;
    b[j] += h;
    CHECK_NEAR(t[j], -(nmm_cable_energy(&gas, b) - nmm_cable_energy(&gas, a)) / (2 * h), 1e-7);
  }
}

NMT_TEST(spring_cable_pendulum_energy) {
  /* A point mass m = 2 kg on a massless rod L = 0.5 m about a pivot (I = m L^2
   * = 0.5 kg m^2), no gravity, driven only by two antagonistic cables on the
   * pivot (joint 0): r = +20 mm taut above +0.05 rad and r = -20 mm taut below
   * -0.05 rad, k = 50 kN/m each (k r^2 = 20 N m/rad), so a 0.1 rad slack band
   * lies between them. From theta = 0, omega = 1 rad/s: E = 0.25 J, turning
   * points at 0.05 + sqrt(2*0.25/20) = 0.2081 rad, period = two crossings of the
   * band (2 * 0.1/1 s) + two half-oscillations on a cable (2 * pi sqrt(0.5/20))
   * = 0.2 + 0.9935 = 1.1935 s. Semi-implicit Euler at 10 us for 8 s (6.7
   * periods) must conserve E = I w^2/2 + sum of cable energies to 0.5 %. */
  nmm_cable c1 = {1, {0, 0}, {0.02, 0}, {0.05, 0}, 50e3};
  nmm_cable c2 = {1, {0, 0}, {-0.02, 0}, {-0.05, 0}, 50e3};
  const double I = 2.0 * 0.5 * 0.5, dt = 1e-5;
  double th[3] = {0, 0, 0}, w = 1.0;
  double E0 = 0.5 * I * w * w, maxerr = 0, maxth = 0;
  int crossings = 0;
  for (int i = 0; i < 800000; i++) {
    double tau[3] = {0, 0, 0};
    nmm_cable_torques(&c1, th, nmm_cable_force(&c1, th), tau);
    nmm_cable_torques(&c2, th, nmm_cable_force(&c2, th), tau);
    w += dt * tau[0] / I;
    double prev = th[0];
    th[0] += dt * w;
    if (prev < 0 && th[0] >= 0) crossings++;
    double E = 0.5 * I * w * w + nmm_cable_energy(&c1, th) + nmm_cable_energy(&c2, th);
    maxerr = fmax(maxerr, fabs(E - E0) / E0);
    maxth = fmax(maxth, fabs(th[0]));
  }
  CHECK(maxerr < 0.005);
  CHECK_NEAR(maxth, 0.05 + sqrt(2 * 0.25 / 20.0), 1e-3);
  /* 8 s / 1.1935 s = 6.70 periods: 6 upward zero crossings */
  CHECK(crossings == 6);
  if (nmt_current_failed())
    printf("    max rel energy error %g, max |theta| %g, crossings %d\n", maxerr, maxth, crossings);
}
