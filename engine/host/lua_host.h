/* The Lua host: a Lua 5.4 state with the `nms` module (C bindings plus the
 * Lua library in scripts/nms/), script running with tracebacks, -D params. */
#ifndef NMS_LUA_HOST_H
#define NMS_LUA_HOST_H

#include <lua.h>
#include <signal.h>
#include <stddef.h>

/* Set by Ctrl-C at the prompt (engine/host/repl.c); sim:run and sim:step check it
 * between steps and stop with an error, leaving the sim intact. */
extern volatile sig_atomic_t nms_interrupt_flag;

struct nms_sim;

typedef struct nms_host_opts {
  const char *script;   /* NULL for a bare interactive prompt */
  const char *out_dir;  /* NULL: out/<scenario> */
  int nparams;
  const char *param_key[64], *param_val[64];
  int interactive;
  int nargs;            /* words after the command (nms regress PATH ...): nms.args */
  const char *args[64];
} nms_host_opts;

/* The folder holding scripts/nms/init.lua ($NMS_HOME, the source tree or
 * share/nms), into buf. */
void nms_host_home(char *buf, size_t n);

/* Creates the Lua state with `nms` loaded; NULL on failure (message printed). */
lua_State *nms_host_new(const nms_host_opts *o);
/* Runs the script (if any); prints "file:line: message" and a traceback on
 * error. Returns 0 on success. */
int nms_host_run(lua_State *L, const nms_host_opts *o);
/* Runs a chunk string with the traceback handler; returns 0 on success. */
int nms_host_dostring(lua_State *L, const char *code, const char *name);
/* The interactive prompt (engine/host/repl.c). */
int nms_repl(lua_State *L);
/* nms.complete(text) -> sorted list of the prompt's completions (engine/host/repl.c). */
int nms_lua_complete(lua_State *L);

/* Binding modules (each pushes one table, put at nms.<name>). */
int nms_open_sim(lua_State *L);
int nms_open_mtu(lua_State *L);
int nms_open_reflex(lua_State *L);
int nms_open_render(lua_State *L);
int nms_open_parallel(lua_State *L);
int nms_open_mpi(lua_State *L); /* engine/host/lua_mpi.h */
int nms_open_json(lua_State *L);
int nms_open_actuation(lua_State *L);

/* sim:figure() (engine/host/lua_sim_figure.c). */
int nms_lua_sim_figure(lua_State *L);
/* Adds nms.core's system helpers to the table on top (engine/host/lua_sys.c). */
void nms_lua_sys_functions(lua_State *L);

/* Raises a Lua error when the run was interrupted (SIGINT, SIGTERM) or is
 * over its wall-clock budget (-D max_wall_s=); cheap enough for every step. */
void nms_host_check_budget(lua_State *L);
/* engine/host/lua_guard.c: SIGINT/SIGTERM handlers, the wall-clock budget
 * (0: none); finishing: the outputs are being closed, nothing is raised;
 * the exit code a signal asks for (128 + signal), or 0. */
void nms_guard_install(lua_State *L, double max_wall_s, int signals);
void nms_guard_finishing(lua_State *L);
/* on = 1: nothing is raised until the matching on = 0 (outputs being closed
 * in the middle of a run, e.g. in a forked worker); nestable */
void nms_guard_hold(lua_State *L, int on);
int nms_guard_exit_code(void);
/* "" while not interrupted, else why ("SIGINT", "wall-clock budget ...") */
const char *nms_host_interrupted(void);
/* Adds the perturbation methods to the sim method table on top (engine/lua_perturb.c);
 * the host calls it on nms.core.sim_methods after nms_open_sim. */
void nms_lua_perturb_methods(lua_State *L);
struct nms_model;
/* "a, b, c": the model's segment (joints = 0) or joint names, pushed on the stack. */
const char *nms_lua_names(lua_State *L, const struct nms_model *m, int joints);
/* A segment's index by name; raises "<what>unknown segment 'x' (segments: ...)". */
int nms_lua_segment_index(lua_State *L, const struct nms_model *m, const char *name, const char *what);

/* Checks that argument idx is a sim; raises a Lua error otherwise. */
struct nms_sim *nms_lua_checksim(lua_State *L, int idx);

#endif
