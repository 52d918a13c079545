/* The only GL caller: one shader program draws every primitive of a draw list
 * as triangles. Lines become quads, discs triangle fans, text quads sampling
 * the glyph atlas. Edges are antialiased analytically: each vertex carries its
 * distance d from the primitive's centre line (or centre) and the half width
 * hw; the fragment shader's coverage is clamp(hw - |d| + 0.5, 0, 1). This is
 * deterministic and costs nothing on llvmpipe, unlike MSAA. */
#include <GLES2/gl2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

/* x, y (px), r, g, b, a, d, hw (px; < 0 = text), u, v */
#define NV 10

static const char *const vs_src =
    "attribute vec2 a_pos;\n"
    "attribute vec4 a_col;\n"
    "attribute vec2 a_aa;\n"
    "attribute vec2 a_uv;\n"
    "uniform vec2 u_size;\n"
    "varying vec4 v_col;\n"
    "varying vec2 v_aa;\n"
    "varying vec2 v_uv;\n"
    "void main() {\n"
    "  v_col = a_col; v_aa = a_aa; v_uv = a_uv;\n"
    "  gl_Position = vec4(2.0 * a_pos.x / u_size.x - 1.0, 1.0 - 2.0 * a_pos.y / u_size.y,"
    " 0.0, 1.0);\n"
    "}\n";

static const char *const fs_src =
    "#ifdef GL_FRAGMENT_PRECISION_HIGH\n"
    "precision highp float;\n"
    "#else\n"
    "precision mediump float;\n"
    "#endif\n"
    "varying vec4 v_col;\n"
    "varying vec2 v_aa;\n"
    "varying vec2 v_uv;\n"
    "uniform sampler2D u_tex;\n"
    "void main() {\n"
    "  float cov = v_aa.y < 0.0 ? texture2D(u_tex, v_uv).a\n"
    "                           : clamp(v_aa.y - abs(v_aa.x) + 0.5, 0.0, 1.0);\n"
    "  gl_FragColor = vec4(v_col.rgb, v_col.a * cov);\n"
    "}\n";

static const char *gl_error_name(GLenum e) {
  switch (e) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown GL error";
  }
}

static int check_gl(const char *what, char *err, size_t errlen) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) return 0;
  if (err) snprintf(err, errlen, "GL %s failed: %s", what, gl_error_name(e));
  return -1;
}

static GLuint compile(GLenum type, const char *src, char *err, size_t errlen) {
  GLuint s = glCreateShader(type);
  GLint ok = 0;
  glShaderSource(s, 1, &src, NULL);
  glCompileShader(s);
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[256] = "";
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    if (err) snprintf(err, errlen, "GL shader compile failed: %s", log);
    glDeleteShader(s);
    return 0;
  }
  return s;
}

int nmr_gl_init(nmr_context *c, char *err, size_t errlen) {
  const char *v = (const char *)glGetString(GL_VENDOR);
  const char *r = (const char *)glGetString(GL_RENDERER);
  snprintf(c->vendor, sizeof c->vendor, "%s", v ? v : "?");
  snprintf(c->renderer, sizeof c->renderer, "%s", r ? r : "?");

  /* program */
  GLuint vs = compile(GL_VERTEX_SHADER, vs_src, err, errlen);
  GLuint fs = vs ? compile(GL_FRAGMENT_SHADER, fs_src, err, errlen) : 0;
  if (!fs) {
    if (vs) glDeleteShader(vs);
    return -1;
  }
  GLint ok = 0;
  c->prog = glCreateProgram();
  glAttachShader(c->prog, vs);
  glAttachShader(c->prog, fs);
  glLinkProgram(c->prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  glGetProgramiv(c->prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    if (err) snprintf(err, errlen, "GL program link failed");
    return -1;
  }
  c->loc_pos = glGetAttribLocation(c->prog, "a_pos");
  c->loc_col = glGetAttribLocation(c->prog, "a_col");
  c->loc_aa = glGetAttribLocation(c->prog, "a_aa");
  c->loc_uv = glGetAttribLocation(c->prog, "a_uv");
  c->loc_size = glGetUniformLocation(c->prog, "u_size");
  c->loc_tex = glGetUniformLocation(c->prog, "u_tex");

  /* vertex buffer and glyph atlas texture (unit 0) */
  glGenBuffers(1, &c->vbo);
  glGenTextures(1, &c->atlas_tex);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, c->atlas_tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, NMR_ATLAS_SIZE, NMR_ATLAS_SIZE, 0, GL_ALPHA,
               GL_UNSIGNED_BYTE, NULL);
  c->atlas_version = (unsigned)-1;
  glGenFramebuffers(1, &c->fbo);
  glGenTextures(1, &c->color_tex);
  return check_gl("init", err, errlen);
}

int nmr_gl_resize(nmr_context *c, int w, int h, char *err, size_t errlen) {
  if (w == c->w && h == c->h) return 0;
  if (w < 1 || h < 1 || w > 8192 || h > 8192) {
    if (err) snprintf(err, errlen, "image size %dx%d outside 1..8192", w, h);
    return -1;
  }
  /* colour attachment: an RGBA8 texture (core GLES2, unlike RGBA8 renderbuffers) */
  glBindTexture(GL_TEXTURE_2D, c->color_tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
  glBindFramebuffer(GL_FRAMEBUFFER, c->fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, c->color_tex, 0);
  glBindTexture(GL_TEXTURE_2D, c->atlas_tex);
  GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (st != GL_FRAMEBUFFER_COMPLETE) {
    if (err) snprintf(err, errlen, "GL framebuffer %dx%d incomplete (0x%x)", w, h, st);
    return -1;
  }
  c->w = w, c->h = h;
  return check_gl("framebuffer", err, errlen);
}

void nmr_gl_fini(nmr_context *c) {
  if (c->prog) glDeleteProgram(c->prog);
  if (c->vbo) glDeleteBuffers(1, &c->vbo);
  if (c->atlas_tex) glDeleteTextures(1, &c->atlas_tex);
  if (c->color_tex) glDeleteTextures(1, &c->color_tex);
  if (c->fbo) glDeleteFramebuffers(1, &c->fbo);
}

/* ---- vertex generation (CPU) ---- */

static int reserve(nmr_context *c, size_t more) {
  if (c->nverts + more <= c->capverts) return 0;
  size_t cap = c->capverts ? c->capverts : 8192;
  while (cap < c->nverts + more) cap *= 2;
  float *v = realloc(c->verts, cap * NV * sizeof *v);
  if (!v) return -1;
  c->verts = v;
  c->capverts = cap;
  return 0;
}

static void vert(nmr_context *c, float x, float y, const float *rgba, float d, float hw, float u,
                 float v) {
  float *p = c->verts + c->nverts++ * NV;
  p[0] = x, p[1] = y;
  p[2] = rgba[0], p[3] = rgba[1], p[4] = rgba[2], p[5] = rgba[3];
  p[6] = d, p[7] = hw, p[8] = u, p[9] = v;
}

static int emit_line(nmr_context *c, const nmv_prim *p) {
  float dx = p->p[1][0] - p->p[0][0], dy = p->p[1][1] - p->p[0][1];
  float len = sqrtf(dx * dx + dy * dy);
  if (!(len > 0.0f)) return 0;
  float hw = 0.5f * p->size, e = hw + 1.0f; /* 1 px fringe for the antialiased edge */
  float nx = -dy / len * e, ny = dx / len * e;
  if (reserve(c, 6)) return -1;
  const float *a = p->p[0], *b = p->p[1];
  vert(c, a[0] + nx, a[1] + ny, p->rgba, e, hw, 0, 0);
  vert(c, a[0] - nx, a[1] - ny, p->rgba, -e, hw, 0, 0);
  vert(c, b[0] + nx, b[1] + ny, p->rgba, e, hw, 0, 0);
  vert(c, b[0] + nx, b[1] + ny, p->rgba, e, hw, 0, 0);
  vert(c, a[0] - nx, a[1] - ny, p->rgba, -e, hw, 0, 0);
  vert(c, b[0] - nx, b[1] - ny, p->rgba, -e, hw, 0, 0);
  return 0;
}

static int emit_circle(nmr_context *c, const nmv_prim *p) {
  float r = p->size, e = r + 1.0f;
  if (!(r > 0.0f)) return 0;
  /* enough sides that the chord sags < 0.25 px */
  /* clamped as a double: a huge r makes acos(1) = 0 and the count infinite,
   * and an infinite double cast to int is undefined */
  double sides = ceil(M_PI / acos(1.0 - 0.25 / e));
  int n = !(sides >= 8.0) ? 8 : sides > 96.0 ? 96 : (int)sides;
  if (reserve(c, (size_t)n * 3)) return -1;
  float cx = p->p[0][0], cy = p->p[0][1];
  for (int i = 0; i < n; i++) {
    double a0 = 2.0 * M_PI * i / n, a1 = 2.0 * M_PI * (i + 1) / n;
    vert(c, cx, cy, p->rgba, 0, r, 0, 0);
    vert(c, cx + e * (float)cos(a0), cy + e * (float)sin(a0), p->rgba, e, r, 0, 0);
    vert(c, cx + e * (float)cos(a1), cy + e * (float)sin(a1), p->rgba, e, r, 0, 0);
  }
  return 0;
}

static int emit_tri(nmr_context *c, const nmv_prim *p) {
  if (reserve(c, 3)) return -1;
  for (int i = 0; i < 3; i++) vert(c, p->p[i][0], p->p[i][1], p->rgba, 0, 1e4f, 0, 0);
  return 0;
}

static void load_font(nmr_context *c) {
  const char *path = getenv("NMS_FONT");
  if (!path || !*path) path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  c->text_tried = 1;
  c->text = nmr_text_open(path, c->text_error, sizeof c->text_error);
  if (!c->text) fprintf(stderr, "nms: %s; text will not be drawn\n", c->text_error);
}

int nmr_set_font(nmr_context *c, const char *path, char *err, size_t errlen) {
  nmr_text *t = nmr_text_open(path, err, errlen);
  if (!t) return -1;
  nmr_text_close(c->text);
  c->text = t;
  c->text_tried = 1;
  c->atlas_version = (unsigned)-1;
  return 0;
}

static int emit_text(nmr_context *c, const nmv_prim *p) {
  nmr_glyph_quad q[NMV_TEXT_LEN];
  if (!c->text_tried) load_font(c);
  if (!c->text) return 0;
  int n =
      nmr_text_layout(c->text, p->text, p->size, p->p[0][0], p->p[0][1], p->align, q, NMV_TEXT_LEN);
  if (reserve(c, (size_t)n * 6)) return -1;
  for (int i = 0; i < n; i++) {
    const nmr_glyph_quad *g = &q[i];
    vert(c, g->x0, g->y0, p->rgba, 0, -1, g->u0, g->v0);
    vert(c, g->x1, g->y0, p->rgba, 0, -1, g->u1, g->v0);
    vert(c, g->x0, g->y1, p->rgba, 0, -1, g->u0, g->v1);
    vert(c, g->x1, g->y0, p->rgba, 0, -1, g->u1, g->v0);
    vert(c, g->x1, g->y1, p->rgba, 0, -1, g->u1, g->v1);
    vert(c, g->x0, g->y1, p->rgba, 0, -1, g->u0, g->v1);
  }
  return 0;
}

/* the vertices of a primitive, by its type (drawlist.h nmv_prim_type) */
static int (*const EMIT[])(nmr_context *, const nmv_prim *) = {
    [NMV_PRIM_LINE] = emit_line,
    [NMV_PRIM_CIRCLE] = emit_circle,
    [NMV_PRIM_TRI] = emit_tri,
    [NMV_PRIM_TEXT] = emit_text,
};

/* ---- drawing ---- */

static void set_scissor(const nmr_context *c, const nmv_rect *r) {
  glScissor(r->x, c->h - (r->y + r->h), r->w, r->h); /* GL's y goes up */
}

int nmr_draw(nmr_context *c, const nmv_drawlist *dl, char *err, size_t errlen) {
  char why[160] = "";
  if (nmr_gl_resize(c, dl->width, dl->height, why, sizeof why)) {
    if (err) snprintf(err, errlen, "render: %s", why);
    return -1;
  }

  /* 1. vertices for every primitive; a batch ends where the clip changes */
  size_t start[NMV_MAX_CLIPS * 4];
  int clip[NMV_MAX_CLIPS * 4], nb = 0, cur = -1;
  c->nverts = 0;
  for (int i = 0; i < dl->nprims; i++) {
    const nmv_prim *p = &dl->prims[i];
    if (p->clip != cur && nb < (int)(sizeof clip / sizeof clip[0])) {
      start[nb] = c->nverts;
      clip[nb++] = cur = p->clip;
    }
    int rc = (unsigned)p->type < sizeof EMIT / sizeof EMIT[0] ? EMIT[p->type](c, p) : 0;
    if (rc) {
      if (err) snprintf(err, errlen, "render: out of memory for %zu vertices", c->nverts);
      return -1;
    }
  }

  /* 2. state, atlas upload if glyphs were added, clear */
  glBindFramebuffer(GL_FRAMEBUFFER, c->fbo);
  glViewport(0, 0, c->w, c->h);
  glUseProgram(c->prog);
  glUniform2f(c->loc_size, (float)c->w, (float)c->h);
  glUniform1i(c->loc_tex, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, c->atlas_tex);
  if (c->text) {
    unsigned version;
    const unsigned char *atlas = nmr_text_atlas(c->text, &version);
    if (version != c->atlas_version) {
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, NMR_ATLAS_SIZE, NMR_ATLAS_SIZE, GL_ALPHA,
                      GL_UNSIGNED_BYTE, atlas);
      c->atlas_version = version;
    }
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(dl->background[0], dl->background[1], dl->background[2], dl->background[3]);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);

  /* 3. one upload, one draw call per batch */
  glBindBuffer(GL_ARRAY_BUFFER, c->vbo);
  glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(c->nverts * NV * sizeof(float)), c->verts,
               GL_STREAM_DRAW);
  const GLsizei stride = NV * sizeof(float);
  glEnableVertexAttribArray((GLuint)c->loc_pos);
  glEnableVertexAttribArray((GLuint)c->loc_col);
  glEnableVertexAttribArray((GLuint)c->loc_aa);
  glEnableVertexAttribArray((GLuint)c->loc_uv);
  glVertexAttribPointer((GLuint)c->loc_pos, 2, GL_FLOAT, GL_FALSE, stride, (void *)0);
  glVertexAttribPointer((GLuint)c->loc_col, 4, GL_FLOAT, GL_FALSE, stride,
                        (void *)(2 * sizeof(float)));
  glVertexAttribPointer((GLuint)c->loc_aa, 2, GL_FLOAT, GL_FALSE, stride,
                        (void *)(6 * sizeof(float)));
  glVertexAttribPointer((GLuint)c->loc_uv, 2, GL_FLOAT, GL_FALSE, stride,
                        (void *)(8 * sizeof(float)));
  for (int b = 0; b < nb; b++) {
    size_t end = b + 1 < nb ? start[b + 1] : c->nverts;
    int k = clip[b] < dl->nclips ? clip[b] : 0;
    set_scissor(c, &dl->clips[k]);
    if (end > start[b]) glDrawArrays(GL_TRIANGLES, (GLint)start[b], (GLsizei)(end - start[b]));
  }
  glDisable(GL_SCISSOR_TEST);
  if (check_gl("draw", why, sizeof why)) {
    if (err) snprintf(err, errlen, "render: %s", why);
    return -1;
  }
  return 0;
}

int nmr_read_pixels(nmr_context *c, unsigned char *rgba, char *err, size_t errlen) {
  char why[160];
  size_t row = (size_t)c->w * 4;
  glBindFramebuffer(GL_FRAMEBUFFER, c->fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, c->w, c->h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  if (check_gl("glReadPixels", why, sizeof why)) {
    if (err) snprintf(err, errlen, "render: %s", why);
    return -1;
  }
  /* GL returns the bottom row first; swap rows in place so row 0 is the top */
  for (int y = 0; y < c->h / 2; y++) {
    unsigned char *a = rgba + (size_t)y * row, *b = rgba + (size_t)(c->h - 1 - y) * row;
    for (size_t i = 0; i < row; i++) {
      unsigned char t = a[i];
      a[i] = b[i];
      b[i] = t;
    }
  }
  return 0;
}

int nmr_resize(nmr_context *c, int w, int h, char *err, size_t errlen) {
  char why[160];
  if (nmr_gl_resize(c, w, h, why, sizeof why)) {
    if (err) snprintf(err, errlen, "render: %s", why);
    return -1;
  }
  return 0;
}
