/* A table of samples: named columns (units in the names), rows appended
 * between steps, written as CSV to a temporary name and renamed. */
#ifndef NMS_RECORDER_H
#define NMS_RECORDER_H

#include <stddef.h>

#define NMS_REC_MAX_COLS 512

typedef struct nms_recorder {
  int ncol;
  char *names[NMS_REC_MAX_COLS]; /* owned */
  double *data;                  /* rows x ncol, row-major, owned */
  size_t nrow, cap;
} nms_recorder;

void nms_rec_init(nms_recorder *r);
void nms_rec_free(nms_recorder *r);
int nms_rec_add_column(nms_recorder *r, const char *name); /* index, or -1 when full */
int nms_rec_find(const nms_recorder *r, const char *name);
/* Appends a row; returns a pointer to its ncol values (zeroed) or NULL. */
double *nms_rec_push(nms_recorder *r);
/* Writes CSV; returns 0 or -1 with a message in err. */
int nms_rec_write_csv(const nms_recorder *r, const char *path, char *err, size_t errlen);

/* Writes data to path via path.tmp + rename, so no half file is ever seen. */
int nms_write_file_atomic(const char *path, const char *data, size_t len, char *err, size_t errlen);

#endif
