/* nms.mpi: MPI primitives for the "mpi" backend of nms.parallel.map (see
 * lua_mpi.h; the protocol is in scripts/nms/run/mpi_map.lua).
 *
 * Why so little here: the backend's logic (who gets which item, lost ranks,
 * replicated control flow) is easier to read and test in Lua; C does only
 * what Lua cannot: MPI calls, fork with a heartbeat, and waiting without
 * spinning. OpenMPI's blocking calls busy-poll, which on a machine whose
 * cores run the evaluations would steal a core per rank, so every wait here
 * is a probe followed by a short sleep.
 *
 * Built without MPI (NMS_HAVE_MPI undefined, the Makefile found no mpicc /
 * ompi pkg-config) the module still loads, says available = false, and every
 * call raises a message that says how to get MPI. */
#include "lua_mpi.h"
#include "lua_host.h"
#include "lua_parallel.h"
#include "sys.h"

#include <lauxlib.h>

#ifdef NMS_HAVE_MPI

#include <errno.h>
#include <fcntl.h>
#include <mpi.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Process-wide MPI state. MPI itself is process-wide (MPI_Init once per
 * process), so this is the one place where a C global is the honest model,
 * not host state in the registry. */
typedef struct {
  MPI_Request req;
  char *buf;
} mpi_pending;

static struct {
  int inited, finalized, rank, size;
  int any_lost; /* a rank was given up: nobody finalizes (see finalize_once) */
  pid_t pid;    /* the process that called MPI_Init (not a forked child) */
  unsigned char *lost; /* size entries: 1 = no END at exit */
  mpi_pending *pend;
  int npend, cappend;
  double idle_s;
} g_mpi;

static void sleep_s(double s) {
  struct timespec ts;
  ts.tv_sec = (time_t)s;
  ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
  while (nanosleep(&ts, &ts) < 0 && errno == EINTR) {
  }
}

/* frees the buffers of completed sends */
static void pend_reap(void) {
  int k = 0;
  for (int i = 0; i < g_mpi.npend; i++) {
    int done = 0;
    MPI_Test(&g_mpi.pend[i].req, &done, MPI_STATUS_IGNORE);
    if (done) {
      free(g_mpi.pend[i].buf);
    } else {
      g_mpi.pend[k++] = g_mpi.pend[i];
    }
  }
  g_mpi.npend = k;
}

/* starts a non-blocking send of a copy of p[0..n); returns 0 or -1 */
static int post_send(int dest, int tag, const char *p, size_t n) {
  if (n > (size_t)INT32_MAX) return -1;
  pend_reap();
  if (g_mpi.npend == g_mpi.cappend) {
    int cap = g_mpi.cappend ? 2 * g_mpi.cappend : 16;
    mpi_pending *q = realloc(g_mpi.pend, sizeof *q * (size_t)cap);
    if (!q) return -1;
    g_mpi.pend = q;
    g_mpi.cappend = cap;
  }
  char *buf = malloc(n ? n : 1);
  if (!buf) return -1;
  memcpy(buf, p, n);
  mpi_pending *e = &g_mpi.pend[g_mpi.npend];
  if (MPI_Isend(buf, (int)n, MPI_BYTE, dest, tag, MPI_COMM_WORLD, &e->req) != MPI_SUCCESS) {
    free(buf);
    return -1;
  }
  e->buf = buf;
  g_mpi.npend++;
  return 0;
}

/* waits up to limit_s for the pending sends; returns 1 when all completed */
static int pend_drain(double limit_s) {
  double t0 = nms_now_s();
  for (;;) {
    pend_reap();
    if (g_mpi.npend == 0) return 1;
    if (nms_now_s() - t0 > limit_s) return 0;
    sleep_s(1e-3);
  }
}

/* probe for a message; 1 with *st filled, 0 after timeout_s (< 0: never) */
static int probe_wait(int src, int tag, double timeout_s, MPI_Status *st) {
  double t0 = nms_now_s(), nap = 50e-6;
  for (;;) {
    int flag = 0;
    MPI_Iprobe(src, tag, MPI_COMM_WORLD, &flag, st);
    if (flag) return 1;
    double t = nms_now_s();
    if (timeout_s >= 0 && t - t0 >= timeout_s) return 0;
    double left = timeout_s >= 0 ? timeout_s - (t - t0) : nap;
    double d = nap < left ? nap : left;
    sleep_s(d);
    g_mpi.idle_s += nms_now_s() - t;
    if (nap < 2e-3) nap *= 2;
  }
}

/* finalizes once. OpenMPI 4's MPI_Finalize waits for every rank, a dead one
 * too (measured: for ever, spinning), so after a lost rank (any_lost, which
 * rank 0 passes on in its END) or with a send still pending after 2 s (to a
 * rank that died unnoticed) the process leaves without it; mpirun started
 * with --enable-recovery accepts that. */
static void finalize_once(void) {
  if (!g_mpi.inited || g_mpi.finalized) return;
  g_mpi.finalized = 1;
  int clean = pend_drain(2.0);
  fflush(NULL);
  if (clean && !g_mpi.any_lost) MPI_Finalize();
}

static void worker_exit(void) {
  finalize_once();
  _exit(0);
}

static void on_exit_handler(void) {
  /* a forked evaluation that calls os.exit() must not act for its parent */
  if (!g_mpi.inited || g_mpi.finalized || getpid() != g_mpi.pid) return;
  if (g_mpi.rank == 0) {
    const char *flag = g_mpi.any_lost ? "L" : "";
    for (int r = 1; r < g_mpi.size; r++)
      if (!g_mpi.lost[r]) post_send(r, NMS_MPI_TAG_END, flag, strlen(flag));
  } else {
    /* the script ended here before rank 0 said so: drop what rank 0 still
     * sends (it belongs to calls this rank never made) until END */
    MPI_Status st;
    for (;;) {
      probe_wait(0, MPI_ANY_TAG, -1, &st);
      int n = 0;
      MPI_Get_count(&st, MPI_BYTE, &n);
      char *tmp = malloc(n > 0 ? (size_t)n : 1);
      if (!tmp) break;
      MPI_Recv(tmp, n, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == NMS_MPI_TAG_END && n > 0 && tmp[0] == 'L') g_mpi.any_lost = 1;
      free(tmp);
      if (st.MPI_TAG == NMS_MPI_TAG_END) break;
    }
  }
  finalize_once();
}

static void check_inited(lua_State *L) {
  if (!g_mpi.inited) luaL_error(L, "mpi: call nms.mpi.init() first");
}

static int l_init(lua_State *L) {
  int quiet = 1;
  if (lua_istable(L, 1)) {
    lua_getfield(L, 1, "quiet");
    if (!lua_isnil(L, -1)) quiet = lua_toboolean(L, -1);
    lua_pop(L, 1);
  }
  if (!g_mpi.inited) {
    int already = 0;
    MPI_Initialized(&already);
    if (!already && MPI_Init(NULL, NULL) != MPI_SUCCESS) return luaL_error(L, "mpi: MPI_Init failed");
    /* errors come back as codes: a lost peer must not end the run */
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_mpi.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_mpi.size);
    g_mpi.lost = calloc((size_t)g_mpi.size, 1);
    if (!g_mpi.lost) return luaL_error(L, "mpi: out of memory");
    g_mpi.inited = 1;
    g_mpi.pid = getpid();
    atexit(on_exit_handler);
    if (quiet && g_mpi.rank > 0) {
      int fd = open("/dev/null", O_WRONLY);
      if (fd >= 0) {
        fflush(stdout);
        dup2(fd, 1);
        close(fd);
      }
    }
  }
  lua_pushinteger(L, g_mpi.rank);
  lua_pushinteger(L, g_mpi.size);
  return 2;
}

static int check_rank(lua_State *L, int i) {
  lua_Integer r = luaL_checkinteger(L, i);
  if (r < 0 || r >= g_mpi.size)
    return luaL_argerror(L, i, lua_pushfstring(L, "rank must be in 0..%d", g_mpi.size - 1));
  return (int)r;
}

static int check_tag(lua_State *L, int i) {
  lua_Integer t = luaL_checkinteger(L, i);
  if (t < 1 || t > 30000) return luaL_argerror(L, i, "tag must be in 1..30000");
  return (int)t;
}

static int l_send(lua_State *L) {
  check_inited(L);
  int dest = check_rank(L, 1), tag = check_tag(L, 2);
  size_t n;
  const char *p = luaL_checklstring(L, 3, &n);
  if (post_send(dest, tag, p, n)) return luaL_error(L, "mpi: cannot send %d bytes to rank %d", (int)n, dest);
  return 0;
}

static int l_recv(lua_State *L) {
  check_inited(L);
  double timeout_s = luaL_optnumber(L, 1, -1);
  MPI_Status st;
  pend_reap();
  if (!probe_wait(MPI_ANY_SOURCE, MPI_ANY_TAG, timeout_s, &st)) return 0;
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  luaL_Buffer b;
  char *p = luaL_buffinitsize(L, &b, n > 0 ? (size_t)n : 1);
  if (MPI_Recv(p, n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
      MPI_SUCCESS)
    return luaL_error(L, "mpi: receive from rank %d failed", st.MPI_SOURCE);
  if (g_mpi.rank > 0 && st.MPI_SOURCE == 0 && st.MPI_TAG == NMS_MPI_TAG_END) {
    if (n > 0 && p[0] == 'L') g_mpi.any_lost = 1;
    worker_exit();
  }
  luaL_pushresultsize(&b, n > 0 ? (size_t)n : 0);
  lua_pushinteger(L, st.MPI_SOURCE);
  lua_pushinteger(L, st.MPI_TAG);
  lua_rotate(L, -3, 2); /* [src, tag, bytes] */
  return 3;
}

static int l_mark_lost(lua_State *L) {
  check_inited(L);
  g_mpi.lost[check_rank(L, 1)] = 1;
  g_mpi.any_lost = 1;
  return 0;
}

static int l_idle_s(lua_State *L) {
  lua_pushnumber(L, g_mpi.idle_s);
  return 1;
}

/* ---- one forked evaluation with a heartbeat ---------------------------- */

/* child: fn(arg) -> 'R' string | 'E' message on fd; never returns */
static void child_run(lua_State *L, int fd) {
  lua_pushcfunction(L, nms_lua_msg_handler); /* [.., h] */
  int h = lua_gettop(L);
  lua_pushvalue(L, 1);
  lua_pushvalue(L, 2); /* [.., h, fn, arg] */
  char tag = 'R';
  size_t n = 0;
  const char *p;
  if (lua_pcall(L, 1, 1, h) != LUA_OK) {
    tag = 'E';
  } else if (lua_type(L, -1) != LUA_TSTRING) {
    tag = 'E';
    lua_pushfstring(L, "mpi: the evaluation returned a %s, not a string", luaL_typename(L, -1));
  }
  p = lua_tolstring(L, -1, &n);
  if (!p) p = "(error object is not a string)", n = strlen(p);
  if (nms_write_all(fd, &tag, 1) || nms_write_all(fd, p, n)) _exit(124);
  _exit(0);
}

static int l_eval(lua_State *L) {
  check_inited(L);
  luaL_checkany(L, 1);
  luaL_checkany(L, 2);
  double timeout_s = luaL_optnumber(L, 3, 0);
  int beat_dest = (int)luaL_optinteger(L, 4, -1);
  int beat_tag = beat_dest >= 0 ? check_tag(L, 5) : 0;
  size_t beat_n = 0;
  const char *beat = beat_dest >= 0 ? luaL_checklstring(L, 6, &beat_n) : NULL;
  double beat_s = luaL_optnumber(L, 7, 1.0);
  if (beat_s < 0.01) beat_s = 0.01;
  lua_settop(L, 2);

  int fds[2];
  if (pipe(fds) < 0) return luaL_error(L, "mpi: pipe: %s", strerror(errno));
  pid_t pid = nms_fork_child(fds);
  if (pid < 0) return luaL_error(L, "mpi: fork: %s", strerror(errno));
  if (pid == 0) {
    signal(SIGPIPE, SIG_DFL);
    child_run(L, fds[1]);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);

  luaL_Buffer b;
  luaL_buffinit(L, &b);
  double t0 = nms_now_s(), next_beat = t0 + beat_s;
  int timed_out = 0, eof = 0;
  char tmp[65536];
  while (!eof) {
    double t = nms_now_s();
    if (timeout_s > 0 && t - t0 >= timeout_s) {
      kill(pid, SIGKILL);
      timed_out = 1;
      break;
    }
    if (beat && t >= next_beat) {
      post_send(beat_dest, beat_tag, beat, beat_n);
      next_beat = t + beat_s;
    }
    /* sleep until output, the next heartbeat or the deadline (at most 1 s) */
    double wait = beat ? next_beat - t : 1.0;
    if (timeout_s > 0 && t0 + timeout_s - t < wait) wait = t0 + timeout_s - t;
    if (wait < 0) wait = 0;
    struct pollfd pf = {fds[0], POLLIN, 0};
    poll(&pf, 1, (int)(wait * 1e3) + 1);
    for (;;) {
      ssize_t r = read(fds[0], tmp, sizeof tmp);
      if (r > 0) {
        luaL_addlstring(&b, tmp, (size_t)r);
        continue;
      }
      if (r == 0) eof = 1;
      else if (errno == EINTR) continue;
      else if (errno != EAGAIN && errno != EWOULDBLOCK) eof = 1;
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  luaL_pushresult(&b); /* [fn, arg, out] */
  size_t n;
  const char *out = lua_tolstring(L, -1, &n);
  char why[64];
  if (nms_child_failure(status, timed_out, timeout_s, n, why, sizeof why)) {
    lua_pushboolean(L, 0);
    lua_pushstring(L, why);
  } else {
    lua_pushboolean(L, out[0] == 'R');
    lua_pushlstring(L, out + 1, n - 1);
  }
  return 2;
}

static const int mpi_available = 1;

#else /* no MPI */

static const int mpi_available = 0;

static int no_mpi(lua_State *L) {
  return luaL_error(L, "backend=mpi: this nms was built without MPI (install libopenmpi-dev and "
                       "openmpi-bin, then rebuild: make clean && make)");
}
#define l_init no_mpi
#define l_send no_mpi
#define l_recv no_mpi
#define l_mark_lost no_mpi
#define l_eval no_mpi
#define l_idle_s no_mpi

#endif

int nms_open_mpi(lua_State *L) {
  static const luaL_Reg fns[] = {{"init", l_init},   {"send", l_send},         {"recv", l_recv},
                                 {"eval", l_eval},   {"mark_lost", l_mark_lost}, {"idle_s", l_idle_s},
                                 {NULL, NULL}};
  luaL_newlib(L, fns); /* [mpi] */
  lua_pushboolean(L, mpi_available);
  lua_setfield(L, -2, "available");
  lua_pushinteger(L, NMS_MPI_TAG_END);
  lua_setfield(L, -2, "TAG_END");
  return 1;
}
