#include "recorder.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void nms_rec_init(nms_recorder *r) { memset(r, 0, sizeof *r); }

void nms_rec_free(nms_recorder *r) {
  for (int i = 0; i < r->ncol; i++) free(r->names[i]);
  free(r->data);
  memset(r, 0, sizeof *r);
}

int nms_rec_add_column(nms_recorder *r, const char *name) {
  if (r->ncol >= NMS_REC_MAX_COLS || r->nrow > 0) return -1;
  r->names[r->ncol] = strdup(name);
  return r->names[r->ncol] ? r->ncol++ : -1;
}

int nms_rec_find(const nms_recorder *r, const char *name) {
  for (int i = 0; i < r->ncol; i++)
    if (!strcmp(r->names[i], name)) return i;
  return -1;
}

double *nms_rec_push(nms_recorder *r) {
  if (r->nrow == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 4096;
    double *d = realloc(r->data, cap * (size_t)r->ncol * sizeof *d);
    if (!d) return NULL;
    r->data = d;
    r->cap = cap;
  }
  double *row = r->data + r->nrow * (size_t)r->ncol;
  memset(row, 0, (size_t)r->ncol * sizeof *row);
  r->nrow++;
  return row;
}

/* the temp-name-and-rename protocol: open <path>.tmp ... */
static FILE *open_tmp(const char *path, char tmp[4096], char *err, size_t errlen) {
  snprintf(tmp, 4096, "%s.tmp", path);
  FILE *f = fopen(tmp, "wb");
  if (!f) snprintf(err, errlen, "%s: %s", tmp, strerror(errno));
  return f;
}

/* ... then close it and rename it into place; ok = 0 if writing failed */
static int commit_tmp(FILE *f, int ok, const char *tmp, const char *path, char *err, size_t errlen) {
  errno = 0;
  if (fclose(f) != 0 || !ok || rename(tmp, path) != 0) {
    snprintf(err, errlen, "%s: %s", path, errno ? strerror(errno) : "write failed");
    remove(tmp);
    return -1;
  }
  return 0;
}

int nms_rec_write_csv(const nms_recorder *r, const char *path, char *err, size_t errlen) {
  char tmp[4096];
  FILE *f = open_tmp(path, tmp, err, errlen);
  if (!f) return -1;
  for (int c = 0; c < r->ncol; c++) fprintf(f, "%s%s", c ? "," : "", r->names[c]);
  fputc('\n', f);
  char buf[32];
  for (size_t i = 0; i < r->nrow; i++) {
    const double *row = r->data + i * (size_t)r->ncol;
    for (int c = 0; c < r->ncol; c++) {
      /* 10 significant digits: exact enough for plots, short enough to read */
      int n = snprintf(buf, sizeof buf, "%.10g", row[c]);
      if (c) fputc(',', f);
      fwrite(buf, 1, (size_t)n, f);
    }
    fputc('\n', f);
  }
  return commit_tmp(f, !ferror(f), tmp, path, err, errlen);
}

int nms_write_file_atomic(const char *path, const char *data, size_t len, char *err, size_t errlen) {
  char tmp[4096];
  FILE *f = open_tmp(path, tmp, err, errlen);
  if (!f) return -1;
  size_t w = fwrite(data, 1, len, f);
  return commit_tmp(f, w == len, tmp, path, err, errlen);
}
