/* Render's outputs as files and its benchmark: the part of rendering that
 * needs the system layer (the checked writer, mkdir -p, the clock), kept out
 * of render/ so that render/ depends on nothing of the engine. */
#ifndef NMS_RENDER_IO_H
#define NMS_RENDER_IO_H

#include <stddef.h>

/* Writes an 8-bit RGBA PNG (rows top first, stride w*4): encoded in memory
 * (nmr_encode_png), then the checked writer (engine/sys/outfile.h: a
 * temporary name beside path, renamed onto it), so a failed or interrupted
 * write never leaves a half-written PNG under path. No fsync: frames are
 * scratch files. Returns 0, or -1 with the reason in err. */
int nms_write_png(const char *path, const unsigned char *rgba, int w, int h, char *err,
                  size_t errlen);

/* nmr_compare_images, and if any pixel differs and dir is not NULL, writes
 * dir/<name>_expected.png, _actual.png and _diff.png, creating dir. Returns
 * the number of differing pixels. */
long nms_compare_images(const unsigned char *expected, const unsigned char *actual, int w, int h,
                        int tol, const char *dir, const char *name);

/* Renders the example figure (nmv_figure_example) `frames` times at w x h,
 * each time rebuilding the draw list, drawing and reading the pixels back, and
 * returns frames per second of wall-clock time. PNG encoding is excluded.
 * Opens and closes its own context; returns -1 if EGL cannot open (reason on
 * stderr). */
double nms_render_bench_fps(int w, int h, int frames);

#endif
