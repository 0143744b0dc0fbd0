/* Deterministic float32 elementary functions (see mathf.h). Only +, -, *, / and
 * IEEE sqrt are used, so results are bit-identical across IEEE 754 platforms when
 * compiled with -ffp-contract=off. */
#include "uavjam/mathf.h"

#include <string.h>

static uint32_t f2u(float x) {
  uint32_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static float u2f(uint32_t u) {
  float x;
  memcpy(&x, &u, sizeof x);
  return x;
}

int uavjam_isfinitef(float x) { return (f2u(x) & 0x7f800000u) != 0x7f800000u; }

float uavjam_sqrtf(float x) {
  if (!(x > 0.0f)) return 0.0f;
  return __builtin_sqrtf(x);
}

/* log2(x) = e + log2(m), m in [sqrt(1/2), sqrt(2)); log2(m) = 2/ln2 * atanh(s),
 * s = (m - 1)/(m + 1), |s| <= 0.1716, odd series to s^11 (truncation < 1e-10). */
float uavjam_log2f(float x) {
  uint32_t u = f2u(x);
  int32_t e;
  float m, s, s2, p;
  if (!(x > 0.0f)) return -128.0f;
  if (!uavjam_isfinitef(x)) return 128.0f;
  e = 0;
  if ((u & 0x7f800000u) == 0u) { /* subnormal: scale by 2^23 */
    x = x * 8388608.0f;
    u = f2u(x);
    e = -23;
  }
  e += (int32_t)((u >> 23) & 0xffu) - 127;
  m = u2f((u & 0x007fffffu) | 0x3f800000u); /* [1, 2) */
  if (m > 1.41421356f) {
    m = m * 0.5f;
    e += 1;
  }
  s = (m - 1.0f) / (m + 1.0f);
  s2 = s * s;
  p = 1.0f / 11.0f;
  p = p * s2 + 1.0f / 9.0f;
  p = p * s2 + 1.0f / 7.0f;
  p = p * s2 + 1.0f / 5.0f;
  p = p * s2 + 1.0f / 3.0f;
  p = p * s2 + 1.0f;
  return (float)e + 2.88539008f * s * p; /* 2/ln 2 */
}

/* 2^x = 2^n * 2^f, n = round(x), |f| <= 0.5; 2^f by its Taylor series in f*ln2 to degree 8. */
float uavjam_exp2f(float x) {
  float fn, f, t, p;
  int32_t n;
  if (!(x >= -126.0f)) return 0.0f; /* also NaN */
  if (x > 127.0f) return 3.40282347e38f;
  n = (int32_t)(x + (x >= 0.0f ? 0.5f : -0.5f));
  fn = (float)n;
  f = x - fn;
  if (f > 0.5f) { n += 1; f -= 1.0f; }
  if (f < -0.5f) { n -= 1; f += 1.0f; }
  t = f * 0.693147181f;
  p = 1.0f / 40320.0f;
  p = p * t + 1.0f / 5040.0f;
  p = p * t + 1.0f / 720.0f;
  p = p * t + 1.0f / 120.0f;
  p = p * t + 1.0f / 24.0f;
  p = p * t + 1.0f / 6.0f;
  p = p * t + 0.5f;
  p = p * t + 1.0f;
  p = p * t + 1.0f;
  if (n < -126) { /* result subnormal: scale in two steps */
    return p * u2f((uint32_t)(n + 126 + 127) << 23) * u2f(1u << 23);
  }
  if (n > 127) return 3.40282347e38f;
  return p * u2f((uint32_t)(n + 127) << 23);
}

float uavjam_powf(float x, float y) {
  float r;
  if (!(x > 0.0f)) return 0.0f;
  if (y == 0.0f) return 1.0f;
  if (y == 1.0f) return x;
  if (y == -1.0f) return 1.0f / x;
  if (y == 2.0f) return x * x;
  if (y == -2.0f) return 1.0f / (x * x);
  if (y == 0.5f) return uavjam_sqrtf(x);
  if (y == -0.5f) return 1.0f / uavjam_sqrtf(x);
  if (y == 1.5f) return x * uavjam_sqrtf(x);
  if (y == -1.5f) return 1.0f / (x * uavjam_sqrtf(x));
  r = uavjam_exp2f(y * uavjam_log2f(x));
  return r;
}

/* Cephes-style sinf/cosf: reduce by multiples of pi/2 (three-part constant),
 * polynomials on [-pi/4, pi/4]. */
void uavjam_sincosf(float x, float *s, float *c) {
  float k, r, r2, ps, pc, sv, cv;
  int32_t q;
  if (!uavjam_isfinitef(x) || x > 1e8f || x < -1e8f) { /* outside the domain: a defined answer */
    if (s) *s = 0.0f;
    if (c) *c = 1.0f;
    return;
  }
  k = x * 0.636619772f; /* 2/pi */
  q = (int32_t)(k + (k >= 0.0f ? 0.5f : -0.5f));
  k = (float)q;
  r = x - k * 1.5703125f;
  r = r - k * 4.83751297e-4f;
  r = r - k * 7.54978995e-8f;
  r2 = r * r;
  ps = -1.9515295891e-4f;
  ps = ps * r2 + 8.3321608736e-3f;
  ps = ps * r2 - 1.6666654611e-1f;
  ps = ps * r2 * r + r;
  pc = 2.443315711809948e-5f;
  pc = pc * r2 - 1.388731625493765e-3f;
  pc = pc * r2 + 4.166664568298827e-2f;
  pc = pc * r2 * r2 - 0.5f * r2 + 1.0f;
  switch ((uint32_t)q & 3u) {
    case 0u: sv = ps; cv = pc; break;
    case 1u: sv = pc; cv = -ps; break;
    case 2u: sv = -ps; cv = -pc; break;
    default: sv = -pc; cv = ps; break;
  }
  if (s) *s = sv;
  if (c) *c = cv;
}

/* Cephes atanf polynomial on [0, tan(pi/8)] with the usual two reductions. */
static float atan_pos(float t) {
  float base = 0.0f, z, p;
  if (t > 2.414213562f) {
    base = 1.570796327f;
    t = -1.0f / t;
  } else if (t > 0.414213562f) {
    base = 0.785398163f;
    t = (t - 1.0f) / (t + 1.0f);
  }
  z = t * t;
  p = 8.05374449538e-2f;
  p = p * z - 1.38776856032e-1f;
  p = p * z + 1.99777106478e-1f;
  p = p * z - 3.33329491539e-1f;
  return base + (p * z * t + t);
}

float uavjam_atan2f(float y, float x) {
  float ax, ay, a;
  if (!uavjam_isfinitef(x) || !uavjam_isfinitef(y)) return 0.0f;
  if (x == 0.0f && y == 0.0f) return 0.0f;
  ax = x < 0.0f ? -x : x;
  ay = y < 0.0f ? -y : y;
  if (ax >= ay) {
    a = atan_pos(ay / ax);
  } else {
    a = 1.570796327f - atan_pos(ax / ay);
  }
  if (x < 0.0f) a = UAVJAM_PI_F - a;
  if (y < 0.0f) a = -a;
  return a;
}
