/* Tests of muscles/umberger.c: muscle masses (geyer2010.md 9.2) and the
 * Umberger 2003/2010 rates (9.3-9.4) against hand calculations. */
#include <math.h>

#include "mtu.h"
#include "test.h"
#include "umberger.h"

NMT_TEST(umberger_masses_and_defaults) {
  /* 9.2: m = F_max/0.25e6 * 1059.7 * l_opt, e.g. SOL 4000/0.25e6 = 0.016 m^2,
   * * 1059.7 * 0.04 = 0.678208 kg */
  static const double mass[7] = {0.678208, 0.2034624, 0.31791, 2.034624,
                                 1.27164,  0.699402,  0.932536};
  /* 9.5 [FAL] %FT = 100 - %ST: SOL 19.7, TA 30, GAS 100 - (56.6+50.7)/2 = 46.35,
   * VAS 100 - 150.1/3 = 49.9667, HAM 100 - 146/3 = 51.3333, GLU 45, HFL 50 */
  static const double ft[7] = {19.7, 30.0, 46.35, 49.966667, 51.333333, 45.0, 50.0};
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    nmm_mtu_params mp;
    nmm_umberger_params up;
    nmm_mtu_default_params((nmm_muscle)m, &mp);
    nmm_umberger_default_params((nmm_muscle)m, &up);
    CHECK_NEAR(nmm_muscle_mass(mp.F_max, mp.l_opt, &up), mass[m], 1e-6);
    CHECK_NEAR(up.pct_ft, ft[m], 1e-6);
    CHECK(up.sigma == 0.25e6 && up.rho == 1059.7 && up.s_aerobic == 1.5);
    CHECK(up.vmax_ft == mp.v_max && up.vmax_st_ratio == 2.5);
    CHECK(up.negative_work == 1 && up.basal_floor == 1.0);
  }
  /* the rounded masses listed in geyer2010.md 9.2 */
  nmm_umberger_params up;
  nmm_umberger_default_params(NMM_SOL, &up);
  CHECK_NEAR(nmm_muscle_mass(4000, 0.04, &up), 0.678, 0.0005);
  CHECK_NEAR(nmm_muscle_mass(6000, 0.08, &up), 2.035, 0.0005);
}

/* GAS geometry (F_max 1500, l_opt 0.05, v_max 12), mass 0.31791 kg, with
 * %FT = 50 for round numbers: h_AM = 1.28*50 + 25 = 89 W/kg, v_max,ST =
 * 12/2.5 = 4.8, alpha_ST = 100/4.8 = 20.8333, alpha_FT = 153/12 = 12.75,
 * alpha_L = 4 alpha_ST = 83.3333 (2003), S = 1.5 */
static void gas50(nmm_mtu_params *mp, nmm_umberger_params *up) {
  nmm_mtu_default_params(NMM_GAS, mp);
  nmm_umberger_default_params(NMM_GAS, up);
  up->pct_ft = 50.0;
}

NMT_TEST(umberger_shortening) {
  nmm_mtu_params mp;
  nmm_umberger_params up;
  gas50(&mp, &up);
  /* u = 0.6 > a = 0.4 -> A = 0.6; A^0.6 = exp(0.6 ln 0.6) = 0.7360219
   * AM = 89 * 0.7360219 * 1.5 = 98.25893 W/kg -> * 0.31791 = 31.23750 W
   * v_ce = -0.2 m/s -> vbar = -4 l_opt/s:
   *   SL = [min(20.8333*4, 100)*0.5 + 12.75*4*0.5] * 0.36 * 1.5
   *      = (41.6667 + 25.5) * 0.54 = 36.27 W/kg -> 11.53060 W
   * W = -F_ce v_ce = -500 * (-0.2) = 100 W; total = 31.2375 + 11.5306 + 100 = 142.7681 W */
  nmm_energy_rates r = nmm_umberger_rate(&up, &mp, 0.6, 0.4, 0.05, -0.2, 500.0, 1.0);
  CHECK_NEAR(r.am, 31.23750, 1e-4);
  CHECK_NEAR(r.sl, 11.53060, 1e-4);
  CHECK_NEAR(r.work, 100.0, 1e-12);
  CHECK_NEAR(r.total, 142.7681, 1e-3);
  /* slow-twitch cap: vbar = -10 at A = 1 (u = a = 1): ST term min(208.33, 100) = 100,
   * SL = (100*0.5 + 12.75*10*0.5)*1*1.5 = 170.625 W/kg -> 54.24339 W */
  r = nmm_umberger_rate(&up, &mp, 1.0, 1.0, 0.05, -0.5, 0.0, 1.0);
  CHECK_NEAR(r.sl, 54.24339, 1e-4);
}

NMT_TEST(umberger_lengthening) {
  nmm_mtu_params mp;
  nmm_umberger_params up;
  gas50(&mp, &up);
  /* u = 0.2 < a = 0.4 -> A = (0.2 + 0.4)/2 = 0.3; A^0.6 = 0.4855934
   * AM = 89 * 0.4855934 * 1.5 = 64.82672 W/kg -> 20.60906 W
   * v_ce = +0.1 m/s -> vbar = 2: SL = 83.3333 * 2 * 0.3 * 1.5 = 75 W/kg -> 23.84325 W
   * W = -600 * 0.1 = -60 W (negative work counted in 2003)
   * total = 20.60906 + 23.84325 - 60 = -15.54769 W */
  nmm_energy_rates r = nmm_umberger_rate(&up, &mp, 0.2, 0.4, 0.05, 0.1, 600.0, 1.0);
  CHECK_NEAR(r.am, 20.60906, 1e-4);
  CHECK_NEAR(r.sl, 23.84325, 1e-4);
  CHECK_NEAR(r.work, -60.0, 1e-12);
  CHECK_NEAR(r.total, -15.54769, 1e-4);
  /* Umberger 2010: alpha_L = 0.3 alpha_ST = 6.25 -> SL = 6.25*2*0.3*1.5 = 5.625 W/kg
   * = 1.788244 W; W clipped to 0; total = 20.60906 + 1.788244 = 22.39730 W */
  up.negative_work = 0;
  r = nmm_umberger_rate(&up, &mp, 0.2, 0.4, 0.05, 0.1, 600.0, 1.0);
  CHECK_NEAR(r.sl, 5.625 * 0.31791, 1e-9);
  CHECK(r.work == 0.0);
  CHECK_NEAR(r.total, 22.39730, 1e-4);
}

NMT_TEST(umberger_stretched_fibre) {
  nmm_mtu_params mp;
  nmm_umberger_params up;
  gas50(&mp, &up);
  /* l_ce = 1.2 l_opt > l_opt with F_iso = f_l = 0.5 (an input here), shortening
   * as in umberger_shortening (u 0.6, a 0.4, v_ce -0.2 m/s, F_ce 500 N):
   * AM = (0.4*89 + 0.6*89*0.5) * 0.7360219 * 1.5 = 62.3 * 1.1040329 = 68.78125 W/kg
   * SL = 36.27 * 0.5 = 18.135 W/kg; total = (68.78125 + 18.135)*0.31791 + 100
   * = 127.6315 W */
  nmm_energy_rates r = nmm_umberger_rate(&up, &mp, 0.6, 0.4, 0.06, -0.2, 500.0, 0.5);
  CHECK_NEAR(r.am, 68.78125 * 0.31791, 1e-4);
  CHECK_NEAR(r.sl, 18.135 * 0.31791, 1e-4);
  CHECK_NEAR(r.total, 127.6315, 1e-3);
  /* exactly at l_opt the unstretched branch applies: AM = 98.25893 W/kg */
  r = nmm_umberger_rate(&up, &mp, 0.6, 0.4, 0.05, -0.2, 500.0, 0.5);
  CHECK_NEAR(r.am, 31.23750, 1e-4);
}

NMT_TEST(umberger_basal_floor) {
  nmm_mtu_params mp;
  nmm_umberger_params up;
  gas50(&mp, &up);
  /* u = a = 1e-4, isometric: AM = 89 * (1e-4)^0.6 * 1.5 = 89 * 0.003981 * 1.5
   * = 0.5315 W/kg < 1 -> heat floored to 1 W/kg * 0.31791 kg = 0.31791 W;
   * the reported am is the unfloored 0.5315 * 0.31791 = 0.16896 W */
  nmm_energy_rates r = nmm_umberger_rate(&up, &mp, 1e-4, 1e-4, 0.05, 0.0, 0.0, 1.0);
  CHECK_NEAR(r.am, 0.531473 * 0.31791, 1e-6);
  CHECK(r.sl == 0.0 && r.work == 0.0);
  CHECK_NEAR(r.total, 0.31791, 1e-12);
  /* the floor is on heat only: shortening work adds on top (F 10 N, v -0.01: 0.1 W) */
  r = nmm_umberger_rate(&up, &mp, 0.0, 0.0, 0.05, -0.01, 10.0, 1.0);
  CHECK_NEAR(r.total, 0.31791 + 0.1, 1e-12);
  /* disabled floor */
  up.basal_floor = 0.0;
  r = nmm_umberger_rate(&up, &mp, 0.0, 0.0, 0.05, 0.0, 0.0, 1.0);
  CHECK(r.total == 0.0);
  /* at u = a = 0.01 no floor: AM = 89 * 0.0630957 * 1.5 = 8.42328 W/kg */
  up.basal_floor = 1.0;
  r = nmm_umberger_rate(&up, &mp, 0.01, 0.01, 0.05, 0.0, 0.0, 1.0);
  CHECK_NEAR(r.total, 8.42328 * 0.31791, 1e-4);
}
