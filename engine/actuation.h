/* The actuation layer seen by the engine: muscles, springs and reflexes
 * (the human), servos, a CPG and cable springs (the robot) turn kinematics
 * into joint torques. Its state lives in nms_state.act (plain data); its
 * constants in nms_actuation, built once (engine/lua_actuation.c). */
#ifndef NMS_ACTUATION_H
#define NMS_ACTUATION_H

#define NMS_MAX_COLS_ACT 160

#include "cpg.h"
#include "geometry.h"
#include "model.h"
#include "mtu.h"
#include "reflex.h"
#include "spring.h"
#include "umberger.h"

struct nms_sim;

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
  int stim_fixed;              /* 1: stimulation fixed at stim_value (scripts) */
  double stim_value;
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
  int predicate_ref;           /* Lua registry ref of the engagement predicate (or LUA_NOREF) */
  void *lua;                   /* lua_State for the predicate; NULL if none */
  int joint_of[2][3];          /* sim joint of each leg joint */
  int hat_segment;
  double dt;
  long law_evals;              /* muscle law evaluations since bind (a diagnostic, not state) */
  double robot_tau[NMS_MAX_JOINTS]; /* scratch: the robot's torques of this step (sub-steps) */
  int ncols;
  const char *cols[NMS_MAX_COLS_ACT];
  char colbuf[NMS_MAX_COLS_ACT][40];
} nms_actuation;

/* Defaults: every Hill MTU of both legs on, Table I gains, no robot parts. */
void nms_actuation_default(nms_actuation *a);
/* Called once when attached to a sim: initial lengths, delay lines, CPG. */
void nms_actuation_bind(nms_actuation *a, struct nms_sim *s);
/* Adds the layer's joint torques (N m, increase the angle) for this step. */
void nms_actuation_torques(nms_actuation *a, struct nms_sim *s, double tau[NMS_MAX_JOINTS]);
/* The same for a sub-step of h s of a refined step (numerics.refine_muscles):
 * the reflexes (and the robot's CPG and servos) run on the step's first
 * sub-step only (first = 1), the MTUs on every one. */
void nms_actuation_torques_sub(nms_actuation *a, struct nms_sim *s, double tau[NMS_MAX_JOINTS],
                               double h, int first);
/* Called after each step with the new kinematics (energy, touch-downs). */
void nms_actuation_after_step(nms_actuation *a, struct nms_sim *s);
/* Recorded columns: up to max names (owned by a); returns the count.
 * nms_actuation_sample writes that many values. */
int nms_actuation_columns(const nms_actuation *a, const char **names, int max);
void nms_actuation_sample(const nms_actuation *a, const struct nms_sim *s, double *out);

#endif
