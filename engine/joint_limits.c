#include "joint_limits.h"

#include <math.h>

static double clamp_abs(double x, double cap) { return x > cap ? cap : (x < -cap ? -cap : x); }

/* Geyer 2010 [SL] "Joint Limits": M = -k d (1 + dphi/w) at the upper stop,
 * M = -k d (1 - dphi/w) at the lower, applied only while the bracket is > 0. */
double nms_soft_limit_torque(double phi, double dphi, double lo, double hi, double k,
                             double w_max, double damp_cap) {
  if (!isnan(hi) && phi > hi) {
    double d = phi - hi;
    if (1 + dphi / w_max <= 0) return 0;
    double m = -k * d + clamp_abs(-k * d * dphi / w_max, damp_cap);
    return m < 0 ? m : 0; /* never pulls into the stop */
  }
  if (!isnan(lo) && phi < lo) {
    double d = phi - lo; /* < 0 */
    if (1 - dphi / w_max <= 0) return 0;
    double m = -k * d + clamp_abs(k * d * dphi / w_max, damp_cap);
    return m > 0 ? m : 0;
  }
  return 0;
}
