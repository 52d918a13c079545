/* Tests of the push profiles (engine/perturb.c): the factor per step and the
 * impulses the perturb.h header promises. */
#include <math.h>

#include "perturb.h"
#include "test.h"

static nms_push pulse(int profile, int64_t start, int64_t n) {
  nms_push p = {0};
  p.in_use = 1;
  p.profile = profile;
  p.start_step = start;
  p.nsteps = n;
  return p;
}

/* a pulse acts in exactly [start, start + n): 0 before, 0 after */
NMT_TEST(perturb_pulse_window) {
  nms_push p = pulse(NMS_PUSH_CONSTANT, 10, 5);
  CHECK(nms_push_factor(&p, 9) == 0);
  for (int64_t k = 10; k < 15; k++) CHECK(nms_push_factor(&p, k) == 1);
  CHECK(nms_push_factor(&p, 15) == 0);
  p.in_use = 0;
  CHECK(nms_push_factor(&p, 12) == 0);
}

/* held (nsteps < 0): acts from start on, for ever */
NMT_TEST(perturb_held) {
  nms_push p = pulse(NMS_PUSH_HALF_SINE, 3, -1);
  CHECK(nms_push_factor(&p, 2) == 0);
  CHECK(nms_push_factor(&p, 3) == 1);
  CHECK(nms_push_factor(&p, 1000000) == 1);
}

/* the midpoint sums: half sine = 1 / sin(pi / 2n) (-> 2n / pi), triangle =
 * n / 2 exactly for even n (hand calculation: sum of 1 - |2u - 1| at the
 * midpoints u = (k + 1/2) / n) */
NMT_TEST(perturb_profile_impulses) {
  const int64_t n = 400;
  nms_push hs = pulse(NMS_PUSH_HALF_SINE, 0, n), tr = pulse(NMS_PUSH_TRIANGLE, 0, n);
  double shs = 0, str = 0, peak = 0;
  for (int64_t k = 0; k < n; k++) {
    shs += nms_push_factor(&hs, k);
    str += nms_push_factor(&tr, k);
    if (nms_push_factor(&hs, k) > peak) peak = nms_push_factor(&hs, k);
  }
  CHECK_REL(shs, 1 / sin(M_PI / (2.0 * (double)n)), 1e-12);
  CHECK_REL(shs, 2.0 * (double)n / M_PI, 1e-5);
  CHECK_REL(str, (double)n / 2, 1e-12);
  CHECK(peak <= 1 && peak > 0.99999);
}
