/* One physics step of the sim and its pieces: the joint torques (the
 * step's actuation, script torques, soft limits, the load sheets), pushes,
 * the contact stage, dWorldStep, the planar projection, and, under Geyer's
 * friction, every contact switch located inside the step. */
#include <math.h>
#include <ode/ode.h>
#include <string.h>

#include "joint_limits.h"
#include "sim_kin.h"
#include "sim_world.h"
#include "sys.h"

static const double WORLD_ERP = 0.2; /* joint error correction per step (also sim.c's) */

/* limits.damping = "motor": the stop's spring -k d is applied as a torque,
 * its damping k |d| |rate| / w_max as the torque bound of an ODE angular
 * motor row that drives the joint rate to zero: the constraint solver applies
 * at most the law's damping and never more than stops the joint (implicit,
 * whatever the inertia behind the joint). "Never pulls": moving out of the
 * stop, the bound is also capped at k |d|; moving out faster than w_max, the
 * law gives no torque at all. Returns the explicit (spring) part. */
static double motor_limit(nms_sim *s, int j, double phi, double dphi) {
  const nms_model *m = &s->m;
  const nms_joint_def *jd = &m->joint[j];
  double d = 0;
  if (!isnan(jd->lim_hi) && phi > jd->lim_hi) d = phi - jd->lim_hi;
  else if (!isnan(jd->lim_lo) && phi < jd->lim_lo) d = phi - jd->lim_lo;
  if (d == 0) return 0;
  double k = m->limits.k, w = m->limits.w_max;
  double out = d > 0 ? -dphi : dphi; /* > 0: moving out of the stop */
  if (out > w) return 0;
  double bound = k * fabs(d) * fabs(dphi) / w;
  if (out > 0 && bound > k * fabs(d)) bound = k * fabs(d);
  dJointID mj = dJointCreateAMotor(s->world, s->contacts);
  dJointAttach(mj, s->body[jd->a], s->body[jd->b]);
  dJointSetAMotorMode(mj, dAMotorUser);
  dJointSetAMotorNumAxes(mj, 1);
  dJointSetAMotorAxis(mj, 0, 0, 0, 0, 1);
  dJointSetAMotorParam(mj, dParamVel, 0);
  dJointSetAMotorParam(mj, dParamFMax, bound);
  dJointSetFeedback(mj, &s->limit_fb[j]);
  s->limit_motor[j] = mj;
  s->limit_spring[j] = -k * d;
  return -k * d;
}

/* after the step: add the motor rows' torques to the recorded limit torques */
static void read_limit_motors(nms_sim *s) {
  for (int j = 0; j < s->m.njoint; j++) {
    if (!s->limit_motor[j]) continue;
    double t = s->limit_fb[j].t1[2]; /* on body a: increases the angle */
    s->st.limit_torque[j] = s->limit_spring[j] + t;
    s->st.joint_torque[j] += t;
  }
}

/* Geyer's sheet law (model.h) from the start-of-step state, as equal and
 * opposite axial forces at the two cut points. Explicit: with k = 1.05e5
 * N/m on the 1.7 kg upper thigh, sqrt(k/m) dt = 0.03 at 0.125 ms and the
 * damping k |x| / v_p is at most about 2 kN s/m (c dt / m = 0.15): far from
 * the stability bound of the step. */
static void apply_sheet(nms_sim *s, int j) {
  const nms_model *m = &s->m;
  const nms_joint_def *jd = &m->joint[j];
  double x = s->kin.sheet_x[j], xd = s->kin.sheet_rate[j];
  double sg = x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
  double f = jd->sheet_k * x * (1.0 + sg * xd / jd->sheet_v);
  s->st.sheet_force[j] = f;
  s->st.joint_torque[j] = 0;
  s->st.limit_torque[j] = 0;
  double u[2], pa[2], pb[2];
  nms_sim_seg_axis(s, jd->a, u); /* nms_sim_update_kin's angles: the bodies have not moved since */
  nms_sim_kin_point(s, jd->a, m->seg[jd->a].points[jd->pa].p, pa, NULL);
  nms_sim_kin_point(s, jd->b, m->seg[jd->b].points[jd->pb].p, pb, NULL);
  dBodyAddForceAtPos(s->body[jd->b], f * u[0], f * u[1], 0, pb[0], pb[1], 0);
  dBodyAddForceAtPos(s->body[jd->a], -f * u[0], -f * u[1], 0, pa[0], pa[1], 0);
}

/* tau: the actuation layer's torques of this step; h: the (sub-)step */
static void apply_joint_torques(nms_sim *s, const double tau[NMS_MAX_JOINTS], double h) {
  const nms_model *m = &s->m;
  for (int j = 0; j < m->njoint; j++) {
    const nms_joint_def *jd = &m->joint[j];
    if (jd->type == NMS_JOINT_SHEET) {
      apply_sheet(s, j);
      continue;
    }
    double phi = s->kin.joint_angle[j], dphi = s->kin.joint_rate[j];
    double cap = m->limits.implicit_clamp ? m->joint_child_inertia[j] * fabs(dphi) / h
                                          : INFINITY;
    s->limit_motor[j] = 0;
    double lim = m->limits.motor ? motor_limit(s, j, phi, dphi)
                                 : nms_soft_limit_torque(phi, dphi, jd->lim_lo, jd->lim_hi,
                                                         m->limits.k, m->limits.w_max, cap);
    s->st.limit_torque[j] = lim;
    double total = tau[j] + s->st.ext_torque[j] + lim;
    s->st.joint_torque[j] = total;
    dBodyAddTorque(s->body[jd->a], 0, 0, total);
    dBodyAddTorque(s->body[jd->b], 0, 0, -total);
  }
}

/* external pushes (perturb.h): forces at a point of a segment, torques */
static void apply_pushes(nms_sim *s) {
  for (int i = 0; i < NMS_MAX_PUSHES; i++) {
    nms_push *p = &s->pt.push[i];
    p->applied_force[0] = p->applied_force[1] = p->applied_torque = 0;
    double w = nms_push_factor(p, s->st.step);
    if (w == 0) continue;
    double f[2] = {w * p->force[0], w * p->force[1]}, at[2];
    if (p->frame == NMS_FRAME_BODY) nms_rot2(s->kin.seg_angle[p->segment], (double[2]){f[0], f[1]}, f);
    nms_sim_point(s, p->segment, p->point, at, NULL);
    dBodyAddForceAtPos(s->body[p->segment], f[0], f[1], 0, at[0], at[1], 0);
    dBodyAddTorque(s->body[p->segment], 0, 0, w * p->torque);
    p->applied_force[0] = f[0];
    p->applied_force[1] = f[1];
    p->applied_torque = w * p->torque;
    p->applied_at[0] = at[0];
    p->applied_at[1] = at[1];
  }
}


/* keep every body exactly in the plane: no drift out of z = 0 */
static void project_planar(nms_sim *s) {
  for (int i = 0; i < s->m.nseg; i++) {
    dBodyID b = s->body[i];
    const dReal *p = dBodyGetPosition(b);
    const dReal *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b);
    const dReal *w = dBodyGetAngularVel(b);
    double a = 2 * atan2(q[3], q[0]);
    s->st.body_angle[i] = a;
    nms_set_planar_angle(b, a);
    dBodySetPosition(b, p[0], p[1], 0);
    dBodySetLinearVel(b, v[0], v[1], 0);
    dBodySetAngularVel(b, 0, 0, w[2]);
  }
}

/* The joints' error reduction: the world's, and each ball joint's own copy
 * (ODE gives a ball joint its own ERP, taken from the world's when it is
 * made, which dWorldSetERP does not reach). Set only when it changes. */
static void set_joint_erp(nms_sim *s, double erp) {
  if (erp == s->joint_erp) return;
  s->joint_erp = erp;
  dWorldSetERP(s->world, erp);
  for (int j = 0; j < s->m.njoint; j++)
    if (dJointGetType(s->joint[j]) == dJointTypeBall) dJointSetBallParam(s->joint[j], dParamERP, erp);
}

/* One physics step of length h under the step's torques: 0 when ODE ran
 * out of memory. h_full: the step it is a part of. The joints' error
 * correction (ERP) is scaled with h / h_full, so that a short piece of a
 * step corrects drift at the same rate as a whole step (ERP err / h would
 * otherwise grow without bound as the piece shrinks). */
int nms_sim_physics(nms_sim *s, const double tau[NMS_MAX_JOINTS], double h, double h_full) {
  set_joint_erp(s, h < h_full ? WORLD_ERP * h / h_full : WORLD_ERP);
  apply_joint_torques(s, tau, h);
  if (s->pt.used) apply_pushes(s);
  nms_sim_contacts(s, h);
  double t0 = s->time_ode ? nms_now_s() : 0;
  int stepped = dWorldStep(s->world, h);
  if (s->time_ode) s->ode_s += nms_now_s() - t0, s->ode_calls++;
  if (!stepped) {
    dJointGroupEmpty(s->contacts);
    return 0;
  }
  if (s->m.limits.motor) read_limit_motors(s);
  dJointGroupEmpty(s->contacts);
  /* ODE normalises the quaternions it is given: a NaN angle asserts there */
  project_planar(s);
  nms_sim_update_kin(s);
  return 1;
}

/* What a located switch rewinds: the bodies and the contact states (the
 * muscles' torques of the step are fixed before its physics). */
typedef struct physics_mark {
  nms_body_state body[NMS_MAX_SEGMENTS];
  nms_contact_state contact[NMS_MAX_CONTACTS];
} physics_mark;


static void mark_restore(nms_sim *s, const physics_mark *k) {
  nms_sim_restore_bodies(s, k->body);
  for (int i = 0; i < s->m.nseg; i++) s->st.body_angle[i] = k->body[i].angle;
  memcpy(s->st.contact, k->contact, sizeof s->st.contact);
  nms_sim_update_kin(s);
}


enum {
  MAX_SWITCHES = 8, /* located switches per step; more are taken at its end */
  MAX_LOCATE = 6,   /* regula falsi iterations per switch */
};

/* The physics of a (sub-)step h. Under Geyer's law every switch of a
 * contact (touch-down, lift-off, stick -> slide, slide -> stick) is located
 * inside the step: step, see which switching function crossed zero first,
 * find where (regula falsi on the rewound step, to 1e-3 h), step there,
 * switch, and go on with the rest of the step. Deterministic: the same
 * state gives the same sub-steps. */
int nms_sim_step_located(nms_sim *s, const double tau[NMS_MAX_JOINTS], double h, int *arrived) {
  if (s->ground.model != NMS_GROUND_GEYER || s->ground.friction != NMS_FRICTION_GEYER) {
    if (!nms_sim_physics(s, tau, h, h)) return 0;
    *arrived += nms_sim_contacts_after_step(s, h, -1, 0);
    return 1;
  }
  const int nc = s->m.ncontact;
  double left = h;
  for (int sw = 0;; sw++) {
    physics_mark mk;
    nms_sim_save_bodies(s, mk.body);
    memcpy(mk.contact, s->st.contact, sizeof mk.contact);
    double g0[NMS_MAX_CONTACTS][NMS_EVENTS];
    for (int c = 0; c < nc; c++)
      for (int w = 0; w < NMS_EVENTS; w++) g0[c][w] = nms_sim_point_event(s, c, w, 0);
    if (!nms_sim_physics(s, tau, left, h)) return 0;
    int first = -1, which = 0;
    double a_first = 2, g_first = 0;
    for (int c = 0; sw < MAX_SWITCHES && c < nc; c++) {
      for (int w = 0; w < NMS_EVENTS; w++) {
        double g1 = nms_sim_point_event(s, c, w, left);
        if (!(g0[c][w] <= 0 && g1 > 0)) continue; /* NAN: no such switch now */
        double a = g0[c][w] / (g0[c][w] - g1);
        if (a < a_first) a_first = a, first = c, which = w, g_first = g1;
      }
    }
    if (first < 0) {
      *arrived += nms_sim_contacts_after_step(s, left, -1, 0);
      return 1;
    }
    /* regula falsi (Illinois) on t in (lo, hi], g(lo) <= 0 < g(hi) */
    double lo = 0, glo = g0[first][which], hi = left, ghi = g_first;
    double t = left * (a_first < 1e-4 ? 1e-4 : a_first);
    int side = 0;
    for (int it = 0;; it++) {
      mark_restore(s, &mk);
      if (!nms_sim_physics(s, tau, t, h)) return 0;
      double g = nms_sim_point_event(s, first, which, t);
      if (g > 0) hi = t, ghi = g, glo *= side == 1 ? 0.5 : 1, side = 1;
      else lo = t, glo = g, ghi *= side == -1 ? 0.5 : 1, side = -1;
      if (it + 1 >= MAX_LOCATE || hi - lo <= 1e-3 * h) break;
      t = lo + (hi - lo) * glo / (glo - ghi);
      if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    }
    *arrived += nms_sim_contacts_after_step(s, t, first, which);
    left -= t;
    if (left <= 1e-9 * h) return 1;
  }
}
