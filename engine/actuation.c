/* The actuation layer: each step, sensors -> reflex stimulations -> Hill
 * MTUs (or replacing springs) -> joint torques; servos driven by a CPG and
 * cable springs for the robot; Umberger energy after the step. */
#include "actuation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "columns.h"
#include "fields.h"
#include "ground.h"

void nms_actuation_default(nms_actuation *a) {
  memset(a, 0, sizeof *a);
  a->muscles = 1;
  a->reflex = 1;
  nmn_gains_default(&a->gains);
  for (int l = 0; l < 2; l++)
    for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
      nms_mtu_def *d = &a->mtu[l][m];
      d->present = 1;
      d->mode = NMS_MTU_HILL;
      nmm_mtu_default_params((nmm_muscle)m, &d->p);
      nmm_geometry_default((nmm_muscle)m, &d->g);
      nmm_umberger_default_params((nmm_muscle)m, &d->up);
      nmm_spring_default_paper((nmm_muscle)m, &d->k, &d->l0);
      d->engage = NMS_ENGAGE_PAPER;
      d->after_steps = 0;
    }
  for (int i = 0; i < 8; i++) a->servo[i].joint = -1;
}

/* joint angles of a leg in muscle-layer order (ankle, knee, hip) */
static void leg_angles(const nms_actuation *a, const nms_kin *k, int leg, double phi[3]) {
  for (int j = 0; j < 3; j++) {
    int sj = a->joint_of[leg][j];
    phi[j] = sj >= 0 ? k->joint_angle[sj] : M_PI;
  }
}

/* The share of the last step during which a leg touched the ground, from
 * the state alone: a point in contact that is still approaching and
 * arrived less than a step ago (depth / |v_n| < dt) counts for that part, one
 * that left less than a step ago (height / v_n < dt) for the part before it
 * left; the leg takes its largest point. */
static double leg_contact_frac(const nms_model *m, const nms_ground_def *ground, const nms_state *st,
                               const nms_kin *k, int leg) {
  double f = 0;
  for (int c = 0; c < m->ncontact; c++) {
    if (m->contact[c].leg != leg) continue;
    double depth, n[2], t[2], sc;
    nms_ground_probe(ground, k->contact_pos[c], &depth, n, t, &sc);
    const double *v = k->contact_vel[c];
    double vn = v[0] * n[0] + v[1] * n[1], fc;
    if (st->contact[c].in_contact) {
      fc = vn < 0 && depth < -vn * m->dt ? depth / (-vn * m->dt) : 1.0;
    } else {
      fc = vn > 0 && -depth < vn * m->dt ? 1.0 + depth / (vn * m->dt) : 0.0;
    }
    if (fc > f) f = fc;
  }
  return f;
}

static void leg_contacts(const nms_model *m, const nms_state *st, int leg, int *any, int *heel,
                         int *ball, double *fy) {
  *any = *heel = *ball = 0;
  *fy = 0;
  for (int c = 0; c < m->ncontact; c++) {
    if (m->contact[c].leg != leg) continue;
    int t = st->contact[c].in_contact;
    if (t) {
      *any = 1;
      if (m->contact[c].heel) *heel = 1;
      else *ball = 1;
    }
    *fy += st->contact[c].f[1];
  }
}

/* The recorded columns (columns.h): walk_columns either writes the names
 * into names->colbuf (out NULL: at bind, names = a, the model m for the
 * joint names) or the values of state as into out (names and m NULL).
 * Returns the count. */
/* every column fits: 8 per muscle of both legs, 6 of the body, 8 cables, 8 servos */
_Static_assert(2 * NMM_MUSCLE_COUNT * 8 + 6 + 8 + 8 <= NMS_MAX_COLS_ACT, "NMS_MAX_COLS_ACT too small");

static int walk_columns(const nms_actuation *a, const nms_model *m, nms_actuation *names,
                        const nms_act_state *as, double *out) {
  char(*name)[sizeof names->colbuf[0]] = names ? names->colbuf : NULL;
  int n = 0;
  for (int l = 0; a->muscles && l < 2; l++)
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
      if (!a->mtu[l][mu].present) continue;
      const char *nm = nmm_muscle_name((nmm_muscle)mu), *sd = nms_side_names[l];
      int hill = out && !as->replaced[l][mu] && a->mtu[l][mu].mode != NMS_MTU_REMOVED;
      NMS_COL(as->force[l][mu], "F_%s_%s_N", nm, sd);
      NMS_COL(hill ? as->mtu[l][mu].act : 0, "act_%s_%s", nm, sd);
      NMS_COL(as->stim[l][mu], "stim_%s_%s", nm, sd);
      NMS_COL(as->lmtu[l][mu], "lmtu_%s_%s_m", nm, sd);
      NMS_COL(hill ? as->mtu[l][mu].lce : 0, "lce_%s_%s_m", nm, sd);
      NMS_COL(hill ? as->ev[l][mu].vce : 0, "vce_%s_%s_mps", nm, sd);
      NMS_COL(as->metab[l][mu], "metab_%s_%s_W", nm, sd);
      NMS_COL(as->replaced[l][mu] ? as->spring_on[l][mu] : 0, "spring_on_%s_%s", nm, sd);
    }
  if (a->muscles) {
    NMS_COL(as->metab_W, "metab_W");
    NMS_COL(as->metab_J, "metab_J");
    NMS_COL(nmn_reflex_stance(&as->reflex, 0), "stance_l");
    NMS_COL(nmn_reflex_stance(&as->reflex, 1), "stance_r");
    NMS_COL(nmn_reflex_dsup(&as->reflex, 0), "dsup_l");
    NMS_COL(nmn_reflex_dsup(&as->reflex, 1), "dsup_r");
  }
  for (int c = 0; c < a->ncable; c++) {
    char cn[sizeof a->cable[c].name]; /* a local copy: source and target share a struct */
    memcpy(cn, a->cable[c].name, sizeof cn);
    NMS_COL(as->cable_force[c], "F_%s_%s_N", cn, nms_side_names[a->cable[c].leg]);
  }
  for (int i = 0; i < a->nservo; i++)
    NMS_COL(as->servo_target[i] * 180 / M_PI, "target_%s_deg", m->joint[a->servo[i].joint].name);
  return n;
}

void nms_actuation_bind(nms_actuation *a, const nms_model *m) {
  a->hat_segment = m->fall.hat_segment;
  for (int l = 0; l < 2; l++)
    for (int j = 0; j < 3; j++) a->joint_of[l][j] = m->leg_joint[l][j];
  double F_max[NMM_MUSCLE_COUNT], l_opt[NMM_MUSCLE_COUNT];
  for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
    F_max[mu] = a->mtu[0][mu].p.F_max;
    l_opt[mu] = a->mtu[0][mu].p.l_opt;
  }
  a->gains.delay_mid = m->numerics.delays;
  a->gains.contact_frac = m->numerics.contact_frac && m->ground.model == NMS_GROUND_GEYER;
  double hat_mass = a->hat_segment >= 0 ? m->seg[a->hat_segment].mass : m->total_mass;
  nmn_reflex_params_init(&a->reflex_params, &a->gains, F_max, l_opt, m->total_mass * m->gravity,
                         hat_mass * m->gravity, m->dt);
  for (int l = 0; l < 2; l++)
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
      nms_mtu_def *d = &a->mtu[l][mu];
      if (m->numerics.muscle_substeps > 0) d->p.substeps = m->numerics.muscle_substeps;
      if (m->numerics.muscle_solver >= 0) d->p.solver = m->numerics.muscle_solver;
      nmm_mtu_prepare(&d->p);
      d->mass = nmm_muscle_mass(d->p.F_max, d->p.l_opt, &d->up);
    }
  a->ncols = walk_columns(a, m, a, NULL, NULL);
  for (int i = 0; i < a->ncols; i++) a->cols[i] = a->colbuf[i];
}

void nms_actuation_init_state(const nms_actuation *a, const nms_model *m, const nms_kin *k,
                              nms_state *st, double *tail) {
  nms_act_state *as = &st->act;
  memset(as, 0, sizeof *as);
  if (a->muscles && a->reflex) nmn_reflex_init(&as->reflex, &a->reflex_params, tail);
  for (int l = 0; l < 2; l++) {
    double phi[3];
    leg_angles(a, k, l, phi);
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
      const nms_mtu_def *d = &a->mtu[l][mu];
      double lm = nmm_geometry_length(&d->g, d->p.l_opt + d->p.l_slack, phi);
      as->lmtu[l][mu] = lm;
      /* Geyer [SL]: A = preA = 0.01, tendon exactly slack */
      nmm_mtu_init_state(&d->p, lm, NMN_STIM_MIN, &as->mtu[l][mu]);
      as->ev[l][mu] = nmm_mtu_evaluate(&d->p, as->mtu[l][mu].act, as->mtu[l][mu].lce, lm);
      as->stim[l][mu] = NMN_STIM_MIN;
      as->stim_fixed[l][mu] = d->stim_fixed;
      as->stim_value[l][mu] = d->stim_fixed ? d->stim_value : 0;
    }
    int any, heel, ball;
    double fy;
    leg_contacts(m, st, l, &any, &heel, &ball, &fy);
    as->was_contact[l] = any;
  }
  if (a->cpg) nmn_cpg_init(&as->cpg, &a->cpg_params, NULL);
}

/* the engagement hook of a replaced muscle: 0, or -1 with the reason in why */
static int call_engage(const nms_actuation *a, int leg, int muscle, int *out, char *why,
                       int whylen) {
  char msg[96];
  if (!a->engage) {
    snprintf(why, (size_t)whylen, "spring engagement predicate: none installed");
    return -1;
  }
  if (a->engage(a->engage_user, leg, muscle, out, msg, (int)sizeof msg)) {
    snprintf(why, (size_t)whylen, "spring engagement predicate: %s", msg);
    return -1;
  }
  return 0;
}

/* the reflexes' sensor sample of this step (any, fy: each leg's contact
 * and vertical force, leg_contacts) */
static void reflex_sensors(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                           const nms_state *st, const nms_kin *k, const int any[2], const double fy[2],
                           nmn_sensors *sn) {
  const nms_act_state *as = &st->act;
  memset(sn, 0, sizeof *sn);
  for (int l = 0; l < 2; l++) {
    int js = m->leg_sheet[l];
    /* the sheet's signed spring force: [SL] filters the compression and
     * rectifies after the filter and delay (nmn_reflex_step) */
    if (a->load_sensor == NMS_LOAD_SHEET && js >= 0)
      sn->load[l] = m->joint[js].sheet_k * k->sheet_x[js];
    else
      sn->load[l] = fy[l] > 0 ? fy[l] : 0;
    sn->contact[l] = any[l];
    sn->contact_frac[l] = a->gains.contact_frac ? leg_contact_frac(m, ground, st, k, l) : any[l];
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
      sn->F[l][mu] = as->force[l][mu];
      sn->lce[l][mu] = as->mtu[l][mu].lce;
    }
    int kj = a->joint_of[l][1];
    sn->phi_knee[l] = kj >= 0 ? k->joint_angle[kj] : M_PI;
    sn->dphi_knee[l] = kj >= 0 ? k->joint_rate[kj] : 0;
  }
  /* trunk lean theta = 90 deg - alpha_HAT, forward positive (geyer2010.md 1) */
  int hs = a->hat_segment >= 0 ? a->hat_segment : 0;
  sn->theta = M_PI / 2 - k->seg_angle[hs];
  sn->dtheta = -k->seg_omega[hs];
}

/* the human: reflexes -> MTUs/springs -> torques, over a (sub-)step of h s;
 * the reflexes run only on a step's first call (first = the reflex steps
 * to take: 1, or a variable step's ticks of dt, sensors held; its first
 * stimulation is the step's; 0 on later sub-steps) */
static int muscle_torques(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                          const nms_kin *k,
                          nms_state *st, double *tail, nms_act_work *w, double tau[NMS_MAX_JOINTS],
                          double h, int first, char *why, int whylen) {
  nms_act_state *as = &st->act;
  double stim[2][NMM_MUSCLE_COUNT];
  /* each leg's contacts once: the reflexes' sensors and the springs' engagement */
  int any[2], heel[2], ball[2];
  double fy[2];
  for (int l = 0; l < 2; l++) leg_contacts(m, st, l, &any[l], &heel[l], &ball[l], &fy[l]);
  if (!first) {
    for (int l = 0; l < 2; l++)
      for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) stim[l][mu] = as->stim[l][mu];
  } else if (a->reflex) {
    nmn_sensors sn;
    reflex_sensors(a, m, ground, st, k, any, fy, &sn);
    nmn_reflex_step(&as->reflex, &a->reflex_params, &a->gains, &sn, tail, stim);
    double later[2][NMM_MUSCLE_COUNT];
    for (int i = 1; i < first; i++) nmn_reflex_step(&as->reflex, &a->reflex_params, &a->gains, &sn, tail, later);
  } else {
    for (int l = 0; l < 2; l++)
      for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) stim[l][mu] = NMN_STIM_MIN;
  }
  double lead = m->numerics.muscle_lead * h;
  if (w->decay_dt != h) { /* a new step length: every decay again */
    w->decay_dt = h;
    for (int l = 0; l < 2; l++)
      for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) w->decay_tau[l][mu] = 0;
  }
  for (int l = 0; l < 2; l++) {
    double phi[3], phi1[3], tl[3] = {0, 0, 0};
    leg_angles(a, k, l, phi);
    /* the angles the MTU geometry is taken at: phi + lead h omega (numerics.muscle_lead) */
    for (int j = 0; j < 3; j++) {
      int sj = a->joint_of[l][j];
      phi1[j] = lead != 0 && sj >= 0 ? phi[j] + lead * k->joint_rate[sj] : phi[j];
    }
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
      const nms_mtu_def *d = &a->mtu[l][mu];
      if (!d->present) continue;
      double u = as->stim_fixed[l][mu] ? as->stim_value[l][mu] : stim[l][mu];
      as->stim[l][mu] = u;
      double l0 = d->p.l_opt + d->p.l_slack;
      double lm = nmm_geometry_length(&d->g, l0, phi1);
      /* the start length only matters to CE sub-steps (the ramp) */
      double lm0 = lead != 0 && d->p.substeps > 1 ? nmm_geometry_length(&d->g, l0, phi) : lm;
      as->lmtu[l][mu] = lm;
      double F = 0;
      if (d->mode == NMS_MTU_SPRING && !as->replaced[l][mu] && as->touchdowns >= d->after_steps)
        as->replaced[l][mu] = 1;
      if (d->mode == NMS_MTU_REMOVED) {
        F = 0;
        as->metab[l][mu] = 0;
      } else if (as->replaced[l][mu]) {
        /* the paper: loads while heel and ball are down, off at once when the foot lifts */
        int on = as->spring_on[l][mu];
        if (d->engage == NMS_ENGAGE_ALWAYS) on = 1;
        else if (d->engage == NMS_ENGAGE_PAPER) on = any[l] ? (on || (heel[l] && ball[l])) : 0;
        else if (call_engage(a, l, mu, &on, why, whylen)) return -1;
        as->spring_on[l][mu] = on;
        F = on ? nmm_linear_spring_force(d->k, d->l0, lm) : 0;
        as->metab[l][mu] = 0; /* a spring costs nothing */
      } else {
        /* the CE follows the MTU from its start length to its (predicted) end length */
        if (w->decay_tau[l][mu] != d->p.tau || w->decay_substeps[l][mu] != d->p.substeps) {
          w->decay[l][mu] = nmm_mtu_decay(&d->p, h);
          w->decay_tau[l][mu] = d->p.tau;
          w->decay_substeps[l][mu] = d->p.substeps;
        }
        nmm_mtu_eval ev = nmm_mtu_step_ramp_decay(&d->p, &as->mtu[l][mu], u, lm0, lm, h,
                                                  w->decay[l][mu], as->ev[l][mu].vce,
                                                  &w->law_evals);
        as->ev[l][mu] = ev;
        F = ev.F;
        nmm_energy_rates er = nmm_umberger_rate(&d->up, &d->p, u, as->mtu[l][mu].act,
                                                as->mtu[l][mu].lce, ev.vce, ev.Fce, ev.fl);
        as->metab[l][mu] = er.total;
      }
      as->force[l][mu] = F;
      nmm_geometry_torques(&d->g, phi1, F, tl);
    }
    for (int j = 0; j < 3; j++)
      if (a->joint_of[l][j] >= 0) tau[a->joint_of[l][j]] += tl[j];
  }
  return 0;
}

/* the robot: a position servo per actuated joint (rate-limited P loop into
 * a torque-limited rate loop, like a hobby servo), and cable springs */
static void robot_torques(const nms_actuation *a, const nms_model *m, const nms_kin *k,
                          nms_act_state *as, double tau[NMS_MAX_JOINTS], int ticks) {
  double out[NMN_CPG_MAX] = {0}, early[NMN_CPG_MAX];
  /* a variable step of ticks steps of dt: the CPG takes them all, and its
   * output after the last is the step's (as the fixed step's, after dt) */
  for (int i = 0; a->cpg && i < ticks; i++) nmn_cpg_step(&as->cpg, &a->cpg_params, m->dt, i + 1 == ticks ? out : early);
  for (int i = 0; i < a->nservo; i++) {
    const nms_servo_def *sv = &a->servo[i];
    double target = sv->cpg_output >= 0 ? out[sv->cpg_output] : sv->target;
    as->servo_target[i] = target;
    double w = sv->kp * (target - k->joint_angle[sv->joint]);
    if (w > sv->omega_max) w = sv->omega_max;
    if (w < -sv->omega_max) w = -sv->omega_max;
    double t = sv->kv * (w - k->joint_rate[sv->joint]);
    if (t > sv->tau_max) t = sv->tau_max;
    if (t < -sv->tau_max) t = -sv->tau_max;
    tau[sv->joint] += t;
  }
  for (int c = 0; c < a->ncable; c++) {
    const nms_cable_def *cd = &a->cable[c];
    double phi[3], tl[3] = {0, 0, 0};
    leg_angles(a, k, cd->leg, phi);
    double F = nmm_cable_force(&cd->c, phi);
    as->cable_force[c] = F;
    nmm_cable_torques(&cd->c, phi, F, tl);
    for (int j = 0; j < 3; j++)
      if (a->joint_of[cd->leg][j] >= 0) tau[a->joint_of[cd->leg][j]] += tl[j];
  }
}

int nms_actuation_torques(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                          const nms_kin *k,
                          nms_state *st, double *tail, nms_act_work *w, double tau[NMS_MAX_JOINTS],
                          char *why, int whylen) {
  if (a->muscles && muscle_torques(a, m, ground, k, st, tail, w, tau, m->dt, 1, why, whylen)) return -1;
  if (a->nservo || a->ncable) robot_torques(a, m, k, &st->act, tau, 1);
  return 0;
}

int nms_actuation_torques_sub(const nms_actuation *a, const nms_model *m,
                              const nms_ground_def *ground, const nms_kin *k,
                              nms_state *st, double *tail, nms_act_work *w,
                              double tau[NMS_MAX_JOINTS], double h, int first, char *why, int whylen) {
  if (a->muscles && muscle_torques(a, m, ground, k, st, tail, w, tau, h, first, why, whylen)) return -1;
  if (a->nservo || a->ncable) {
    /* the robot's CPG and servos run once per step; later sub-steps hold them */
    if (first) {
      memset(w->robot_tau, 0, sizeof w->robot_tau);
      robot_torques(a, m, k, &st->act, w->robot_tau, 1);
    }
    for (int j = 0; j < NMS_MAX_JOINTS; j++) tau[j] += w->robot_tau[j];
  }
  return 0;
}

int nms_actuation_torques_ticks(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                                const nms_kin *k, nms_state *st, double *tail, nms_act_work *w,
                                double tau[NMS_MAX_JOINTS], int ticks, char *why, int whylen) {
  double h = ticks == 1 ? m->dt : ticks * m->dt;
  if (a->muscles && muscle_torques(a, m, ground, k, st, tail, w, tau, h, ticks, why, whylen)) return -1;
  if (a->nservo || a->ncable) robot_torques(a, m, k, &st->act, tau, ticks);
  return 0;
}

void nms_actuation_after_step(const nms_actuation *a, const nms_model *m, nms_state *st) {
  nms_actuation_after_step_h(a, m, st, m->dt);
}

void nms_actuation_after_step_h(const nms_actuation *a, const nms_model *m, nms_state *st, double h) {
  nms_act_state *as = &st->act;
  double p = 0;
  for (int l = 0; l < 2; l++)
    for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++)
      if (a->mtu[l][mu].present) p += as->metab[l][mu];
  as->metab_W = p;
  as->metab_J += p * h;
  for (int l = 0; l < 2; l++) {
    int any, heel, ball;
    double fy;
    leg_contacts(m, st, l, &any, &heel, &ball, &fy);
    if (any && !as->was_contact[l]) as->touchdowns++;
    as->was_contact[l] = any;
  }
}

int nms_actuation_tail(const nms_actuation *a) {
  return a && a->muscles && a->reflex ? a->reflex_params.nsamples : 0;
}

int nms_actuation_columns(const nms_actuation *a, const char **names, int max) {
  int n = a->ncols < max ? a->ncols : max;
  for (int i = 0; i < n; i++) names[i] = a->cols[i];
  return n;
}

void nms_actuation_sample(const nms_actuation *a, const nms_state *st, double *out) {
  walk_columns(a, NULL, NULL, &st->act, out);
}
