/* Scene table parser and validator (see scene.h). The plain fields of each
 * table are rows of a field table (engine/sys/fields.h): type, default, range,
 * unit, doc, read and checked by one reader and printed into docs/SCENES.md
 * by the same rows; lists and references by name are read here. */
#include "scene.h"

#include <lauxlib.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"

void nms_scene_set_source(lua_State *L, const char *source) { nms_field_set_source(L, source); }

static int absidx(lua_State *L, int i) { return i > 0 || i <= LUA_REGISTRYINDEX ? i : lua_gettop(L) + i + 1; }

/* pushes t[key] and checks it is a table (or nil when optional); returns 1 if a table */
static int push_table(lua_State *L, int tidx, const char *key, const char *path, int required) {
  tidx = absidx(L, tidx);
  lua_getfield(L, tidx, key);
  if (lua_istable(L, -1)) return 1;
  if (lua_isnil(L, -1) && !required) {
    lua_pop(L, 1);
    return 0;
  }
  nms_field_error(L, path, "must be a table (got %s)", luaL_typename(L, -1));
  return 0;
}

static void copy_name(lua_State *L, char *dst, const char *src, const char *path) {
  if (strlen(src) >= NMS_NAME) nms_field_error(L, path, "name '%s' is longer than %d", src, NMS_NAME - 1);
  snprintf(dst, NMS_NAME, "%s", src);
}

/* The scene's size: points and centres of mass in a segment's frame lie
 * within SEG_EXTENT of its origin (the longest segment allowed), world
 * coordinates (initial position, ground profile) within WORLD_EXTENT of the
 * origin (the default ground's half length). Farther is no walker: ODE
 * fails on it (a non-normalisable rotation) instead of simulating it. */
#define SEG_EXTENT 100.0
#define WORLD_EXTENT 1000.0

static const double DEG = M_PI / 180;

/* ---- the field tables ---- */

/* sides: left/right/centre and their short forms; a joint's or contact's leg
 * stores centre as -1 (none) */
static const char *const SIDE_NAMES[] = {"left", "l", "right", "r", "centre", "center", "none", NULL};
static const int SIDE_VALUES[] = {0, 0, 1, 1, 2, 2, 2};
static const int LEG_VALUES[] = {0, 0, 1, 1, -1, -1, -1};

static const char *const JOINT_ROWS_NAMES[] = {"hinge", "point", NULL};
static const int JOINT_ROWS_VALUES[] = {NMS_JOINTS_HINGE, NMS_JOINTS_POINT};

static const nms_field SCENE_FIELDS[] = {
    {.key = "name", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .doc = "the model's name (in `summary.json` as `model`)", .def_doc = "`\"scene\"`"},
    {.key = "description", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .doc = "free text"},
    {.key = "dt", .type = NMS_FT_NUMBER, .offset = offsetof(nms_model, dt), .def = 0.0005, .lo = 1e-8, .hi = 0.01, .unit = "s", .doc = "the fixed step (with numerics.adaptive: the smallest step)"},
    {.key = "gravity", .type = NMS_FT_NUMBER, .offset = offsetof(nms_model, gravity), .def = 9.81, .lo = 0, .hi = 100, .unit = "m/s^2", .doc = "gravity, towards -y"},
    NMS_F_BOOL("planar_joints", nms_model, planar_joints, 1, "a Plane2D joint on every body"),
    NMS_F_ENUM("joint_rows", nms_model, joint_rows, 0, JOINT_ROWS_NAMES, JOINT_ROWS_VALUES,
               "`\"point\"`: pins of 3 ODE rows plus an exact projection onto the sagittal plane; `\"hinge\"`: 5-row hinges"),
    NMS_F_SUB("segments", "the bodies (below)"),
    NMS_F_SUB("joints", "the joints, a tree (below)"),
    NMS_F_SUB("contacts", "the points that touch the ground (below)"),
    NMS_F_SUB("ground", "the ground (below)"),
    NMS_F_SUB("limits", "Geyer's soft joint stops (below)"),
    NMS_F_SUB("fall", "when a run ends as \"fell\" (below)"),
    NMS_F_SUB("initial", "the initial pose and speed (below)"),
    NMS_F_SUB("actuation", "defaults for `nms.muscles.attach` (below)"),
    NMS_F_SUB("numerics", "how a step is integrated beyond its size (below)"),
    NMS_F_SUB("meta", "free-form, for scripts"),
    NMS_F_SUB("robot", "free-form, for scripts"),
    NMS_F_END};

static const nms_field SEGMENT_FIELDS[] = {
    {.key = "name", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "unique segment name"},
    {.key = "mass", .type = NMS_FT_NUMBER, .offset = offsetof(nms_segment_def, mass), .lo = 1e-6, .hi = 1e6, .unit = "kg", .flags = NMS_FF_REQUIRED, .doc = "mass"},
    {.key = "inertia", .type = NMS_FT_NUMBER, .offset = offsetof(nms_segment_def, inertia), .lo = 1e-9, .hi = 1e6, .unit = "kg m^2", .flags = NMS_FF_REQUIRED, .doc = "moment of inertia about the CoM"},
    {.key = "length", .type = NMS_FT_NUMBER, .offset = offsetof(nms_segment_def, length), .lo = 1e-6, .hi = 100, .unit = "m", .flags = NMS_FF_REQUIRED, .doc = "length (drawing)"},
    {.key = "com", .type = NMS_FT_VEC2, .offset = offsetof(nms_segment_def, com), .lo = -SEG_EXTENT, .hi = SEG_EXTENT, .unit = "m", .flags = NMS_FF_REQUIRED, .doc = "centre of mass in the segment frame"},
    NMS_F_ENUM("side", nms_segment_def, side, 4, SIDE_NAMES, SIDE_VALUES, "drawing and legs"),
    {.key = "points", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED,
     .doc = "named points `{ name = {x, y} }` in the segment frame, each in [-100, 100] m (at most 8)"},
    NMS_F_END};

static const char *const JOINT_TYPE_NAMES[] = {"pin", "sheet", NULL};
static const int JOINT_TYPE_VALUES[] = {NMS_JOINT_PIN, NMS_JOINT_SHEET};
static const char *const JOINT_KIND_NAMES[] = {"ankle", "knee", "hip", "other", NULL}; /* nms_joint_kind_names + other */
static const int JOINT_KIND_VALUES[] = {0, 1, 2, -1};

static const nms_field JOINT_FIELDS[] = {
    {.key = "name", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "unique joint name"},
    NMS_F_ENUM("type", nms_joint_def, type, 0, JOINT_TYPE_NAMES, JOINT_TYPE_VALUES,
               "a hinge about z (angle = offset + alpha_a - alpha_b), or Geyer's thigh load sheet"),
    {.key = "a", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "segment a (a name)"},
    {.key = "pa", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the point of a where they join"},
    {.key = "b", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "segment b (a name)"},
    {.key = "pb", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the point of b where they join"},
    {.key = "offset_deg", .type = NMS_FT_NUMBER, .offset = offsetof(nms_joint_def, offset), .def = 0, .lo = -360, .hi = 360, .scale = M_PI / 180, .unit = "deg", .doc = "added to the angle (180 for Geyer's knee and hip)"},
    NMS_F_ENUM("kind", nms_joint_def, kind, 3, JOINT_KIND_NAMES, JOINT_KIND_VALUES, "which leg joint it is (muscles, reflexes, recorded columns)"),
    NMS_F_ENUM("leg", nms_joint_def, leg, 6, SIDE_NAMES, LEG_VALUES, "whose leg"),
    {.key = "limits_deg", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .unit = "deg", .doc = "`{lo, hi}` Geyer's soft stops, each in [-720, 720] (`false` for none)", .def_doc = "none"},
    {.key = "range_deg", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .unit = "deg", .doc = "`{lo, hi}`: the run ends (\"fell\") when the angle leaves it", .def_doc = "none"},
    NMS_F_SUB("sheet", "`type = \"sheet\"` only: `{ k, v_p }` (below)"),
    NMS_F_END};

static const nms_field SHEET_FIELDS[] = {
    {.key = "k", .type = NMS_FT_NUMBER, .offset = offsetof(nms_joint_def, sheet_k), .lo = 1.0, .hi = 1e9, .unit = "N/m", .flags = NMS_FF_REQUIRED, .doc = "axial stiffness"},
    {.key = "v_p", .type = NMS_FT_NUMBER, .offset = offsetof(nms_joint_def, sheet_v), .lo = 1e-6, .hi = 1e6, .unit = "m/s", .flags = NMS_FF_REQUIRED, .doc = "v_p of the damping factor 1 + sgn(x) x'/v_p"},
    NMS_F_END};

static const nms_field CONTACT_FIELDS[] = {
    {.key = "segment", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the segment (a name)"},
    {.key = "point", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "its point that touches the ground"},
    NMS_F_ENUM("leg", nms_contact_def, leg, 6, SIDE_NAMES, LEG_VALUES, "whose ground sensor it is"),
    NMS_F_BOOL("heel", nms_contact_def, heel, 0, "the heel (the paper's spring engagement needs heel and ball down)"),
    NMS_F_END};

static const char *const GROUND_MODEL_NAMES[] = {"geyer", "ode", NULL};
static const int GROUND_MODEL_VALUES[] = {NMS_GROUND_GEYER, NMS_GROUND_ODE};
static const char *const INTEGRATION_NAMES[] = {"implicit", "explicit", NULL};
static const int INTEGRATION_VALUES[] = {NMS_INTEGRATE_IMPLICIT, NMS_INTEGRATE_EXPLICIT};
static const char *const FRICTION_NAMES[] = {"geyer", "dragged", "latch", NULL};
static const int FRICTION_VALUES[] = {NMS_FRICTION_GEYER, NMS_FRICTION_DRAGGED, NMS_FRICTION_LATCH};

#define GROUND_NUM(k, d, l, h, u, dc, dd, fl) \
  {.key = #k, .type = NMS_FT_NUMBER, .offset = offsetof(nms_ground_def, k), .def = d, .lo = l, .hi = h, .unit = u, .doc = dc, .def_doc = dd, .flags = fl}
static const nms_field GROUND_FIELDS[] = {
    NMS_F_ENUM("model", nms_ground_def, model, 0, GROUND_MODEL_NAMES, GROUND_MODEL_VALUES, "Geyer's spring-damper law or ODE collision"),
    NMS_F_ENUM("integration", nms_ground_def, integration, 0, INTEGRATION_NAMES, INTEGRATION_VALUES, "geyer: as ODE rows (implicit) or as forces (explicit)"),
    NMS_F_ENUM("friction", nms_ground_def, friction, 0, FRICTION_NAMES, FRICTION_VALUES,
               "geyer: Geyer's stick/slide law with its switches located inside the step (geyer), a sticking spring bounded by mu_slide F_n (dragged), or the stick/slide flip-flop tested once per step with an implicit Coulomb slide (latch)"),
    GROUND_NUM(k_y, 0, 1, 1e9, "N/m", "geyer: vertical stiffness (geyer2010.md 4)", "M g / 1 cm", NMS_FF_NO_DEFAULT),
    GROUND_NUM(v_y_max, 0, 1e-6, 100, "m/s", "geyer: vertical damping speed", "0.03", NMS_FF_NO_DEFAULT),
    GROUND_NUM(k_x, 0, 1, 1e9, "N/m", "geyer: horizontal (stiction) stiffness", "M g / 10 cm", NMS_FF_NO_DEFAULT),
    GROUND_NUM(v_x_max, 0, 1e-6, 100, "m/s", "geyer: horizontal damping speed", "0.03", NMS_FF_NO_DEFAULT),
    GROUND_NUM(mu_slide, 0, 0, 10, "", "geyer: sliding friction coefficient", "0.8", NMS_FF_NO_DEFAULT),
    GROUND_NUM(mu_stick, 0, 0, 10, "", "geyer: sticking friction coefficient", "0.9", NMS_FF_NO_DEFAULT),
    GROUND_NUM(v_lim, 0, 0, 10, "m/s", "geyer: slide-to-stick speed", "0.01", NMS_FF_NO_DEFAULT),
    GROUND_NUM(stiffness, 0, 1, 1e9, "N/m", "ode: contact stiffness", "M g / 1 cm", NMS_FF_NO_DEFAULT),
    GROUND_NUM(damping, 2000, 0, 1e9, "N s/m", "ode: contact damping", NULL, 0),
    GROUND_NUM(mu, 0.9, 0, 10, "", "ode: friction coefficient", NULL, 0),
    GROUND_NUM(radius, 0.005, 1e-5, 1, "m", "ode: contact sphere radius", NULL, 0),
    GROUND_NUM(belt_speed, 0, -20, 20, "m/s", "the surface moves towards -x (a treadmill)", NULL, 0),
    {.key = "profile", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .unit = "m",
     .doc = "a polyline `{ {x, y}, ... }` of 2 to 64 vertices in [-1000, 1000] m, x not decreasing (equal x = a step)", .def_doc = "flat at y = 0"},
    NMS_F_END};

static const char *const LIMIT_DAMPING_NAMES[] = {"clamp", "law", "motor", NULL};
static const nms_field LIMITS_FIELDS[] = {
    {.key = "k", .type = NMS_FT_NUMBER, .offset = offsetof(nms_limits_def, k), .def = 0.3 * 180 / M_PI, .lo = 0, .hi = 1e7, .unit = "N m/rad", .def_doc = "0.3 N m/deg", .doc = "stop stiffness ([MI])"},
    {.key = "w_max", .type = NMS_FT_NUMBER, .offset = offsetof(nms_limits_def, w_max), .def = M_PI / 180, .lo = 1e-9, .hi = 1e3, .unit = "rad/s", .def_doc = "1 deg/s", .doc = "stop damping speed"},
    NMS_F_BOOL("clamp", nms_limits_def, implicit_clamp, 1, "cap the damping so it cannot reverse the joint rate in a step"),
    {.key = "damping", .type = NMS_FT_ENUM, .offset = NMS_NO_OFFSET, .names = LIMIT_DAMPING_NAMES, .def_doc = "from `clamp`",
     .doc = "`\"clamp\"` (explicit, capped), `\"law\"` (explicit, bare) or `\"motor\"` (implicit, an ODE motor row); overrides `clamp`"},
    NMS_F_END};

static const nms_field FALL_FIELDS[] = {
    NMS_F_BOOL("joint_ranges", nms_fall_def, joint_ranges, 1, "stop when a joint leaves its `range_deg`"),
    {.key = "com_min_y", .type = NMS_FT_NUMBER, .offset = offsetof(nms_fall_def, com_min_y), .def = NAN, .lo = -100, .hi = 100, .unit = "m", .doc = "stop when the CoM falls below"},
    {.key = "com_min_height", .type = NMS_FT_NUMBER, .offset = offsetof(nms_fall_def, com_min_height), .def = NAN, .lo = -100, .hi = 100, .unit = "m", .doc = "stop when the CoM is less than this above the ground under it"},
    {.key = "trunk_pitch_max_deg", .type = NMS_FT_NUMBER, .offset = offsetof(nms_fall_def, trunk_pitch_max), .def = NAN, .lo = 0, .hi = 180, .unit = "deg", .doc = "stop when the trunk leans more than this from upright"},
    {.key = "hat_vx_min", .type = NMS_FT_NUMBER, .offset = offsetof(nms_fall_def, hat_vx_min), .def = NAN, .lo = -100, .hi = 100, .unit = "m/s", .doc = "stop when the trunk's forward speed falls below"},
    {.key = "trunk", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .def_doc = "`\"hat\"` if there is one", .doc = "which segment is the trunk"},
    NMS_F_END};

static const nms_field INITIAL_FIELDS[] = {
    {.key = "root", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the segment placed first"},
    {.key = "point", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "its point put at `pos`"},
    {.key = "pos", .type = NMS_FT_VEC2, .offset = offsetof(nms_initial_def, root_pos), .lo = -WORLD_EXTENT, .hi = WORLD_EXTENT, .unit = "m", .def_doc = "{0, 0}", .doc = "the point's world position"},
    {.key = "angle_deg", .type = NMS_FT_NUMBER, .offset = offsetof(nms_initial_def, root_angle), .def = 0, .lo = -360, .hi = 360, .scale = M_PI / 180, .unit = "deg", .doc = "the root segment's world angle"},
    {.key = "vx", .type = NMS_FT_NUMBER, .offset = offsetof(nms_initial_def, vx), .def = 0, .lo = -50, .hi = 50, .unit = "m/s", .doc = "the whole body's initial velocity, x"},
    {.key = "vy", .type = NMS_FT_NUMBER, .offset = offsetof(nms_initial_def, vy), .def = 0, .lo = -50, .hi = 50, .unit = "m/s", .doc = "the whole body's initial velocity, y"},
    {.key = "joints_deg", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .unit = "deg",
     .doc = "`{ name = deg }`: every pin joint's angle, in [0, 360] (a sheet's is fixed: leave it out)"},
    NMS_F_END};

static const char *const SOLVER_NAMES[] = {"bracket", "newton", NULL};
static const char *const DELAYS_NAMES[] = {"step", "mid", "mid_all", NULL};
static const char *const CONTACT_TIMING_NAMES[] = {"step", "fraction", NULL};
static const nms_field NUMERICS_FIELDS[] = {
    {.key = "muscle_lead", .type = NMS_FT_NUMBER, .offset = offsetof(nms_numerics_def, muscle_lead), .def = 0, .lo = 0, .hi = 1, .unit = "",
     .doc = "MTU lengths at phi + lead h omega: 0 the angles at the step's start, 1 a prediction of its end"},
    NMS_F_INT("muscle_substeps", nms_numerics_def, muscle_substeps, 0, 0, 1000, "", "CE sub-steps per step (0: each muscle's own `substeps`)"),
    {.key = "muscle_solver", .type = NMS_FT_ENUM, .offset = offsetof(nms_numerics_def, muscle_solver), .names = SOLVER_NAMES, .flags = NMS_FF_NO_DEFAULT,
     .def_doc = "each muscle's own", .doc = "the CE velocity solver of every muscle"},
    NMS_F_INT("refine", nms_numerics_def, refine, 1, 1, 64, "", "physics sub-steps of a step in which a contact may arrive (1: off)"),
    {.key = "refine_window_s", .type = NMS_FT_NUMBER, .offset = offsetof(nms_numerics_def, refine_window), .def = 0.005, .lo = 0, .hi = 1, .unit = "s",
     .doc = "how long after a touch-down steps stay refined"},
    NMS_F_BOOL("refine_muscles", nms_numerics_def, refine_muscles, 0, "sub-step the MTUs (not the reflexes) with the physics"),
    NMS_F_ENUM("delays", nms_numerics_def, delays, 0, DELAYS_NAMES, NULL, "when the reflex delay lines are sampled"),
    NMS_F_ENUM("contact_timing", nms_numerics_def, contact_frac, 0, CONTACT_TIMING_NAMES, NULL, "a contact flag per step, or the fraction of the step in contact"),
    NMS_F_SUB("adaptive", "a variable, error-controlled step (below; absent: the fixed step dt)"),
    NMS_F_END};

/* numerics.adaptive (engine/sim_adaptive.c): the steps are h_min 2^k up to h_max */
#define ADAPT(m) offsetof(nms_numerics_def, adaptive.m)
static const nms_field ADAPTIVE_FIELDS[] = {
    {.key = "rtol", .type = NMS_FT_NUMBER, .offset = ADAPT(rtol), .def = 1e-3, .lo = 0, .hi = 1, .flags = NMS_FF_LO_OPEN, .unit = "",
     .doc = "relative tolerance of each state component's error per step"},
    {.key = "atol", .type = NMS_FT_NUMBER, .offset = ADAPT(atol), .def = 1e-4, .lo = 0, .hi = 1e3, .flags = NMS_FF_LO_OPEN, .unit = "",
     .doc = "absolute tolerance (in the component's SI unit)"},
    {.key = "h_min", .type = NMS_FT_NUMBER, .offset = NMS_NO_OFFSET, .lo = 1e-9, .hi = 1, .unit = "s", .def_doc = "the scene's dt",
     .doc = "the smallest step: the scene's dt (the grid of the delay lines and the step counter)"},
    {.key = "h_max", .type = NMS_FT_NUMBER, .offset = ADAPT(h_max), .def = NAN, .lo = 1e-9, .hi = 1, .unit = "s", .flags = NMS_FF_REQUIRED,
     .doc = "the largest step: the scene's dt times a power of 2 (at most 2^16)"},
    NMS_F_END};
#undef ADAPT

const nms_field *nms_scene_fields(void) { return SCENE_FIELDS; }
const nms_field *nms_segment_fields(void) { return SEGMENT_FIELDS; }
const nms_field *nms_joint_fields(void) { return JOINT_FIELDS; }
const nms_field *nms_sheet_fields(void) { return SHEET_FIELDS; }
const nms_field *nms_contact_fields(void) { return CONTACT_FIELDS; }
const nms_field *nms_ground_fields(void) { return GROUND_FIELDS; }
const nms_field *nms_limits_fields(void) { return LIMITS_FIELDS; }
const nms_field *nms_fall_fields(void) { return FALL_FIELDS; }
const nms_field *nms_initial_fields(void) { return INITIAL_FIELDS; }
const nms_field *nms_numerics_fields(void) { return NUMERICS_FIELDS; }
const nms_field *nms_adaptive_fields(void) { return ADAPTIVE_FIELDS; }

/* ---- lists and references ---- */

/* item i (0-based) of the list at stack index t: pushed, named
 * "<list>[i+1]" in p (64 bytes), its fields defaulted and read into base;
 * returns its stack index */
static int read_item(lua_State *L, int t, int i, const char *list, char *p, const nms_field *tab,
                     void *base) {
  snprintf(p, 64, "%s[%d]", list, i + 1);
  lua_rawgeti(L, t, i + 1);
  nms_fields_default(tab, base);
  nms_fields_read(L, -1, p, tab, base);
  return lua_gettop(L);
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
    if (lua_type(L, -2) != LUA_TSTRING) nms_field_error(L, p, "keys must be point names");
    if (n >= NMS_MAX_POINTS) nms_field_error(L, p, "at most %d points", NMS_MAX_POINTS);
    names[n++] = lua_tostring(L, -2);
    lua_pop(L, 1);
  }
  qsort(names, (size_t)n, sizeof names[0], cmp_str);
  sd->npoints = n;
  static const nms_field pt = {.key = "", .type = NMS_FT_VEC2, .offset = 0, .lo = -SEG_EXTENT, .hi = SEG_EXTENT,
                               .unit = "m", .flags = NMS_FF_REQUIRED};
  for (int i = 0; i < n; i++) {
    char pp[200];
    snprintf(pp, sizeof pp, "%s.%s", p, names[i]);
    copy_name(L, sd->points[i].name, names[i], pp);
    lua_getfield(L, t, names[i]);
    nms_field_read_value(L, -1, pp, &pt, sd->points[i].p);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

static void read_segments(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "segments", "segments", 1);
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n < 1 || n > NMS_MAX_SEGMENTS)
    nms_field_error(L, "segments", "needs 1 to %d segments (got %d)", NMS_MAX_SEGMENTS, n);
  m->nseg = n;
  for (int i = 0; i < n; i++) {
    char p[64], f[96];
    nms_segment_def *sd = &m->seg[i];
    read_item(L, t, i, "segments", p, SEGMENT_FIELDS, sd);
    const char *name = nms_field_string(L, -1, "name", nms_field_path(f, sizeof f, p, "name"), NULL);
    copy_name(L, sd->name, name, f);
    for (int k = 0; k < i; k++)
      if (!strcmp(m->seg[k].name, sd->name)) nms_field_error(L, f, "duplicate segment '%s'", name);
    read_points(L, lua_gettop(L), p, sd);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* "a, b, c": the segment names (kind 0), the point names of segment seg (kind 1)
 * or the joint names (kind 2) */
static const char *name_list(const nms_model *m, int kind, int seg, char *buf, size_t n) {
  size_t len = 0;
  buf[0] = 0;
  int cnt = kind == 1 ? m->seg[seg].npoints : kind == 2 ? m->njoint : m->nseg;
  for (int i = 0; i < cnt && len + 2 < n; i++) {
    const char *s = kind == 1 ? m->seg[seg].points[i].name : kind == 2 ? m->joint[i].name : m->seg[i].name;
    int w = snprintf(buf + len, n - len, "%s%s", i ? ", " : "", s);
    if (w < 0) break;
    len += (size_t)w;
  }
  return buf;
}

static int seg_ref(lua_State *L, const nms_model *m, int tidx, const char *key, const char *path) {
  const char *name = nms_field_string(L, tidx, key, path, NULL);
  if (!name) nms_field_error(L, path, "missing (a segment name)");
  int s = nms_model_find_segment(m, name);
  char names[512];
  if (s < 0) nms_field_error(L, path, "unknown segment '%s' (segments: %s)", name, name_list(m, 0, 0, names, sizeof names));
  return s;
}

static int point_ref(lua_State *L, const nms_model *m, int seg, int tidx, const char *key,
                     const char *path) {
  const char *name = nms_field_string(L, tidx, key, path, NULL);
  if (!name) nms_field_error(L, path, "missing (a point name of segment '%s')", m->seg[seg].name);
  int p = nms_model_find_point(m, seg, name);
  char names[512];
  if (p < 0)
    nms_field_error(L, path, "segment '%s' has no point '%s' (points: %s)", m->seg[seg].name, name,
                    name_list(m, 1, seg, names, sizeof names));
  return p;
}

int nms_scene_joint_index(lua_State *L, const nms_model *m, const char *name, const char *path) {
  int j = nms_model_find_joint(m, name);
  char names[512];
  if (j < 0) nms_field_error(L, path, "unknown joint '%s' (joints: %s)", name, name_list(m, 2, 0, names, sizeof names));
  return j;
}

int nms_scene_joint_ref(lua_State *L, const nms_model *m, int tidx, const char *key, const char *path) {
  const char *name = nms_field_string(L, tidx, key, path, NULL);
  if (!name) nms_field_error(L, path, "missing (a joint name)");
  return nms_scene_joint_index(L, m, name, path);
}

/* optional {lo, hi} pair in degrees, either element may be false/nil for none */
static void read_deg_pair(lua_State *L, int tidx, const char *key, const char *path, double *lo,
                          double *hi) {
  *lo = *hi = NAN;
  if (!push_table(L, tidx, key, path, 0)) return;
  for (int k = 0; k < 2; k++) {
    lua_rawgeti(L, -1, k + 1);
    if (lua_isnumber(L, -1)) {
      double v = lua_tonumber(L, -1);
      if (!isfinite(v) || v < -720 || v > 720)
        nms_field_error(L, path, "%s must be a finite number in [-720, 720] deg (got %g)", k ? "hi" : "lo", v);
      if (k) *hi = v * DEG;
      else *lo = v * DEG;
    } else if (!lua_isnil(L, -1) && !(lua_isboolean(L, -1) && !lua_toboolean(L, -1))) {
      nms_field_error(L, path, "must be {lo_deg, hi_deg} (use false for none)");
    }
    lua_pop(L, 1);
  }
  if (!isnan(*lo) && !isnan(*hi) && *lo >= *hi) nms_field_error(L, path, "lo must be below hi");
  lua_pop(L, 1);
}

/* type = "pin" (default) or "sheet" with sheet = {k = N/m, v_p = m/s}
 * (Geyer's thigh load sheet, model.h) */
static void read_sheet(lua_State *L, int ti, const char *p, nms_joint_def *jd) {
  char f[96];
  snprintf(f, sizeof f, "%s.sheet", p);
  int has = push_table(L, ti, "sheet", f, jd->type == NMS_JOINT_SHEET);
  if (!has) return;
  if (jd->type != NMS_JOINT_SHEET) nms_field_error(L, f, "only a joint of type \"sheet\" has one");
  if (jd->kind >= 0 || !isnan(jd->lim_lo) || !isnan(jd->lim_hi) || !isnan(jd->range_lo) ||
      !isnan(jd->range_hi))
    nms_field_error(L, p, "a sheet has no kind, limits_deg or range_deg");
  nms_fields_read(L, -1, f, SHEET_FIELDS, jd);
  lua_pop(L, 1);
}

static void read_joints(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "joints", "joints", 1);
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n > NMS_MAX_JOINTS || n != m->nseg - 1)
    nms_field_error(L, "joints", "a tree of %d segments needs %d joints (got %d)", m->nseg,
                    m->nseg - 1, n);
  m->njoint = n;
  for (int j = 0; j < n; j++) {
    char p[64], f[96];
    nms_joint_def *jd = &m->joint[j];
    int ti = read_item(L, t, j, "joints", p, JOINT_FIELDS, jd);
    const char *name = nms_field_string(L, ti, "name", nms_field_path(f, sizeof f, p, "name"), NULL);
    copy_name(L, jd->name, name, f);
    jd->a = seg_ref(L, m, ti, "a", nms_field_path(f, sizeof f, p, "a"));
    jd->pa = point_ref(L, m, jd->a, ti, "pa", nms_field_path(f, sizeof f, p, "pa"));
    jd->b = seg_ref(L, m, ti, "b", nms_field_path(f, sizeof f, p, "b"));
    jd->pb = point_ref(L, m, jd->b, ti, "pb", nms_field_path(f, sizeof f, p, "pb"));
    if (jd->a == jd->b) nms_field_error(L, p, "a and b are the same segment");
    read_deg_pair(L, ti, "limits_deg", nms_field_path(f, sizeof f, p, "limits_deg"), &jd->lim_lo, &jd->lim_hi);
    read_deg_pair(L, ti, "range_deg", nms_field_path(f, sizeof f, p, "range_deg"), &jd->range_lo, &jd->range_hi);
    read_sheet(L, ti, p, jd);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

static void read_contacts(lua_State *L, int sidx, nms_model *m) {
  if (!push_table(L, sidx, "contacts", "contacts", 0)) return;
  int t = lua_gettop(L);
  int n = (int)lua_rawlen(L, t);
  if (n > NMS_MAX_CONTACTS) nms_field_error(L, "contacts", "at most %d contact points", NMS_MAX_CONTACTS);
  m->ncontact = n;
  for (int c = 0; c < n; c++) {
    char p[64], f[96];
    nms_contact_def *cd = &m->contact[c];
    int ti = read_item(L, t, c, "contacts", p, CONTACT_FIELDS, cd);
    cd->segment = seg_ref(L, m, ti, "segment", nms_field_path(f, sizeof f, p, "segment"));
    cd->point = point_ref(L, m, cd->segment, ti, "point", nms_field_path(f, sizeof f, p, "point"));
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
    nms_field_error(L, "gravity",
                    "%g m/s^2 makes the weight-scaled ground k_y = M g / 1 cm = %g N/m and "
                    "k_x = M g / 10 cm = %g N/m; use gravity > 0 or give ground.k_y and ground.k_x "
                    "(in [1, 1e9] N/m)", m->gravity, g->k_y, g->k_x);
  if (g->model == NMS_GROUND_ODE && g->stiffness < 1)
    nms_field_error(L, "gravity",
                    "%g m/s^2 makes the weight-scaled ground stiffness M g / 1 cm = %g N/m; use "
                    "gravity > 0 or give ground.stiffness (in [1, 1e9] N/m)", m->gravity, g->stiffness);
}

static void read_ground(lua_State *L, int sidx, nms_model *m) {
  nms_ground_def *g = &m->ground;
  nms_geyer_ground gg;
  nms_geyer_ground_default(m->total_mass, m->gravity, &gg);
  nms_fields_default(GROUND_FIELDS, g);
  g->nvert = 2;
  g->vert[0][0] = -1000, g->vert[0][1] = 0, g->vert[1][0] = 1000, g->vert[1][1] = 0;
  g->k_y = gg.k_y, g->v_y_max = gg.v_y_max, g->k_x = gg.k_x, g->v_x_max = gg.v_x_max;
  g->mu_slide = gg.mu_slide, g->mu_stick = gg.mu_stick, g->v_lim = gg.v_lim;
  g->stiffness = gg.k_y;
  if (!push_table(L, sidx, "ground", "ground", 0)) {
    weight_scaled(L, m);
    return;
  }
  int t = lua_gettop(L);
  nms_fields_read(L, t, "ground", GROUND_FIELDS, g);
  if (push_table(L, t, "profile", "ground.profile", 0)) {
    int pt = lua_gettop(L);
    int n = (int)lua_rawlen(L, pt);
    if (n < 2 || n > NMS_MAX_GROUND)
      nms_field_error(L, "ground.profile", "needs 2 to %d vertices {x, y} (got %d)", NMS_MAX_GROUND, n);
    g->nvert = n;
    static const nms_field vert = {.key = "", .type = NMS_FT_VEC2, .offset = 0, .lo = -WORLD_EXTENT,
                                   .hi = WORLD_EXTENT, .unit = "m", .flags = NMS_FF_REQUIRED};
    for (int i = 0; i < n; i++) {
      char f[64];
      snprintf(f, sizeof f, "ground.profile[%d]", i + 1);
      lua_rawgeti(L, pt, i + 1);
      nms_field_read_value(L, -1, f, &vert, g->vert[i]);
      lua_pop(L, 1);
      if (i > 0 && g->vert[i][0] < g->vert[i - 1][0])
        nms_field_error(L, f, "x must not decrease along the profile");
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  weight_scaled(L, m);
}

static void read_initial(lua_State *L, int sidx, nms_model *m) {
  push_table(L, sidx, "initial", "initial", 1);
  int t = lua_gettop(L);
  nms_initial_def *in = &m->init;
  nms_fields_default(INITIAL_FIELDS, in);
  nms_fields_read(L, t, "initial", INITIAL_FIELDS, in);
  in->root_segment = seg_ref(L, m, t, "root", "initial.root");
  in->root_point = point_ref(L, m, in->root_segment, t, "point", "initial.point");
  push_table(L, t, "joints_deg", "initial.joints_deg", 1);
  int jt = lua_gettop(L);
  /* every key a joint of the model (unknown ones named, sorted) */
  const char *names[NMS_MAX_JOINTS + 1];
  for (int j = 0; j < m->njoint; j++) names[j] = m->joint[j].name;
  names[m->njoint] = NULL;
  nms_fields_no_array(L, jt, "initial.joints_deg", "joint names");
  nms_check_keys(L, jt, "initial.joints_deg", names);
  for (int j = 0; j < m->njoint; j++) {
    char f[96];
    snprintf(f, sizeof f, "initial.joints_deg.%s", m->joint[j].name);
    if (m->joint[j].type == NMS_JOINT_SHEET) {
      /* a sheet starts unloaded, its two segments in line */
      in->joint_angle[j] = m->joint[j].offset;
      if (lua_getfield(L, jt, m->joint[j].name) != LUA_TNIL)
        nms_field_error(L, f, "a sheet's angle is fixed by its joint (leave it out)");
      lua_pop(L, 1);
      continue;
    }
    in->joint_angle[j] = nms_field_number(L, jt, m->joint[j].name, f, 0, 0, 360, 1) * DEG;
  }
  lua_pop(L, 2);
}

static void read_limits_fall(lua_State *L, int sidx, nms_model *m) {
  nms_fields_default(LIMITS_FIELDS, &m->limits);
  if (push_table(L, sidx, "limits", "limits", 0)) {
    int t = lua_gettop(L);
    nms_fields_read(L, t, "limits", LIMITS_FIELDS, &m->limits);
    /* damping = "clamp" (explicit, capped), "law" (explicit, bare), "motor" (implicit) */
    int d = nms_field_enum(L, t, "damping", "limits.damping", LIMIT_DAMPING_NAMES, -1);
    if (d == 0) m->limits.implicit_clamp = 1, m->limits.motor = 0;
    else if (d == 1) m->limits.implicit_clamp = 0, m->limits.motor = 0;
    else if (d == 2) m->limits.implicit_clamp = 0, m->limits.motor = 1;
    lua_pop(L, 1);
  }
  nms_fields_default(FALL_FIELDS, &m->fall);
  m->fall.hat_segment = -1;
  if (push_table(L, sidx, "fall", "fall", 0)) {
    int t = lua_gettop(L);
    nms_fields_read(L, t, "fall", FALL_FIELDS, &m->fall);
    const char *hat = nms_field_string(L, t, "trunk", "fall.trunk", NULL);
    if (hat) {
      m->fall.hat_segment = nms_model_find_segment(m, hat);
      char names[512];
      if (m->fall.hat_segment < 0)
        nms_field_error(L, "fall.trunk", "unknown segment '%s' (segments: %s)", hat, name_list(m, 0, 0, names, sizeof names));
    }
    lua_pop(L, 1);
  }
  m->fall.trunk_pitch_max = m->fall.trunk_pitch_max * M_PI / 180; /* read in degrees */
  if (m->fall.hat_segment < 0) m->fall.hat_segment = nms_model_find_segment(m, "hat");
}

/* numerics.adaptive at the top of the stack: h_min must be the scene's dt,
 * h_max dt times a power of 2; what a variable step cannot follow is refused */
static void read_adaptive(lua_State *L, nms_model *m) {
  nms_numerics_def *n = &m->numerics;
  nms_fields_default(ADAPTIVE_FIELDS, n);
  nms_fields_read(L, -1, "numerics.adaptive", ADAPTIVE_FIELDS, n);
  n->adaptive.on = 1;
  double h_min = nms_field_number(L, -1, "h_min", "numerics.adaptive.h_min", m->dt, 1e-9, 1, 0);
  if (h_min != m->dt)
    nms_field_error(L, "numerics.adaptive.h_min", "must be the scene's dt %g s, the grid of the steps (got %g s)", m->dt, h_min);
  double r = n->adaptive.h_max / m->dt;
  int k = 0;
  while (k < 16 && ldexp(1.0, k) < r) k++;
  if (n->adaptive.h_max < h_min)
    nms_field_error(L, "numerics.adaptive.h_max", "must not be below h_min %g s (got %g s)", h_min, n->adaptive.h_max);
  if (ldexp(m->dt, k) != n->adaptive.h_max)
    nms_field_error(L, "numerics.adaptive.h_max", "must be h_min %g s times a power of 2, at most 2^16 (got %g s)",
                    m->dt, n->adaptive.h_max);
  n->adaptive.levels = k;
  if (n->refine > 1) nms_field_error(L, "numerics.refine", "must be 1 with numerics.adaptive (got %d)", n->refine);
  if (n->contact_frac) nms_field_error(L, "numerics.contact_timing", "must be \"step\" with numerics.adaptive");
  if (n->delays) nms_field_error(L, "numerics.delays", "must be \"step\" with numerics.adaptive");
}

/* numerics = {muscle_lead = 0..1, muscle_substeps = n, muscle_solver = "bracket"|"newton",
 *             refine = n, refine_window_s = s} (engine/model.h nms_numerics_def) */
static void read_numerics(lua_State *L, int sidx, nms_model *m) {
  nms_numerics_def *n = &m->numerics;
  nms_fields_default(NUMERICS_FIELDS, n);
  n->muscle_solver = -1;
  if (!push_table(L, sidx, "numerics", "numerics", 0)) return;
  nms_fields_read(L, -1, "numerics", NUMERICS_FIELDS, n);
  if (push_table(L, -1, "adaptive", "numerics.adaptive", 0)) {
    read_adaptive(L, m);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

void nms_scene_read(lua_State *L, int idx, const char *source, nms_model *m) {
  idx = absidx(L, idx);
  memset(m, 0, sizeof *m);
  nms_scene_set_source(L, source);
  snprintf(m->source, sizeof m->source, "%s", source);
  if (!lua_istable(L, idx)) nms_field_error(L, "scene", "must be a table (got %s)", luaL_typename(L, idx));
  nms_fields_default(SCENE_FIELDS, m);
  nms_fields_read(L, idx, "", SCENE_FIELDS, m);
  snprintf(m->name, sizeof m->name, "%s", nms_field_string(L, idx, "name", "name", "scene"));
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
