/* nms.actuation: builds the muscle/spring/reflex layer (and the robot's
 * servos, CPG and cable springs) from a Lua table, checks every field, and
 * exposes per-muscle readings. The userdata owns its nms_actuation; a sim
 * that uses it keeps it alive (sim uservalue). */
#include <lauxlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuation.h"
#include "lua_actuation.h"
#include "lua_bind.h"
#include "lua_mtu.h"
#include "lua_reflex.h"
#include "scene.h"
#include "sim.h"

#define ACT_MT "nms.actuation"

typedef struct lact {
  nms_actuation *a;
  lua_State *L;      /* where the engagement predicate runs */
  int predicate_ref; /* its registry ref, or LUA_NOREF */
} lact;

static nms_actuation *check_act(lua_State *L, int i) {
  lact *u = luaL_checkudata(L, i, ACT_MT);
  if (!u->a) luaL_argerror(L, i, "actuation was freed");
  return u->a;
}

nms_actuation *nms_lua_checkactuation(lua_State *L, int idx) { return check_act(L, idx); }

static int l_gc(lua_State *L) {
  lact *u = luaL_checkudata(L, 1, ACT_MT);
  if (u->a) {
    if (u->predicate_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, u->predicate_ref);
    free(u->a);
  }
  u->a = NULL;
  return 0;
}


/* the engine's engagement hook (nms_engage_fn): calls the Lua predicate
 * fn(side, muscle) -> boolean; user is the actuation userdata */
static int lua_engage(void *user, int leg, int muscle, int *on, char *why, int whylen) {
  lact *u = user;
  lua_State *L = u->L;
  lua_rawgeti(L, LUA_REGISTRYINDEX, u->predicate_ref);
  lua_pushstring(L, nms_side_names[leg]);
  lua_pushstring(L, nmm_muscle_name((nmm_muscle)muscle));
  if (lua_pcall(L, 2, 1, 0) != LUA_OK) {
    snprintf(why, (size_t)whylen, "%s", lua_tostring(L, -1));
    lua_pop(L, 1);
    return -1;
  }
  *on = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return 0;
}

/* keeps the predicate at the top of the stack (the first one seen) and
 * installs the hook that runs it */
static void install_predicate(lua_State *L, nms_actuation *a) {
  lact *u = a->engage_user;
  if (u->predicate_ref != LUA_NOREF) return;
  lua_pushvalue(L, -1);
  u->predicate_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  u->L = L;
  a->engage = lua_engage;
}

/* ---- the config's field tables ---- */

static const char *const MODE_NAMES[] = {"hill", "spring", "removed", NULL};
static const int MODE_VALUES[] = {NMS_MTU_HILL, NMS_MTU_SPRING, NMS_MTU_REMOVED};
static const char *const MUSCLE_SIDES_NAMES[] = {"both", "l", "r", NULL};

/* muscles.<NAME> = { mode = "hill"|"spring"|"removed", k = N/m, l0 = m,
 *   engage = "paper"|"always"|function, after_steps = n, sides = "both"|"l"|"r",
 *   scale = {F_max = x, ...}, <MTU parameters of nms_mtu_fields()>, pct_ft = %,
 *   stim = fixed value } */
static const nms_field MUSCLE_FIELDS[] = {
    {.key = "sides", .type = NMS_FT_ENUM, .offset = NMS_NO_OFFSET, .names = MUSCLE_SIDES_NAMES, .doc = "the legs this entry sets"},
    {.key = "mode", .type = NMS_FT_ENUM, .offset = offsetof(nms_mtu_def, mode), .names = MODE_NAMES, .values = MODE_VALUES,
     .flags = NMS_FF_NO_DEFAULT, .doc = "a Hill MTU, a spring after `after_steps` heel strikes, or none"},
    {.key = "k", .type = NMS_FT_NUMBER, .offset = offsetof(nms_mtu_def, k), .lo = 0, .hi = 1e9, .unit = "N/m",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "0", .doc = "the replacing spring's stiffness"},
    {.key = "l0", .type = NMS_FT_NUMBER, .offset = offsetof(nms_mtu_def, l0), .lo = 1e-4, .hi = 10, .unit = "m",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "l_opt + l_slack", .doc = "the replacing spring's rest length"},
    {.key = "after_steps", .type = NMS_FT_INT, .offset = offsetof(nms_mtu_def, after_steps), .lo = 0, .hi = 1e6,
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "3", .doc = "heel strikes before the spring takes over"},
    {.key = "engage", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .def_doc = "`\"paper\"`",
     .doc = "when the spring engages: `\"paper\"` (heel and ball down), `\"always\"` or a function(side, muscle)"},
    {.key = "pct_ft", .type = NMS_FT_NUMBER, .offset = offsetof(nms_mtu_def, up.pct_ft), .lo = 0, .hi = 100, .unit = "%",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "per muscle", .doc = "fast-twitch fibre percentage (energy)"},
    {.key = "stim", .type = NMS_FT_NUMBER, .offset = NMS_NO_OFFSET, .lo = 0, .hi = 1, .def = NAN, .doc = "a fixed stimulation instead of the reflexes'"},
    NMS_F_SUB("scale", "factors applied after the overrides: `{ F_max, l_opt, v_max, l_slack, k }` (below)"),
    NMS_F_END};

/* scale = {F_max = 1.2, ...}: multiply after the overrides. A Hill parameter
 * scaled to 0 only gives 0/0 (NaN activation and energy): the factors of
 * F_max, l_opt, v_max, l_slack are >= 1e-3; a spring's k may be scaled to 0 */
typedef struct scale_cfg {
  double F_max, l_opt, v_max, l_slack, k;
} scale_cfg;
static const nms_field SCALE_FIELDS[] = {
    NMS_F_NUM("F_max", scale_cfg, F_max, 1, 1e-3, 1e3, "", "factor of F_max"),
    NMS_F_NUM("l_opt", scale_cfg, l_opt, 1, 1e-3, 1e3, "", "factor of l_opt"),
    NMS_F_NUM("v_max", scale_cfg, v_max, 1, 1e-3, 1e3, "", "factor of v_max"),
    NMS_F_NUM("l_slack", scale_cfg, l_slack, 1, 1e-3, 1e3, "", "factor of l_slack"),
    NMS_F_NUM("k", scale_cfg, k, 1, 0, 1e3, "", "factor of the spring's k"),
    NMS_F_END};

static const double DEG = M_PI / 180;

/* servos = {{joint = "hip_l", kp = 1/s, kv = N m s/rad, tau_max = N m,
 *            omega_max = rad/s, cpg = output index (1-based) | target_deg = x}, ...} */
static const nms_field SERVO_FIELDS[] = {
    {.key = "joint", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the scene joint (a name)"},
    {.key = "kp", .type = NMS_FT_NUMBER, .offset = offsetof(nms_servo_def, kp), .lo = 0, .hi = 1e6, .unit = "1/s", .flags = NMS_FF_REQUIRED,
     .doc = "position loop: commanded rate = kp (target - angle)"},
    {.key = "kv", .type = NMS_FT_NUMBER, .offset = offsetof(nms_servo_def, kv), .lo = 0, .hi = 1e6, .unit = "N m s/rad", .flags = NMS_FF_REQUIRED, .doc = "rate loop gain"},
    {.key = "tau_max", .type = NMS_FT_NUMBER, .offset = offsetof(nms_servo_def, tau_max), .lo = 0, .hi = 1e6, .unit = "N m", .flags = NMS_FF_REQUIRED, .doc = "torque limit"},
    {.key = "omega_max", .type = NMS_FT_NUMBER, .offset = offsetof(nms_servo_def, omega_max), .lo = 0, .hi = 1e6, .unit = "rad/s", .flags = NMS_FF_REQUIRED, .doc = "rate limit"},
    {.key = "cpg", .type = NMS_FT_INT, .offset = offsetof(nms_servo_def, cpg_output), .def = 0, .lo = 0, .hi = NMN_CPG_MAX, .def_doc = "0 (none)",
     .doc = "the CPG output (1-based) driving the target"},
    {.key = "target_deg", .type = NMS_FT_NUMBER, .offset = offsetof(nms_servo_def, target), .def = 180, .lo = 0, .hi = 360, .scale = M_PI / 180, .unit = "deg",
     .doc = "the fixed target, when no CPG output drives it"},
    NMS_F_END};

/* cpg = {freq = Hz, knee_lag_deg = x, coupling = 1/s, conv = 1/s,
 *        outputs = {{amp =, offset_deg =, a = {...}, b = {...}}, ...}} (angles in deg) */
typedef struct cpg_cfg {
  double freq, knee_lag_deg, conv, coupling;
} cpg_cfg;
static const nms_field CPG_FIELDS[] = {
    NMS_F_NUM("freq", cpg_cfg, freq, 1.0, 0, 100, "Hz", "the oscillators' frequency"),
    NMS_F_NUM("knee_lag_deg", cpg_cfg, knee_lag_deg, 0, -360, 360, "deg", "the knees' phase lag behind the hips"),
    {.key = "conv", .type = NMS_FT_NUMBER, .offset = offsetof(cpg_cfg, conv), .lo = 0, .hi = 1e3, .unit = "1/s", .flags = NMS_FF_NO_DEFAULT,
     .def_doc = "nmn_cpg_biped's", .doc = "amplitude and offset convergence rate"},
    NMS_F_NUM("coupling", cpg_cfg, coupling, NAN, 0, 1e3, "1/s", "every non-zero coupling weight"),
    {.key = "outputs", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "4 patterns (hip_l, knee_l, hip_r, knee_r), below"},
    NMS_F_END};
typedef struct cpg_out_cfg {
  double amp, offset;
} cpg_out_cfg;
static const nms_field CPG_OUTPUT_FIELDS[] = {
    NMS_F_NUM("amp", cpg_out_cfg, amp, 1, 0, 1e3, "", "target amplitude"),
    {.key = "offset_deg", .type = NMS_FT_NUMBER, .offset = offsetof(cpg_out_cfg, offset), .def = 180, .lo = -360, .hi = 360, .scale = M_PI / 180,
     .unit = "deg", .doc = "target offset"},
    {.key = "a", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .unit = "deg", .doc = "Fourier cosine coefficients (at most 8)"},
    {.key = "b", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .unit = "deg", .doc = "Fourier sine coefficients"},
    NMS_F_END};

static const char *const LOAD_SENSOR_NAMES[] = {"grf", "sheet", NULL};
static const nms_field ACTUATION_FIELDS[] = {
    {.key = "muscles", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .def_doc = "true",
     .doc = "`true`/`false` (the muscle layer on/off) or `{ NAME = {...} }` per muscle (below)"},
    NMS_F_SUB("gains", "the reflex gains (below)"),
    {.key = "gains_source", .type = NMS_FT_STRING, .offset = NMS_NO_OFFSET, .doc = "the file the gains came from, for messages"},
    {.key = "reflex", .type = NMS_FT_BOOL, .offset = NMS_NO_OFFSET, .def_doc = "= muscles", .doc = "stimulation from the reflexes (else fixed)"},
    NMS_F_SUB("servos", "the robot's servos, a list (below)"),
    NMS_F_SUB("cables", "cable springs, a list (below)"),
    NMS_F_SUB("cpg", "the robot's CPG (below)"),
    {.key = "load_sensor", .type = NMS_FT_ENUM, .offset = NMS_NO_OFFSET, .names = LOAD_SENSOR_NAMES,
     .def_doc = "`\"sheet\"` when both thighs have one", .doc = "what the reflexes' leg load measures: the ground force or the thigh sheet"},
    NMS_F_END};

const nms_field *nms_actuation_fields(void) { return ACTUATION_FIELDS; }
const nms_field *nms_muscle_cfg_fields(void) { return MUSCLE_FIELDS; }
const nms_field *nms_muscle_scale_fields(void) { return SCALE_FIELDS; }
const nms_field *nms_servo_fields(void) { return SERVO_FIELDS; }
const nms_field *nms_cpg_fields(void) { return CPG_FIELDS; }
const nms_field *nms_cpg_output_fields(void) { return CPG_OUTPUT_FIELDS; }

static void read_muscle(lua_State *L, int t, nms_actuation *a, int mu, const char *name) {
  char path[96], f[128];
  snprintf(path, sizeof path, "muscles.%s", name);
  nms_fields_check_keys2(L, t, path, MUSCLE_FIELDS, nms_mtu_fields());
  int sides = nms_field_enum(L, t, "sides", nms_field_path(f, sizeof f, path, "sides"), MUSCLE_SIDES_NAMES, 0);
  int on[2] = {sides != 2, sides != 1};
  for (int l = 0; l < 2; l++) {
    if (!on[l]) continue;
    nms_mtu_def *d = &a->mtu[l][mu];
    nms_lua_read_mtu_params_at(L, t, path, &d->p);
    for (const nms_field *r = MUSCLE_FIELDS; r->key; r++) nms_field_read_one(L, t, path, r, d);
    nms_field_path(f, sizeof f, path, "engage");
    lua_getfield(L, t, "engage");
    if (lua_isfunction(L, -1)) {
      d->engage = NMS_ENGAGE_PREDICATE;
      install_predicate(L, a);
    } else if (lua_type(L, -1) == LUA_TSTRING) {
      const char *e = lua_tostring(L, -1);
      if (!strcmp(e, "paper")) d->engage = NMS_ENGAGE_PAPER;
      else if (!strcmp(e, "always")) d->engage = NMS_ENGAGE_ALWAYS;
      else nms_field_error(L, f, "must be \"paper\", \"always\" or a function(side, muscle) (got \"%s\")", e);
    } else if (!lua_isnil(L, -1)) {
      nms_field_error(L, f, "must be \"paper\", \"always\" or a function(side, muscle) (got %s)", luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    double st = nms_field_number(L, t, "stim", nms_field_path(f, sizeof f, path, "stim"), NAN, 0, 1, 0);
    if (!isnan(st)) d->stim_fixed = 1, d->stim_value = st;
    lua_getfield(L, t, "scale");
    if (!lua_isnil(L, -1)) {
      scale_cfg sc;
      nms_fields_default(SCALE_FIELDS, &sc);
      nms_fields_read(L, -1, nms_field_path(f, sizeof f, path, "scale"), SCALE_FIELDS, &sc);
      d->p.F_max *= sc.F_max;
      d->p.l_opt *= sc.l_opt;
      d->p.v_max *= sc.v_max;
      d->p.l_slack *= sc.l_slack;
      d->k *= sc.k;
    }
    lua_pop(L, 1);
  }
}

static int cmp_str(const void *x, const void *y) {
  return strcmp(*(const char *const *)x, *(const char *const *)y);
}

static void read_muscles(lua_State *L, int cfg, nms_actuation *a) {
  lua_getfield(L, cfg, "muscles");
  if (lua_isboolean(L, -1)) {
    a->muscles = lua_toboolean(L, -1);
  } else if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    const char *names[NMM_MUSCLE_COUNT + 1];
    for (int i = 0; i < NMM_MUSCLE_COUNT; i++) names[i] = nmm_muscle_name((nmm_muscle)i);
    names[NMM_MUSCLE_COUNT] = NULL;
    nms_fields_no_array(L, t, "muscles", "muscle names");
    nms_check_keys(L, t, "muscles", names); /* unknown muscles named, sorted */
    /* in sorted name order, so the predicate registered first (and the first
     * error) does not depend on pairs() */
    const char *sorted[NMM_MUSCLE_COUNT];
    memcpy(sorted, names, sizeof sorted);
    qsort(sorted, NMM_MUSCLE_COUNT, sizeof sorted[0], cmp_str);
    for (int i = 0; i < NMM_MUSCLE_COUNT; i++) {
      char p[64];
      snprintf(p, sizeof p, "muscles.%s", sorted[i]);
      int ty = lua_getfield(L, t, sorted[i]);
      if (ty != LUA_TNIL) {
        if (ty != LUA_TTABLE) nms_field_error(L, p, "must be a table (got %s)", luaL_typename(L, -1));
        read_muscle(L, lua_gettop(L), a, nmm_muscle_from_name(sorted[i]), sorted[i]);
      }
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, -1)) {
    nms_field_error(L, "muscles", "must be a table or a boolean (got %s)", luaL_typename(L, -1));
  }
  lua_pop(L, 1);
}

/* Pushes cfg[key], a list of at most max `what` or nil, and returns its
 * length (0 for nil); the caller pops it. */
static int push_list(lua_State *L, int cfg, const char *key, int max, const char *what) {
  lua_getfield(L, cfg, key);
  if (lua_isnil(L, -1)) return 0;
  if (!lua_istable(L, -1)) nms_field_error(L, key, "must be a list (got %s)", luaL_typename(L, -1));
  int n = (int)lua_rawlen(L, -1);
  if (n > max) nms_field_error(L, key, "at most %d %s (got %d)", max, what, n);
  return n;
}

static void read_servos(lua_State *L, int cfg, const nms_model *m, nms_actuation *a) {
  int n = push_list(L, cfg, "servos", 8, "servos"), t = lua_gettop(L);
  for (int i = 0; i < n; i++) {
    char p[64], f[96];
    snprintf(p, sizeof p, "servos[%d]", i + 1);
    lua_rawgeti(L, t, i + 1);
    int s = lua_gettop(L);
    nms_servo_def *sv = &a->servo[i];
    nms_fields_default(SERVO_FIELDS, sv);
    nms_fields_read(L, s, p, SERVO_FIELDS, sv);
    sv->cpg_output -= 1; /* 1-based in the table, -1: none */
    sv->joint = nms_scene_joint_ref(L, m, s, "joint", nms_field_path(f, sizeof f, p, "joint"));
    lua_pop(L, 1);
  }
  a->nservo = n;
  lua_pop(L, 1);
}

/* cables = {{name = "SOL", leg = "l", k = N/m, joints = {{joint = "ankle", r = m,
 *            theta0_deg = x}, ...}}, ...}: nms_lua_read_cable (engine/lua_mtu.c) */
static void read_cables(lua_State *L, int cfg, nms_actuation *a) {
  int n = push_list(L, cfg, "cables", 8, "cable springs"), t = lua_gettop(L);
  for (int i = 0; i < n; i++) {
    char p[64], f[96];
    snprintf(p, sizeof p, "cables[%d]", i + 1);
    lua_rawgeti(L, t, i + 1);
    nms_lua_cable lc;
    nms_lua_read_cable(L, -1, p, &lc);
    if (lc.leg < 0) nms_field_error(L, nms_field_path(f, sizeof f, p, "leg"), "missing (\"l\" or \"r\")");
    nms_cable_def *cd = &a->cable[i];
    snprintf(cd->name, sizeof cd->name, "%s", lc.name);
    cd->leg = lc.leg;
    cd->c = lc.c;
    lua_pop(L, 1);
  }
  a->ncable = n;
  lua_pop(L, 1);
}

static void read_cpg(lua_State *L, int cfg, nms_actuation *a) {
  lua_getfield(L, cfg, "cpg");
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    cpg_cfg c;
    nms_fields_default(CPG_FIELDS, &c);
    nms_fields_check_keys(L, t, "cpg", CPG_FIELDS, NULL);
    nms_field_read_one(L, t, "cpg", &CPG_FIELDS[0], &c);
    nms_field_read_one(L, t, "cpg", &CPG_FIELDS[1], &c);
    nmn_cpg_biped(&a->cpg_params, c.freq, c.knee_lag_deg * DEG);
    c.conv = a->cpg_params.conv;
    nms_fields_read(L, t, "cpg", CPG_FIELDS, &c);
    a->cpg_params.conv = c.conv;
    if (!isnan(c.coupling))
      for (int i = 0; i < a->cpg_params.n; i++)
        for (int j = 0; j < a->cpg_params.n; j++)
          if (a->cpg_params.w[i][j] != 0) a->cpg_params.w[i][j] = c.coupling;
    lua_getfield(L, t, "outputs");
    if (!lua_istable(L, -1)) nms_field_error(L, "cpg.outputs", "must be a list of 4 patterns (hip_l, knee_l, hip_r, knee_r)");
    int o = lua_gettop(L);
    int n = (int)lua_rawlen(L, o);
    if (n != a->cpg_params.n) nms_field_error(L, "cpg.outputs", "needs %d patterns (got %d)", a->cpg_params.n, n);
    int harm = 1;
    for (int i = 0; i < n; i++) {
      char p[64], g[96];
      snprintf(p, sizeof p, "cpg.outputs[%d]", i + 1);
      lua_rawgeti(L, o, i + 1);
      int e = lua_gettop(L);
      cpg_out_cfg oc;
      nms_fields_default(CPG_OUTPUT_FIELDS, &oc);
      nms_fields_read(L, e, p, CPG_OUTPUT_FIELDS, &oc);
      a->cpg_params.amp[i] = oc.amp;
      a->cpg_params.offset[i] = oc.offset;
      for (int ab = 0; ab < 2; ab++) {
        lua_getfield(L, e, ab ? "b" : "a");
        if (lua_istable(L, -1)) {
          int nk = (int)lua_rawlen(L, -1);
          nms_field_path(g, sizeof g, p, ab ? "b" : "a");
          if (nk > NMN_CPG_HARMONICS) nms_field_error(L, g, "at most %d harmonics (got %d)", NMN_CPG_HARMONICS, nk);
          if (nk > harm) harm = nk;
          for (int k = 0; k < nk; k++) {
            lua_rawgeti(L, -1, k + 1);
            double v = lua_tonumber(L, -1);
            if (!isfinite(v)) nms_field_error(L, g, "Fourier coefficients must be finite numbers (deg)");
            (ab ? a->cpg_params.b : a->cpg_params.a)[i][k] = v * DEG;
            lua_pop(L, 1);
          }
        }
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
    }
    a->cpg_params.harmonics = harm;
    lua_pop(L, 1);
    char err[200];
    if (nmn_cpg_check(&a->cpg_params, err, sizeof err)) nms_field_error(L, "cpg", "%s", err);
    a->cpg = 1;
  }
  lua_pop(L, 1);
}

/* nms.actuation.new(sim, cfg) -> actuation (not yet attached) */
static int l_new(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(sim);
  char source[256];
  snprintf(source, sizeof source, "%s", luaL_optstring(L, 3, m->source));
  nms_field_set_source(L, source);
  lact *u = lua_newuserdatauv(L, sizeof *u, 0);
  u->a = NULL;
  u->L = NULL;
  u->predicate_ref = LUA_NOREF;
  luaL_setmetatable(L, ACT_MT);
  nms_actuation *a = calloc(1, sizeof *a);
  if (!a) return luaL_error(L, "out of memory");
  u->a = a;
  nms_actuation_default(a);
  a->engage_user = u; /* a full userdata does not move */
  nms_fields_check_keys(L, 2, "", ACTUATION_FIELDS, NULL);
  read_muscles(L, 2, a);
  lua_getfield(L, 2, "gains");
  if (lua_istable(L, -1)) {
    char where[300];
    lua_getfield(L, 2, "gains_source");
    snprintf(where, sizeof where, "%s", lua_isstring(L, -1) ? lua_tostring(L, -1) : "gains");
    lua_pop(L, 1);
    nmn_gains_seed_ref(&a->gains);
    nms_lua_read_gains(L, lua_gettop(L), &a->gains, where);
    nms_field_set_source(L, source); /* the gains named their own file */
  }
  lua_pop(L, 1);
  a->reflex = nms_field_bool(L, 2, "reflex", "reflex", a->muscles);
  /* the leg-load sensor: the thigh sheets where the model has them ([SL]) */
  int sheets = m->leg_sheet[0] >= 0 && m->leg_sheet[1] >= 0;
  int ls = nms_field_enum(L, 2, "load_sensor", "load_sensor", LOAD_SENSOR_NAMES, sheets ? 1 : 0);
  a->load_sensor = ls == 1 ? NMS_LOAD_SHEET : NMS_LOAD_GRF;
  if (a->load_sensor == NMS_LOAD_SHEET && !sheets)
    nms_field_error(L, "load_sensor", "\"sheet\" needs a sheet joint in each thigh (scene %s has none)",
                    m->name);
  char err[200];
  if (nmn_gains_check(&a->gains, m->dt, err, sizeof err)) nms_field_error(L, "gains", "%s", err);
  read_servos(L, 2, m, a);
  read_cables(L, 2, a);
  read_cpg(L, 2, a);
  return 1;
}

static int side_arg(lua_State *L, int i) {
  const char *s = luaL_checkstring(L, i);
  if (!strcmp(s, "l") || !strcmp(s, "left")) return 0;
  if (!strcmp(s, "r") || !strcmp(s, "right")) return 1;
  return luaL_argerror(L, i, "side must be \"l\" or \"r\"");
}

/* nms.actuation.muscle(sim, name, side) -> {stim, act, lce, vce, F, lmtu, power, metab, mode} */
static int l_muscle(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  int mu = nms_lua_check_muscle(L, 2);
  int l = side_arg(L, 3);
  const nms_actuation *a = nms_sim_actuation(sim);
  if (!a || !a->muscles) return luaL_error(L, "this sim has no muscles (attach them with nms.muscles.attach)");
  const nms_act_state *as = &nms_sim_state(sim)->act;
  const nms_mtu_def *d = &a->mtu[l][mu];
  lua_createtable(L, 0, 10);
  nms_lua_setnum(L, "stim", as->stim[l][mu]);
  nms_lua_setnum(L, "act", as->mtu[l][mu].act);
  nms_lua_setnum(L, "lce", as->mtu[l][mu].lce);
  nms_lua_setnum(L, "vce", as->ev[l][mu].vce);
  nms_lua_setnum(L, "F", as->force[l][mu]);
  nms_lua_setnum(L, "lmtu", as->lmtu[l][mu]);
  nms_lua_setnum(L, "power", -as->ev[l][mu].Fce * as->ev[l][mu].vce);
  nms_lua_setnum(L, "metab", as->metab[l][mu]);
  lua_pushstring(L, d->mode == NMS_MTU_REMOVED ? "removed" : as->replaced[l][mu] ? "spring" : "hill");
  lua_setfield(L, -2, "mode");
  lua_pushboolean(L, as->spring_on[l][mu]);
  lua_setfield(L, -2, "spring_on");
  return 1;
}

/* nms.actuation.energy(sim) -> metabolic power W, energy J; touch-downs */
static int l_energy(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  const nms_act_state *as = &nms_sim_state(sim)->act;
  lua_pushnumber(L, as->metab_W);
  lua_pushnumber(L, as->metab_J);
  lua_pushinteger(L, as->touchdowns);
  return 3;
}

/* nms.actuation.law_evals(sim) -> muscle law evaluations since the muscles were attached */
static int l_law_evals(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  lua_pushinteger(L, (lua_Integer)nms_sim_law_evals(sim));
  return 1;
}

/* nms.actuation.set_stim(sim, name, side, value|nil): fix or release a
 * stimulation (state: restore undoes it) */
static int l_set_stim(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  int mu = nms_lua_check_muscle(L, 2);
  int l = side_arg(L, 3);
  if (!nms_sim_actuation(sim)) return luaL_error(L, "this sim has no muscles");
  if (lua_isnoneornil(L, 4)) {
    nms_sim_set_stim(sim, l, mu, 0, 0);
  } else {
    double v = luaL_checknumber(L, 4);
    if (!(v >= 0 && v <= 1)) return luaL_argerror(L, 4, "stimulation must be in [0, 1]");
    nms_sim_set_stim(sim, l, mu, 1, v);
  }
  return 0;
}

/* nms.actuation.describe(act) -> a description: muscle params after overrides, the gains */
static int l_describe(lua_State *L) {
  nms_actuation *a = check_act(L, 1);
  lua_newtable(L);
  for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
    lua_createtable(L, 0, 2);
    for (int l = 0; l < 2; l++) {
      const nms_mtu_def *d = &a->mtu[l][mu];
      lua_createtable(L, 0, 8);
      nms_lua_setnum(L, "F_max", d->p.F_max);
      nms_lua_setnum(L, "l_opt", d->p.l_opt);
      nms_lua_setnum(L, "l_slack", d->p.l_slack);
      nms_lua_setnum(L, "v_max", d->p.v_max);
      nms_lua_setnum(L, "k", d->k);
      nms_lua_setnum(L, "l0", d->l0);
      nms_lua_setnum(L, "after_steps", d->after_steps);
      lua_pushstring(L, d->mode == NMS_MTU_HILL ? "hill" : d->mode == NMS_MTU_SPRING ? "spring" : "removed");
      lua_setfield(L, -2, "mode");
      lua_setfield(L, -2, nms_side_names[l]);
    }
    lua_setfield(L, -2, nmm_muscle_name((nmm_muscle)mu));
  }
  nms_lua_push_gains(L, &a->gains);
  lua_setfield(L, -2, "gains");
  return 1;
}

int nms_open_actuation(lua_State *L) {
  luaL_newmetatable(L, ACT_MT);
  lua_pushcfunction(L, l_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  static const luaL_Reg fns[] = {{"new", l_new},           {"muscle", l_muscle},
                                 {"energy", l_energy},     {"set_stim", l_set_stim},
                                 {"law_evals", l_law_evals},
                                 {"describe", l_describe}, {NULL, NULL}};
  luaL_newlib(L, fns);
  return 1;
}
