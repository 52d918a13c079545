/* The recording methods of the sim userdata (engine/lua_record.c), which
 * lua_sim.c puts in the sim's method table and calls between steps. */
#ifndef NMS_LUA_RECORD_H
#define NMS_LUA_RECORD_H

#include <lauxlib.h>
#include <lua.h>

#include "lua_sim_ud.h"

/* Appends the row of now: standard, actuation and channel columns
 * (between steps). */
void nms_lua_record_sample(lua_State *L, int idx, lsim *s);
/* sim:record, series, columns, write_timeseries, timeseries_file */
extern const luaL_Reg nms_record_methods[];

#endif
