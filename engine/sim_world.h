/* What the sim's own files share (sim.c, sim_step.c, sim_kin.c,
 * contact_stage.c, sim_snapshot.c, sim_guard.c, sim_adaptive.c) and nothing outside them
 * includes: the sim struct, the ODE error guard, and the helpers that cross
 * between them. It sits below sim.h (it does not include it), so the files
 * below sim.c need not see the public face they sit under. */
#ifndef NMS_SIM_WORLD_H
#define NMS_SIM_WORLD_H

#include <ode/ode.h>
#include <setjmp.h>

#include "actuation.h"
#include "contact.h"
#include "kin.h"
#include "model.h"
#include "perturb.h"
#include "state.h"

typedef struct nms_sim nms_sim; /* as sim.h has it (C11 allows the repeat) */

/* The variable step's scratch (sim_adaptive.c): y0 to put back, the
 * delay samples a step of 2h overwrites (win: as long as the tail,
 * allocated with it in sim.c), the components of y0, y1, y2 the error is
 * measured on, and y1's contact modes */
enum { NMS_ADAPT_MAX_Y = NMS_MAX_SEGMENTS * 6 + 2 * NMM_MUSCLE_COUNT * 2 + 2 };
typedef struct nms_adapt_work {
  nms_snapshot start;
  double *win;
  double y0[NMS_ADAPT_MAX_Y], y1[NMS_ADAPT_MAX_Y], y2[NMS_ADAPT_MAX_Y];
  int mode1[NMS_MAX_CONTACTS];
} nms_adapt_work;

struct nms_sim {
  nms_model m;
  nms_state st;
  /* the state's tail (state.h): the reflexes' delay samples, ntail doubles
   * sized by the actuation's delays at dt when it is set; NULL when none */
  double *tail;
  int ntail;
  nms_kin kin;
  dWorldID world;
  dJointGroupID contacts;
  dSpaceID space;                 /* ODE ground model only */
  dGeomID ground_geom[NMS_MAX_GROUND + 2];
  dGeomID point_geom[NMS_MAX_CONTACTS];
  int nground_geom;
  dBodyID body[NMS_MAX_SEGMENTS];
  dJointID joint[NMS_MAX_JOINTS];   /* ODE's joint of each model joint (its ERP: set_joint_erp) */
  double joint_erp;               /* the ERP the joints have now */
  dJointID contact_joint[NMS_MAX_CONTACTS];
  dJointFeedback contact_fb[NMS_MAX_CONTACTS];
  dJointID limit_motor[NMS_MAX_JOINTS];       /* limits.damping = "motor": this step's rows */
  dJointFeedback limit_fb[NMS_MAX_JOINTS];
  double limit_spring[NMS_MAX_JOINTS];
  nms_geyer_ground geyer;
  struct nms_actuation *act;
  nms_act_work act_work;          /* the layer's counter and scratch (not state) */
  int broken; /* ODE raised an error inside a guard: the world is never stepped again */
  nms_perturb_state pt;           /* pushes, belt and ground changes (perturb.h) */
  nms_adapt_state adapt;          /* the variable step's controller (state, sim_adaptive.c) */
  nms_adapt_stats adapt_stats;    /* its counters (a diagnostic, not state) */
  nms_adapt_work adapt_work;      /* its scratch (sim_adaptive.c) */
  /* the ground in use: the model's, or the belt speed and profile a script
   * set (state: s->pt, which restore puts back); the model is never written */
  nms_ground_def ground;
  long refined_steps; /* steps made of sub-steps (a diagnostic, not state) */
  int time_ode;       /* nms_sim_time_ode: time the dWorldStep calls (a diagnostic) */
  double ode_s;
  long ode_calls;
  /* update_kin's scratch: each body's angle 2 atan2(q_z, q_w) and its cos, sin */
  double raw_angle[NMS_MAX_SEGMENTS], cos_a[NMS_MAX_SEGMENTS], sin_a[NMS_MAX_SEGMENTS];
  int trig_ok[NMS_MAX_SEGMENTS];
};

/* The guard of the ODE calls (sim.c's ode_fatal): set to a jmp_buf before
 * calling into ODE, NULL after; an ODE error jumps there with its message. */
enum { NMS_ODE_MSG_LEN = 160 };
extern jmp_buf *nms_ode_jmp;
extern char nms_ode_msg[NMS_ODE_MSG_LEN];

/* sim_guard.c */
void nms_sim_end_run(nms_sim *s, int status, const char *why);

/* sim_kin.c (its public nms_sim_point: sim_kin.h) */
void nms_rot2(double a, const double p[2], double out[2]);
/* a point of a segment relative to its CoM, segment frame */
void nms_rel_com(const nms_segment_def *sd, const double p[2], double out[2]);
void nms_set_planar_angle(dBodyID b, double a);
/* s->kin from the bodies as ODE holds them now */
void nms_sim_update_kin(nms_sim *s);
void nms_sim_kin_point(nms_sim *s, int seg, const double local[2], double pos[2], double vel[2]);
void nms_sim_seg_axis(nms_sim *s, int i, double u[2]);
/* the bodies' copy out of and into ODE (the snapshot and the located switches) */
void nms_sim_save_bodies(const nms_sim *s, nms_body_state *body);
void nms_sim_restore_bodies(nms_sim *s, const nms_body_state *body);

/* contact_stage.c */
/* the ground's forces or contact rows of a (sub-)step h */
void nms_sim_contacts(nms_sim *s, double h);
/* the contact states after a (sub-)step h (forced: the
 * contact whose located switch `which` ends it, or -1), the touch-downs;
 * contact c's switching function at the state now, its anchor carried
 * back by the belt over t seconds */
int nms_sim_contacts_after_step(nms_sim *s, double h, int forced, int which);
double nms_sim_point_event(const nms_sim *s, int c, int which, double t);

/* sim_step.c */
/* one physics (sub-)step h of a step h_full under the torques tau: 1, or 0
 * when ODE ran out of memory */
int nms_sim_physics(nms_sim *s, const double tau[NMS_MAX_JOINTS], double h, double h_full);
/* the physics of a (sub-)step h with its contact switches located;
 * arrived: += contacts that touched down. 1, or 0 when ODE failed */
int nms_sim_step_located(nms_sim *s, const double tau[NMS_MAX_JOINTS], double h, int *arrived);

/* sim.c: one step of ticks steps of dt (1: the fixed step), as nms_sim_step;
 * the public steps above it are in sim_adaptive.c */
int nms_sim_step_ticks(nms_sim *s, int ticks);

#endif
