/* A running simulation: an ODE world built from a constant nms_model, the
 * plain-data state that a step advances, and derived kinematics. The sim
 * owns its ODE objects; nothing here allocates once built. Not thread-safe:
 * ODE's global state is initialised once per process (nms_sim_create). */
#ifndef NMS_SIM_H
#define NMS_SIM_H

#include <stdint.h>

#include "kin.h"
#include "model.h"
#include "sim_kin.h"
#include "state.h"

typedef struct nms_sim nms_sim;
struct nms_actuation;


/* Builds the ODE world at the model's initial state. Returns NULL and a
 * message in err on failure. The model is copied. */
nms_sim *nms_sim_create(const nms_model *m, char *err, int errlen);
void nms_sim_destroy(nms_sim *s);

const nms_model *nms_sim_model(const nms_sim *s);
const nms_state *nms_sim_state(const nms_sim *s);
const nms_kin *nms_sim_kin(const nms_sim *s);
double nms_sim_time(const nms_sim *s); /* step * dt, s */

/* Advances one fixed step. Returns 0, or 1 once the run has ended (fall or
 * a non-finite state; see the state's fall fields). */
int nms_sim_step(nms_sim *s);
/* One step that ends at tick (step count) `limit` at the latest: the fixed
 * step (nms_sim_step), or with numerics.adaptive one accepted variable step
 * of 2^k ticks of dt (engine/sim_adaptive.c). Returns as nms_sim_step. */
int nms_sim_step_to(nms_sim *s, int64_t limit);
/* The steps of dt the last step advanced (1 for the fixed step) and the
 * step size h of the physics steps it was made of, s. */
int nms_sim_last_ticks(const nms_sim *s);
double nms_sim_step_size(const nms_sim *s);
/* The variable step's counters since the sim was built (state.h's
 * nms_adapt_stats: a diagnostic, not state; numerics.adaptive). */
const nms_adapt_stats *nms_sim_adapt_stats(const nms_sim *s);
/* Steps so far that touch-down refinement (numerics.refine) split into
 * sub-steps: a diagnostic, not part of the state. */
long nms_sim_refined_steps(const nms_sim *s);
/* Times every dWorldStep call from now on (on = 1; 0 stops), a diagnostic
 * for benchmarks: two monotonic clock reads a call (about 40 ns), off by
 * default. *seconds and *calls: the wall time inside dWorldStep and the
 * number of calls timed so far. */
void nms_sim_time_ode(nms_sim *s, int on);
void nms_sim_ode_time(const nms_sim *s, double *seconds, long *calls);

/* External joint torque (N m, increases the angle) held until changed. */
void nms_sim_set_torque(nms_sim *s, int joint, double torque);

/* Fixes muscle `muscle` of leg `leg` at stimulation u (fixed = 1), or
 * gives it back to the reflexes (fixed = 0); held until changed. State:
 * save, restore and hash see it. */
void nms_sim_set_stim(nms_sim *s, int leg, int muscle, int fixed, double u);

/* Attaches the muscle/spring/neural layer (NULL to detach), completing its
 * constants for this sim's model (nms_actuation_bind) and setting the
 * layer's part of the state from the current pose, its tail sized by the
 * layer's delays. Not owned. Returns 0, or -1 when out of memory (then
 * nothing is attached). */
int nms_sim_set_actuation(nms_sim *s, struct nms_actuation *a);
/* The doubles of the state's tail (state.h): the delay samples of the
 * actuation's reflexes at the model's dt, 0 without. */
int nms_sim_tail_len(const nms_sim *s);
struct nms_actuation *nms_sim_actuation(const nms_sim *s);
/* Muscle law evaluations since the layer was attached: a diagnostic, not
 * part of the state. */
long nms_sim_law_evals(const nms_sim *s);

/* 1 once ODE raised an error inside a step or build (the run is over and
 * the world must not be restored and stepped again). */
int nms_sim_broken(const nms_sim *s);

/* Whole state as plain bytes: bodies, latches, muscles, counters in out,
 * the tail's nms_sim_tail_len doubles in tail (may be NULL when 0). */
void nms_sim_save(const nms_sim *s, nms_snapshot *out, double *tail);
/* Puts a saved state back: 0, or -1 (nothing changed) when the snapshot's
 * tail of ntail doubles is not this sim's (its actuation's delays or step
 * differ from those of the sim that was saved). */
int nms_sim_restore(nms_sim *s, const nms_snapshot *in, const double *tail, int ntail);
/* 64-bit FNV-1a hash of the saved state (the fields of nms_state_fields,
 * the perturbation block only once used, then the tail), printed as 16 hex
 * digits. */
uint64_t nms_sim_hash(const nms_sim *s);
/* The bytes nms_sim_hash reads. */
size_t nms_sim_hashed_bytes(const nms_sim *s);

/* nms_sim_point: sim_kin.h */
/* Total joint torque of the last step, split into its parts (N m). */
double nms_sim_joint_torque(const nms_sim *s, int joint);
double nms_sim_limit_torque(const nms_sim *s, int joint);
/* Ground force on a contact point at the last step (world, N) and whether it touches. */
void nms_sim_contact_force(const nms_sim *s, int c, double f[2], int *touching);
/* The ground in use: the model's, or the belt speed and profile a script
 * set (nms_sim_set_belt_speed, _set_ground_profile; state, undone by
 * restore). The model itself never changes during a run. */
const nms_ground_def *nms_sim_ground(const nms_sim *s);
/* Height of the ground in use under x (m), for drawing and tests. */
double nms_sim_ground_height(const nms_sim *s, double x);

/* ---- perturbations (engine/perturb.h); between steps ---- */
const nms_perturb_state *nms_sim_perturb(const nms_sim *s);
/* Adds a push (copied; in_use is set). Returns its slot, or -1 when all
 * NMS_MAX_PUSHES slots hold pushes that still act. */
int nms_sim_add_push(nms_sim *s, const nms_push *p);
void nms_sim_clear_push(nms_sim *s, int slot);
/* Belt speed from now on, m/s (surface moving towards -x). */
void nms_sim_set_belt_speed(nms_sim *s, double v);
/* Replaces the ground's polyline (Geyer ground only): 0, or -1 and a message. */
int nms_sim_set_ground_profile(nms_sim *s, const double (*vert)[2], int n, char *err, int errlen);
/* Sets a segment's CoM velocity (m/s) and angular rate (rad/s); the joints
 * pull the others along in the next step. */
void nms_sim_set_segment_velocity(nms_sim *s, int seg, double vx, double vy, double omega);
/* Sets a joint's rate (rad/s) by turning the part of the body beyond it
 * (away from the scene's root segment) rigidly about the joint. */
void nms_sim_set_joint_rate(nms_sim *s, int joint, double rate);
/* Ends the run as a fall with the given reason (script-defined rules). */
void nms_sim_fall(nms_sim *s, const char *why);

/* The standard recorded columns (sim_columns.c): at most NMS_SIM_MAX_COLS,
 * names under NMS_SIM_COL_NAME bytes. nms_sim_column_names writes the
 * names of this model's columns and returns their count;
 * nms_sim_columns_sample writes their values now, in that order. */
#define NMS_SIM_MAX_COLS (64 + NMS_MAX_CONTACTS)
#define NMS_SIM_COL_NAME 96
int nms_sim_column_names(const nms_sim *s, char name[][NMS_SIM_COL_NAME]);
int nms_sim_columns_sample(const nms_sim *s, double *out);

#endif
