/* PNG files through libpng's simplified API, image hashes and comparison,
 * and the render benchmark. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "outfile.h"
#include "render.h"
#include "sys.h"

/* encoded in memory, then the checked writer (engine/sys/outfile.h); frames are
 * scratch files for a video: no fsync */
int nmr_write_png(const char *path, const unsigned char *rgba, int w, int h, char *err,
                  size_t errlen) {
  png_image img;
  char dummy[512];
  if (!err) err = dummy, errlen = sizeof dummy;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = (png_uint_32)w;
  img.height = (png_uint_32)h;
  img.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&img, NULL, &size, 0, rgba, w * 4, NULL)) {
    snprintf(err, errlen, "png: cannot encode %s: %s", path, img.message);
    png_image_free(&img);
    return -1;
  }
  unsigned char *mem = malloc(size ? size : 1);
  if (!mem || !png_image_write_to_memory(&img, mem, &size, 0, rgba, w * 4, NULL)) {
    snprintf(err, errlen, "png: cannot encode %s: %s", path, mem ? img.message : "out of memory");
    free(mem);
    png_image_free(&img);
    return -1;
  }
  int r = nms_write_file_sync(path, (const char *)mem, size, 0, err, errlen);
  free(mem);
  return r;
}

int nmr_read_png(const char *path, unsigned char **rgba, int *w, int *h, char *err, size_t errlen) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  *rgba = NULL;
  if (!png_image_begin_read_from_file(&img, path)) {
    if (err) snprintf(err, errlen, "png: cannot read %s: %s", path, img.message);
    return -1;
  }
  img.format = PNG_FORMAT_RGBA;
  unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
  if (!buf || !png_image_finish_read(&img, NULL, buf, 0, NULL)) {
    if (err)
      snprintf(err, errlen, "png: cannot decode %s: %s", path, buf ? img.message : "out of memory");
    free(buf);
    png_image_free(&img);
    return -1;
  }
  *rgba = buf;
  *w = (int)img.width;
  *h = (int)img.height;
  return 0;
}

uint64_t nmr_hash_bytes(const unsigned char *p, size_t n) {
  uint64_t h = 1469598103934665603ull; /* FNV-1a 64 */
  for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void nmr_hash_hex(const unsigned char *p, size_t n, char hex[17]) {
  snprintf(hex, 17, "%016llx", (unsigned long long)nmr_hash_bytes(p, n));
}

long nmr_compare_images(const unsigned char *e, const unsigned char *a, int w, int h, int tol,
                        const char *dir, const char *name) {
  size_t n = (size_t)w * h;
  long bad = 0;
  unsigned char *diff = dir ? malloc(n * 4) : NULL;
  for (size_t i = 0; i < n; i++) {
    int differs = 0;
    for (int c = 0; c < 4; c++) {
      int d = e[4 * i + c] - a[4 * i + c];
      if (d > tol || d < -tol) differs = 1;
    }
    bad += differs;
    if (diff) { /* red where they differ, a faded copy of the expected image elsewhere */
      for (int c = 0; c < 3; c++)
        diff[4 * i + c] = differs ? (c == 0 ? 255 : 0) : (unsigned char)(192 + e[4 * i + c] / 4);
      diff[4 * i + 3] = 255;
    }
  }
  if (bad && dir && diff && nms_mkdirs(dir, NULL, 0) == 0) {
    char p[4096];
    snprintf(p, sizeof p, "%s/%s_expected.png", dir, name);
    nmr_write_png(p, e, w, h, NULL, 0);
    snprintf(p, sizeof p, "%s/%s_actual.png", dir, name);
    nmr_write_png(p, a, w, h, NULL, 0);
    snprintf(p, sizeof p, "%s/%s_diff.png", dir, name);
    nmr_write_png(p, diff, w, h, NULL, 0);
  }
  free(diff);
  return bad;
}

double nmr_bench_fps(int w, int h, int frames) {
  char err[256];
  nmr_context *ctx = nmr_open(w, h, err, sizeof err);
  if (!ctx) {
    fprintf(stderr, "nmr_bench_fps: %s\n", err);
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
      fprintf(stderr, "nmr_bench_fps: %s\n", err);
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
