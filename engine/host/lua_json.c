/* nms.json: encode Lua tables as JSON through cJSON. Object keys are
 * sorted, so the same table always gives the same bytes. Sequences become
 * arrays; nms.json.null (a light userdata) becomes null; NaN and Inf,
 * which JSON cannot hold, become null too. */
#include <cJSON.h>
#include <lauxlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lua_bind.h"

static int is_null(lua_State *L, int idx) {
  return lua_type(L, idx) == LUA_TLIGHTUSERDATA && lua_touserdata(L, idx) == NULL;
}

static int cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The cJSON tree and printed text of one encode/decode call live in a box that
 * is a to-be-closed userdata: luaL_error (a longjmp) anywhere below closes it,
 * so an error in a nested value, a bad key or a Lua memory error frees
 * everything instead of leaking the partly built tree. */
#define BOX_MT "nms.json.box"

typedef struct json_box {
  cJSON *j;
  char *s;
} json_box;

static int box_close(lua_State *L) {
  json_box *b = luaL_checkudata(L, 1, BOX_MT);
  cJSON_Delete(b->j);
  free(b->s);
  b->j = NULL;
  b->s = NULL;
  return 0;
}

static json_box *push_box(lua_State *L) {
  json_box *b = lua_newuserdatauv(L, sizeof *b, 0); /* [box] */
  b->j = NULL;
  b->s = NULL;
  if (luaL_newmetatable(L, BOX_MT)) { /* [box, mt] */
    lua_pushcfunction(L, box_close);
    lua_setfield(L, -2, "__close");
    lua_pushcfunction(L, box_close);
    lua_setfield(L, -2, "__gc");
  }
  lua_setmetatable(L, -2); /* [box] */
  lua_toclose(L, -1);
  return b;
}

static cJSON *checked(lua_State *L, cJSON *j) {
  if (!j) luaL_error(L, "json: out of memory");
  return j;
}

/* the node for the value at idx: a scalar, or an empty array or object that
 * fill() then populates once the node hangs in the tree */
static cJSON *new_node(lua_State *L, int idx, int depth, int *is_array) {
  *is_array = 0;
  idx = lua_absindex(L, idx);
  if (depth > 64) luaL_error(L, "json: nesting too deep (a cycle?)");
  switch (lua_type(L, idx)) {
    case LUA_TNIL: return checked(L, cJSON_CreateNull());
    case LUA_TBOOLEAN: return checked(L, cJSON_CreateBool(lua_toboolean(L, idx)));
    case LUA_TNUMBER: {
      double v = lua_tonumber(L, idx);
      if (!isfinite(v)) return checked(L, cJSON_CreateNull());
      return checked(L, cJSON_CreateNumber(v));
    }
    case LUA_TSTRING: return checked(L, cJSON_CreateString(lua_tostring(L, idx)));
    case LUA_TLIGHTUSERDATA:
      if (is_null(L, idx)) return checked(L, cJSON_CreateNull());
      break;
    case LUA_TTABLE: {
      lua_Integer n = (lua_Integer)lua_rawlen(L, idx), nkeys = 0;
      luaL_checkstack(L, 4, "json: nesting too deep");
      lua_pushnil(L);
      while (lua_next(L, idx)) {
        nkeys++;
        lua_pop(L, 1);
      }
      *is_array = n > 0 && nkeys == n;
      return checked(L, *is_array ? cJSON_CreateArray() : cJSON_CreateObject());
    }
    default: break;
  }
  luaL_error(L, "json: cannot encode a %s", luaL_typename(L, idx));
  return NULL;
}

/* the children of the table at idx into node (already in the tree) */
static void fill(lua_State *L, int idx, cJSON *node, int depth) {
  int is_array;
  idx = lua_absindex(L, idx);
  luaL_checkstack(L, 4, "json: nesting too deep");
  if (cJSON_IsArray(node)) {
    lua_Integer n = (lua_Integer)lua_rawlen(L, idx);
    for (lua_Integer i = 1; i <= n; i++) {
      lua_rawgeti(L, idx, i);
      cJSON *c = new_node(L, -1, depth + 1, &is_array);
      cJSON_AddItemToArray(node, c);
      if (cJSON_IsArray(c) || cJSON_IsObject(c)) fill(L, -1, c, depth + 1);
      lua_pop(L, 1);
    }
    return;
  }
  /* object: string keys, sorted so the same table always gives the same bytes;
   * the key list is a userdata, so the GC frees it if an error jumps out */
  int nkeys = 0;
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    nkeys++;
    lua_pop(L, 1);
  }
  const char **keys = lua_newuserdatauv(L, sizeof *keys * (size_t)(nkeys + 1), 0); /* [keys] */
  int k = 0;
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    lua_pop(L, 1);
    if (lua_type(L, -1) != LUA_TSTRING)
      luaL_error(L, "json: object keys must be strings (got %s)", luaL_typename(L, -1));
    keys[k++] = lua_tostring(L, -1); /* the table keeps the string alive */
  }
  qsort(keys, (size_t)k, sizeof *keys, cmp);
  for (int i = 0; i < k; i++) {
    lua_getfield(L, idx, keys[i]);
    cJSON *c = new_node(L, -1, depth + 1, &is_array);
    cJSON_AddItemToObject(node, keys[i], c);
    if (cJSON_IsArray(c) || cJSON_IsObject(c)) fill(L, -1, c, depth + 1);
    lua_pop(L, 1);
  }
  lua_pop(L, 1); /* [] */
}

static int l_encode(lua_State *L) {
  int is_array;
  luaL_checkany(L, 1);
  int pretty = lua_toboolean(L, 2);
  lua_settop(L, 2);
  json_box *b = push_box(L); /* [v, pretty, box] */
  b->j = new_node(L, 1, 0, &is_array);
  if (cJSON_IsArray(b->j) || cJSON_IsObject(b->j)) fill(L, 1, b->j, 0);
  b->s = pretty ? cJSON_Print(b->j) : cJSON_PrintUnformatted(b->j);
  if (!b->s) return luaL_error(L, "json: out of memory");
  lua_pushstring(L, b->s); /* [v, pretty, box, s] */
  return 1;                /* returning closes the box */
}

/* pushes j; the nesting cJSON accepts (1000) is deeper than the C stack slots
 * a C function is given (LUA_MINSTACK), so every level checks for room */
static void push_json(lua_State *L, const cJSON *j) {
  luaL_checkstack(L, 3, "json: nesting too deep");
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
  lua_settop(L, 1);
  json_box *b = push_box(L); /* [s, box] */
  b->j = cJSON_Parse(s);
  if (!b->j) {
    /* lua_pushfstring has no precision: cut the context here */
    const char *e = cJSON_GetErrorPtr();
    char near[21];
    snprintf(near, sizeof near, "%s", e ? e : "?");
    return luaL_error(L, "json: parse error near '%s'", near);
  }
  push_json(L, b->j); /* [s, box, value] */
  return 1;           /* returning closes the box */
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
