/* The sim's planar helpers and kinematics: the one place ODE's bodies are
 * read into nms_kin (segment angles and velocities, joint angles and rates,
 * contact points, the sheets' stretch, the centre of mass), and the bodies'
 * copy out of and into ODE (the snapshot's and the located switches'). */
#include <math.h>
#include <ode/ode.h>
#include <string.h>

#include "sim_kin.h"
#include "sim_world.h"

void nms_rot2(double a, const double p[2], double out[2]) {
  double c = cos(a), s = sin(a);
  out[0] = c * p[0] - s * p[1];
  out[1] = s * p[0] + c * p[1];
}

/* fmod(a, 2 pi) is a itself when |a| < 2 pi (fmod is exact): the call is
 * skipped then, the same bits (a body's 2 atan2 is always within) */
static double wrap_pi(double a) {
  if (!(fabs(a) < 2 * M_PI)) a = fmod(a, 2 * M_PI);
  if (a > M_PI) a -= 2 * M_PI;
  if (a <= -M_PI) a += 2 * M_PI;
  return a;
}

/* into [c - pi, c + pi): a joint's angle is read in a window centred on its
 * range, so a knee folded past 0 deg reads negative, not 359 deg */
static double wrap_around(double a, double c) {
  a = a - c + M_PI;
  if (!(fabs(a) < 2 * M_PI)) a = fmod(a, 2 * M_PI); /* the same bits: see wrap_pi */
  if (a < 0) a += 2 * M_PI;
  return a + c - M_PI;
}

/* a point of segment i relative to its CoM, segment frame */
void nms_rel_com(const nms_segment_def *sd, const double p[2], double out[2]) {
  out[0] = p[0] - sd->com[0];
  out[1] = p[1] - sd->com[1];
}

/* the one place a planar angle becomes an ODE orientation (ODE normalises
 * the quaternion it is given, so the same angle always gives the same bits) */
void nms_set_planar_angle(dBodyID b, double a) {
  dQuaternion q = {cos(a / 2), 0, 0, sin(a / 2)};
  dBodySetQuaternion(b, q);
}

/* ---- kinematics ---- */

static void sheet_kin(nms_sim *s, int j);

/* segment i's cos and sin of its angle 2 atan2(q_z, q_w) as nms_sim_update_kin read
 * it (valid until the body moves: nms_sim_update_kin follows every move) */
static void seg_trig(nms_sim *s, int i) {
  if (!s->trig_ok[i]) {
    s->cos_a[i] = cos(s->raw_angle[i]);
    s->sin_a[i] = sin(s->raw_angle[i]);
    s->trig_ok[i] = 1;
  }
}

/* nms_sim_point inside the step, from nms_sim_update_kin's angles: the same numbers
 * (nms_rot2 of the same angle) without an atan2, cos and sin per call */
void nms_sim_kin_point(nms_sim *s, int seg, const double local[2], double pos[2], double vel[2]) {
  double r[2];
  nms_rel_com(&s->m.seg[seg], local, r);
  seg_trig(s, seg);
  double rw0 = s->cos_a[seg] * r[0] - s->sin_a[seg] * r[1];
  double rw1 = s->sin_a[seg] * r[0] + s->cos_a[seg] * r[1];
  const dReal *p = dBodyGetPosition(s->body[seg]);
  pos[0] = p[0] + rw0;
  pos[1] = p[1] + rw1;
  if (vel) {
    const dReal *v = dBodyGetLinearVel(s->body[seg]);
    const dReal *w = dBodyGetAngularVel(s->body[seg]);
    vel[0] = v[0] - w[2] * rw1;
    vel[1] = v[1] + w[2] * rw0;
  }
}

/* cos and sin of segment i's wrapped angle k->seg_angle[i]: nms_sim_update_kin's
 * when the wrap left the angle's bits as they were (the usual case) */
void nms_sim_seg_axis(nms_sim *s, int i, double u[2]) {
  double ang = s->kin.seg_angle[i];
  if (!memcmp(&ang, &s->raw_angle[i], sizeof ang)) {
    seg_trig(s, i);
    u[0] = s->cos_a[i];
    u[1] = s->sin_a[i];
  } else {
    u[0] = cos(ang);
    u[1] = sin(ang);
  }
}

void nms_sim_update_kin(nms_sim *s) {
  const nms_model *m = &s->m;
  nms_kin *k = &s->kin;
  double mx = 0, my = 0, mvx = 0, mvy = 0;
  for (int i = 0; i < m->nseg; i++) {
    const dReal *p = dBodyGetPosition(s->body[i]);
    const dReal *q = dBodyGetQuaternion(s->body[i]);
    const dReal *v = dBodyGetLinearVel(s->body[i]);
    const dReal *w = dBodyGetAngularVel(s->body[i]);
    k->seg_pos[i][0] = p[0];
    k->seg_pos[i][1] = p[1];
    k->seg_vel[i][0] = v[0];
    k->seg_vel[i][1] = v[1];
    double a = 2 * atan2(q[3], q[0]);
    s->raw_angle[i] = a;
    s->trig_ok[i] = 0;
    k->seg_angle[i] = wrap_pi(a);
    k->seg_omega[i] = w[2];
    double mi = m->seg[i].mass;
    mx += mi * p[0];
    my += mi * p[1];
    mvx += mi * v[0];
    mvy += mi * v[1];
  }
  k->com[0] = mx / m->total_mass;
  k->com[1] = my / m->total_mass;
  k->com_vel[0] = mvx / m->total_mass;
  k->com_vel[1] = mvy / m->total_mass;
  for (int j = 0; j < m->njoint; j++) {
    const nms_joint_def *jd = &m->joint[j];
    k->joint_angle[j] = wrap_around(jd->offset + k->seg_angle[jd->a] - k->seg_angle[jd->b], m->joint_center[j]);
    k->joint_rate[j] = k->seg_omega[jd->a] - k->seg_omega[jd->b];
  }
  for (int j = 0; j < m->njoint; j++)
    if (m->joint[j].type == NMS_JOINT_SHEET) sheet_kin(s, j);
  /* contact points: the segment's cos and sin once for all its points (the
   * same numbers nms_sim_point computes) */
  for (int c = 0; c < m->ncontact; c++) {
    const nms_contact_def *cd = &m->contact[c];
    int i = cd->segment;
    seg_trig(s, i);
    double r[2];
    nms_rel_com(&m->seg[i], m->seg[i].points[cd->point].p, r);
    double rw0 = s->cos_a[i] * r[0] - s->sin_a[i] * r[1];
    double rw1 = s->sin_a[i] * r[0] + s->cos_a[i] * r[1];
    const dReal *p = dBodyGetPosition(s->body[i]);
    const dReal *v = dBodyGetLinearVel(s->body[i]);
    const dReal *w = dBodyGetAngularVel(s->body[i]);
    k->contact_pos[c][0] = p[0] + rw0;
    k->contact_pos[c][1] = p[1] + rw1;
    k->contact_vel[c][0] = v[0] - w[2] * rw1;
    k->contact_vel[c][1] = v[1] + w[2] * rw0;
  }
}

/* a sheet's compression x = -(p_b - p_a) . u_a and its rate, with u_a the
 * axis of segment a and p_a, p_b the cut points on a and b (equal at x = 0) */
static void sheet_kin(nms_sim *s, int j) {
  const nms_model *m = &s->m;
  const nms_joint_def *jd = &m->joint[j];
  nms_kin *k = &s->kin;
  double pa[2], va[2], pb[2], vb[2];
  nms_sim_kin_point(s, jd->a, m->seg[jd->a].points[jd->pa].p, pa, va);
  nms_sim_kin_point(s, jd->b, m->seg[jd->b].points[jd->pb].p, pb, vb);
  double w = k->seg_omega[jd->a], u[2];
  nms_sim_seg_axis(s, jd->a, u);
  double du[2] = {-w * u[1], w * u[0]};
  double d[2] = {pb[0] - pa[0], pb[1] - pa[1]};
  k->sheet_x[j] = -(d[0] * u[0] + d[1] * u[1]);
  k->sheet_rate[j] = -((vb[0] - va[0]) * u[0] + (vb[1] - va[1]) * u[1] + d[0] * du[0] + d[1] * du[1]);
}

void nms_sim_point(const nms_sim *s, int seg, const double local[2], double pos[2],
                   double vel[2]) {
  const nms_segment_def *sd = &s->m.seg[seg];
  double r[2], rw[2];
  nms_rel_com(sd, local, r);
  const dReal *p = dBodyGetPosition(s->body[seg]);
  const dReal *q = dBodyGetQuaternion(s->body[seg]);
  nms_rot2(2 * atan2(q[3], q[0]), r, rw);
  pos[0] = p[0] + rw[0];
  pos[1] = p[1] + rw[1];
  if (vel) {
    const dReal *v = dBodyGetLinearVel(s->body[seg]);
    const dReal *w = dBodyGetAngularVel(s->body[seg]);
    vel[0] = v[0] - w[2] * rw[1];
    vel[1] = v[1] + w[2] * rw[0];
  }
}

void nms_sim_save_bodies(const nms_sim *s, nms_body_state *body) {
  for (int i = 0; i < s->m.nseg; i++) {
    nms_body_state *b = &body[i];
    memcpy(b->pos, dBodyGetPosition(s->body[i]), sizeof b->pos);
    memcpy(b->quat, dBodyGetQuaternion(s->body[i]), sizeof b->quat);
    memcpy(b->vel, dBodyGetLinearVel(s->body[i]), sizeof b->vel);
    memcpy(b->avel, dBodyGetAngularVel(s->body[i]), sizeof b->avel);
    b->angle = s->st.body_angle[i];
  }
}

void nms_sim_restore_bodies(nms_sim *s, const nms_body_state *body) {
  for (int i = 0; i < s->m.nseg; i++) {
    const nms_body_state *b = &body[i];
    dBodySetPosition(s->body[i], b->pos[0], b->pos[1], b->pos[2]);
    nms_set_planar_angle(s->body[i], b->angle);
    dBodySetLinearVel(s->body[i], b->vel[0], b->vel[1], b->vel[2]);
    dBodySetAngularVel(s->body[i], b->avel[0], b->avel[1], b->avel[2]);
    dBodySetForce(s->body[i], 0, 0, 0);
    dBodySetTorque(s->body[i], 0, 0, 0);
  }
}
