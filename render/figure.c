/* nmv_figure helpers: clear and append into the fixed-capacity lists. */
#include "figure.h"

#include <string.h>

void nmv_figure_clear(nmv_figure *f) {
  memset(f, 0, sizeof *f);
  f->camera.center[1] = 1.0;
  f->camera.m_per_height = 2.0;
}

int nmv_figure_add_segment(nmv_figure *f, double ax, double ay, double bx, double by, int side,
                           double thickness) {
  if (f->nsegments >= NMV_MAX_SEGMENTS) return -1;
  nmv_segment *s = &f->segments[f->nsegments];
  s->a[0] = ax, s->a[1] = ay, s->b[0] = bx, s->b[1] = by;
  s->side = side;
  s->thickness = thickness;
  return f->nsegments++;
}

int nmv_figure_add_joint(nmv_figure *f, double x, double y, double radius, int side) {
  if (f->njoints >= NMV_MAX_JOINTS) return -1;
  nmv_joint *j = &f->joints[f->njoints];
  j->p[0] = x, j->p[1] = y;
  j->radius = radius;
  j->side = side;
  return f->njoints++;
}

int nmv_figure_add_muscle(nmv_figure *f, const double *pts, int n, double activation, int kind,
                          int side) {
  if (f->nmuscles >= NMV_MAX_MUSCLES || n < 2 || n > NMV_MUSCLE_POINTS) return -1;
  nmv_muscle *m = &f->muscles[f->nmuscles];
  m->npoints = n;
  for (int i = 0; i < n; i++) m->p[i][0] = pts[2 * i], m->p[i][1] = pts[2 * i + 1];
  m->activation = activation;
  m->kind = kind;
  m->side = side;
  return f->nmuscles++;
}

int nmv_figure_add_push(nmv_figure *f, double x, double y, double fx, double fy, double torque) {
  if (f->npushes >= NMV_MAX_PUSHES) return -1;
  nmv_push *p = &f->pushes[f->npushes];
  p->p[0] = x, p->p[1] = y;
  p->force[0] = fx, p->force[1] = fy;
  p->torque = torque;
  return f->npushes++;
}

int nmv_figure_add_contact(nmv_figure *f, double x, double y, double fx, double fy) {
  if (f->ncontacts >= NMV_MAX_CONTACTS) return -1;
  nmv_contact *c = &f->contacts[f->ncontacts];
  c->p[0] = x, c->p[1] = y;
  c->force[0] = fx, c->force[1] = fy;
  return f->ncontacts++;
}

int nmv_figure_add_ground(nmv_figure *f, double x, double y) {
  if (f->nground >= NMV_MAX_GROUND) return -1;
  f->ground[f->nground][0] = x;
  f->ground[f->nground][1] = y;
  return f->nground++;
}

void nmv_figure_set_title(nmv_figure *f, const char *title) {
  size_t n = title ? strlen(title) : 0;
  if (n > NMV_TITLE_LEN - 1) n = NMV_TITLE_LEN - 1;
  if (n) memcpy(f->title, title, n);
  f->title[n] = '\0';
}

/* a mid-stance pose on the right leg, left leg swinging (coordinates in m) */
void nmv_figure_example(nmv_figure *f) {
  static const double hip[2] = {0.0, 0.95}, head[2] = {0.03, 1.75};
  /* knee, ankle, heel, toe for left (0, swing) and right (1, stance) */
  static const double leg[2][4][2] = {{{0.20, 0.55}, {-0.05, 0.22}, {-0.10, 0.20}, {0.08, 0.12}},
                                      {{0.05, 0.50}, {0.00, 0.08}, {-0.05, 0.00}, {0.16, 0.00}}};
  nmv_figure_clear(f);
  nmv_figure_set_title(f, "example");
  f->time = 1.5;
  f->camera.center[0] = 0.0, f->camera.center[1] = 0.9;
  f->camera.m_per_height = 2.0;
  f->treadmill = 1, f->belt_speed = 1.3, f->belt_phase = 0.42;
  nmv_figure_add_ground(f, -3.0, 0.0);
  nmv_figure_add_ground(f, 3.0, 0.0);

  nmv_figure_add_segment(f, hip[0], hip[1], head[0], head[1], NMV_CENTRE, 0.10);
  for (int s = 0; s < 2; s++) {
    const double(*p)[2] = leg[s];
    nmv_figure_add_segment(f, hip[0], hip[1], p[0][0], p[0][1], s, 0.06);
    nmv_figure_add_segment(f, p[0][0], p[0][1], p[1][0], p[1][1], s, 0.05);
    nmv_figure_add_segment(f, p[2][0], p[2][1], p[3][0], p[3][1], s, 0.04);
    nmv_figure_add_joint(f, p[0][0], p[0][1], 0.025, s);
    nmv_figure_add_joint(f, p[1][0], p[1][1], 0.02, s);
    /* SOL, TA, GAS, VAS, HAM, GLU, HFL as rough lines of action */
    double mx = 0.5 * (p[0][0] + p[1][0]), my = 0.5 * (p[0][1] + p[1][1]);
    double tx = 0.5 * (hip[0] + p[0][0]), ty = 0.5 * (hip[1] + p[0][1]);
    const double sol[] = {mx - 0.02, my, p[2][0], p[2][1] + 0.02};
    const double ta[] = {mx + 0.03,      my + 0.05,      p[1][0] + 0.05,
                         p[1][1] + 0.01, p[3][0] - 0.05, p[3][1] + 0.02};
    const double gas[] = {p[0][0] - 0.03, p[0][1] + 0.05, p[2][0] - 0.01, p[2][1] + 0.03};
    const double vas[] = {tx + 0.03,     ty, p[0][0] + 0.05, p[0][1] + 0.02, p[0][0] + 0.02,
                          p[0][1] - 0.06};
    const double ham[] = {hip[0] - 0.06, hip[1] + 0.02, p[0][0] - 0.04, p[0][1] - 0.03};
    const double glu[] = {hip[0] - 0.08, hip[1] + 0.08, tx - 0.03, ty};
    const double hfl[] = {hip[0] + 0.07, hip[1] + 0.10, hip[0] + 0.05,
                          hip[1] - 0.03, tx + 0.02,     ty + 0.05};
    const double act[] = {s ? 0.8 : 0.05, s ? 0.1 : 0.6,  s ? 0.5 : 0.02, s ? 0.7 : 0.05,
                           s ? 0.3 : 0.2,  s ? 0.4 : 0.01, s ? 0.02 : 0.9};
    nmv_figure_add_muscle(f, sol, 2, act[0], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, ta, 3, act[1], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, gas, 2, act[2], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, vas, 3, act[3], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, ham, 2, act[4], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, glu, 2, act[5], NMV_MUSCLE, s);
    nmv_figure_add_muscle(f, hfl, 3, act[6], NMV_MUSCLE, s);
  }
  nmv_figure_add_joint(f, hip[0], hip[1], 0.03, NMV_CENTRE);
  const double spring[] = {0.10, 1.05, 0.12, 0.75};
  nmv_figure_add_muscle(f, spring, 2, 0.3, NMV_SPRING, NMV_CENTRE);
  nmv_figure_add_contact(f, -0.05, 0.0, -60.0, 420.0);
  nmv_figure_add_contact(f, 0.16, 0.0, 40.0, 300.0);
}
