/* What a Lua binding file needs, and no more: the sim userdata check, name
 * lookups for error messages, the interruption and budget checks a long
 * C loop makes, and the openers of the binding modules (each pushes one
 * table, which the host, engine/host/lua_host.c, puts at nms.<name>).
 * The bindings of muscles/ and render/ have their own headers (lua_mtu.h,
 * lua_reflex.h, lua_render.h); the host's own API is lua_host.h. */
#ifndef NMS_LUA_BIND_H
#define NMS_LUA_BIND_H

#include <lua.h>
#include <signal.h>

struct nms_sim;
struct nms_model;

/* Checks that argument idx is a sim; raises a Lua error otherwise
 * (engine/lua_sim.c). */
struct nms_sim *nms_lua_checksim(lua_State *L, int idx);
/* "a, b, c": the model's segment (joints = 0) or joint names, pushed on the stack. */
const char *nms_lua_names(lua_State *L, const struct nms_model *m, int joints);
/* A segment's index by name; raises "<what>unknown segment 'x' (segments: ...)". */
int nms_lua_segment_index(lua_State *L, const struct nms_model *m, const char *name, const char *what);

/* Set by Ctrl-C at the prompt (engine/host/repl.c); sim:run and sim:step check it
 * between steps and stop with an error, leaving the sim intact. */
extern volatile sig_atomic_t nms_interrupt_flag;
/* Raises a Lua error when the run was interrupted (SIGINT, SIGTERM) or is
 * over its wall-clock budget (-D max_wall_s=); cheap enough for every step
 * (engine/host/lua_guard.c). */
void nms_host_check_budget(lua_State *L);

/* The binding modules of engine/ and engine/host/. */
int nms_open_sim(lua_State *L);       /* nms.core (engine/lua_sim.c) */
int nms_open_actuation(lua_State *L); /* nms.actuation (engine/lua_actuation.c) */
int nms_open_json(lua_State *L);      /* nms.json (engine/host/lua_json.c) */
/* Adds the perturbation methods to the sim method table on top (engine/lua_perturb.c);
 * the host calls it on nms.core.sim_methods after nms_open_sim. */
void nms_lua_perturb_methods(lua_State *L);
/* sim:figure() (engine/host/lua_sim_figure.c). */
int nms_lua_sim_figure(lua_State *L);
/* Adds nms.core's system helpers to the table on top (engine/host/lua_sys.c). */
void nms_lua_sys_functions(lua_State *L);

#endif
