/* Transport delay ring buffer; see delay.h. */
#include "delay.h"

#include <math.h>

int nmn_delay_samples(double delay, double dt) {
  if (!isfinite(delay) || !isfinite(dt) || dt <= 0.0 || delay < 0.0) return -1;
  double n = floor(delay / dt + 0.5);
  if (n > (double)NMN_DELAY_MAX) return -1;
  return (int)n;
}

int nmn_delay_init(nmn_delay *d, int n_samples, double initial) {
  int rc = 0;
  if (n_samples < 0) {
    n_samples = 0;
    rc = -1;
  } else if (n_samples > NMN_DELAY_MAX) {
    n_samples = NMN_DELAY_MAX;
    rc = -1;
  }
  /* clear the whole buffer so that two states with equal behaviour also
   * hash equal (unused slots are zero) */
  for (int i = 0; i < NMN_DELAY_MAX; i++) d->buf[i] = 0.0;
  d->n = n_samples;
  d->head = 0;
  nmn_delay_fill(d, initial);
  return rc;
}

void nmn_delay_fill(nmn_delay *d, double x) {
  for (int i = 0; i < d->n; i++) d->buf[i] = x;
}

double nmn_delay_push(nmn_delay *d, double x) {
  if (d->n == 0) return x;
  /* the oldest slot holds the sample from n pushes ago; overwrite it */
  double out = d->buf[d->head];
  d->buf[d->head] = x;
  d->head = d->head + 1 == d->n ? 0 : d->head + 1;
  return out;
}

double nmn_delay_push_mid(nmn_delay *d, double x) {
  if (d->n == 0) return x;
  int next = d->head + 1 == d->n ? 0 : d->head + 1;
  double a = d->buf[d->head], b = d->n == 1 ? x : d->buf[next];
  d->buf[d->head] = x;
  d->head = next;
  return 0.5 * (a + b);
}
