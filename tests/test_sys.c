/* engine/sys: the one clock, mkdir -p and write loop every layer uses. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sys.h"
#include "test.h"

#define SYSDIR "out/tests/sys"

static int is_dir(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

NMT_TEST(sys_mkdirs_makes_parents_and_accepts_existing) {
  char err[256] = "";
  CHECK(nms_mkdirs(SYSDIR "/a/b/c", err, sizeof err) == 0);
  CHECK(is_dir(SYSDIR "/a") && is_dir(SYSDIR "/a/b") && is_dir(SYSDIR "/a/b/c"));
  CHECK(nms_mkdirs(SYSDIR "/a/b/c/", err, sizeof err) == 0); /* exists, trailing slash */
  CHECK(nms_mkdirs(SYSDIR "/a/b/c", NULL, 0) == 0);
}

NMT_TEST(sys_mkdirs_reports_the_folder_it_could_not_make) {
  char err[256] = "";
  CHECK(nms_mkdirs("", err, sizeof err) == -1);
  CHECK(strcmp(err, "cannot create folder '': empty path") == 0);
  CHECK(nms_mkdirs(SYSDIR, NULL, 0) == 0);
  FILE *f = fopen(SYSDIR "/file", "w");
  CHECK(f != NULL);
  if (f) fclose(f);
  /* a file where a folder should be: the error names the first path that failed */
  CHECK(nms_mkdirs(SYSDIR "/file/x/y", err, sizeof err) == -1);
  CHECK(strncmp(err, "cannot create folder " SYSDIR "/file/x: ", strlen("cannot create folder " SYSDIR "/file/x: ")) == 0);
}

NMT_TEST(sys_clocks_advance) {
  double t0 = nms_now_s(), c0 = nms_cpu_s();
  volatile double x = 0;
  for (int i = 0; i < 2000000; i++) x += 1e-9 * i;
  double t1 = nms_now_s(), c1 = nms_cpu_s();
  CHECK(t0 > 0 && t1 > t0);
  CHECK(c0 >= 0 && c1 > c0);
  CHECK(t1 - t0 < 60);
}

NMT_TEST(sys_write_all_writes_every_byte) {
  int p[2];
  CHECK(pipe(p) == 0);
  char out[3000], in[3000];
  for (int i = 0; i < 3000; i++) out[i] = (char)(i * 7);
  CHECK(nms_write_all(p[1], out, sizeof out) == 0);
  close(p[1]);
  size_t got = 0;
  ssize_t r;
  while ((r = read(p[0], in + got, sizeof in - got)) > 0) got += (size_t)r;
  close(p[0]);
  CHECK(got == sizeof in && memcmp(in, out, sizeof in) == 0);
  CHECK(nms_write_all(-1, out, 1) == -1);
}
