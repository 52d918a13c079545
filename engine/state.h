/* The state of a run: everything a step or a script changes, and nothing
 * else. Layout after MuJoCo's mjdata.h: each field with its shape and unit,
 * and tagged with the part it belongs to (as mjtState names its parts):
 *
 *   [time]     the clock                                        (mjSTATE_TIME)
 *   [physics]  what the next step integrates or remembers: the bodies (in
 *              ODE during a run, in the snapshot), contact memory, the
 *              muscles' activation and fibre length, the reflexes' delay
 *              lines and filters, the CPG, latches and counters
 *                                          (mjSTATE_PHYSICS: qpos, qvel, act)
 *   [warm]     a solver's starting point: changes no result if it is right,
 *              but the run is bit-identical only with it (mjSTATE_WARMSTART)
 *   [inputs]   what a script sets: external joint torques, fixed
 *              stimulations, the perturbation block (pushes, belt, ground)
 *                                  (mjSTATE_CTRL, QFRC_APPLIED, XFRC_APPLIED)
 *   [cache]    the last step's outputs, recomputed by every step before they
 *              are read (except within a step's sub-steps): kept for
 *              recording, sim:joint() and the figure (mjData's derived
 *              quantities, which mjtState leaves out)
 *   [run]      whether and why the run ended
 *
 * Every part is plain data (no pointers, fixed capacities), so copying,
 * saving, restoring and hashing walk the field list at the end of this
 * header and cannot drift apart; the caches are in it too, so a restored
 * run records the same rows. The constants (the model nms_model,
 * nms_actuation, gains, delay lengths, dt) are not here: models that differ
 * only in constants start from the same bytes.
 *
 * The tail: the reflexes' delay samples are not in nms_state (a line there
 * is its head, muscles/delay.h) but one block of doubles the sim allocates
 * when an actuation is attached, sized by its delays at the model's dt
 * (nmn_reflex_params.nsamples, nms_sim_tail_len). It is [physics]; a
 * snapshot carries it after nms_snapshot, save, restore and hash read it
 * after the fields, and a snapshot whose tail has another length is refused.
 *
 * Sizes (x86-64): nms_state 4,032 bytes, and the tail of the seed's delays
 * at the default step (0.125 ms) 1,920 samples (15,360 bytes): 19,392
 * bytes. nms_snapshot 7,880 bytes and the tail; the hash reads 21,180 of
 * them (no padding, the perturbation block only once used).
 * sim:stats().state reports these, by part. */
#ifndef NMS_STATE_H
#define NMS_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "act_state.h"
#include "contact.h"
#include "model.h"
#include "perturb.h"

/* A body as ODE holds it, plus its planar angle: the angle, not ODE's
 * re-normalised quaternion, is what restore puts back, so that a restored
 * body is bit-identical to the one that was saved. [physics] */
typedef struct nms_body_state {
  double pos[3];  /* world position of the body's frame, m */
  double quat[4]; /* orientation (w, x, y, z) as ODE holds it */
  double vel[3];  /* linear velocity, m/s */
  double avel[3]; /* angular velocity, rad/s */
  double angle;   /* planar angle project_planar last set, rad */
} nms_body_state;

enum { NMS_RUNNING = 0, NMS_FELL = 1, NMS_DIVERGED = 2 };

/* The controller of a variable step (numerics.adaptive), in steps of dt
 * ("ticks"). [physics] */
typedef struct nms_adapt_state {
  int32_t h_ticks;    /* the step it will try next (a power of 2) */
  int32_t last_ticks; /* ticks the last step advanced (recording, callbacks) */
  int32_t no_grow;    /* 1 after a rejected step: the next one does not grow */
  int32_t unused_;    /* 0: no padding bytes */
} nms_adapt_state;

/* The variable step's counters since the sim was built: a diagnostic kept
 * in the sim, NOT state (not in the snapshot, not hashed); here beside the
 * controller so that the sim's private header (sim_world.h) sees it. */
typedef struct nms_adapt_stats {
  long accepted, rejected;
  long forced;             /* accepted at h_min with an error above 1 */
  long rejected_touchdown; /* rejected steps in which a contact point touched down */
  long rejected_switch;    /* ... and those whose two solutions ended in other contact modes */
  long single;             /* unchecked steps of one tick (the end of a run, a prefill) */
  long physics;            /* steps of the physics, trials included */
  long accepted_at[17];    /* accepted steps by k: h = dt 2^k */
  double max_err;          /* the largest error of an accepted step (forced ones too) */
} nms_adapt_stats;

typedef struct nms_state {
  int64_t step;                                 /* [time] steps taken: t = step dt, s */
  nms_contact_state contact[NMS_MAX_CONTACTS];  /* [physics] (ncontact): stick/slide mode, anchor, m,
                                                 * touch-down memory, last force (N, the next
                                                 * step's load signal) */
  double ext_torque[NMS_MAX_JOINTS];            /* [inputs] (njoint) from scripts, N m */
  double limit_torque[NMS_MAX_JOINTS];          /* [cache] (njoint) soft limits, last step, N m */
  double joint_torque[NMS_MAX_JOINTS];          /* [cache] (njoint) total applied, last step, N m */
  double sheet_force[NMS_MAX_JOINTS];           /* [cache] (njoint) sheet joints: axial force,
                                                 * last step, N (> 0 compressive) */
  double body_angle[NMS_MAX_SEGMENTS];          /* [physics] (nseg) planar angle after the last
                                                 * step, rad */
  double belt_pos;                              /* [physics] belt travel, m (drawing, anchors) */
  int status;                                   /* [run] NMS_RUNNING, NMS_FELL, NMS_DIVERGED */
  int refine_left;                              /* [physics] steps still to be refined after a
                                                 * touch-down (numerics.refine; 0 when off) */
  int64_t fall_step;                            /* [run] step at which the run ended */
  char fall_reason[96];                         /* [run] why, "" while running */
  nms_act_state act;                            /* muscles, springs, reflexes, CPG, robot
                                                 * (act_state.h: each field tagged) */
} nms_state;

/* Everything needed to put a run back exactly where it was, but the tail:
 * what nms_sim_save copies, nms_sim_restore puts back and nms_sim_hash
 * reads (with the tail, nms_sim_tail_len doubles). */
typedef struct nms_snapshot {
  nms_state state;
  nms_body_state body[NMS_MAX_SEGMENTS];        /* [physics] (nseg) the bodies as ODE holds them */
  /* [inputs] last, so that the hash can leave it out while unused
   * (engine/perturb.h) */
  nms_perturb_state perturb;
  /* [physics] the variable step's controller (numerics.adaptive, engine/
   * sim_adaptive.c), hashed only when the scene has one */
  nms_adapt_state adapt;
} nms_snapshot;

/* The parts, in the order of the tags above. */
enum {
  NMS_PART_TIME = 0,
  NMS_PART_PHYSICS,
  NMS_PART_WARM,
  NMS_PART_INPUTS,
  NMS_PART_CACHE,
  NMS_PART_RUN,
  NMS_PART_COUNT
};
/* "time", "physics", ...: the part's name by NMS_PART_*, NULL-terminated. */
extern const char *const nms_state_part_names[];

/* One top-level field of the snapshot: its name ("state.step",
 * "act.reflex", "body"), part, and bytes. */
typedef struct nms_state_field {
  const char *name;
  int part;      /* NMS_PART_* */
  size_t offset; /* in nms_snapshot, bytes */
  size_t size;   /* bytes */
} nms_state_field;
/* Every top-level field of nms_snapshot (nms_state, its act, the bodies, the
 * perturbation block) in memory order, ended by a NULL name (state.c). */
extern const nms_state_field nms_state_fields[];

#endif
