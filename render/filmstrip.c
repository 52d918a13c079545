/* Filmstrip layout and draw list (see filmstrip.h). */
#include "filmstrip.h"

/* bounding box of segment ends of figures f[0..n-1], figure i shifted by
 * i * spread; the y range always holds 0 (the ground) */
static void bbox(const nmv_figure *f, int n, double spread, double lo[2], double hi[2]) {
  lo[0] = lo[1] = 1e30, hi[0] = hi[1] = -1e30;
  for (int i = 0; i < n; i++)
    for (int s = 0; s < f[i].nsegments; s++)
      for (int e = 0; e < 2; e++) {
        const double *p = e ? f[i].segments[s].b : f[i].segments[s].a;
        double x = p[0] + i * spread;
        if (x < lo[0]) lo[0] = x;
        if (x > hi[0]) hi[0] = x;
        if (p[1] < lo[1]) lo[1] = p[1];
        if (p[1] > hi[1]) hi[1] = p[1];
      }
  if (lo[0] > hi[0]) lo[0] = lo[1] = 0, hi[0] = hi[1] = 1;
  if (lo[1] > 0) lo[1] = 0; /* keep the ground in view */
}

/* a view of one figure with the strip's fixed camera settings */
static nmv_view base_view(const nmv_strip *s, const nmv_figure *f) {
  nmv_view v = nmv_default_view();
  v.use_figure_camera = 0;
  v.camera = f->camera;
  if (s->has_center) v.camera.center[0] = s->center[0], v.camera.center[1] = s->center[1];
  if (s->scale > 0) v.camera.m_per_height = s->scale;
  v.draw_legend = s->draw_legend;
  return v;
}

void nmv_filmstrip_layout(const nmv_figure *figs, int n, int w, int h, const nmv_strip *s,
                          nmv_view *views, nmv_view *title) {
  double lo[2], hi[2];
  bbox(figs, n, s->side ? 0.0 : s->spread, lo, hi);
  /* the title band's view: text only (its camera shows nothing) */
  nmv_figure none;
  nmv_figure_clear(&none);
  *title = base_view(s, &none);
  title->draw_ground = 0;
  title->draw_text = NMV_TEXT_TITLE;
  title->rect = (nmv_rect){0, 0, w, 0};
  int band = 0;
  double side_mh = 0;
  if (s->side) {
    if (figs[0].title[0]) band = h / 14 > 18 ? h / 14 : 18;
    title->rect.h = band;
    double wmax = 0;
    for (int i = 0; i < n; i++) {
      double flo[2], fhi[2];
      bbox(&figs[i], 1, 0.0, flo, fhi);
      if (fhi[0] - flo[0] > wmax) wmax = fhi[0] - flo[0];
    }
    double pw = (double)w / n, ph = (double)(h - band);
    double mh = (hi[1] - lo[1]) * 1.15 + 0.1, mw = (wmax * 1.15 + 0.1) * ph / pw;
    side_mh = mh > mw ? mh : mw;
  }
  for (int i = 0; i < n; i++) {
    nmv_view v = base_view(s, &figs[i]);
    v.draw_muscles = s->draw_muscles, v.draw_grf = s->draw_grf;
    if (s->side) {
      /* panel i: its own camera x (the figure's centre), shared scale */
      int x0 = (int)((long)w * i / n), x1 = (int)((long)w * (i + 1) / n);
      v.rect = (nmv_rect){x0, band, x1 - x0, h - band};
      if (!(s->scale > 0)) v.camera.m_per_height = side_mh;
      if (!s->has_center) {
        double flo[2], fhi[2];
        bbox(&figs[i], 1, 0.0, flo, fhi);
        v.camera.center[0] = 0.5 * (flo[0] + fhi[0]);
        v.camera.center[1] = 0.5 * (lo[1] + hi[1]);
      }
      v.draw_text = NMV_TEXT_CLOCK;
    } else {
      /* one view over all figures; earlier ones paler, ground and text once */
      if (!(s->scale > 0)) {
        double mh = (hi[1] - lo[1]) * 1.15 + 0.1, mw = ((hi[0] - lo[0]) * 1.1 + 0.3) * h / w;
        v.camera.m_per_height = mh > mw ? mh : mw;
      }
      if (!s->has_center) {
        v.camera.center[0] = 0.5 * (lo[0] + hi[0]);
        v.camera.center[1] = 0.5 * (lo[1] + hi[1]);
      }
      v.camera.center[0] -= i * s->spread;
      v.draw_ground = i == 0;
      v.draw_text = i == n - 1 ? NMV_TEXT_TITLE : 0;
      v.tint = n > 1 ? 0.65f * (float)(n - 1 - i) / (float)(n - 1) : 0.0f;
    }
    views[i] = v;
  }
}

int nmv_build_filmstrip(nmv_drawlist *dl, nmv_figure *figs, int n, const nmv_strip *s) {
  nmv_view views[NMV_STRIP_MAX], title;
  int rc = 0;
  if (n < 1) return 0;
  if (n > NMV_STRIP_MAX) n = NMV_STRIP_MAX;
  nmv_filmstrip_layout(figs, n, dl->width, dl->height, s, views, &title);
  if (title.rect.h > 0) {
    static nmv_figure title_fig; /* text only */
    nmv_figure_clear(&title_fig);
    nmv_figure_set_title(&title_fig, figs[0].title);
    if (nmv_build(dl, &title_fig, &title)) rc = -1;
  }
  for (int i = 0; i < n; i++) {
    if (!s->side && i == n - 1) nmv_figure_set_title(&figs[i], figs[0].title);
    if (nmv_build(dl, &figs[i], &views[i])) rc = -1;
  }
  return rc;
}
