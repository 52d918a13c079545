/* The ODE world of a planar walker and its fixed-step loop.
 *
 * One step: joint torques (script + actuation layer + soft limits) ->
 * ground contact (forces or ODE contact rows) -> dWorldStep -> planar
 * projection -> kinematics -> contact latches -> fall and NaN checks.
 * This file builds the world and runs the step; the physics of a step (and
 * its located switches) is in sim_step.c, the kinematics in sim_kin.c, the
 * contact stage in contact_stage.c, the snapshot in sim_snapshot.c, the
 * variable step (numerics.adaptive) in sim_adaptive.c, the ODE
 * guard and the end of a run in sim_guard.c (what they share:
 * sim_world.h); each uses only files below it. */
#include "sim.h"

#include <math.h>
#include <ode/ode.h>
#include <setjmp.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuation.h"
#include "contact.h"
#include "divergence.h"
#include "ground.h"
#include "joint_limits.h"
#include "sim_world.h"
#include "sys.h"

static int ode_ready;

static const double WORLD_ERP = 0.2; /* joint error correction per step */

/* ODE's error and debug handlers must not return: ODE exits or aborts when
 * they do. While the engine is inside ODE (building a world, a step) a
 * handler jumps back to the guard with the message (the setjmp in
 * guarded_build, ode_step, nms_sim_restore, nms_sim_destroy); the
 * sim is then ended or refused with that message and never stepped by ODE
 * again. Outside a guard there is nothing to go back to: the message is
 * printed and the process aborts, as ODE itself would. */

static void ode_message(int num, const char *msg, va_list ap) {
  (void)num;
  fprintf(stderr, "nms: ODE: ");
  vfprintf(stderr, msg, ap);
  fputc('\n', stderr);
}

static void ode_fatal(int num, const char *msg, va_list ap) {
  (void)num;
  vsnprintf(nms_ode_msg, sizeof nms_ode_msg, msg, ap);
  if (nms_ode_jmp) {
    jmp_buf *j = nms_ode_jmp;
    nms_ode_jmp = NULL;
    longjmp(*j, 1);
  }
  fprintf(stderr, "nms: ODE (outside a guarded call, aborting): %s\n", nms_ode_msg);
  abort();
}

static void ode_init_once(void) {
  if (ode_ready) return;
  dInitODE2(0);
  dSetErrorHandler(ode_fatal);
  dSetDebugHandler(ode_fatal);
  dSetMessageHandler(ode_message);
  dRandSetSeed(1);
  ode_ready = 1;
}


/* ---- building ---- */

static int initial_angles(const nms_model *m, double alpha[], char *err, int errlen) {
  int known[NMS_MAX_SEGMENTS] = {0};
  alpha[m->init.root_segment] = m->init.root_angle;
  known[m->init.root_segment] = 1;
  for (int pass = 0; pass < m->njoint + 1; pass++) {
    for (int j = 0; j < m->njoint; j++) {
      const nms_joint_def *jd = &m->joint[j];
      double phi = m->init.joint_angle[j];
      if (known[jd->a] && !known[jd->b]) {
        alpha[jd->b] = jd->offset + alpha[jd->a] - phi;
        known[jd->b] = 1;
      } else if (known[jd->b] && !known[jd->a]) {
        alpha[jd->a] = phi - jd->offset + alpha[jd->b];
        known[jd->a] = 1;
      }
    }
  }
  for (int i = 0; i < m->nseg; i++)
    if (!known[i]) {
      snprintf(err, (size_t)errlen, "%s: segment '%s' is not connected to the root by joints",
               m->source, m->seg[i].name);
      return -1;
    }
  return 0;
}

static int initial_origins(const nms_model *m, const double alpha[], double origin[][2]) {
  int known[NMS_MAX_SEGMENTS] = {0};
  int r = m->init.root_segment;
  double w[2];
  nms_rot2(alpha[r], m->seg[r].points[m->init.root_point].p, w);
  origin[r][0] = m->init.root_pos[0] - w[0];
  origin[r][1] = m->init.root_pos[1] - w[1];
  known[r] = 1;
  for (int pass = 0; pass < m->njoint + 1; pass++) {
    for (int j = 0; j < m->njoint; j++) {
      const nms_joint_def *jd = &m->joint[j];
      int from, to, pf, pt;
      if (known[jd->a] && !known[jd->b]) {
        from = jd->a, to = jd->b, pf = jd->pa, pt = jd->pb;
      } else if (known[jd->b] && !known[jd->a]) {
        from = jd->b, to = jd->a, pf = jd->pb, pt = jd->pa;
      } else {
        continue;
      }
      double a[2], b[2];
      nms_rot2(alpha[from], m->seg[from].points[pf].p, a);
      nms_rot2(alpha[to], m->seg[to].points[pt].p, b);
      origin[to][0] = origin[from][0] + a[0] - b[0];
      origin[to][1] = origin[from][1] + a[1] - b[1];
      known[to] = 1;
    }
  }
  return 0;
}

/* one box whose top face is the ground piece (x0, y0) -> (x1, y1) */
static void add_ground_box(nms_sim *s, double x0, double y0, double x1, double y1) {
  double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
  if (dx <= 0) return; /* vertical step faces come from the neighbours' box ends */
  const double thick = 1.0;
  dGeomID b = dCreateBox(s->space, len, thick, 1.0);
  double a = atan2(dy, dx);
  /* box centre half a thickness below the piece's midpoint, along its normal */
  double cx = 0.5 * (x0 + x1) + sin(a) * thick / 2, cy = 0.5 * (y0 + y1) - cos(a) * thick / 2;
  dGeomSetPosition(b, cx, cy, 0);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, a);
  dGeomSetRotation(b, R);
  s->ground_geom[s->nground_geom++] = b;
}

static void build_ground_geoms(nms_sim *s) {
  const nms_ground_def *g = &s->ground;
  s->space = dSimpleSpaceCreate(0);
  /* flat beyond the ends, as nms_ground_height */
  add_ground_box(s, g->vert[0][0] - 1000, g->vert[0][1], g->vert[0][0], g->vert[0][1]);
  for (int i = 0; i + 1 < g->nvert; i++)
    add_ground_box(s, g->vert[i][0], g->vert[i][1], g->vert[i + 1][0], g->vert[i + 1][1]);
  int l = g->nvert - 1;
  add_ground_box(s, g->vert[l][0], g->vert[l][1], g->vert[l][0] + 1000, g->vert[l][1]);
  for (int c = 0; c < s->m.ncontact; c++) {
    const nms_contact_def *cd = &s->m.contact[c];
    const nms_segment_def *sd = &s->m.seg[cd->segment];
    double r[2];
    nms_rel_com(sd, sd->points[cd->point].p, r);
    dGeomID sp = dCreateSphere(s->space, g->radius);
    dGeomSetBody(sp, s->body[cd->segment]);
    dGeomSetOffsetPosition(sp, r[0], r[1], 0);
    s->point_geom[c] = sp;
  }
}

/* the ODE world, bodies, joints and ground of a model at its initial pose */
static void build_world(nms_sim *s, const double alpha[], double origin[][2]) {
  const nms_model *m = &s->m;
  s->world = dWorldCreate();
  dWorldSetGravity(s->world, 0, -m->gravity, 0);
  dWorldSetContactMaxCorrectingVel(s->world, dInfinity);
  dWorldSetContactSurfaceLayer(s->world, 0);
  dWorldSetERP(s->world, WORLD_ERP);
  s->joint_erp = WORLD_ERP;
  dWorldSetCFM(s->world, 1e-10);
  s->contacts = dJointGroupCreate(0);

  for (int i = 0; i < m->nseg; i++) {
    const nms_segment_def *sd = &m->seg[i];
    dBodyID b = dBodyCreate(s->world);
    dMass mass;
    dMassSetZero(&mass);
    mass.mass = sd->mass;
    /* planar: only I_zz matters; the others equal it to keep the tensor sane */
    dMassSetParameters(&mass, sd->mass, 0, 0, 0, sd->inertia, sd->inertia, sd->inertia, 0, 0, 0);
    dBodySetMass(b, &mass);
    double c[2];
    nms_rot2(alpha[i], sd->com, c);
    dBodySetPosition(b, origin[i][0] + c[0], origin[i][1] + c[1], 0);
    nms_set_planar_angle(b, alpha[i]);
    s->st.body_angle[i] = alpha[i];
    dBodySetLinearVel(b, m->init.vx, m->init.vy, 0);
    dBodySetAutoDisableFlag(b, 0);
    dBodySetGyroscopicMode(b, 0);
    s->body[i] = b;
    if (m->planar_joints) {
      dJointID p2 = dJointCreatePlane2D(s->world, 0);
      dJointAttach(p2, b, 0);
    }
  }
  for (int j = 0; j < m->njoint; j++) {
    const nms_joint_def *jd = &m->joint[j];
    double pw[2];
    nms_rot2(alpha[jd->a], m->seg[jd->a].points[jd->pa].p, pw);
    double ax = origin[jd->a][0] + pw[0], ay = origin[jd->a][1] + pw[1];
    dJointID h;
    if (jd->type == NMS_JOINT_SHEET) {
      /* a slider along a's axis: rotation locked, the axial spring applied
       * as forces (apply_joint_torques) */
      h = dJointCreateSlider(s->world, 0);
      dJointAttach(h, s->body[jd->a], s->body[jd->b]);
      dJointSetSliderAxis(h, cos(alpha[jd->a]), sin(alpha[jd->a]), 0);
    } else if (m->joint_rows == NMS_JOINTS_POINT) {
      /* a pin: 3 position rows; the planar projection removes the rotations
       * out of the plane that a hinge's two extra rows would */
      h = dJointCreateBall(s->world, 0);
      dJointAttach(h, s->body[jd->a], s->body[jd->b]);
      dJointSetBallAnchor(h, ax, ay, 0);
    } else {
      h = dJointCreateHinge(s->world, 0);
      dJointAttach(h, s->body[jd->a], s->body[jd->b]);
      dJointSetHingeAnchor(h, ax, ay, 0);
      dJointSetHingeAxis(h, 0, 0, 1);
    }
    s->joint[j] = h;
  }
  nms_geyer_ground_default(m->total_mass, m->gravity, &s->geyer);
  s->geyer.k_y = s->ground.k_y;
  s->geyer.v_y_max = s->ground.v_y_max;
  s->geyer.k_x = s->ground.k_x;
  s->geyer.v_x_max = s->ground.v_x_max;
  s->geyer.mu_slide = s->ground.mu_slide;
  s->geyer.mu_stick = s->ground.mu_stick;
  s->geyer.v_lim = s->ground.v_lim;
  if (s->ground.model == NMS_GROUND_ODE) build_ground_geoms(s);
}

/* every ODE call of the build runs under the guard (ode_fatal): 0, or -1
 * with the message in nms_ode_msg */
static int guarded_build(nms_sim *s, const double alpha[], double origin[][2]) {
  jmp_buf jb;
  nms_ode_jmp = &jb;
  if (setjmp(jb)) {
    s->broken = 1;
    return -1;
  }
  build_world(s, alpha, origin);
  nms_ode_jmp = NULL;
  return 0;
}

/* numerics.adaptive: the window of the delay samples a variable step puts
 * back (sim_adaptive.c), as long as the tail (+ 1: never NULL), allocated
 * with it, never inside a step */
static int adapt_window(nms_sim *s) {
  if (!s->m.numerics.adaptive.on) return 0;
  double *w = realloc(s->adapt_work.win, (size_t)(s->ntail + 1) * sizeof *w);
  if (!w) return -1;
  s->adapt_work.win = w;
  return 0;
}

nms_sim *nms_sim_create(const nms_model *m, char *err, int errlen) {
  ode_init_once();
  nms_sim *s = calloc(1, sizeof *s);
  if (!s) {
    snprintf(err, (size_t)errlen, "out of memory");
    return NULL;
  }
  s->m = *m;
  m = &s->m;
  s->ground = m->ground;
  double alpha[NMS_MAX_SEGMENTS], origin[NMS_MAX_SEGMENTS][2];
  if (initial_angles(m, alpha, err, errlen)) {
    free(s);
    return NULL;
  }
  initial_origins(m, alpha, origin);

  if (guarded_build(s, alpha, origin)) {
    snprintf(err, (size_t)errlen, "%s: ODE refused the scene: %s", m->source, nms_ode_msg);
    nms_sim_destroy(s);
    return NULL;
  }

  if (adapt_window(s)) {
    snprintf(err, (size_t)errlen, "out of memory");
    nms_sim_destroy(s);
    return NULL;
  }
  nms_sim_update_kin(s);
  for (int c = 0; c < m->ncontact; c++) {
    double n[2], t[2], depth, sc;
    nms_ground_probe(&s->ground, s->kin.contact_pos[c], &depth, n, t, &sc);
    s->st.contact[c].anchor = sc;
  }
  return s;
}

void nms_sim_destroy(nms_sim *s) {
  if (!s) return;
  /* guarded too: after an ODE error ODE may refuse to tear down what it
   * left half-built; then its objects are leaked, not the process lost */
  jmp_buf jb;
  nms_ode_jmp = &jb;
  if (!setjmp(jb)) {
    if (s->contacts) dJointGroupDestroy(s->contacts);
    if (s->space) {
      for (int i = 0; i < s->nground_geom; i++) dGeomDestroy(s->ground_geom[i]);
      for (int c = 0; c < s->m.ncontact; c++)
        if (s->point_geom[c]) dGeomDestroy(s->point_geom[c]);
      dSpaceDestroy(s->space);
    }
    if (s->world) dWorldDestroy(s->world);
  }
  nms_ode_jmp = NULL;
  free(s->adapt_work.win);
  free(s->tail);
  free(s);
}

const nms_model *nms_sim_model(const nms_sim *s) { return &s->m; }
const nms_state *nms_sim_state(const nms_sim *s) { return &s->st; }
const nms_kin *nms_sim_kin(const nms_sim *s) { return &s->kin; }
long nms_sim_refined_steps(const nms_sim *s) { return s->refined_steps; }
void nms_sim_time_ode(nms_sim *s, int on) { s->time_ode = on; }
void nms_sim_ode_time(const nms_sim *s, double *seconds, long *calls) {
  *seconds = s->ode_s;
  *calls = s->ode_calls;
}
double nms_sim_time(const nms_sim *s) { return (double)s->st.step * s->m.dt; }
void nms_sim_set_torque(nms_sim *s, int joint, double torque) {
  s->st.ext_torque[joint] = torque;
}
int nms_sim_set_actuation(nms_sim *s, struct nms_actuation *a) {
  s->act = a;
  memset(&s->st.act, 0, sizeof s->st.act);
  memset(&s->act_work, 0, sizeof s->act_work);
  int n = 0;
  if (a) {
    nms_actuation_bind(a, &s->m);
    n = nms_actuation_tail(a);
  }
  /* the tail is allocated here, never inside a step (+ 1: never NULL) */
  double *t = realloc(s->tail, (size_t)(n + 1) * sizeof *t);
  if (!t) {
    s->act = NULL;
    return -1;
  }
  s->tail = t;
  s->ntail = n;
  if (a) nms_actuation_init_state(a, &s->m, &s->kin, &s->st, s->tail);
  if (adapt_window(s)) {
    s->act = NULL;
    return -1;
  }
  return 0;
}
int nms_sim_tail_len(const nms_sim *s) { return s->ntail; }
long nms_sim_law_evals(const nms_sim *s) { return s->act_work.law_evals; }
void nms_sim_set_stim(nms_sim *s, int leg, int muscle, int fixed, double u) {
  s->st.act.stim_fixed[leg][muscle] = fixed;
  s->st.act.stim_value[leg][muscle] = fixed ? u : 0;
}
struct nms_actuation *nms_sim_actuation(const nms_sim *s) { return s->act; }
double nms_sim_joint_torque(const nms_sim *s, int j) { return s->st.joint_torque[j]; }
double nms_sim_limit_torque(const nms_sim *s, int j) { return s->st.limit_torque[j]; }
void nms_sim_contact_force(const nms_sim *s, int c, double f[2], int *touching) {
  f[0] = s->st.contact[c].f[0];
  f[1] = s->st.contact[c].f[1];
  if (touching) *touching = s->st.contact[c].in_contact;
}
const nms_ground_def *nms_sim_ground(const nms_sim *s) { return &s->ground; }
double nms_sim_ground_height(const nms_sim *s, double x) {
  return nms_ground_height(&s->ground, x);
}

/* ---- one step ---- */



static void check_fall(nms_sim *s) {
  const nms_model *m = &s->m;
  char why[96];
  if (m->fall.joint_ranges) {
    for (int j = 0; j < m->njoint; j++) {
      const nms_joint_def *jd = &m->joint[j];
      double phi = s->kin.joint_angle[j];
      if ((!isnan(jd->range_lo) && phi < jd->range_lo) ||
          (!isnan(jd->range_hi) && phi > jd->range_hi)) {
        snprintf(why, sizeof why, "joint %s left its range (%.1f deg)", jd->name,
                 phi * 180 / M_PI);
        nms_sim_end_run(s, NMS_FELL, why);
        return;
      }
    }
  }
  if (!isnan(m->fall.com_min_y) && s->kin.com[1] < m->fall.com_min_y) {
    snprintf(why, sizeof why, "centre of mass below %.2f m", m->fall.com_min_y);
    nms_sim_end_run(s, NMS_FELL, why);
    return;
  }
  if (!isnan(m->fall.com_min_height)) {
    double h = s->kin.com[1] - nms_ground_height(&s->ground, s->kin.com[0]);
    if (h < m->fall.com_min_height) {
      snprintf(why, sizeof why, "centre of mass below %.2f m above the ground (%.3f m)",
               m->fall.com_min_height, h);
      nms_sim_end_run(s, NMS_FELL, why);
      return;
    }
  }
  if (!isnan(m->fall.trunk_pitch_max) && m->fall.hat_segment >= 0) {
    /* pitch from upright, + = leaning forward (the trunk's axis points up at 90 deg) */
    double pitch = M_PI / 2 - s->kin.seg_angle[m->fall.hat_segment];
    if (fabs(pitch) > m->fall.trunk_pitch_max) {
      snprintf(why, sizeof why, "trunk pitch %.1f deg %s (limit %.1f deg)", fabs(pitch) * 180 / M_PI,
               pitch > 0 ? "forward" : "backward", m->fall.trunk_pitch_max * 180 / M_PI);
      nms_sim_end_run(s, NMS_FELL, why);
      return;
    }
  }
  if (!isnan(m->fall.hat_vx_min) && m->fall.hat_segment >= 0 &&
      s->kin.seg_vel[m->fall.hat_segment][0] < m->fall.hat_vx_min) {
    snprintf(why, sizeof why, "trunk forward velocity below %.2f m/s", m->fall.hat_vx_min);
    nms_sim_end_run(s, NMS_FELL, why);
  }
}




/* Touch-down refinement (numerics.refine): how many physics sub-steps this
 * step takes. A step is refined while the window opened by the last arrival
 * lasts, or when a free contact point could reach the ground within it
 * (its height below twice the distance it falls in a step, plus 0.1 mm).
 * Decided from the state alone, so fixed-step runs stay reproducible. */
static int refine_count(nms_sim *s) {
  const nms_model *m = &s->m;
  int n = m->numerics.refine;
  if (n <= 1) return 1;
  if (s->st.refine_left > 0) return n;
  if (s->ground.model != NMS_GROUND_GEYER) return 1;
  for (int c = 0; c < m->ncontact; c++) {
    if (s->st.contact[c].in_contact) continue;
    double depth, nn[2], t[2], sc;
    const double *v = s->kin.contact_vel[c];
    nms_ground_probe(&s->ground, s->kin.contact_pos[c], &depth, nn, t, &sc);
    double vn = v[0] * nn[0] + v[1] * nn[1];
    if (depth >= -(2 * m->dt * (vn < 0 ? -vn : 0) + 1e-4)) return n;
  }
  return 1;
}

/* the stages of a step (every sub-step), the ODE part under the guard: 1,
 * 0 when ODE ran out of memory, -1 once ODE raised an error (message in
 * nms_ode_msg), or -2 when the actuation stage failed (message in act_why,
 * before any physics of the step); n_out: the sub-steps taken,
 * arrived_out: contacts that touched down */
static int ode_step(nms_sim *s, int ticks, int *n_out, int *arrived_out, char *act_why, int whylen) {
  const nms_model *m = &s->m;
  jmp_buf jb;
  nms_ode_jmp = &jb;
  if (setjmp(jb)) return -1;
  /* the muscle layer once per step; the physics in n sub-steps under its
   * torques (n = 1 unless a touch-down is being refined; a variable step of
   * ticks > 1 is never refined, scene.c) */
  int n = refine_count(s);
  double h = n > 1 ? m->dt / n : ticks == 1 ? m->dt : ticks * m->dt;
  int sub_muscles = n > 1 && m->numerics.refine_muscles;
  double tau[NMS_MAX_JOINTS] = {0};
  if (s->act && !sub_muscles &&
      nms_actuation_torques_ticks(s->act, m, &s->ground, &s->kin, &s->st, s->tail, &s->act_work, tau, ticks,
                                  act_why, whylen)) {
    nms_ode_jmp = NULL;
    return -2;
  }
  int arrived = 0;
  for (int i = 0; i < n; i++) {
    if (s->act && sub_muscles) {
      /* refine_muscles: the MTUs follow the sub-steps too */
      memset(tau, 0, sizeof tau);
      if (nms_actuation_torques_sub(s->act, m, &s->ground, &s->kin, &s->st, s->tail, &s->act_work, tau, h,
                                    i == 0, act_why, whylen)) {
        nms_ode_jmp = NULL;
        return -2;
      }
    }
    if (!nms_sim_step_located(s, tau, h, &arrived)) {
      nms_ode_jmp = NULL;
      return 0;
    }
  }
  nms_ode_jmp = NULL;
  *n_out = n;
  *arrived_out = arrived;
  return 1;
}

/* One step of ticks steps of dt (1: the fixed step; more: a variable
 * step). The public steps, nms_sim_step and nms_sim_step_to, are above it
 * in sim_adaptive.c. */
int nms_sim_step_ticks(nms_sim *s, int ticks) {
  if (s->st.status != NMS_RUNNING) return 1;
  const nms_model *m = &s->m;
  double hstep = ticks == 1 ? m->dt : ticks * m->dt;
  int n = 1, arrived = 0;
  char act_why[sizeof s->st.fall_reason];
  int r = ode_step(s, ticks, &n, &arrived, act_why, (int)sizeof act_why);
  if (r == -2) {
    nms_sim_end_run(s, NMS_DIVERGED, act_why);
    return 1;
  }
  if (r < 0) {
    char why[sizeof s->st.fall_reason];
    snprintf(why, sizeof why, "ODE error: %.80s", nms_ode_msg);
    s->broken = 1;
    nms_sim_end_run(s, NMS_DIVERGED, why);
    return 1;
  }
  if (r == 0) {
    nms_sim_end_run(s, NMS_DIVERGED, "ODE step failed (out of memory)");
    return 1;
  }
  s->st.step += ticks;
  s->adapt.last_ticks = ticks;
  s->st.belt_pos += s->ground.belt_speed * hstep;
  if (m->numerics.refine > 1) {
    if (s->st.refine_left > 0) s->st.refine_left--;
    if (arrived) s->st.refine_left = (int)ceil(m->numerics.refine_window / m->dt);
    s->refined_steps += n > 1;
  }
  if (s->act) nms_actuation_after_step_h(s->act, m, &s->st, hstep);
  /* the whole state, before the fall checks: a blown-up state is a
   * divergence, not a joint that "left its range" */
  char why[sizeof s->st.fall_reason];
  if (nms_divergence_check(m, &s->kin, &s->st, why, sizeof why)) {
    nms_sim_end_run(s, NMS_DIVERGED, why);
    return 1;
  }
  check_fall(s);
  return s->st.status != NMS_RUNNING;
}

/* ---- perturbations (perturb.h) ---- */

const nms_perturb_state *nms_sim_perturb(const nms_sim *s) { return &s->pt; }

int nms_sim_add_push(nms_sim *s, const nms_push *p) {
  for (int i = 0; i < NMS_MAX_PUSHES; i++) {
    nms_push *q = &s->pt.push[i];
    /* a free slot, or a pulse that is over */
    if (q->in_use && (q->nsteps < 0 || s->st.step < q->start_step + q->nsteps)) continue;
    *q = *p;
    q->in_use = 1;
    q->applied_force[0] = q->applied_force[1] = q->applied_torque = 0;
    s->pt.used = 1;
    return i;
  }
  return -1;
}

void nms_sim_clear_push(nms_sim *s, int i) {
  if (i < 0 || i >= NMS_MAX_PUSHES) return;
  memset(&s->pt.push[i], 0, sizeof s->pt.push[i]);
}

void nms_sim_set_belt_speed(nms_sim *s, double v) {
  s->pt.used = s->pt.belt_changed = 1;
  s->pt.belt_speed = v;
  s->ground.belt_speed = v;
}

int nms_sim_set_ground_profile(nms_sim *s, const double (*vert)[2], int n, char *err, int errlen) {
  if (s->ground.model != NMS_GROUND_GEYER) {
    snprintf(err, (size_t)errlen, "changing the ground during a run needs ground.model = \"geyer\"");
    return -1;
  }
  if (n < 2 || n > NMS_MAX_GROUND) {
    snprintf(err, (size_t)errlen, "a ground profile needs 2 to %d vertices (got %d)", NMS_MAX_GROUND, n);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    if (!isfinite(vert[i][0]) || !isfinite(vert[i][1])) {
      snprintf(err, (size_t)errlen, "profile[%d]: not finite", i + 1);
      return -1;
    }
    if (i && vert[i][0] < vert[i - 1][0]) {
      snprintf(err, (size_t)errlen, "profile[%d]: x must not decrease along the profile", i + 1);
      return -1;
    }
  }
  s->ground.nvert = n;
  memcpy(s->ground.vert, vert, (size_t)n * sizeof vert[0]);
  s->pt.used = s->pt.ground_changed = 1;
  s->pt.ground = s->ground;
  return 0;
}

/* the segments on the far side of joint j from the root (its subtree) */
static void subtree(const nms_model *m, int j, int in[NMS_MAX_SEGMENTS], int *moved) {
  int root = m->init.root_segment;
  int seen[NMS_MAX_SEGMENTS] = {0}, stack[NMS_MAX_SEGMENTS], top = 0;
  /* flood from the root without crossing j; what is not reached moves */
  seen[root] = 1;
  stack[top++] = root;
  while (top) {
    int a = stack[--top];
    for (int k = 0; k < m->njoint; k++) {
      if (k == j) continue;
      int o = m->joint[k].a == a ? m->joint[k].b : m->joint[k].b == a ? m->joint[k].a : -1;
      if (o >= 0 && !seen[o]) seen[o] = 1, stack[top++] = o;
    }
  }
  for (int i = 0; i < m->nseg; i++) in[i] = !seen[i];
  *moved = in[m->joint[j].a] ? m->joint[j].a : m->joint[j].b;
}

void nms_sim_set_segment_velocity(nms_sim *s, int seg, double vx, double vy, double omega) {
  dBodySetLinearVel(s->body[seg], vx, vy, 0);
  dBodySetAngularVel(s->body[seg], 0, 0, omega);
  nms_sim_update_kin(s);
}

void nms_sim_set_joint_rate(nms_sim *s, int j, double rate) {
  const nms_model *m = &s->m;
  int in[NMS_MAX_SEGMENTS], moved;
  subtree(m, j, in, &moved);
  /* turn the subtree rigidly about the pivot: joints inside it keep their rates */
  double d = rate - s->kin.joint_rate[j];
  double dw = moved == m->joint[j].a ? d : -d;
  const nms_joint_def *jd = &m->joint[j];
  double pv[2];
  nms_sim_point(s, jd->a, m->seg[jd->a].points[jd->pa].p, pv, NULL);
  for (int i = 0; i < m->nseg; i++) {
    if (!in[i]) continue;
    const dReal *p = dBodyGetPosition(s->body[i]), *v = dBodyGetLinearVel(s->body[i]);
    const dReal *w = dBodyGetAngularVel(s->body[i]);
    double rx = p[0] - pv[0], ry = p[1] - pv[1];
    dBodySetLinearVel(s->body[i], v[0] - dw * ry, v[1] + dw * rx, 0);
    dBodySetAngularVel(s->body[i], 0, 0, w[2] + dw);
  }
  nms_sim_update_kin(s);
}

void nms_sim_fall(nms_sim *s, const char *why) {
  if (s->st.status == NMS_RUNNING) nms_sim_end_run(s, NMS_FELL, why);
}
int nms_sim_broken(const nms_sim *s) { return s->broken; }
