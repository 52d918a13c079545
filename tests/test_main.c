/* The unit-test runner: runs every registered test whose name contains the
 * filter (argv[1], optional) and prints "N passed, N failed" last. */
#include "test.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define NMT_MAX 1024

static struct {
  const char *name, *file;
  nmt_fn fn;
} tests[NMT_MAX];
static int ntests;
static int failed_now;

void nmt_register(const char *name, const char *file, nmt_fn fn) {
  if (ntests < NMT_MAX) {
    tests[ntests].name = name;
    tests[ntests].file = file;
    tests[ntests].fn = fn;
    ntests++;
  }
}

void nmt_fail(const char *file, int line, const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "  %s:%d: ", file, line);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  failed_now++;
}

int nmt_current_failed(void) { return failed_now; }

static int by_name(const void *a, const void *b) {
  const char *fa = ((const char *const *)a)[1], *fb = ((const char *const *)b)[1];
  int c = strcmp(fa, fb);
  return c ? c : strcmp(((const char *const *)a)[0], ((const char *const *)b)[0]);
}

int main(int argc, char **argv) {
  const char *filter = argc > 1 ? argv[1] : "";
  int passed = 0, failed = 0;
  /* registration order depends on link order; sort for a stable report */
  qsort(tests, (size_t)ntests, sizeof tests[0], by_name);
  for (int i = 0; i < ntests; i++) {
    if (!strstr(tests[i].name, filter)) continue;
    failed_now = 0;
    tests[i].fn();
    if (failed_now) {
      printf("FAIL %s (%s)\n", tests[i].name, tests[i].file);
      failed++;
    } else {
      printf("ok   %s\n", tests[i].name);
      passed++;
    }
    fflush(stdout);
  }
  printf("%d passed, %d failed\n", passed, failed);
  return failed ? 1 : 0;
}
