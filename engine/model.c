#include "model.h"

#include <math.h>
#include <string.h>

int nms_model_find_segment(const nms_model *m, const char *name) {
  for (int i = 0; i < m->nseg; i++)
    if (!strcmp(m->seg[i].name, name)) return i;
  return -1;
}

int nms_model_find_joint(const nms_model *m, const char *name) {
  for (int i = 0; i < m->njoint; i++)
    if (!strcmp(m->joint[i].name, name)) return i;
  return -1;
}

int nms_model_find_point(const nms_model *m, int seg, const char *name) {
  for (int i = 0; i < m->seg[seg].npoints; i++)
    if (!strcmp(m->seg[seg].points[i].name, name)) return i;
  return -1;
}

void nms_model_finish(nms_model *m) {
  m->total_mass = 0;
  for (int i = 0; i < m->nseg; i++) m->total_mass += m->seg[i].mass;
  for (int l = 0; l < 2; l++)
    for (int k = 0; k < 3; k++) m->leg_joint[l][k] = -1;
  m->leg_sheet[0] = m->leg_sheet[1] = -1;
  for (int j = 0; j < m->njoint; j++) {
    const nms_joint_def *jd = &m->joint[j];
    if (jd->type == NMS_JOINT_SHEET) {
      if (jd->leg >= 0) m->leg_sheet[jd->leg] = j;
      m->joint_child_inertia[j] = 0;
      m->joint_center[j] = 0; /* a locked relative angle of about 0 */
      continue;
    }
    if (jd->leg >= 0 && jd->kind >= 0) m->leg_joint[jd->leg][jd->kind] = j;
    /* the reduced inertia of the two segments about the pivot: the smallest
     * inertia the joint's relative rotation can have, so a damping torque
     * capped at I |rate| / dt can never reverse the rate within a step */
    const nms_segment_def *b = &m->seg[jd->b], *a = &m->seg[jd->a];
    const double *pb = b->points[jd->pb].p, *pa = a->points[jd->pa].p;
    double db = (pb[0] - b->com[0]) * (pb[0] - b->com[0]) + (pb[1] - b->com[1]) * (pb[1] - b->com[1]);
    double da = (pa[0] - a->com[0]) * (pa[0] - a->com[0]) + (pa[1] - a->com[1]) * (pa[1] - a->com[1]);
    double ib = b->inertia + b->mass * db, ia = a->inertia + a->mass * da;
    m->joint_child_inertia[j] = ia * ib / (ia + ib);
    /* centre of the fall range, else of the soft limits, else straight (pi) */
    double c = M_PI;
    if (!isnan(jd->range_lo) && !isnan(jd->range_hi)) c = 0.5 * (jd->range_lo + jd->range_hi);
    else if (!isnan(jd->lim_lo) && !isnan(jd->lim_hi)) c = 0.5 * (jd->lim_lo + jd->lim_hi);
    m->joint_center[j] = c;
  }
}
