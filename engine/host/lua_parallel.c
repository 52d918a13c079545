/* nms.parallel: fork-per-evaluation map with a time limit (see lua_parallel.h).
 *
 * Why fork per evaluation instead of a pool of long-lived workers: fork()
 * copies the Lua state, so fn and its upvalues need no marshalling, and a
 * fresh child per item means one evaluation can never leak state (globals,
 * ODE memory, a half-finished world) into the next. Forking a process of a
 * few tens of MB costs well under a millisecond with copy-on-write, small
 * next to a walking simulation.
 *
 * The wire format, child -> parent: par_codec.h. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "lua_parallel.h"
#include "lua_host.h"
#include "outfile.h"
#include "par_codec.h"
#include "sys.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <lauxlib.h>
#include <lualib.h>

#define PAR_JOB_META "nms.parallel.job"
/* how often the parent checks for children that exited while something else
 * (a grandchild) still holds their pipe open */
#define PAR_REAP_PERIOD_MS 100
/* interrupted (or the map given up): how long the children have, after the
 * signal is passed on, to close their outputs whole before SIGKILL; the
 * parent then exits well within a second of the signal. NMS_TIMEOUT_SCALE=k
 * (a machine k times slower: make check-asan sets 10) stretches it k times,
 * as the tests' time limits. */
#define PAR_STOP_GRACE_BASE_S 0.6
#define PAR_STOP_GRACE_S stop_grace_s()

static double stop_grace_s(void) {
  const char *e = getenv("NMS_TIMEOUT_SCALE");
  double k = e ? strtod(e, NULL) : 1;
  if (!(k >= 1 && k <= 100)) k = 1;
  return PAR_STOP_GRACE_BASE_S * k;
}

/* ---- small helpers ----------------------------------------------------- */

pid_t nms_wait_pid(pid_t pid, int *status, int flags) {
  pid_t r;
  do r = waitpid(pid, status, flags);
  while (r < 0 && errno == EINTR);
  return r;
}

static int cpu_count_raw(void) {
#ifdef __linux__
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
#endif
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (int)n : 1;
}

/* ---- one evaluation: fn(items[i]) encoded into a buffer ---------------- */

/* protected: [fn, items, i, buf*] -> encodes 'R' value into buf or raises */
static int eval_body(lua_State *L) {
  par_buf *b = lua_touserdata(L, 4);
  lua_settop(L, 3);
  lua_pushcfunction(L, nms_lua_msg_handler); /* [fn, items, i, h] */
  lua_pushvalue(L, 1);
  lua_geti(L, 2, lua_tointeger(L, 3)); /* [fn, items, i, h, fn, item] */
  if (lua_pcall(L, 1, 1, 4) != LUA_OK) return lua_error(L);
  b->len = 0;
  nms_par_enc_tag(L, b, 'R');
  nms_par_enc_value(L, b, lua_gettop(L), 0);
  return 0;
}

/* runs one evaluation under pcall; the buffer ends holding 'R'/'E' message.
 * Returns -1 only when even the error message cannot be stored. */
static int eval_into(lua_State *L, int fn, int items, lua_Integer i, par_buf *b) {
  int top = lua_gettop(L);
  lua_pushcfunction(L, eval_body);
  lua_pushvalue(L, fn);
  lua_pushvalue(L, items);
  lua_pushinteger(L, i);
  lua_pushlightuserdata(L, b);
  int st = lua_pcall(L, 4, 0, 0);
  int rc = 0;
  if (st != LUA_OK) {
    size_t n = 0;
    const char *msg = lua_tolstring(L, -1, &n);
    if (!msg) msg = "(error object is not a string)", n = strlen(msg);
    uint64_t n64 = n;
    b->len = 0;
    if (nms_par_buf_reserve(b, 2 + sizeof n64 + n)) {
      rc = -1;
    } else {
      b->p[b->len++] = 'E';
      b->p[b->len++] = 's';
      memcpy(b->p + b->len, &n64, sizeof n64);
      b->len += sizeof n64;
      memcpy(b->p + b->len, msg, n);
      b->len += n;
    }
  }
  lua_settop(L, top);
  return rc;
}

/* ---- the job: slots of running children, cleaned up by __gc/__close ---- */

typedef struct {
  pid_t pid; /* 0: slot free */
  int fd;    /* read end, -1 once closed */
  int nfd;   /* read end of the notes (outfile.h: temporaries, -D keys read), -1 once closed */
  lua_Integer item;
  double t0;
  int timed_out;
  par_buf buf;
  par_buf notes;
} par_slot;

typedef struct {
  int nslots;
  par_slot *slots;
} par_job;

static void slot_close(par_slot *s) {
  if (s->fd >= 0) close(s->fd);
  s->fd = -1;
}

/* reads the notes that are there (non-blocking); a failure only loses notes */
static void notes_drain(par_slot *s) {
  char tmp[4096];
  while (s->nfd >= 0) {
    ssize_t r = read(s->nfd, tmp, sizeof tmp);
    if (r > 0) {
      if (nms_par_buf_reserve(&s->notes, (size_t)r)) return;
      memcpy(s->notes.p + s->notes.len, tmp, (size_t)r);
      s->notes.len += (size_t)r;
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    close(s->nfd); /* EOF or an error */
    s->nfd = -1;
  }
}

/* nms._params_asked[key] = true in this process (rawset: cannot raise but
 * for memory), and passed on when this process is itself a worker */
static void mark_param_read(lua_State *L, const char *key) {
  nms_out_notify('?', key);
  if (!lua_checkstack(L, 4)) return;
  lua_getglobal(L, "nms");
  if (lua_type(L, -1) == LUA_TTABLE) {
    lua_pushliteral(L, "_params_asked");
    lua_rawget(L, -2);
    if (lua_type(L, -1) == LUA_TTABLE) {
      lua_pushstring(L, key);
      lua_pushboolean(L, 1);
      lua_rawset(L, -3);
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* a reaped child's notes: the -D keys it read count as read here; every
 * temporary it opened and did not commit or remove (killed, or it returned
 * with a recording open) is removed, so no <file>.<pid>.tmp is left */
static void notes_done(lua_State *L, par_slot *s, pid_t pid) {
  notes_drain(s);
  if (s->nfd >= 0) close(s->nfd);
  s->nfd = -1;
  char suffix[40];
  snprintf(suffix, sizeof suffix, ".%ld.tmp", (long)pid);
  size_t ns = strlen(suffix), len = s->notes.len;
  const char *p = s->notes.p;
  for (size_t i = 0; i < len;) {
    const char *rec = p + i;
    const char *nul = memchr(rec, 0, len - i);
    if (!nul) break; /* a record cut short by a kill */
    size_t rl = (size_t)(nul - rec);
    if (rl >= 1 && rec[0] == '?' && rl > 1) mark_param_read(L, rec + 1);
    if (rl > ns && rec[0] == '+' && !memcmp(rec + rl - ns, suffix, ns)) {
      int closed = 0;
      for (size_t j = (size_t)(nul - p) + 1; j < len && !closed;) {
        const char *r2 = p + j;
        const char *n2 = memchr(r2, 0, len - j);
        if (!n2) break;
        if (r2[0] == '-' && (size_t)(n2 - r2) == rl && !memcmp(r2 + 1, rec + 1, rl - 1)) closed = 1;
        j = (size_t)(n2 - p) + 1;
      }
      if (!closed && remove(rec + 1) == 0) nms_out_notify('-', rec + 1);
    }
    i = (size_t)(nul - p) + 1;
  }
  nms_par_buf_free(&s->notes);
}

static int slot_drain(par_slot *s);

/* Stops every running child: sig (0: none) passed on, up to grace s for
 * them to exit (their pipes read meanwhile, so none blocks writing a
 * result), then SIGKILL; every child reaped and its notes done. */
static void job_stop(lua_State *L, par_job *job, int sig, double grace) {
  if (!job->slots) return;
  for (int k = 0; k < job->nslots; k++)
    if (job->slots[k].pid > 0 && sig) kill(job->slots[k].pid, sig);
  double until = nms_now_s() + grace;
  for (;;) {
    int alive = 0;
    for (int k = 0; k < job->nslots; k++) {
      par_slot *s = &job->slots[k];
      if (s->pid <= 0) continue;
      if (s->fd >= 0 && slot_drain(s) != 0) slot_close(s);
      notes_drain(s);
      int st;
      if (nms_wait_pid(s->pid, &st, WNOHANG) == 0) {
        alive = 1;
        continue;
      }
      notes_done(L, s, s->pid);
      s->pid = 0;
    }
    if (!alive || nms_now_s() >= until) break;
    struct timespec ts = {0, 5000000};
    nanosleep(&ts, NULL);
  }
  for (int k = 0; k < job->nslots; k++) {
    par_slot *s = &job->slots[k];
    if (s->pid > 0) {
      int st;
      kill(s->pid, SIGKILL);
      nms_wait_pid(s->pid, &st, 0);
      notes_done(L, s, s->pid);
      s->pid = 0;
    }
  }
}

static int job_cleanup(lua_State *L) {
  par_job *job = luaL_checkudata(L, 1, PAR_JOB_META);
  /* children still running when the map is given up (an error in the
   * parent, or interrupted): SIGTERM, so each closes its outputs whole and
   * says "interrupted" (engine/host/lua_guard.c), then SIGKILL */
  job_stop(L, job, SIGTERM, PAR_STOP_GRACE_S);
  for (int k = 0; k < job->nslots && job->slots; k++) {
    par_slot *s = &job->slots[k];
    slot_close(s);
    if (s->nfd >= 0) close(s->nfd);
    s->nfd = -1;
    nms_par_buf_free(&s->buf);
    nms_par_buf_free(&s->notes);
  }
  free(job->slots);
  job->slots = NULL;
  job->nslots = 0;
  return 0;
}

/* reads what is available (fd is non-blocking); returns 1 at EOF */
static int slot_drain(par_slot *s) {
  char tmp[65536];
  for (;;) {
    ssize_t r = read(s->fd, tmp, sizeof tmp);
    if (r > 0) {
      if (nms_par_buf_reserve(&s->buf, (size_t)r)) return -1;
      memcpy(s->buf.p + s->buf.len, tmp, (size_t)r);
      s->buf.len += (size_t)r;
      continue;
    }
    if (r == 0) return 1;
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    return 1; /* a read error ends the stream; the exit status decides */
  }
}

/* decodes a finished message at the top of the stack: pushes value, reason
 * (reason nil on success, value false on failure) */
const char *nms_child_failure(int status, int timed_out, double timeout_s, size_t outlen, char *why,
                              size_t n) {
  if (timed_out) snprintf(why, n, "timeout after %g s", timeout_s);
  else if (WIFSIGNALED(status)) snprintf(why, n, "crashed: signal %d", WTERMSIG(status));
  else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    snprintf(why, n, "exited with status %d", WEXITSTATUS(status));
  else if (outlen == 0) snprintf(why, n, "exited without a result");
  else return NULL;
  return why;
}

static void push_outcome(lua_State *L, const par_buf *b) {
  par_reader r = {b->p, b->len, 1};
  int top = lua_gettop(L);
  if (b->len >= 1 && (b->p[0] == 'R' || b->p[0] == 'E') && nms_par_dec_value(L, &r, 0) == 0 &&
      r.pos == r.len) {
    if (b->p[0] == 'R') {
      lua_pushnil(L); /* [value, nil] */
      return;
    }
    if (lua_type(L, -1) == LUA_TSTRING) {
      lua_pushboolean(L, 0);
      lua_insert(L, -2); /* [false, message] */
      return;
    }
  }
  lua_settop(L, top);
  lua_pushboolean(L, 0);
  lua_pushliteral(L, "corrupt result from worker");
}

/* stores the outcome of a reaped child into results/errors and frees its
 * buffer; the caller has already cleared s->pid */
static void slot_finish(lua_State *L, par_slot *s, int status, double timeout_s, int res, int err) {
  char why[64];
  if (nms_child_failure(status, s->timed_out, timeout_s, s->buf.len, why, sizeof why)) {
    lua_pushboolean(L, 0);
    lua_pushstring(L, why);
  } else {
    push_outcome(L, &s->buf);
  }
  /* [.., value, reason] */
  nms_par_buf_free(&s->buf);
  s->timed_out = 0;
  lua_seti(L, err, s->item);
  lua_seti(L, res, s->item);
}

/* closes both ends of the pipe p after a failure, keeping its errno: -1 */
static int close_pipe_failed(int p[2]) {
  int e = errno;
  close(p[0]);
  close(p[1]);
  errno = e;
  return -1;
}

pid_t nms_fork_child(int p[2]) {
  pid_t parent = getpid();
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) return close_pipe_failed(p);
  if (pid == 0) {
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    if (getppid() != parent) _exit(126);
    close(p[0]);
  }
  return pid;
}

/* in a child after its evaluation: nms._worker_exit(failed, why) closes
 * what the evaluation left open (recordings, whole; with failed, a
 * summary.json saying "interrupted" and why), as nms.at_exit does in the
 * main process; nothing is raised any more */
static void worker_exit(lua_State *L, const par_buf *b) {
  nms_guard_finishing(L);
  if (!lua_checkstack(L, 4)) return;
  lua_getglobal(L, "nms");
  if (lua_type(L, -1) != LUA_TTABLE) {
    lua_pop(L, 1);
    return;
  }
  lua_pushliteral(L, "_worker_exit");
  lua_rawget(L, -2);
  if (!lua_isfunction(L, -1)) {
    lua_pop(L, 2);
    return;
  }
  int failed = b->len > 0 && b->p[0] == 'E';
  lua_pushboolean(L, failed);
  if (failed && b->len >= 10) {
    const char *m = b->p + 10;
    size_t n = b->len - 10;
    const char *nl = memchr(m, '\n', n);
    lua_pushlstring(L, m, nl ? (size_t)(nl - m) : n);
  } else {
    lua_pushnil(L);
  }
  if (lua_pcall(L, 2, 0, 0) != LUA_OK) lua_pop(L, 1);
  lua_pop(L, 1);
}

/* forks one child for items[item]; returns 0 or -1 with errno */
static int slot_start(lua_State *L, par_job *job, par_slot *s, int fn, int items,
                      lua_Integer item) {
  int p[2], pn[2];
  if (pipe(p) < 0) return -1;
  if (pipe(pn) < 0) return close_pipe_failed(p);
  pid_t pid = nms_fork_child(p);
  if (pid < 0) return close_pipe_failed(pn);
  if (pid == 0) {
    /* child: never returns into the parent's Lua code */
    nms_guard_worker();
    close(pn[0]);
    for (int k = 0; k < job->nslots; k++) {
      if (job->slots[k].fd >= 0) close(job->slots[k].fd);
      if (job->slots[k].nfd >= 0) close(job->slots[k].nfd);
    }
    signal(SIGPIPE, SIG_DFL);
    fcntl(pn[1], F_SETFD, FD_CLOEXEC); /* not for programs the worker runs */
    nms_out_set_notify_fd(pn[1]);
    par_buf b = {0};
    if (eval_into(L, fn, items, item, &b)) _exit(125);
    worker_exit(L, &b);
    if (nms_write_all(p[1], b.p, b.len)) _exit(124);
    _exit(0);
  }
  close(p[1]);
  close(pn[1]);
  fcntl(p[0], F_SETFL, fcntl(p[0], F_GETFL) | O_NONBLOCK);
  fcntl(p[0], F_SETFD, FD_CLOEXEC);
  fcntl(pn[0], F_SETFL, fcntl(pn[0], F_GETFL) | O_NONBLOCK);
  fcntl(pn[0], F_SETFD, FD_CLOEXEC);
  s->pid = pid;
  s->fd = p[0];
  s->nfd = pn[0];
  s->item = item;
  s->t0 = nms_now_s();
  s->timed_out = 0;
  s->buf.len = 0;
  s->notes.len = 0;
  return 0;
}

/* opts.on_done(done, n); its errors are ignored (a progress line must not end a map) */
static void report_done(lua_State *L, int ref, lua_Integer done, lua_Integer n) {
  if (ref == LUA_NOREF) return;
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  lua_pushinteger(L, done);
  lua_pushinteger(L, n);
  if (lua_pcall(L, 2, 0, 0) != LUA_OK) lua_pop(L, 1);
}

/* map's options (argument 3): workers, timeout_s, inline, on_done (a
 * registry reference, LUA_NOREF when none) */
typedef struct {
  int workers, inl, on_done;
  double timeout_s;
} map_opts;

static void read_map_opts(lua_State *L, map_opts *o) {
  o->workers = cpu_count_raw();
  o->inl = 0;
  o->on_done = LUA_NOREF;
  o->timeout_s = 0;
  if (lua_isnoneornil(L, 3)) return;
  luaL_checktype(L, 3, LUA_TTABLE);
  if (lua_getfield(L, 3, "workers") != LUA_TNIL) {
    if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > 4096)
      luaL_argerror(L, 3, "field 'workers' must be an integer in 1..4096");
    o->workers = (int)lua_tointeger(L, -1);
  }
  if (lua_getfield(L, 3, "timeout_s") != LUA_TNIL) {
    if (!lua_isnumber(L, -1))
      luaL_argerror(L, 3, "field 'timeout_s' must be a number (s)");
    o->timeout_s = lua_tonumber(L, -1);
  }
  lua_getfield(L, 3, "inline");
  o->inl = lua_toboolean(L, -1);
  lua_pop(L, 3);
  /* on_done(done, n): called in the parent as results arrive (progress lines) */
  if (lua_getfield(L, 3, "on_done") != LUA_TNIL) {
    if (!lua_isfunction(L, -1)) luaL_argerror(L, 3, "field 'on_done' must be a function(done, n)");
    o->on_done = luaL_ref(L, LUA_REGISTRYINDEX);
  } else {
    lua_pop(L, 1);
  }
}

/* inline: same encoding round trip as a child, so results do not differ;
 * stack [fn, items, res, err] -> [fn, items, res, err, nfailed] */
static int map_inline(lua_State *L, lua_Integer n, int on_done) {
  const int fn = 1, items = 2, res = 3, err = 4;
  int nfailed = 0;
  for (lua_Integer i = 1; i <= n; i++) {
    par_buf b = {0};
    if (eval_into(L, fn, items, i, &b)) {
      nms_par_buf_free(&b);
      return luaL_error(L, "parallel: out of memory");
    }
    push_outcome(L, &b);
    nms_par_buf_free(&b);
    if (!lua_isnil(L, -1)) nfailed++;
    lua_seti(L, err, i);
    lua_seti(L, res, i);
    report_done(L, on_done, i, n);
  }
  luaL_unref(L, LUA_REGISTRYINDEX, on_done);
  lua_pushinteger(L, nfailed);
  return 3;
}

/* the descriptors of the running workers into pfd (their count returned),
 * and in *wait_ms the time to the nearest deadline if that is sooner */
static int poll_set(par_job *job, struct pollfd *pfd, double timeout_s, double *wait_ms) {
  int np = 0;
  double t = nms_now_s();
  for (int k = 0; k < job->nslots; k++) {
    par_slot *s = &job->slots[k];
    if (s->pid == 0) continue;
    if (s->fd >= 0) {
      pfd[np].fd = s->fd;
      pfd[np].events = POLLIN;
      pfd[np++].revents = 0;
    }
    if (s->nfd >= 0) {
      pfd[np].fd = s->nfd;
      pfd[np].events = POLLIN;
      pfd[np++].revents = 0;
    }
    if (timeout_s > 0 && !s->timed_out) {
      double left = (s->t0 + timeout_s - t) * 1e3;
      if (left < *wait_ms) *wait_ms = left < 0 ? 0 : left;
    }
  }
  return np;
}

/* read, kill the late, reap the finished: the count reaped, each one's
 * result in res and err (stack indices), failures added to *nfailed,
 * on_done told after each */
static lua_Integer reap(lua_State *L, par_job *job, double timeout_s, int res, int err,
                        int *nfailed, lua_Integer done, lua_Integer n, int on_done) {
  lua_Integer reaped = 0;
  double t = nms_now_s();
  for (int k = 0; k < job->nslots; k++) {
    par_slot *s = &job->slots[k];
    if (s->pid == 0) continue;
    int eof = 0, status = 0;
    if (s->fd >= 0) {
      int dr = slot_drain(s);
      if (dr < 0) return luaL_error(L, "parallel: out of memory reading a result");
      if (dr == 1) {
        slot_close(s);
        eof = 1;
      }
    }
    if (timeout_s > 0 && !s->timed_out && t - s->t0 >= timeout_s) {
      kill(s->pid, SIGKILL);
      s->timed_out = 1;
      slot_close(s);
      eof = 1;
    }
    /* after EOF the child is exiting: wait for it; otherwise only peek */
    notes_drain(s);
    pid_t w = nms_wait_pid(s->pid, &status, eof ? 0 : WNOHANG);
    if (w == 0) continue;
    if (w < 0) status = 0; /* cannot happen for our own child */
    notes_done(L, s, s->pid);
    if (s->fd >= 0) {
      if (slot_drain(s) < 0) return luaL_error(L, "parallel: out of memory reading a result");
      slot_close(s);
    }
    s->pid = 0; /* reaped: the cleanup must not signal or wait for it again */
    slot_finish(L, s, status, timeout_s, res, err);
    lua_geti(L, err, s->item);
    if (!lua_isnil(L, -1)) (*nfailed)++;
    lua_pop(L, 1);
    reaped++;
    report_done(L, on_done, done + reaped, n);
  }
  return reaped;
}

static int par_map(lua_State *L) {
  luaL_checkany(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  map_opts o;
  read_map_opts(L, &o);
  int workers = o.workers, on_done = o.on_done;
  double timeout_s = o.timeout_s;
  lua_settop(L, 2);
  lua_Integer n = luaL_len(L, 2);
  lua_createtable(L, n > INT32_MAX ? 0 : (int)n, 0); /* [fn, items, res] */
  lua_newtable(L);                                   /* [fn, items, res, err] */
  const int fn = 1, items = 2, res = 3, err = 4;
  int nfailed = 0;
  if (o.inl) return map_inline(L, n, on_done);

  if (workers > n) workers = n > 0 ? (int)n : 1;
  par_job *job = lua_newuserdatauv(L, sizeof *job, 0); /* [.., job] */
  job->nslots = 0;
  job->slots = NULL;
  luaL_setmetatable(L, PAR_JOB_META);
  job->slots = calloc((size_t)workers, sizeof *job->slots);
  if (!job->slots) return luaL_error(L, "parallel: out of memory");
  job->nslots = workers;
  for (int k = 0; k < workers; k++) job->slots[k].fd = job->slots[k].nfd = -1;
  /* two descriptors a worker: its result and its notes (a worker writing
   * many files must not wait for the next reap period to be read) */
  struct pollfd *pfd = lua_newuserdatauv(L, sizeof *pfd * 2 * (size_t)workers, 0); /* [.., job, pfd] */

  lua_Integer next = 1, done = 0;
  while (done < n) {
    /* a signal or a used-up budget: passed on to the children, which close
     * their outputs whole; then the map raises "interrupted by ..." */
    int sig = nms_guard_pending();
    if (sig) {
      /* a used-up budget: the workers have the same deadline and stop on
       * their own, saying so; only those still running after half the
       * grace get SIGTERM */
      if (!strncmp(nms_host_interrupted(), "stopped:", 8)) job_stop(L, job, 0, 0.5 * PAR_STOP_GRACE_S);
      job_stop(L, job, sig, PAR_STOP_GRACE_S);
      nms_host_check_budget(L);
      return luaL_error(L, "%s", nms_host_interrupted());
    }
    /* start children up to the worker limit */
    for (int k = 0; k < workers && next <= n; k++) {
      if (job->slots[k].pid != 0) continue;
      if (slot_start(L, job, &job->slots[k], fn, items, next))
        return luaL_error(L, "parallel: cannot start a worker: %s", strerror(errno));
      next++;
    }

    /* wait for output, a deadline, or the reap period */
    double wait_ms = PAR_REAP_PERIOD_MS;
    int np = poll_set(job, pfd, timeout_s, &wait_ms);
    int pr = poll(pfd, (nfds_t)np, (int)(wait_ms + 0.999));
    if (pr < 0 && errno != EINTR) return luaL_error(L, "parallel: poll: %s", strerror(errno));
    if (pr < 0) continue; /* a signal: looked at above */
    done += reap(L, job, timeout_s, res, err, &nfailed, done, n, on_done);
  }
  luaL_unref(L, LUA_REGISTRYINDEX, on_done);
  lua_pushcfunction(L, job_cleanup);
  lua_pushvalue(L, 5);
  lua_call(L, 1, 0); /* free the slots now rather than at the next GC */
  lua_settop(L, 4);
  lua_pushinteger(L, nfailed); /* [fn, items, res, err, nfailed] */
  lua_remove(L, 1);
  lua_remove(L, 1);
  return 3;
}

static int par_cpu_count(lua_State *L) {
  lua_pushinteger(L, cpu_count_raw());
  return 1;
}

static int par_pid(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)getpid());
  return 1;
}

int nms_open_parallel(lua_State *L) {
  static const luaL_Reg fns[] = {{"map", par_map},
                                 {"cpu_count", par_cpu_count},
                                 {"now", nms_lua_wall_time},
                                 {"pid", par_pid},
                                 {"exec", nms_par_exec},
                                 {NULL, NULL}};
  if (luaL_newmetatable(L, PAR_JOB_META)) { /* [mt] */
    lua_pushcfunction(L, job_cleanup);
    lua_setfield(L, -2, "__gc");
    lua_pushcfunction(L, job_cleanup);
    lua_setfield(L, -2, "__close");
  }
  lua_pop(L, 1);       /* [] */
  luaL_newlib(L, fns); /* [parallel] */
  return 1;
}
