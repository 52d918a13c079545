/* The system helpers (see sys.h). */
#include "sys.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double nms_now_s(void) { return clock_s(CLOCK_MONOTONIC); }

double nms_cpu_s(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

int nms_mkdirs(const char *path, char *err, size_t errlen) {
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) {
    if (err) snprintf(err, errlen, "cannot create folder '%s': %s", path, n ? "path too long" : "empty path");
    return -1;
  }
  memcpy(buf, path, n + 1);
  /* each prefix ending before a '/' (and the whole path), parents first */
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      if (err) snprintf(err, errlen, "cannot create folder %s: %s", buf, strerror(errno));
      return -1;
    }
    buf[i] = c;
  }
  return 0;
}

int nms_write_all(int fd, const char *p, size_t n) {
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    p += w;
    n -= (size_t)w;
  }
  return 0;
}
