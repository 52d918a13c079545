/* sim:figure(): the current pose as a Lua figure table (the format is
 * documented in render/figure.h), for frames, filmstrips and user drawing. */
#include <lauxlib.h>

#include "figure.h"
#include "lua_host.h"
#include "sim.h"

static void setnum(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

static void push_xy(lua_State *L, const double p[2]) {
  lua_createtable(L, 2, 0);
  lua_pushnumber(L, p[0]);
  lua_rawseti(L, -2, 1);
  lua_pushnumber(L, p[1]);
  lua_rawseti(L, -2, 2);
}

/* sim:figure() -> the current pose as a figure table (render/figure.h) */
int nms_lua_sim_figure(lua_State *L) {
  nms_sim *sim = nms_lua_checksim(L, 1);
  static nmv_figure f; /* large; filled and pushed before anything else runs */
  nms_sim_fill_figure(sim, &f);
  lua_createtable(L, 0, 10);
  setnum(L, "time", f.time);
  lua_pushstring(L, f.title);
  lua_setfield(L, -2, "title");
  lua_createtable(L, f.nsegments, 0);
  for (int i = 0; i < f.nsegments; i++) {
    lua_createtable(L, 0, 4);
    push_xy(L, f.segments[i].a), lua_setfield(L, -2, "a");
    push_xy(L, f.segments[i].b), lua_setfield(L, -2, "b");
    setnum(L, "side", f.segments[i].side);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "segments");
  lua_createtable(L, f.njoints, 0);
  for (int i = 0; i < f.njoints; i++) {
    lua_createtable(L, 0, 2);
    push_xy(L, f.joints[i].p), lua_setfield(L, -2, "p");
    setnum(L, "side", f.joints[i].side);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "joints");
  lua_createtable(L, f.nmuscles, 0);
  for (int i = 0; i < f.nmuscles; i++) {
    lua_createtable(L, 0, 4);
    lua_createtable(L, f.muscles[i].npoints, 0);
    for (int k = 0; k < f.muscles[i].npoints; k++) push_xy(L, f.muscles[i].p[k]), lua_rawseti(L, -2, k + 1);
    lua_setfield(L, -2, "points");
    setnum(L, "act", f.muscles[i].activation);
    setnum(L, "kind", f.muscles[i].kind);
    setnum(L, "side", f.muscles[i].side);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "muscles");
  lua_createtable(L, f.ncontacts, 0);
  for (int i = 0; i < f.ncontacts; i++) {
    lua_createtable(L, 0, 2);
    push_xy(L, f.contacts[i].p), lua_setfield(L, -2, "p");
    push_xy(L, f.contacts[i].force), lua_setfield(L, -2, "f");
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "contacts");
  lua_createtable(L, f.npushes, 0);
  for (int i = 0; i < f.npushes; i++) {
    lua_createtable(L, 0, 3);
    push_xy(L, f.pushes[i].p), lua_setfield(L, -2, "p");
    push_xy(L, f.pushes[i].force), lua_setfield(L, -2, "f");
    setnum(L, "torque", f.pushes[i].torque);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "pushes");
  lua_createtable(L, f.nground, 0);
  for (int i = 0; i < f.nground; i++) push_xy(L, f.ground[i]), lua_rawseti(L, -2, i + 1);
  lua_setfield(L, -2, "ground");
  if (f.treadmill) {
    lua_createtable(L, 0, 2);
    setnum(L, "speed", f.belt_speed);
    setnum(L, "phase", f.belt_phase);
    lua_setfield(L, -2, "treadmill");
  }
  lua_createtable(L, 0, 2);
  push_xy(L, f.camera.center), lua_setfield(L, -2, "center");
  setnum(L, "scale", f.camera.m_per_height);
  lua_setfield(L, -2, "camera");
  return 1;
}

