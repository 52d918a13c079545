/* Muscle-skeleton geometry of Geyer & Herr 2010 (geyer2010.md section 3).
 *
 * Design notes
 * - The two length laws of 3.2 are written as one: every attachment adds
 *   sign * delta(phi) with delta = -rho * integral of r from phi_ref. For the cos
 *   law this is rho r0 [sin(phi_ref - phi_max) - sin(phi - phi_max)] (= Delta_c
 *   of 3.2); for the constant law rho r0 (phi_ref - phi) (= -Delta_k). With the
 *   signs of table 3.2 (SOL l0 + Delta_c, HAM l0 - Delta_k - Delta_c, HFL
 *   l0 + Delta_k, ...) this reproduces every row, and sign is at the same time
 *   the torque sign. So dl/dphi = -sign rho r: a muscle that extends a joint is
 *   shortened by extending it. (rho < 1 means the MTU power F dl/dt is rho times
 *   the joint power; that is Geyer's model, not an error here.)
 * - The default tables are in degrees as printed and converted once here. */
#include "geometry.h"

#include <math.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

/* one attachment as table 3.1 prints it (angles in degrees) */
typedef struct att_row {
  int joint, law;
  double r0, phi_max_deg, phi_ref_deg, rho, sign;
} att_row;

static nmm_attach att(const att_row *r) {
  nmm_attach a;
  a.joint = r->joint;
  a.law = r->law;
  a.r0 = r->r0;
  a.phi_max = r->phi_max_deg * DEG;
  a.phi_ref = r->phi_ref_deg * DEG;
  a.rho = r->rho;
  a.sign = r->sign;
  a.sin_ref = sin(a.phi_ref - a.phi_max);
  return a;
}

void nmm_geometry_default(nmm_muscle m, nmm_geometry *g) {
  enum { A = NMM_JOINT_ANKLE, K = NMM_JOINT_KNEE, H = NMM_JOINT_HIP };
  enum { COS = NMM_LEVER_COS, CON = NMM_LEVER_CONST };
  /* geyer2010.md table 3.1 (joint, law, r0 m, phi_max deg, phi_ref deg, rho)
   * with the torque signs of table 3.2: a muscle's attachments */
  static const struct {
    int n;
    att_row a[2];
  } table[NMM_MUSCLE_COUNT] = {
      [NMM_SOL] = {1, {{A, COS, 0.05, 110, 80, 0.5, +1}}},
      [NMM_TA] = {1, {{A, COS, 0.04, 80, 110, 0.7, -1}}},
      [NMM_GAS] = {2, {{A, COS, 0.05, 110, 80, 0.7, +1}, {K, COS, 0.05, 140, 165, 0.7, -1}}},
      [NMM_VAS] = {1, {{K, COS, 0.06, 165, 125, 0.7, +1}}},
      [NMM_HAM] = {2, {{K, COS, 0.05, 180, 180, 0.7, -1}, {H, CON, 0.08, 0, 155, 0.7, +1}}},
      [NMM_GLU] = {1, {{H, CON, 0.10, 0, 150, 0.5, +1}}},
      [NMM_HFL] = {1, {{H, CON, 0.10, 0, 180, 0.5, -1}}},
  };
  memset(g, 0, sizeof *g);
  if ((int)m < 0 || m >= NMM_MUSCLE_COUNT) return;
  g->n = table[m].n;
  for (int i = 0; i < g->n; i++) g->a[i] = att(&table[m].a[i]);
}

void nmm_geometry_prepare(nmm_geometry *g) {
  for (int i = 0; i < g->n && i < 2; i++) g->a[i].sin_ref = sin(g->a[i].phi_ref - g->a[i].phi_max);
}

/* Geyer & Herr 2010 lever laws (geyer2010.md 3.2): r0 cos(phi - phi_max) or r0 */
double nmm_geometry_lever(const nmm_attach *a, double phi) {
  double r0 = a->r0, phi_max = a->phi_max;
  if (a->law == NMM_LEVER_CONST) return r0;
  return r0 * cos(phi - phi_max);
}

/* Geyer & Herr 2010 length laws (geyer2010.md 3.2): delta = -rho int_{phi_ref}^{phi} r */
static double attach_delta(const nmm_attach *a, double phi) {
  double r0 = a->r0, phi_max = a->phi_max, phi_ref = a->phi_ref, rho = a->rho;
  if (a->law == NMM_LEVER_CONST) return rho * r0 * (phi_ref - phi);
  /* sin_ref = sin(phi_ref - phi_max), computed once (nmm_geometry_prepare) */
  return rho * r0 * (a->sin_ref - sin(phi - phi_max));
}

double nmm_geometry_length(const nmm_geometry *g, double l0, const double phi[3]) {
  double l = l0;
  for (int i = 0; i < g->n; i++) {
    const nmm_attach *a = &g->a[i];
    l += a->sign * attach_delta(a, phi[a->joint]);
  }
  return l;
}

void nmm_geometry_torques(const nmm_geometry *g, const double phi[3], double F, double tau[3]) {
  for (int i = 0; i < g->n; i++) {
    const nmm_attach *a = &g->a[i];
    tau[a->joint] += a->sign * F * nmm_geometry_lever(a, phi[a->joint]);
  }
}
