/* nms.reflex: Lua binding of the reflex gain set (see lua_reflex.h). */
#include "lua_reflex.h"

#include <lauxlib.h>
#include <math.h>
#include <string.h>

static const char *const wiring_names[] = {"paper", "simulink", NULL};
static const char *const load_names[] = {"bodyweight", "hat", NULL};
static const char *const option_keys[] = {"hip_wiring", "load_norm", "delay_prefill", NULL};

static int known_key(const char *k) {
  if (nmn_gain_find(k) >= 0) return 1;
  for (int i = 0; option_keys[i]; i++)
    if (strcmp(option_keys[i], k) == 0) return 1;
  return 0;
}

/* pushes "G_SOL, G_TA, ..., delay_prefill" */
static void push_valid_list(lua_State *L) {
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int i = 0; i < nmn_gain_count; i++) {
    if (i) luaL_addstring(&b, ", ");
    luaL_addstring(&b, nmn_gain_table[i].name);
  }
  for (int i = 0; option_keys[i]; i++) {
    luaL_addstring(&b, ", ");
    luaL_addstring(&b, option_keys[i]);
  }
  luaL_pushresult(&b);
}

/* option string at the top of the stack -> index in names, or a Lua error */
static int read_option(lua_State *L, const char *where, const char *key,
                       const char *const names[]) {
  const char *v = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
  for (int i = 0; v && names[i]; i++)
    if (strcmp(names[i], v) == 0) return i;
  return luaL_error(L, "%s: %s must be '%s' or '%s' (got %s%s%s)", where, key, names[0],
                    names[1], v ? "'" : "a ", v ? v : luaL_typename(L, -1), v ? "'" : "");
}

void nms_lua_read_gains(lua_State *L, int idx, nmn_gains *g, const char *where) {
  if (lua_isnoneornil(L, idx)) return;
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx))
    luaL_error(L, "%s: reflex gains must be a table (got a %s)", where, luaL_typename(L, idx));

  /* unknown keys: report the first in sorted order, so the message does not
   * depend on the table's traversal order. The key strings stay alive while
   * they are keys of the (unchanged) table. */
  const char *bad = NULL;
  int nonstring = 0;
  lua_pushnil(L); /* [nil] */
  while (lua_next(L, idx)) { /* [key, value] */
    if (lua_type(L, -2) != LUA_TSTRING) {
      nonstring = 1;
    } else {
      const char *k = lua_tostring(L, -2);
      if (!known_key(k) && (!bad || strcmp(k, bad) < 0)) bad = k;
    }
    lua_pop(L, 1); /* [key] */
  }
  if (nonstring) luaL_error(L, "%s: reflex gain keys must be strings", where);
  if (bad) {
    push_valid_list(L); /* [list] */
    luaL_error(L, "%s: unknown reflex gain '%s' (valid: %s)", where, bad, lua_tostring(L, -1));
  }

  /* numeric gains, in table order */
  for (int i = 0; i < nmn_gain_count; i++) {
    const char *name = nmn_gain_table[i].name;
    int t = lua_getfield(L, idx, name); /* [v] */
    if (t != LUA_TNIL) {
      int isnum = 0;
      double v = lua_type(L, -1) == LUA_TNUMBER ? lua_tonumberx(L, -1, &isnum) : 0.0;
      if (!isnum || !isfinite(v))
        luaL_error(L, "%s: gain '%s' must be a finite number", where, name);
      *nmn_gain_ptr(g, i) = v;
    }
    lua_pop(L, 1); /* [] */
  }

  /* options */
  if (lua_getfield(L, idx, "hip_wiring") != LUA_TNIL) /* [v] */
    g->hip_wiring = read_option(L, where, "hip_wiring", wiring_names) == 0
                        ? NMN_WIRING_PAPER
                        : NMN_WIRING_SIMULINK;
  lua_pop(L, 1);
  if (lua_getfield(L, idx, "load_norm") != LUA_TNIL) /* [v] */
    g->load_norm = read_option(L, where, "load_norm", load_names) == 0 ? NMN_LOAD_BODYWEIGHT
                                                                        : NMN_LOAD_HAT;
  lua_pop(L, 1);
  int t = lua_getfield(L, idx, "delay_prefill"); /* [v] */
  if (t != LUA_TNIL) {
    if (t != LUA_TBOOLEAN) luaL_error(L, "%s: delay_prefill must be a boolean", where);
    g->delay_prefill = lua_toboolean(L, -1);
  }
  lua_pop(L, 1); /* [] */

  /* delays >= 0 (the capacity check needs dt: the engine repeats it) */
  char err[200];
  if (nmn_gains_check(g, 0.0, err, sizeof err)) luaL_error(L, "%s: %s", where, err);
}

void nms_lua_push_gains(lua_State *L, const nmn_gains *g) {
  lua_createtable(L, 0, nmn_gain_count + 3); /* [t] */
  for (int i = 0; i < nmn_gain_count; i++) {
    lua_pushnumber(L, nmn_gain_get(g, i));
    lua_setfield(L, -2, nmn_gain_table[i].name);
  }
  lua_pushstring(L, wiring_names[g->hip_wiring == NMN_WIRING_SIMULINK]);
  lua_setfield(L, -2, "hip_wiring");
  lua_pushstring(L, load_names[g->load_norm == NMN_LOAD_HAT]);
  lua_setfield(L, -2, "load_norm");
  lua_pushboolean(L, g->delay_prefill);
  lua_setfield(L, -2, "delay_prefill"); /* [t] */
}

static int l_defaults(lua_State *L) {
  nmn_gains g;
  nmn_gains_default(&g);
  nms_lua_push_gains(L, &g);
  return 1;
}

static int l_seed_ref(lua_State *L) {
  nmn_gains g;
  nmn_gains_seed_ref(&g);
  nms_lua_push_gains(L, &g);
  return 1;
}

static int l_info(lua_State *L) {
  lua_createtable(L, nmn_gain_count, 0); /* [arr] */
  for (int i = 0; i < nmn_gain_count; i++) {
    const nmn_gain_info *e = &nmn_gain_table[i];
    lua_createtable(L, 0, 6); /* [arr, row] */
    lua_pushstring(L, e->name);
    lua_setfield(L, -2, "name");
    lua_pushnumber(L, e->def);
    lua_setfield(L, -2, "default");
    lua_pushnumber(L, e->lo);
    lua_setfield(L, -2, "lo");
    lua_pushnumber(L, e->hi);
    lua_setfield(L, -2, "hi");
    lua_pushstring(L, e->unit);
    lua_setfield(L, -2, "unit");
    lua_pushstring(L, e->doc);
    lua_setfield(L, -2, "doc");
    lua_rawseti(L, -2, i + 1); /* [arr] */
  }
  return 1;
}

static int l_resolve(lua_State *L) {
  static const char *const bases[] = {"default", "seed_ref", NULL};
  int base = luaL_checkoption(L, 2, "default", bases);
  nmn_gains g;
  if (base == 1)
    nmn_gains_seed_ref(&g);
  else
    nmn_gains_default(&g);
  if (!lua_isnoneornil(L, 1)) luaL_checktype(L, 1, LUA_TTABLE);
  nms_lua_read_gains(L, 1, &g, "reflex.resolve");
  nms_lua_push_gains(L, &g);
  return 1;
}

int nms_open_reflex(lua_State *L) {
  static const luaL_Reg fns[] = {
      {"defaults", l_defaults},
      {"seed_ref", l_seed_ref},
      {"info", l_info},
      {"resolve", l_resolve},
      {NULL, NULL},
  };
  luaL_newlib(L, fns); /* [reflex] */
  return 1;
}
