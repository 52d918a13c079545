/* Tests of the one field reader (engine/sys/fields.h) on hand-made tables: the
 * defaults, each type, the one error format with path, range and unit,
 * unknown keys sorted whatever the table's traversal order, enums by name. */
#include <lauxlib.h>
#include <lualib.h>
#include <string.h>

#include "fields.h"
#include "test.h"

typedef struct box {
  double k, angle, pos[2];
  int n, on, mode;
  const char *label;
} box;

static const char *const MODE_NAMES[] = {"hill", "spring", "removed", NULL};
static const int MODE_VALUES[] = {10, 20, 30};

static const nms_field BOX_FIELDS[] = {
    {.key = "k", .type = NMS_FT_NUMBER, .offset = offsetof(box, k), .def = 5000, .lo = 0, .hi = 1e9, .unit = "N/m", .doc = "stiffness"},
    {.key = "angle_deg", .type = NMS_FT_NUMBER, .offset = offsetof(box, angle), .def = 90, .lo = -360, .hi = 360,
     .scale = 3.14159265358979323846 / 180, .unit = "deg", .doc = "an angle"},
    {.key = "pos", .type = NMS_FT_VEC2, .offset = offsetof(box, pos), .lo = -10, .hi = 10, .unit = "m", .doc = "a point"},
    NMS_F_INT("n", box, n, 3, 1, 64, "", "a count"),
    NMS_F_BOOL("on", box, on, 1, "a switch"),
    NMS_F_ENUM("mode", box, mode, 1, MODE_NAMES, MODE_VALUES, "a choice"),
    NMS_F_STR("label", box, label, "a name"),
    NMS_F_SUB("limits", "a subtable read by the caller"),
    NMS_F_END};

typedef struct lims {
  double lo, hi;
} lims;
static const nms_field LIM_FIELDS[] = {
    {.key = "lo", .type = NMS_FT_NUMBER, .offset = offsetof(lims, lo), .lo = -1, .hi = 0, .unit = "rad", .flags = NMS_FF_REQUIRED,
     .doc = "lower"},
    {.key = "hi", .type = NMS_FT_NUMBER, .offset = offsetof(lims, hi), .lo = 0, .hi = 1, .unit = "rad",
     .flags = NMS_FF_LO_OPEN | NMS_FF_HI_OPEN, .doc = "upper, open"},
    NMS_F_END};

/* reads the table returned by `chunk` into *b (after the defaults), and its
 * `limits` subtable into *l under the path "scene.joints[3].limits" */
static int read_box(lua_State *L) {
  box *b = lua_touserdata(L, 2);
  lims *l = lua_touserdata(L, 3);
  nms_field_set_source(L, "t.lua");
  nms_fields_read(L, 1, "scene.box", BOX_FIELDS, b);
  if (lua_getfield(L, 1, "limits") == LUA_TTABLE) nms_fields_read(L, -1, "scene.joints[3].limits", LIM_FIELDS, l);
  lua_pop(L, 1);
  return 0;
}

/* 1 if read, else 0 with the message in err */
static int run(lua_State *L, const char *chunk, box *b, lims *l, char *err, size_t n) {
  nms_fields_default(BOX_FIELDS, b);
  memset(l, 0, sizeof *l);
  err[0] = 0;
  int top = lua_gettop(L);
  if (luaL_dostring(L, chunk) != LUA_OK) {
    snprintf(err, n, "chunk: %s", lua_tostring(L, -1));
    lua_settop(L, top);
    return 0;
  }
  lua_pushcfunction(L, read_box);
  lua_insert(L, -2);
  lua_pushlightuserdata(L, b);
  lua_pushlightuserdata(L, l);
  int ok = lua_pcall(L, 3, 0, 0) == LUA_OK;
  if (!ok) snprintf(err, n, "%s", lua_tostring(L, -1));
  lua_settop(L, top);
  return ok;
}

#define EXPECT_ERR(chunk, want)                                                      \
  do {                                                                               \
    CHECK(!run(L, chunk, &b, &l, err, sizeof err));                                  \
    if (strcmp(err, want)) nmt_fail(__FILE__, __LINE__, "got  %s\n  want %s", err, want); \
  } while (0)

NMT_TEST(fields_defaults_and_values) {
  lua_State *L = luaL_newstate();
  box b;
  lims l;
  char err[1024];
  /* an empty table: every default, the angle's scaled like a given one */
  CHECK(run(L, "return {}", &b, &l, err, sizeof err));
  CHECK(b.k == 5000 && b.n == 3 && b.on == 1 && b.mode == 20 && b.label == NULL);
  CHECK(b.angle == 90 * (3.14159265358979323846 / 180));
  /* given values stored, converted, enum by name to its value */
  CHECK(run(L, "return {k = 0, angle_deg = -45, pos = {1, -2}, n = 7.9, on = false, mode = 'removed', label = 'x',"
               " limits = {lo = -0.5, hi = 0.5}}",
            &b, &l, err, sizeof err));
  CHECK(b.k == 0 && b.angle == -45 * (3.14159265358979323846 / 180) && b.pos[0] == 1 && b.pos[1] == -2);
  CHECK(b.n == 7); /* truncated toward zero, as a C cast does */
  CHECK(b.on == 0 && b.mode == 30);
  CHECK(l.lo == -0.5 && l.hi == 0.5);
  /* the range ends: closed ends accepted */
  CHECK(run(L, "return {k = 1e9, n = 64, limits = {lo = -1}}", &b, &l, err, sizeof err));
  CHECK(b.k == 1e9 && b.n == 64 && l.lo == -1);
  lua_close(L);
}

NMT_TEST(fields_error_format) {
  lua_State *L = luaL_newstate();
  box b;
  lims l;
  char err[1024];
  /* one format: source, path, problem with range and unit */
  EXPECT_ERR("return {k = -5}", "t.lua: scene.box.k: must be a number in [0, 1e+09] N/m (got -5)");
  EXPECT_ERR("return {k = 0/0}", "t.lua: scene.box.k: must be a finite number in [0, 1e+09] N/m (got nan)");
  EXPECT_ERR("return {k = 1e400}", "t.lua: scene.box.k: must be a finite number in [0, 1e+09] N/m (got inf)");
  EXPECT_ERR("return {k = '5'}", "t.lua: scene.box.k: must be a number in [0, 1e+09] N/m (got string)");
  EXPECT_ERR("return {n = 65}", "t.lua: scene.box.n: must be an integer in [1, 64] (got 65)");
  EXPECT_ERR("return {on = 1}", "t.lua: scene.box.on: must be true or false (got number)");
  EXPECT_ERR("return {label = 3}", "t.lua: scene.box.label: must be a string (got number)");
  EXPECT_ERR("return {pos = {1, 20}}", "t.lua: scene.box.pos: y must be in [-10, 10] m (got 20)");
  EXPECT_ERR("return {pos = 3}", "t.lua: scene.box.pos: must be a pair {x, y} in m");
  /* enums by name, the names listed */
  EXPECT_ERR("return {mode = 'hil'}", "t.lua: scene.box.mode: must be \"hill\", \"spring\" or \"removed\" (got \"hil\")");
  EXPECT_ERR("return {mode = 1}", "t.lua: scene.box.mode: must be \"hill\", \"spring\" or \"removed\" (got number)");
  /* a nested path; required; open ends */
  EXPECT_ERR("return {limits = {lo = 0.5}}", "t.lua: scene.joints[3].limits.lo: must be a number in [-1, 0] rad (got 0.5)");
  EXPECT_ERR("return {limits = {}}", "t.lua: scene.joints[3].limits.lo: missing (a number in [-1, 0] rad)");
  EXPECT_ERR("return {limits = {lo = 0, hi = 1}}", "t.lua: scene.joints[3].limits.hi: must be a number in (0, 1) rad (got 1)");
  EXPECT_ERR("return {limits = {lo = 0, hi = 0}}", "t.lua: scene.joints[3].limits.hi: must be a number in (0, 1) rad (got 0)");
  EXPECT_ERR("return 3", "t.lua: scene.box: must be a table (got number)");
  lua_close(L);
}

NMT_TEST(fields_unknown_keys_sorted) {
  lua_State *L = luaL_newstate();
  box b;
  lims l;
  char err[1024];
  const char *want =
      "t.lua: scene.box: unknown fields 'alpha', 'zeta' (fields: k, angle_deg, pos, n, on, mode, label, limits)";
  /* the same two unknown keys inserted in either order, among filler that
   * changes the hash part's layout: the same message every time */
  EXPECT_ERR("return {zeta = 1, alpha = 2}", want);
  EXPECT_ERR("return {alpha = 2, zeta = 1}", want);
  EXPECT_ERR("local t = {k = 1, n = 2, on = true} t.zeta = 1 t.alpha = 2 return t", want);
  EXPECT_ERR("local t = {} for i = 1, 40 do t['label'] = 'x' end t.alpha = 2 t.mode = 'hill' t.zeta = 3 return t", want);
  /* one unknown key one edit from a field: did you mean */
  EXPECT_ERR("return {agnle_deg = 3}",
             "t.lua: scene.box: unknown field 'agnle_deg'; did you mean 'angle_deg'? (fields: k, angle_deg, pos, n, on, mode, "
             "label, limits)");
  /* numeric keys are the caller's (an array part) */
  CHECK(run(L, "return {1, 2, k = 3}", &b, &l, err, sizeof err));
  CHECK(b.k == 3);
  lua_close(L);
}

static int markdown(lua_State *L) {
  luaL_Buffer buf;
  luaL_buffinit(L, &buf);
  nms_fields_markdown(&buf, BOX_FIELDS);
  luaL_pushresult(&buf);
  return 1;
}

NMT_TEST(fields_markdown_rows) {
  lua_State *L = luaL_newstate();
  lua_pushcfunction(L, markdown);
  CHECK(lua_pcall(L, 0, 1, 0) == LUA_OK);
  const char *md = lua_tostring(L, -1);
  CHECK(md && strstr(md, "| field | type | default | range | what |\n|---|---|---|---|---|\n") == md);
  CHECK(md && strstr(md, "| `k` | number | 5000 | [0, 1e+09] N/m | stiffness |\n"));
  CHECK(md && strstr(md, "| `mode` | name | `\"spring\"` | \"hill\", \"spring\" or \"removed\" | a choice |\n"));
  CHECK(md && strstr(md, "| `n` | integer | 3 | [1, 64] | a count |\n"));
  CHECK(md && strstr(md, "| `pos` | {x, y} | - | [-10, 10] m each | a point |\n"));
  lua_close(L);
}
