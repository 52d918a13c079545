/* Tests of muscles/mtu.c: the Geyer 2010 force laws (geyer2010.md 5.1-5.3), the
 * static evaluation and the stability/accuracy of nmm_mtu_step (5.5). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mtu.h"
#include "test.h"

NMT_TEST(mtu_names) {
  /* project muscle order: SOL, TA, GAS, VAS, HAM, GLU, HFL (CONVENTIONS.md) */
  static const char *const names[] = {"SOL", "TA", "GAS", "VAS", "HAM", "GLU", "HFL"};
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    const char *s = nmm_muscle_name((nmm_muscle)m);
    CHECK(s[0] == names[m][0] && s[1] == names[m][1] && s[2] == names[m][2]);
    CHECK(nmm_muscle_from_name(names[m]) == m);
  }
  CHECK(nmm_muscle_from_name("sol") == -1);
  CHECK(nmm_muscle_from_name("QUAD") == -1);
  CHECK(nmm_muscle_from_name(NULL) == -1);
  CHECK(nmm_muscle_name(NMM_MUSCLE_COUNT)[0] == '?');
}

NMT_TEST(mtu_default_params) {
  /* geyer2010.md 5.2: F_max, l_opt, v_max, l_slack per muscle */
  static const double t[NMM_MUSCLE_COUNT][4] = {{4000, 0.04, 6, 0.26},  {800, 0.06, 12, 0.24},
                                                {1500, 0.05, 12, 0.40}, {6000, 0.08, 12, 0.23},
                                                {3000, 0.10, 12, 0.31}, {1500, 0.11, 12, 0.13},
                                                {2000, 0.11, 12, 0.10}};
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    nmm_mtu_params p;
    nmm_mtu_default_params((nmm_muscle)m, &p);
    CHECK(p.F_max == t[m][0] && p.l_opt == t[m][1] && p.v_max == t[m][2] && p.l_slack == t[m][3]);
    /* 5.1: shared values */
    CHECK(p.tau == 0.01 && p.w == 0.56 && p.c == 0.05 && p.N == 1.5 && p.K == 5.0);
    CHECK(p.eps_ref == 0.04 && p.eps_pe == 0.56 && p.eps_be == 0.28);
    CHECK(p.fv_inverse == NMM_FV_GEYER && p.pe_mode == NMM_PE_SCALED_BY_FV);
    CHECK(p.v_clamp == 1.5 && p.substeps == 1);
  }
}

NMT_TEST(mtu_static_laws) {
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_VAS, &p);
  /* f_l(1) = 1; f_l(1 +- w) = exp(ln c) = c = 0.05 */
  CHECK_NEAR(nmm_fl(&p, 1.0), 1.0, 1e-15);
  CHECK_NEAR(nmm_fl(&p, 1.0 + p.w), p.c, 1e-14);
  CHECK_NEAR(nmm_fl(&p, 1.0 - p.w), p.c, 1e-14);
  /* f_l(1.28) = exp(ln 0.05 * 0.5^3) = 0.05^0.125 = 0.687656 */
  CHECK_NEAR(nmm_fl(&p, 1.28), pow(0.05, 0.125), 1e-14);
  CHECK_NEAR(pow(0.05, 0.125), 0.687656, 1e-6);
  /* f_pe: 0 at/below l_opt, 1 at lambda = 1 + eps_pe, 0.25 at 1 + eps_pe/2 */
  CHECK(nmm_fpe(&p, 0.9) == 0.0 && nmm_fpe(&p, 1.0) == 0.0);
  CHECK_NEAR(nmm_fpe(&p, 1.56), 1.0, 1e-14);
  CHECK_NEAR(nmm_fpe(&p, 1.28), 0.25, 1e-14);
  /* f_be: 0 above 1 - w = 0.44, 1 at 0.44 - 0.28 = 0.16 */
  CHECK(nmm_fbe(&p, 0.5) == 0.0 && nmm_fbe(&p, 0.44) == 0.0);
  CHECK_NEAR(nmm_fbe(&p, 0.16), 1.0, 1e-14);
  /* f_se(eps_ref) = 1, so F_se = F_max at the reference strain; 0 when slack */
  CHECK_NEAR(nmm_fse(&p, 0.04), 1.0, 1e-15);
  CHECK_NEAR(nmm_fse(&p, 0.02), 0.25, 1e-15);
  CHECK(nmm_fse(&p, 0.0) == 0.0 && nmm_fse(&p, -0.01) == 0.0);
}

NMT_TEST(mtu_fv_hand_values) {
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_GAS, &p);
  /* concentric: f_v(-0.5) = 0.5/(1 + 2.5) = 0.142857; inverse of 0.5 = -0.5/3.5 */
  CHECK_NEAR(nmm_fv(&p, -0.5), 0.5 / 3.5, 1e-15);
  CHECK_NEAR(nmm_fv_inverse(&p, 0.5), -0.5 / 3.5, 1e-15);
  /* f_v(0) = 1 exactly, f_v(-1) = 0; below -1 no force */
  CHECK(nmm_fv(&p, 0.0) == 1.0);
  CHECK(nmm_fv(&p, -1.0) == 0.0 && nmm_fv(&p, -1.2) == 0.0);
  CHECK_NEAR(nmm_fv_inverse(&p, 0.0), -1.0, 1e-15);
  CHECK_NEAR(nmm_fv_inverse(&p, -3.0), -1.0, 1e-15);
  /* eccentric, Geyer: v = 0.5 -> q = -0.5/(1 + 7.56*5*0.5) = -0.5/19.9 = -0.0251256,
   * f_v = 1.5 + 0.5 q = 1.4874372 */
  CHECK_NEAR(nmm_fv(&p, 0.5), 1.5 - 0.25 / 19.9, 1e-14);
  CHECK_NEAR(nmm_fv(&p, 0.5), 1.4874372, 1e-7);
  /* eccentric, Song: f_v = 1.5 + q/(1 - q) = 1.5 - 0.0251256/1.0251256 = 1.4754902 */
  p.fv_inverse = NMM_FV_SONG;
  CHECK_NEAR(nmm_fv(&p, 0.5), 1.5 - (0.5 / 19.9) / (1.0 + 0.5 / 19.9), 1e-14);
  CHECK_NEAR(nmm_fv(&p, 0.5), 1.4754902, 1e-7);
  p.fv_inverse = NMM_FV_GEYER;
  /* overshoot: f_v = 2 -> v = 1 + 0.01*(2 - 1.5) = 1.005; clamp at v_clamp = 1.5 */
  CHECK_NEAR(nmm_fv_inverse(&p, 2.0), 1.005, 1e-15);
  CHECK_NEAR(nmm_fv(&p, 1.005), 2.0, 1e-12);
  CHECK_NEAR(nmm_fv_inverse(&p, 1e6), 1.5, 1e-15);
  /* slope of the eccentric inverse: (1 + 7.56K)/(N - 1) / (1 - 7.56 K q)^2:
   * 0.0515 at f_v = 1+ and 77.6 at f_v = N- (geyer2010.md 5.5) */
  double h = 1e-7;
  CHECK_REL((nmm_fv_inverse(&p, 1.0 + 2 * h) - nmm_fv_inverse(&p, 1.0 + h)) / h, 2.0 / 38.8, 1e-4);
  CHECK_REL((nmm_fv_inverse(&p, 1.5 - h) - nmm_fv_inverse(&p, 1.5 - 2 * h)) / h, 77.6, 1e-4);
}

NMT_TEST(mtu_fv_continuity_and_inverse) {
  for (int variant = 0; variant < 2; variant++) {
    nmm_mtu_params p;
    nmm_mtu_default_params(NMM_HFL, &p);
    p.fv_inverse = variant ? NMM_FV_SONG : NMM_FV_GEYER;
    double e = 1e-9;
    /* continuity at v = 0 (f_v = 1) and at the eccentric join v = 1 (f_v = N) */
    CHECK_NEAR(nmm_fv(&p, -e), 1.0, 1e-7);
    CHECK_NEAR(nmm_fv(&p, +e), 1.0, 1e-7);
    CHECK_NEAR(nmm_fv(&p, 1.0), p.N, 1e-15);
    CHECK_NEAR(nmm_fv(&p, 1.0 - e), p.N, 1e-7);
    CHECK_NEAR(nmm_fv(&p, 1.0 + e), p.N, 1e-6); /* overshoot slope is 100 */
    CHECK_NEAR(nmm_fv_inverse(&p, 1.0), 0.0, 1e-15);
    CHECK_NEAR(nmm_fv_inverse(&p, 1.0 + e), 0.0, 1e-8);
    CHECK_NEAR(nmm_fv_inverse(&p, p.N), 1.0, 1e-15);
    CHECK_NEAR(nmm_fv_inverse(&p, p.N - e), 1.0, 1e-6);
    CHECK_NEAR(nmm_fv_inverse(&p, p.N + e), 1.0, 1e-8);
    /* inverse(forward(v)) = v over all three branches, and forward increasing */
    double prev = -1.0;
    for (int i = 0; i <= 240; i++) {
      double v = -0.99 + i * (1.49 - -0.99) / 240.0;
      double fv = nmm_fv(&p, v);
      CHECK(fv > prev);
      prev = fv;
      CHECK_NEAR(nmm_fv_inverse(&p, fv), v, 1e-12);
    }
  }
}

/* static equilibrium of an MTU at fixed lmtu and activation act, by bisection
 * of g(lce) = f_se + f_be - (act f_l + f_pe) (v = 0 <=> f_v = 1); the upper end
 * has a slack tendon (g < 0), the lower end the BE threshold (tendon stretched). */
static double equilibrium_lce(const nmm_mtu_params *p, double act, double lmtu) {
  double lo = (1.0 - p->w) * p->l_opt, hi = lmtu - p->l_slack;
  for (int i = 0; i < 200; i++) {
    double x = 0.5 * (lo + hi);
    double lam = x / p->l_opt;
    double g = nmm_fse(p, (lmtu - x - p->l_slack) / p->l_slack) + nmm_fbe(p, lam) -
               (act * nmm_fl(p, lam) + nmm_fpe(p, lam));
    if (g > 0.0)
      lo = x;
    else
      hi = x;
  }
  return 0.5 * (lo + hi);
}

NMT_TEST(mtu_isometric_at_lopt) {
  /* at l_ce = l_opt, A = 1 and tendon strain eps_ref: f_l = 1, f_pe = 0, f_se = 1,
   * so f_v = 1, v = 0 and F = F_max: the static equilibrium is exactly there */
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    nmm_mtu_params p;
    nmm_mtu_default_params((nmm_muscle)m, &p);
    double lmtu = p.l_opt + p.l_slack * (1.0 + p.eps_ref);
    nmm_mtu_eval e = nmm_mtu_evaluate(&p, 1.0, p.l_opt, lmtu);
    CHECK_REL(e.F, p.F_max, 1e-12);
    CHECK_REL(e.Fce, p.F_max, 1e-12);
    CHECK_NEAR(e.vce, 0.0, 1e-12);
    CHECK_NEAR(e.fl, 1.0, 1e-15);
    CHECK_REL(equilibrium_lce(&p, 1.0, lmtu), p.l_opt, 1e-9);
    /* slack tendon: no force, and the CE shortens at v_max (f_v = 0 -> v = -1) */
    e = nmm_mtu_evaluate(&p, 0.01, p.l_opt, p.l_opt + 0.99 * p.l_slack);
    CHECK(e.F == 0.0);
    CHECK_NEAR(e.vce, -p.v_max * p.l_opt, 1e-12);
  }
}

NMT_TEST(mtu_pe_modes) {
  /* lambda = 1.28 (f_pe = 0.25, f_l = 0.687656), A = 0.5, tendon at eps_ref (f_se = 1):
   * scaled:     f_v = 1/(0.5*0.687656 + 0.25) = 1/0.593828 = 1.683989
   * subtracted: f_v = (1 - 0.25)/(0.5*0.687656) = 0.75/0.343828 = 2.181323 */
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_HAM, &p);
  double lce = 1.28 * p.l_opt, lmtu = lce + p.l_slack * 1.04;
  double fl = pow(0.05, 0.125);
  nmm_mtu_eval e = nmm_mtu_evaluate(&p, 0.5, lce, lmtu);
  CHECK_NEAR(e.fv, 1.0 / (0.5 * fl + 0.25), 1e-12);
  CHECK_NEAR(e.fv, 1.683989, 1e-6);
  /* overshoot branch: v = 1 + 0.01 (1.683989 - 1.5), times v_max l_opt = 1.2 m/s */
  CHECK_NEAR(e.vce, (1.0 + 0.01 * (e.fv - 1.5)) * 1.2, 1e-12);
  CHECK_NEAR(e.Fce, 0.5 * 3000 * fl * e.fv, 1e-9);
  p.pe_mode = NMM_PE_SUBTRACTED;
  e = nmm_mtu_evaluate(&p, 0.5, lce, lmtu);
  CHECK_NEAR(e.fv, 0.75 / (0.5 * fl), 1e-12);
  CHECK_NEAR(e.fv, 2.181323, 1e-6);
  /* degenerate balance: A = 0 below l_opt -> velocity clamps, stays finite */
  p.pe_mode = NMM_PE_SCALED_BY_FV;
  e = nmm_mtu_evaluate(&p, 0.0, p.l_opt, p.l_opt + p.l_slack * 1.02);
  CHECK_NEAR(e.vce, 1.5 * 1.2, 1e-12);
  e = nmm_mtu_evaluate(&p, 0.0, p.l_opt, p.l_opt + 0.99 * p.l_slack);
  CHECK_NEAR(e.vce, -1.2, 1e-12);
}

NMT_TEST(mtu_activation_exact) {
  /* A <- S + (A - S) exp(-dt/tau): after 10 ms from 0.01 at S = 1, A = 1 - 0.99/e */
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_SOL, &p);
  nmm_mtu_state s;
  double lmtu = p.l_opt + p.l_slack;
  nmm_mtu_init_state(&p, lmtu, 0.01, &s);
  CHECK(s.act == 0.01);
  CHECK_NEAR(s.lce, p.l_opt, 1e-15); /* tendon slack: l_ce = l_mtu - l_slack */
  for (int i = 0; i < 10; i++) nmm_mtu_step(&p, &s, 1.0, lmtu, 0.001);
  CHECK_NEAR(s.act, 1.0 - 0.99 * exp(-1.0), 1e-12);
  /* same with one 10 ms step, and with 4 sub-steps */
  nmm_mtu_init_state(&p, lmtu, 0.01, &s);
  p.substeps = 4;
  nmm_mtu_step(&p, &s, 1.0, lmtu, 0.01);
  CHECK_NEAR(s.act, 1.0 - 0.99 * exp(-1.0), 1e-12);
}

/* runs muscle m for T seconds at fixed lmtu and stimulation, from lce0;
 * returns the last evaluation; *finite = 0 if anything went non-finite and
 * *osc counts sign changes of dF after the first 0.2 s */
static nmm_mtu_eval run_fixed(const nmm_mtu_params *p, double stim, double lmtu, double lce0,
                              double dt, double T, int *finite, int *osc) {
  nmm_mtu_state s = {0.01, lce0};
  nmm_mtu_eval e = nmm_mtu_evaluate(p, s.act, s.lce, lmtu);
  long n = lround(T / dt);
  double Fprev = e.F, dFprev = 0.0;
  *finite = 1;
  *osc = 0;
  for (long i = 0; i < n; i++) {
    e = nmm_mtu_step(p, &s, stim, lmtu, dt);
    if (!isfinite(e.F) || !isfinite(s.lce) || !isfinite(e.vce)) *finite = 0;
    double dF = e.F - Fprev;
    if ((double)i * dt > 0.2 && dF * dFprev < 0.0 && fabs(dF) > 1e-9 * p->F_max) (*osc)++;
    dFprev = dF;
    Fprev = e.F;
  }
  return e;
}

NMT_TEST(mtu_step_stability_all_muscles) {
  /* each muscle, 2 s at dt = 1 ms, fixed l_mtu = l_opt + l_slack (1 + eps_ref),
   * stim 0.01 and 1.0, started (a) from a slack tendon (init_state: lce =
   * lmtu - l_slack, the CE first shortens at v_max) and (b) from lce = 0.8 l_opt
   * (tendon over-stretched: the CE is pulled through the eccentric join into the
   * overshoot branch). Must stay finite, not oscillate, settle at the bisection
   * equilibrium (v -> 0) and match a dt = 0.05 ms run within 1 %. */
  static const double stims[2] = {0.01, 1.0};
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    nmm_mtu_params p;
    nmm_mtu_default_params((nmm_muscle)m, &p);
    double lmtu = p.l_opt + p.l_slack * (1.0 + p.eps_ref);
    for (int k = 0; k < 2; k++) {
      double S = stims[k];
      double lce_eq = equilibrium_lce(&p, S, lmtu);
      double F_eq = p.F_max * nmm_fse(&p, (lmtu - lce_eq - p.l_slack) / p.l_slack);
      double starts[2] = {lmtu - p.l_slack, 0.8 * p.l_opt};
      for (int st = 0; st < 2; st++) {
        int fin, osc, fin2, osc2;
        nmm_mtu_eval e = run_fixed(&p, S, lmtu, starts[st], 1e-3, 2.0, &fin, &osc);
        nmm_mtu_eval e2 = run_fixed(&p, S, lmtu, starts[st], 5e-5, 2.0, &fin2, &osc2);
        CHECK(fin && fin2);
        CHECK(osc == 0);
        if (st == 0) {
          CHECK_REL(e.F, F_eq, 1e-4);
          CHECK_NEAR(e.vce, 0.0, 1e-6 * p.v_max * p.l_opt);
        } else {
          /* from the eccentric side the last approach is a slow creep: the
           * eccentric slope dv/df_v = 0.0515 at f_v = 1+ is 1/3 of the concentric
           * 1/6, so SOL at A = 1 (|lambda| ~ 8/s concentric) relaxes at ~2.5/s
           * and is still ~0.15 % above F_eq after 2 s (the 0.05 ms run agrees) */
          CHECK_REL(e.F, F_eq, 5e-3);
          CHECK_NEAR(e.vce, 0.0, 1e-4 * p.v_max * p.l_opt);
        }
        CHECK_REL(e.F, e2.F, 0.01);
        if (getenv("NMT_VERBOSE") || nmt_current_failed()) {
          printf("    muscle %s stim %g start %d: F %g F_eq %g F(0.05ms) %g osc %d\n",
                 nmm_muscle_name((nmm_muscle)m), S, st, e.F, F_eq, e2.F, osc);
          if (nmt_current_failed()) return;
        }
      }
    }
    /* A = 1 equilibrium is exactly l_opt with F = F_max (see mtu_isometric_at_lopt) */
    int fin, osc;
    nmm_mtu_eval e = run_fixed(&p, 1.0, lmtu, lmtu - p.l_slack, 1e-3, 2.0, &fin, &osc);
    CHECK_REL(e.F, p.F_max, 1e-4);
  }
}

NMT_TEST(mtu_step_eccentric_ramp) {
  /* HFL (the stiffest muscle) at A = 1 while l_mtu lengthens at 0.9 v_max l_opt:
   * the CE runs just below the eccentric join (v ~ 0.9, where dv/df_v is ~50x
   * the concentric slope). 1 ms steps must stay finite and follow a 0.05 ms run. */
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_HFL, &p);
  double V = p.v_max * p.l_opt, l_start = p.l_opt + p.l_slack * (1.0 + p.eps_ref);
  double F[2], v[2];
  for (int k = 0; k < 2; k++) {
    double dt = k ? 5e-5 : 1e-3;
    nmm_mtu_state s = {1.0, p.l_opt};
    nmm_mtu_eval e = {0};
    long n = lround(0.05 / dt);
    for (long i = 1; i <= n; i++) {
      e = nmm_mtu_step(&p, &s, 1.0, l_start + 0.9 * V * (double)i * dt, dt);
      CHECK(isfinite(e.F) && isfinite(e.vce));
    }
    F[k] = e.F;
    v[k] = e.vce / V;
  }
  CHECK(v[0] > 0.8 && v[0] < 1.0);
  CHECK_REL(F[0], F[1], 0.01);
  CHECK_NEAR(v[0], v[1], 0.02);
}

/* ---- Lua binding (engine/lua_mtu.c) ---------------------------------- */
#include <lauxlib.h>
#include <lualib.h>

#include "lua_mtu.h"

/* runs chunk with the binding at global `mtu`; returns 1 if it ran without
 * error, else 0 and stores the message in buf */
static int run_lua(const char *chunk, char *buf, size_t n) {
  lua_State *L = luaL_newstate();
  luaL_openlibs(L);
  nms_open_mtu(L);
  lua_setglobal(L, "mtu");
  int ok = luaL_dostring(L, chunk) == LUA_OK;
  buf[0] = 0;
  if (!ok) snprintf(buf, n, "%s", lua_tostring(L, -1));
  lua_close(L);
  return ok;
}

NMT_TEST(mtu_lua_binding) {
  char msg[512];
  /* values checked: 5.2 table, l0 = 0.04 + 0.26, mass 0.678 kg (9.2), %FT 19.7
   * (100 - 80.3, 9.5), isometric F_max at l_opt (5.3), SOL length at 85 deg
   * 0.298066 (test_geometry), lever at phi_max = r0 */
  const char *chunk =
      "local p = mtu.params('SOL')\n"
      "assert(p.F_max == 4000 and p.l_opt == 0.04 and p.v_max == 6 and p.l_slack == 0.26)\n"
      "assert(math.abs(p.l0 - 0.30) < 1e-15 and p.fv_inverse == 'geyer' and p.pe_mode == "
      "'scaled')\n"
      "assert(math.abs(p.mass - 0.678208) < 1e-6 and math.abs(p.pct_ft - 19.7) < 1e-12)\n"
      "local g = p.geometry[1]\n"
      "assert(#p.geometry == 1 and g.joint == 'ankle' and g.law == 'cos' and g.r0 == 0.05)\n"
      "assert(math.abs(g.phi_max_deg - 110) < 1e-12 and math.abs(g.phi_ref_deg - 80) < 1e-12)\n"
      "assert(g.rho == 0.5 and g.sign == 1)\n"
      "local h = mtu.params('HAM').geometry\n"
      "assert(#h == 2 and h[2].joint == 'hip' and h[2].law == 'const' and h[2].phi_max_deg == "
      "nil)\n"
      "local e = mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.04 + 0.26 * 1.04})\n"
      "assert(math.abs(e.F - 4000) < 1e-8 and math.abs(e.vce) < 1e-12 and e.fl == 1)\n"
      "local e2 = mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.04 + 0.26 * 1.04, F_max = 2000})\n"
      "assert(math.abs(e2.F - 2000) < 1e-8)\n"
      "local l = mtu.length('SOL', {ankle = 85})\n"
      "assert(math.abs(l - 0.298066) < 1e-6)\n"
      "local r, s = mtu.lever('GAS', 'knee', 140)\n"
      "assert(math.abs(r - 0.05) < 1e-15 and s == -1)\n"
      "r, s = mtu.lever('SOL', 'hip', 180)\n"
      "assert(r == 0 and s == 0)\n"
      "local en = mtu.energy('GAS', {u = 0, a = 0, lce = 0.05, vce = 0, Fce = 0, fl = 1})\n"
      "assert(en.am == 0 and math.abs(en.total - 0.31791) < 1e-9)\n"
      "assert(mtu.spring_force(60000, 0.44, 0.45) == 60000 * (0.45 - 0.44))\n"
      "assert(mtu.spring_force(60000, 0.44, 0.43) == 0)\n"
      "local F, tau = mtu.cable_force({k = 1000, joints = {{joint = 'ankle', r = -0.01, theta0_deg "
      "= 90}}},\n"
      "                               {ankle = 90 - 180 / math.pi})\n"
      "assert(math.abs(F - 10) < 1e-12 and math.abs(tau.ankle - 0.1) < 1e-12 and tau.knee == 0)\n";
  CHECK(run_lua(chunk, msg, sizeof msg));
  if (msg[0]) printf("    lua: %s\n", msg);

  /* errors name the field or the bad muscle */
  CHECK(!run_lua("mtu.params('QUAD')", msg, sizeof msg));
  CHECK(strstr(msg, "QUAD") && strstr(msg, "SOL, TA, GAS, VAS, HAM, GLU, HFL"));
  CHECK(
      !run_lua("mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.3, F_max = -1})", msg, sizeof msg));
  CHECK(strstr(msg, "F_max") != NULL);
  CHECK(!run_lua("mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.3, tau = 0/0})", msg, sizeof msg));
  CHECK(strstr(msg, "tau") != NULL);
  CHECK(
      !run_lua("mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.3, l_opt = 'x'})", msg, sizeof msg));
  CHECK(strstr(msg, "l_opt") != NULL);
  CHECK(!run_lua("mtu.eval('SOL', {act = 1, lce = 0.04, lmtu = 0.3, fv_inverse = 'x'})", msg,
                 sizeof msg));
  CHECK(strstr(msg, "fv_inverse") != NULL);
  CHECK(!run_lua("mtu.eval('SOL', {act = 1, lmtu = 0.3})", msg, sizeof msg));
  CHECK(strstr(msg, "lce") != NULL);
  CHECK(!run_lua("mtu.length('GAS', {ankle = 90})", msg, sizeof msg));
  CHECK(strstr(msg, "knee") != NULL);
  CHECK(
      run_lua("assert(mtu.eval('SOL', {act=1, lce=0.04, lmtu=0.3, fv_inverse='song',"
              " pe_mode='subtracted', substeps=2}).F == 0)",
              msg, sizeof msg));
}

NMT_TEST(mtu_lua_read_params_c_api) {
  /* the engine-facing helper: overrides applied, other fields untouched */
  lua_State *L = luaL_newstate();
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_VAS, &p);
  CHECK(luaL_dostring(L, "return {F_max = 5000, N = 1.8, pe_mode = 'subtracted', foo = 1}") ==
        LUA_OK);
  int top = lua_gettop(L);
  nms_lua_read_mtu_params(L, -1, &p);
  CHECK(lua_gettop(L) == top); /* stack balance */
  CHECK(p.F_max == 5000 && p.N == 1.8 && p.pe_mode == NMM_PE_SUBTRACTED);
  CHECK(p.l_opt == 0.08 && p.fv_inverse == NMM_FV_GEYER);
  lua_close(L);
}

/* drives one muscle through a walking-like transient (stimulation bursts,
 * l_mtu swinging by +-2 cm at 1 Hz) with both solvers; returns the largest
 * |l_ce| difference and the law evaluations per step of each */
static void solver_pair(nmm_muscle m, double dt, double *dl_max, double *ev_bracket,
                        double *ev_newton) {
  nmm_mtu_params pb, pn;
  nmm_mtu_default_params(m, &pb);
  pn = pb;
  pn.solver = NMM_SOLVE_NEWTON;
  double l0 = pb.l_opt + pb.l_slack;
  nmm_mtu_state sb, sn;
  nmm_mtu_init_state(&pb, l0, 0.01, &sb);
  sn = sb;
  long nb = 0, nn = 0;
  double vb = 0, vn = 0;
  *dl_max = 0;
  long n = lround(2.0 / dt);
  for (long i = 0; i < n; i++) {
    double t = (double)i * dt;
    double u = fmod(t, 0.5) < 0.2 ? 1.0 : 0.01;
    double lm0 = l0 + 0.02 * sin(2 * M_PI * t), lm1 = l0 + 0.02 * sin(2 * M_PI * (t + dt));
    nmm_mtu_eval eb = nmm_mtu_step_ramp(&pb, &sb, u, lm0, lm1, dt, vb, &nb);
    nmm_mtu_eval en = nmm_mtu_step_ramp(&pn, &sn, u, lm0, lm1, dt, vn, &nn);
    vb = eb.vce, vn = en.vce;
    double d = fabs(sb.lce - sn.lce);
    if (d > *dl_max) *dl_max = d;
  }
  *ev_bracket = (double)nb / (double)n;
  *ev_newton = (double)nn / (double)n;
}

NMT_TEST(mtu_newton_matches_bracket) {
  /* Newton with the analytic derivative solves the same backward-Euler
   * equation as the bracketing solver, to the same tolerance (1e-10 l_opt),
   * with fewer law evaluations; every muscle, at 0.125 and 1 ms */
  double dts[2] = {0.000125, 0.001};
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++)
    for (int k = 0; k < 2; k++) {
      double dl, eb, en;
      solver_pair((nmm_muscle)m, dts[k], &dl, &eb, &en);
      nmm_mtu_params p;
      nmm_mtu_default_params((nmm_muscle)m, &p);
      CHECK(dl < 1e-8 * p.l_opt);
      CHECK(en < eb);
      CHECK(en < 3.5);
      if (getenv("NMT_VERBOSE") || nmt_current_failed())
        printf("    %s dt %g: max |dl_ce| %.3g l_opt, evals/step bracket %.2f newton %.2f\n",
               nmm_muscle_name((nmm_muscle)m), dts[k], dl / p.l_opt, eb, en);
    }
}

NMT_TEST(mtu_step_ramp_constant_is_step) {
  /* with the MTU length held (lmtu0 = lmtu1) the ramp step is nmm_mtu_step,
   * bit for bit, with and without sub-steps */
  for (int sub = 1; sub <= 3; sub += 2) {
    nmm_mtu_params p;
    nmm_mtu_default_params(NMM_GAS, &p);
    p.substeps = sub;
    double lm = p.l_opt + p.l_slack * 1.03;
    nmm_mtu_state a, b;
    nmm_mtu_init_state(&p, lm, 0.01, &a);
    b = a;
    for (int i = 0; i < 200; i++) {
      nmm_mtu_eval ea = nmm_mtu_step(&p, &a, 0.8, lm, 0.0005);
      nmm_mtu_eval eb = nmm_mtu_step_ramp(&p, &b, 0.8, lm, lm, 0.0005, 0.0, NULL);
      CHECK(a.lce == b.lce && a.act == b.act && ea.F == eb.F && ea.vce == eb.vce);
    }
  }
}

NMT_TEST(mtu_step_ramp_follows_the_length) {
  /* sub-stepping with the length ramp converges to the fine solution: HFL at
   * A = 1 stretched at 0.5 v_max l_opt for 50 ms, 1 ms steps with 8 sub-steps
   * against 1 us steps; holding the step's end length instead (what the
   * sub-steps did before the ramp) is further off */
  nmm_mtu_params p;
  nmm_mtu_default_params(NMM_HFL, &p);
  p.solver = NMM_SOLVE_NEWTON;
  double V = p.v_max * p.l_opt, l_start = p.l_opt + p.l_slack * (1.0 + p.eps_ref);
  double F[3];
  for (int k = 0; k < 3; k++) {
    double dt = k == 0 ? 1e-6 : 1e-3;
    p.substeps = k == 0 ? 1 : 8;
    nmm_mtu_state s = {1.0, p.l_opt};
    nmm_mtu_eval e = {0};
    long n = lround(0.05 / dt);
    for (long i = 0; i < n; i++) {
      double l0 = l_start + 0.5 * V * (double)i * dt, l1 = l_start + 0.5 * V * (double)(i + 1) * dt;
      e = nmm_mtu_step_ramp(&p, &s, 1.0, k == 2 ? l1 : l0, l1, dt, e.vce, NULL);
    }
    F[k] = e.F;
  }
  CHECK_REL(F[1], F[0], 2e-3);
  CHECK(fabs(F[1] - F[0]) < fabs(F[2] - F[0]));
}

NMT_TEST(mtu_step_with_given_decay_is_the_same_step) {
  /* nmm_mtu_step_ramp_decay with decay = nmm_mtu_decay(p, dt) (what the
   * actuation stage computes once for a fixed step) gives the bits of
   * nmm_mtu_step_ramp, for both solvers and sub-steps; the decay is the
   * exact solution's exp(-(dt/n)/tau) (geyer2010.md 5.5) */
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++)
    for (int v = 0; v < 3; v++) {
      nmm_mtu_params p;
      nmm_mtu_default_params((nmm_muscle)m, &p);
      p.solver = v == 1 ? NMM_SOLVE_NEWTON : NMM_SOLVE_BRACKET;
      p.substeps = v == 2 ? 3 : 1;
      double dt = 0.000125, l0 = p.l_opt + p.l_slack, decay = nmm_mtu_decay(&p, dt);
      CHECK(decay == exp(-(dt / p.substeps) / p.tau));
      nmm_mtu_state a, b;
      nmm_mtu_init_state(&p, l0, 0.01, &a);
      b = a;
      double va = 0, vb = 0;
      int same = 1;
      for (int i = 0; i < 4000; i++) {
        double t = i * dt, u = fmod(t, 0.2) < 0.08 ? 1.0 : 0.01;
        double lm0 = l0 + 0.02 * sin(2 * M_PI * t), lm1 = l0 + 0.02 * sin(2 * M_PI * (t + dt));
        nmm_mtu_eval ea = nmm_mtu_step_ramp(&p, &a, u, lm0, lm1, dt, va, NULL);
        nmm_mtu_eval eb = nmm_mtu_step_ramp_decay(&p, &b, u, lm0, lm1, dt, decay, vb, NULL);
        va = ea.vce, vb = eb.vce;
        same &= memcmp(&a, &b, sizeof a) == 0 && memcmp(&ea.F, &eb.F, sizeof ea.F) == 0;
      }
      CHECK(same);
      CHECK(a.act > 0.01); /* the stimulation bursts moved it */
    }
}
