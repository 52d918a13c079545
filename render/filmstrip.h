/* nmv_ filmstrips: several figures in one image, GL-free (the layout is
 * arithmetic on the figures; the draw list is built with nmv_build).
 *
 * Two modes. Side by side: one panel per figure, left to right, all at one
 * scale at which every panel holds its whole figure, each camera on its
 * figure's own centre, the clock in each panel, and (when figs[0] has a
 * title) a title band across the top. Overlay: one view over all figures,
 * figure i shifted i * spread m to the right, earlier ones paler, the ground
 * once and the title of figs[0] once (with the last figure's clock). */
#ifndef NMS_RENDER_FILMSTRIP_H
#define NMS_RENDER_FILMSTRIP_H

#include "drawlist.h"

#define NMV_STRIP_MAX 64 /* figures in one filmstrip */

typedef struct nmv_strip {
  int side;         /* 1: side by side; 0: overlay */
  double spread;    /* overlay: m between successive figures (side: unused) */
  int has_center;   /* 1: every camera on center, else fitted to the figures */
  double center[2]; /* m */
  double scale;     /* m per view height; <= 0: fitted to the figures */
  int draw_muscles, draw_grf, draw_legend;
} nmv_strip;

/* The layout of n (1..NMV_STRIP_MAX) figures in a w x h px image: views[i]
 * draws figs[i]; *title is the view of the title band (side mode with a title;
 * its rect is 0 px tall otherwise). Fitted scale (s->scale <= 0), from the
 * bounding box of the figures' segment ends, its y range widened to hold
 * y = 0 (the ground):
 *   side:    max(1.15 dy + 0.1, (1.15 wmax + 0.1) ph / pw), wmax the widest
 *            figure, pw = w / n and ph = h - band the panel size, band =
 *            max(h / 14, 18) px when there is a title; panel i spans x from
 *            w i / n to w (i + 1) / n; camera x the figure's own centre,
 *            camera y the centre of all figures' y range.
 *   overlay: max(1.15 dy + 0.1, (1.1 dx + 0.3) h / w), dx of the figures as
 *            shifted by spread; the camera on the box's centre, moved back by
 *            i * spread for figure i, tint 0.65 (n - 1 - i) / (n - 1). */
void nmv_filmstrip_layout(const nmv_figure *figs, int n, int w, int h, const nmv_strip *s,
                          nmv_view *views, nmv_view *title);

/* Appends the filmstrip of figs[0..n-1] (n <= NMV_STRIP_MAX; more are cut)
 * to dl (reset to the image size by the caller). In overlay mode the last
 * figure takes figs[0]'s title (it draws the text). Returns 0, or -1 if dl
 * overflowed. */
int nmv_build_filmstrip(nmv_drawlist *dl, nmv_figure *figs, int n, const nmv_strip *s);

#endif
