/* Tests of the transport delay ring buffer (muscles/delay.c). */
#include "delay.h"
#include "test.h"

/* an impulse pushed first comes out after exactly n further pushes */
NMT_TEST(delay_impulse_after_n) {
  static nmn_delay d;
  const int ns[] = {1, 2, 7, 400, NMN_DELAY_MAX};
  for (unsigned t = 0; t < sizeof ns / sizeof ns[0]; t++) {
    int n = ns[t];
    CHECK(nmn_delay_init(&d, n, 0.0) == 0);
    CHECK(nmn_delay_push(&d, n, 1.0) == 0.0); /* push 0: the impulse goes in */
    int out_at = -1;
    for (int k = 1; k <= n + 2; k++)
      if (nmn_delay_push(&d, n, 0.0) == 1.0) out_at = k;
    CHECK(out_at == n);
  }
}

/* n = 0 is no delay: the input comes straight back */
NMT_TEST(delay_zero_is_identity) {
  static nmn_delay d;
  CHECK(nmn_delay_init(&d, 0, 5.0) == 0);
  CHECK(nmn_delay_push(&d, 0, 3.25) == 3.25);
  CHECK(nmn_delay_push(&d, 0, -1.0) == -1.0);
}

/* the initial value fills the first n outputs ([SL] uses 0) */
NMT_TEST(delay_initial_value) {
  static nmn_delay d;
  nmn_delay_init(&d, 3, 0.5);
  CHECK(nmn_delay_push(&d, 3, 1.0) == 0.5);
  CHECK(nmn_delay_push(&d, 3, 2.0) == 0.5);
  CHECK(nmn_delay_push(&d, 3, 3.0) == 0.5);
  CHECK(nmn_delay_push(&d, 3, 4.0) == 1.0);
  CHECK(nmn_delay_push(&d, 3, 5.0) == 2.0);
  nmn_delay_fill(&d, 3, 9.0);
  CHECK(nmn_delay_push(&d, 3, 0.0) == 9.0);
}

/* a ramp comes out shifted by n over many wraps of the ring */
NMT_TEST(delay_ramp_shift) {
  static nmn_delay d;
  nmn_delay_init(&d, 5, 0.0);
  int bad = 0;
  for (int k = 0; k < 100; k++) {
    double y = nmn_delay_push(&d, 5, (double)k);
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
  CHECK(nmn_delay_samples(1.0, 1e-4) == -1);
  CHECK(nmn_delay_samples(-0.01, 1e-3) == -1);
  CHECK(nmn_delay_samples(0.01, 0.0) == -1);
}

/* out-of-range lengths are reported and clamped */
NMT_TEST(delay_init_clamps) {
  static nmn_delay d;
  CHECK(nmn_delay_init(&d, -3, 0.0) == -1);
  CHECK(nmn_delay_clamp(-3) == 0);
  CHECK(nmn_delay_init(&d, NMN_DELAY_MAX + 1, 1.0) == -1);
  CHECK(nmn_delay_clamp(NMN_DELAY_MAX + 1) == NMN_DELAY_MAX);
  CHECK(d.buf[NMN_DELAY_MAX - 1] == 1.0 && d.head == 0);
}

NMT_TEST(delay_mid_is_half_a_step_later) {
  /* a ramp x_k = k through a line of n samples: the plain read gives k - n,
   * the mid read k - n + 1/2 (the mean of the two oldest); n = 1 uses x */
  for (int n = 1; n <= 4; n++) {
    nmn_delay d, e;
    nmn_delay_init(&d, n, 0.0);
    nmn_delay_init(&e, n, 0.0);
    for (int k = 0; k < 20; k++) {
      double a = nmn_delay_push(&d, n, (double)k), b = nmn_delay_push_mid(&e, n, (double)k);
      if (k >= n) {
        CHECK(a == (double)(k - n));
        CHECK(b == (double)k - n + 0.5);
      }
    }
  }
  /* zero samples: no delay either way */
  nmn_delay z;
  nmn_delay_init(&z, 0, 0.0);
  CHECK(nmn_delay_push_mid(&z, 0, 3.0) == 3.0);
}
