/* The sim userdata and its checks (engine/lua_sim_ud.c): what the sim's
 * binding files share (lua_sim.c, lua_record.c) and nothing else includes;
 * the other bindings take a sim through lua_bind.h's nms_lua_checksim. */
#ifndef NMS_LUA_SIM_UD_H
#define NMS_LUA_SIM_UD_H

#include <lauxlib.h>
#include <lua.h>
#include <stdint.h>

#include "recorder.h"
#include "sim.h"

#define MAX_CB 32
#define SIM_MT "nms.sim" /* the sim userdata's metatable */

typedef struct lsim {
  nms_sim *sim;
  nms_recorder rec;
  int recording, rec_every; /* sample every rec_every steps */
  int nstd, nact;           /* standard and actuation columns; Lua channels follow */
  int nchan;
  int ncb;
  int cb_every[MAX_CB];
  int sampling;      /* inside a channel function: no stepping */
  uint64_t scene_id; /* what a snapshot of this sim must match */
} lsim;

/* The sim at stack index i (a method's upvalue 1 is the sim metatable). */
lsim *nms_lua_check_lsim(lua_State *L, int i);
/* Pushes field `field` of the sim's uservalue table (cb, chan, act). */
void nms_lua_sim_uv(lua_State *L, int idx, const char *field);

#endif
