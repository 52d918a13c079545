/* A table of samples: named columns (units in the names), rows appended
 * between steps. The recorder holds at most NMS_REC_CHUNK rows in memory;
 * full chunks go to disk as the run goes (memory stays flat however long
 * the run):
 *  - to an unlinked spill file, column by column within each chunk, from
 *    which columns are read back exactly (nms_rec_read_column);
 *  - when streaming (nms_rec_stream), also as CSV rows to the output's
 *    temporary name, renamed into place by nms_rec_commit (outfile.h).
 * Column names may not hold a comma, a quote or a line break (a CSV that
 * reads back as written). */
#ifndef NMS_RECORDER_H
#define NMS_RECORDER_H

#include <stddef.h>

#include "outfile.h"

#define NMS_REC_MAX_COLS 512
#define NMS_REC_CHUNK 2048

typedef struct nms_recorder {
  int ncol;
  char *names[NMS_REC_MAX_COLS]; /* owned */
  size_t nrow;                   /* rows pushed */
  double *chunk;                 /* the rows not yet on disk, row-major, owned */
  size_t nchunk;                 /* rows in chunk */
  size_t nspilled;               /* rows in the spill file (whole chunks) */
  int spill_fd;                  /* -1 until the first chunk is spilled */
  nms_out csv;                   /* the streamed CSV (csv.f NULL when not streaming) */
  size_t csv_rows;               /* rows written to the streamed CSV */
  char err[512];                 /* the first disk error, "" if none */
} nms_recorder;

void nms_rec_init(nms_recorder *r);
/* Frees everything; a stream not committed is removed (never renamed). */
void nms_rec_free(nms_recorder *r);
/* Index, or -1 when full or rows exist, -2 for a name a CSV cannot hold. */
int nms_rec_add_column(nms_recorder *r, const char *name);
int nms_rec_find(const nms_recorder *r, const char *name);
/* Streams the CSV to path (through its temporary name) from now on; rows
 * already pushed are included. Returns 0 or -1 with a message in err. */
int nms_rec_stream(nms_recorder *r, const char *path, char *err, size_t errlen);
/* The path being streamed to, or NULL. */
const char *nms_rec_stream_path(const nms_recorder *r);
/* Appends a row; returns a pointer to its ncol values (zeroed), valid until
 * the next push, or NULL with the reason in r->err (memory or disk). */
double *nms_rec_push(nms_recorder *r);
/* Copies rows [0, nrow) of column col into out. Returns 0 or -1 (r->err). */
int nms_rec_read_column(nms_recorder *r, int col, size_t nrow, double *out);
/* Finishes the streamed CSV: the remaining rows, then commit (rename into
 * place). Returns 0 or -1 with a message in err. */
int nms_rec_commit(nms_recorder *r, char *err, size_t errlen);
/* Writes all rows as CSV to path. When path is the streamed file this is
 * nms_rec_commit; else the CSV is built from the spill file. */
int nms_rec_write_csv(nms_recorder *r, const char *path, char *err, size_t errlen);

#endif
