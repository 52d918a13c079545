/* The sim userdata's checks and uservalue, below every binding that takes
 * a sim (lua_sim.c, lua_record.c, lua_actuation.c), so none of them needs
 * another's file. */
#include <lauxlib.h>
#include <lua.h>

#include "lua_bind.h"
#include "lua_sim_ud.h"

/* The sim at stack index i. The methods carry the sim metatable as upvalue 1,
 * so the common case is one metatable comparison, not a registry lookup by
 * name (a controller calls these every step); anything else goes through
 * luaL_checkudata and its error message. */
lsim *nms_lua_check_lsim(lua_State *L, int i) {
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

nms_sim *nms_lua_checksim(lua_State *L, int idx) { return nms_lua_check_lsim(L, idx)->sim; }

/* the uservalue table of a sim: { cb = {fn...}, chan = {fn...}, act = actuation userdata } */
void nms_lua_sim_uv(lua_State *L, int idx, const char *field) {
  lua_getiuservalue(L, idx, 1);
  lua_getfield(L, -1, field);
  lua_remove(L, -2);
}
