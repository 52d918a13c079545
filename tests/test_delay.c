/* Tests of the transport delay ring buffer (muscles/delay.c): the line is
 * its head, the samples a buffer the caller holds. */
#include "delay.h"
#include "test.h"

/* an impulse pushed first comes out after exactly n further pushes */
NMT_TEST(delay_impulse_after_n) {
  static nmn_delay d;
  static double buf_d[NMN_DELAY_MAX];
  const int ns[] = {1, 2, 7, 400, 2048, NMN_DELAY_MAX};
  for (unsigned t = 0; t < sizeof ns / sizeof ns[0]; t++) {
    int n = ns[t];
    CHECK(nmn_delay_init(&d, buf_d, n, 0.0) == 0);
    CHECK(nmn_delay_push(&d, buf_d, n, 1.0) == 0.0); /* push 0: the impulse goes in */
    int out_at = -1;
    for (int k = 1; k <= n + 2; k++)
      if (nmn_delay_push(&d, buf_d, n, 0.0) == 1.0) out_at = k;
    CHECK(out_at == n);
  }
}

/* n = 0 is no delay: the input comes straight back */
NMT_TEST(delay_zero_is_identity) {
  static nmn_delay d;
  double buf_d[1];
  CHECK(nmn_delay_init(&d, buf_d, 0, 5.0) == 0);
  CHECK(nmn_delay_push(&d, buf_d, 0, 3.25) == 3.25);
  CHECK(nmn_delay_push(&d, buf_d, 0, -1.0) == -1.0);
}

/* the initial value fills the first n outputs ([SL] uses 0) */
NMT_TEST(delay_initial_value) {
  static nmn_delay d;
  double buf_d[3];
  nmn_delay_init(&d, buf_d, 3, 0.5);
  CHECK(nmn_delay_push(&d, buf_d, 3, 1.0) == 0.5);
  CHECK(nmn_delay_push(&d, buf_d, 3, 2.0) == 0.5);
  CHECK(nmn_delay_push(&d, buf_d, 3, 3.0) == 0.5);
  CHECK(nmn_delay_push(&d, buf_d, 3, 4.0) == 1.0);
  CHECK(nmn_delay_push(&d, buf_d, 3, 5.0) == 2.0);
  nmn_delay_fill(buf_d, 3, 9.0);
  CHECK(nmn_delay_push(&d, buf_d, 3, 0.0) == 9.0);
}

/* a ramp comes out shifted by n over many wraps of the ring */
NMT_TEST(delay_ramp_shift) {
  static nmn_delay d;
  double buf_d[5];
  nmn_delay_init(&d, buf_d, 5, 0.0);
  int bad = 0;
  for (int k = 0; k < 100; k++) {
    double y = nmn_delay_push(&d, buf_d, 5, (double)k);
    if (y != (k < 5 ? 0.0 : (double)(k - 5))) bad++;
  }
  CHECK(bad == 0);
}

/* round(delay/dt): 20 ms at 0.05 ms = 400, 10 ms at 1 ms = 10; too long -> -1 */
NMT_TEST(delay_samples_rounding) {
  CHECK(nmn_delay_samples(0.020, 0.05e-3) == 400);
  CHECK(nmn_delay_samples(0.010, 1e-3) == 10);
  CHECK(nmn_delay_samples(0.005, 0.2e-3) == 25);
  CHECK(nmn_delay_samples(0.0, 1e-3) == 0);
  CHECK(nmn_delay_samples(0.0014, 1e-3) == 1);
  CHECK(nmn_delay_samples(0.040, 0.05e-3) == 800);
  CHECK(nmn_delay_samples(1.0, 1e-4) == 10000);   /* a bound on memory only: 2^20 */
  CHECK(nmn_delay_samples(0.020, 7.8125e-6) == 2560); /* 2560 samples, over 2^11: only memory bounds a line */
  CHECK(nmn_delay_samples(10.0, 1e-6) == -1);        /* 1e7 > 2^20 */
  CHECK(nmn_delay_samples(-0.01, 1e-3) == -1);
  CHECK(nmn_delay_samples(0.01, 0.0) == -1);
}

/* out-of-range lengths are reported and clamped */
NMT_TEST(delay_init_clamps) {
  static nmn_delay d;
  static double buf_d[NMN_DELAY_MAX + 1];
  CHECK(nmn_delay_init(&d, buf_d, -3, 0.0) == -1);
  CHECK(nmn_delay_clamp(-3) == 0);
  CHECK(nmn_delay_init(&d, buf_d, NMN_DELAY_MAX + 1, 1.0) == -1);
  CHECK(nmn_delay_clamp(NMN_DELAY_MAX + 1) == NMN_DELAY_MAX);
  /* the clamped line filled its NMN_DELAY_MAX samples, not one more */
  CHECK(buf_d[NMN_DELAY_MAX - 1] == 1.0 && buf_d[NMN_DELAY_MAX] == 0.0 && d.head == 0);
}

NMT_TEST(delay_mid_is_half_a_step_later) {
  /* a ramp x_k = k through a line of n samples: the plain read gives k - n,
   * the mid read k - n + 1/2 (the mean of the two oldest); n = 1 uses x */
  for (int n = 1; n <= 4; n++) {
    nmn_delay d, e;
    double buf_d[4], buf_e[4];
    nmn_delay_init(&d, buf_d, n, 0.0);
    nmn_delay_init(&e, buf_e, n, 0.0);
    for (int k = 0; k < 20; k++) {
      double a = nmn_delay_push(&d, buf_d, n, (double)k), b = nmn_delay_push_mid(&e, buf_e, n, (double)k);
      if (k >= n) {
        CHECK(a == (double)(k - n));
        CHECK(b == (double)k - n + 0.5);
      }
    }
  }
  /* zero samples: no delay either way */
  nmn_delay z;
  double buf_z[1];
  nmn_delay_init(&z, buf_z, 0, 0.0);
  CHECK(nmn_delay_push_mid(&z, buf_z, 0, 3.0) == 3.0);
}

/* two lines in one block stay apart: each pushes only its own n samples */
NMT_TEST(delay_lines_share_a_block) {
  double block[2 + 3 + 1] = {0};
  nmn_delay a, b;
  nmn_delay_init(&a, block, 2, 0.0);
  nmn_delay_init(&b, block + 2, 3, 0.0);
  block[5] = -7.0; /* past both lines: never touched */
  for (int k = 1; k <= 10; k++) {
    double ya = nmn_delay_push(&a, block, 2, (double)k);
    double yb = nmn_delay_push(&b, block + 2, 3, (double)(100 + k));
    CHECK(ya == (k > 2 ? (double)(k - 2) : 0.0));
    CHECK(yb == (k > 3 ? (double)(100 + k - 3) : 0.0));
  }
  CHECK(block[5] == -7.0);
}
