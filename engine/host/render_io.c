/* Render's outputs as files, and its benchmark (render_io.h). */
#include "render_io.h"

#include <stdio.h>
#include <stdlib.h>

#include "drawlist.h"
#include "figure.h"
#include "outfile.h"
#include "render.h"
#include "sys.h"

int nms_write_png(const char *path, const unsigned char *rgba, int w, int h, char *err,
                  size_t errlen) {
  char dummy[512], why[256];
  if (!err) err = dummy, errlen = sizeof dummy;
  unsigned char *mem = NULL;
  size_t size = 0;
  if (nmr_encode_png(rgba, w, h, &mem, &size, why, sizeof why)) {
    snprintf(err, errlen, "png: cannot encode %s: %s", path, why);
    return -1;
  }
  int r = nms_write_file_sync(path, (const char *)mem, size, 0, err, errlen);
  free(mem);
  return r;
}

long nms_compare_images(const unsigned char *e, const unsigned char *a, int w, int h, int tol,
                        const char *dir, const char *name) {
  unsigned char *diff = dir ? malloc((size_t)w * h * 4) : NULL;
  long bad = nmr_compare_images(e, a, w, h, tol, diff);
  if (bad && dir && diff && nms_mkdirs(dir, NULL, 0) == 0) {
    char p[4096];
    snprintf(p, sizeof p, "%s/%s_expected.png", dir, name);
    nms_write_png(p, e, w, h, NULL, 0);
    snprintf(p, sizeof p, "%s/%s_actual.png", dir, name);
    nms_write_png(p, a, w, h, NULL, 0);
    snprintf(p, sizeof p, "%s/%s_diff.png", dir, name);
    nms_write_png(p, diff, w, h, NULL, 0);
  }
  free(diff);
  return bad;
}

double nms_render_bench_fps(int w, int h, int frames) {
  char err[256];
  nmr_context *ctx = nmr_open(w, h, err, sizeof err);
  if (!ctx) {
    fprintf(stderr, "nms_render_bench_fps: %s\n", err);
    return -1.0;
  }
  nmv_figure fig;
  nmv_drawlist *dl = malloc(sizeof *dl);
  unsigned char *px = malloc((size_t)w * h * 4);
  double fps = -1.0;
  if (!dl || !px) goto done;
  nmv_figure_example(&fig);
  nmv_view view = nmv_default_view();

  /* one warm-up frame (shader compile, glyph atlas), then the timed loop;
   * each frame moves the figure a little so nothing can be cached */
  for (int i = -1; i < frames; i++) {
    if (i == 0) fps = nms_now_s();
    fig.time = 1.5 + 0.01 * i;
    fig.belt_phase = 0.42 + 0.013 * i;
    nmv_drawlist_reset(dl, w, h);
    nmv_build(dl, &fig, &view);
    if (nmr_draw(ctx, dl, err, sizeof err) || nmr_read_pixels(ctx, px, err, sizeof err)) {
      fprintf(stderr, "nms_render_bench_fps: %s\n", err);
      fps = -1.0;
      goto done;
    }
  }
  fps = frames > 0 ? frames / (nms_now_s() - fps) : 0.0;
done:
  free(px);
  free(dl);
  nmr_close(ctx);
  return fps;
}
