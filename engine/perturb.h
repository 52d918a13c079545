/* Perturbations of a run: external forces and torques on segments (pulses or
 * held), and changes of the belt speed and the ground made during a run.
 *
 * They are per-run state (plain data, saved, restored and hashed with the
 * rest, engine/state.h nms_snapshot.perturb): a restored snapshot brings back
 * the pushes, belt and ground it was taken with. The hash covers this block
 * only once a perturbation has been used in the run (`used`), so a run without
 * perturbations hashes as if the block were not there.
 *
 * A push acts during steps [start_step, start_step + nsteps) (nsteps < 0:
 * held until cleared). Its force (N) and torque (N m) are the peak values,
 * scaled each step by the profile evaluated at the middle of the step:
 * constant 1; half_sine sin(pi u); triangle 1 - |2u - 1| (u in (0, 1), the
 * fraction of the pulse), so the impulses are F T, 2 F T / pi and F T / 2. */
#ifndef NMS_PERTURB_H
#define NMS_PERTURB_H

#include <stdint.h>

#include "model.h"

#define NMS_MAX_PUSHES 8

enum { NMS_PUSH_CONSTANT = 0, NMS_PUSH_HALF_SINE = 1, NMS_PUSH_TRIANGLE = 2 };
enum { NMS_FRAME_WORLD = 0, NMS_FRAME_BODY = 1 };

typedef struct nms_push {
  int in_use;
  int segment;             /* index into the model's segments */
  int frame;               /* NMS_FRAME_WORLD or NMS_FRAME_BODY (force turns with the segment) */
  int profile;             /* NMS_PUSH_* */
  double point[2];         /* where it acts, segment frame (as the scene's points), m */
  double force[2];         /* peak force in `frame`, N */
  double torque;           /* peak torque about z, N m */
  int64_t start_step;      /* first step it acts in */
  int64_t nsteps;          /* steps it lasts; < 0: held until cleared */
  double applied_force[2]; /* world force of the last step, N (0 when inactive) */
  double applied_torque;   /* N m, last step */
  double applied_at[2];    /* world point of application, last step, m */
} nms_push;

typedef struct nms_perturb_state {
  int used;           /* any perturbation call in this run: the block is hashed */
  int belt_changed;   /* belt_speed replaces the scene's */
  int ground_changed; /* ground replaces the scene's ground (Geyer model only) */
  int pad_;
  double belt_speed;  /* m/s */
  nms_push push[NMS_MAX_PUSHES];
  nms_ground_def ground;
} nms_perturb_state;

/* Profile factor of push p in step `step` (0 when the push does not act). */
double nms_push_factor(const nms_push *p, int64_t step);

/* Names of the profiles and frames (for messages and Lua options); NULL-terminated. */
extern const char *const nms_push_profile_names[];
extern const char *const nms_push_frame_names[];

#endif
