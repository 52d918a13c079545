/* The one public function of the kinematics (engine/sim_kin.c), declared
 * here below sim.h, which includes it: sim_kin.c defines it without seeing
 * the sim's public face, which sits above the files of the sim. */
#ifndef NMS_SIM_KIN_H
#define NMS_SIM_KIN_H

typedef struct nms_sim nms_sim; /* as sim.h has it (C11 allows the repeat) */

/* World position and velocity of a named point of a segment (vel may be NULL). */
void nms_sim_point(const nms_sim *s, int seg, const double local[2], double pos[2], double vel[2]);

#endif
