/* PNG encoding and decoding through libpng's simplified API, image hashes
 * and comparison. Files are written by the layer above (engine/host/render_io.c),
 * which owns the checked writer: render/ needs nothing of the engine. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

int nmr_encode_png(const unsigned char *rgba, int w, int h, unsigned char **out, size_t *outlen,
                   char *err, size_t errlen) {
  png_image img;
  char dummy[512];
  if (!err) err = dummy, errlen = sizeof dummy;
  *out = NULL;
  *outlen = 0;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = (png_uint_32)w;
  img.height = (png_uint_32)h;
  img.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&img, NULL, &size, 0, rgba, w * 4, NULL)) {
    snprintf(err, errlen, "%s", img.message);
    png_image_free(&img);
    return -1;
  }
  unsigned char *mem = malloc(size ? size : 1);
  if (!mem || !png_image_write_to_memory(&img, mem, &size, 0, rgba, w * 4, NULL)) {
    snprintf(err, errlen, "%s", mem ? img.message : "out of memory");
    free(mem);
    png_image_free(&img);
    return -1;
  }
  *out = mem;
  *outlen = size;
  return 0;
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
                        unsigned char *diff) {
  size_t n = (size_t)w * h;
  long bad = 0;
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
  return bad;
}
