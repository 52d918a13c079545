/* The system helpers every layer may use (the lowest layer: POSIX only, no
 * nms header), one of each: the monotonic and CPU clocks, mkdir -p and a
 * write loop for file descriptors. The checked writer of output files (temp
 * name, fsync, rename) is its neighbour outfile.h. */
#ifndef NMS_SYS_H
#define NMS_SYS_H

#include <stddef.h>

/* Monotonic wall clock, s (CLOCK_MONOTONIC: for durations, rates, deadlines). */
double nms_now_s(void);
/* This process's CPU time, s (CLOCK_PROCESS_CPUTIME_ID: all threads). */
double nms_cpu_s(void);

/* mkdir -p: creates path and its missing parents (mode 0777 & umask); an
 * existing folder is fine. Returns 0, or -1 with "cannot create folder X:
 * reason" in err (err may be NULL). */
int nms_mkdirs(const char *path, char *err, size_t errlen);

/* Writes all n bytes to fd, retrying EINTR and short writes: 0, or -1 (errno
 * set). */
int nms_write_all(int fd, const char *p, size_t n);

#endif
