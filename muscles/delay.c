/* Transport delay ring buffer; see delay.h. */
#include "delay.h"

#include <math.h>

int nmn_delay_samples(double delay, double dt) {
  if (!isfinite(delay) || !isfinite(dt) || dt <= 0.0 || delay < 0.0) return -1;
  double n = floor(delay / dt + 0.5);
  if (n > (double)NMN_DELAY_MAX) return -1;
  return (int)n;
}

int nmn_delay_clamp(int n_samples) {
  return n_samples < 0 ? 0 : n_samples > NMN_DELAY_MAX ? NMN_DELAY_MAX : n_samples;
}

int nmn_delay_init(nmn_delay *d, int n_samples, double initial) {
  int n = nmn_delay_clamp(n_samples);
  /* clear the whole buffer so that two states with equal behaviour also
   * hash equal (unused slots are zero) */
  for (int i = 0; i < NMN_DELAY_MAX; i++) d->buf[i] = 0.0;
  d->head = 0;
  d->unused_ = 0;
  nmn_delay_fill(d, n, initial);
  return n == n_samples ? 0 : -1;
}

void nmn_delay_fill(nmn_delay *d, int n, double x) {
  for (int i = 0; i < n; i++) d->buf[i] = x;
}

double nmn_delay_push(nmn_delay *d, int n, double x) {
  if (n == 0) return x;
  /* the oldest slot holds the sample from n pushes ago; overwrite it */
  double out = d->buf[d->head];
  d->buf[d->head] = x;
  d->head = d->head + 1 == n ? 0 : d->head + 1;
  return out;
}

double nmn_delay_push_mid(nmn_delay *d, int n, double x) {
  if (n == 0) return x;
  int next = d->head + 1 == n ? 0 : d->head + 1;
  double a = d->buf[d->head], b = n == 1 ? x : d->buf[next];
  d->buf[d->head] = x;
  d->head = next;
  return 0.5 * (a + b);
}
