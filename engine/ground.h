/* The ground: a polyline y(x) (flat, slopes, steps), optionally a belt. */
#ifndef NMS_GROUND_H
#define NMS_GROUND_H

#include "model.h"

/* Height of the ground surface at x (m); flat beyond the ends. */
double nms_ground_height(const nms_ground_def *g, double x);

/* Probe the ground under point p: depth (m, > 0 inside), outward normal n,
 * tangent t (pointing towards +x) of the surface piece under p, and the
 * point's coordinate along that tangent, s = p . t. */
void nms_ground_probe(const nms_ground_def *g, const double p[2], double *depth, double n[2],
                      double t[2], double *s);

#endif
