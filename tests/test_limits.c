/* Tests of the soft joint limits (engine/joint_limits.h) against hand
 * computations with Geyer's parameters, geyer2010.md 2.3: k_lim = 0.3 N m/deg,
 * w_max = 1 deg/s; M = -k d (1 + dphi/w_max) at the upper stop, -k d (1 -
 * dphi/w_max) at the lower, only while the bracket is > 0. */
#include <math.h>

#include "joint_limits.h"
#include "test.h"

static const double DEG = M_PI / 180;
#define K (0.3 / (M_PI / 180)) /* 17.1887 N m/rad */
#define W (M_PI / 180)         /* 1 deg/s in rad/s */

NMT_TEST(limits_zero_inside_range) {
  /* ankle stops 70 and 130 deg: nothing between them, whatever the rate */
  double lo = 70 * DEG, hi = 130 * DEG;
  CHECK_NEAR(nms_soft_limit_torque(100 * DEG, 0, lo, hi, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(100 * DEG, 50, lo, hi, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(71 * DEG, -50, lo, hi, K, W, INFINITY), 0, 0);
  /* exactly at a stop: no penetration yet */
  CHECK_NEAR(nms_soft_limit_torque(hi, 1, lo, hi, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(lo, -1, lo, hi, K, W, INFINITY), 0, 0);
  /* NAN = no stop on that side (knee and hip have only an upper one) */
  CHECK_NEAR(nms_soft_limit_torque(10 * DEG, -1, NAN, 175 * DEG, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(300 * DEG, 1, 70 * DEG, NAN, K, W, INFINITY), 0, 0);
}

NMT_TEST(limits_upper_spring_at_rest) {
  /* knee 5 deg past 175: -0.3 N m/deg * 5 deg = -1.5 N m */
  CHECK_NEAR(nms_soft_limit_torque(180 * DEG, 0, NAN, 175 * DEG, K, W, INFINITY), -1.5, 1e-12);
  /* 20 deg past: -6 N m */
  CHECK_NEAR(nms_soft_limit_torque(195 * DEG, 0, NAN, 175 * DEG, K, W, INFINITY), -6, 1e-12);
}

NMT_TEST(limits_upper_damping) {
  double hi = 175 * DEG, phi = 180 * DEG;
  /* damping k d dphi / w_max: moving further in at 0.5 deg/s -> -1.5 (1 + 0.5) = -2.25 N m */
  CHECK_NEAR(nms_soft_limit_torque(phi, 0.5 * W, NAN, hi, K, W, INFINITY), -2.25, 1e-12);
  /* moving further in at 3 deg/s -> -1.5 * 4 = -6 N m */
  CHECK_NEAR(nms_soft_limit_torque(phi, 3 * W, NAN, hi, K, W, INFINITY), -6, 1e-12);
  /* leaving at 0.5 deg/s -> -1.5 * 0.5 = -0.75 N m */
  CHECK_NEAR(nms_soft_limit_torque(phi, -0.5 * W, NAN, hi, K, W, INFINITY), -0.75, 1e-12);
}

NMT_TEST(limits_upper_never_pulls) {
  double hi = 175 * DEG, phi = 180 * DEG;
  /* (1 + dphi / w_max) <= 0: leaving at >= 1 deg/s, the stop lets go */
  CHECK_NEAR(nms_soft_limit_torque(phi, -W, NAN, hi, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(phi, -2 * W, NAN, hi, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(phi, -100, NAN, hi, K, W, INFINITY), 0, 0);
  /* just inside the cut-off it still pushes, with the right sign */
  CHECK(nms_soft_limit_torque(phi, -0.999 * W, NAN, hi, K, W, INFINITY) < 0);
}

NMT_TEST(limits_lower_mirror) {
  double lo = 70 * DEG, phi = 65 * DEG;
  /* ankle 5 deg below 70: +1.5 N m at rest */
  CHECK_NEAR(nms_soft_limit_torque(phi, 0, lo, 130 * DEG, K, W, INFINITY), 1.5, 1e-12);
  /* further in (dphi < 0) at 0.5 deg/s: +1.5 (1 + 0.5) = +2.25 N m */
  CHECK_NEAR(nms_soft_limit_torque(phi, -0.5 * W, lo, 130 * DEG, K, W, INFINITY), 2.25, 1e-12);
  /* leaving at 0.5 deg/s: +0.75 N m */
  CHECK_NEAR(nms_soft_limit_torque(phi, 0.5 * W, lo, 130 * DEG, K, W, INFINITY), 0.75, 1e-12);
  /* (1 - dphi / w_max) <= 0: never pulls */
  CHECK_NEAR(nms_soft_limit_torque(phi, W, lo, 130 * DEG, K, W, INFINITY), 0, 0);
  CHECK_NEAR(nms_soft_limit_torque(phi, 5 * W, lo, 130 * DEG, K, W, INFINITY), 0, 0);
  /* a mirror image of the upper stop: M_lo(lo - d, -r) = -M_hi(hi + d, r) */
  for (int i = 0; i < 9; i++) {
    double d = 0.01 * (i + 1), r = (i - 4) * 0.4 * W;
    double up = nms_soft_limit_torque(1 + d, r, NAN, 1, K, W, INFINITY);
    double dn = nms_soft_limit_torque(-1 - d, -r, -1, NAN, K, W, INFINITY);
    CHECK_NEAR(dn, -up, 1e-12);
  }
}

NMT_TEST(limits_damp_cap) {
  double hi = 175 * DEG, phi = 180 * DEG, lo = 70 * DEG, phl = 65 * DEG;
  /* the cap bounds only the damping part: spring -1.5, damping -1.5 * 2 = -3 -> capped to -1 */
  CHECK_NEAR(nms_soft_limit_torque(phi, 2 * W, NAN, hi, K, W, 1.0), -2.5, 1e-12);
  CHECK_NEAR(nms_soft_limit_torque(phl, -2 * W, lo, NAN, K, W, 1.0), 2.5, 1e-12);
  /* a cap above the damping changes nothing */
  CHECK_NEAR(nms_soft_limit_torque(phi, 2 * W, NAN, hi, K, W, 10.0), -4.5, 1e-12);
  /* leaving: damping +0.75 capped at 0.5 -> -1.5 + 0.5 = -1.0 */
  CHECK_NEAR(nms_soft_limit_torque(phi, -0.5 * W, NAN, hi, K, W, 0.5), -1.0, 1e-12);
  CHECK_NEAR(nms_soft_limit_torque(phl, 0.5 * W, lo, NAN, K, W, 0.5), 1.0, 1e-12);
  /* cap 0: the bare spring inside the bracket, still 0 beyond the cut-off */
  CHECK_NEAR(nms_soft_limit_torque(phi, 5 * W, NAN, hi, K, W, 0), -1.5, 1e-12);
  CHECK_NEAR(nms_soft_limit_torque(phi, -2 * W, NAN, hi, K, W, 0), 0, 0);
  /* |M| never exceeds k |d| + cap */
  for (int i = 0; i < 21; i++) {
    double r = (i - 10) * 0.7 * W;
    double m = nms_soft_limit_torque(phi, r, NAN, hi, K, W, 0.8);
    CHECK(m <= 0 && m >= -1.5 - 0.8 - 1e-12);
  }
}
