/* A variable, error-controlled step (scene field numerics.adaptive): what
 * Simulink's variable-step solvers do for the seed's runs (ode15s, RelTol
 * 1e-3, AbsTol 1e-4), for the engine's first-order step.
 *
 * Step doubling: from the state y0 at tick t (a tick is the scene's dt),
 * one step of 2h gives y1; y0 is put back and two steps of h give y2, the
 * solution kept. For a first-order method the local errors are about
 * 4 C h^2 and 2 C h^2, so y2 - y1 estimates y2's error. Its norm is
 * MATLAB's: max_i |y2_i - y1_i| / (rtol max(|y0_i|, |y2_i|) + atol) over the
 * bodies' positions, angles and velocities, the muscles' CE lengths and
 * activations and the reflexes' load filters; a step is accepted when it is
 * at most 1 (or when h is already h_min: counted as forced), else y0 is put
 * back and h shrinks by 0.9 err^(-1/2), rounded down to the ladder and at
 * least halved. After an accepted step h doubles when 0.9 err^(-1/2) >= 2
 * (not right after a rejection).
 *
 * The ladder: h = dt 2^k, k = 0 ... levels (h_max = dt 2^levels), and a
 * step of 2h starts at a multiple of 2h ticks (a smaller h is taken until
 * it does), so the step counter stays an integer count of dt, recordings
 * every 2^j ticks land on their grid, and the step ends exactly at a run's
 * end (a run that leaves one tick takes it unchecked). The reflexes stay on
 * the dt grid: a step of h = 2^k dt runs their 2^k steps of dt on the
 * sensors of its start (the delay lines and filters of the fixed step at
 * dt, sensors held over the step) and its MTUs and physics once under the
 * first stimulation (the robot's CPG likewise, actuation.c); the located
 * contact switches work inside every physics step as in the fixed step.
 * The delayed values a step pops are those of the fixed step at its h, so a
 * controller that cannot change h (h_max = dt) gives the fixed-step run at
 * dt bit for bit (the same calls in the same order), and one that never
 * does the fixed-step run at its h but for the rounding of the leg-load
 * filter's 2^k steps (tests/lua/api/test_adaptive.lua, tests/test_adaptive.c).
 *
 * Putting y0 back: the snapshot (state, bodies, perturbation block, this
 * controller) and, of the reflexes' delay samples, only those a step of 2h
 * overwrites (each line's next 2h slots from its head), never the whole
 * tail (15 MB at dt = 0.12 us). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"
#include "sim_world.h"

static const double SAFETY = 0.9;

static const nmn_reflex_params *reflex_params(const nms_sim *s) {
  const nms_actuation *a = s->act;
  return a && a->muscles && a->reflex && s->ntail ? &a->reflex_params : NULL;
}

/* the delay lines: each one's (offset, length, head) in the tail */
static int delay_lines(const nms_sim *s, int off[], int len[], int head[]) {
  const nmn_reflex_params *p = reflex_params(s);
  if (!p) return 0;
  const nmn_reflex *r = &s->st.act.reflex;
  int n = 0;
  for (int l = 0; l < 2; l++)
    for (int k = 0; k < NMN_LINES_PER_LEG; k++, n++)
      off[n] = p->line_off[l][k], len[n] = p->line_n[k], head[n] = r->leg[l][k].head;
  off[n] = p->theta_off, len[n] = p->trunk_n, head[n++] = r->theta.head;
  off[n] = p->dtheta_off, len[n] = p->trunk_n, head[n++] = r->dtheta.head;
  return n;
}

enum { NLINES = 2 * NMN_LINES_PER_LEG + 2 };

/* copies the next `ticks` samples of every line from its head into the
 * window (save = 1) or back (save = 0); the heads of y0 either way */
static void window(nms_sim *s, double *win, int ticks, int save) {
  int off[NLINES], len[NLINES], head[NLINES];
  int n = delay_lines(s, off, len, head);
  long w = 0;
  for (int i = 0; i < n; i++) {
    int c = len[i] < ticks ? len[i] : ticks;
    for (int j = 0, at = head[i]; j < c; j++, at = at + 1 == len[i] ? 0 : at + 1) {
      double *t = &s->tail[off[i] + at];
      if (save) win[w++] = *t;
      else *t = win[w++];
    }
  }
}

/* the components the error is measured on (SI units) */
static int state_vector(const nms_sim *s, double *y) {
  int n = 0;
  for (int i = 0; i < s->m.nseg; i++) {
    const dReal *p = dBodyGetPosition(s->body[i]), *v = dBodyGetLinearVel(s->body[i]);
    const dReal *w = dBodyGetAngularVel(s->body[i]);
    y[n++] = p[0], y[n++] = p[1], y[n++] = s->st.body_angle[i];
    y[n++] = v[0], y[n++] = v[1], y[n++] = w[2];
  }
  const nms_actuation *a = s->act;
  if (a && a->muscles) {
    for (int l = 0; l < 2; l++)
      for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++)
        if (a->mtu[l][mu].present) y[n++] = s->st.act.mtu[l][mu].lce, y[n++] = s->st.act.mtu[l][mu].act;
    if (a->reflex) y[n++] = s->st.act.reflex.load_filt[0], y[n++] = s->st.act.reflex.load_filt[1];
  }
  return n;
}

static double err_norm(const nms_sim *s, int n, const double *y0, const double *y1, const double *y2) {
  double rtol = s->m.numerics.adaptive.rtol, atol = s->m.numerics.adaptive.atol, e = 0;
  for (int i = 0; i < n; i++) {
    double sc = rtol * fmax(fabs(y0[i]), fabs(y2[i])) + atol;
    double d = fabs(y2[i] - y1[i]) / sc;
    if (isnan(d)) return INFINITY;
    if (d > e) e = d;
  }
  return e;
}

static void mark(nms_sim *s) {
  nms_adapt_work *w = &s->adapt_work;
  w->start.state = s->st;
  nms_sim_save_bodies(s, w->start.body);
  w->start.perturb = s->pt;
  w->start.adapt = s->adapt;
}

/* back to y0; the ground is not changed by a step (only between steps) */
static void back_to_y0(nms_sim *s, int ticks) {
  nms_adapt_work *w = &s->adapt_work;
  s->st = w->start.state;
  s->pt = w->start.perturb;
  s->adapt = w->start.adapt;
  window(s, w->win, ticks, 0);
  nms_sim_restore_bodies(s, w->start.body);
  nms_sim_update_kin(s);
}

/* the h (ticks) of the next step: the controller's, as long as a step of
 * 2h starts on a multiple of 2h and ends by `limit`; 0 when no step of two
 * ticks fits */
static int pick(const nms_sim *s, int64_t limit) {
  int64_t t = s->st.step;
  int h = s->adapt.h_ticks;
  while (h >= 1 && (t % (2 * (int64_t)h) != 0 || t + 2 * (int64_t)h > limit)) h /= 2;
  return h;
}

static int contact_modes(const nms_sim *s, int c) {
  return 2 * s->st.contact[c].in_contact + s->st.contact[c].mode;
}

/* the controller after a step of h with error err: accepted (1) or not */
static int control(nms_sim *s, int h, double err, int touchdown, int switched) {
  nms_adapt_state *a = &s->adapt;
  nms_adapt_stats *st = &s->adapt_stats;
  double fac = err > 0 ? SAFETY / sqrt(err) : 4;
  if (err <= 1 || h == 1) {
    int k = 0;
    while ((1 << k) < h) k++;
    st->accepted++;
    st->accepted_at[k]++;
    st->forced += err > 1;
    if (err > st->max_err && isfinite(err)) st->max_err = err;
    int hn = a->h_ticks;
    if (fac >= 2 && !a->no_grow && h == a->h_ticks && h < (1 << s->m.numerics.adaptive.levels)) hn = 2 * h;
    a->h_ticks = hn;
    a->no_grow = 0;
    a->last_ticks = 2 * h;
    return 1;
  }
  st->rejected++;
  st->rejected_touchdown += touchdown;
  st->rejected_switch += switched;
  int hn = h / 2;
  while (hn > 1 && fac < 0.5 && hn > h / 16) hn /= 2, fac *= 2;
  a->h_ticks = hn;
  a->no_grow = 1;
  return 0;
}

static int step_adaptive(nms_sim *s, int64_t limit) {
  if (s->st.status != NMS_RUNNING) return 1;
  nms_adapt_work *w = &s->adapt_work;
  if (!w->win) return nms_sim_step_ticks(s, 1);
  if (s->adapt.h_ticks <= 0) s->adapt.h_ticks = 1 << s->m.numerics.adaptive.levels;
  const nms_actuation *a = s->act;
  int prefill = a && a->muscles && a->reflex && a->gains.delay_prefill && s->st.act.reflex.steps == 0;
  for (;;) {
    int h = pick(s, limit);
    if (h == 0 || prefill) { /* a prefill fills whole lines: not rewound by the window */
      s->adapt_stats.single++;
      s->adapt_stats.physics++;
      return nms_sim_step_ticks(s, 1);
    }
    mark(s);
    window(s, w->win, 2 * h, 1);
    int n = state_vector(s, w->y0);
    nms_sim_step_ticks(s, 2 * h);
    if (s->broken) return 1;
    int ended1 = s->st.status != NMS_RUNNING;
    state_vector(s, w->y1);
    for (int c = 0; c < s->m.ncontact; c++) w->mode1[c] = contact_modes(s, c);
    back_to_y0(s, 2 * h);
    nms_sim_step_ticks(s, h);
    if (s->st.status == NMS_RUNNING) nms_sim_step_ticks(s, h);
    s->adapt_stats.physics += 3;
    if (s->broken) return 1;
    int ended2 = s->st.status != NMS_RUNNING;
    state_vector(s, w->y2);
    int touchdown = 0, switched = 0;
    for (int c = 0; c < s->m.ncontact; c++) {
      touchdown |= s->st.contact[c].in_contact && !w->start.state.contact[c].in_contact;
      switched |= contact_modes(s, c) != w->mode1[c];
    }
    double err = ended1 || ended2 ? INFINITY : err_norm(s, n, w->y0, w->y1, w->y2);
    if (control(s, h, err, touchdown, switched)) return s->st.status != NMS_RUNNING;
    nms_adapt_state keep = s->adapt;
    back_to_y0(s, 2 * h);
    s->adapt = keep;
  }
}

/* the public steps (sim.h): the fixed step of sim.c, or a variable one */
int nms_sim_step_to(nms_sim *s, int64_t limit) {
  if (s->m.numerics.adaptive.on) return step_adaptive(s, limit);
  return nms_sim_step_ticks(s, 1);
}

int nms_sim_step(nms_sim *s) { return nms_sim_step_to(s, INT64_MAX); }

int nms_sim_last_ticks(const nms_sim *s) { return s->adapt.last_ticks > 1 ? s->adapt.last_ticks : 1; }

double nms_sim_step_size(const nms_sim *s) {
  if (!s->m.numerics.adaptive.on) return s->m.dt;
  int t = nms_sim_last_ticks(s);
  return (t > 1 ? t / 2 : 1) * s->m.dt;
}

const nms_adapt_stats *nms_sim_adapt_stats(const nms_sim *s) { return &s->adapt_stats; }
