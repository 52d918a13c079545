/* Umberger et al. 2003 muscle energy model on the Geyer MTU
 * (shared/model/geyer2010.md 9.2-9.4; [UMB-F], [OSIM], [SCONE-E], [FAL]).
 *
 * Design notes
 * - Fibre types: the Uchida et al. 2016 %ST table as distributed with Falisse's
 *   implementation [FAL] (geyer2010.md 9.5, first column). The seed paper's cost
 *   function follows Falisse 2019 and Umberger 2003, so this is the table closest
 *   to its pipeline; it is also literature-based per muscle, whereas the
 *   [THATTE] column mixes single representative muscles. A Geyer group spans
 *   several anatomical muscles; we take the unweighted mean of the members
 *   listed (GAS med/lat, VAS med/int/lat, HAM SM/ST/BF-LH). %FT = 100 - %ST.
 * - v_max,ST = v_max,FT/2.5 as in OpenSim and SCONE (not the Fortran 0.05^0.3
 *   factor), with v_max,FT = the Geyer v_max of the muscle.
 * - The 1 W/kg floor is on h_AM + h_SL as in OpenSim/SCONE/Falisse; the
 *   reported am and sl are the unfloored parts, the floor shows in total only.
 * - negative_work selects the version: 1 = 2003 (negative work counted,
 *   alpha_L = 4 alpha_ST), 0 = 2010 (work rate clipped at 0, alpha_L =
 *   0.3 alpha_ST). */
#include "umberger.h"

#include <math.h>

void nmm_umberger_default_params(nmm_muscle m, nmm_umberger_params *p) {
  /* geyer2010.md 9.5 [FAL] %ST, group means of the member muscles */
  static const double pct_st[NMM_MUSCLE_COUNT] = {
      80.3,                         /* SOL */
      70.0,                         /* TA */
      (56.6 + 50.7) / 2.0,          /* GAS: medial, lateral */
      (50.3 + 54.3 + 45.5) / 3.0,   /* VAS: medialis, intermedius, lateralis */
      (49.25 + 42.5 + 54.25) / 3.0, /* HAM: SM, ST, BF long head */
      55.0,                         /* GLU: gluteus maximus */
      50.0,                         /* HFL: iliacus, psoas */
  };
  int i = ((int)m < 0 || m >= NMM_MUSCLE_COUNT) ? NMM_SOL : (int)m;
  nmm_mtu_params mp;
  nmm_mtu_default_params((nmm_muscle)i, &mp);
  p->pct_ft = 100.0 - pct_st[i];
  p->sigma = 0.25e6;
  p->rho = 1059.7;
  p->s_aerobic = 1.5;
  p->vmax_ft = mp.v_max;
  p->vmax_st_ratio = 2.5;
  p->negative_work = 1;
  p->basal_floor = 1.0;
}

/* Umberger 2003: m = PCSA rho l_opt, PCSA = F_max/sigma */
double nmm_muscle_mass(double F_max, double l_opt, const nmm_umberger_params *p) {
  return F_max / p->sigma * p->rho * l_opt;
}

nmm_energy_rates nmm_umberger_rate(const nmm_umberger_params *up, const nmm_mtu_params *mp,
                                   double u, double a, double lce, double vce, double Fce,
                                   double fl) {
  double l_opt = mp->l_opt, S = up->s_aerobic, pct_ft = up->pct_ft;
  double ft = pct_ft / 100.0;
  double mass = nmm_muscle_mass(mp->F_max, l_opt, up);
  nmm_energy_rates r;

  /* Umberger 2003 eq. 3: effective activation */
  double A = u > a ? u : 0.5 * (u + a);
  if (A < 0.0) A = 0.0;
  int stretched = lce > l_opt;

  /* Umberger 2003 eq. 4-5: activation + maintenance heat [W/kg] */
  double h_am = 1.28 * pct_ft + 25.0;
  double am = (stretched ? 0.4 * h_am + 0.6 * h_am * fl : h_am) * pow(A, 0.6) * S;

  /* Umberger 2003 eq. 6-9: shortening / lengthening heat [W/kg] */
  double vbar = vce / l_opt;
  double vmax_st = up->vmax_ft / up->vmax_st_ratio;
  double alpha_st = 100.0 / vmax_st, alpha_ft = 153.0 / up->vmax_ft;
  double alpha_l = (up->negative_work ? 4.0 : 0.3) * alpha_st;
  double sl;
  if (vbar <= 0.0) {
    double st = -alpha_st * vbar;
    if (st > alpha_st * vmax_st) st = alpha_st * vmax_st; /* 100 W/kg cap [UMB-F] */
    sl = (st * (1.0 - ft) - alpha_ft * vbar * ft) * A * A * S;
  } else {
    sl = alpha_l * vbar * A * S;
  }
  if (stretched) sl *= fl;

  /* Umberger 2003 eq. 10: CE work rate, positive when shortening [W] */
  double work = -Fce * vce;
  if (!up->negative_work && work < 0.0) work = 0.0;

  /* totals in W, heat floor per kg of muscle */
  r.am = am * mass;
  r.sl = sl * mass;
  r.work = work;
  double heat = r.am + r.sl;
  if (heat < up->basal_floor * mass) heat = up->basal_floor * mass;
  r.total = heat + work;
  return r;
}
