/* nms.json: encode Lua tables as JSON through cJSON. Object keys are
 * sorted, so the same table always gives the same bytes. Sequences become
 * arrays; nms.json.null (a light userdata) becomes null; NaN and Inf,
 * which JSON cannot hold, become null too. */
#include <cJSON.h>
#include <lauxlib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lua_host.h"

static int is_null(lua_State *L, int idx) {
  return lua_type(L, idx) == LUA_TLIGHTUSERDATA && lua_touserdata(L, idx) == NULL;
}

static int cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static cJSON *to_json(lua_State *L, int idx, int depth) {
  if (depth > 64) luaL_error(L, "json: nesting too deep (a cycle?)");
  idx = lua_absindex(L, idx);
  switch (lua_type(L, idx)) {
    case LUA_TNIL: return cJSON_CreateNull();
    case LUA_TBOOLEAN: return cJSON_CreateBool(lua_toboolean(L, idx));
    case LUA_TNUMBER: {
      double v = lua_tonumber(L, idx);
      if (!isfinite(v)) return cJSON_CreateNull();
      return cJSON_CreateNumber(v);
    }
    case LUA_TSTRING: return cJSON_CreateString(lua_tostring(L, idx));
    case LUA_TLIGHTUSERDATA:
      if (is_null(L, idx)) return cJSON_CreateNull();
      break;
    case LUA_TTABLE: {
      lua_Integer n = (lua_Integer)lua_rawlen(L, idx);
      int nkeys = 0;
      lua_pushnil(L);
      while (lua_next(L, idx)) {
        nkeys++;
        lua_pop(L, 1);
      }
      if (n > 0 && nkeys == n) {
        cJSON *a = cJSON_CreateArray();
        for (lua_Integer i = 1; i <= n; i++) {
          lua_rawgeti(L, idx, i);
          cJSON_AddItemToArray(a, to_json(L, -1, depth + 1));
          lua_pop(L, 1);
        }
        return a;
      }
      char **keys = malloc(sizeof *keys * (size_t)(nkeys + 1));
      int k = 0;
      lua_pushnil(L);
      while (lua_next(L, idx)) {
        lua_pop(L, 1);
        if (lua_type(L, -1) != LUA_TSTRING) {
          free(keys);
          luaL_error(L, "json: object keys must be strings (got %s)", luaL_typename(L, -1));
        }
        keys[k++] = (char *)lua_tostring(L, -1);
      }
      qsort(keys, (size_t)k, sizeof *keys, cmp);
      cJSON *o = cJSON_CreateObject();
      for (int i = 0; i < k; i++) {
        lua_getfield(L, idx, keys[i]);
        cJSON_AddItemToObject(o, keys[i], to_json(L, -1, depth + 1));
        lua_pop(L, 1);
      }
      free(keys);
      return o;
    }
    default: break;
  }
  luaL_error(L, "json: cannot encode a %s", luaL_typename(L, idx));
  return NULL;
}

static int l_encode(lua_State *L) {
  luaL_checkany(L, 1);
  int pretty = lua_toboolean(L, 2);
  cJSON *j = to_json(L, 1, 0);
  char *s = pretty ? cJSON_Print(j) : cJSON_PrintUnformatted(j);
  cJSON_Delete(j);
  if (!s) return luaL_error(L, "json: out of memory");
  lua_pushstring(L, s);
  free(s);
  return 1;
}

static void push_json(lua_State *L, const cJSON *j) {
  if (cJSON_IsNull(j)) lua_pushlightuserdata(L, NULL);
  else if (cJSON_IsBool(j)) lua_pushboolean(L, cJSON_IsTrue(j));
  else if (cJSON_IsNumber(j)) lua_pushnumber(L, j->valuedouble);
  else if (cJSON_IsString(j)) lua_pushstring(L, j->valuestring);
  else if (cJSON_IsArray(j)) {
    lua_newtable(L);
    int i = 1;
    for (const cJSON *c = j->child; c; c = c->next, i++) {
      push_json(L, c);
      lua_rawseti(L, -2, i);
    }
  } else {
    lua_newtable(L);
    for (const cJSON *c = j->child; c; c = c->next) {
      push_json(L, c);
      lua_setfield(L, -2, c->string);
    }
  }
}

static int l_decode(lua_State *L) {
  const char *s = luaL_checkstring(L, 1);
  cJSON *j = cJSON_Parse(s);
  if (!j) {
    const char *e = cJSON_GetErrorPtr();
    return luaL_error(L, "json: parse error near '%.20s'", e ? e : "?");
  }
  push_json(L, j);
  cJSON_Delete(j);
  return 1;
}

int nms_open_json(lua_State *L) {
  lua_newtable(L);
  lua_pushcfunction(L, l_encode);
  lua_setfield(L, -2, "encode");
  lua_pushcfunction(L, l_decode);
  lua_setfield(L, -2, "decode");
  lua_pushlightuserdata(L, NULL);
  lua_setfield(L, -2, "null");
  return 1;
}
