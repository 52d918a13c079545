/* Muscle metabolic energy rate of Umberger et al. 2003 (with the Umberger 2010
 * variant), applied to the Geyer MTU (shared/model/geyer2010.md section 9).
 * Pure functions; rates in W for the whole muscle (not W/kg). */
#ifndef NMM_UMBERGER_H
#define NMM_UMBERGER_H

#include "mtu.h"

/* Parameters of the energy model for one muscle. */
typedef struct nmm_umberger_params {
  double pct_ft;        /* fast-twitch fibre percentage, 0..100 */
  double sigma;         /* specific tension [Pa], 0.25e6 */
  double rho;           /* muscle density [kg/m^3], 1059.7 */
  double s_aerobic;     /* aerobic scale S, 1.5 (1.0 anaerobic) */
  double vmax_ft;       /* fast-twitch maximum shortening velocity [l_opt/s] */
  double vmax_st_ratio; /* v_max,ST = vmax_ft / vmax_st_ratio, 2.5 [OSIM, SCONE] */
  /* 1: Umberger 2003 (negative CE work counted, alpha_L = 4 alpha_ST);
   * 0: Umberger 2010 (work rate >= 0, alpha_L = 0.3 alpha_ST). */
  int negative_work;
  /* lower bound [W/kg] on the heat rate h_AM + h_SL (OpenSim/SCONE/Falisse
   * form of Umberger 2003 p. 104), 1.0; 0 disables it. */
  double basal_floor;
} nmm_umberger_params;

/* Defaults for muscle m: sigma 0.25 MPa, rho 1059.7 kg/m^3, S 1.5,
 * vmax_ft = the muscle's v_max (12 l_opt/s, 6 for SOL), ratio 2.5, 2003 form,
 * floor 1 W/kg, and %FT = 100 - %ST of the Uchida 2016 table as used by
 * Falisse [FAL] (geyer2010.md 9.5; unweighted mean over the member muscles of
 * a group): SOL 19.7, TA 30, GAS 46.35, VAS 49.97, HAM 51.33, GLU 45, HFL 50.
 * An out-of-range m gets the SOL row. */
void nmm_umberger_default_params(nmm_muscle m, nmm_umberger_params *p);

/* Muscle mass [kg] = F_max/sigma * rho * l_opt (geyer2010.md 9.2). */
double nmm_muscle_mass(double F_max, double l_opt, const nmm_umberger_params *p);

/* Energy rates of one muscle [W]. total = max(am + sl, basal_floor * mass) +
 * work, so it exceeds am + sl + work when the floor is active. */
typedef struct nmm_energy_rates {
  double am;    /* activation + maintenance heat [W] */
  double sl;    /* shortening / lengthening heat [W] */
  double work;  /* CE mechanical work rate -F_ce v_ce [W] (> 0 shortening) */
  double total; /* metabolic rate [W] */
} nmm_energy_rates;

/* Umberger rate at excitation u (0..1), activation a (0..1), CE length lce [m],
 * CE velocity vce [m/s, lengthening +], active CE force Fce [N] and the
 * isometric force-length factor fl (nmm_fl) of an MTU with parameters mp
 * (uses F_max, l_opt). */
nmm_energy_rates nmm_umberger_rate(const nmm_umberger_params *up, const nmm_mtu_params *mp,
                                   double u, double a, double lce, double vce, double Fce,
                                   double fl);

#endif
