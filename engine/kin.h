/* The kinematics a step derives from the bodies (engine/sim.c), read by
 * the stages after it (actuation, the divergence check) and by scripts. */
#ifndef NMS_KIN_H
#define NMS_KIN_H

#include "model.h"

/* Kinematics derived from the bodies after every step (world frame). */
typedef struct nms_kin {
  double seg_pos[NMS_MAX_SEGMENTS][2];   /* CoM, m */
  double seg_vel[NMS_MAX_SEGMENTS][2];   /* CoM velocity, m/s */
  double seg_angle[NMS_MAX_SEGMENTS];    /* alpha, rad, CCW from +x, unwrapped to (-pi, pi] */
  double seg_omega[NMS_MAX_SEGMENTS];    /* rad/s */
  double joint_angle[NMS_MAX_JOINTS];    /* Geyer inner angle, rad, in [c - pi, c + pi) around the joint range centre */
  double joint_rate[NMS_MAX_JOINTS];     /* rad/s */
  double sheet_x[NMS_MAX_JOINTS];        /* sheet joints: compression, m (> 0 loaded) */
  double sheet_rate[NMS_MAX_JOINTS];     /* its rate, m/s */
  double com[2], com_vel[2];
  double contact_pos[NMS_MAX_CONTACTS][2];
  double contact_vel[NMS_MAX_CONTACTS][2];
} nms_kin;

#endif
