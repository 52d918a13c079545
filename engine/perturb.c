/* Push profiles (see perturb.h). */
#include "perturb.h"

#include <math.h>
#include <stddef.h>

const char *const nms_push_profile_names[] = {"constant", "half_sine", "triangle", NULL};
const char *const nms_push_frame_names[] = {"world", "body", NULL};

double nms_push_factor(const nms_push *p, int64_t step) {
  if (!p->in_use || step < p->start_step) return 0;
  if (p->nsteps < 0) return 1; /* held */
  int64_t k = step - p->start_step;
  if (k >= p->nsteps) return 0;
  /* the profile at the middle of the step: the midpoint rule integrates the
   * half sine's impulse to O(1/n^2) */
  double u = ((double)k + 0.5) / (double)p->nsteps;
  switch (p->profile) {
    case NMS_PUSH_HALF_SINE:
      return sin(M_PI * u);
    case NMS_PUSH_TRIANGLE:
      return 1 - fabs(2 * u - 1);
    default:
      return 1;
  }
}
