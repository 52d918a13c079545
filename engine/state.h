/* The mutable state of a run: plain data only, so that copying, saving,
 * restoring and hashing are one memcpy and cannot drift apart. Bodies live
 * in ODE during a run and are copied in and out by nms_sim_save/restore. */
#ifndef NMS_STATE_H
#define NMS_STATE_H

#include <stdint.h>

#include "act_state.h"
#include "contact.h"
#include "model.h"
#include "perturb.h"

/* A body as ODE holds it, plus its planar angle: the angle, not ODE's
 * re-normalised quaternion, is what restore puts back, so that a restored
 * body is bit-identical to the one that was saved. */
typedef struct nms_body_state {
  double pos[3], quat[4], vel[3], avel[3];
  double angle; /* rad, the angle project_planar last set */
} nms_body_state;

enum { NMS_RUNNING = 0, NMS_FELL = 1, NMS_DIVERGED = 2 };

typedef struct nms_state {
  int64_t step;                                 /* the clock: t = step * dt */
  nms_contact_state contact[NMS_MAX_CONTACTS];
  double ext_torque[NMS_MAX_JOINTS];            /* from scripts, N m */
  double limit_torque[NMS_MAX_JOINTS];          /* soft limits, last step, N m */
  double joint_torque[NMS_MAX_JOINTS];          /* total applied, last step, N m */
  double sheet_force[NMS_MAX_JOINTS];           /* sheet joints: axial force, last step, N (> 0 compressive) */
  double body_angle[NMS_MAX_SEGMENTS];         /* planar angle set after the last step, rad */
  double belt_pos;                              /* belt travel, m (drawing, anchors) */
  int status;                                   /* NMS_RUNNING, NMS_FELL, NMS_DIVERGED */
  /* steps still to be refined after a touch-down (numerics.refine). It sits in
   * what was padding before fall_step and is 0 unless refinement is on, so the
   * state hash of a run without refinement is what it was before it existed */
  int refine_left;
  int64_t fall_step;                            /* step at which the run ended */
  char fall_reason[96];
  nms_act_state act;                            /* muscles, springs, reflexes */
} nms_state;

/* Everything needed to put a run back exactly where it was. */
typedef struct nms_snapshot {
  nms_state state;
  nms_body_state body[NMS_MAX_SEGMENTS];
  /* last, so that the hash can leave it out while unused (engine/perturb.h) */
  nms_perturb_state perturb;
} nms_snapshot;

#endif
