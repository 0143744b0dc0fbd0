/* Velocity set (see actions.h). */
#include "uavjam/actions.h"

#include <string.h>

#include "uavjam/mathf.h"

int uavjam_actions_init(uavjam_actions_t *set, float vmax_mps, float max_turn_rad,
                        uint32_t n_speeds, uint32_t n_headings) {
  uavjam_actions_t t;
  uint32_t s, k;
  if (!set) return UAVJAM_EINVAL;
  if (!uavjam_isfinitef(vmax_mps) || !uavjam_isfinitef(max_turn_rad)) return UAVJAM_ENONFINITE;
  if (!(vmax_mps > 0.0f) || !(max_turn_rad > 0.0f) || max_turn_rad > UAVJAM_PI_F) {
    return UAVJAM_EINVAL;
  }
  if (n_speeds < 1u || n_speeds > UAVJAM_MAX_SPEEDS) return UAVJAM_ERANGE;
  if (n_headings < 1u || n_headings > UAVJAM_MAX_HEADINGS) return UAVJAM_ERANGE;
  memset(&t, 0, sizeof t);
  t.n_speeds = n_speeds;
  t.n_headings = n_headings;
  t.vmax_mps = vmax_mps;
  t.max_turn_rad = max_turn_rad;
  for (s = 0; s < n_speeds; ++s) {
    t.speed_mps[s] = vmax_mps * ((float)(s + 1u) / (float)n_speeds);
  }
  for (k = 0; k < n_headings; ++k) {
    float off = 0.0f;
    if (n_headings > 1u) {
      /* symmetric about 0; the middle offset of an odd count is exactly 0 */
      off = max_turn_rad * ((float)(2u * k) - (float)(n_headings - 1u)) / (float)(n_headings - 1u);
    }
    t.offset_rad[k] = off;
    uavjam_sincosf(off, &t.offset_sin[k], &t.offset_cos[k]);
  }
  *set = t;
  return UAVJAM_OK;
}

uint32_t uavjam_actions_count(const uavjam_actions_t *set) {
  if (!set) return 0u;
  return 1u + set->n_speeds * set->n_headings;
}

/* Error-free transformations in float32 (valid with -ffp-contract=off and no overflow or
 * underflow): a + b = s + e exactly (Knuth's TwoSum); a * a = p + e exactly (Dekker's
 * product with Veltkamp's split into two 12-bit halves). */
static void two_sum(float a, float b, float *s, float *e) {
  const float x = a + b, bv = x - a, av = x - bv;
  *s = x;
  *e = (a - av) + (b - bv);
}

static void two_square(float a, float *p, float *e) {
  const float c = 4097.0f * a, hi = c - (c - a), lo = a - hi;
  *p = a * a;
  *e = ((hi * hi - *p) + 2.0f * hi * lo) + lo * lo;
}

/* Exactly whether vx^2 + vy^2 <= s^2 (real numbers, no rounding): the six exact parts of the
 * three squares summed into a nonoverlapping expansion (Shewchuk's grow-expansion), whose
 * sign is that of its largest nonzero component. Valid for magnitudes in [2^-40, 2^40]
 * (or zero), where no part underflows or overflows. */
static int speed_within(float vx, float vy, float s) {
  float t[6], h[6];
  uint32_t n = 0, i, j;
  two_square(vx, &t[0], &t[1]);
  two_square(vy, &t[2], &t[3]);
  two_square(s, &t[4], &t[5]);
  t[4] = -t[4];
  t[5] = -t[5];
  for (i = 0; i < 6u; ++i) {
    float q = t[i];
    for (j = 0; j < n; ++j) two_sum(q, h[j], &q, &h[j]);
    h[n++] = q;
  }
  for (i = n; i-- > 0u;) {
    if (h[i] != 0.0f) return h[i] < 0.0f;
  }
  return 1;
}

/* The magnitudes speed_within handles exactly. */
static int exact_range(float v) {
  const float a = v < 0.0f ? -v : v;
  return a == 0.0f || (a >= 0x1p-40f && a <= 0x1p40f);
}

/* sp * n for a unit n computed in float can exceed sp by about an ulp (n's norm is 1 only
 * to rounding). Where it does, the speed is lowered by steps of 2^-23 until the command
 * keeps |v| <= sp exactly; the bits of every other command are unchanged. Outside the
 * range of the exact test the speed is lowered by 2^-20 once, which bounds |v| below sp
 * whatever the rounding (|n|^2 <= 1 + 2^-21 here). */
static void speed_limit(float sp, float nx, float ny, float vel_mps[2]) {
  float vx = sp * nx, vy = sp * ny;
  if (exact_range(sp) && exact_range(vx) && exact_range(vy)) {
    float s = sp;
    uint32_t k;
    for (k = 0; k < 16u && !speed_within(vx, vy, sp); ++k) {
      s *= 1.0f - 0x1p-23f;
      vx = s * nx;
      vy = s * ny;
    }
    if (k == 16u) {
      vx = 0.0f;
      vy = 0.0f;
    }
  } else {
    const float s = sp * (1.0f - 0x1p-20f);
    vx = s * nx;
    vy = s * ny;
  }
  vel_mps[0] = vx;
  vel_mps[1] = vy;
}

int uavjam_actions_decode(const uavjam_actions_t *set, uint32_t action, const float heading_unit[2],
                          float vel_mps[2], float new_heading_unit[2]) {
  float hx, hy, n2, nx, ny, sp;
  uint32_t s, k;
  if (!set || !heading_unit || !vel_mps || !new_heading_unit) return UAVJAM_EINVAL;
  if (action >= uavjam_actions_count(set)) return UAVJAM_ERANGE;
  hx = heading_unit[0];
  hy = heading_unit[1];
  if (!uavjam_isfinitef(hx) || !uavjam_isfinitef(hy)) return UAVJAM_ENONFINITE;
  n2 = hx * hx + hy * hy;
  if (!(n2 > 0.0f)) {
    hx = 1.0f;
    hy = 0.0f;
  } else if (n2 != 1.0f) { /* always renormalise: keeps |v| <= vmax and the heading unit */
    float inv = 1.0f / uavjam_sqrtf(n2);
    hx *= inv;
    hy *= inv;
  }
  if (action == UAVJAM_ACTION_HOVER) {
    vel_mps[0] = 0.0f;
    vel_mps[1] = 0.0f;
    new_heading_unit[0] = hx;
    new_heading_unit[1] = hy;
    return UAVJAM_OK;
  }
  s = (action - 1u) / set->n_headings;
  k = (action - 1u) % set->n_headings;
  nx = hx * set->offset_cos[k] - hy * set->offset_sin[k];
  ny = hx * set->offset_sin[k] + hy * set->offset_cos[k];
  sp = set->speed_mps[s];
  new_heading_unit[0] = nx;
  new_heading_unit[1] = ny;
  speed_limit(sp, nx, ny, vel_mps);
  return UAVJAM_OK;
}

int uavjam_actions_encode(const uavjam_actions_t *set, uint32_t speed_level, uint32_t heading_k,
                          uint32_t *action) {
  if (!set || !action) return UAVJAM_EINVAL;
  if (speed_level >= set->n_speeds || heading_k >= set->n_headings) return UAVJAM_ERANGE;
  *action = 1u + speed_level * set->n_headings + heading_k;
  return UAVJAM_OK;
}

int uavjam_actions_split(const uavjam_actions_t *set, uint32_t action, uint32_t *speed_level,
                         uint32_t *heading_k) {
  if (!set || !speed_level || !heading_k || action == UAVJAM_ACTION_HOVER) return UAVJAM_EINVAL;
  if (action >= uavjam_actions_count(set)) return UAVJAM_ERANGE;
  *speed_level = (action - 1u) / set->n_headings;
  *heading_k = (action - 1u) % set->n_headings;
  return UAVJAM_OK;
}
