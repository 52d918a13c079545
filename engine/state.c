/* The state's field list (state.h): every top-level field of the snapshot
 * in memory order, with its part. tests/test_state.c checks that it covers
 * every byte but alignment padding, so a field added to the state without a
 * row here fails there. */
#include "state.h"

#include <stddef.h>

const char *const nms_state_part_names[] = {"time", "physics", "warm", "inputs", "cache", "run", NULL};

#define S(part, m) {"state." #m, NMS_PART_##part, offsetof(nms_snapshot, state.m), sizeof(((nms_snapshot *)0)->state.m)}
#define A(part, m) {"act." #m, NMS_PART_##part, offsetof(nms_snapshot, state.act.m), sizeof(((nms_snapshot *)0)->state.act.m)}
#define P(part, m) {#m, NMS_PART_##part, offsetof(nms_snapshot, m), sizeof(((nms_snapshot *)0)->m)}

const nms_state_field nms_state_fields[] = {
    S(TIME, step),
    S(PHYSICS, contact),
    S(INPUTS, ext_torque),
    S(CACHE, limit_torque),
    S(CACHE, joint_torque),
    S(CACHE, sheet_force),
    S(PHYSICS, body_angle),
    S(PHYSICS, belt_pos),
    S(RUN, status),
    S(PHYSICS, refine_left),
    S(RUN, fall_step),
    S(RUN, fall_reason),
    A(PHYSICS, mtu),
    A(WARM, ev),
    A(CACHE, stim),
    A(CACHE, lmtu),
    A(PHYSICS, force),
    A(CACHE, metab),
    A(PHYSICS, spring_on),
    A(PHYSICS, replaced),
    A(CACHE, metab_W),
    A(PHYSICS, metab_J),
    A(CACHE, cable_force),
    A(CACHE, servo_target),
    A(PHYSICS, touchdowns),
    A(PHYSICS, was_contact),
    A(INPUTS, stim_fixed),
    A(INPUTS, stim_value),
    A(PHYSICS, reflex),
    A(PHYSICS, cpg),
    P(PHYSICS, body),
    P(INPUTS, perturb),
    P(PHYSICS, adapt),
    {NULL, 0, 0, 0},
};
