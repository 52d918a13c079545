/* The actuation layer seen by the engine: muscles, springs, reflexes and
 * the robot's servos and CPG turn kinematics into joint torques. Its state
 * lives in nms_state.act (plain data); its constants in nms_actuation. */
#ifndef NMS_ACTUATION_H
#define NMS_ACTUATION_H

#include "model.h"

struct nms_sim;
typedef struct nms_actuation nms_actuation;

/* Adds the layer's joint torques (N m, increase the angle) for this step. */
void nms_actuation_torques(nms_actuation *a, struct nms_sim *s, double tau[NMS_MAX_JOINTS]);
/* Called after each step with the new kinematics (energy, sensors). */
void nms_actuation_after_step(nms_actuation *a, struct nms_sim *s);

/* Called once when attached to a sim (sizes delay lines, initial lengths). */
void nms_actuation_bind(nms_actuation *a, struct nms_sim *s);
/* Recorded columns: fills up to max names (static strings owned by a);
 * returns the count. nms_actuation_sample writes that many values. */
int nms_actuation_columns(const nms_actuation *a, const char **names, int max);
void nms_actuation_sample(const nms_actuation *a, const struct nms_sim *s, double *out);

#endif
