/* Tests of the reflex layer (muscles/reflex.c): each law on synthetic
 * sensors against hand-computed stimulations (shared/model/geyer2010.md
 * §7-§8, Table I values), the phase logic on scripted contact sequences,
 * and the gain table. dt = 1 ms unless stated: t_l = 20, t_m = 10, t_s = 5,
 * stance_delay = 10 steps. */
#include <string.h>

#include "reflex.h"
#include "test.h"

/* §5.2 [MI] F_max (N) and l_opt (m), nmn order SOL TA GAS VAS HAM GLU HFL */
static const double FMAX[NMM_MUSCLE_COUNT] = {4000, 800, 1500, 6000, 3000, 1500, 2000};
static const double LOPT[NMM_MUSCLE_COUNT] = {0.04, 0.06, 0.05, 0.08, 0.10, 0.11, 0.11};
#define BW 784.8  /* 80 kg · 9.81 [NMM] */
#define HATW 524.8 /* m_HAT g [SL] */
#define DT 1e-3
#define TOL 1e-12

static nmn_reflex R;
static nmn_reflex R2;
/* the delay samples of R and R2 (P.nsamples used): room for the longest
 * delays of the tests at their smallest step */
static double BUF[1 << 16], BUF2[1 << 16];
static nmn_reflex_params P; /* the constants of the last start() */

/* neutral sensors: no force, lengths at their offsets (length terms 0),
 * knee flexed below phi_k_off, trunk at theta_ref, no contact */
static void neutral(nmn_sensors *s, const nmn_gains *g) {
  memset(s, 0, sizeof *s);
  for (int leg = 0; leg < 2; leg++) {
    for (int m = 0; m < NMM_MUSCLE_COUNT; m++) s->lce[leg][m] = LOPT[m];
    s->lce[leg][NMN_TA] = g->l_off_TA * LOPT[NMN_TA];
    s->lce[leg][NMN_HFL] = g->l_off_HFL * LOPT[NMN_HFL];
    s->lce[leg][NMN_HAM] = g->l_off_HAM * LOPT[NMN_HAM];
    s->phi_knee[leg] = 2.9;
  }
  s->theta = g->theta_ref;
}

static void start(nmn_reflex *r, const nmn_gains *g, double dt) {
  nmn_reflex_params_init(&P, g, FMAX, LOPT, BW, HATW, dt);
  nmn_reflex_init(r, &P, r == &R2 ? BUF2 : BUF);
}

/* n steps with constant sensors; stim holds the last step's output */
static void run(nmn_reflex *r, const nmn_gains *g, const nmn_sensors *s, int n,
                double stim[2][NMM_MUSCLE_COUNT]) {
  for (int k = 0; k < n; k++) nmn_reflex_step(r, &P, g, s, r == &R2 ? BUF2 : BUF, stim);
}

/* the paper appendix's wiring (8.1), which most tests below compute by
 * hand; reflex_hip_simulink_wiring and reflex_default_is_simulink cover the
 * default [SL] form */
static void gains(nmn_gains *g) {
  nmn_gains_default(g);
  g->hip_wiring = NMN_WIRING_PAPER;
  g->load_norm = NMN_LOAD_BODYWEIGHT;
  g->load_tau = 0.0; /* exact loads unless a test is about the filter */
}

/* ---- gain table ---- */

/* Table I values [T1] §8.3 and the seed's NMS-ref set §8.5 */
NMT_TEST(reflex_gains_table_values) {
  nmn_gains g, s;
  nmn_gains_default(&g);
  CHECK(g.G_SOL == 1.2 && g.G_TA == 1.1 && g.l_off_TA == 0.71 && g.G_SOLTA == 0.3);
  CHECK(g.G_GAS == 1.1 && g.S0_VAS == 0.09 && g.G_VAS == 1.15 && g.k_phi == 2.0);
  CHECK(g.phi_k_off == 2.97 && g.S0_BAL == 0.05 && g.k_p == 1.91 && g.theta_ref == 0.105);
  CHECK(g.k_d == 0.25 && g.k_bw == 1.2 && g.delta_S == 0.25 && g.G_HAM == 0.65);
  CHECK(g.G_GLU == 0.4 && g.G_HFL == 0.35 && g.l_off_HFL == 0.6 && g.G_HAMHFL == 4.0);
  CHECK(g.l_off_HAM == 0.85 && g.k_lean == 1.15 && g.S0 == 0.01);
  CHECK(g.t_l == 0.020 && g.t_m == 0.010 && g.t_s == 0.005 && g.stance_delay == 0.010);
  CHECK(g.hip_wiring == NMN_WIRING_SIMULINK && g.load_norm == NMN_LOAD_HAT); /* [SL], the seed's model */
  nmn_gains_seed_ref(&s);
  CHECK(s.k_phi == 4.25 && s.G_HAMHFL == 3.0);
  /* the other 8 seed gains equal Table I; nothing else changes */
  s.k_phi = g.k_phi;
  s.G_HAMHFL = g.G_HAMHFL;
  CHECK(memcmp(&s, &g, sizeof g) == 0);
  CHECK(nmn_gain_count == 28);
}

/* every row: its default inside [lo, hi], offsets distinct, find() exact */
NMT_TEST(reflex_gains_table_rows) {
  nmn_gains g;
  nmn_gains_default(&g);
  for (int i = 0; i < nmn_gain_count; i++) {
    const nmn_gain_info *e = &nmn_gain_table[i];
    CHECK(e->lo <= e->def && e->def <= e->hi);
    CHECK(isfinite(e->hi));
    CHECK(*nmn_gain_ptr(&g, i) == e->def);
    CHECK(nmn_gain_find(e->name) == i);
    for (int j = 0; j < i; j++) CHECK(nmn_gain_table[j].offset != e->offset);
    CHECK(e->offset + sizeof(double) <= offsetof(nmn_gains, hip_wiring));
  }
  CHECK(nmn_gain_find("G_sol") == -1);
  CHECK(nmn_gain_find("") == -1);
}

NMT_TEST(reflex_gains_check) {
  nmn_gains g;
  char err[160];
  nmn_gains_default(&g);
  CHECK(nmn_gains_check(&g, 0.05e-3, err, sizeof err) == 0);
  g.G_VAS = NAN;
  CHECK(nmn_gains_check(&g, 1e-3, err, sizeof err) == -1);
  CHECK(strstr(err, "G_VAS") != NULL);
  nmn_gains_default(&g);
  g.t_s = -0.001;
  CHECK(nmn_gains_check(&g, 1e-3, err, sizeof err) == -1);
  CHECK(strstr(err, "t_s") != NULL);
  nmn_gains_default(&g);
  g.t_l = 0.5; /* 10000 samples at 0.05 ms: fine, the lines are sized by the delays */
  CHECK(nmn_gains_check(&g, 0.05e-3, err, sizeof err) == 0);
  CHECK(nmn_gains_check(&g, 1e-7, err, sizeof err) == -1); /* 5e6 samples > NMN_DELAY_MAX */
  CHECK(strstr(err, "t_l") != NULL);
  CHECK(nmn_gains_check(&g, 0.0, NULL, 0) == 0); /* dt 0: no capacity check */
  nmn_gains_default(&g);
  g.hip_wiring = 7;
  CHECK(nmn_gains_check(&g, 1e-3, err, sizeof err) == -1);
}

/* ---- stance laws §8.1 ---- */

/* SOL, F_SOL = 2000 N = 0.5 F_max: 0.01 + 1.2·0.5 = 0.61 from t = 20 ms
 * (t_l), 0.01 before (delay output 0 [SL]); dt = 0.05 ms -> 400 samples */
NMT_TEST(reflex_sol_after_long_delay) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.F[0][NMN_SOL] = 2000.0;
  start(&R, &g, 0.05e-3);
  run(&R, &g, &s, 400, st); /* steps 0..399: t = 0 ... 19.95 ms */
  CHECK(nmn_reflex_stance(&R, 0));
  CHECK_NEAR(st[0][NMN_SOL], 0.01, TOL);
  run(&R, &g, &s, 1, st); /* step 400: t = 20 ms */
  CHECK_NEAR(st[0][NMN_SOL], 0.01 + 1.2 * 0.5, TOL);
  CHECK_NEAR(st[0][NMN_SOL], 0.61, TOL);
  /* the right leg (no contact) stays at S0 whatever its SOL force */
  CHECK_NEAR(st[1][NMN_SOL], 0.01, TOL);
}

/* TA: 0.01 + 1.1·{L - 0.71}+ - 0.3·F_SOL; L = 0.91 -> +0.22 */
NMT_TEST(reflex_ta_sol_inhibition) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.lce[0][NMN_TA] = s.lce[1][NMN_TA] = 0.91 * LOPT[NMN_TA];
  s.F[0][NMN_SOL] = s.F[1][NMN_SOL] = 2000.0;
  start(&R, &g, DT);
  run(&R, &g, &s, 30, st);
  CHECK_NEAR(st[0][NMN_TA], 0.01 + 1.1 * 0.2 - 0.3 * 0.5, 1e-12); /* 0.08 */
  /* swing leg: the same length term, no SOL inhibition */
  CHECK_NEAR(st[1][NMN_TA], 0.01 + 1.1 * 0.2, 1e-12); /* 0.23 */
  /* F_SOL = F_max: 0.01 + 0.22 - 0.3 < 0.01 -> clipped at 0.01 */
  s.F[0][NMN_SOL] = 4000.0;
  run(&R, &g, &s, 30, st);
  CHECK_NEAR(st[0][NMN_TA], 0.01, TOL);
  /* length below the offset is rectified: no negative length drive */
  s.F[0][NMN_SOL] = 0.0;
  s.lce[0][NMN_TA] = 0.5 * LOPT[NMN_TA];
  run(&R, &g, &s, 30, st);
  CHECK_NEAR(st[0][NMN_TA], 0.01, TOL);
}

/* GAS: 0.01 + 1.1·0.5 = 0.56; SOL clipped at 1 for F = 2 F_max */
NMT_TEST(reflex_gas_and_clip_high) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.F[0][NMN_GAS] = 750.0;
  s.F[0][NMN_SOL] = 8000.0; /* 0.01 + 1.2·2 = 2.41 -> 1 */
  start(&R, &g, DT);
  run(&R, &g, &s, 21, st);
  CHECK_NEAR(st[0][NMN_GAS], 0.56, 1e-12);
  CHECK(st[0][NMN_SOL] == 1.0);
  /* every output of both legs inside [0.01, 1] */
  for (int leg = 0; leg < 2; leg++)
    for (int m = 0; m < NMM_MUSCLE_COUNT; m++) CHECK(st[leg][m] >= 0.01 && st[leg][m] <= 1.0);
}

/* VAS: 0.09 + 1.15·F_VAS - k_phi·Δφ_k; the knee term only when
 * phi > 2.97 AND dphi > 0 (§7.2), delayed t_m */
NMT_TEST(reflex_vas_knee_gate) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.F[0][NMN_VAS] = 3000.0;
  start(&R, &g, DT);
  run(&R, &g, &s, 25, st);
  CHECK_NEAR(st[0][NMN_VAS], 0.09 + 1.15 * 0.5, 1e-12); /* 0.665 */
  /* hyperextended and extending: -2·0.1 after exactly 10 steps */
  s.phi_knee[0] = 2.97 + 0.1;
  s.dphi_knee[0] = 0.5;
  run(&R, &g, &s, 10, st);
  CHECK_NEAR(st[0][NMN_VAS], 0.665, 1e-12);
  run(&R, &g, &s, 1, st);
  CHECK_NEAR(st[0][NMN_VAS], 0.665 - 2.0 * 0.1, 1e-9); /* 0.465 */
  /* beyond the offset but flexing: no inhibition */
  s.dphi_knee[0] = -0.5;
  run(&R, &g, &s, 11, st);
  CHECK_NEAR(st[0][NMN_VAS], 0.665, 1e-12);
  /* extending but below the offset: no inhibition */
  s.phi_knee[0] = 2.9;
  s.dphi_knee[0] = 0.5;
  run(&R, &g, &s, 11, st);
  CHECK_NEAR(st[0][NMN_VAS], 0.665, 1e-12);
}

/* paper hip wiring §8.1: load = 1.2·784.8/784.8 = 1.2,
 * forward lean Δθ = 0.1, θ̇ = 0.2: PD = 0.191 + 0.05 = 0.241 */
NMT_TEST(reflex_hip_paper_wiring) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.load[0] = BW;
  s.theta = g.theta_ref + 0.1;
  s.dtheta = 0.2;
  start(&R, &g, DT);
  run(&R, &g, &s, 20, st);
  CHECK_NEAR(st[0][NMN_HAM], 0.05 + 0.241 * 1.2, 1e-12);                     /* 0.3392 */
  CHECK_NEAR(st[0][NMN_GLU], 0.05 + (0.68 * 1.91 * 0.1 + 0.25 * 0.2) * 1.2, 1e-12); /* 0.265856 */
  CHECK_NEAR(st[0][NMN_HFL], 0.05, 1e-12);
  /* backward lean Δθ = -0.2, θ̇ = 0: PD = -0.382 drives HFL only */
  s.theta = g.theta_ref - 0.2;
  s.dtheta = 0.0;
  run(&R, &g, &s, 10, st);
  CHECK_NEAR(st[0][NMN_HAM], 0.05, 1e-12);
  CHECK_NEAR(st[0][NMN_GLU], 0.05, 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], 0.05 + 0.382 * 1.2, 1e-12); /* 0.5084 */
}

/* [SL] hip wiring §8.4 with HAT load normalisation (gain 1 per m_HAT g):
 * load 2 m_HAT g -> 2; PD = 0.241 */
NMT_TEST(reflex_hip_simulink_wiring) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  g.hip_wiring = NMN_WIRING_SIMULINK;
  g.load_norm = NMN_LOAD_HAT;
  neutral(&s, &g);
  s.contact[0] = 1;
  s.load[0] = 2.0 * HATW;
  s.theta = g.theta_ref + 0.1;
  s.dtheta = 0.2;
  start(&R, &g, DT);
  run(&R, &g, &s, 20, st);
  CHECK_NEAR(st[0][NMN_HAM], 2.0 * (0.05 + 0.241), 1e-12);       /* 0.582 */
  CHECK_NEAR(st[0][NMN_GLU], 0.7 * 2.0 * (0.05 + 0.241), 1e-12); /* 0.4074 */
  CHECK_NEAR(st[0][NMN_HFL], 2.0 * 0.05, 1e-12);                 /* 0.1 */
  /* the balance term is clipped to 1 before the 0.7 scale: load 5 */
  s.load[0] = 5.0 * HATW;
  run(&R, &g, &s, 10, st);
  CHECK_NEAR(st[0][NMN_HAM], 1.0, TOL);
  CHECK_NEAR(st[0][NMN_GLU], 0.7, 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], 0.25, 1e-12);
  /* same sensors through the paper wiring differ (S0_BAL outside load) */
  g.hip_wiring = NMN_WIRING_PAPER;
  run(&R, &g, &s, 1, st);
  CHECK(st[0][NMN_HAM] == 1.0); /* 0.05 + 0.241·5 = 1.255, clipped */
  CHECK_NEAR(st[0][NMN_HFL], 0.05, 1e-12);
}

/* the default is Geyer's Simulink wiring [SL] 8.4 with the load in m_HAT g:
 * a sheet force of 1.5 m_HAT g, lean 0.1 rad (PD 0.191):
 * HAM = clip01(1.5 (0.05 + 0.191)) = 0.3615, HFL = clip01(1.5 * 0.05) = 0.075 */
NMT_TEST(reflex_default_is_simulink) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  nmn_gains_default(&g);
  CHECK(g.hip_wiring == NMN_WIRING_SIMULINK && g.load_norm == NMN_LOAD_HAT);
  g.load_tau = 0.0;
  neutral(&s, &g);
  s.contact[0] = 1;
  s.load[0] = 1.5 * HATW;
  s.theta = g.theta_ref + 0.1;
  start(&R, &g, DT);
  run(&R, &g, &s, 20, st);
  CHECK_NEAR(st[0][NMN_HAM], 1.5 * (0.05 + 0.191), 1e-12);
  CHECK_NEAR(st[0][NMN_GLU], 0.7 * 1.5 * (0.05 + 0.191), 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], 1.5 * 0.05, 1e-12);
  /* the sheet's tension (a negative load) is rectified: no balance drive */
  s.load[0] = -0.2 * HATW;
  run(&R, &g, &s, 20, st);
  CHECK_NEAR(st[0][NMN_HAM], NMN_STIM_MIN, 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], NMN_STIM_MIN, 1e-12);
}

/* leg-load low-pass τ = 20 ms, exact discretisation: after k steps of a
 * step input L the filter holds L(1 - e^{-k dt/τ}); HAM reads it 5 ms late */
NMT_TEST(reflex_load_filter) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  g.load_tau = 0.020;
  neutral(&s, &g);
  s.contact[0] = 1;
  s.load[0] = BW;
  s.theta = g.theta_ref + 0.1; /* PD = 0.191 */
  start(&R, &g, DT);
  run(&R, &g, &s, 40, st); /* step 39 reads the filter of step 34: k = 35 */
  double filt = 1.0 - exp(-35.0 * DT / 0.020);
  CHECK_NEAR(st[0][NMN_HAM], 0.05 + 0.191 * 1.2 * filt, 1e-12);
}

/* ---- swing laws §8.2 ---- */

NMT_TEST(reflex_swing_laws) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  for (int leg = 0; leg < 2; leg++) {
    s.F[leg][NMN_SOL] = 4000.0; /* ignored in swing */
    s.F[leg][NMN_GAS] = 1500.0;
    s.F[leg][NMN_VAS] = 6000.0;
    s.F[leg][NMN_HAM] = 1500.0; /* 0.5 */
    s.F[leg][NMN_GLU] = 750.0;  /* 0.5 */
    s.lce[leg][NMN_HFL] = 0.9 * LOPT[NMN_HFL]; /* {0.9 - 0.6}+ = 0.3 */
    s.lce[leg][NMN_HAM] = 0.86 * LOPT[NMN_HAM]; /* {0.86 - 0.85}+ = 0.01 */
  }
  s.load[0] = s.load[1] = BW; /* no effect in swing */
  start(&R, &g, DT);
  run(&R, &g, &s, 30, st);
  for (int leg = 0; leg < 2; leg++) {
    CHECK(!nmn_reflex_stance(&R, leg));
    CHECK_NEAR(st[leg][NMN_SOL], 0.01, TOL);
    CHECK_NEAR(st[leg][NMN_GAS], 0.01, TOL);
    CHECK_NEAR(st[leg][NMN_VAS], 0.01, TOL);
    CHECK_NEAR(st[leg][NMN_HAM], 0.01 + 0.65 * 0.5, 1e-12); /* 0.335 */
    CHECK_NEAR(st[leg][NMN_GLU], 0.01 + 0.4 * 0.5, 1e-12);  /* 0.21 */
    /* θ_TO = 0 before the first take-off */
    CHECK_NEAR(st[leg][NMN_HFL], 0.01 + 0.35 * 0.3 - 4.0 * 0.01, 1e-9); /* 0.075 */
  }
  /* strong HAM stretch silences HFL: 0.01 + 0.105 - 4·0.1 < 0.01 */
  s.lce[0][NMN_HAM] = 0.95 * LOPT[NMN_HAM];
  run(&R, &g, &s, 10, st);
  CHECK_NEAR(st[0][NMN_HFL], 0.01, TOL);
}

/* stance laws start exactly stance_delay (10 steps) after contact, swing
 * laws return exactly 10 steps after the contact ends */
NMT_TEST(reflex_phase_gating) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.F[0][NMN_SOL] = 2000.0;
  s.F[0][NMN_HAM] = 1500.0;
  start(&R, &g, DT);
  run(&R, &g, &s, 50, st); /* swing: SOL at S0, HAM by its force */
  CHECK_NEAR(st[0][NMN_SOL], 0.01, TOL);
  CHECK_NEAR(st[0][NMN_HAM], 0.335, 1e-12);
  s.contact[0] = 1;
  for (int k = 0; k < 10; k++) {
    run(&R, &g, &s, 1, st);
    CHECK(!nmn_reflex_stance(&R, 0));
  }
  CHECK_NEAR(st[0][NMN_HAM], 0.335, 1e-12);
  run(&R, &g, &s, 1, st);
  CHECK(nmn_reflex_stance(&R, 0));
  CHECK_NEAR(st[0][NMN_SOL], 0.61, 1e-12); /* force line long since full */
  CHECK_NEAR(st[0][NMN_HAM], 0.05, 1e-12); /* stance: S0_BAL, no load */
  s.contact[0] = 0;
  run(&R, &g, &s, 10, st);
  CHECK(nmn_reflex_stance(&R, 0));
  run(&R, &g, &s, 1, st);
  CHECK(!nmn_reflex_stance(&R, 0));
  CHECK_NEAR(st[0][NMN_SOL], 0.01, TOL);
}

/* ---- phase logic §7.4 ---- */

/* L stance -> R touch-down -> DSup_L -> L take-off -> DSup_L reset ->
 * L touch-down -> DSup_R -> R take-off -> DSup_R reset */
NMT_TEST(reflex_dsup_sequence) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  start(&R, &g, DT);
  s.contact[0] = 1;
  run(&R, &g, &s, 50, st);
  CHECK(nmn_reflex_stance(&R, 0) && !nmn_reflex_stance(&R, 1));
  CHECK(!nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
  s.contact[1] = 1; /* R touch-down */
  run(&R, &g, &s, 10, st);
  CHECK(!nmn_reflex_stance(&R, 1) && !nmn_reflex_dsup(&R, 0));
  run(&R, &g, &s, 1, st); /* R stance rises: DSup of the trailing L leg */
  CHECK(nmn_reflex_stance(&R, 1));
  CHECK(nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
  run(&R, &g, &s, 100, st); /* held through double support */
  CHECK(nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
  s.contact[0] = 0; /* L take-off */
  run(&R, &g, &s, 10, st);
  CHECK(nmn_reflex_dsup(&R, 0));
  run(&R, &g, &s, 1, st); /* DS ends: reset */
  CHECK(!nmn_reflex_stance(&R, 0) && nmn_reflex_stance(&R, 1));
  CHECK(!nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
  run(&R, &g, &s, 300, st); /* R single support */
  s.contact[0] = 1; /* L touch-down */
  run(&R, &g, &s, 11, st);
  CHECK(nmn_reflex_dsup(&R, 1) && !nmn_reflex_dsup(&R, 0));
  s.contact[1] = 0; /* R take-off */
  run(&R, &g, &s, 11, st);
  CHECK(!nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
  CHECK(nmn_reflex_stance(&R, 0) && !nmn_reflex_stance(&R, 1));
}

/* both legs touching down in the same step (from flight): neither was the
 * trailing leg, so neither gets DSup */
NMT_TEST(reflex_dsup_simultaneous) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  start(&R, &g, DT);
  run(&R, &g, &s, 20, st);
  s.contact[0] = s.contact[1] = 1;
  run(&R, &g, &s, 30, st);
  CHECK(nmn_reflex_stance(&R, 0) && nmn_reflex_stance(&R, 1));
  CHECK(!nmn_reflex_dsup(&R, 0) && !nmn_reflex_dsup(&R, 1));
}

/* contralateral load on VAS and ΔS on GLU/HFL only in DSup (trailing leg) */
NMT_TEST(reflex_dsup_terms) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  for (int leg = 0; leg < 2; leg++) s.F[leg][NMN_VAS] = 3000.0;
  s.load[0] = BW;
  s.load[1] = 0.5 * BW; /* contra signal for L: 1.2·0.5 = 0.6 */
  s.contact[0] = 1;
  start(&R, &g, DT);
  run(&R, &g, &s, 50, st);
  /* single support: R's load does not reach L (R not in stance) */
  CHECK_NEAR(st[0][NMN_VAS], 0.665, 1e-12);
  CHECK_NEAR(st[0][NMN_GLU], 0.05, 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], 0.05, 1e-12);
  s.contact[1] = 1;
  run(&R, &g, &s, 20, st);
  CHECK(nmn_reflex_dsup(&R, 0));
  CHECK_NEAR(st[0][NMN_VAS], 0.665 - 0.6, 1e-12);         /* 0.065 */
  CHECK_NEAR(st[0][NMN_GLU], 0.01, TOL);                   /* 0.05 - 0.25 -> floor */
  CHECK_NEAR(st[0][NMN_HFL], 0.05 + 0.25, 1e-12);          /* 0.30 */
  /* the leading leg R (no DSup) has no contra term, though L is loaded */
  CHECK_NEAR(st[1][NMN_VAS], 0.665, 1e-12);
  CHECK_NEAR(st[1][NMN_HFL], 0.05, 1e-12);
}

/* θ_TO: the (θ - θ_ref)(t_s) of the last stance step is held in swing */
NMT_TEST(reflex_theta_to_hold) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  neutral(&s, &g);
  s.contact[0] = 1;
  s.theta = g.theta_ref + 0.1;
  start(&R, &g, DT);
  run(&R, &g, &s, 50, st);
  CHECK_NEAR(nmn_reflex_theta_to(&R, 0), 0.1, 1e-12);
  s.contact[0] = 0; /* step K = 50: stance ends at K + 10 */
  run(&R, &g, &s, 4, st);
  s.theta = g.theta_ref + 0.2; /* from step K + 4, seen (t_s) from K + 9 */
  run(&R, &g, &s, 6, st);      /* steps K+4 .. K+9: the last stance step */
  CHECK(nmn_reflex_stance(&R, 0));
  CHECK_NEAR(nmn_reflex_theta_to(&R, 0), 0.2, 1e-12);
  s.theta = g.theta_ref - 0.3; /* changes during swing do not matter */
  s.dtheta = 1.0;
  run(&R, &g, &s, 100, st);
  CHECK(!nmn_reflex_stance(&R, 0));
  CHECK_NEAR(nmn_reflex_theta_to(&R, 0), 0.2, 1e-12);
  CHECK_NEAR(st[0][NMN_HFL], 0.01 + 1.15 * 0.2, 1e-12); /* 0.24 */
}

/* prefill: lines start at the first sample, so a model started in stance
 * gets its stance laws and loads at step 0 */
NMT_TEST(reflex_prefill_option) {
  nmn_gains g;
  nmn_sensors s;
  double st[2][NMM_MUSCLE_COUNT];
  gains(&g);
  g.load_tau = 0.020;
  g.delay_prefill = 1;
  neutral(&s, &g);
  s.contact[0] = 1;
  s.F[0][NMN_SOL] = 2000.0;
  s.load[0] = BW;
  s.theta = g.theta_ref + 0.1;
  start(&R, &g, DT);
  run(&R, &g, &s, 1, st);
  CHECK(nmn_reflex_stance(&R, 0));
  CHECK_NEAR(st[0][NMN_SOL], 0.61, 1e-12);
  CHECK_NEAR(st[0][NMN_HAM], 0.05 + 0.191 * 1.2, 1e-12); /* filter at L too */
}

/* the state is POD: a memcpy copy continues bit for bit like the original */
NMT_TEST(reflex_state_copy_determinism) {
  nmn_gains g;
  nmn_sensors s;
  double a[2][NMM_MUSCLE_COUNT], b[2][NMM_MUSCLE_COUNT];
  nmn_gains_default(&g);
  neutral(&s, &g);
  start(&R, &g, DT);
  for (int k = 0; k < 137; k++) {
    s.contact[0] = (k / 40) % 2;
    s.contact[1] = 1 - s.contact[0];
    s.load[0] = 500.0 + k;
    s.F[0][NMN_SOL] = 30.0 * k;
    s.theta = 0.001 * k;
    nmn_reflex_step(&R, &P, &g, &s, BUF, a);
  }
  memcpy(&R2, &R, sizeof R);
  memcpy(BUF2, BUF, (size_t)P.nsamples * sizeof BUF[0]);
  int same = 1;
  for (int k = 0; k < 200; k++) {
    s.contact[0] = (k / 33) % 2;
    s.contact[1] = (k / 21) % 2;
    s.F[1][NMN_VAS] = 20.0 * k;
    s.dtheta = 0.01 * (k % 7);
    nmn_reflex_step(&R, &P, &g, &s, BUF, a);
    nmn_reflex_step(&R2, &P, &g, &s, BUF2, b);
    same &= memcmp(a, b, sizeof a) == 0;
  }
  CHECK(same);
  CHECK(memcmp(&R, &R2, sizeof R) == 0);
  CHECK(memcmp(BUF, BUF2, (size_t)P.nsamples * sizeof BUF[0]) == 0);
}
