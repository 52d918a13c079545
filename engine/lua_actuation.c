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
#include "lua_host.h"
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

static int l_gc(lua_State *L) {
  lact *u = luaL_checkudata(L, 1, ACT_MT);
  if (u->a) {
    if (u->predicate_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, u->predicate_ref);
    free(u->a);
  }
  u->a = NULL;
  return 0;
}

/* run nms_lua_read_mtu_params under pcall, so errors get the field's path */
static int read_params_protected(lua_State *L) {
  nmm_mtu_params *p = lua_touserdata(L, 2);
  nms_lua_read_mtu_params(L, 1, p);
  return 0;
}

static void read_mtu_params(lua_State *L, int t, const char *path, nmm_mtu_params *p) {
  lua_pushcfunction(L, read_params_protected);
  lua_pushvalue(L, t);
  lua_pushlightuserdata(L, p);
  if (lua_pcall(L, 2, 0, 0) != LUA_OK) {
    char msg[300];
    snprintf(msg, sizeof msg, "%s", lua_tostring(L, -1));
    lua_pop(L, 1);
    nms_scene_error(L, path, "%s", msg);
  }
}

static const char *SIDES[2] = {"l", "r"};

/* the engine's engagement hook (nms_engage_fn): calls the Lua predicate
 * fn(side, muscle) -> boolean; user is the actuation userdata */
static int lua_engage(void *user, int leg, int muscle, int *on, char *why, int whylen) {
  lact *u = user;
  lua_State *L = u->L;
  lua_rawgeti(L, LUA_REGISTRYINDEX, u->predicate_ref);
  lua_pushstring(L, SIDES[leg]);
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

/* muscles.<NAME> = { mode = "hill"|"spring"|"removed", k = N/m, l0 = m,
 *   engage = "paper"|"always"|"predicate", after_steps = n, sides = "both"|"l"|"r",
 *   scale = {F_max = x, ...}, <Hill parameters>, pct_ft = %, stim = fixed value } */
static void read_muscle(lua_State *L, int t, nms_actuation *a, int mu, const char *name) {
  char path[96], f[128];
  snprintf(path, sizeof path, "muscles.%s", name);
  static const char *const mus_keys[] = {"sides", "mode", "k", "l0", "after_steps", "engage", "pct_ft",
                                         "stim", "scale", "F_max", "l_opt", "v_max", "l_slack", "tau",
                                         "w", "c", "N", "K", "eps_ref", "eps_pe", "eps_be", "v_clamp",
                                         "substeps", "fv_inverse", "pe_mode", "solver", NULL};
  nms_check_keys(L, t, path, mus_keys);
  snprintf(f, sizeof f, "%s.sides", path);
  const char *sides = nms_field_string(L, t, "sides", f, "both");
  int on[2] = {1, 1};
  if (!strcmp(sides, "l")) on[1] = 0;
  else if (!strcmp(sides, "r")) on[0] = 0;
  else if (strcmp(sides, "both")) nms_scene_error(L, f, "must be \"both\", \"l\" or \"r\"");
  for (int l = 0; l < 2; l++) {
    if (!on[l]) continue;
    nms_mtu_def *d = &a->mtu[l][mu];
    read_mtu_params(L, t, path, &d->p);
    snprintf(f, sizeof f, "%s.mode", path);
    const char *mode = nms_field_string(L, t, "mode", f, NULL);
    if (mode) {
      if (!strcmp(mode, "hill")) d->mode = NMS_MTU_HILL;
      else if (!strcmp(mode, "spring")) d->mode = NMS_MTU_SPRING;
      else if (!strcmp(mode, "removed")) d->mode = NMS_MTU_REMOVED;
      else nms_scene_error(L, f, "must be \"hill\", \"spring\" or \"removed\" (got \"%s\")", mode);
    }
    snprintf(f, sizeof f, "%s.k", path);
    d->k = nms_field_number(L, t, "k", f, d->k, 0, 1e9, 0);
    snprintf(f, sizeof f, "%s.l0", path);
    d->l0 = nms_field_number(L, t, "l0", f, d->l0, 1e-4, 10, 0);
    snprintf(f, sizeof f, "%s.after_steps", path);
    d->after_steps = (int)nms_field_number(L, t, "after_steps", f, d->after_steps, 0, 1e6, 0);
    snprintf(f, sizeof f, "%s.engage", path);
    lua_getfield(L, t, "engage");
    if (lua_isfunction(L, -1)) {
      d->engage = NMS_ENGAGE_PREDICATE;
      install_predicate(L, a);
    } else if (lua_isstring(L, -1)) {
      const char *e = lua_tostring(L, -1);
      if (!strcmp(e, "paper")) d->engage = NMS_ENGAGE_PAPER;
      else if (!strcmp(e, "always")) d->engage = NMS_ENGAGE_ALWAYS;
      else nms_scene_error(L, f, "must be \"paper\", \"always\" or a function(side, muscle)");
    } else if (!lua_isnil(L, -1)) {
      nms_scene_error(L, f, "must be \"paper\", \"always\" or a function(side, muscle)");
    }
    lua_pop(L, 1);
    snprintf(f, sizeof f, "%s.pct_ft", path);
    d->up.pct_ft = nms_field_number(L, t, "pct_ft", f, d->up.pct_ft, 0, 100, 0);
    snprintf(f, sizeof f, "%s.stim", path);
    double st = nms_field_number(L, t, "stim", f, NAN, 0, 1, 0);
    if (!isnan(st)) d->stim_fixed = 1, d->stim_value = st;
    /* scale = {F_max = 1.2, ...}: multiply after the overrides */
    lua_getfield(L, t, "scale");
    if (lua_istable(L, -1)) {
      int s = lua_gettop(L);
      /* a Hill parameter scaled to 0 only gives 0/0 (NaN activation and
       * energy): the factors of F_max, l_opt, v_max, l_slack are >= 1e-3;
       * a spring's k may be scaled to 0 (no spring) */
      struct { const char *n; double *v; double lo; } sc[] = {
          {"F_max", &d->p.F_max, 1e-3}, {"l_opt", &d->p.l_opt, 1e-3}, {"v_max", &d->p.v_max, 1e-3},
          {"l_slack", &d->p.l_slack, 1e-3}, {"k", &d->k, 0}};
      for (size_t i = 0; i < sizeof sc / sizeof sc[0]; i++) {
        snprintf(f, sizeof f, "%s.scale.%s", path, sc[i].n);
        *sc[i].v *= nms_field_number(L, s, sc[i].n, f, 1, sc[i].lo, 1e3, 0);
      }
    } else if (!lua_isnil(L, -1)) {
      nms_scene_error(L, path, "scale must be a table");
    }
    lua_pop(L, 1);
  }
}

static void read_muscles(lua_State *L, int cfg, nms_actuation *a) {
  lua_getfield(L, cfg, "muscles");
  if (lua_isboolean(L, -1)) {
    a->muscles = lua_toboolean(L, -1);
  } else if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    lua_getglobal(L, "nms");
    lua_getfield(L, -1, "sorted_keys");
    lua_pushvalue(L, t);
    lua_call(L, 1, 1);
    int keys = lua_gettop(L);
    int n = (int)lua_rawlen(L, keys);
    for (int i = 1; i <= n; i++) {
      lua_rawgeti(L, keys, i);
      const char *name = lua_tostring(L, -1);
      int mu = name ? nmm_muscle_from_name(name) : -1;
      if (mu < 0)
        nms_scene_error(L, "muscles", "unknown muscle '%s' (muscles: SOL, TA, GAS, VAS, HAM, GLU, HFL)",
                        name ? name : "?");
      lua_gettable(L, t);
      if (!lua_istable(L, -1)) nms_scene_error(L, "muscles", "muscles.%s must be a table", name);
      read_muscle(L, lua_gettop(L), a, mu, name);
      lua_pop(L, 1);
    }
    lua_settop(L, t);
  } else if (!lua_isnil(L, -1)) {
    nms_scene_error(L, "muscles", "must be a table or a boolean");
  }
  lua_pop(L, 1);
}

static int joint_ref(lua_State *L, const nms_model *m, int t, const char *key, const char *path) {
  const char *name = nms_field_string(L, t, key, path, NULL);
  if (!name) nms_scene_error(L, path, "missing (a joint name)");
  int j = nms_model_find_joint(m, name);
  if (j < 0) nms_scene_error(L, path, "unknown joint '%s'", name);
  return j;
}

static const double DEG = M_PI / 180;

/* servos = {{joint = "hip_l", kp = 1/s, kv = N m s/rad, tau_max = N m,
 *            omega_max = rad/s, cpg = output index (1-based) | target_deg = x}, ...} */
static void read_servos(lua_State *L, int cfg, const nms_model *m, nms_actuation *a) {
  lua_getfield(L, cfg, "servos");
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    int n = (int)lua_rawlen(L, t);
    if (n > 8) nms_scene_error(L, "servos", "at most 8 servos");
    for (int i = 0; i < n; i++) {
      char p[64], f[96];
      snprintf(p, sizeof p, "servos[%d]", i + 1);
      lua_rawgeti(L, t, i + 1);
      int s = lua_gettop(L);
      if (!lua_istable(L, s)) nms_scene_error(L, p, "must be a table");
      nms_servo_def *sv = &a->servo[i];
      snprintf(f, sizeof f, "%s.joint", p);
      sv->joint = joint_ref(L, m, s, "joint", f);
      snprintf(f, sizeof f, "%s.kp", p);
      sv->kp = nms_field_number(L, s, "kp", f, 0, 0, 1e6, 1);
      snprintf(f, sizeof f, "%s.kv", p);
      sv->kv = nms_field_number(L, s, "kv", f, 0, 0, 1e6, 1);
      snprintf(f, sizeof f, "%s.tau_max", p);
      sv->tau_max = nms_field_number(L, s, "tau_max", f, 0, 0, 1e6, 1);
      snprintf(f, sizeof f, "%s.omega_max", p);
      sv->omega_max = nms_field_number(L, s, "omega_max", f, 0, 0, 1e6, 1);
      snprintf(f, sizeof f, "%s.cpg", p);
      sv->cpg_output = (int)nms_field_number(L, s, "cpg", f, 0, 0, NMN_CPG_MAX, 0) - 1;
      snprintf(f, sizeof f, "%s.target_deg", p);
      sv->target = nms_field_number(L, s, "target_deg", f, 180, 0, 360, 0) * DEG;
      lua_pop(L, 1);
    }
    a->nservo = n;
  }
  lua_pop(L, 1);
}

/* cables = {{name = "SOL", leg = "l", k = N/m, joints = {{joint = "ankle", r = m,
 *            theta0_deg = x}, ...}}, ...} */
static void read_cables(lua_State *L, int cfg, nms_actuation *a) {
  lua_getfield(L, cfg, "cables");
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    int n = (int)lua_rawlen(L, t);
    if (n > 8) nms_scene_error(L, "cables", "at most 8 cable springs");
    for (int i = 0; i < n; i++) {
      char p[64], f[128];
      snprintf(p, sizeof p, "cables[%d]", i + 1);
      lua_rawgeti(L, t, i + 1);
      int s = lua_gettop(L);
      if (!lua_istable(L, s)) nms_scene_error(L, p, "must be a table");
      nms_cable_def *cd = &a->cable[i];
      snprintf(f, sizeof f, "%s.name", p);
      snprintf(cd->name, sizeof cd->name, "%s", nms_field_string(L, s, "name", f, "cable"));
      snprintf(f, sizeof f, "%s.leg", p);
      const char *leg = nms_field_string(L, s, "leg", f, NULL);
      if (!leg || (strcmp(leg, "l") && strcmp(leg, "r"))) nms_scene_error(L, f, "must be \"l\" or \"r\"");
      cd->leg = !strcmp(leg, "r");
      snprintf(f, sizeof f, "%s.k", p);
      cd->c.k = nms_field_number(L, s, "k", f, 0, 0, 1e9, 1);
      snprintf(f, sizeof f, "%s.joints", p);
      lua_getfield(L, s, "joints");
      if (!lua_istable(L, -1)) nms_scene_error(L, f, "must be a list of {joint=, r=, theta0_deg=}");
      int jt = lua_gettop(L);
      int nj = (int)lua_rawlen(L, jt);
      if (nj < 1 || nj > 2) nms_scene_error(L, f, "a cable spans 1 or 2 joints (got %d)", nj);
      cd->c.n = nj;
      for (int j = 0; j < nj; j++) {
        char g[160];
        lua_rawgeti(L, jt, j + 1);
        int e = lua_gettop(L);
        snprintf(g, sizeof g, "%s[%d].joint", f, j + 1);
        const char *jn = nms_field_string(L, e, "joint", g, NULL);
        int k = !jn ? -1 : !strcmp(jn, "ankle") ? 0 : !strcmp(jn, "knee") ? 1 : !strcmp(jn, "hip") ? 2 : -1;
        if (k < 0) nms_scene_error(L, g, "must be \"ankle\", \"knee\" or \"hip\"");
        cd->c.joint[j] = k;
        snprintf(g, sizeof g, "%s[%d].r", f, j + 1);
        cd->c.r[j] = nms_field_number(L, e, "r", g, 0, -1, 1, 1);
        snprintf(g, sizeof g, "%s[%d].theta0_deg", f, j + 1);
        cd->c.theta0[j] = nms_field_number(L, e, "theta0_deg", g, 0, -360, 360, 1) * DEG;
        lua_pop(L, 1);
      }
      lua_pop(L, 2);
    }
    a->ncable = n;
  }
  lua_pop(L, 1);
}

/* cpg = {freq = Hz, knee_lag_deg = x, coupling = 1/s, conv = 1/s,
 *        outputs = {{amp =, offset_deg =, a = {...}, b = {...}}, ...}} (angles in deg) */
static void read_cpg(lua_State *L, int cfg, nms_actuation *a) {
  lua_getfield(L, cfg, "cpg");
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    double f = nms_field_number(L, t, "freq", "cpg.freq", 1.0, 0, 100, 0);
    double lag = nms_field_number(L, t, "knee_lag_deg", "cpg.knee_lag_deg", 0, -360, 360, 0);
    nmn_cpg_biped(&a->cpg_params, f, lag * DEG);
    a->cpg_params.conv = nms_field_number(L, t, "conv", "cpg.conv", a->cpg_params.conv, 0, 1e3, 0);
    double w = nms_field_number(L, t, "coupling", "cpg.coupling", NAN, 0, 1e3, 0);
    if (!isnan(w))
      for (int i = 0; i < a->cpg_params.n; i++)
        for (int j = 0; j < a->cpg_params.n; j++)
          if (a->cpg_params.w[i][j] != 0) a->cpg_params.w[i][j] = w;
    lua_getfield(L, t, "outputs");
    if (!lua_istable(L, -1)) nms_scene_error(L, "cpg.outputs", "must be a list of 4 patterns (hip_l, knee_l, hip_r, knee_r)");
    int o = lua_gettop(L);
    int n = (int)lua_rawlen(L, o);
    if (n != a->cpg_params.n) nms_scene_error(L, "cpg.outputs", "needs %d patterns (got %d)", a->cpg_params.n, n);
    int harm = 1;
    for (int i = 0; i < n; i++) {
      char p[64], g[96];
      snprintf(p, sizeof p, "cpg.outputs[%d]", i + 1);
      lua_rawgeti(L, o, i + 1);
      int e = lua_gettop(L);
      snprintf(g, sizeof g, "%s.amp", p);
      a->cpg_params.amp[i] = nms_field_number(L, e, "amp", g, 1, 0, 1e3, 0);
      snprintf(g, sizeof g, "%s.offset_deg", p);
      a->cpg_params.offset[i] = nms_field_number(L, e, "offset_deg", g, 180, -360, 360, 0) * DEG;
      for (int ab = 0; ab < 2; ab++) {
        lua_getfield(L, e, ab ? "b" : "a");
        if (lua_istable(L, -1)) {
          int nk = (int)lua_rawlen(L, -1);
          if (nk > NMN_CPG_HARMONICS) nms_scene_error(L, p, "at most %d harmonics", NMN_CPG_HARMONICS);
          if (nk > harm) harm = nk;
          for (int k = 0; k < nk; k++) {
            lua_rawgeti(L, -1, k + 1);
            double v = lua_tonumber(L, -1);
            if (!isfinite(v)) nms_scene_error(L, p, "Fourier coefficients must be finite numbers (deg)");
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
    if (nmn_cpg_check(&a->cpg_params, err, sizeof err)) nms_scene_error(L, "cpg", "%s", err);
    a->cpg = 1;
  }
  lua_pop(L, 1);
}

/* nms.actuation.new(sim, cfg) -> actuation (not yet attached) */
static int l_new(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(sim);
  nms_scene_set_source(L, luaL_optstring(L, 3, m->source));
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
  static const char *const cfg_keys[] = {"muscles", "gains", "gains_source", "reflex", "servos",
                                         "cables", "cpg", "load_sensor", NULL};
  nms_check_keys(L, 2, "actuation", cfg_keys);
  read_muscles(L, 2, a);
  lua_getfield(L, 2, "gains");
  if (lua_istable(L, -1)) {
    char where[300];
    lua_getfield(L, 2, "gains_source");
    snprintf(where, sizeof where, "%s", lua_isstring(L, -1) ? lua_tostring(L, -1) : "gains");
    lua_pop(L, 1);
    nmn_gains_seed_ref(&a->gains);
    nms_lua_read_gains(L, lua_gettop(L), &a->gains, where);
  }
  lua_pop(L, 1);
  a->reflex = nms_field_bool(L, 2, "reflex", "reflex", a->muscles);
  /* the leg-load sensor: the thigh sheets where the model has them ([SL]) */
  int sheets = m->leg_sheet[0] >= 0 && m->leg_sheet[1] >= 0;
  const char *ls = nms_field_string(L, 2, "load_sensor", "load_sensor", sheets ? "sheet" : "grf");
  if (!strcmp(ls, "grf")) a->load_sensor = NMS_LOAD_GRF;
  else if (!strcmp(ls, "sheet")) a->load_sensor = NMS_LOAD_SHEET;
  else nms_scene_error(L, "load_sensor", "must be \"grf\" or \"sheet\" (got \"%s\")", ls);
  if (a->load_sensor == NMS_LOAD_SHEET && !sheets)
    nms_scene_error(L, "load_sensor", "\"sheet\" needs a sheet joint in each thigh (scene %s has none)",
                    m->name);
  char err[200];
  if (nmn_gains_check(&a->gains, m->dt, err, sizeof err)) nms_scene_error(L, "gains", "%s", err);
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

static void setnum(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

/* nms.actuation.muscle(sim, name, side) -> {stim, act, lce, vce, F, lmtu, power, metab, mode} */
static int l_muscle(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  int mu = nms_lua_check_muscle(L, 2);
  int l = side_arg(L, 3);
  const nms_actuation *a = nms_sim_actuation(sim);
  if (!a || !a->muscles) return luaL_error(L, "this sim has no muscles (attach them with nms.muscles_lua.attach)");
  const nms_act_state *as = &nms_sim_state(sim)->act;
  const nms_mtu_def *d = &a->mtu[l][mu];
  lua_createtable(L, 0, 10);
  setnum(L, "stim", as->stim[l][mu]);
  setnum(L, "act", as->mtu[l][mu].act);
  setnum(L, "lce", as->mtu[l][mu].lce);
  setnum(L, "vce", as->ev[l][mu].vce);
  setnum(L, "F", as->force[l][mu]);
  setnum(L, "lmtu", as->lmtu[l][mu]);
  setnum(L, "power", -as->ev[l][mu].Fce * as->ev[l][mu].vce);
  setnum(L, "metab", as->metab[l][mu]);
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

/* nms.actuation.config(act) -> a description: muscle params after overrides */
static int l_describe(lua_State *L) {
  nms_actuation *a = check_act(L, 1);
  lua_newtable(L);
  for (int mu = 0; mu < NMM_MUSCLE_COUNT; mu++) {
    lua_createtable(L, 0, 2);
    for (int l = 0; l < 2; l++) {
      const nms_mtu_def *d = &a->mtu[l][mu];
      lua_createtable(L, 0, 8);
      setnum(L, "F_max", d->p.F_max);
      setnum(L, "l_opt", d->p.l_opt);
      setnum(L, "l_slack", d->p.l_slack);
      setnum(L, "v_max", d->p.v_max);
      setnum(L, "k", d->k);
      setnum(L, "l0", d->l0);
      setnum(L, "after_steps", d->after_steps);
      lua_pushstring(L, d->mode == NMS_MTU_HILL ? "hill" : d->mode == NMS_MTU_SPRING ? "spring" : "removed");
      lua_setfield(L, -2, "mode");
      lua_setfield(L, -2, SIDES[l]);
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
