/* The actuation layer seen by the engine: muscles, springs and reflexes
 * (the human), servos, a CPG and cable springs (the robot) turn kinematics
 * into joint torques. A stage of the step (engine/sim.c calls it, it calls
 * nothing back): a function of the constant nms_actuation and nms_model,
 * the step's kinematics (const) and the mutable nms_state, returning a
 * status. Its state lives in nms_state.act (plain data: everything a step
 * or a script changes); its constants in nms_actuation, built once from
 * the scene (engine/lua_actuation.c) and completed for a model by
 * nms_actuation_bind. No Lua here: a script's hook into the step (a spring
 * engagement predicate) is a C callback with a user pointer. */
#ifndef NMS_ACTUATION_H
#define NMS_ACTUATION_H

#define NMS_MAX_COLS_ACT 160

#include "cpg.h"
#include "geometry.h"
#include "kin.h"
#include "model.h"
#include "mtu.h"
#include "reflex.h"
#include "spring.h"
#include "state.h"
#include "umberger.h"

enum { NMS_MTU_HILL = 0, NMS_MTU_SPRING = 1, NMS_MTU_REMOVED = 2 };
enum { NMS_ENGAGE_PAPER = 0, NMS_ENGAGE_ALWAYS = 1, NMS_ENGAGE_PREDICATE = 2 };
/* What the reflexes' leg-load signal measures (geyer2010.md 7.3). */
enum {
  NMS_LOAD_GRF = 0,  /* the leg's vertical ground force, N ([NMM]) */
  NMS_LOAD_SHEET = 1 /* the thigh sheet: k x, signed, N ([SL]: x / dTh_ref in m_HAT g) */
};

typedef struct nms_mtu_def {
  int present;                 /* the muscle exists on this leg */
  int mode;                    /* NMS_MTU_HILL, _SPRING (after after_steps), _REMOVED */
  nmm_mtu_params p;
  nmm_geometry g;
  nmm_umberger_params up;
  double mass;                 /* kg, for the energy rates */
  double k, l0;                /* replacing spring, N/m and m */
  int engage;                  /* NMS_ENGAGE_* */
  int after_steps;             /* heel strikes before the spring takes over (paper: 3) */
  int stim_fixed;              /* 1: the run starts with the stimulation fixed at stim_value */
  double stim_value;           /* (scene muscles.<NAME>.stim; the live value is state: set_stim) */
} nms_mtu_def;

typedef struct nms_servo_def {
  int joint;                   /* sim joint index, -1 unused */
  double kp;                   /* position loop, 1/s: commanded rate = kp (target - angle) */
  double kv;                   /* rate loop, N m s/rad */
  double tau_max, omega_max;   /* N m, rad/s */
  int cpg_output;              /* CPG output driving the target, -1: target fixed */
  double target;               /* rad, when not driven by the CPG */
} nms_servo_def;

typedef struct nms_cable_def {
  int leg;                     /* whose joints the angles refer to */
  char name[24];
  nmm_cable c;                 /* joint indices 0 ankle 1 knee 2 hip of that leg */
} nms_cable_def;

/* A script's hook into the step: whether the spring that replaced muscle
 * `muscle` of leg `leg` (0 left, 1 right) is engaged in this step. Returns
 * 0 with *on set (0/1), or -1 with a message in why (the run then ends as
 * diverged, "spring engagement predicate: <why>"). user is what the
 * installer gave (engine/lua_actuation.c: the Lua predicate). */
typedef int (*nms_engage_fn)(void *user, int leg, int muscle, int *on, char *why, int whylen);

typedef struct nms_actuation {
  int muscles;                 /* the human muscle layer is on */
  nms_mtu_def mtu[2][NMM_MUSCLE_COUNT];
  int reflex;                  /* stimulation from the reflex layer (else fixed) */
  nmn_gains gains;
  int load_sensor;             /* NMS_LOAD_GRF or NMS_LOAD_SHEET */
  int nservo;
  nms_servo_def servo[8];
  int cpg;
  nmn_cpg_params cpg_params;
  int ncable;
  nms_cable_def cable[8];
  nms_engage_fn engage;        /* NMS_ENGAGE_PREDICATE's hook (NULL: none installed) */
  void *engage_user;
  /* set by nms_actuation_bind from the model: */
  int joint_of[2][3];          /* sim joint of each leg joint */
  int hat_segment;
  nmn_reflex_params reflex_params; /* F_max, l_opt, weights, load filter */
  int ncols;
  const char *cols[NMS_MAX_COLS_ACT];
  char colbuf[NMS_MAX_COLS_ACT][40];
} nms_actuation;

/* What a step of the layer changes besides the state, owned by the sim:
 * a diagnostic counter and scratch, neither saved nor hashed. */
typedef struct nms_act_work {
  long law_evals;                   /* muscle law evaluations since attached */
  double robot_tau[NMS_MAX_JOINTS]; /* the robot's torques of this step (held over sub-steps) */
  /* the MTUs' activation decay nmm_mtu_decay(p, decay_dt) for the step
   * decay_dt (0: none yet) and the tau it was computed with: recomputed when
   * either changes, so a fixed step takes no exp for it */
  double decay_dt;
  double decay[2][NMM_MUSCLE_COUNT], decay_tau[2][NMM_MUSCLE_COUNT];
  int decay_substeps[2][NMM_MUSCLE_COUNT];
} nms_act_work;

/* Defaults: every Hill MTU of both legs on, Table I gains, no robot parts. */
void nms_actuation_default(nms_actuation *a);
/* Completes the constants for model m, once when attached to a sim: joint
 * map, numerics, MTU preparation, the reflexes' constants, column names. */
void nms_actuation_bind(nms_actuation *a, const nms_model *m);
/* The doubles of the state's tail (engine/state.h) the layer needs once
 * bound: the reflexes' delay samples (0 without muscles or reflexes). */
int nms_actuation_tail(const nms_actuation *a);
/* The layer's part of the initial state (st->act and the tail of
 * nms_actuation_tail doubles): MTU lengths at the pose k, delay lines, CPG,
 * the scene's fixed stimulations. */
void nms_actuation_init_state(const nms_actuation *a, const nms_model *m, const nms_kin *k,
                              nms_state *st, double *tail);
/* The stage: adds the layer's joint torques (N m, increase the angle) for
 * this step to tau, advancing st->act and the tail (the delay samples),
 * from the step's kinematics k and the
 * ground in use (the model's, or the profile and belt a script set: part of
 * the state, engine/perturb.h). Returns 0, or -1 with the reason in why (a
 * hook failed): the caller ends the run. */
int nms_actuation_torques(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                          const nms_kin *k, nms_state *st, double *tail, nms_act_work *w,
                          double tau[NMS_MAX_JOINTS], char *why, int whylen);
/* The same for a sub-step of h s of a refined step (numerics.refine_muscles):
 * the reflexes (and the robot's CPG and servos) run on the step's first
 * sub-step only (first = 1), the MTUs on every one. */
int nms_actuation_torques_sub(const nms_actuation *a, const nms_model *m,
                              const nms_ground_def *ground, const nms_kin *k,
                              nms_state *st, double *tail, nms_act_work *w,
                              double tau[NMS_MAX_JOINTS], double h, int first, char *why, int whylen);
/* A variable step (numerics.adaptive) of ticks steps of dt, h = ticks dt:
 * the reflexes take `ticks` steps of dt on the sensors of the step's start
 * (their delay lines stay on the dt grid), the MTUs one step of h under the
 * first stimulation; the robot's CPG likewise takes its ticks steps of dt,
 * the servos follow its output after the last (the fixed step's after its
 * dt). ticks = 1 is nms_actuation_torques. */
int nms_actuation_torques_ticks(const nms_actuation *a, const nms_model *m, const nms_ground_def *ground,
                                const nms_kin *k, nms_state *st, double *tail, nms_act_work *w,
                                double tau[NMS_MAX_JOINTS], int ticks, char *why, int whylen);
/* After each step, with the new contacts: energy, touch-downs. */
void nms_actuation_after_step(const nms_actuation *a, const nms_model *m, nms_state *st);
/* The same after a step of h s (a variable step). */
void nms_actuation_after_step_h(const nms_actuation *a, const nms_model *m, nms_state *st, double h);
/* Recorded columns: up to max names (owned by a); returns the count.
 * nms_actuation_sample writes that many values of the state st. */
int nms_actuation_columns(const nms_actuation *a, const char **names, int max);
void nms_actuation_sample(const nms_actuation *a, const nms_state *st, double *out);

#endif
