/* Tests of the coupled-oscillator CPG (muscles/cpg.c). */
#include <string.h>

#include "cpg.h"
#include "test.h"

#define PI 3.14159265358979323846

/* wrap an angle difference into (-π, π] */
static double wrap_pi(double a) {
  a = fmod(a, 2.0 * PI);
  if (a > PI) a -= 2.0 * PI;
  if (a <= -PI) a += 2.0 * PI;
  return a;
}

/* deterministic LCG (no time seeding): uniform in [0, 1) */
static double lcg(unsigned long *s) {
  *s = *s * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static void single(nmn_cpg_params *p, int n, double f) {
  memset(p, 0, sizeof *p);
  p->n = n;
  p->freq = f;
  p->harmonics = 1;
  p->conv = 1.0;
  for (int i = 0; i < n; i++) {
    p->amp[i] = 1.0;
    p->a[i][0] = 1.0;
  }
}

/* uncoupled: θ(t) = θ0 + 2π f t (RK4 is exact for a constant rate) */
NMT_TEST(cpg_uncoupled_phase_advance) {
  nmn_cpg_params p;
  nmn_cpg c;
  single(&p, 3, 1.3);
  const double th0[3] = {0.0, 1.0, -2.5};
  nmn_cpg_init(&c, &p, th0);
  for (int k = 0; k < 10000; k++) nmn_cpg_step(&c, &p, 1e-3, NULL);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(nmn_cpg_phase(&c, i), th0[i] + 2.0 * PI * 1.3 * 10.0, 1e-9);
    CHECK(c.theta[i] >= 0.0 && c.theta[i] < 2.0 * PI);
  }
  CHECK(c.cycles[0] == 13); /* 13 whole turns in 10 s at 1.3 Hz */
  CHECK_NEAR(c.time, 10.0, 1e-9);
}

/* two oscillators with φ = π settle in antiphase from random starts, and
 * keep the common frequency: dψ/dt = 2w sin ψ, stable at ψ = π */
NMT_TEST(cpg_antiphase_convergence) {
  nmn_cpg_params p;
  nmn_cpg c;
  unsigned long seed = 12345;
  single(&p, 2, 1.0);
  p.w[0][1] = p.w[1][0] = 3.0;
  p.phi[0][1] = PI;
  p.phi[1][0] = -PI;
  for (int trial = 0; trial < 20; trial++) {
    double th0[2] = {2.0 * PI * lcg(&seed), 2.0 * PI * lcg(&seed)};
    /* avoid the unstable in-phase equilibrium itself */
    if (fabs(wrap_pi(th0[1] - th0[0])) < 1e-3) th0[1] += 0.1;
    nmn_cpg_init(&c, &p, th0);
    for (int k = 0; k < 10000; k++) nmn_cpg_step(&c, &p, 1e-3, NULL);
    double psi = nmn_cpg_phase(&c, 1) - nmn_cpg_phase(&c, 0);
    CHECK_NEAR(fabs(wrap_pi(psi)), PI, 1e-6);
    /* once locked, each advances at 2πf */
    double a0 = nmn_cpg_phase(&c, 0);
    for (int k = 0; k < 1000; k++) nmn_cpg_step(&c, &p, 1e-3, NULL);
    CHECK_NEAR(nmn_cpg_phase(&c, 0) - a0, 2.0 * PI, 1e-6);
  }
}

/* the Fourier output reproduces the coefficients:
 * out = x + r Σ (A_k cos kθ + B_k sin kθ), here at θ = π/3 */
NMT_TEST(cpg_fourier_output) {
  nmn_cpg_params p;
  nmn_cpg c;
  double out[2];
  single(&p, 2, 1.0);
  p.harmonics = 3;
  p.a[0][0] = 0.5;
  p.b[0][1] = 0.2;
  p.a[0][2] = -0.1;
  p.b[0][2] = 0.05;
  p.amp[0] = 0.8;
  p.offset[0] = 0.1;
  p.b[1][0] = 1.0; /* pure sine on oscillator 1 */
  p.a[1][0] = 0.0;
  p.offset[1] = -0.3;
  const double th0[2] = {PI / 3.0, PI / 2.0};
  nmn_cpg_init(&c, &p, th0);
  nmn_cpg_output(&c, &p, out);
  double t = PI / 3.0;
  double want = 0.1 + 0.8 * (0.5 * cos(t) + 0.2 * sin(2 * t) - 0.1 * cos(3 * t) +
                             0.05 * sin(3 * t));
  CHECK_NEAR(out[0], want, 1e-14);
  CHECK_NEAR(out[0], 0.1 + 0.8 * (0.25 + 0.1 * sqrt(3.0) + 0.1), 1e-14);
  CHECK_NEAR(out[1], -0.3 + 1.0, 1e-14);
  /* harmonics above p.harmonics are ignored */
  p.a[0][3] = 100.0;
  nmn_cpg_output(&c, &p, out);
  CHECK_NEAR(out[0], want, 1e-14);
}

/* amplitude and offset: exact r(t) = R + (r0 - R) e^{-a t} */
NMT_TEST(cpg_amplitude_convergence) {
  nmn_cpg_params p;
  nmn_cpg c;
  single(&p, 1, 0.0); /* f = 0: θ stays 0, out = x + r */
  p.conv = 2.0;
  nmn_cpg_init(&c, &p, NULL); /* r = 1, x = 0 */
  p.amp[0] = 0.4;
  p.offset[0] = 0.2;
  double out[1];
  for (int k = 0; k < 250; k++) nmn_cpg_step(&c, &p, 2e-3, out);
  double e = exp(-2.0 * 0.5);
  CHECK_NEAR(c.r[0], 0.4 + (1.0 - 0.4) * e, 1e-12);
  CHECK_NEAR(c.x[0], 0.2 + (0.0 - 0.2) * e, 1e-12);
  CHECK_NEAR(out[0], c.x[0] + c.r[0], 1e-14);
}

/* biped: starts locked (L/R antiphase, knee lagging its hip), stays locked,
 * and the cos pattern makes the right hip the negative of the left */
NMT_TEST(cpg_biped_locked) {
  nmn_cpg_params p;
  nmn_cpg c;
  double out[4];
  char err[100];
  const double lag = 1.2;
  nmn_cpg_biped(&p, 1.0, lag);
  CHECK(nmn_cpg_check(&p, err, sizeof err) == 0);
  nmn_cpg_init(&c, &p, NULL);
  int bad = 0;
  for (int k = 0; k < 3000; k++) {
    nmn_cpg_step(&c, &p, 1e-3, out);
    if (fabs(out[NMN_CPG_R_HIP] + out[NMN_CPG_L_HIP]) > 1e-9) bad++;
    if (fabs(out[NMN_CPG_R_KNEE] + out[NMN_CPG_L_KNEE]) > 1e-9) bad++;
  }
  CHECK(bad == 0);
  double lh = nmn_cpg_phase(&c, NMN_CPG_L_HIP), lk = nmn_cpg_phase(&c, NMN_CPG_L_KNEE);
  double rh = nmn_cpg_phase(&c, NMN_CPG_R_HIP), rk = nmn_cpg_phase(&c, NMN_CPG_R_KNEE);
  CHECK_NEAR(wrap_pi(lh - lk), lag, 1e-9);
  CHECK_NEAR(wrap_pi(rh - rk), lag, 1e-9);
  CHECK_NEAR(fabs(wrap_pi(rh - lh)), PI, 1e-9);
  CHECK_NEAR(lh, 2.0 * PI * 3.0, 1e-9); /* 3 cycles in 3 s at 1 Hz */
}

/* biped from a perturbed start returns to the locked pattern */
NMT_TEST(cpg_biped_recovers) {
  nmn_cpg_params p;
  nmn_cpg c;
  nmn_cpg_biped(&p, 1.0, 0.8);
  const double th0[4] = {0.3, 2.0, 0.1, 5.0};
  nmn_cpg_init(&c, &p, th0);
  for (int k = 0; k < 10000; k++) nmn_cpg_step(&c, &p, 1e-3, NULL);
  double lh = nmn_cpg_phase(&c, 0), lk = nmn_cpg_phase(&c, 1);
  double rh = nmn_cpg_phase(&c, 2), rk = nmn_cpg_phase(&c, 3);
  CHECK_NEAR(wrap_pi(lh - lk), 0.8, 1e-6);
  CHECK_NEAR(wrap_pi(rh - rk), 0.8, 1e-6);
  CHECK_NEAR(fabs(wrap_pi(rh - lh)), PI, 1e-6);
}

NMT_TEST(cpg_check_rejects) {
  nmn_cpg_params p;
  char err[100];
  nmn_cpg_biped(&p, 1.0, 0.5);
  p.n = 9;
  CHECK(nmn_cpg_check(&p, err, sizeof err) == -1);
  nmn_cpg_biped(&p, 1.0, 0.5);
  p.harmonics = 7;
  CHECK(nmn_cpg_check(&p, err, sizeof err) == -1);
  nmn_cpg_biped(&p, 1.0, 0.5);
  p.w[1][0] = NAN;
  CHECK(nmn_cpg_check(&p, NULL, 0) == -1);
  nmn_cpg_biped(&p, -1.0, 0.5);
  CHECK(nmn_cpg_check(&p, err, sizeof err) == -1);
  CHECK(strstr(err, "freq") != NULL);
}
