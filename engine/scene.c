/* Scene table parser and validator (see scene.h). */
#include "scene.h"

#include <lauxlib.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"

static const char *SOURCE_KEY = "nms.scene.source";

void nms_scene_set_source(lua_State *L, const char *source) {
  lua_pushstring(L, source);
  lua_setfield(L, LUA_REGISTRYINDEX, SOURCE_KEY);
}

int nms_scene_error(lua_State *L, const char *path, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  lua_getfield(L, LUA_REGISTRYINDEX, SOURCE_KEY);
  const char *src = lua_isstring(L, -1) ? lua_tostring(L, -1) : "scene";
  /* no position prefix: the Lua library re-raises at the user's line */
  lua_pushfstring(L, "%s: %s: %s", src, path, msg);
  return lua_error(L);
}

static int absidx(lua_State *L, int i) { return i > 0 || i <= LUA_REGISTRYINDEX ? i : lua_gettop(L) + i + 1; }

double nms_field_number(lua_State *L, int tidx, const char *key, const char *path, double def,
                        double lo, double hi, int required) {
  tidx = absidx(L, tidx);
  lua_getfield(L, tidx, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (required) nms_scene_error(L, path, "missing (a number in [%g, %g])", lo, hi);
    return def;
  }
  if (!lua_isnumber(L, -1))
    nms_scene_error(L, path, "must be a number (got %s)", luaL_typename(L, -1));
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  if (!isfinite(v)) nms_scene_error(L, path, "must be finite (got %g)", v);
  if (v < lo || v > hi) nms_scene_error(L, path, "must be in [%g, %g] (got %g)", lo, hi, v);
  return v;
}

int nms_field_bool(lua_State *L, int tidx, const char *key, const char *path, int def) {
  tidx = absidx(L, tidx);
  lua_getfield(L, tidx, key);
  int r = def;
  if (!lua_isnil(L, -1)) {
    if (!lua_isboolean(L, -1))
      nms_scene_error(L, path, "must be true or false (got %s)", luaL_typename(L, -1));
    r = lua_toboolean(L, -1);
  }
  lua_pop(L, 1);
  return r;
}

const char *nms_field_string(lua_State *L, int tidx, const char *key, const char *path,
                             const char *def) {
  tidx = absidx(L, tidx);
  lua_getfield(L, tidx, key);
  const char *r = def;
  if (!lua_isnil(L, -1)) {
    if (lua_type(L, -1) != LUA_TSTRING)
      nms_scene_error(L, path, "must be a string (got %s)", luaL_typename(L, -1));
    r = lua_tostring(L, -1); /* stays valid: the string lives in the scene table */
  }
  lua_pop(L, 1);
  return r;
}

/* every key of table t must be one of `allowed` (NULL-terminated): a typo
 * in a scene is an error, not a silently ignored field */
void nms_check_keys(lua_State *L, int t, const char *path, const char *const allowed[]) {
  t = absidx(L, t);
  lua_pushnil(L);
  while (lua_next(L, t)) {
    lua_pop(L, 1);
    if (lua_type(L, -1) == LUA_TNUMBER) continue; /* array part */
    const char *k = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
    int ok = 0;
    for (int i = 0; k && allowed[i]; i++)
      if (!strcmp(k, allowed[i])) ok = 1;
    if (!ok) {
      char list[512] = "";
      for (int i = 0; allowed[i]; i++) {
        if (i) strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, allowed[i], sizeof list - strlen(list) - 1);
      }
      nms_scene_error(L, path, "unknown field '%s' (fields: %s)", k ? k : "?", list);
    }
  }
}

/* pushes t[key] and checks it is a table (or nil when optional); returns 1 if a table */
static int push_table(lua_State *L, int tidx, const char *key, const char *path, int required) {
  tidx = absidx(L, tidx);
  lua_getfield(L, tidx, key);
  if (lua_istable(L, -1)) return 1;
  if (lua_isnil(L, -1) && !required) {
    lua_pop(L, 1);
    return 0;
  }
  nms_scene_error(L, path, "must be a table (got %s)", luaL_typename(L, -1));
  return 0;
}

static void copy_name(lua_State *L, char *dst, const char *src, const char *path) {
  if (strlen(src) >= NMS_NAME) nms_scene_error(L, path, "name '%s' is longer than %d", src, NMS_NAME - 1);
  snprintf(dst, NMS_NAME, "%s", src);
}

/* The scene's size: points and centres of mass in a segment's frame lie
 * within SEG_EXTENT of its origin (the longest segment allowed), world
 * coordinates (initial position, ground profile) within WORLD_EXTENT of the
 * origin (the default ground's half length). Farther is no walker: ODE
 * fails on it (a non-normalisable rotation) instead of simulating it. */
#define SEG_EXTENT 100.0
#define WORLD_EXTENT 1000.0

/* a {x, y} pair, each within [-extent, extent] m */
static void read_vec2(lua_State *L, int idx, const char *path, double out[2], double extent) {
  idx = absidx(L, idx);
  if (!lua_istable(L, idx)) nms_scene_error(L, path, "must be a pair {x, y} in m");
  for (int k = 0; k < 2; k++) {
    lua_rawgeti(L, idx, k + 1);
    if (!lua_isnumber(L, -1)) nms_scene_error(L, path, "must be a pair {x, y} of numbers");
    out[k] = lua_tonumber(L, -1);
    if (!isfinite(out[k])) nms_scene_error(L, path, "must be finite");
    if (fabs(out[k]) > extent)
      nms_scene_error(L, path, "%s must be in [%g, %g] m (got %g)", k ? "y" : "x", -extent, extent,
                      out[k]);
    lua_pop(L, 1);
  }
}

static int side_of(lua_State *L, const char *s, const char *path) {
  if (!strcmp(s, "left") || !strcmp(s, "l")) return 0;
  if (!strcmp(s, "right") || !strcmp(s, "r")) return 1;
  if (!strcmp(s, "centre") || !strcmp(s, "center") || !strcmp(s, "none")) return 2;
  return nms_scene_error(L, path, "must be \"left\", \"right\" or \"centre\" (got \"%s\")", s);
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

static void read_points(lua_State *L, int tidx, const char *path, nms_segment_def *sd) {
  char p[160];
  snprintf(p, sizeof p, "%s.points", path);
  if (!push_table(L, tidx, "points", p, 1)) return;
  int t = lua_gettop(L);
  /* names sorted, so the point order does not depend on pairs() */
  const char *names[NMS_MAX_POINTS + 1];
  int n = 0;
  lua_pushnil(L);
  while (lua_next(L, t)) {
    if (lua_type(L, -2) != LUA_TSTRING) nms_scene_error(L, p, "keys must be point names");
    if (n >= NMS_MAX_POINTS) nms_scene_error(L, p, "at most %d points", NMS_MAX_POINTS);
    names[n++] = lua_tostring(L, -2);
    lua_pop(L, 1);
  }
  qsort(names, (size_t)n, sizeof names[0], cmp_str);
  sd->npoints = n;
  for (int i = 0; i < n; i++) {
    char pp[200];
    snprintf(pp, sizeof pp, "%s.%s", p, names[i]);
    copy_name(L, sd->points[i].name, names[i], pp);
    lua_getfield(L, t, names[i]);
    read_vec2(L, -1, pp, sd->points[i].p, SEG_EXTENT);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

static void read_segments(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "segments", "segments", 1);
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n < 1 || n > NMS_MAX_SEGMENTS)
    nms_scene_error(L, "segments", "needs 1 to %d segments (got %d)", NMS_MAX_SEGMENTS, n);
  m->nseg = n;
  for (int i = 0; i < n; i++) {
    char p[64], f[96];
    snprintf(p, sizeof p, "segments[%d]", i + 1);
    lua_rawgeti(L, t, i + 1);
    if (!lua_istable(L, -1)) nms_scene_error(L, p, "must be a table");
    nms_segment_def *sd = &m->seg[i];
    static const char *const seg_keys[] = {"name", "mass", "inertia", "length", "com", "side", "points", NULL};
    nms_check_keys(L, -1, p, seg_keys);
    snprintf(f, sizeof f, "%s.name", p);
    const char *name = nms_field_string(L, -1, "name", f, NULL);
    if (!name) nms_scene_error(L, f, "missing");
    copy_name(L, sd->name, name, f);
    for (int k = 0; k < i; k++)
      if (!strcmp(m->seg[k].name, sd->name)) nms_scene_error(L, f, "duplicate segment '%s'", name);
    snprintf(f, sizeof f, "%s.mass", p);
    sd->mass = nms_field_number(L, -1, "mass", f, 0, 1e-6, 1e6, 1);
    snprintf(f, sizeof f, "%s.inertia", p);
    sd->inertia = nms_field_number(L, -1, "inertia", f, 0, 1e-9, 1e6, 1);
    snprintf(f, sizeof f, "%s.length", p);
    sd->length = nms_field_number(L, -1, "length", f, 0, 1e-6, 100, 1);
    snprintf(f, sizeof f, "%s.com", p);
    lua_getfield(L, -1, "com");
    read_vec2(L, -1, f, sd->com, SEG_EXTENT);
    lua_pop(L, 1);
    snprintf(f, sizeof f, "%s.side", p);
    sd->side = side_of(L, nms_field_string(L, -1, "side", f, "centre"), f);
    read_points(L, lua_gettop(L), p, sd);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* "a, b, c": the segment names (kind 0) or the point names of segment seg (kind 1) */
static const char *name_list(const nms_model *m, int kind, int seg, char *buf, size_t n) {
  size_t len = 0;
  buf[0] = 0;
  int cnt = kind ? m->seg[seg].npoints : m->nseg;
  for (int i = 0; i < cnt && len + 2 < n; i++) {
    int w = snprintf(buf + len, n - len, "%s%s", i ? ", " : "", kind ? m->seg[seg].points[i].name : m->seg[i].name);
    if (w < 0) break;
    len += (size_t)w;
  }
  return buf;
}

static int seg_ref(lua_State *L, const nms_model *m, int tidx, const char *key, const char *path) {
  const char *name = nms_field_string(L, tidx, key, path, NULL);
  if (!name) nms_scene_error(L, path, "missing (a segment name)");
  int s = nms_model_find_segment(m, name);
  char names[512];
  if (s < 0) nms_scene_error(L, path, "unknown segment '%s' (segments: %s)", name, name_list(m, 0, 0, names, sizeof names));
  return s;
}

static int point_ref(lua_State *L, const nms_model *m, int seg, int tidx, const char *key,
                     const char *path) {
  const char *name = nms_field_string(L, tidx, key, path, NULL);
  if (!name) nms_scene_error(L, path, "missing (a point name of segment '%s')", m->seg[seg].name);
  int p = nms_model_find_point(m, seg, name);
  char names[512];
  if (p < 0)
    nms_scene_error(L, path, "segment '%s' has no point '%s' (points: %s)", m->seg[seg].name, name,
                    name_list(m, 1, seg, names, sizeof names));
  return p;
}

static const double DEG = M_PI / 180;

/* optional {lo, hi} pair in degrees, either element may be false/nil for none */
static void read_deg_pair(lua_State *L, int tidx, const char *key, const char *path, double *lo,
                          double *hi) {
  *lo = *hi = NAN;
  if (!push_table(L, tidx, key, path, 0)) return;
  for (int k = 0; k < 2; k++) {
    lua_rawgeti(L, -1, k + 1);
    if (lua_isnumber(L, -1)) {
      double v = lua_tonumber(L, -1);
      if (!isfinite(v) || v < -720 || v > 720) nms_scene_error(L, path, "angles must be finite degrees");
      if (k) *hi = v * DEG;
      else *lo = v * DEG;
    } else if (!lua_isnil(L, -1) && !(lua_isboolean(L, -1) && !lua_toboolean(L, -1))) {
      nms_scene_error(L, path, "must be {lo_deg, hi_deg} (use false for none)");
    }
    lua_pop(L, 1);
  }
  if (!isnan(*lo) && !isnan(*hi) && *lo >= *hi) nms_scene_error(L, path, "lo must be below hi");
  lua_pop(L, 1);
}

/* type = "pin" (default) or "sheet" with sheet = {k = N/m, v_p = m/s}
 * (Geyer's thigh load sheet, model.h) */
static void read_sheet(lua_State *L, int ti, const char *p, nms_joint_def *jd) {
  char f[96];
  snprintf(f, sizeof f, "%s.type", p);
  const char *type = nms_field_string(L, ti, "type", f, "pin");
  jd->type = !strcmp(type, "pin") ? NMS_JOINT_PIN : !strcmp(type, "sheet") ? NMS_JOINT_SHEET
             : nms_scene_error(L, f, "must be \"pin\" or \"sheet\" (got \"%s\")", type);
  snprintf(f, sizeof f, "%s.sheet", p);
  int has = push_table(L, ti, "sheet", f, jd->type == NMS_JOINT_SHEET);
  if (!has) return;
  if (jd->type != NMS_JOINT_SHEET) nms_scene_error(L, f, "only a joint of type \"sheet\" has one");
  if (jd->kind >= 0 || !isnan(jd->lim_lo) || !isnan(jd->lim_hi) || !isnan(jd->range_lo) ||
      !isnan(jd->range_hi))
    nms_scene_error(L, p, "a sheet has no kind, limits_deg or range_deg");
  int st = lua_gettop(L);
  static const char *const sheet_keys[] = {"k", "v_p", NULL};
  nms_check_keys(L, st, f, sheet_keys);
  char g[128];
  snprintf(g, sizeof g, "%s.k", f);
  jd->sheet_k = nms_field_number(L, st, "k", g, 0, 1.0, 1e9, 1);
  snprintf(g, sizeof g, "%s.v_p", f);
  jd->sheet_v = nms_field_number(L, st, "v_p", g, 0, 1e-6, 1e6, 1);
  lua_pop(L, 1);
}

static void read_joints(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "joints", "joints", 1);
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n > NMS_MAX_JOINTS || n != m->nseg - 1)
    nms_scene_error(L, "joints", "a tree of %d segments needs %d joints (got %d)", m->nseg,
                    m->nseg - 1, n);
  m->njoint = n;
  for (int j = 0; j < n; j++) {
    char p[64], f[96];
    snprintf(p, sizeof p, "joints[%d]", j + 1);
    lua_rawgeti(L, t, j + 1);
    if (!lua_istable(L, -1)) nms_scene_error(L, p, "must be a table");
    int ti = lua_gettop(L);
    nms_joint_def *jd = &m->joint[j];
    static const char *const joint_keys[] = {"name", "type", "a", "pa", "b", "pb", "offset_deg", "kind", "leg",
                                             "limits_deg", "range_deg", "sheet", NULL};
    nms_check_keys(L, ti, p, joint_keys);
    snprintf(f, sizeof f, "%s.name", p);
    const char *name = nms_field_string(L, ti, "name", f, NULL);
    if (!name) nms_scene_error(L, f, "missing");
    copy_name(L, jd->name, name, f);
    snprintf(f, sizeof f, "%s.a", p);
    jd->a = seg_ref(L, m, ti, "a", f);
    snprintf(f, sizeof f, "%s.pa", p);
    jd->pa = point_ref(L, m, jd->a, ti, "pa", f);
    snprintf(f, sizeof f, "%s.b", p);
    jd->b = seg_ref(L, m, ti, "b", f);
    snprintf(f, sizeof f, "%s.pb", p);
    jd->pb = point_ref(L, m, jd->b, ti, "pb", f);
    if (jd->a == jd->b) nms_scene_error(L, p, "a and b are the same segment");
    snprintf(f, sizeof f, "%s.offset_deg", p);
    jd->offset = nms_field_number(L, ti, "offset_deg", f, 0, -360, 360, 0) * DEG;
    snprintf(f, sizeof f, "%s.kind", p);
    const char *kind = nms_field_string(L, ti, "kind", f, "other");
    jd->kind = !strcmp(kind, "ankle") ? 0 : !strcmp(kind, "knee") ? 1 : !strcmp(kind, "hip") ? 2
               : !strcmp(kind, "other") ? -1
               : nms_scene_error(L, f, "must be \"ankle\", \"knee\", \"hip\" or \"other\"");
    snprintf(f, sizeof f, "%s.leg", p);
    int side = side_of(L, nms_field_string(L, ti, "leg", f, "none"), f);
    jd->leg = side == 2 ? -1 : side;
    snprintf(f, sizeof f, "%s.limits_deg", p);
    read_deg_pair(L, ti, "limits_deg", f, &jd->lim_lo, &jd->lim_hi);
    snprintf(f, sizeof f, "%s.range_deg", p);
    read_deg_pair(L, ti, "range_deg", f, &jd->range_lo, &jd->range_hi);
    read_sheet(L, ti, p, jd);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

static void read_contacts(lua_State *L, int sidx, nms_model *m) {
  if (!push_table(L, sidx, "contacts", "contacts", 0)) return;
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n > NMS_MAX_CONTACTS) nms_scene_error(L, "contacts", "at most %d contact points", NMS_MAX_CONTACTS);
  m->ncontact = n;
  for (int c = 0; c < n; c++) {
    char p[64], f[96];
    snprintf(p, sizeof p, "contacts[%d]", c + 1);
    lua_rawgeti(L, t, c + 1);
    if (!lua_istable(L, -1)) nms_scene_error(L, p, "must be a table");
    int ti = lua_gettop(L);
    nms_contact_def *cd = &m->contact[c];
    static const char *const contact_keys[] = {"segment", "point", "leg", "heel", NULL};
    nms_check_keys(L, ti, p, contact_keys);
    snprintf(f, sizeof f, "%s.segment", p);
    cd->segment = seg_ref(L, m, ti, "segment", f);
    snprintf(f, sizeof f, "%s.point", p);
    cd->point = point_ref(L, m, cd->segment, ti, "point", f);
    snprintf(f, sizeof f, "%s.leg", p);
    int side = side_of(L, nms_field_string(L, ti, "leg", f, "none"), f);
    cd->leg = side == 2 ? -1 : side;
    snprintf(f, sizeof f, "%s.heel", p);
    cd->heel = nms_field_bool(L, ti, "heel", f, 0);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* The ground's default stiffnesses scale with the body's weight M g: with no
 * gravity they are 0, and 0/0 in the ERP/CFM conversion follows. Refused
 * unless the scene gives them (or has no contact points). */
static void weight_scaled(lua_State *L, const nms_model *m) {
  const nms_ground_def *g = &m->ground;
  if (m->ncontact == 0) return; /* nothing touches the ground */
  if (g->model == NMS_GROUND_GEYER && (g->k_y < 1 || g->k_x < 1))
    nms_scene_error(L, "gravity",
                    "%g m/s^2 makes the weight-scaled ground k_y = M g / 1 cm = %g N/m and "
                    "k_x = M g / 10 cm = %g N/m; use gravity > 0 or give ground.k_y and ground.k_x "
                    "(in [1, 1e9] N/m)", m->gravity, g->k_y, g->k_x);
  if (g->model == NMS_GROUND_ODE && g->stiffness < 1)
    nms_scene_error(L, "gravity",
                    "%g m/s^2 makes the weight-scaled ground stiffness M g / 1 cm = %g N/m; use "
                    "gravity > 0 or give ground.stiffness (in [1, 1e9] N/m)", m->gravity, g->stiffness);
}

static void read_ground(lua_State *L, int sidx, nms_model *m) {
  nms_ground_def *g = &m->ground;
  nms_geyer_ground gg;
  nms_geyer_ground_default(m->total_mass, m->gravity, &gg);
  g->model = NMS_GROUND_GEYER;
  g->integration = NMS_INTEGRATE_IMPLICIT;
  g->friction = NMS_FRICTION_DRAGGED;
  g->nvert = 2;
  g->vert[0][0] = -1000, g->vert[0][1] = 0, g->vert[1][0] = 1000, g->vert[1][1] = 0;
  g->k_y = gg.k_y, g->v_y_max = gg.v_y_max, g->k_x = gg.k_x, g->v_x_max = gg.v_x_max;
  g->mu_slide = gg.mu_slide, g->mu_stick = gg.mu_stick, g->v_lim = gg.v_lim;
  g->stiffness = gg.k_y, g->damping = 2000, g->mu = 0.9, g->radius = 0.005;
  g->belt_speed = 0;
  if (!push_table(L, sidx, "ground", "ground", 0)) {
    weight_scaled(L, m);
    return;
  }
  int t = lua_gettop(L);
  static const char *const ground_keys[] = {"model", "integration", "friction", "k_y", "v_y_max", "k_x", "v_x_max",
                                            "mu_slide", "mu_stick", "v_lim", "stiffness", "damping",
                                            "mu", "radius", "belt_speed", "profile", NULL};
  nms_check_keys(L, t, "ground", ground_keys);
  const char *model = nms_field_string(L, t, "model", "ground.model", "geyer");
  if (!strcmp(model, "geyer")) g->model = NMS_GROUND_GEYER;
  else if (!strcmp(model, "ode")) g->model = NMS_GROUND_ODE;
  else nms_scene_error(L, "ground.model", "must be \"geyer\" or \"ode\" (got \"%s\")", model);
  const char *integ = nms_field_string(L, t, "integration", "ground.integration", "implicit");
  if (!strcmp(integ, "implicit")) g->integration = NMS_INTEGRATE_IMPLICIT;
  else if (!strcmp(integ, "explicit")) g->integration = NMS_INTEGRATE_EXPLICIT;
  else nms_scene_error(L, "ground.integration", "must be \"implicit\" or \"explicit\" (got \"%s\")", integ);
  const char *fr = nms_field_string(L, t, "friction", "ground.friction", "dragged");
  if (!strcmp(fr, "dragged")) g->friction = NMS_FRICTION_DRAGGED;
  else if (!strcmp(fr, "latch")) g->friction = NMS_FRICTION_LATCH;
  else nms_scene_error(L, "ground.friction", "must be \"dragged\" or \"latch\" (got \"%s\")", fr);
  g->k_y = nms_field_number(L, t, "k_y", "ground.k_y", g->k_y, 1, 1e9, 0);
  g->v_y_max = nms_field_number(L, t, "v_y_max", "ground.v_y_max", g->v_y_max, 1e-6, 100, 0);
  g->k_x = nms_field_number(L, t, "k_x", "ground.k_x", g->k_x, 1, 1e9, 0);
  g->v_x_max = nms_field_number(L, t, "v_x_max", "ground.v_x_max", g->v_x_max, 1e-6, 100, 0);
  g->mu_slide = nms_field_number(L, t, "mu_slide", "ground.mu_slide", g->mu_slide, 0, 10, 0);
  g->mu_stick = nms_field_number(L, t, "mu_stick", "ground.mu_stick", g->mu_stick, 0, 10, 0);
  g->v_lim = nms_field_number(L, t, "v_lim", "ground.v_lim", g->v_lim, 0, 10, 0);
  g->stiffness = nms_field_number(L, t, "stiffness", "ground.stiffness", g->stiffness, 1, 1e9, 0);
  g->damping = nms_field_number(L, t, "damping", "ground.damping", g->damping, 0, 1e9, 0);
  g->mu = nms_field_number(L, t, "mu", "ground.mu", g->mu, 0, 10, 0);
  g->radius = nms_field_number(L, t, "radius", "ground.radius", g->radius, 1e-5, 1, 0);
  g->belt_speed = nms_field_number(L, t, "belt_speed", "ground.belt_speed", 0, -20, 20, 0);
  if (push_table(L, t, "profile", "ground.profile", 0)) {
    int pt = lua_gettop(L);
    int n = (int)lua_rawlen(L, pt);
    if (n < 2 || n > NMS_MAX_GROUND)
      nms_scene_error(L, "ground.profile", "needs 2 to %d vertices {x, y} (got %d)", NMS_MAX_GROUND, n);
    g->nvert = n;
    for (int i = 0; i < n; i++) {
      char f[64];
      snprintf(f, sizeof f, "ground.profile[%d]", i + 1);
      lua_rawgeti(L, pt, i + 1);
      read_vec2(L, -1, f, g->vert[i], WORLD_EXTENT);
      lua_pop(L, 1);
      if (i > 0 && g->vert[i][0] < g->vert[i - 1][0])
        nms_scene_error(L, f, "x must not decrease along the profile");
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  weight_scaled(L, m);
}

static void read_initial(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "initial", "initial", 1);
  int t = lua_gettop(L);
  static const char *const init_keys[] = {"root", "point", "pos", "angle_deg", "vx", "vy", "joints_deg", NULL};
  nms_check_keys(L, t, "initial", init_keys);
  nms_initial_def *in = &m->init;
  in->root_segment = seg_ref(L, m, t, "root", "initial.root");
  in->root_point = point_ref(L, m, in->root_segment, t, "point", "initial.point");
  lua_getfield(L, t, "pos");
  if (lua_isnil(L, -1)) in->root_pos[0] = in->root_pos[1] = 0;
  else read_vec2(L, -1, "initial.pos", in->root_pos, WORLD_EXTENT);
  lua_pop(L, 1);
  in->root_angle = nms_field_number(L, t, "angle_deg", "initial.angle_deg", 0, -360, 360, 0) * DEG;
  in->vx = nms_field_number(L, t, "vx", "initial.vx", 0, -50, 50, 0);
  in->vy = nms_field_number(L, t, "vy", "initial.vy", 0, -50, 50, 0);
  push_table(L, t, "joints_deg", "initial.joints_deg", 1);
  int jt = lua_gettop(L);
  for (int j = 0; j < m->njoint; j++) {
    char f[96];
    snprintf(f, sizeof f, "initial.joints_deg.%s", m->joint[j].name);
    if (m->joint[j].type == NMS_JOINT_SHEET) {
      /* a sheet starts unloaded, its two segments in line */
      in->joint_angle[j] = m->joint[j].offset;
      if (lua_getfield(L, jt, m->joint[j].name) != LUA_TNIL)
        nms_scene_error(L, f, "a sheet's angle is fixed by its joint (leave it out)");
      lua_pop(L, 1);
      continue;
    }
    in->joint_angle[j] = nms_field_number(L, jt, m->joint[j].name, f, 0, 0, 360, 1) * DEG;
  }
  lua_pushnil(L);
  while (lua_next(L, jt)) {
    if (lua_type(L, -2) != LUA_TSTRING || nms_model_find_joint(m, lua_tostring(L, -2)) < 0)
      nms_scene_error(L, "initial.joints_deg", "unknown joint '%s'",
                      lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?");
    lua_pop(L, 1);
  }
  lua_pop(L, 2);
}

static void read_limits_fall(lua_State *L, int sidx, nms_model *m) {
  m->limits.k = 0.3 * 180 / M_PI; /* 0.3 N m/deg, [MI] */
  m->limits.w_max = DEG;           /* 1 deg/s */
  m->limits.implicit_clamp = 1;
  if (push_table(L, sidx, "limits", "limits", 0)) {
    int t = lua_gettop(L);
    static const char *const lim_keys[] = {"k", "w_max", "clamp", "damping", NULL};
    nms_check_keys(L, t, "limits", lim_keys);
    m->limits.k = nms_field_number(L, t, "k", "limits.k", m->limits.k, 0, 1e7, 0);
    m->limits.w_max = nms_field_number(L, t, "w_max", "limits.w_max", m->limits.w_max, 1e-9, 1e3, 0);
    m->limits.implicit_clamp = nms_field_bool(L, t, "clamp", "limits.clamp", 1);
    /* damping = "clamp" (explicit, capped), "law" (explicit, bare), "motor" (implicit) */
    const char *d = nms_field_string(L, t, "damping", "limits.damping", NULL);
    if (d) {
      if (!strcmp(d, "clamp")) m->limits.implicit_clamp = 1, m->limits.motor = 0;
      else if (!strcmp(d, "law")) m->limits.implicit_clamp = 0, m->limits.motor = 0;
      else if (!strcmp(d, "motor")) m->limits.implicit_clamp = 0, m->limits.motor = 1;
      else nms_scene_error(L, "limits.damping", "must be \"clamp\", \"law\" or \"motor\" (got \"%s\")", d);
    }
    lua_pop(L, 1);
  }
  m->fall.joint_ranges = 1;
  m->fall.com_min_y = NAN;
  m->fall.com_min_height = NAN;
  m->fall.trunk_pitch_max = NAN;
  m->fall.hat_vx_min = NAN;
  m->fall.hat_segment = -1;
  if (push_table(L, sidx, "fall", "fall", 0)) {
    int t = lua_gettop(L);
    static const char *const fall_keys[] = {"joint_ranges", "com_min_y", "com_min_height", "trunk_pitch_max_deg",
                                            "hat_vx_min", "trunk", NULL};
    nms_check_keys(L, t, "fall", fall_keys);
    m->fall.joint_ranges = nms_field_bool(L, t, "joint_ranges", "fall.joint_ranges", 1);
    m->fall.com_min_y = nms_field_number(L, t, "com_min_y", "fall.com_min_y", NAN, -100, 100, 0);
    m->fall.hat_vx_min = nms_field_number(L, t, "hat_vx_min", "fall.hat_vx_min", NAN, -100, 100, 0);
    m->fall.com_min_height = nms_field_number(L, t, "com_min_height", "fall.com_min_height", NAN, -100, 100, 0);
    m->fall.trunk_pitch_max = nms_field_number(L, t, "trunk_pitch_max_deg", "fall.trunk_pitch_max_deg", NAN, 0, 180, 0) * M_PI / 180;
    const char *hat = nms_field_string(L, t, "trunk", "fall.trunk", NULL);
    if (hat) {
      m->fall.hat_segment = nms_model_find_segment(m, hat);
      char names[512];
      if (m->fall.hat_segment < 0)
        nms_scene_error(L, "fall.trunk", "unknown segment '%s' (segments: %s)", hat, name_list(m, 0, 0, names, sizeof names));
    }
    lua_pop(L, 1);
  }
  if (m->fall.hat_segment < 0) m->fall.hat_segment = nms_model_find_segment(m, "hat");
}

/* numerics = {muscle_lead = 0..1, muscle_substeps = n, muscle_solver = "bracket"|"newton",
 *             refine = n, refine_window_s = s} (engine/model.h nms_numerics_def) */
static void read_numerics(lua_State *L, int sidx, nms_model *m) {
  nms_numerics_def *n = &m->numerics;
  n->muscle_lead = 0;
  n->muscle_substeps = 0;
  n->muscle_solver = -1;
  n->refine = 1;
  n->refine_window = 0.005;
  n->refine_muscles = 0;
  n->delays = 0;
  n->contact_frac = 0;
  if (!push_table(L, sidx, "numerics", "numerics", 0)) return;
  int t = lua_gettop(L);
  static const char *const keys[] = {"muscle_lead", "muscle_substeps", "muscle_solver", "refine",
                                     "refine_window_s", "refine_muscles", "delays", "contact_timing", NULL};
  nms_check_keys(L, t, "numerics", keys);
  n->muscle_lead = nms_field_number(L, t, "muscle_lead", "numerics.muscle_lead", 0, 0, 1, 0);
  n->muscle_substeps =
      (int)nms_field_number(L, t, "muscle_substeps", "numerics.muscle_substeps", 0, 0, 1000, 0);
  const char *sv = nms_field_string(L, t, "muscle_solver", "numerics.muscle_solver", NULL);
  if (sv) {
    if (!strcmp(sv, "bracket")) n->muscle_solver = 0;
    else if (!strcmp(sv, "newton")) n->muscle_solver = 1;
    else nms_scene_error(L, "numerics.muscle_solver", "must be \"bracket\" or \"newton\" (got \"%s\")", sv);
  }
  n->refine = (int)nms_field_number(L, t, "refine", "numerics.refine", 1, 1, 64, 0);
  n->refine_window =
      nms_field_number(L, t, "refine_window_s", "numerics.refine_window_s", 0.005, 0, 1, 0);
  n->refine_muscles = nms_field_bool(L, t, "refine_muscles", "numerics.refine_muscles", 0);
  const char *dl = nms_field_string(L, t, "delays", "numerics.delays", NULL);
  if (dl) {
    if (!strcmp(dl, "step")) n->delays = 0;
    else if (!strcmp(dl, "mid")) n->delays = 1;
    else if (!strcmp(dl, "mid_all")) n->delays = 2;
    else nms_scene_error(L, "numerics.delays", "must be \"step\", \"mid\" or \"mid_all\" (got \"%s\")", dl);
  }
  const char *ct = nms_field_string(L, t, "contact_timing", "numerics.contact_timing", NULL);
  if (ct) {
    if (!strcmp(ct, "step")) n->contact_frac = 0;
    else if (!strcmp(ct, "fraction")) n->contact_frac = 1;
    else nms_scene_error(L, "numerics.contact_timing", "must be \"step\" or \"fraction\" (got \"%s\")", ct);
  }
  lua_pop(L, 1);
}

void nms_scene_read(lua_State *L, int idx, const char *source, nms_model *m) {
  idx = absidx(L, idx);
  memset(m, 0, sizeof *m);
  nms_scene_set_source(L, source);
  snprintf(m->source, sizeof m->source, "%s", source);
  if (!lua_istable(L, idx)) nms_scene_error(L, "scene", "must be a table (got %s)", luaL_typename(L, idx));
  static const char *const top_keys[] = {"name", "description", "dt", "gravity", "planar_joints",
                                         "joint_rows", "segments", "joints", "contacts", "ground",
                                         "limits", "fall", "initial", "actuation",
                                         "numerics", "meta", "robot", NULL}; /* meta, robot: free-form, for scripts */
  nms_check_keys(L, idx, "scene", top_keys);
  snprintf(m->name, sizeof m->name, "%s", nms_field_string(L, idx, "name", "name", "scene"));
  m->dt = nms_field_number(L, idx, "dt", "dt", 0.0005, 1e-6, 0.01, 0);
  m->gravity = nms_field_number(L, idx, "gravity", "gravity", 9.81, 0, 100, 0);
  m->planar_joints = nms_field_bool(L, idx, "planar_joints", "planar_joints", 1);
  const char *jr = nms_field_string(L, idx, "joint_rows", "joint_rows", "hinge");
  if (!strcmp(jr, "hinge")) m->joint_rows = NMS_JOINTS_HINGE;
  else if (!strcmp(jr, "point")) m->joint_rows = NMS_JOINTS_POINT;
  else nms_scene_error(L, "joint_rows", "must be \"hinge\" or \"point\" (got \"%s\")", jr);
  read_segments(L, idx, m);
  read_joints(L, idx, m);
  read_contacts(L, idx, m);
  nms_model_finish(m); /* total mass, needed by the ground defaults */
  read_ground(L, idx, m);
  read_limits_fall(L, idx, m);
  read_initial(L, idx, m);
  read_numerics(L, idx, m);
  nms_model_finish(m);
}
