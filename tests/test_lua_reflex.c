/* Tests of the nms.reflex Lua binding (engine/lua_reflex.c): the tables
 * it pushes and the errors of nms_lua_read_gains. */
#include <lauxlib.h>
#include <lualib.h>
#include <string.h>

#include "lua_reflex.h"
#include "test.h"

static lua_State *new_state(void) {
  lua_State *L = luaL_newstate();
  luaL_openlibs(L);
  nms_open_reflex(L);
  lua_setglobal(L, "reflex");
  return L;
}

/* runs chunk; returns 1 if it succeeded, else copies the error into err */
static int run_lua(lua_State *L, const char *chunk, char *err, size_t n) {
  if (luaL_dostring(L, chunk) == LUA_OK) return 1;
  snprintf(err, n, "%s", lua_tostring(L, -1));
  lua_pop(L, 1);
  return 0;
}

/* reads the table returned by chunk over the defaults under pcall */
static int read_chunk(lua_State *L, const char *chunk, nmn_gains *g, char *err, size_t n);

static int read_protected(lua_State *L) {
  nmn_gains *g = lua_touserdata(L, 2);
  nms_lua_read_gains(L, 1, g, "scene.lua");
  return 0;
}

static int read_chunk(lua_State *L, const char *chunk, nmn_gains *g, char *err, size_t n) {
  int top = lua_gettop(L);
  nmn_gains_default(g);
  if (luaL_dostring(L, chunk) != LUA_OK) {
    snprintf(err, n, "chunk: %s", lua_tostring(L, -1));
    lua_settop(L, top);
    return 0;
  }
  lua_pushcfunction(L, read_protected); /* [t, f] */
  lua_insert(L, -2);                    /* [f, t] */
  lua_pushlightuserdata(L, g);          /* [f, t, g] */
  int ok = lua_pcall(L, 2, 0, 0) == LUA_OK;
  if (!ok) snprintf(err, n, "%s", lua_tostring(L, -1));
  lua_settop(L, top);
  return ok;
}

NMT_TEST(lua_reflex_defaults_and_seed) {
  lua_State *L = new_state();
  char err[512] = "";
  int ok = run_lua(L,
                   "local d, s = reflex.defaults(), reflex.seed_ref()\n"
                   "assert(d.G_SOL == 1.2 and d.k_phi == 2 and d.G_HAMHFL == 4)\n"
                   "assert(d.hip_wiring == 'simulink' and d.load_norm == 'hat')\n"
                   "assert(d.delay_prefill == false and d.t_l == 0.02)\n"
                   "assert(s.k_phi == 4.25 and s.G_HAMHFL == 3 and s.G_SOL == 1.2)\n"
                   "local info = reflex.info()\n"
                   "assert(#info == 28 and info[1].name == 'G_SOL')\n"
                   "for i, e in ipairs(info) do\n"
                   "  assert(d[e.name] == e.default and e.lo <= e.default and e.default <= e.hi)\n"
                   "  assert(type(e.unit) == 'string' and type(e.doc) == 'string')\n"
                   "end\n"
                   "local r = reflex.resolve({k_p = 2.5, hip_wiring = 'paper'}, 'seed_ref')\n"
                   "assert(r.k_p == 2.5 and r.k_phi == 4.25 and r.hip_wiring == 'paper')\n"
                   "assert(reflex.resolve().G_VAS == 1.15)\n",
                   err, sizeof err);
  if (!ok) fprintf(stderr, "  %s\n", err);
  CHECK(ok);
  lua_close(L);
}

NMT_TEST(lua_reflex_read_values) {
  lua_State *L = new_state();
  nmn_gains g;
  char err[512] = "";
  int ok = read_chunk(L,
                      "return {G_SOL = 1.5, t_s = 0.004, k_bw = 1, hip_wiring = 'simulink',"
                      " load_norm = 'hat', delay_prefill = true}",
                      &g, err, sizeof err);
  CHECK(ok);
  CHECK(g.G_SOL == 1.5 && g.t_s == 0.004 && g.k_bw == 1.0);
  CHECK(g.hip_wiring == NMN_WIRING_SIMULINK && g.load_norm == NMN_LOAD_HAT);
  CHECK(g.delay_prefill == 1);
  CHECK(g.G_TA == 1.1); /* absent keys keep the defaults */
  CHECK(lua_gettop(L) == 0);
  lua_close(L);
}

NMT_TEST(lua_reflex_read_errors) {
  lua_State *L = new_state();
  nmn_gains g;
  char err[1024];
  /* unknown keys: the context, every unknown key in sorted order (whatever
   * the traversal order), a near miss, and the valid list */
  CHECK(!read_chunk(L, "return {zeta = 1, G_SOL = 1, G_S0L = 2}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains: unknown fields 'G_S0L', 'zeta'; did you mean 'G_SOL'? (fields: G_SOL, G_TA,") != NULL);
  CHECK(strstr(err, "load_tau, hip_wiring, load_norm, delay_prefill)") != NULL);
  CHECK(!read_chunk(L, "return {G_SOL = 'x'}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains.G_SOL: must be a number (got string)") != NULL);
  CHECK(!read_chunk(L, "return {G_VAS = 0/0}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains.G_VAS: must be a finite number (got nan)") != NULL);
  CHECK(!read_chunk(L, "return {k_p = math.huge}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains.k_p: must be a finite number (got inf)") != NULL);
  CHECK(!read_chunk(L, "return {G_TA = '1.1'}", &g, err, sizeof err)); /* no coercion */
  CHECK(strstr(err, "scene.lua: gains.G_TA: must be a number (got string)") != NULL);
  CHECK(!read_chunk(L, "return {hip_wiring = 'both'}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains.hip_wiring: must be \"paper\" or \"simulink\" (got \"both\")") != NULL);
  CHECK(!read_chunk(L, "return {load_norm = 1}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains.load_norm: must be \"bodyweight\" or \"hat\" (got number)") != NULL);
  CHECK(!read_chunk(L, "return {t_l = -0.01}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains: gain 't_l' = -0.01 s must be >= 0") != NULL);
  CHECK(!read_chunk(L, "return {1, 2}", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains: keys must be gain names (strings)") != NULL);
  CHECK(!read_chunk(L, "return 3", &g, err, sizeof err));
  CHECK(strstr(err, "scene.lua: gains: must be a table (got number)") != NULL);
  CHECK(lua_gettop(L) == 0);
  lua_close(L);
}
