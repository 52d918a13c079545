/* Lua bindings of engine/sim.h: the `nms.core` table and the sim userdata.
 * A script holds a sim by reference (full userdata), never an ODE pointer.
 * The recording methods are in lua_record.c. */
#include <lauxlib.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "actuation.h"
#include "lua_bind.h"
#include "lua_actuation.h"
#include "lua_record.h"
#include "lua_sim_ud.h"
#include "fields.h"
#include "scene.h"
#include "sim.h"

#define SNAP_MT "nms.snapshot"

/* A snapshot remembers the model it came from (scene_id: the model_id
 * hash): restoring it into a sim of another model is refused. */
typedef struct lsnap {
  nms_snapshot snap;
  uint64_t scene_id;
  char scene[64];
  int nseg;
  int ntail;     /* the state's tail: delay samples (nms_sim_tail_len) */
  double tail[]; /* ntail doubles */
} lsnap;

/* FNV-1a of the model without its source name: two loads of the same scene
 * (same parameters, whatever the file was called) match */
static uint64_t model_id(const nms_model *m) {
  nms_model c = *m;
  memset(c.source, 0, sizeof c.source);
  const unsigned char *p = (const unsigned char *)&c;
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < sizeof c; i++) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

static const double RAD2DEG = 180 / M_PI;


/* "a, b, c" of the model's segment (or joint) names, pushed on the stack */
const char *nms_lua_names(lua_State *L, const nms_model *m, int joints) {
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  int n = joints ? m->njoint : m->nseg;
  for (int k = 0; k < n; k++) {
    if (k) luaL_addstring(&b, ", ");
    luaL_addstring(&b, joints ? m->joint[k].name : m->seg[k].name);
  }
  luaL_pushresult(&b);
  return lua_tostring(L, -1);
}

int nms_lua_segment_index(lua_State *L, const nms_model *m, const char *name, const char *what) {
  int s = nms_model_find_segment(m, name);
  if (s >= 0) return s;
  return luaL_error(L, "%sunknown segment '%s' (segments: %s)", what ? what : "", name, nms_lua_names(L, m, 0));
}


/* a joint by name through the scene's one resolver; the error names the
 * calling line: "<script>:<line>: joint: unknown joint 'x' (joints: ...)" */
static int find_joint(lua_State *L, const nms_model *m, int idx) {
  const char *name = luaL_checkstring(L, idx);
  int j = nms_model_find_joint(m, name);
  if (j >= 0) return j;
  nms_field_set_source_here(L, m->source);
  return nms_scene_joint_index(L, m, name, "joint");
}

static int find_segment(lua_State *L, const nms_model *m, int idx) {
  return nms_lua_segment_index(L, m, luaL_checkstring(L, idx), NULL);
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
  s->scene_id = model_id(nms_sim_model(s->sim));
  return 1;
}

static int l_gc(lua_State *L) {
  lsim *s = luaL_checkudata(L, 1, SIM_MT);
  if (s->sim) nms_sim_destroy(s->sim);
  s->sim = NULL;
  nms_rec_free(&s->rec);
  return 0;
}

/* ---- stepping ---- */

/* a multiple of `every` steps of dt in (step - len, step]: with the fixed
 * step (len 1) step % every == 0; a variable step (numerics.adaptive)
 * advances len = 2^k steps of dt at once */
static int crossed(int64_t step, int len, int every) { return step % every < len; }

static int run_callbacks(lua_State *L, lsim *s, int64_t step) {
  if (!s->ncb) return 0;
  int len = nms_sim_last_ticks(s->sim);
  nms_lua_sim_uv(L, 1, "cb");
  for (int i = 0; i < s->ncb; i++) {
    if (!crossed(step, len, s->cb_every[i])) continue;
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

static nms_step_check_fn step_check;

void nms_lua_set_step_check(nms_step_check_fn fn) { step_check = fn; }

/* the host's check (budget, signals, Ctrl-C at the prompt): stop between two
 * steps (the state stays consistent) */
static void check_interrupt(lua_State *L, lsim *s) {
  if (!step_check || !step_check(L)) return;
  lua_sethook(L, NULL, 0, 0);
  luaL_error(L, "interrupted (Ctrl-C) at t = %f s; the sim is as it was after that step", nms_sim_time(s->sim));
}

/* one step with callbacks and recording: 0 while the run goes on, 1 once it
 * has ended (fall, divergence), 2 when a callback returned "stop" (no step
 * was taken) */
static int step_once(lua_State *L, lsim *s, int64_t limit) {
  if (s->sampling) luaL_error(L, "sim: a recording channel may not step the sim");
  const nms_state *st = nms_sim_state(s->sim);
  if (run_callbacks(L, s, st->step)) return 2;
  int ended = nms_sim_step_to(s->sim, limit);
  if (s->recording && (crossed(st->step, nms_sim_last_ticks(s->sim), s->rec_every) || ended))
    nms_lua_record_sample(L, 1, s);
  return ended;
}

static int l_step(lua_State *L);
static int l_run(lua_State *L);

/* sim:step or sim:run of a sim already stepping further down this stack (a
 * step callback, on_step, calling back into its own sim): refused, naming
 * the callback's file and line (it ended in "C stack overflow" with no
 * position, or a run inside a run). Found by walking the stack, so an error
 * in a callback leaves nothing to reset. */
static void refuse_reentry(lua_State *L, lsim *s, const char *what) {
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar); level++) {
    if (!lua_getinfo(L, "f", &ar)) continue;
    lua_CFunction f = lua_tocfunction(L, -1);
    lua_pop(L, 1);
    if (f != l_step && f != l_run) continue;
    const char *nm = lua_getlocal(L, &ar, 1);
    int same = nm && lua_touserdata(L, -1) == (void *)s;
    if (nm) lua_pop(L, 1);
    if (same)
      luaL_error(L, "%s: called inside a step callback (sim:on_step) of the same sim, which is stepping: "
                 "a callback may not step its own sim (return \"stop\" to end the run)", what);
  }
}

/* sim:step([n]) -> true while running */
static int l_step(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  refuse_reentry(L, s, "sim:step");
  lua_Integer n = luaL_optinteger(L, 2, 1);
  for (lua_Integer i = 0; i < n; i++) {
    check_interrupt(L, s);
    if (step_once(L, s, INT64_MAX)) break;
  }
  lua_pushboolean(L, nms_sim_state(s->sim)->status == NMS_RUNNING);
  return 1;
}

/* sim:run(seconds) -> true if it reached the end without a fall */
static int l_run(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  refuse_reentry(L, s, "sim:run");
  double dur = luaL_checknumber(L, 2);
  if (!(dur >= 0 && dur <= 1e9))
    return luaL_argerror(L, 2, lua_pushfstring(L, "duration must be in [0, 1e9] s (got %s)",
                                               luaL_tolstring(L, 2, NULL)));
  const nms_model *m = nms_sim_model(s->sim);
  int64_t target = nms_sim_state(s->sim)->step + (int64_t)llround(dur / m->dt);
  int r = 0;
  while (nms_sim_state(s->sim)->step < target) {
    check_interrupt(L, s);
    if ((r = step_once(L, s, target))) break;
  }
  lua_pushboolean(L, nms_sim_state(s->sim)->status == NMS_RUNNING);
  return 1;
}

/* sim:on_step(fn, every_steps) */
static int l_on_step(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_Integer e = luaL_optinteger(L, 3, 1);
  if (e < 1 || e > INT_MAX) return luaL_argerror(L, 3, "every must be an integer in [1, 2147483647] steps");
  int every = (int)e;
  if (s->ncb >= MAX_CB) return luaL_error(L, "at most %d step callbacks", MAX_CB);
  nms_lua_sim_uv(L, 1, "cb");
  lua_pushvalue(L, 2);
  lua_rawseti(L, -2, s->ncb + 1);
  s->cb_every[s->ncb++] = every;
  return 0;
}

/* ---- reading the state ---- */

static int l_time(lua_State *L) {
  lua_pushnumber(L, nms_sim_time(nms_lua_check_lsim(L, 1)->sim));
  return 1;
}
static int l_dt(lua_State *L) {
  lua_pushnumber(L, nms_sim_model(nms_lua_check_lsim(L, 1)->sim)->dt);
  return 1;
}
/* sim:step_size() -> h of the last step's physics steps, s (dt unless numerics.adaptive) */
static int l_step_size(lua_State *L) {
  lua_pushnumber(L, nms_sim_step_size(nms_lua_check_lsim(L, 1)->sim));
  return 1;
}
static int l_steps(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)nms_sim_state(nms_lua_check_lsim(L, 1)->sim)->step);
  return 1;
}

/* The 0-based index of an id argument (an integer 1..n), or -1 when the
 * argument is no integer (a name). */
static int id_arg(lua_State *L, int idx, int n, const char *out_of_range) {
  if (!lua_isinteger(L, idx)) return -1;
  lua_Integer i = lua_tointeger(L, idx);
  if (i < 1 || i > n) luaL_argerror(L, idx, out_of_range);
  return (int)i - 1;
}

/* A joint or segment given by its id (an integer from sim:joint_id or
 * sim:segment_id, 1-based) or its name: the id skips the name search, for
 * controllers that run every step. */
static int joint_arg(lua_State *L, const nms_model *m, int idx) {
  int j = id_arg(L, idx, m->njoint, "joint id out of range (see sim:joint_id)");
  return j >= 0 ? j : find_joint(L, m, idx);
}

static int segment_arg(lua_State *L, const nms_model *m, int idx) {
  int i = id_arg(L, idx, m->nseg, "segment id out of range (see sim:segment_id)");
  return i >= 0 ? i : find_segment(L, m, idx);
}

/* sim:joint_id(name) -> id (integer), for sim:joint_state and sim:set_torque */
static int l_joint_id(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lua_pushinteger(L, find_joint(L, nms_sim_model(s->sim), 2) + 1);
  return 1;
}

/* sim:segment_id(name) -> id (integer), for sim:segment_state */
static int l_segment_id(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lua_pushinteger(L, find_segment(L, nms_sim_model(s->sim), 2) + 1);
  return 1;
}

/* sim:joint_state(id or name) -> angle (rad), rate (rad/s), torque (N m): no table */
static int l_joint_state(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  int j = joint_arg(L, nms_sim_model(s->sim), 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_pushnumber(L, k->joint_angle[j]);
  lua_pushnumber(L, k->joint_rate[j]);
  lua_pushnumber(L, nms_sim_joint_torque(s->sim, j));
  return 3;
}

/* sim:segment_state(id or name) -> x, y (m), vx, vy (m/s), angle (rad), omega (rad/s) */
static int l_segment_state(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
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

/* sim:joint_states(t) and sim:segment_states(t): every joint's (segments =
 * 0) or segment's (1) values into the reused flat table t, no allocation
 * after the first call: a joint's angle, rate, torque at t[3j-2 .. 3j], a
 * segment's x, y, vx, vy, angle, omega at t[6i-5 .. 6i] (ids 1-based) */
static int fill_states(lua_State *L, int segments) {
  lsim *s = nms_lua_check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(s->sim);
  const nms_kin *k = nms_sim_kin(s->sim);
  int rows = segments ? m->nseg : m->njoint, n = segments ? 6 : 3;
  for (int i = 0; i < rows; i++) {
    double v[6];
    if (segments) {
      v[0] = k->seg_pos[i][0], v[1] = k->seg_pos[i][1], v[2] = k->seg_vel[i][0];
      v[3] = k->seg_vel[i][1], v[4] = k->seg_angle[i], v[5] = k->seg_omega[i];
    } else {
      v[0] = k->joint_angle[i], v[1] = k->joint_rate[i], v[2] = nms_sim_joint_torque(s->sim, i);
    }
    for (int f = 0; f < n; f++) {
      lua_pushnumber(L, v[f]);
      lua_rawseti(L, 2, (lua_Integer)n * i + f + 1);
    }
  }
  lua_settop(L, 2);
  return 1;
}

static int l_joint_states(lua_State *L) { return fill_states(L, 0); }
static int l_segment_states(lua_State *L) { return fill_states(L, 1); }

/* sim:set_torques(t): t[j] (N m) for every joint id j that has a number;
 * other joints keep theirs */
static int l_set_torques(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const nms_model *m = nms_sim_model(s->sim);
  for (int j = 0; j < m->njoint; j++) {
    if (lua_rawgeti(L, 2, j + 1) == LUA_TNUMBER) {
      double t = lua_tonumber(L, -1);
      if (!isfinite(t)) return luaL_error(L, "set_torques: torque of joint %d must be finite (N m)", j + 1);
      if (m->joint[j].type == NMS_JOINT_SHEET)
        return luaL_error(L, "set_torques: joint %d (%s) is a sheet: it takes no torque", j + 1, m->joint[j].name);
      nms_sim_set_torque(s->sim, j, t);
    }
    lua_pop(L, 1);
  }
  return 0;
}

static int l_joint(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  int j = joint_arg(L, m, 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_createtable(L, 0, 6);
  nms_lua_setnum(L, "angle_deg", k->joint_angle[j] * RAD2DEG);
  nms_lua_setnum(L, "angle", k->joint_angle[j]);
  nms_lua_setnum(L, "rate", k->joint_rate[j]);
  nms_lua_setnum(L, "torque", nms_sim_joint_torque(s->sim, j));
  nms_lua_setnum(L, "limit_torque", nms_sim_limit_torque(s->sim, j));
  nms_lua_setnum(L, "power", nms_sim_joint_torque(s->sim, j) * k->joint_rate[j]);
  if (m->joint[j].type == NMS_JOINT_SHEET) {
    /* a load sheet: its coordinate is a length, its load a force */
    lua_pushstring(L, "sheet");
    lua_setfield(L, -2, "type");
    nms_lua_setnum(L, "compression", k->sheet_x[j]);
    nms_lua_setnum(L, "compression_rate", k->sheet_rate[j]);
    nms_lua_setnum(L, "force", nms_sim_state(s->sim)->sheet_force[j]);
  }
  return 1;
}

static int l_segment(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  int i = segment_arg(L, nms_sim_model(s->sim), 2);
  const nms_kin *k = nms_sim_kin(s->sim);
  lua_createtable(L, 0, 6);
  nms_lua_setnum(L, "x", k->seg_pos[i][0]);
  nms_lua_setnum(L, "y", k->seg_pos[i][1]);
  nms_lua_setnum(L, "vx", k->seg_vel[i][0]);
  nms_lua_setnum(L, "vy", k->seg_vel[i][1]);
  nms_lua_setnum(L, "angle_deg", k->seg_angle[i] * RAD2DEG);
  nms_lua_setnum(L, "omega", k->seg_omega[i]);
  return 1;
}

/* sim:point(segment, point_name) -> x, y, vx, vy */
static int l_point(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  int i = find_segment(L, m, 2);
  int p = nms_model_find_point(m, i, luaL_checkstring(L, 3));
  if (p < 0) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int k = 0; k < m->seg[i].npoints; k++) {
      if (k) luaL_addstring(&b, ", ");
      luaL_addstring(&b, m->seg[i].points[k].name);
    }
    luaL_pushresult(&b);
    return luaL_error(L, "segment '%s' has no point '%s' (points: %s)", m->seg[i].name, lua_tostring(L, 3),
                      lua_tostring(L, -1));
  }
  double pos[2], vel[2];
  nms_sim_point(s->sim, i, m->seg[i].points[p].p, pos, vel);
  lua_pushnumber(L, pos[0]);
  lua_pushnumber(L, pos[1]);
  lua_pushnumber(L, vel[0]);
  lua_pushnumber(L, vel[1]);
  return 4;
}

static int l_com(lua_State *L) {
  const nms_kin *k = nms_sim_kin(nms_lua_check_lsim(L, 1)->sim);
  lua_pushnumber(L, k->com[0]);
  lua_pushnumber(L, k->com[1]);
  lua_pushnumber(L, k->com_vel[0]);
  lua_pushnumber(L, k->com_vel[1]);
  return 4;
}

static int l_contacts(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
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
    nms_lua_setnum(L, "x", k->contact_pos[c][0]);
    nms_lua_setnum(L, "y", k->contact_pos[c][1]);
    nms_lua_setnum(L, "fx", f[0]);
    nms_lua_setnum(L, "fy", f[1]);
    lua_pushboolean(L, t);
    lua_setfield(L, -2, "touching");
    int mode = nms_sim_state(s->sim)->contact[c].mode;
    lua_pushstring(L, mode == NMS_STICKING ? "stick" : mode == NMS_TOUCHDOWN ? "touchdown" : "slide");
    lua_setfield(L, -2, "mode");
    lua_rawseti(L, -2, c + 1);
  }
  return 1;
}

static int l_set_torque(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  int j = joint_arg(L, nms_sim_model(s->sim), 2);
  double t = luaL_checknumber(L, 3);
  if (!(fabs(t) <= 1e7))
    return luaL_argerror(L, 3, lua_pushfstring(L, "torque must be in [-1e7, 1e7] N m (got %s)",
                                               luaL_tolstring(L, 3, NULL)));
  if (nms_sim_model(s->sim)->joint[j].type == NMS_JOINT_SHEET)
    return luaL_argerror(L, 2, "a sheet joint locks its rotation: it takes no torque");
  nms_sim_set_torque(s->sim, j, t);
  return 0;
}

static int l_status(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const nms_state *st = nms_sim_state(s->sim);
  static const char *names[] = {"running", "fell", "diverged"};
  lua_pushstring(L, names[st->status]);
  if (st->status == NMS_RUNNING) return 1;
  lua_pushstring(L, st->fall_reason);
  lua_pushnumber(L, (double)st->fall_step * nms_sim_model(s->sim)->dt);
  return 3;
}

static int l_hash(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  char hex[17];
  snprintf(hex, sizeof hex, "%016llx", (unsigned long long)nms_sim_hash(s->sim));
  lua_pushstring(L, hex);
  return 1;
}

static int l_save(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  int ntail = nms_sim_tail_len(s->sim);
  lsnap *snap = lua_newuserdatauv(L, sizeof *snap + (size_t)ntail * sizeof(double), 0);
  memset(snap, 0, sizeof *snap);
  snap->ntail = ntail;
  nms_sim_save(s->sim, &snap->snap, snap->tail);
  snap->scene_id = s->scene_id;
  snprintf(snap->scene, sizeof snap->scene, "%s", nms_sim_model(s->sim)->name);
  snap->nseg = nms_sim_model(s->sim)->nseg;
  luaL_setmetatable(L, SNAP_MT);
  return 1;
}

static int l_restore(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lsnap *snap = luaL_checkudata(L, 2, SNAP_MT);
  const nms_model *m = nms_sim_model(s->sim);
  if (snap->scene_id != s->scene_id)
    return luaL_error(L, "sim:restore: the snapshot is of scene '%s' (%d segments), this sim of '%s' "
                      "(%d segments)%s", snap->scene, snap->nseg, m->name, m->nseg,
                      strcmp(snap->scene, m->name) ? "" : " with other parameters");
  if (nms_sim_broken(s->sim))
    return luaL_error(L, "sim:restore: this sim's ODE world failed (%s) and cannot run again",
                      nms_sim_state(s->sim)->fall_reason);
  if (nms_sim_restore(s->sim, &snap->snap, snap->tail, snap->ntail))
    return luaL_error(L, "sim:restore: the snapshot holds %d reflex delay samples, this sim %d (the "
                      "muscles attached, their delays or the step differ from the saved sim's)",
                      snap->ntail, nms_sim_tail_len(s->sim));
  return 0;
}

/* sim:model() -> description: name, dt, mass, segments, joints, contacts */
static int l_model(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const nms_model *m = nms_sim_model(s->sim);
  lua_createtable(L, 0, 8);
  lua_pushstring(L, m->name);
  lua_setfield(L, -2, "name");
  lua_pushstring(L, m->source);
  lua_setfield(L, -2, "source");
  nms_lua_setnum(L, "dt", m->dt);
  nms_lua_setnum(L, "mass", m->total_mass);
  nms_lua_setnum(L, "gravity", m->gravity);
  nms_lua_setnum(L, "belt_speed", nms_sim_ground(s->sim)->belt_speed); /* the belt in use */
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

/* sim:ground_height(x) -> the current ground's height under x, m */
static int l_ground_height(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lua_pushnumber(L, nms_sim_ground_height(s->sim, luaL_checknumber(L, 2)));
  return 1;
}

/* sim:stats([{time_ode = bool}]) -> {refined_steps =, law_evals =, ode_step_s =, ode_steps =}: counters of the numerics
 * (steps split by touch-down refinement, muscle law evaluations); diagnostics,
 * not part of the state */
/* {bytes, snapshot_bytes, hashed_bytes, parts = {physics = bytes, ...},
 * delay_samples = {capacity, used}}: the state's size by part (the field
 * list, state.c, and the tail) and the reflexes' delay lines: the tail's
 * samples and what this model's delays at its dt use (the same count) */
static void push_state_sizes(lua_State *L, const nms_sim *sim) {
  long long tail = (long long)nms_sim_tail_len(sim) * (long long)sizeof(double);
  lua_createtable(L, 0, 5);
  nms_lua_setint(L, "bytes", (long long)sizeof(nms_state) + tail);
  nms_lua_setint(L, "snapshot_bytes", (long long)sizeof(nms_snapshot) + tail);
  nms_lua_setint(L, "hashed_bytes", (long long)nms_sim_hashed_bytes(sim));
  long long part[NMS_PART_COUNT] = {0};
  for (const nms_state_field *f = nms_state_fields; f->name; f++) part[f->part] += (long long)f->size;
  part[NMS_PART_PHYSICS] += tail; /* the delay lines' samples */
  lua_createtable(L, 0, NMS_PART_COUNT);
  for (int p = 0; p < NMS_PART_COUNT; p++) nms_lua_setint(L, nms_state_part_names[p], part[p]);
  lua_setfield(L, -2, "parts");
  const nms_actuation *a = nms_sim_actuation(sim);
  long long used = 0;
  if (a && a->muscles && a->reflex) {
    for (int k = 0; k < NMN_LINES_PER_LEG; k++) used += 2 * a->reflex_params.line_n[k];
    used += 2 * a->reflex_params.trunk_n; /* theta, dtheta */
  }
  lua_createtable(L, 0, 2);
  nms_lua_setint(L, "capacity", (long long)nms_sim_tail_len(sim));
  nms_lua_setint(L, "used", used);
  lua_setfield(L, -2, "delay_samples");
}

/* stats().adaptive: the variable step's counters (sim.h nms_adapt_stats);
 * accepted_at[k + 1]: accepted steps of h = dt 2^k */
static void push_adapt_stats(lua_State *L, const nms_sim *sim) {
  const nms_adapt_stats *a = nms_sim_adapt_stats(sim);
  const nms_model *m = nms_sim_model(sim);
  lua_createtable(L, 0, 10);
  nms_lua_setint(L, "accepted", a->accepted);
  nms_lua_setint(L, "rejected", a->rejected);
  nms_lua_setint(L, "forced", a->forced);
  nms_lua_setint(L, "rejected_touchdown", a->rejected_touchdown);
  nms_lua_setint(L, "rejected_switch", a->rejected_switch);
  nms_lua_setint(L, "single", a->single);
  nms_lua_setint(L, "physics_steps", a->physics);
  nms_lua_setnum(L, "max_err", a->max_err);
  nms_lua_setnum(L, "h_min", m->dt);
  nms_lua_setnum(L, "h_max", m->numerics.adaptive.h_max);
  lua_createtable(L, m->numerics.adaptive.levels + 1, 0);
  for (int k = 0; k <= m->numerics.adaptive.levels; k++) {
    lua_pushinteger(L, (lua_Integer)a->accepted_at[k]);
    lua_rawseti(L, -2, k + 1);
  }
  lua_setfield(L, -2, "accepted_at");
  lua_setfield(L, -2, "adaptive");
}

static int l_stats(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  if (!lua_isnoneornil(L, 2)) { /* sim:stats{time_ode = bool} */
    luaL_checktype(L, 2, LUA_TTABLE);
    static const char *const keys[] = {"time_ode", NULL};
    nms_scene_set_source(L, "sim:stats");
    nms_check_keys(L, 2, "options", keys);
    lua_getfield(L, 2, "time_ode");
    if (!lua_isnil(L, -1)) {
      if (!lua_isboolean(L, -1))
        return luaL_error(L, "sim:stats: time_ode must be a boolean (got %s)", luaL_typename(L, -1));
      nms_sim_time_ode(s->sim, lua_toboolean(L, -1));
    }
    lua_pop(L, 1);
  }
  double ode_s;
  long ode_calls;
  nms_sim_ode_time(s->sim, &ode_s, &ode_calls);
  lua_createtable(L, 0, 4);
  lua_pushinteger(L, (lua_Integer)nms_sim_refined_steps(s->sim));
  lua_setfield(L, -2, "refined_steps");
  lua_pushinteger(L, (lua_Integer)nms_sim_law_evals(s->sim));
  lua_setfield(L, -2, "law_evals");
  lua_pushnumber(L, ode_s);
  lua_setfield(L, -2, "ode_step_s");
  lua_pushinteger(L, (lua_Integer)ode_calls);
  lua_setfield(L, -2, "ode_steps");
  push_state_sizes(L, s->sim);
  lua_setfield(L, -2, "state");
  if (nms_sim_model(s->sim)->numerics.adaptive.on) push_adapt_stats(L, s->sim);
  return 1;
}

static int l_tostring(lua_State *L) {
  lsim *s = luaL_checkudata(L, 1, SIM_MT);
  if (!s->sim) lua_pushstring(L, "nms.sim (destroyed)");
  else
    lua_pushfstring(L, "nms.sim '%s' t=%f s", nms_sim_model(s->sim)->name, nms_sim_time(s->sim));
  return 1;
}

/* An actuation serves one sim at a time: binding completes its constants
 * for that sim's model (joint map, the reflexes' delay lengths and filters
 * for its dt, the column names), so a second sim would change the first's
 * run. The registry's weak table ACT_OWNER maps each bound actuation
 * userdata to its sim userdata; a bind is refused while that sim is alive
 * and still uses it. */
#define ACT_OWNER "nms.actuation.owner"

static void claim_actuation(lua_State *L, int sim_idx, int act_idx, const nms_actuation *a) {
  if (lua_getfield(L, LUA_REGISTRYINDEX, ACT_OWNER) != LUA_TTABLE) {
    lua_pop(L, 1);
    lua_newtable(L);
    lua_createtable(L, 0, 1);
    lua_pushstring(L, "kv");
    lua_setfield(L, -2, "__mode");
    lua_setmetatable(L, -2);
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, ACT_OWNER);
  }
  lua_pushvalue(L, act_idx);
  if (lua_rawget(L, -2) == LUA_TUSERDATA && !lua_rawequal(L, -1, sim_idx)) {
    const lsim *o = lua_touserdata(L, -1);
    if (o->sim && nms_sim_actuation(o->sim) == a)
      luaL_argerror(L, 2, lua_pushfstring(L, "this actuation is bound to another sim (%s); "
                                             "build one for each sim: nms.actuation.new(sim, cfg)",
                                          nms_sim_model(o->sim)->name));
  }
  lua_pop(L, 1);
  lua_pushvalue(L, act_idx);
  lua_pushvalue(L, sim_idx);
  lua_rawset(L, -3);
  lua_pop(L, 1);
}

/* attach an actuation userdata (engine/lua_actuation.c) to this sim, or
 * none (nil) */
static int l_set_actuation(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  if (s->recording) return luaL_error(L, "attach muscles before sim:record()");
  nms_actuation *a = lua_isnil(L, 2) ? NULL : nms_lua_checkactuation(L, 2);
  if (a) claim_actuation(L, 1, 2, a);
  lua_getiuservalue(L, 1, 1);
  lua_pushvalue(L, 2);
  lua_setfield(L, -2, "act"); /* keeps it alive as long as the sim */
  lua_pop(L, 1);
  if (nms_sim_set_actuation(s->sim, a)) /* binds it to the model and sets its state */
    return luaL_error(L, "sim:set_actuation: out of memory for the delay lines");
  return 0;
}

static int l_actuation(lua_State *L) {
  nms_lua_check_lsim(L, 1);
  nms_lua_sim_uv(L, 1, "act");
  return 1;
}

static const luaL_Reg sim_methods[] = {
    {"step", l_step},         {"run", l_run},
    {"on_step", l_on_step},   {"time", l_time},
    {"dt", l_dt},             {"steps", l_steps},
    {"step_size", l_step_size},
    {"joint", l_joint},       {"segment", l_segment},
    {"point", l_point},       {"com", l_com},
    {"contacts", l_contacts}, {"set_torque", l_set_torque},
    {"status", l_status},     {"hash", l_hash},
    {"save", l_save},         {"restore", l_restore},
    {"model", l_model},
    {"ground_height", l_ground_height},
    {"set_actuation", l_set_actuation},
    {"actuation", l_actuation},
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
  lua_pushvalue(L, -2);
  luaL_setfuncs(L, nms_record_methods, 1);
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
  /* the sim's methods, so Lua can extend them (nms.core.sim_methods) */
  luaL_getmetatable(L, SIM_MT);
  lua_getfield(L, -1, "__index");
  lua_setfield(L, -3, "sim_methods");
  lua_pop(L, 1);
  return 1;
}
