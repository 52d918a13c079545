/* The recording methods of the sim userdata: sim:record (the sim's
 * standard columns, the actuation's, Lua channels), sim:series,
 * sim:columns, sim:write_timeseries, sim:timeseries_file. The rows are held
 * by the recorder (recorder.h), sampled between steps (lua_sim.c). */
#include <lauxlib.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "actuation.h"
#include "lua_bind.h"
#include "lua_record.h"
#include "lua_sim_ud.h"
#include "scene.h"

static void add_col(lua_State *L, lsim *s, const char *name) {
  if (nms_rec_find(&s->rec, name) >= 0)
    luaL_error(L, "sim:record: column '%s' is recorded twice (a channel may not reuse a name)", name);
  int r = nms_rec_add_column(&s->rec, name);
  if (r == -2)
    luaL_error(L, "sim:record: column name '%s' must be non-empty without a comma, quote or line break",
               name);
  if (r < 0) luaL_error(L, "sim:record: too many recorded columns (at most %d)", NMS_REC_MAX_COLS);
}

/* the sim's standard columns (sim_columns.c), the recorder's errors raised */
static void std_columns(lua_State *L, lsim *s) {
  char name[NMS_SIM_MAX_COLS][NMS_SIM_COL_NAME];
  int n = nms_sim_column_names(s->sim, name);
  for (int i = 0; i < n; i++) add_col(L, s, name[i]);
  s->nstd = s->rec.ncol;
}

void nms_lua_record_sample(lua_State *L, int idx, lsim *s) {
  double *row = nms_rec_push(&s->rec);
  if (!row) luaL_error(L, "%s", s->rec.err[0] ? s->rec.err : "recording failed");
  nms_sim_columns_sample(s->sim, row);
  nms_actuation *a = nms_sim_actuation(s->sim);
  if (a && s->nact) nms_actuation_sample(a, nms_sim_state(s->sim), row + s->nstd);
  if (s->nchan) {
    nms_lua_sim_uv(L, idx, "chan");
    s->sampling = 1; /* the row stays put: a channel cannot step (step_once) */
    for (int c = 0; c < s->nchan; c++) {
      lua_rawgeti(L, -1, c + 1);
      lua_pushvalue(L, idx);
      if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
        s->sampling = 0;
        lua_error(L);
      }
      if (lua_type(L, -1) != LUA_TNUMBER) {
        s->sampling = 0;
        luaL_error(L, "sim:record: channel '%s' returned a %s (it must return a number)",
                   s->rec.names[s->nstd + s->nact + c], luaL_typename(L, -1));
      }
      row[s->nstd + s->nact + c] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
    s->sampling = 0;
    lua_pop(L, 1);
  }
}

/* an integer option in [lo, hi], checked before any cast */
static int opt_int(lua_State *L, int t, const char *key, const char *what, int def, int lo, int hi) {
  lua_getfield(L, t, key);
  int v = def;
  if (!lua_isnil(L, -1)) {
    int isint = 0;
    lua_Integer i = lua_tointegerx(L, -1, &isint);
    if (!isint || i < lo || i > hi)
      luaL_error(L, "%s: %s must be an integer in [%d, %d] (got %s)", what, key, lo, hi,
                 luaL_tolstring(L, -1, NULL));
    v = (int)i;
  }
  lua_pop(L, 1);
  return v;
}

/* sim:record{every = steps, channels = {name = fn(sim) -> number, ...}} */
static int l_record(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  if (s->recording) return luaL_error(L, "sim:record: already recording");
  if (s->rec.ncol) { /* columns left by an earlier call that was refused */
    nms_rec_free(&s->rec);
    s->nstd = s->nact = s->nchan = 0;
  }
  int every = 1;
  const char *file = NULL;
  if (!lua_isnoneornil(L, 2)) {
    luaL_checktype(L, 2, LUA_TTABLE);
    static const char *const keys[] = {"every", "channels", "file", NULL};
    nms_scene_set_source(L, "sim:record");
    nms_check_keys(L, 2, "options", keys);
    every = opt_int(L, 2, "every", "sim:record", 1, 1, INT_MAX);
    lua_getfield(L, 2, "file");
    if (!lua_isnil(L, -1) && lua_type(L, -1) != LUA_TSTRING)
      return luaL_error(L, "sim:record: file must be a path (got %s)", luaL_typename(L, -1));
    file = lua_tostring(L, -1);
    lua_pop(L, 1); /* the string stays alive in the options table */
  }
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
      nms_lua_sim_uv(L, 1, "chan");
      for (int i = 0; i < nk; i++) {
        lua_rawgeti(L, -2, i + 1);
        if (lua_type(L, -1) != LUA_TSTRING)
          return luaL_error(L, "sim:record: channels: each key is a column name, a string (got a %s)",
                            luaL_typename(L, -1));
        const char *name = lua_tostring(L, -1);
        add_col(L, s, name);
        lua_gettable(L, -4);
        if (!lua_isfunction(L, -1))
          return luaL_error(L, "sim:record: channel '%s' must be a function(sim) -> number (got a %s)",
                            s->rec.names[s->rec.ncol - 1], luaL_typename(L, -1));
        lua_rawseti(L, -2, ++s->nchan);
      }
      lua_pop(L, 2);
    } else if (!lua_isnil(L, -1)) {
      return luaL_error(L, "sim:record: channels must be a table {name = function} (got %s)",
                        luaL_typename(L, -1));
    }
    lua_pop(L, 1);
  }
  if (file) {
    char err[512];
    if (nms_rec_stream(&s->rec, file, err, sizeof err)) return luaL_error(L, "sim:record: %s", err);
  }
  s->recording = 1;
  nms_lua_record_sample(L, 1, s);
  return 0;
}

/* sim:series() -> {name = {values...}, ...}: the rows recorded so far, each
 * column read from the recorder on first use (so a long run's series costs
 * only the columns a script reads). Upvalues: sim, row count, deleted keys. */
static int series_load(lua_State *L, int t, const char *name) {
  lsim *s = nms_lua_check_lsim(L, lua_upvalueindex(1));
  size_t nrow = (size_t)lua_tointeger(L, lua_upvalueindex(2));
  int c = nms_rec_find(&s->rec, name);
  if (c < 0) return 0;
  double *v = malloc((nrow ? nrow : 1) * sizeof *v);
  if (!v) return luaL_error(L, "sim:series: out of memory");
  if (nms_rec_read_column(&s->rec, c, nrow, v)) {
    free(v);
    return luaL_error(L, "sim:series: %s", s->rec.err);
  }
  lua_createtable(L, (int)nrow, 0);
  for (size_t r = 0; r < nrow; r++) {
    lua_pushnumber(L, v[r]);
    lua_rawseti(L, -2, (lua_Integer)r + 1);
  }
  free(v);
  lua_pushstring(L, name);
  lua_pushvalue(L, -2);
  lua_rawset(L, t); /* [.., column] */
  return 1;
}

static int series_index(lua_State *L) {
  if (lua_type(L, 2) != LUA_TSTRING) return 0;
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(3)) != LUA_TNIL) return 0; /* deleted */
  lua_pop(L, 1);
  const char *name = lua_tostring(L, 2);
  if (!series_load(L, 1, name)) lua_pushnil(L);
  return 1;
}

/* t.x = nil on a column not yet read deletes it; any other value is kept */
static int series_newindex(lua_State *L) {
  if (lua_isnil(L, 3)) {
    lua_pushvalue(L, 2);
    lua_pushboolean(L, 1);
    lua_rawset(L, lua_upvalueindex(3));
    return 0;
  }
  lua_pushvalue(L, 2);
  lua_pushnil(L);
  lua_rawset(L, lua_upvalueindex(3));
  lua_rawset(L, 1);
  return 0;
}

/* pairs(series): every column read first */
static int series_pairs(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, lua_upvalueindex(1));
  for (int c = 0; c < s->rec.ncol; c++) {
    lua_pushstring(L, s->rec.names[c]);
    int got = lua_rawget(L, 1) != LUA_TNIL;
    lua_pop(L, 1);
    lua_pushstring(L, s->rec.names[c]);
    int del = lua_rawget(L, lua_upvalueindex(3)) != LUA_TNIL;
    lua_pop(L, 1);
    if (!got && !del) {
      series_load(L, 1, s->rec.names[c]);
      lua_pop(L, 1);
    }
  }
  lua_getglobal(L, "next");
  lua_pushvalue(L, 1);
  lua_pushnil(L);
  return 3;
}

static int l_series(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lua_newtable(L); /* [sim, series] */
  lua_createtable(L, 0, 3); /* [sim, series, mt] */
  static const struct { const char *n; lua_CFunction f; } mm[] = {
      {"__index", series_index}, {"__newindex", series_newindex}, {"__pairs", series_pairs}};
  lua_newtable(L); /* [sim, series, mt, deleted] */
  for (int i = 0; i < 3; i++) {
    lua_pushvalue(L, 1);
    lua_pushinteger(L, (lua_Integer)s->rec.nrow);
    lua_pushvalue(L, -3);
    lua_pushcclosure(L, mm[i].f, 3);
    lua_setfield(L, -3, mm[i].n);
  }
  lua_pop(L, 1);
  lua_setmetatable(L, -2); /* [sim, series] */
  return 1;
}

/* sim:timeseries_file() -> the CSV being streamed (record{file =}), or nil */
static int l_timeseries_file(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const char *p = nms_rec_stream_path(&s->rec);
  if (p) lua_pushstring(L, p);
  else lua_pushnil(L);
  return 1;
}

static int l_columns(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  lua_createtable(L, s->rec.ncol, 0);
  for (int c = 0; c < s->rec.ncol; c++) {
    lua_pushstring(L, s->rec.names[c]);
    lua_rawseti(L, -2, c + 1);
  }
  return 1;
}

static int l_write_timeseries(lua_State *L) {
  lsim *s = nms_lua_check_lsim(L, 1);
  const char *path = luaL_checkstring(L, 2);
  char err[512];
  if (nms_rec_write_csv(&s->rec, path, err, sizeof err)) return luaL_error(L, "%s", err);
  lua_pushinteger(L, (lua_Integer)s->rec.nrow);
  return 1;
}

const luaL_Reg nms_record_methods[] = {
    {"record", l_record},
    {"series", l_series},
    {"columns", l_columns},
    {"write_timeseries", l_write_timeseries},
    {"timeseries_file", l_timeseries_file},
    {NULL, NULL}};
