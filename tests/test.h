/* Minimal unit-test harness: one binary, tests register themselves, a name
 * filter on the command line, and a last line "N passed, N failed". */
#ifndef NMS_TEST_H
#define NMS_TEST_H

#include <math.h>
#include <stdio.h>

typedef void (*nmt_fn)(void);
void nmt_register(const char *name, const char *file, nmt_fn fn);
void nmt_fail(const char *file, int line, const char *fmt, ...);
int nmt_current_failed(void);

/* NMT_TEST(name) { ... } defines and registers a test (GCC/Clang constructor). */
#define NMT_TEST(name)                                                   \
  static void nmt_##name(void);                                          \
  __attribute__((constructor)) static void nmt_reg_##name(void) {        \
    nmt_register(#name, __FILE__, nmt_##name);                           \
  }                                                                      \
  static void nmt_##name(void)

#define CHECK(cond)                                                      \
  do {                                                                   \
    if (!(cond)) nmt_fail(__FILE__, __LINE__, "CHECK(%s)", #cond);       \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                            \
  do {                                                                   \
    double nmt_a_ = (a), nmt_b_ = (b), nmt_t_ = (tol);                   \
    if (!(fabs(nmt_a_ - nmt_b_) <= nmt_t_))                              \
      nmt_fail(__FILE__, __LINE__, "%s = %.10g, expected %s = %.10g (tol %g)", \
               #a, nmt_a_, #b, nmt_b_, nmt_t_);                          \
  } while (0)

/* relative tolerance: |a-b| <= rel*|b| */
#define CHECK_REL(a, b, rel)                                             \
  do {                                                                   \
    double nmt_a_ = (a), nmt_b_ = (b), nmt_r_ = (rel);                   \
    if (!(fabs(nmt_a_ - nmt_b_) <= nmt_r_ * fabs(nmt_b_)))               \
      nmt_fail(__FILE__, __LINE__, "%s = %.10g, expected %s = %.10g (rel %g)", \
               #a, nmt_a_, #b, nmt_b_, nmt_r_);                          \
  } while (0)

#endif
