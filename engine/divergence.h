/* Divergence: a whole-state check after every step that only observes.
 *
 * A run has diverged when any part of its state is non-finite or beyond a
 * bound no valid walk comes near: bodies (position, velocity, angle, rate),
 * joint rates and torques, ground forces, muscle states (activation, CE
 * length, force, metabolic power and energy), robot cables and the kinetic
 * energy. The bounds are far above anything a walker reaches (a walking
 * foot moves at under 10 m/s and turns at under 50 rad/s; the scene's
 * coordinates are within 1e3 m), so a valid run never trips them and its
 * numbers are unchanged; a run that has blown up is ended as "diverged"
 * with what diverged, before a fall check could misname it. */
#ifndef NMS_DIVERGENCE_H
#define NMS_DIVERGENCE_H

#include <stddef.h>

#include "kin.h"
#include "model.h"
#include "state.h"

/* The bounds (SI units). */
#define NMS_DIV_POS_M 1e4          /* |x|, |y| of a segment CoM */
#define NMS_DIV_VEL_MPS 100.0      /* segment CoM speed */
#define NMS_DIV_OMEGA_RADPS 1e3    /* segment and joint angular rates */
#define NMS_DIV_TORQUE_NM 1e7      /* total joint torque */
#define NMS_DIV_FORCE_N 1e9        /* ground force, muscle force, cable force */
#define NMS_DIV_POWER_W 1e9        /* metabolic power */
#define NMS_DIV_ENERGY_J 1e12      /* kinetic energy, metabolic energy */

/* Returns 0 when the state is sane, else 1 with a short description of what
 * diverged in why (e.g. "segment hat position (1.2e+295, 3) m beyond 1e4 m"). */
int nms_divergence_check(const nms_model *m, const nms_kin *k, const nms_state *st, char *why,
                         size_t n);

#endif
