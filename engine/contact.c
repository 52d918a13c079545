/* Ground contact laws (see contact.h). */
#include "contact.h"

#include <math.h>

void nms_geyer_ground_default(double body_mass, double gravity, nms_geyer_ground *g) {
  /* geyer2010.md 4, [MI]: stiffnesses scale with body weight */
  g->k_y = body_mass * gravity / 0.01;
  g->v_y_max = 0.03;
  g->k_x = body_mass * gravity / 0.1;
  g->v_x_max = 0.03;
  g->mu_slide = 0.8;
  g->mu_stick = 0.9;
  g->v_lim = 0.01;
}

/* Geyer 2010 ground, [SL] "Ground Friction Model": F_y = k d (1 - y'/v_max) */
double nms_geyer_normal_force(const nms_geyer_ground *g, double depth, double dvn) {
  if (depth <= 0 || dvn >= g->v_y_max) return 0;
  return g->k_y * depth * (1 - dvn / g->v_y_max);
}

/* Geyer 2010 stiction: F_x = -k dx (1 + sgn(dx) x'/v_max) */
double nms_geyer_stick_force(const nms_geyer_ground *g, double dx, double v, double fn) {
  if (fn <= 0) return 0;
  double sgn = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  return -g->k_x * dx * (1 + sgn * v / g->v_x_max);
}

/* Geyer 2010 sliding: F_x = -sgn(x') mu_slide F_y */
double nms_geyer_slide_force(const nms_geyer_ground *g, double v, double fn) {
  double sgn = v > 0 ? 1 : (v < 0 ? -1 : 0);
  return -sgn * g->mu_slide * fn;
}

/* what lift-off resets under either law */
static void lift_off(nms_contact_state *c) {
  c->in_contact = 0;
  c->mode = NMS_SLIDING;
  c->steps = 0;
}

void nms_geyer_latch(const nms_geyer_ground *g, nms_contact_state *c, int touching, double s,
                     double v, double ft, double fn) {
  if (!touching) {
    /* lift-off: every contact state resets, the latch's memory too */
    lift_off(c);
    c->was_slow = 0;
    c->was_over = 0;
    c->anchor = s;
    return;
  }
  if (!c->in_contact) {
    /* touch-down: [SL] sticks from the start, anchored where the point lands */
    c->in_contact = 1;
    c->mode = NMS_STICKING;
    c->steps = 0;
    c->anchor = s;
    c->was_slow = fabs(v) < g->v_lim;
    c->was_over = 0;
    return;
  }
  c->steps++;
  int slow = fabs(v) < g->v_lim;
  /* an implicit contact row caps |F_t| at exactly mu_stick F_n: reaching the
   * cap (to round-off) is the stiction limit being exceeded */
  int over = fn > 0 && fabs(ft) >= g->mu_stick * fn * (1 - 1e-9);
  if (c->mode == NMS_SLIDING && slow && !c->was_slow) {
    c->mode = NMS_STICKING;
    c->anchor = s;
  } else if (c->mode == NMS_STICKING && over && !c->was_over) {
    c->mode = NMS_SLIDING;
  }
  c->was_slow = slow;
  c->was_over = over;
}

void nms_geyer_drag(const nms_geyer_ground *g, nms_contact_state *c, int touching, double s,
                    double v, double ft, double fn) {
  if (!touching) {
    lift_off(c);
    return;
  }
  if (c->in_contact) c->steps++;
  else c->in_contact = 1, c->steps = 0;
  c->mode = NMS_STICKING;
  if (fn <= 0) {
    c->anchor = s;
    return;
  }
  /* ft and fn are the law at the end-of-step state (a return mapping: the
   * same test for the implicit and explicit integrations, not the force the
   * step applied, which ODE's LCP bounds by a normal force solved before
   * friction): beyond the bound, the point slipped this step */
  if (fabs(ft) <= g->mu_slide * fn) return;
  c->mode = NMS_SLIDING;
  double dx = s - c->anchor;
  double sgn = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  double gain = 1 + sgn * v / g->v_x_max; /* the law's rate factor */
  if (sgn == 0 || gain <= 0) return;       /* returning faster than v_max: the law is at 0 */
  c->anchor = s - sgn * g->mu_slide * fn / (g->k_x * gain);
}

static void reset_contact(nms_contact_state *c, int touching, double s) {
  c->in_contact = touching;
  c->mode = touching ? NMS_TOUCHDOWN : NMS_SLIDING;
  c->steps = 0;
  c->was_slow = 0;
  c->was_over = 0;
  c->anchor = s;
}

/* |F_stick| - mu_stick F_n of the law at this state. The stick force here
 * is not gated by F_n > 0: the gated test jumps from > 0 (F_n -> 0+, any
 * stretch exceeds the limit) to 0 (F_n = 0), and a zero-crossing detector in
 * continuous time, [SL]'s, always switches on the way down; the ungated
 * force is that limit, which a step that unloads the point in one go also
 * sees. */
static double stick_excess(const nms_geyer_ground *g, const nms_contact_state *c, double depth,
                           double vn, double s, double v) {
  double fn = nms_geyer_normal_force(g, depth, vn);
  return fabs(nms_geyer_stick_force(g, s - c->anchor, v, 1)) - g->mu_stick * fn;
}

double nms_geyer_event(const nms_geyer_ground *g, const nms_contact_state *c, int which,
                       double depth, double vn, double s, double v) {
  if (which == NMS_EVENT_CONTACT) return c->in_contact ? -depth : depth;
  if (!c->in_contact) return NAN;
  switch (c->mode) {
  case NMS_STICKING:
    return stick_excess(g, c, depth, vn, s, v);
  case NMS_SLIDING:
    return c->was_slow ? NAN : g->v_lim - fabs(v);
  default:
    return NAN; /* the touch-down step ends with the step */
  }
}

void nms_geyer_switch(const nms_geyer_ground *g, nms_contact_state *c, int which, double s,
                      double v) {
  if (which == NMS_EVENT_CONTACT) {
    reset_contact(c, !c->in_contact, s); /* touch-down: the anchor is the landing point */
  } else if (c->mode == NMS_STICKING) {
    c->mode = NMS_SLIDING;
    c->was_slow = fabs(v) < g->v_lim;
    c->was_over = 1;
  } else if (c->mode == NMS_SLIDING) {
    c->mode = NMS_STICKING; /* re-anchored: the stretch restarts at 0 */
    c->anchor = s;
    c->was_slow = 1;
    c->was_over = 0;
  }
}

void nms_geyer_after_step(const nms_geyer_ground *g, nms_contact_state *c, double depth,
                          double vn, double s, double v) {
  if (c->in_contact) c->steps++;
  for (int w = 0; w < NMS_EVENTS; w++)
    if (nms_geyer_event(g, c, w, depth, vn, s, v) > 0) nms_geyer_switch(g, c, w, s, v);
  if (c->in_contact && c->mode == NMS_TOUCHDOWN && c->steps > 0) {
    c->mode = NMS_STICKING; /* [SL]'s latch starts at 1: anchored where it landed */
    if (stick_excess(g, c, depth, vn, s, v) > 0) nms_geyer_switch(g, c, NMS_EVENT_FRICTION, s, v);
  }
  if (c->in_contact && c->mode == NMS_SLIDING) c->was_slow = fabs(v) < g->v_lim;
}

void nms_soft_erp_cfm(double k, double c, double h, double *erp, double *cfm) {
  double d = h * k + c;
  *erp = h * k / d;
  *cfm = 1 / d;
}
