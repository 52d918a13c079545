/* TEMPORARY: no actuation layer yet; replaced by the muscle integration. */
#include "actuation.h"

void nms_actuation_torques(nms_actuation *a, struct nms_sim *s, double tau[NMS_MAX_JOINTS]) {
  (void)a, (void)s, (void)tau;
}
void nms_actuation_after_step(nms_actuation *a, struct nms_sim *s) { (void)a, (void)s; }
void nms_actuation_bind(nms_actuation *a, struct nms_sim *s) { (void)a, (void)s; }
int nms_actuation_columns(const nms_actuation *a, const char **names, int max) {
  (void)a, (void)names, (void)max;
  return 0;
}
void nms_actuation_sample(const nms_actuation *a, const struct nms_sim *s, double *out) {
  (void)a, (void)s, (void)out;
}
