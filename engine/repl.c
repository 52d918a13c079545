/* The interactive prompt: libedit line editing and history, expressions
 * printed like the stand-alone lua interpreter. */
#include <editline/readline.h>
#include <lauxlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lua_host.h"

static void history_path(char *buf, size_t n) {
  const char *h = getenv("HOME");
  snprintf(buf, n, "%s/.nms_history", h ? h : ".");
}

/* try "return <line>" first so that expressions print their values */
static int eval_line(lua_State *L, const char *line) {
  char *ret = malloc(strlen(line) + 8);
  if (!ret) return 1;
  sprintf(ret, "return %s", line);
  int top = lua_gettop(L);
  int st = luaL_loadbuffer(L, ret, strlen(ret), "=stdin");
  free(ret);
  if (st != LUA_OK) {
    lua_pop(L, 1);
    st = luaL_loadbuffer(L, line, strlen(line), "=stdin");
  }
  if (st != LUA_OK) {
    fprintf(stderr, "%s\n", lua_tostring(L, -1));
    lua_settop(L, top);
    return 1;
  }
  lua_getglobal(L, "debug");
  lua_getfield(L, -1, "traceback");
  lua_remove(L, -2);
  lua_insert(L, top + 1);
  st = lua_pcall(L, 0, LUA_MULTRET, top + 1);
  if (st != LUA_OK) {
    fprintf(stderr, "%s\n", lua_tostring(L, -1));
    lua_settop(L, top);
    return 1;
  }
  int n = lua_gettop(L) - top - 1;
  if (n > 0) {
    lua_getglobal(L, "nms");
    lua_getfield(L, -1, "show");
    lua_remove(L, -2);
    if (!lua_isfunction(L, -1)) {
      lua_pop(L, 1);
      lua_getglobal(L, "print");
    }
    lua_insert(L, top + 2);
    if (lua_pcall(L, n, 0, 0) != LUA_OK) {
      fprintf(stderr, "%s\n", lua_tostring(L, -1));
    }
  }
  lua_settop(L, top);
  return 0;
}

int nms_repl(lua_State *L) {
  char hist[1024];
  history_path(hist, sizeof hist);
  using_history();
  read_history(hist);
  printf("nms %s interactive prompt; the nms module is loaded (try: sim = nms.load('human'))\n",
         NMS_VERSION);
  char *line;
  while ((line = readline("nms> ")) != NULL) {
    if (*line) {
      add_history(line);
      eval_line(L, line);
    }
    free(line);
  }
  write_history(hist);
  putchar('\n');
  return 0;
}
