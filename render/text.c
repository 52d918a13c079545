/* Text through FreeType: ASCII glyphs of each pixel size are rasterised once
 * into a shelf-packed alpha atlas; layout returns pixel-aligned quads. No GL
 * here: gl.c uploads the atlas when its version changes. */
#include <ft2build.h>
#include FT_FREETYPE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

#define FIRST 32
#define LAST 126
#define NGLYPH (LAST - FIRST + 1)
#define MAX_SIZES 8

typedef struct glyph {
  short x, y, w, h;     /* atlas rectangle */
  short left, top, adv; /* bearing and advance, px */
} glyph;

typedef struct size_set {
  int px; /* pixel height, 0 = free slot */
  int ok; /* 1 if every glyph fitted */
  glyph g[NGLYPH];
} size_set;

struct nmr_text {
  FT_Library lib;
  FT_Face face;
  size_set sizes[MAX_SIZES];
  int shelf_x, shelf_y, shelf_h; /* packing cursor */
  unsigned version;
  unsigned char atlas[NMR_ATLAS_SIZE * NMR_ATLAS_SIZE];
};

nmr_text *nmr_text_open(const char *path, char *err, size_t errlen) {
  nmr_text *t = calloc(1, sizeof *t);
  FT_Error e;
  if (!t) {
    if (err) snprintf(err, errlen, "text: out of memory");
    return NULL;
  }
  if ((e = FT_Init_FreeType(&t->lib))) {
    if (err) snprintf(err, errlen, "text: FT_Init_FreeType failed (FreeType error %d)", e);
    free(t);
    return NULL;
  }
  if ((e = FT_New_Face(t->lib, path, 0, &t->face))) {
    if (err) snprintf(err, errlen, "text: cannot load font %s (FreeType error %d)", path, e);
    FT_Done_FreeType(t->lib);
    free(t);
    return NULL;
  }
  t->shelf_x = t->shelf_y = 1;
  return t;
}

void nmr_text_close(nmr_text *t) {
  if (!t) return;
  FT_Done_Face(t->face);
  FT_Done_FreeType(t->lib);
  free(t);
}

const unsigned char *nmr_text_atlas(const nmr_text *t, unsigned *version) {
  *version = t->version;
  return t->atlas;
}

/* rasterise the ASCII set at px pixels into the atlas, shelf by shelf */
static size_set *rasterise(nmr_text *t, int px) {
  size_set *s = NULL;
  for (int i = 0; i < MAX_SIZES; i++)
    if (t->sizes[i].px == 0) {
      s = &t->sizes[i];
      break;
    }
  if (!s || FT_Set_Pixel_Sizes(t->face, 0, (FT_UInt)px)) return NULL;
  s->px = px;
  s->ok = 1;
  for (int c = FIRST; c <= LAST; c++) {
    glyph *g = &s->g[c - FIRST];
    if (FT_Load_Char(t->face, (FT_ULong)c, FT_LOAD_RENDER)) continue;
    FT_GlyphSlot slot = t->face->glyph;
    const FT_Bitmap *bm = &slot->bitmap;
    int w = (int)bm->width, h = (int)bm->rows;
    g->left = (short)slot->bitmap_left;
    g->top = (short)slot->bitmap_top;
    g->adv = (short)((slot->advance.x + 32) >> 6);
    if (w == 0 || h == 0) continue;
    if (t->shelf_x + w + 1 > NMR_ATLAS_SIZE) { /* next shelf */
      t->shelf_x = 1;
      t->shelf_y += t->shelf_h + 1;
      t->shelf_h = 0;
    }
    if (t->shelf_y + h + 1 > NMR_ATLAS_SIZE) { /* atlas full: glyph dropped */
      s->ok = 0;
      continue;
    }
    for (int y = 0; y < h; y++)
      memcpy(&t->atlas[(t->shelf_y + y) * NMR_ATLAS_SIZE + t->shelf_x], bm->buffer + y * bm->pitch,
             (size_t)w);
    g->x = (short)t->shelf_x, g->y = (short)t->shelf_y, g->w = (short)w, g->h = (short)h;
    t->shelf_x += w + 1;
    if (h > t->shelf_h) t->shelf_h = h;
  }
  t->version++;
  return s;
}

int nmr_text_layout(nmr_text *t, const char *str, float size, float x, float y, int align,
                    nmr_glyph_quad *q, int maxq) {
  int px = (int)lroundf(size);
  if (px < 4) px = 4;
  if (px > 96) px = 96;
  size_set *s = NULL;
  for (int i = 0; i < MAX_SIZES && !s; i++)
    if (t->sizes[i].px == px) s = &t->sizes[i];
  if (!s && !(s = rasterise(t, px))) return 0;

  /* width for right or centre alignment */
  int width = 0;
  for (const char *p = str; *p; p++)
    if (*p >= FIRST && *p <= LAST) width += s->g[*p - FIRST].adv;
  long pen = lroundf(x), base = lroundf(y);
  if (align == NMV_ALIGN_RIGHT)
    pen -= width;
  else if (align == NMV_ALIGN_CENTRE)
    pen -= width / 2;

  int n = 0;
  const float inv = 1.0f / NMR_ATLAS_SIZE;
  for (const char *p = str; *p && n < maxq; p++) {
    if (*p < FIRST || *p > LAST) continue;
    const glyph *g = &s->g[*p - FIRST];
    if (g->w > 0) {
      nmr_glyph_quad *o = &q[n++];
      o->x0 = (float)(pen + g->left), o->y0 = (float)(base - g->top);
      o->x1 = o->x0 + g->w, o->y1 = o->y0 + g->h;
      o->u0 = g->x * inv, o->v0 = g->y * inv;
      o->u1 = (g->x + g->w) * inv, o->v1 = (g->y + g->h) * inv;
    }
    pen += g->adv;
  }
  return n;
}
