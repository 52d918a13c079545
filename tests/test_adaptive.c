/* Tests of the variable step (engine/sim_adaptive.c, numerics.adaptive) on
 * a puck under Geyer's explicit ground law: every step is a rung of the
 * ladder that starts on its own multiple, a run stops exactly at its limit,
 * the counters add up, save/restore repeats the controller, and with
 * h_max = dt it is the fixed step's state byte for byte. */
#include <lauxlib.h>
#include <lualib.h>
#include <string.h>

#include "scene.h"
#include "sim.h"
#include "test.h"

/* a 1 kg puck landing at 1 m/s while sliding at 1.5 m/s, on the human's
 * ground constants; `numerics`: the scene's numerics table (Lua) */
static const char *const PUCK =
    "return { name = 'puck', dt = %.17g,"
    " segments = { { name = 'puck', mass = 1, inertia = 0.01, length = 0.1, com = { 0, 0 },"
    "   points = { c = { 0, 0 } } } }, joints = {}, contacts = { { segment = 'puck', point = 'c' } },"
    " ground = { model = 'geyer', integration = 'explicit', friction = 'geyer', k_y = 78480, k_x = 7848 },"
    " fall = { joint_ranges = false },"
    " initial = { root = 'puck', point = 'c', pos = { 0, 0.0005 }, angle_deg = 0, vx = 1.5, vy = -1,"
    "   joints_deg = {} }, numerics = %s }";

static int read_scene(lua_State *L) {
  nms_scene_read(L, 1, "puck", lua_touserdata(L, 2));
  return 0;
}

static nms_sim *puck(double dt, const char *numerics) {
  static nms_model m;
  char code[1024], err[256];
  snprintf(code, sizeof code, PUCK, dt, numerics);
  lua_State *L = luaL_newstate();
  luaL_openlibs(L);
  nms_sim *s = NULL;
  if (luaL_dostring(L, code) != 0) {
    nmt_fail(__FILE__, __LINE__, "scene: %s", lua_tostring(L, -1));
  } else {
    lua_pushcfunction(L, read_scene);
    lua_insert(L, -2);
    lua_pushlightuserdata(L, &m);
    if (lua_pcall(L, 2, 0, 0) != 0) nmt_fail(__FILE__, __LINE__, "scene: %s", lua_tostring(L, -1));
    else if (!(s = nms_sim_create(&m, err, sizeof err))) nmt_fail(__FILE__, __LINE__, "sim: %s", err);
  }
  lua_close(L);
  return s;
}

static const double TICK = 1.5625e-5 / 64;

NMT_TEST(adaptive_steps_are_aligned_rungs_and_stop_at_the_limit) {
  nms_sim *s = puck(TICK, "{ adaptive = { rtol = 1e-3, atol = 1e-4, h_max = 6.25e-5 } }");
  if (!s) return;
  const int64_t limit = 61441; /* 0.015 s and one tick: the last is taken alone */
  int bad = 0, steps = 0;
  while (nms_sim_state(s)->step < limit) {
    int64_t t0 = nms_sim_state(s)->step;
    nms_sim_step_to(s, limit);
    int len = nms_sim_last_ticks(s);
    int64_t t1 = nms_sim_state(s)->step;
    /* a step of 2h starts on a multiple of 2h; 2h <= 2 h_max (512 ticks) */
    if (t1 - t0 != len || (len & (len - 1)) || len > 512 || t0 % len || t1 > limit) bad++;
    steps++;
  }
  CHECK(bad == 0);
  CHECK(nms_sim_state(s)->step == limit);
  const nms_adapt_stats *st = nms_sim_adapt_stats(s);
  long sum = 0;
  for (int k = 0; k < 17; k++) sum += st->accepted_at[k];
  CHECK(sum == st->accepted);
  CHECK(st->accepted + st->single == steps);
  CHECK(st->single >= 1);      /* the odd last tick */
  CHECK(st->rejected > 0);     /* the landing from h_max */
  CHECK(st->accepted_at[8] > 0 && st->accepted_at[8] < st->accepted); /* h_max, and smaller ones */
  CHECK(st->physics == 3 * (st->accepted + st->rejected) + st->single);
  CHECK(st->max_err <= 1);
  nms_sim_destroy(s);
}

NMT_TEST(adaptive_save_restore_repeats_the_controller) {
  nms_sim *s = puck(TICK, "{ adaptive = { rtol = 1e-4, atol = 1e-5, h_max = 6.25e-5 } }");
  if (!s) return;
  static nms_snapshot snap;
  for (int i = 0; i < 40; i++) nms_sim_step(s);
  nms_sim_save(s, &snap, NULL);
  for (int i = 0; i < 200; i++) nms_sim_step(s);
  uint64_t h = nms_sim_hash(s);
  int64_t t = nms_sim_state(s)->step;
  CHECK(nms_sim_restore(s, &snap, NULL, 0) == 0);
  for (int i = 0; i < 200; i++) nms_sim_step(s);
  CHECK(nms_sim_hash(s) == h && nms_sim_state(s)->step == t);
  nms_sim_destroy(s);
}

NMT_TEST(adaptive_with_h_max_dt_is_the_fixed_step) {
  nms_sim *a = puck(TICK * 8, "{}");
  nms_sim *b = puck(TICK * 8, "{ adaptive = { h_max = 1.953125e-6 } }");
  if (!a || !b) return;
  static nms_snapshot sa, sb;
  for (int i = 0; i < 4000; i++) nms_sim_step(a);
  while (nms_sim_state(b)->step < 4000) nms_sim_step_to(b, 4000);
  nms_sim_save(a, &sa, NULL);
  nms_sim_save(b, &sb, NULL);
  /* the state and the bodies (the controller block apart) */
  CHECK(!memcmp(&sa.state, &sb.state, sizeof sa.state));
  CHECK(!memcmp(sa.body, sb.body, sizeof sa.body));
  CHECK(nms_sim_adapt_stats(b)->accepted == 2000);
  nms_sim_destroy(a);
  nms_sim_destroy(b);
}
