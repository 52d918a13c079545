/* nmr_: the GL side of rendering. An off-screen EGL + OpenGL ES 2 context
 * (egl.c), the one GL backend that draws an nmv_drawlist (gl.c), FreeType text
 * (text.c) and PNG files through libpng (png.c).
 *
 * Errors: functions that can fail take (char *err, size_t errlen) and write a
 * one-line reason there (err may be NULL); they return NULL or -1. */
#ifndef NMS_RENDER_RENDER_H
#define NMS_RENDER_RENDER_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "drawlist.h"

typedef struct nmr_context nmr_context;

/* Opens a headless EGL display (Mesa surfaceless when listed in the client
 * extensions, else EGL_EXT_platform_device, else the default display), an
 * OpenGL ES 2 context made current on this thread with no surface, and an
 * RGBA8 framebuffer object of w x h pixels (1..8192). No multisampling: edges
 * are antialiased in the shader, which is exact and deterministic on llvmpipe.
 * The caller owns the result and frees it with nmr_close. NULL on failure,
 * with eglGetError()'s name in err. */
nmr_context *nmr_open(int w, int h, char *err, size_t errlen);
void nmr_close(nmr_context *ctx);

/* Reallocates the framebuffer at a new size (no-op if unchanged). */
int nmr_resize(nmr_context *ctx, int w, int h, char *err, size_t errlen);
int nmr_width(const nmr_context *ctx);
int nmr_height(const nmr_context *ctx);

/* Strings owned by ctx, valid until nmr_close: GL_VENDOR, GL_RENDERER and the
 * EGL platform used ("surfaceless", "device", "default"). */
const char *nmr_vendor(const nmr_context *ctx);
const char *nmr_renderer(const nmr_context *ctx);
const char *nmr_platform(const nmr_context *ctx);
/* Prints "render: <renderer> (<vendor>), EGL platform <p>" once per context. */
void nmr_log_info(nmr_context *ctx, FILE *out);

/* Font for text items; default $NMS_FONT, else
 * /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf. A font that fails to load
 * makes text items draw nothing (reported once on stderr), not fail. */
int nmr_set_font(nmr_context *ctx, const char *path, char *err, size_t errlen);

/* Draws dl (resizing the framebuffer to dl's size if needed). */
int nmr_draw(nmr_context *ctx, const nmv_drawlist *dl, char *err, size_t errlen);

/* Reads the framebuffer into rgba (caller-owned, width*height*4 bytes), top
 * row first: glReadPixels with GL_PACK_ALIGNMENT 1, then an explicit flip. */
int nmr_read_pixels(nmr_context *ctx, unsigned char *rgba, char *err, size_t errlen);

/* Writes an 8-bit RGBA PNG (rows top first, stride w*4): encoded in memory,
 * then the checked writer (engine/sys/outfile.h: a temporary name beside
 * path, renamed onto it), so a failed or interrupted write never leaves a
 * half-written PNG under path. No fsync: frames are scratch files. */
int nmr_write_png(const char *path, const unsigned char *rgba, int w, int h, char *err,
                  size_t errlen);
/* Reads a PNG as 8-bit RGBA into *rgba (malloc'd, caller frees). */
int nmr_read_png(const char *path, unsigned char **rgba, int *w, int *h, char *err, size_t errlen);

/* 64-bit FNV-1a of n bytes, and as 16 lowercase hex digits (hex[17]). */
uint64_t nmr_hash_bytes(const unsigned char *p, size_t n);
void nmr_hash_hex(const unsigned char *p, size_t n, char hex[17]);

/* Compares two w x h RGBA images channel by channel with tolerance tol (0 =
 * exact). Returns the number of differing pixels. If any differ and dir is not
 * NULL, writes dir/<name>_expected.png, _actual.png and _diff.png (red where
 * they differ, the expected image faded elsewhere), creating dir. */
long nmr_compare_images(const unsigned char *expected, const unsigned char *actual, int w, int h,
                        int tol, const char *dir, const char *name);

/* Renders the example figure (nmv_figure_example) `frames` times at w x h,
 * each time rebuilding the draw list, drawing and reading the pixels back, and
 * returns frames per second of wall-clock time. PNG encoding is excluded.
 * Opens and closes its own context; returns -1 if EGL cannot open (reason on
 * stderr). */
double nmr_bench_fps(int w, int h, int frames);

#endif
