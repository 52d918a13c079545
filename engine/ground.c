#include "ground.h"

#include <math.h>

/* index i of the non-vertical piece [v_i, v_i+1] under x, or -1 beyond the ends */
static int piece_at(const nms_ground_def *g, double x) {
  if (g->nvert < 2 || x < g->vert[0][0]) return -1;
  for (int i = 0; i + 1 < g->nvert; i++)
    if (x <= g->vert[i + 1][0] && g->vert[i + 1][0] > g->vert[i][0]) return i;
  return -2;
}

double nms_ground_height(const nms_ground_def *g, double x) {
  if (g->nvert == 0) return 0;
  int i = piece_at(g, x);
  if (i == -1) return g->vert[0][1];
  if (i == -2) return g->vert[g->nvert - 1][1];
  double x0 = g->vert[i][0], y0 = g->vert[i][1], x1 = g->vert[i + 1][0], y1 = g->vert[i + 1][1];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

void nms_ground_probe(const nms_ground_def *g, const double p[2], double *depth, double n[2],
                      double t[2], double *s) {
  int i = g->nvert >= 2 ? piece_at(g, p[0]) : -1;
  if (i < 0) {
    /* flat beyond the ends */
    t[0] = 1, t[1] = 0, n[0] = 0, n[1] = 1;
    *depth = nms_ground_height(g, p[0]) - p[1];
    *s = p[0];
    return;
  }
  double dx = g->vert[i + 1][0] - g->vert[i][0], dy = g->vert[i + 1][1] - g->vert[i][1];
  double len = sqrt(dx * dx + dy * dy);
  t[0] = dx / len, t[1] = dy / len;
  n[0] = -t[1], n[1] = t[0];
  *depth = (g->vert[i][0] - p[0]) * n[0] + (g->vert[i][1] - p[1]) * n[1];
  *s = p[0] * t[0] + p[1] * t[1];
}
