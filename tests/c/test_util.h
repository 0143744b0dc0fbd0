/* Shared includes and helpers for the CMocka suites (tests only; not part of libuavjam). */
#ifndef UAVJAM_TEST_UTIL_H
#define UAVJAM_TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "uavjam/uavjam.h"

/* |a - b| <= tol, with a message naming both values. */
#define assert_close(a, b, tol)                                                              \
  do {                                                                                       \
    double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                           \
    if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.9g, %s = %.9g, |diff| = %.3g > %.3g", #a, a_, \
                                         #b, b_, fabs(a_ - b_), t_);                         \
  } while (0)

/* Relative closeness: |a - b| <= rtol * max(|a|, |b|) + atol. */
#define assert_rclose(a, b, rtol, atol)                                                      \
  do {                                                                                       \
    double a_ = (double)(a), b_ = (double)(b);                                               \
    double m_ = fabs(a_) > fabs(b_) ? fabs(a_) : fabs(b_);                                   \
    if (!(fabs(a_ - b_) <= (double)(rtol) * m_ + (double)(atol)))                            \
      fail_msg("%s = %.9g, %s = %.9g (rtol %.3g, atol %.3g)", #a, a_, #b, b_, (double)(rtol), \
               (double)(atol));                                                              \
  } while (0)

/* Deterministic xorshift32 for random-looking test inputs (one stream per test program). */
static inline uint32_t *rng_state_ptr(void) {
  static uint32_t state = 0x2545f491u;
  return &state;
}
static inline uint32_t rng_u32(void) {
  uint32_t x = *rng_state_ptr();
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *rng_state_ptr() = x;
  return x;
}
/* Uniform in [0, 1) with 24 bits. */
static inline double rng_unit(void) { return (double)(rng_u32() >> 8) / 16777216.0; }

#endif
