/* Soft joint limits of Geyer 2010 (geyer2010.md 2.3), a pure function. */
#ifndef NMS_JOINT_LIMITS_H
#define NMS_JOINT_LIMITS_H

/* Torque (N m, increases the angle) of the soft stops at lo and hi (rad; NAN
 * = no stop) for angle phi and rate dphi: a spring k (N m/rad) whose damping
 * is proportional to the penetration, k |d| dphi / w_max, and which never
 * pulls. damp_cap (N m, >= 0; INFINITY for the bare law) bounds the damping
 * part: the engine passes I |dphi| / dt so that the stop cannot reverse the
 * joint rate within one explicit step. */
double nms_soft_limit_torque(double phi, double dphi, double lo, double hi, double k,
                             double w_max, double damp_cap);

#endif
