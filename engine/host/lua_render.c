/* nms.render: figure PNGs, filmstrips, draw lists and hashes. It reads
 * figures only (render/figure.h) and knows nothing of the sim: the host adds
 * snapshot(sim, path [, opts]) to the table (engine/host/lua_sim_figure.c,
 * the sim's figure through nms_render_figure_png).
 *
 *   figure_png(fig, path [, opts])      PNG of a figure table -> path, hash
 *   filmstrip(figs, path [, opts])      overlaid or side-by-side figures -> path, hash
 *   drawlist(fig [, opts])              the null-backend draw list as a table
 *   render_hash(fig [, opts])           hex hash of the rendered RGBA pixels
 *   pixels_hash(path)                   hex hash of a PNG's RGBA pixels, w, h
 *   info()                              {vendor=, renderer=, platform=}
 *   bench_fps([w, h, frames])           nms_render_bench_fps (PNG encoding excluded)
 *   mkdirs(path)                        mkdir -p
 *
 * opts: width (640), height (480), follow (true: camera on the figure's
 * camera centre; false: x fixed at 0), center {x, y} (fixed camera), scale
 * (m per image height), title (overrides the figure's), font (path).
 * filmstrip opts add mode ("overlay"|"side"), spread (m, overlay: shift figure
 * i by i*spread), muscles (false), grf (false), legend (one key at the
 * bottom), rows (row labels, one configuration a row). */
#include "lua_render.h"

#include <lauxlib.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fields.h"
#include "lua_host.h"
#include "render.h"
#include "filmstrip.h"
#include "render_io.h"
#include "sys.h"

/* The metatable name and the registry slot holding the one state must differ:
 * luaL_newmetatable stores the metatable in the registry under its name, and
 * overwriting that slot with the userdata made luaL_checkudata in __gc fail,
 * so the context (EGL, FreeType, buffers) was never released. */
#define STATE_MT "nms.render.state_mt"
#define STATE_KEY "nms.render.state"
#define MAX_STRIP NMV_STRIP_MAX

/* the per-Lua-state renderer, a userdata in the registry */
typedef struct render_state {
  nmr_context *ctx;
  unsigned char *px;
  size_t pxcap;
  nmv_drawlist dl;
  nmv_figure figs[2]; /* scratch: [0] current, [1] spare */
} render_state;

static int state_gc(lua_State *L) {
  render_state *st = luaL_checkudata(L, 1, STATE_MT);
  nmr_close(st->ctx);
  st->ctx = NULL;
  free(st->px);
  st->px = NULL;
  return 0;
}

static render_state *get_state(lua_State *L) {
  render_state *st;
  if (lua_getfield(L, LUA_REGISTRYINDEX, STATE_KEY) == LUA_TUSERDATA) { /* [st] */
    st = lua_touserdata(L, -1);
    lua_pop(L, 1); /* [] */
    return st;
  }
  lua_pop(L, 1);
  st = lua_newuserdatauv(L, sizeof *st, 0); /* [st] */
  memset(st, 0, sizeof *st);
  if (luaL_newmetatable(L, STATE_MT)) { /* [st, mt] */
    lua_pushcfunction(L, state_gc);
    lua_setfield(L, -2, "__gc");
  }
  lua_setmetatable(L, -2);                       /* [st] */
  lua_setfield(L, LUA_REGISTRYINDEX, STATE_KEY); /* [] */
  return st;
}

/* the context at w x h, opened on first use */
static nmr_context *get_ctx(lua_State *L, render_state *st, int w, int h) {
  char err[512];
  if (!st->ctx) {
    st->ctx = nmr_open(w, h, err, sizeof err);
    if (!st->ctx) luaL_error(L, "%s", err);
  } else if (nmr_resize(st->ctx, w, h, err, sizeof err)) {
    luaL_error(L, "%s", err);
  }
  return st->ctx;
}

/* ---- figure tables ---- */

static double opt_num(lua_State *L, int t, const char *key, double def, const char *where) {
  double v = def;
  int ty = lua_getfield(L, t, key);
  if (ty == LUA_TNUMBER)
    v = lua_tonumber(L, -1);
  else if (ty == LUA_TBOOLEAN)
    v = lua_toboolean(L, -1);
  else if (ty != LUA_TNIL)
    luaL_error(L, "%s.%s: expected a number, got %s", where, key, luaL_typename(L, -1));
  lua_pop(L, 1);
  return v;
}

/* an integer option, truncated toward zero like the C cast it ends in; the
 * cast is undefined for NaN, infinities and values outside int, so those are
 * errors here */
static int opt_int(lua_State *L, int t, const char *key, int def, const char *where) {
  double v = opt_num(L, t, key, def, where);
  if (!(v > INT_MIN - 1.0 && v < INT_MAX + 1.0))
    luaL_error(L, "%s.%s: %f is not a number in int range", where, key, v);
  return (int)v;
}

/* the {x, y} at stack top into p; pops it. The error names where[.sub][[k]]. */
static void pop_point(lua_State *L, double p[2], const char *where, const char *sub, int k) {
  int ok = lua_istable(L, -1);
  for (int i = 0; ok && i < 2; i++) {
    lua_geti(L, -1, i + 1);
    ok = lua_isnumber(L, -1);
    p[i] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  if (!ok) {
    if (k > 0)
      luaL_error(L, "%s%s%s[%d]: expected {x, y}", where, sub ? "." : "", sub ? sub : "", k);
    luaL_error(L, "%s%s%s: expected {x, y}", where, sub ? "." : "", sub ? sub : "");
  }
  lua_pop(L, 1);
}

static void field_point(lua_State *L, int t, const char *key, double p[2], const char *where) {
  lua_getfield(L, t, key);
  pop_point(L, p, where, key, 0);
}

/* pushes list field key of table t; returns its length (capped), 0 if absent */
/* an arrow's point p and (optional, default 0) force f of list entry e */
static void field_arrow(lua_State *L, int e, const char *w, double p[2], double fo[2]) {
  fo[0] = fo[1] = 0;
  field_point(L, e, "p", p, w);
  if (lua_getfield(L, e, "f") != LUA_TNIL) {
    pop_point(L, fo, w, "f", 0);
  } else {
    lua_pop(L, 1);
  }
}

static int open_list(lua_State *L, int t, const char *key, int cap) {
  int ty = lua_getfield(L, t, key);
  if (ty == LUA_TNIL) return 0;
  if (ty != LUA_TTABLE)
    luaL_error(L, "figure.%s: expected a list, got %s", key, luaL_typename(L, -1));
  int n = (int)luaL_len(L, -1);
  return n < cap ? n : cap;
}

/* pushes entry i (0-based) of the list at the top as a table and names it in
 * w ("figure.<key>[i+1]"); returns its stack index */
static int list_entry(lua_State *L, const char *key, int i, char *w, size_t wn) {
  snprintf(w, wn, "figure.%s[%d]", key, i + 1);
  if (lua_geti(L, -1, i + 1) != LUA_TTABLE) luaL_error(L, "%s: expected a table", w);
  return lua_gettop(L);
}

static int kind_of(lua_State *L, int t, const char *where) {
  static const char *const names[] = {"muscle", "spring", "cable", NULL};
  int ty = lua_getfield(L, t, "kind"), k = NMV_MUSCLE;
  if (ty == LUA_TSTRING) {
    const char *s = lua_tostring(L, -1);
    k = nms_field_name_index(names, s);
    if (k < 0) luaL_error(L, "%s.kind: '%s' is not muscle, spring or cable", where, s);
  } else if (ty == LUA_TNUMBER) {
    k = (int)lua_tointeger(L, -1);
    if (k < 0 || k > 2) luaL_error(L, "%s.kind: %d outside 0..2", where, k);
  } else if (ty != LUA_TNIL) {
    luaL_error(L, "%s.kind: expected a number or a string", where);
  }
  lua_pop(L, 1);
  return k;
}

/* figure.muscles into f (leaves the list on the stack) */
static void read_muscles(lua_State *L, int t, nmv_figure *f) {
  char w[96];
  int n = open_list(L, t, "muscles", NMV_MAX_MUSCLES);
  for (int i = 0; i < n; i++) {
    int e = list_entry(L, "muscles", i, w, sizeof w);
    double pts[2 * NMV_MUSCLE_POINTS];
    if (lua_getfield(L, e, "points") != LUA_TTABLE) luaL_error(L, "%s.points: expected a list", w);
    int np = (int)luaL_len(L, -1);
    if (np < 2 || np > NMV_MUSCLE_POINTS)
      luaL_error(L, "%s.points: %d points, expected 2..%d", w, np, NMV_MUSCLE_POINTS);
    for (int k = 0; k < np; k++) {
      lua_geti(L, -1, k + 1);
      pop_point(L, pts + 2 * k, w, "points", k + 1);
    }
    lua_pop(L, 1);
    nmv_figure_add_muscle(f, pts, np, opt_num(L, e, "act", 0.0, w), kind_of(L, e, w),
                          opt_int(L, e, "side", 2, w));
    lua_pop(L, 1);
  }
}

/* figure.treadmill and figure.camera into f (the stack as it was) */
static void read_view(lua_State *L, int t, nmv_figure *f) {
  int ty = lua_getfield(L, t, "treadmill");
  if (ty == LUA_TTABLE) {
    f->treadmill = 1;
    f->belt_speed = opt_num(L, -1, "speed", 0.0, "figure.treadmill");
    f->belt_phase = opt_num(L, -1, "phase", 0.0, "figure.treadmill");
  } else if (ty == LUA_TBOOLEAN) {
    f->treadmill = lua_toboolean(L, -1);
  } else if (ty != LUA_TNIL) {
    luaL_error(L, "figure.treadmill: expected a table {speed=, phase=}");
  }
  lua_pop(L, 1);

  if (lua_getfield(L, t, "camera") == LUA_TTABLE) {
    int c = lua_gettop(L);
    if (lua_getfield(L, c, "center") != LUA_TNIL)
      pop_point(L, f->camera.center, "figure.camera", "center", 0);
    else
      lua_pop(L, 1);
    f->camera.m_per_height = opt_num(L, c, "scale", 2.0, "figure.camera");
  }
  lua_pop(L, 1);
}

int nmv_figure_from_lua(lua_State *L, int idx, nmv_figure *f) {
  char w[96];
  int t = lua_absindex(L, idx), top = lua_gettop(L);
  luaL_checktype(L, t, LUA_TTABLE);
  nmv_figure_clear(f);
  f->time = opt_num(L, t, "time", 0.0, "figure");
  if (lua_getfield(L, t, "title") == LUA_TSTRING) nmv_figure_set_title(f, lua_tostring(L, -1));
  lua_pop(L, 1);
  int ct = lua_getfield(L, t, "clock");
  if (ct == LUA_TSTRING) {
    size_t len;
    const char *c = lua_tolstring(L, -1, &len);
    if (len >= sizeof f->clock) len = sizeof f->clock - 1;
    memcpy(f->clock, c, len);
    f->clock[len] = 0;
  } else if (ct != LUA_TNIL) {
    luaL_error(L, "figure.clock: expected a string (got %s)", luaL_typename(L, -1));
  }
  lua_pop(L, 1);

  int n = open_list(L, t, "segments", NMV_MAX_SEGMENTS); /* [segs] */
  for (int i = 0; i < n; i++) {
    int e = list_entry(L, "segments", i, w, sizeof w);
    double a[2], b[2];
    field_point(L, e, "a", a, w);
    field_point(L, e, "b", b, w);
    nmv_figure_add_segment(f, a[0], a[1], b[0], b[1], opt_int(L, e, "side", 2, w),
                           opt_num(L, e, "thickness", 0.04, w));
    lua_pop(L, 1);
  }
  lua_settop(L, top);

  n = open_list(L, t, "joints", NMV_MAX_JOINTS);
  for (int i = 0; i < n; i++) {
    int e = list_entry(L, "joints", i, w, sizeof w);
    double p[2];
    field_point(L, e, "p", p, w);
    nmv_figure_add_joint(f, p[0], p[1], opt_num(L, e, "r", 0.025, w),
                         opt_int(L, e, "side", 2, w));
    lua_pop(L, 1);
  }
  lua_settop(L, top);

  read_muscles(L, t, f);
  lua_settop(L, top);

  n = open_list(L, t, "contacts", NMV_MAX_CONTACTS);
  for (int i = 0; i < n; i++) {
    int e = list_entry(L, "contacts", i, w, sizeof w);
    double p[2], fo[2];
    field_arrow(L, e, w, p, fo);
    nmv_figure_add_contact(f, p[0], p[1], fo[0], fo[1]);
    lua_pop(L, 1);
  }
  lua_settop(L, top);

  n = open_list(L, t, "pushes", NMV_MAX_PUSHES);
  for (int i = 0; i < n; i++) {
    int e = list_entry(L, "pushes", i, w, sizeof w);
    double p[2], fo[2];
    field_arrow(L, e, w, p, fo);
    nmv_figure_add_push(f, p[0], p[1], fo[0], fo[1], opt_num(L, e, "torque", 0.0, w));
    lua_pop(L, 1);
  }
  lua_settop(L, top);

  n = open_list(L, t, "ground", NMV_MAX_GROUND);
  for (int i = 0; i < n; i++) {
    double p[2];
    lua_geti(L, -1, i + 1);
    pop_point(L, p, "figure", "ground", i + 1);
    nmv_figure_add_ground(f, p[0], p[1]);
  }
  lua_settop(L, top);

  read_view(L, t, f);
  lua_settop(L, top);
  return 0;
}

static void push_xy(lua_State *L, const double p[2]) {
  lua_createtable(L, 2, 0);
  lua_pushnumber(L, p[0]);
  lua_rawseti(L, -2, 1);
  lua_pushnumber(L, p[1]);
  lua_rawseti(L, -2, 2);
}

static void set_xy(lua_State *L, const char *key, const double p[2]) {
  push_xy(L, p);
  lua_setfield(L, -2, key);
}

/* the records of the figure's lists, one table each */
static void push_segment(lua_State *L, const nmv_figure *f, int i) {
  lua_createtable(L, 0, 4);
  set_xy(L, "a", f->segments[i].a);
  set_xy(L, "b", f->segments[i].b);
  nms_lua_setnum(L, "side", f->segments[i].side);
}

static void push_joint(lua_State *L, const nmv_figure *f, int i) {
  lua_createtable(L, 0, 2);
  set_xy(L, "p", f->joints[i].p);
  nms_lua_setnum(L, "side", f->joints[i].side);
}

static void push_muscle(lua_State *L, const nmv_figure *f, int i) {
  const nmv_muscle *m = &f->muscles[i];
  lua_createtable(L, 0, 4);
  lua_createtable(L, m->npoints, 0);
  for (int k = 0; k < m->npoints; k++) push_xy(L, m->p[k]), lua_rawseti(L, -2, k + 1);
  lua_setfield(L, -2, "points");
  nms_lua_setnum(L, "act", m->activation);
  nms_lua_setnum(L, "kind", m->kind);
  nms_lua_setnum(L, "side", m->side);
}

static void push_contact(lua_State *L, const nmv_figure *f, int i) {
  lua_createtable(L, 0, 2);
  set_xy(L, "p", f->contacts[i].p);
  set_xy(L, "f", f->contacts[i].force);
}

static void push_push(lua_State *L, const nmv_figure *f, int i) {
  lua_createtable(L, 0, 3);
  set_xy(L, "p", f->pushes[i].p);
  set_xy(L, "f", f->pushes[i].force);
  nms_lua_setnum(L, "torque", f->pushes[i].torque);
}

static void push_ground(lua_State *L, const nmv_figure *f, int i) { push_xy(L, f->ground[i]); }

/* field key of the table on top: the list of n records push(L, f, i) */
static void set_list(lua_State *L, const char *key, const nmv_figure *f, int n,
                     void (*push)(lua_State *, const nmv_figure *, int)) {
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; i++) {
    push(L, f, i);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, key);
}

/* the figure as a table (the inverse of nmv_figure_from_lua for the fields
 * it sets: segments without thickness, joints without r, muscles' kind as a
 * number) */
void nmv_figure_to_lua(lua_State *L, const nmv_figure *f) {
  lua_createtable(L, 0, 10);
  nms_lua_setnum(L, "time", f->time);
  lua_pushstring(L, f->title);
  lua_setfield(L, -2, "title");
  if (f->clock[0]) {
    lua_pushstring(L, f->clock);
    lua_setfield(L, -2, "clock");
  }
  set_list(L, "segments", f, f->nsegments, push_segment);
  set_list(L, "joints", f, f->njoints, push_joint);
  set_list(L, "muscles", f, f->nmuscles, push_muscle);
  set_list(L, "contacts", f, f->ncontacts, push_contact);
  set_list(L, "pushes", f, f->npushes, push_push);
  set_list(L, "ground", f, f->nground, push_ground);
  if (f->treadmill) {
    lua_createtable(L, 0, 2);
    nms_lua_setnum(L, "speed", f->belt_speed);
    nms_lua_setnum(L, "phase", f->belt_phase);
    lua_setfield(L, -2, "treadmill");
  }
  lua_createtable(L, 0, 2);
  set_xy(L, "center", f->camera.center);
  nms_lua_setnum(L, "scale", f->camera.m_per_height);
  lua_setfield(L, -2, "camera");
}

/* ---- options ---- */

typedef struct opts {
  int w, h;
  int follow, has_center, has_scale;
  double center[2], scale;
  const char *title, *font, *mode;
  double spread;
  int muscles, grf, legend;
} opts;

/* the options' field table (engine/sys/fields.h): every key checked, the
 * unknown ones named sorted; errors "opts: opts.width: must be ..." */
static const nms_field OPTS_FIELDS[] = {
    {.key = "width", .type = NMS_FT_INT, .offset = offsetof(opts, w), .lo = 1, .hi = 8192, .unit = "px",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "640 (filmstrip side: 160 per figure)", .doc = "image width"},
    {.key = "height", .type = NMS_FT_INT, .offset = offsetof(opts, h), .lo = 1, .hi = 8192, .unit = "px",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "480 (filmstrip side: 400)", .doc = "image height"},
    NMS_F_BOOL("follow", opts, follow, 1, "the camera follows the figure"),
    {.key = "center", .type = NMS_FT_VEC2, .offset = offsetof(opts, center), .lo = -INFINITY, .hi = INFINITY, .unit = "m",
     .doc = "a fixed camera centre"},
    {.key = "scale", .type = NMS_FT_NUMBER, .offset = offsetof(opts, scale), .def = 0, .lo = -INFINITY, .hi = INFINITY, .unit = "m",
     .doc = "metres per image height (<= 0: the figure's camera)"},
    NMS_F_STR("title", opts, title, "a title over the image"),
    NMS_F_STR("font", opts, font, "a TrueType font file for the text"),
    {.key = "mode", .type = NMS_FT_STRING, .offset = offsetof(opts, mode), .def_doc = "`\"overlay\"`",
     .doc = "filmstrip: `\"overlay\"` (figures over each other, shifted by spread) or `\"side\"` (side by side)"},
    NMS_F_NUM("spread", opts, spread, 0, -INFINITY, INFINITY, "m", "filmstrip overlay: shift of figure i by i spread"),
    {.key = "muscles", .type = NMS_FT_INT, .offset = offsetof(opts, muscles), .def = 0, .lo = -INFINITY, .hi = INFINITY,
     .flags = NMS_FF_BOOL_OK, .doc = "draw the muscles (non-zero or true)"},
    {.key = "grf", .type = NMS_FT_INT, .offset = offsetof(opts, grf), .def = 0, .lo = -INFINITY, .hi = INFINITY,
     .flags = NMS_FF_BOOL_OK, .doc = "draw the ground reaction forces (non-zero or true)"},
    NMS_F_BOOL("legend", opts, legend, 0,
               "a key of the colours: blue = left leg, red = right leg, muscle activation, push, ground force "
               "(a filmstrip: once, in a band across the bottom)"),
    {.key = "rows", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .def_doc = "one row",
     .doc = "filmstrip: a list of row labels (`{\"NMS-ref\", \"NMS-3\"}`, one configuration a row; the "
            "figures split evenly, row after row) or a number of rows"},
    NMS_F_END};

const nms_field *nms_render_opts_fields(void) { return OPTS_FIELDS; }

static void read_opts(lua_State *L, int idx, opts *o, int w, int h) {
  memset(o, 0, sizeof *o);
  nms_fields_default(OPTS_FIELDS, o);
  o->w = w, o->h = h, o->mode = "overlay";
  if (lua_isnoneornil(L, idx)) return;
  luaL_checktype(L, idx, LUA_TTABLE);
  int t = lua_absindex(L, idx);
  nms_field_set_source_here(L, NULL);
  nms_fields_read(L, t, "opts", OPTS_FIELDS, o);
  lua_getfield(L, t, "center");
  o->has_center = !lua_isnil(L, -1);
  lua_pop(L, 1);
  o->has_scale = o->scale > 0;
}

/* the view of one figure through the options' camera */
static nmv_view make_view(const opts *o, const nmv_figure *f) {
  nmv_view v = nmv_default_view();
  v.use_figure_camera = 0;
  v.camera = f->camera;
  if (!o->follow) v.camera.center[0] = 0.0;
  if (o->has_center) v.camera.center[0] = o->center[0], v.camera.center[1] = o->center[1];
  if (o->has_scale) v.camera.m_per_height = o->scale;
  v.draw_legend = o->legend;
  return v;
}

/* ---- render and output ---- */

static unsigned char *render_dl(lua_State *L, render_state *st, const opts *o) {
  char err[512];
  nmr_context *ctx = get_ctx(L, st, st->dl.width, st->dl.height);
  if (o->font && nmr_set_font(ctx, o->font, err, sizeof err)) luaL_error(L, "%s", err);
  size_t need = (size_t)st->dl.width * st->dl.height * 4;
  if (need > st->pxcap) {
    unsigned char *p = realloc(st->px, need);
    if (!p) luaL_error(L, "render: out of memory for %dx%d pixels", st->dl.width, st->dl.height);
    st->px = p, st->pxcap = need;
  }
  if (nmr_draw(ctx, &st->dl, err, sizeof err) || nmr_read_pixels(ctx, st->px, err, sizeof err))
    luaL_error(L, "%s", err);
  return st->px;
}

/* renders st->dl; writes path if not NULL; pushes path (or nothing) and hash */
static int finish(lua_State *L, render_state *st, const opts *o, const char *path) {
  char err[512], hex[17];
  unsigned char *px = render_dl(L, st, o);
  size_t n = (size_t)st->dl.width * st->dl.height * 4;
  nmr_hash_hex(px, n, hex);
  if (!path) {
    lua_pushstring(L, hex);
    return 1;
  }
  if (nms_write_png(path, px, st->dl.width, st->dl.height, err, sizeof err))
    luaL_error(L, "%s", err);
  lua_pushstring(L, path);
  lua_pushstring(L, hex);
  return 2;
}

static void build_one(lua_State *L, render_state *st, nmv_figure *f, const opts *o) {
  if (o->title) nmv_figure_set_title(f, o->title);
  nmv_view v = make_view(o, f);
  nmv_drawlist_reset(&st->dl, o->w, o->h);
  if (nmv_build(&st->dl, f, &v))
    fprintf(stderr, "nms: render: draw list full, %d primitives dropped\n", st->dl.overflow);
  (void)L;
}

int nms_render_figure_png(lua_State *L, nmv_figure *f, const char *path, int opts_idx) {
  render_state *st = get_state(L);
  opts o;
  read_opts(L, opts_idx, &o, 640, 480);
  build_one(L, st, f, &o);
  return finish(L, st, &o, path);
}

/* the figure table at fig and the options at optidx, built into st->dl */
static void build_from_lua(lua_State *L, render_state *st, int fig, int optidx, opts *o) {
  nmv_figure_from_lua(L, fig, &st->figs[0]);
  read_opts(L, optidx, o, 640, 480);
  build_one(L, st, &st->figs[0], o);
}

static int l_figure_png(lua_State *L) {
  render_state *st = get_state(L);
  const char *path = luaL_checkstring(L, 2);
  opts o;
  build_from_lua(L, st, 1, 3, &o);
  return finish(L, st, &o, path);
}

static int l_render_hash(lua_State *L) {
  render_state *st = get_state(L);
  opts o;
  build_from_lua(L, st, 1, 2, &o);
  return finish(L, st, &o, NULL);
}

static int l_drawlist(lua_State *L) {
  render_state *st = get_state(L);
  opts o;
  build_from_lua(L, st, 1, 2, &o);
  const nmv_drawlist *dl = &st->dl;
  lua_createtable(L, 0, 4); /* [dl] */
  nms_lua_setnum(L, "width", dl->width);
  nms_lua_setnum(L, "height", dl->height);
  nms_lua_setnum(L, "overflow", dl->overflow);
  lua_createtable(L, dl->nprims, 0); /* [dl, prims] */
  for (int i = 0; i < dl->nprims; i++) {
    const nmv_prim *p = &dl->prims[i];
    lua_createtable(L, 0, 16); /* [dl, prims, p] */
    lua_pushstring(L, nmv_prim_type_name(p->type));
    lua_setfield(L, -2, "type");
    lua_pushstring(L, nmv_tag_name(p->tag));
    lua_setfield(L, -2, "tag");
    if (p->index >= 0) nms_lua_setnum(L, "index", p->index + 1); /* 1-based like the figure lists */
    static const char *const xy[3][2] = {{"x1", "y1"}, {"x2", "y2"}, {"x3", "y3"}};
    int np = p->type == NMV_PRIM_TRI ? 3 : p->type == NMV_PRIM_LINE ? 2 : 1;
    for (int k = 0; k < np; k++) {
      nms_lua_setnum(L, xy[k][0], p->p[k][0]);
      nms_lua_setnum(L, xy[k][1], p->p[k][1]);
    }
    nms_lua_setnum(L, "size", p->size);
    nms_lua_setnum(L, "r", p->rgba[0]);
    nms_lua_setnum(L, "g", p->rgba[1]);
    nms_lua_setnum(L, "b", p->rgba[2]);
    nms_lua_setnum(L, "a", p->rgba[3]);
    if (p->type == NMV_PRIM_TEXT) {
      lua_pushstring(L, p->text);
      lua_setfield(L, -2, "text");
      nms_lua_setnum(L, "align", p->align);
    }
    lua_seti(L, -2, i + 1); /* [dl, prims] */
  }
  lua_setfield(L, -2, "prims"); /* [dl] */
  return 1;
}

static int l_filmstrip(lua_State *L) {
  render_state *st = get_state(L);
  lua_settop(L, 3); /* the figures' userdata below goes above the (maybe absent) opts */
  luaL_checktype(L, 1, LUA_TTABLE);
  const char *path = luaL_checkstring(L, 2);
  int n = (int)luaL_len(L, 1);
  if (n < 1) return luaL_argerror(L, 1, "expected a non-empty list of figure tables");
  if (n > MAX_STRIP) return luaL_error(L, "render.filmstrip: %d figures, at most %d", n, MAX_STRIP);
  nmv_figure *figs = lua_newuserdatauv(L, sizeof *figs * (size_t)n, 0); /* freed by the GC */
  for (int i = 0; i < n; i++) {
    lua_geti(L, 1, i + 1);
    nmv_figure_from_lua(L, -1, &figs[i]);
    lua_pop(L, 1);
  }
  opts o;
  int side = 0;
  read_opts(L, 3, &o, 640, 480);
  if (!strcmp(o.mode, "side"))
    side = 1;
  else if (strcmp(o.mode, "overlay"))
    return luaL_error(L, "opts.mode: '%s' is not overlay or side", o.mode);
  if (side && lua_isnoneornil(L, 3)) o.w = 160 * n < 4096 ? 160 * n : 4096, o.h = 400;
  if (side && lua_istable(L, 3)) {
    lua_getfield(L, 3, "width");
    if (lua_isnil(L, -1)) o.w = 160 * n < 4096 ? 160 * n : 4096;
    lua_pop(L, 1);
  }
  if (o.title) nmv_figure_set_title(&figs[0], o.title);

  static nmv_strip strip;
  memset(&strip, 0, sizeof strip);
  strip = (nmv_strip){.side = side, .spread = o.spread, .has_center = o.has_center,
                      .center = {o.center[0], o.center[1]}, .scale = o.has_scale ? o.scale : 0.0,
                      .draw_muscles = o.muscles, .draw_grf = o.grf, .draw_legend = o.legend, .rows = 1};
  /* rows: a list of labels or a count; the figures split evenly */
  int ty = lua_istable(L, 3) ? lua_getfield(L, 3, "rows") : LUA_TNIL;
  if (ty == LUA_TNUMBER) {
    lua_Integer r = lua_tointeger(L, -1);
    if (!lua_isinteger(L, -1) && lua_tonumber(L, -1) != (lua_Number)r) r = 0;
    strip.rows = (int)(r >= 1 && r <= NMV_STRIP_ROWS ? r : 0);
    if (!strip.rows) return luaL_error(L, "opts.rows: must be a whole number in [1, %d] (got %s)", NMV_STRIP_ROWS,
                                       lua_tostring(L, -1));
  } else if (ty == LUA_TTABLE) {
    int r = (int)luaL_len(L, -1);
    if (r < 1 || r > NMV_STRIP_ROWS)
      return luaL_error(L, "opts.rows: a list of 1..%d row labels (got %d)", NMV_STRIP_ROWS, r);
    for (int i = 0; i < r; i++) {
      if (lua_geti(L, -1, i + 1) != LUA_TSTRING)
        return luaL_error(L, "opts.rows[%d]: expected a label string (got %s)", i + 1, luaL_typename(L, -1));
      snprintf(strip.labels[i], sizeof strip.labels[i], "%s", lua_tostring(L, -1));
      lua_pop(L, 1);
    }
    strip.rows = r;
  } else if (ty != LUA_TNIL) {
    return luaL_error(L, "opts.rows: expected a list of row labels or a number (got %s)", luaL_typename(L, -1));
  }
  if (lua_istable(L, 3)) lua_pop(L, 1);
  if (n % strip.rows)
    return luaL_error(L, "opts.rows: %d figures do not split into %d rows of equal length", n, strip.rows);
  if (side && strip.rows > 1) {
    /* the default width is per figure of one row; the default height per row */
    int per = n / strip.rows;
    lua_getfield(L, 3, "width");
    if (lua_isnil(L, -1)) o.w = 160 * per < 4096 ? 160 * per : 4096;
    lua_pop(L, 1);
    lua_getfield(L, 3, "height");
    if (lua_isnil(L, -1)) o.h = 360 * strip.rows + 40 < 8192 ? 360 * strip.rows + 40 : 8192;
    lua_pop(L, 1);
  }
  nmv_drawlist_reset(&st->dl, o.w, o.h);
  if (nmv_build_filmstrip(&st->dl, figs, n, &strip))
    fprintf(stderr, "nms: render: filmstrip draw list full\n");
  return finish(L, st, &o, path);
}

static int l_pixels_hash(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  unsigned char *px;
  int w, h;
  char err[512], hex[17];
  if (nmr_read_png(path, &px, &w, &h, err, sizeof err)) return luaL_error(L, "%s", err);
  nmr_hash_hex(px, (size_t)w * h * 4, hex);
  free(px);
  lua_pushstring(L, hex);
  lua_pushinteger(L, w);
  lua_pushinteger(L, h);
  return 3;
}

/* read_png(path) -> width, height, pixels: the image as one string of 8-bit
 * RGBA bytes, row after row from the top (what a test compares a screenshot
 * region with); a file that is no PNG is an error naming it. */
static int l_read_png(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  unsigned char *px;
  int w, h;
  char err[512];
  if (nmr_read_png(path, &px, &w, &h, err, sizeof err)) return luaL_error(L, "%s", err);
  lua_pushinteger(L, w);
  lua_pushinteger(L, h);
  lua_pushlstring(L, (const char *)px, (size_t)w * h * 4);
  free(px);
  return 3;
}

static int l_info(lua_State *L) {
  render_state *st = get_state(L);
  nmr_context *ctx =
      get_ctx(L, st, st->ctx ? nmr_width(st->ctx) : 64, st->ctx ? nmr_height(st->ctx) : 64);
  lua_createtable(L, 0, 3);
  lua_pushstring(L, nmr_vendor(ctx));
  lua_setfield(L, -2, "vendor");
  lua_pushstring(L, nmr_renderer(ctx));
  lua_setfield(L, -2, "renderer");
  lua_pushstring(L, nmr_platform(ctx));
  lua_setfield(L, -2, "platform");
  return 1;
}

static int l_bench_fps(lua_State *L) {
  int w = (int)luaL_optinteger(L, 1, 640), h = (int)luaL_optinteger(L, 2, 480);
  int frames = (int)luaL_optinteger(L, 3, 200);
  lua_pushnumber(L, nms_render_bench_fps(w, h, frames));
  return 1;
}

int nms_open_render(lua_State *L) {
  static const luaL_Reg fns[] = {{"figure_png", l_figure_png},
                                 {"filmstrip", l_filmstrip},
                                 {"drawlist", l_drawlist},
                                 {"render_hash", l_render_hash},
                                 {"pixels_hash", l_pixels_hash},
                                 {"read_png", l_read_png},
                                 {"info", l_info},
                                 {"bench_fps", l_bench_fps},
                                 {"mkdirs", nms_lua_mkdir},
                                 {NULL, NULL}};
  luaL_newlib(L, fns); /* [render] */
  return 1;
}
