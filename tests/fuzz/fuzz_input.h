/* Reading fuzzer bytes as typed values (tests/fuzz/ harnesses): every read succeeds (zeros
 * once the input is used up), so any byte string is a valid input. */
#ifndef UJ_FUZZ_INPUT_H
#define UJ_FUZZ_INPUT_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct {
  const uint8_t *p;
  size_t n;
} fz_t;

static inline uint8_t fz_u8(fz_t *f) {
  uint8_t v = 0;
  if (f->n) {
    v = *f->p++;
    f->n--;
  }
  return v;
}

static inline uint32_t fz_u32(fz_t *f) {
  uint32_t v = 0;
  int i;
  for (i = 0; i < 4; ++i) v |= (uint32_t)fz_u8(f) << (8 * i);
  return v;
}

/* A float: mostly lo + (hi - lo) * k / 255 (a plausible value), sometimes a special value
 * (zeros, extremes, subnormals, infinities, NaN), sometimes 4 raw bytes. */
static inline float fz_float(fz_t *f, float lo, float hi) {
  static const float special[16] = {0.0f, -0.0f, 1.0f, -1.0f, FLT_MIN, -FLT_MIN, FLT_MAX, -FLT_MAX,
                                    1e-45f, -1e-45f, 1.2e-38f, 3.4e38f, -3.4e38f, 1e6f, 0.5f, 0.0f};
  const uint8_t sel = fz_u8(f);
  if (sel < 208u) return lo + (hi - lo) * ((float)fz_u8(f) / 255.0f);
  if (sel < 240u) return special[sel & 15u];
  if (sel < 244u) return INFINITY;
  if (sel < 248u) return -INFINITY;
  if (sel < 252u) return NAN;
  {
    uint32_t u = fz_u32(f);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
  }
}

#endif
