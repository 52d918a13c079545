/* Lua bindings of engine/sim.h: the `nms.core` table and the sim userdata.
 * A script holds a sim by reference (full userdata), never an ODE pointer. */
#include <lauxlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuation.h"
#include "lua_host.h"
#include "recorder.h"
#include "scene.h"
#include "sim.h"

#define SIM_MT "nms.sim"
#define SNAP_MT "nms.snapshot"
#define MAX_CB 32

typedef struct lsim {
  nms_sim *sim;
  nms_recorder rec;
  int recording, rec_every; /* sample every rec_every steps */
  int nstd, nact;           /* standard and actuation columns; Lua channels follow */
  int nchan;
  int ncb;
  int cb_every[MAX_CB];
} lsim;

static const double RAD2DEG = 180 / M_PI;

/* The sim at stack index i. The methods carry the sim metatable as upvalue 1,
 * so the common case is one metatable comparison, not a registry lookup by
 * name (a controller calls these every step); anything else goes through
 * luaL_checkudata and its error message. */
static lsim *check_lsim(lua_State *L, int i) {
  lsim *s = lua_touserdata(L, i);
  int fast = 0;
  if (s && lua_getmetatable(L, i)) { /* [.., mt] */
    fast = lua_rawequal(L, -1, lua_upvalueindex(1));
    lua_pop(L, 1);
  }
  if (!fast) s = luaL_checkudata(L, i, SIM_MT);
  if (!s->sim) luaL_argerror(L, i, "sim was destroyed");
  return s;
}

nms_sim *nms_lua_checksim(lua_State *L, int idx) { return check_lsim(L, idx)->sim; }

static int find_joint(lua_State *L, const nms_model *m, int idx) {
  const char *name = luaL_checkstring(L, idx);
  int j = nms_model_find_joint(m, name);
  if (j >= 0) return j;
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int k = 0; k < m->njoint; k++) {
    if (k) luaL_addstring(&b, ", ");
    luaL_addstring(&b, m->joint[k].name);
  }
  luaL_pushresult(&b);
  return luaL_error(L, "unknown joint '%s' (joints: %s)", name, lua_tostring(L, -1));
}

static int find_segment(lua_State *L, const nms_model *m, int idx) {
  const char *name = luaL_checkstring(L, idx);
  int s = nms_model_find_segment(m, name);
  if (s < 0) return luaL_error(L, "unknown segment '%s'", name);
  return s;
}

/* the uservalue table of a sim: { cb = {fn...}, chan = {fn...}, act = actuation userdata } */
static void push_uv(lua_State *L, int idx, const char *field) {
  lua_getiuservalue(L, idx, 1);
  lua_getfield(L, -1, field);
  lua_remove(L, -2);
}

/* nms.core.load(scene_table, source) -> sim */
static int l_load(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const char *src = luaL_optstring(L, 2, "scene");
  nms_model *m = lua_newuserdatauv(L, sizeof *m, 0); /* GC'd even if the reader raises */
  nms_scene_read(L, 1, src, m);
  lsim *s = lua_newuserdatauv(L, sizeof *s, 1);
  memset(s, 0, sizeof *s);
  nms_rec_init(&s->rec);
  luaL_setmetatable(L, SIM_MT);
  lua_newtable(L);
  lua_newtable(L);
  lua_setfield(L, -2, "cb");
  lua_newtable(L);
  lua_setfield(L, -2, "chan");
  lua_setiuservalue(L, -2, 1);
  char err[256];
  s->sim = nms_sim_create(m, err, sizeof err);
  if (!s->sim) return luaL_error(L, "%s", err);
  return 1;
}

static int l_gc(lua_State *L) {
  lsim *s = luaL_checkudata(L, 1, SIM_MT);
  if (s->sim) nms_sim_destroy(s->sim);
  s->sim = NULL;
  nms_rec_free(&s->rec);
  return 0;
}

/* ---- recording ---- */

static void add_col(lua_State *L, lsim *s, const char *name) {
  if (nms_rec_add_column(&s->rec, name) < 0) luaL_error(L, "too many recorded columns");
}

static const char *JOINT_KIND[3] = {"ankle", "knee", "hip"};
static const char *SIDE[2] = {"l", "r"};

static void std_columns(lua_State *L, lsim *s) {
  const nms_model *m = nms_sim_model(s->sim);
  char n[96];
  add_col(L, s, "t_s");
  add_col(L, s, "hat_x_m");
  add_col(L, s, "hat_y_m");
  add_col(L, s, "hat_vx_mps");
  add_col(L, s, "hat_vy_mps");
  add_col(L, s, "hat_angle_deg");
  add_col(L, s, "com_x_m");
  add_col(L, s, "com_y_m");
  add_col(L, s, "com_vx_mps");
  add_col(L, s, "com_vy_mps");
  for (int l = 0; l < 2; l++)
    for (int k = 0; k < 3; k++) {
      if (m->leg_joint[l][k] < 0) continue;
      const char *j = JOINT_KIND[k], *sd = SIDE[l];
      snprintf(n, sizeof n, "%s_angle_%s_deg", j, sd), add_col(L, s, n);
      snprintf(n, sizeof n, "%s_vel_%s_radps", j, sd), add_col(L, s, n);
      snprintf(n, sizeof n, "%s_torque_%s_Nm", j, sd), add_col(L, s, n);
      snprintf(n, sizeof n, "%s_power_%s_W", j, sd), add_col(L, s, n);
      snprintf(n, sizeof n, "%s_limit_torque_%s_Nm", j, sd), add_col(L, s, n);
    }
  for (int l = 0; l < 2; l++) {
    snprintf(n, sizeof n, "grf_x_%s_N", SIDE[l]), add_col(L, s, n);
    snprintf(n, sizeof n, "grf_y_%s_N", SIDE[l]), add_col(L, s, n);
    snprintf(n, sizeof n, "contact_%s", SIDE[l]), add_col(L, s, n);
  }
  for (int c = 0; c < m->ncontact; c++) {
    const nms_contact_def *cd = &m->contact[c];
    if (cd->leg < 0) continue;
    snprintf(n, sizeof n, "contact_%s_%s", m->seg[cd->segment].points[cd->point].name,
             SIDE[cd->leg]);
    add_col(L, s, n);
  }
  s->nstd = s->rec.ncol;
}

static void std_sample(lsim *s, double *row) {
  const nms_sim *sim = s->sim;
  const nms_model *m = nms_sim_model(sim);
  const nms_kin *k = nms_sim_kin(sim);
  int i = 0, h = m->fall.hat_segment >= 0 ? m->fall.hat_segment : 0;
  row[i++] = nms_sim_time(sim);
  row[i++] = k->seg_pos[h][0];
  row[i++] = k->seg_pos[h][1];
  row[i++] = k->seg_vel[h][0];
  row[i++] = k->seg_vel[h][1];
  row[i++] = k->seg_angle[h] * RAD2DEG;
  row[i++] = k->com[0];
  row[i++] = k->com[1];
  row[i++] = k->com_vel[0];
  row[i++] = k->com_vel[1];
  for (int l = 0; l < 2; l++)
    for (int kk = 0; kk < 3; kk++) {
      int j = m->leg_joint[l][kk];
      if (j < 0) continue;
      double tq = nms_sim_joint_torque(sim, j);
      row[i++] = k->joint_angle[j] * RAD2DEG;
      row[i++] = k->joint_rate[j];
      row[i++] = tq;
      row[i++] = tq * k->joint_rate[j];
      row[i++] = nms_sim_limit_torque(sim, j);
    }
  double grf[2][2] = {{0}}, touch[2] = {0};
  for (int c = 0; c < m->ncontact; c++) {
    int l = m->contact[c].leg, t;
    double f[2];
    if (l < 0) continue;
    nms_sim_contact_force(sim, c, f, &t);
    grf[l][0] += f[0];
    grf[l][1] += f[1];
    if (t) touch[l] = 1;
  }
  for (int l = 0; l < 2; l++) {
    row[i++] = grf[l][0];
    row[i++] = grf[l][1];
    row[i++] = touch[l];
  }
  for (int c = 0; c < m->ncontact; c++) {
    if (m->contact[c].leg < 0) continue;
    double f[2];
    int t;
    nms_sim_contact_force(sim, c, f, &t);
    row[i++] = t;
  }
}

static void sample(lua_State *L, int idx, lsim *s) {
  double *row = nms_rec_push(&s->rec);
  if (!row) luaL_error(L, "out of memory while recording");
  std_sample(s, row);
  nms_actuation *a = nms_sim_actuation(s->sim);
  if (a && s->nact) nms_actuation_sample(a, s->sim, row + s->nstd);
  if (s->nchan) {
    push_uv(L, idx, "chan");
    for (int c = 0; c < s->nchan; c++) {
      lua_rawgeti(L, -1, c + 1);
      lua_pushvalue(L, idx);
      lua_call(L, 1, 1);
      double v = lua_tonumber(L, -1);
      lua_pop(L, 1);
      /* re-fetch: a channel may record and grow the buffer? no: rows fixed here */
      s->rec.data[(s->rec.nrow - 1) * (size_t)s->rec.ncol + (size_t)(s->nstd + s->nact + c)] = v;
    }
    lua_pop(L, 1);
  }
}

/* sim:record{every = steps, channels = {name = fn(sim) -> number, ...}} */
static int l_record(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  if (s->recording) return luaL_error(L, "sim:record: already recording");
  int every = 1;
  if (lua_istable(L, 2)) {
    lua_getfield(L, 2, "every");
    if (!lua_isnil(L, -1)) every = (int)luaL_checkinteger(L, -1);
    lua_pop(L, 1);
  }
  if (every < 1) return luaL_error(L, "sim:record: every must be >= 1 step");
  s->rec_every = every;
  std_columns(L, s);
  nms_actuation *a = nms_sim_actuation(s->sim);
  if (a) {
    const char *names[NMS_REC_MAX_COLS];
    int n = nms_actuation_columns(a, names, NMS_REC_MAX_COLS - s->rec.ncol);
    for (int i = 0; i < n; i++) add_col(L, s, names[i]);
    s->nact = n;
  }
  if (lua_istable(L, 2)) {
    lua_getfield(L, 2, "channels");
    if (lua_istable(L, -1)) {
      /* sorted names: column order must not depend on pairs() */
      lua_getglobal(L, "nms");
      lua_getfield(L, -1, "sorted_keys");
      lua_remove(L, -2);
      lua_pushvalue(L, -2);
      lua_call(L, 1, 1); /* [.., channels, keys] */
      int nk = (int)lua_rawlen(L, -1);
      push_uv(L, 1, "chan");
      for (int i = 0; i < nk; i++) {
        lua_rawgeti(L, -2, i + 1);
        const char *name = lua_tostring(L, -1);
        add_col(L, s, name);
        lua_gettable(L, -4);
        luaL_checktype(L, -1, LUA_TFUNCTION);
        lua_rawseti(L, -2, ++s->nchan);
      }
      lua_pop(L, 2);
    }
    lua_pop(L, 1);
  }
  s->recording = 1;
  sample(L, 1, s);
  return 0;
}

/* sim:series() -> {name = {values...}, ...} (copies) */
static int l_series(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_createtable(L, 0, s->rec.ncol);
  for (int c = 0; c < s->rec.ncol; c++) {
    lua_createtable(L, (int)s->rec.nrow, 0);
    for (size_t r = 0; r < s->rec.nrow; r++) {
      lua_pushnumber(L, s->rec.data[r * (size_t)s->rec.ncol + (size_t)c]);
      lua_rawseti(L, -2, (lua_Integer)r + 1);
    }
    lua_setfield(L, -2, s->rec.names[c]);
  }
  return 1;
}

static int l_columns(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_createtable(L, s->rec.ncol, 0);
  for (int c = 0; c < s->rec.ncol; c++) {
    lua_pushstring(L, s->rec.names[c]);
    lua_rawseti(L, -2, c + 1);
  }
  return 1;
}

static int l_write_timeseries(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const char *path = luaL_checkstring(L, 2);
  char err[512];
  if (nms_rec_write_csv(&s->rec, path, err, sizeof err)) return luaL_error(L, "%s", err);
  lua_pushinteger(L, (lua_Integer)s->rec.nrow);
  return 1;
}

/* ---- stepping ---- */

static int run_callbacks(lua_State *L, lsim *s, int64_t step) {
  if (!s->ncb) return 0;
  push_uv(L, 1, "cb");
  for (int i = 0; i < s->ncb; i++) {
    if (step % s->cb_every[i]) continue;
    lua_rawgeti(L, -1, i + 1);
    lua_pushvalue(L, 1);
    lua_call(L, 1, 1);
    /* a callback returning the string "stop" ends the run */
    int stop = lua_type(L, -1) == LUA_TSTRING && !strcmp(lua_tostring(L, -1), "stop");
    lua_pop(L, 1);
    if (stop) {
      lua_pop(L, 1);
      return 1;
    }
  }
  lua_pop(L, 1);
  return 0;
}

/* one step with callbacks and recording; returns 1 when the run has ended */
static int step_once(lua_State *L, lsim *s) {
  const nms_state *st = nms_sim_state(s->sim);
  if (run_callbacks(L, s, st->step)) return 2;
  int ended = nms_sim_step(s->sim);
  if (s->recording && (st->step % s->rec_every == 0 || ended)) sample(L, 1, s);
  return ended;
}

/* sim:step([n]) -> true while running */
static int l_step(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_Integer n = luaL_optinteger(L, 2, 1);
  for (lua_Integer i = 0; i < n; i++)
    if (step_once(L, s)) break;
  lua_pushboolean(L, nms_sim_state(s->sim)->status == NMS_RUNNING);
  return 1;
}

/* sim:run(seconds) -> true if it reached the end without a fall */
static int l_run(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  double dur = luaL_checknumber(L, 2);
  if (!(dur >= 0) || !isfinite(dur)) return luaL_argerror(L, 2, "duration must be a finite number >= 0 s");
  const nms_model *m = nms_sim_model(s->sim);
  int64_t target = nms_sim_state(s->sim)->step + (int64_t)llround(dur / m->dt);
  int r = 0;
  while (nms_sim_state(s->sim)->step < target && !(r = step_once(L, s))) {
  }
  lua_pushboolean(L, nms_sim_state(s->sim)->status == NMS_RUNNING);
  return 1;
}

/* sim:on_step(fn, every_steps) */
static int l_on_step(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  int every = (int)luaL_optinteger(L, 3, 1);
  if (every < 1) return luaL_argerror(L, 3, "every must be >= 1 step");
  if (s->ncb >= MAX_CB) return luaL_error(L, "at most %d step callbacks", MAX_CB);
  push_uv(L, 1, "cb");
  lua_pushvalue(L, 2);
  lua_rawseti(L, -2, s->ncb + 1);
  s->cb_every[s->ncb++] = every;
  return 0;
}

/* ---- reading the state ---- */

static int l_time(lua_State *L) {
  lua_pushnumber(L, nms_sim_time(check_lsim(L, 1)->sim));
  return 1;
}
static int l_dt(lua_State *L) {
  lua_pushnumber(L, nms_sim_model(check_lsim(L, 1)->sim)->dt);
  return 1;
}
static int l_steps(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)nms_sim_state(check_lsim(L, 1)->sim)->step);
  return 1;
}

static void setnum(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

/* A joint given by its id (an integer from sim:joint_id, 1-based) or its name:
 * the id skips the name search, for controllers that run every step. */
static int joint_arg(lua_State *L, const nms_model *m, int idx) {
  if (lua_isinteger(L, idx)) {
    lua_Integer j = lua_tointeger(L, idx);
    if (j < 1 || j > m->njoint) luaL_argerror(L, idx, "joint id out of range (see sim:joint_id)");
    return (int)j - 1;
  }
  return find_joint(L, m, idx);
}

static int segment_arg(lua_State *L, const nms_model *m, int idx) {
  if (lua_isinteger(L, idx)) {
    lua_Integer i = lua_tointeger(L, idx);
    if (i < 1 || i > m->nseg) luaL_argerror(L, idx, "segment id out of range (see sim:segment_id)");
    return (int)i - 1;
  }
  return find_segment(L, m, idx);
}

/* sim:joint_id(name) -> id (integer), for sim:joint_state and sim:set_torque */
static int l_joint_id(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_pushinteger(L, find_joint(L, nms_sim_model(s->sim), 2) + 1);
  return 1;
}

/* sim:segment_id(name) -> id (integer), for sim:segment_state */
static int l_segment_id(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_pushinteger(L, find_segment(L, nms_sim_model(s->sim), 2) + 1);
  return 1;
}

/* sim:joint_state(id or name) -> angle (rad), rate (rad/s), torque (N m): no table */
static int l_joint_state(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  int j = joint_arg(L, nms_sim_model(s->sim), 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_pushnumber(L, k->joint_angle[j]);
  lua_pushnumber(L, k->joint_rate[j]);
  lua_pushnumber(L, nms_sim_joint_torque(s->sim, j));
  return 3;
}

/* sim:segment_state(id or name) -> x, y (m), vx, vy (m/s), angle (rad), omega (rad/s) */
static int l_segment_state(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  int i = segment_arg(L, nms_sim_model(s->sim), 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_pushnumber(L, k->seg_pos[i][0]);
  lua_pushnumber(L, k->seg_pos[i][1]);
  lua_pushnumber(L, k->seg_vel[i][0]);
  lua_pushnumber(L, k->seg_vel[i][1]);
  lua_pushnumber(L, k->seg_angle[i]);
  lua_pushnumber(L, k->seg_omega[i]);
  return 6;
}

/* sim:joint_states(t) -> t: every joint's angle, rate, torque into the reused
 * table t (t[3j-2], t[3j-1], t[3j] for joint id j), no allocation after the first call */
static int l_joint_states(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(s->sim);
  const nms_kin *k = nms_sim_kin(s->sim);
  for (int j = 0; j < m->njoint; j++) {
    lua_pushnumber(L, k->joint_angle[j]);
    lua_rawseti(L, 2, 3 * j + 1);
    lua_pushnumber(L, k->joint_rate[j]);
    lua_rawseti(L, 2, 3 * j + 2);
    lua_pushnumber(L, nms_sim_joint_torque(s->sim, j));
    lua_rawseti(L, 2, 3 * j + 3);
  }
  lua_settop(L, 2);
  return 1;
}

/* sim:segment_states(t) -> t: every segment's x, y, vx, vy, angle, omega into
 * the reused table t (t[6i-5] .. t[6i] for segment id i) */
static int l_segment_states(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(s->sim);
  const nms_kin *k = nms_sim_kin(s->sim);
  for (int i = 0; i < m->nseg; i++) {
    const double v[6] = {k->seg_pos[i][0], k->seg_pos[i][1], k->seg_vel[i][0],
                         k->seg_vel[i][1], k->seg_angle[i],   k->seg_omega[i]};
    for (int f = 0; f < 6; f++) {
      lua_pushnumber(L, v[f]);
      lua_rawseti(L, 2, 6 * i + f + 1);
    }
  }
  lua_settop(L, 2);
  return 1;
}

/* sim:set_torques(t): t[j] (N m) for every joint id j that has a number;
 * other joints keep theirs */
static int l_set_torques(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(s->sim);
  for (int j = 0; j < m->njoint; j++) {
    if (lua_rawgeti(L, 2, j + 1) == LUA_TNUMBER) {
      double t = lua_tonumber(L, -1);
      if (!isfinite(t)) return luaL_error(L, "set_torques: torque of joint %d must be finite (N m)", j + 1);
      nms_sim_set_torque(s->sim, j, t);
    }
    lua_pop(L, 1);
  }
  return 0;
}

static int l_joint(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  int j = joint_arg(L, m, 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_createtable(L, 0, 6);
  setnum(L, "angle_deg", k->joint_angle[j] * RAD2DEG);
  setnum(L, "angle", k->joint_angle[j]);
  setnum(L, "rate", k->joint_rate[j]);
  setnum(L, "torque", nms_sim_joint_torque(s->sim, j));
  setnum(L, "limit_torque", nms_sim_limit_torque(s->sim, j));
  setnum(L, "power", nms_sim_joint_torque(s->sim, j) * k->joint_rate[j]);
  return 1;
}

static int l_segment(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  int i = segment_arg(L, nms_sim_model(s->sim), 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_createtable(L, 0, 6);
  setnum(L, "x", k->seg_pos[i][0]);
  setnum(L, "y", k->seg_pos[i][1]);
  setnum(L, "vx", k->seg_vel[i][0]);
  setnum(L, "vy", k->seg_vel[i][1]);
  setnum(L, "angle_deg", k->seg_angle[i] * RAD2DEG);
  setnum(L, "omega", k->seg_omega[i]);
  return 1;
}

/* sim:point(segment, point_name) -> x, y, vx, vy */
static int l_point(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  int i = find_segment(L, m, 2);
  int p = nms_model_find_point(m, i, luaL_checkstring(L, 3));
  if (p < 0) return luaL_error(L, "segment '%s' has no point '%s'", m->seg[i].name, lua_tostring(L, 3));
  double pos[2], vel[2];
  nms_sim_point(s->sim, i, m->seg[i].points[p].p, pos, vel);
  lua_pushnumber(L, pos[0]);
  lua_pushnumber(L, pos[1]);
  lua_pushnumber(L, vel[0]);
  lua_pushnumber(L, vel[1]);
  return 4;
}

static int l_com(lua_State *L) {
  const nms_kin *k = nms_sim_kin(check_lsim(L, 1)->sim);
  lua_pushnumber(L, k->com[0]);
  lua_pushnumber(L, k->com[1]);
  lua_pushnumber(L, k->com_vel[0]);
  lua_pushnumber(L, k->com_vel[1]);
  return 4;
}

static int l_contacts(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_createtable(L, m->ncontact, 0);
  for (int c = 0; c < m->ncontact; c++) {
    const nms_contact_def *cd = &m->contact[c];
    double f[2];
    int t;
    nms_sim_contact_force(s->sim, c, f, &t);
    lua_createtable(L, 0, 8);
    lua_pushstring(L, m->seg[cd->segment].name);
    lua_setfield(L, -2, "segment");
    lua_pushstring(L, m->seg[cd->segment].points[cd->point].name);
    lua_setfield(L, -2, "point");
    lua_pushstring(L, cd->leg == 0 ? "l" : cd->leg == 1 ? "r" : "");
    lua_setfield(L, -2, "leg");
    setnum(L, "x", k->contact_pos[c][0]);
    setnum(L, "y", k->contact_pos[c][1]);
    setnum(L, "fx", f[0]);
    setnum(L, "fy", f[1]);
    lua_pushboolean(L, t);
    lua_setfield(L, -2, "touching");
    lua_pushstring(L, nms_sim_state(s->sim)->contact[c].mode == NMS_STICKING ? "stick" : "slide");
    lua_setfield(L, -2, "mode");
    lua_rawseti(L, -2, c + 1);
  }
  return 1;
}

static int l_set_torque(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  int j = joint_arg(L, nms_sim_model(s->sim), 2);
  double t = luaL_checknumber(L, 3);
  if (!isfinite(t)) return luaL_argerror(L, 3, "torque must be finite (N m)");
  nms_sim_set_torque(s->sim, j, t);
  return 0;
}

static int l_status(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_state *st = nms_sim_state(s->sim);
  static const char *names[] = {"running", "fell", "diverged"};
  lua_pushstring(L, names[st->status]);
  if (st->status == NMS_RUNNING) return 1;
  lua_pushstring(L, st->fall_reason);
  lua_pushnumber(L, (double)st->fall_step * nms_sim_model(s->sim)->dt);
  return 3;
}

static int l_hash(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  char hex[17];
  snprintf(hex, sizeof hex, "%016llx", (unsigned long long)nms_sim_hash(s->sim));
  lua_pushstring(L, hex);
  return 1;
}

static int l_save(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  nms_snapshot *snap = lua_newuserdatauv(L, sizeof *snap, 0);
  nms_sim_save(s->sim, snap);
  luaL_setmetatable(L, SNAP_MT);
  return 1;
}

static int l_restore(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  nms_snapshot *snap = luaL_checkudata(L, 2, SNAP_MT);
  nms_sim_restore(s->sim, snap);
  return 0;
}

/* sim:model() -> description: name, dt, mass, segments, joints, contacts */
static int l_model(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  lua_createtable(L, 0, 8);
  lua_pushstring(L, m->name);
  lua_setfield(L, -2, "name");
  lua_pushstring(L, m->source);
  lua_setfield(L, -2, "source");
  setnum(L, "dt", m->dt);
  setnum(L, "mass", m->total_mass);
  setnum(L, "gravity", m->gravity);
  setnum(L, "belt_speed", m->ground.belt_speed);
  lua_createtable(L, m->nseg, 0);
  for (int i = 0; i < m->nseg; i++) {
    lua_pushstring(L, m->seg[i].name);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "segments");
  lua_createtable(L, m->njoint, 0);
  for (int i = 0; i < m->njoint; i++) {
    lua_pushstring(L, m->joint[i].name);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "joints");
  return 1;
}

/* nms.core.geyer_contact{...}: the pure contact laws, for tests and users */
static int l_ground_height(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  lua_pushnumber(L, nms_sim_ground_height(s->sim, luaL_checknumber(L, 2)));
  return 1;
}

/* sim:stats() -> {refined_steps =, law_evals =}: counters of the numerics
 * (steps split by touch-down refinement, muscle law evaluations); diagnostics,
 * not part of the state */
static int l_stats(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  const nms_actuation *a = nms_sim_actuation(s->sim);
  lua_createtable(L, 0, 2);
  lua_pushinteger(L, (lua_Integer)nms_sim_refined_steps(s->sim));
  lua_setfield(L, -2, "refined_steps");
  lua_pushinteger(L, a ? (lua_Integer)a->law_evals : 0);
  lua_setfield(L, -2, "law_evals");
  return 1;
}

static int l_tostring(lua_State *L) {
  lsim *s = luaL_checkudata(L, 1, SIM_MT);
  if (!s->sim) lua_pushstring(L, "nms.sim (destroyed)");
  else
    lua_pushfstring(L, "nms.sim '%s' t=%f s", nms_sim_model(s->sim)->name, nms_sim_time(s->sim));
  return 1;
}

/* attach an actuation userdata (engine/lua_actuation.c) to this sim */
static int l_set_actuation(lua_State *L) {
  lsim *s = check_lsim(L, 1);
  if (s->recording) return luaL_error(L, "attach muscles before sim:record()");
  nms_actuation *a = lua_isnil(L, 2) ? NULL : *(nms_actuation **)luaL_checkudata(L, 2, "nms.actuation");
  if (!lua_isnil(L, 2) && !a) return luaL_argerror(L, 2, "actuation was freed");
  lua_getiuservalue(L, 1, 1);
  lua_pushvalue(L, 2);
  lua_setfield(L, -2, "act"); /* keeps it alive as long as the sim */
  lua_pop(L, 1);
  nms_sim_set_actuation(s->sim, a);
  if (a) nms_actuation_bind(a, s->sim);
  return 0;
}

static int l_actuation(lua_State *L) {
  check_lsim(L, 1);
  push_uv(L, 1, "act");
  return 1;
}

static const luaL_Reg sim_methods[] = {
    {"step", l_step},         {"run", l_run},
    {"on_step", l_on_step},   {"time", l_time},
    {"dt", l_dt},             {"steps", l_steps},
    {"joint", l_joint},       {"segment", l_segment},
    {"point", l_point},       {"com", l_com},
    {"contacts", l_contacts}, {"set_torque", l_set_torque},
    {"status", l_status},     {"hash", l_hash},
    {"save", l_save},         {"restore", l_restore},
    {"model", l_model},       {"record", l_record},
    {"series", l_series},     {"columns", l_columns},
    {"write_timeseries", l_write_timeseries},
    {"ground_height", l_ground_height},
    {"set_actuation", l_set_actuation},
    {"actuation", l_actuation},
    {"figure", nms_lua_sim_figure},
    {"stats", l_stats},
    {"joint_id", l_joint_id},     {"segment_id", l_segment_id},
    {"joint_state", l_joint_state}, {"segment_state", l_segment_state},
    {"joint_states", l_joint_states}, {"segment_states", l_segment_states},
    {"set_torques", l_set_torques},
    {NULL, NULL}};

int nms_open_sim(lua_State *L) {
  luaL_newmetatable(L, SIM_MT);              /* [mt] */
  luaL_newlibtable(L, sim_methods);          /* [mt, methods] */
  lua_pushvalue(L, -2);                      /* [mt, methods, mt] */
  luaL_setfuncs(L, sim_methods, 1);          /* every method: upvalue 1 = mt */
  lua_setfield(L, -2, "__index");            /* [mt] */
  lua_pushcfunction(L, l_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, l_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
  luaL_newmetatable(L, SNAP_MT);
  lua_pop(L, 1);
  lua_newtable(L);
  lua_pushcfunction(L, l_load);
  lua_setfield(L, -2, "load");
  nms_lua_sys_functions(L); /* write_file, mkdir, maxrss_mb, cpu_time, wall_time */
  /* the sim's methods, so Lua can extend them (nms.sim_methods) */
  luaL_getmetatable(L, SIM_MT);
  lua_getfield(L, -1, "__index");
  lua_setfield(L, -3, "sim_methods");
  lua_pop(L, 1);
  return 1;
}
