/* The current pose as a GL-free figure (render/figure.h): segments, joints,
 * schematic muscle lines coloured by activation (springs as zigzags, robot
 * cables), contact forces, the ground and the belt. The Geyer model has no
 * muscle paths (its MTUs act through moment-arm laws), so the lines are a
 * drawing only: attachment points are fractions of segment lengths. */
#include <math.h>
#include <string.h>

#include "sim_figure.h"

#include "actuation.h"

/* local point at fraction fx of the segment's length along its axis and fy
 * of its length towards its left normal (posterior for upright limbs) */
static void seg_point(const nms_sim *s, int seg, double fx, double fy, double out[2]) {
  const nms_segment_def *sd = &nms_sim_model(s)->seg[seg];
  double local[2] = {fx * sd->length, fy * sd->length};
  nms_sim_point(s, seg, local, out, NULL);
}

/* a segment's drawn line: its extreme named points along its axis */
static void seg_line(const nms_sim *s, int seg, double a[2], double b[2]) {
  const nms_segment_def *sd = &nms_sim_model(s)->seg[seg];
  double lo[2] = {0, 0}, hi[2] = {sd->length, 0};
  if (sd->npoints > 0) {
    lo[0] = hi[0] = sd->points[0].p[0];
    for (int i = 0; i < sd->npoints; i++) {
      if (sd->points[i].p[0] < lo[0]) lo[0] = sd->points[i].p[0];
      if (sd->points[i].p[0] > hi[0]) hi[0] = sd->points[i].p[0];
    }
    if (hi[0] - lo[0] < 1e-9) hi[0] = lo[0] + sd->length;
  }
  nms_sim_point(s, seg, lo, a, NULL);
  nms_sim_point(s, seg, hi, b, NULL);
}

enum { HAT, THIGH, SHANK, FOOT };

/* schematic attachments: {segment kind, fraction along, fraction across} x 2 */
static const struct {
  int seg[2];
  double f[2][2];
} MUSCLE_LINES[NMM_MUSCLE_COUNT] = {
    [NMM_SOL] = {{SHANK, FOOT}, {{0.55, 0.07}, {-1.0, 0.08}}},
    [NMM_TA] = {{SHANK, FOOT}, {{0.65, -0.06}, {-0.45, 0.15}}},
    [NMM_GAS] = {{THIGH, FOOT}, {{0.08, 0.09}, {-1.0, 0.12}}},
    [NMM_VAS] = {{THIGH, SHANK}, {{0.55, -0.09}, {0.9, -0.08}}},
    [NMM_HAM] = {{HAT, SHANK}, {{0.02, 0.12}, {0.85, 0.07}}},
    [NMM_GLU] = {{HAT, THIGH}, {{0.10, 0.12}, {0.75, 0.08}}},
    [NMM_HFL] = {{HAT, THIGH}, {{0.12, -0.10}, {0.7, -0.09}}},
};

/* the segments of leg l: hat, thigh, shank, foot (-1 where missing) */
static void leg_segments(const nms_model *m, int l, int seg[4]) {
  int hip = m->leg_joint[l][2], knee = m->leg_joint[l][1], ankle = m->leg_joint[l][0];
  seg[HAT] = hip >= 0 ? m->joint[hip].a : -1;
  /* the thigh below the hip: the knee's proximal segment (with Geyer's
   * split thigh the hip holds only its upper fifth) */
  seg[THIGH] = knee >= 0 ? m->joint[knee].b : hip >= 0 ? m->joint[hip].b : -1;
  seg[SHANK] = knee >= 0 ? m->joint[knee].a : -1;
  seg[FOOT] = ankle >= 0 ? m->joint[ankle].b : -1;
}

static void add_line(nmv_figure *f, const nms_sim *s, const int seg[4], int k, double act,
                     int kind, int side) {
  double pts[4];
  if (seg[MUSCLE_LINES[k].seg[0]] < 0 || seg[MUSCLE_LINES[k].seg[1]] < 0) return;
  for (int e = 0; e < 2; e++) {
    int sg = seg[MUSCLE_LINES[k].seg[e]];
    double fx = MUSCLE_LINES[k].f[e][0];
    /* the foot's frame starts at the ball: -1.0 means its heel end */
    if (MUSCLE_LINES[k].seg[e] == FOOT) fx = fx * 1.0;
    seg_point(s, sg, fx, MUSCLE_LINES[k].f[e][1], pts + 2 * e);
  }
  nmv_figure_add_muscle(f, pts, 2, act, kind, side);
}

int nms_sim_fill_figure(const nms_sim *s, nmv_figure *f) {
  const nms_model *m = nms_sim_model(s);
  const nms_state *st = nms_sim_state(s);
  const nms_kin *k = nms_sim_kin(s);
  nmv_figure_clear(f);
  nmv_figure_set_title(f, m->name);
  f->time = nms_sim_time(s);
  /* legs first (left behind, drawn first), then the trunk */
  for (int i = 0; i < m->nseg; i++) {
    double a[2], b[2];
    seg_line(s, i, a, b);
    nmv_figure_add_segment(f, a[0], a[1], b[0], b[1], m->seg[i].side, 0.0);
  }
  for (int j = 0; j < m->njoint; j++) {
    const nms_joint_def *jd = &m->joint[j];
    double p[2];
    nms_sim_point(s, jd->a, m->seg[jd->a].points[jd->pa].p, p, NULL);
    nmv_figure_add_joint(f, p[0], p[1], 0.0, jd->leg >= 0 ? jd->leg : 2);
  }
  const nms_actuation *a = nms_sim_actuation(s);
  for (int l = 0; a && l < 2; l++) {
    int seg[4];
    leg_segments(m, l, seg);
    for (int mu = 0; a->muscles && mu < NMM_MUSCLE_COUNT; mu++) {
      const nms_mtu_def *d = &a->mtu[l][mu];
      if (!d->present || d->mode == NMS_MTU_REMOVED) continue;
      int spring = st->act.replaced[l][mu];
      double act = spring ? (st->act.spring_on[l][mu] ? 1 : 0) : st->act.mtu[l][mu].act;
      add_line(f, s, seg, mu, act, spring ? 1 : 0, l);
    }
    for (int c = 0; c < a->ncable; c++) {
      if (a->cable[c].leg != l) continue;
      int two = a->cable[c].c.n > 1;
      double load = st->act.cable_force[c] > 0 ? 1 : 0;
      add_line(f, s, seg, two ? NMM_GAS : NMM_SOL, load, 2, l);
    }
  }
  for (int c = 0; c < m->ncontact; c++) {
    double fc[2];
    int t;
    nms_sim_contact_force(s, c, fc, &t);
    if (t || fabs(fc[1]) > 1e-9)
      nmv_figure_add_contact(f, k->contact_pos[c][0], k->contact_pos[c][1], fc[0], fc[1]);
  }
  const nms_perturb_state *pt = nms_sim_perturb(s);
  for (int i = 0; pt->used && i < NMS_MAX_PUSHES; i++) {
    const nms_push *p = &pt->push[i];
    if (p->applied_force[0] != 0 || p->applied_force[1] != 0 || p->applied_torque != 0)
      nmv_figure_add_push(f, p->applied_at[0], p->applied_at[1], p->applied_force[0], p->applied_force[1],
                          p->applied_torque);
  }
  const nms_ground_def *g = nms_sim_ground(s); /* the one in use */
  for (int i = 0; i < g->nvert; i++)
    nmv_figure_add_ground(f, g->vert[i][0], g->vert[i][1]);
  if (g->belt_speed != 0) {
    f->treadmill = 1;
    f->belt_speed = g->belt_speed;
    f->belt_phase = st->belt_pos;
  }
  /* camera on the trunk, at the body's scale: 1.6 body heights per image */
  int h = m->fall.hat_segment >= 0 ? m->fall.hat_segment : 0;
  double top = 0;
  for (int i = 0; i < m->nseg; i++) top += m->seg[i].side == 2 ? m->seg[i].length : 0;
  double height = top > 0 ? top : 1.0;
  int hip = m->leg_joint[0][2], knee = m->leg_joint[0][1];
  if (hip >= 0) height += m->seg[m->joint[hip].b].length;
  if (knee >= 0) height += m->seg[m->joint[knee].a].length;
  if (hip >= 0 && knee >= 0 && m->joint[knee].b != m->joint[hip].b)
    height += m->seg[m->joint[knee].b].length; /* a split thigh */
  f->camera.center[0] = k->seg_pos[h][0];
  /* on slopes and steps the camera rides the ground under the trunk (0 on flat ground) */
  f->camera.center[1] = nms_sim_ground_height(s, k->seg_pos[h][0]) + 0.5 * height;
  f->camera.m_per_height = 1.3 * height;
  return 0;
}
