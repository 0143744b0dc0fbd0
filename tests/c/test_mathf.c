/* test_mathf.c: the deterministic float32 elementary functions of mathf.h.
 *
 * Each function is swept densely over the domain its header states and compared
 * with a libm double reference evaluated at the same float input, asserting the
 * accuracy the header states: sqrtf correctly rounded; log2f 2e-7 relative
 * (absolute where |log2 x| < 1); exp2f 3e-7 relative on [-126, 127]; powf exact
 * fast paths and the exp2(y log2 x) path within the error those bounds imply;
 * sincosf 2e-7 absolute on |x| <= 2 pi; atan2f 3e-7 absolute, range (-pi, pi].
 * Edge cases: 0, -0, negative, NaN, +-Inf, subnormals, FLT_MAX, domain limits,
 * atan2 axes/quadrants and atan2(0, 0) = 0. Determinism: same input, same bits.
 */
#include <float.h>

#ifndef FLT_TRUE_MIN /* C11; the smallest subnormal */
#define FLT_TRUE_MIN 0x1p-149f
#endif

#include "test_util.h"

static float f_of_bits(uint32_t u) {
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

static uint32_t bits_of_f(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}

#define BITS_ONE 0x3f800000u       /* 1.0f */
#define BITS_INF 0x7f800000u       /* +Inf */
#define BITS_MAXF 0x7f7fffffu      /* FLT_MAX */
#define BITS_SIGN 0x80000000u


/* ---------------------------------------------------------------- sqrtf */

static void test_sqrtf_correctly_rounded(void **state) {
  /* Every 257th positive finite float, subnormals included: IEEE sqrt is
   * correctly rounded, and so is sqrt in double rounded to float. */
  long n = 0;
  for (uint32_t u = 1; u < BITS_INF; u += 257u) {
    float x = f_of_bits(u);
    float want = (float)sqrt((double)x);
    float got = uavjam_sqrtf(x);
    if (bits_of_f(got) != bits_of_f(want))
      fail_msg("uavjam_sqrtf(%a) = %a, want %a", (double)x, (double)got, (double)want);
    n++;
  }
  assert_true(n > 8000000);
  assert_true(uavjam_sqrtf(4.0f) == 2.0f);
  assert_true(uavjam_sqrtf(1.0f) == 1.0f);
  assert_true(uavjam_sqrtf(2500.0f) == 50.0f);
  assert_true(uavjam_sqrtf(FLT_TRUE_MIN) == (float)sqrt((double)FLT_TRUE_MIN));
  assert_true(uavjam_sqrtf(FLT_MAX) == (float)sqrt((double)FLT_MAX));
}

static void test_sqrtf_edges(void **state) {
  assert_true(uavjam_sqrtf(0.0f) == 0.0f);
  assert_true(uavjam_sqrtf(-0.0f) == 0.0f);
  assert_true(uavjam_sqrtf(-1.0f) == 0.0f);
  assert_true(uavjam_sqrtf(-FLT_TRUE_MIN) == 0.0f);
  assert_true(uavjam_sqrtf(-FLT_MAX) == 0.0f);
  assert_true(uavjam_sqrtf(-INFINITY) == 0.0f);
  assert_true(uavjam_sqrtf(NAN) == 0.0f);
  assert_true(uavjam_sqrtf(-NAN) == 0.0f);
  /* IEEE sqrt(+Inf) = +Inf (x >= 0 is in the domain). */
  float inf = uavjam_sqrtf(INFINITY);
  assert_true(isinf(inf) && inf > 0.0f);
}

/* ---------------------------------------------------------------- log2f */

/* Header: relative 2e-7 away from 1, absolute 2e-7 near 1, i.e. the error is at
 * most 2e-7 * max(|log2 x|, 1). */
static double log2_err_ratio(float x, double *ref_out, double *got_out) {
  double ref = log2((double)x);
  double got = (double)uavjam_log2f(x);
  double tol = 2e-7 * fmax(fabs(ref), 1.0);
  *ref_out = ref;
  *got_out = got;
  return fabs(got - ref) / tol;
}

static void check_log2_range(uint32_t lo, uint32_t hi, uint32_t stride, double *worst) {
  for (uint32_t u = lo; u < hi; u += stride) {
    float x = f_of_bits(u);
    double ref, got;
    double r = log2_err_ratio(x, &ref, &got);
    if (!(r <= 1.0))
      fail_msg("uavjam_log2f(%a = %.9g) = %.9g, log2 = %.9g, err %.3g x allowed", (double)x,
               (double)x, got, ref, r);
    if (r > *worst) *worst = r;
  }
}

static void test_log2f_accuracy(void **state) {
  double worst = 0.0;
  /* All positive finite floats, subnormals included, coarse stride. */
  check_log2_range(1u, BITS_INF, 509u, &worst);
  /* Dense around 1: [0.5, 2). */
  check_log2_range(0x3f000000u, 0x40000000u, 5u, &worst);
  /* Every float within 2^16 ulps of 1 on both sides. */
  check_log2_range(BITS_ONE - 65536u, BITS_ONE + 65536u, 1u, &worst);
  /* All subnormals, stride 31. */
  check_log2_range(1u, 0x00800000u, 31u, &worst);
  print_message("log2f: worst error %.3f of allowed\n", worst);
  /* Landmarks. */
  assert_close(uavjam_log2f(1.0f), 0.0, 2e-7);
  assert_close(uavjam_log2f(2.0f), 1.0, 2e-7);
  assert_close(uavjam_log2f(0.5f), -1.0, 2e-7);
  assert_rclose(uavjam_log2f(FLT_TRUE_MIN), -149.0, 2e-7, 0.0);
  assert_rclose(uavjam_log2f(FLT_MIN), -126.0, 2e-7, 0.0);
  assert_rclose(uavjam_log2f(FLT_MAX), log2((double)FLT_MAX), 2e-7, 0.0);
  assert_rclose(uavjam_log2f(4.5f), log2(4.5), 2e-7, 0.0);
}

static void test_log2f_edges(void **state) {
  assert_true(uavjam_log2f(0.0f) == -128.0f);
  assert_true(uavjam_log2f(-0.0f) == -128.0f);
  assert_true(uavjam_log2f(-1.0f) == -128.0f);
  assert_true(uavjam_log2f(-FLT_TRUE_MIN) == -128.0f);
  assert_true(uavjam_log2f(-INFINITY) == -128.0f);
  assert_true(uavjam_log2f(NAN) == -128.0f);
  assert_true(uavjam_log2f(-NAN) == -128.0f);
  assert_true(uavjam_log2f(INFINITY) == 128.0f);
}

/* ---------------------------------------------------------------- exp2f */

static void check_exp2(float x, double *worst) {
  double ref = exp2((double)x);
  double got = (double)uavjam_exp2f(x);
  double r = fabs(got - ref) / (3e-7 * ref);
  if (!(r <= 1.0))
    fail_msg("uavjam_exp2f(%a = %.9g) = %.9g, exp2 = %.9g, rel err %.3g", (double)x, (double)x,
             got, ref, fabs(got - ref) / ref);
  if (r > *worst) *worst = r;
}

static void test_exp2f_accuracy(void **state) {
  double worst = 0.0;
  const long n = 4000000;
  for (long i = 0; i <= n; i++) {
    float x = (float)(-126.0 + 253.0 * (double)i / (double)n);
    if (x < -126.0f) x = -126.0f;
    if (x > 127.0f) x = 127.0f;
    check_exp2(x, &worst);
  }
  /* Small |x| by bit pattern (2^x close to 1), both signs, subnormals included. */
  for (uint32_t u = 0; u < 0x3a800000u; u += 4099u) {
    check_exp2(f_of_bits(u), &worst);
    check_exp2(f_of_bits(u | BITS_SIGN), &worst);
  }
  /* Integers and half-integers over the whole domain. */
  for (int k = -252; k <= 254; k++) check_exp2((float)k * 0.5f, &worst);
  check_exp2(-126.0f, &worst);
  check_exp2(127.0f, &worst);
  check_exp2(nextafterf(-126.0f, 0.0f), &worst);
  check_exp2(nextafterf(127.0f, 0.0f), &worst);
  print_message("exp2f: worst error %.3f of allowed\n", worst);
  assert_rclose(uavjam_exp2f(0.0f), 1.0, 3e-7, 0.0);
  assert_rclose(uavjam_exp2f(1.0f), 2.0, 3e-7, 0.0);
  assert_rclose(uavjam_exp2f(-1.0f), 0.5, 3e-7, 0.0);
}

static void test_exp2f_edges(void **state) {
  assert_true(uavjam_exp2f(nextafterf(-126.0f, -200.0f)) == 0.0f);
  assert_true(uavjam_exp2f(-126.5f) == 0.0f);
  assert_true(uavjam_exp2f(-149.0f) == 0.0f);
  assert_true(uavjam_exp2f(-1000.0f) == 0.0f);
  assert_true(uavjam_exp2f(-FLT_MAX) == 0.0f);
  assert_true(uavjam_exp2f(-INFINITY) == 0.0f);
  assert_true(uavjam_exp2f(NAN) == 0.0f);
  assert_true(uavjam_exp2f(-NAN) == 0.0f);
  assert_true(uavjam_exp2f(nextafterf(127.0f, 200.0f)) == FLT_MAX);
  assert_true(uavjam_exp2f(127.5f) == FLT_MAX);
  assert_true(uavjam_exp2f(128.0f) == FLT_MAX);
  assert_true(uavjam_exp2f(1000.0f) == FLT_MAX);
  assert_true(uavjam_exp2f(FLT_MAX) == FLT_MAX);
  assert_true(uavjam_exp2f(INFINITY) == FLT_MAX);
}

/* ---------------------------------------------------------------- powf */

/* Error bound implied by the header for the general path exp2(y * log2(x)):
 * exp2 contributes 3e-7 relative; an absolute error e in the exponent gives
 * ln2 * e relative, with e from log2 (|y| * 2e-7 * max(|log2 x|, 1)) and from
 * rounding the product y * log2(x) (2^-24 relative each for y*L and the input
 * y, rounded up). */
static double pow_general_rtol(double x, double y) {
  double l = log2(x);
  double e = fabs(y) * 2e-7 * fmax(fabs(l), 1.0) + 1.2e-7 * fabs(y * l);
  return 3.5e-7 + 0.7 * e;
}

static void test_powf_general(void **state) {
  static const float ys[] = {0.3f, -0.7f, 1.25f, -1.25f, 1.75f, -1.75f, 3.0f, -3.0f,
                             0.1f, 2.5f,  -2.5f, 1.0f / 3.0f, 2.0f / 3.0f, 0.57142857f, 4.0f};
  double worst = 0.0;
  long n = 0;
  for (size_t j = 0; j < sizeof ys / sizeof ys[0]; j++) {
    float y = ys[j];
    for (uint32_t u = 0x2edbe6ffu /* 1e-10 */; u < 0x501502f9u /* 1e10 */; u += 20011u) {
      float x = f_of_bits(u);
      double ref = pow((double)x, (double)y);
      if (!(fabs((double)y * log2((double)x)) <= 120.0)) continue;
      double got = (double)uavjam_powf(x, y);
      double tol = pow_general_rtol((double)x, (double)y);
      double r = fabs(got - ref) / (tol * ref);
      if (!(r <= 1.0))
        fail_msg("uavjam_powf(%.9g, %.9g) = %.9g, pow = %.9g, rel err %.3g > %.3g", (double)x,
                 (double)y, got, ref, fabs(got - ref) / ref, tol);
      if (r > worst) worst = r;
      n++;
    }
  }
  assert_true(n > 100000);
  print_message("powf general path: worst error %.3f of allowed\n", worst);
  /* The channel's own cases: (d^2 + h^2)^(-(alpha+1)/2) for alpha = 2.5 */
  assert_rclose(uavjam_powf(2600.0f, -1.75f), pow(2600.0, -1.75), pow_general_rtol(2600, 1.75),
                0.0);
}

/* y in {0, 1, -1, 2, 0.5}: a single correctly rounded operation (or none), so the
 * result is the correctly rounded exact value, bit for bit. y in {-2, -0.5, 1.5,
 * -1.5}: at most three rounded operations, within 2.5e-7 relative (tighter than
 * the general path allows for large |y log2 x|). */
static float pow_exact_ref(float x, float y) {
  double xd = (double)x;
  /* Each is exact or a single rounding in double, then one rounding to float:
   * correctly rounded (double has more than 2 * 24 + 2 bits). */
  if (y == 0.0f) return 1.0f;
  if (y == 1.0f) return x;
  if (y == -1.0f) return (float)(1.0 / xd);
  if (y == 2.0f) return (float)(xd * xd);
  return (float)sqrt(xd); /* y == 0.5 */
}

static void test_powf_fast_paths(void **state) {
  static const float exact_y[] = {0.0f, 1.0f, -1.0f, 2.0f, 0.5f};
  static const float near_y[] = {-2.0f, -0.5f, 1.5f, -1.5f};
  long n = 0;
  /* x over [2^-60, 2^60): every result is a normal float. */
  for (uint32_t u = 0x21800000u; u < 0x5d800000u; u += 1009u) {
    float x = f_of_bits(u);
    for (size_t j = 0; j < sizeof exact_y / sizeof exact_y[0]; j++) {
      float want = pow_exact_ref(x, exact_y[j]);
      float got = uavjam_powf(x, exact_y[j]);
      if (bits_of_f(got) != bits_of_f(want))
        fail_msg("uavjam_powf(%a, %g) = %a, exact %a", (double)x, (double)exact_y[j], (double)got,
                 (double)want);
    }
    for (size_t j = 0; j < sizeof near_y / sizeof near_y[0]; j++) {
      double ref = pow((double)x, (double)near_y[j]);
      double got = (double)uavjam_powf(x, near_y[j]);
      if (!(fabs(got - ref) <= 2.5e-7 * ref))
        fail_msg("uavjam_powf(%a, %g) = %.9g, pow = %.9g, rel err %.3g > 2.5e-7", (double)x,
                 (double)near_y[j], got, ref, fabs(got - ref) / ref);
    }
    n++;
  }
  assert_true(n > 900000);
  /* y = 0 and y = 1 over the whole positive range, subnormals and FLT_MAX included. */
  for (uint32_t u = 1; u < BITS_INF; u += 65537u) {
    float x = f_of_bits(u);
    if (uavjam_powf(x, 0.0f) != 1.0f) fail_msg("uavjam_powf(%a, 0) != 1", (double)x);
    if (bits_of_f(uavjam_powf(x, 1.0f)) != u) fail_msg("uavjam_powf(%a, 1) != x", (double)x);
  }
  assert_true(uavjam_powf(FLT_MAX, 1.0f) == FLT_MAX);
  assert_true(uavjam_powf(FLT_TRUE_MIN, 1.0f) == FLT_TRUE_MIN);
  assert_true(uavjam_powf(FLT_TRUE_MIN, 0.0f) == 1.0f);
  assert_true(uavjam_powf(3.0f, 2.0f) == 9.0f);
  assert_true(uavjam_powf(9.0f, 0.5f) == 3.0f);
  assert_true(uavjam_powf(4.0f, -1.0f) == 0.25f);
  assert_true(uavjam_powf(4.0f, -2.0f) == 0.0625f);
  assert_true(uavjam_powf(16.0f, -0.5f) == 0.25f);
  assert_true(uavjam_powf(4.0f, 1.5f) == 8.0f);
  assert_true(uavjam_powf(4.0f, -1.5f) == 0.125f);
  assert_true(uavjam_powf(2500.0f, 1.5f) == 125000.0f);
}

static void test_powf_nonpositive_base(void **state) {
  /* "returns 0 for x <= 0", whatever y (fast path or not). */
  static const float ys[] = {0.0f, 1.0f, -1.0f, 2.0f, -2.0f, 0.5f, -0.5f, 1.5f, -1.5f, 1.25f, 3.0f};
  static const float xs[] = {0.0f, -0.0f, -1.0f, -2.0f, -FLT_TRUE_MIN, -FLT_MAX, -INFINITY};
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
    for (size_t j = 0; j < sizeof ys / sizeof ys[0]; j++) {
      float got = uavjam_powf(xs[i], ys[j]);
      if (got != 0.0f)
        fail_msg("uavjam_powf(%g, %g) = %g, want 0 (x <= 0)", (double)xs[i], (double)ys[j],
                 (double)got);
    }
}

/* ---------------------------------------------------------------- sincosf */

static void check_sincos(float x, double tol, double *worst) {
  float s = 7.0f, c = 7.0f;
  uavjam_sincosf(x, &s, &c);
  double rs = sin((double)x), rc = cos((double)x);
  double es = fabs((double)s - rs), ec = fabs((double)c - rc);
  if (!(es <= tol) || !(ec <= tol))
    fail_msg("uavjam_sincosf(%.9g) = (%.9g, %.9g), libm (%.9g, %.9g), err (%.3g, %.3g) > %.3g",
             (double)x, (double)s, (double)c, rs, rc, es, ec, tol);
  if (es / tol > *worst) *worst = es / tol;
  if (ec / tol > *worst) *worst = ec / tol;
}

static void test_sincosf_accuracy(void **state) {
  const double two_pi = 6.283185307179586;
  double worst = 0.0;
  const long n = 4000000;
  for (long i = 0; i <= n; i++) {
    float x = (float)(-two_pi + 2.0 * two_pi * (double)i / (double)n);
    if (fabs((double)x) > two_pi) continue;
    check_sincos(x, 2e-7, &worst);
  }
  /* Dense neighbourhoods of the multiples of pi/4 (where reductions switch). */
  for (int m = -8; m <= 8; m++) {
    float c0 = (float)(m * 0.7853981633974483);
    for (int k = -20000; k <= 20000; k++) {
      float x = c0 + (float)k * 1e-7f;
      if (fabs((double)x) <= two_pi) check_sincos(x, 2e-7, &worst);
    }
  }
  /* Tiny arguments, subnormals included. */
  for (uint32_t u = 0; u < 0x3c000000u; u += 65599u) {
    check_sincos(f_of_bits(u), 2e-7, &worst);
    check_sincos(f_of_bits(u | BITS_SIGN), 2e-7, &worst);
  }
  print_message("sincosf |x| <= 2pi: worst error %.3f of allowed\n", worst);
}

static void test_sincosf_large_arguments(void **state) {
  /* |x| <= 1e4 is in the domain, with no accuracy stated beyond 2 pi: a loose
   * sanity bound (range reduction must happen, the results must not be garbage). */
  double worst = 0.0;
  for (long i = 0; i <= 200000; i++) {
    float x = (float)(-1e4 + 2e4 * (double)i / 200000.0);
    check_sincos(x, 1e-2, &worst);
  }
  check_sincos(1e4f, 1e-2, &worst);
  check_sincos(-1e4f, 1e-2, &worst);
  print_message("sincosf |x| <= 1e4: worst error %.3g of the loose 1e-2\n", worst * 1e-2);
}

static void test_sincosf_null_outputs(void **state) {
  static const float xs[] = {0.0f, 0.3f, -1.0f, 2.5f, 4.0f, -6.0f, 100.0f};
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
    float s_both = 0.0f, c_both = 0.0f, s_only = 5.0f, c_only = 5.0f;
    uavjam_sincosf(xs[i], &s_both, &c_both);
    uavjam_sincosf(xs[i], &s_only, NULL);
    uavjam_sincosf(xs[i], NULL, &c_only);
    uavjam_sincosf(xs[i], NULL, NULL); /* must not crash */
    assert_true(bits_of_f(s_only) == bits_of_f(s_both));
    assert_true(bits_of_f(c_only) == bits_of_f(c_both));
    assert_close(s_only, sin((double)xs[i]), fabs((double)xs[i]) <= 6.3 ? 2e-7 : 1e-2);
    assert_close(c_only, cos((double)xs[i]), fabs((double)xs[i]) <= 6.3 ? 2e-7 : 1e-2);
  }
  float s = 9.0f, c = 9.0f;
  uavjam_sincosf(0.0f, &s, &c);
  assert_close(s, 0.0, 2e-7);
  assert_close(c, 1.0, 2e-7);
}

/* ---------------------------------------------------------------- atan2f */

static void check_atan2(float y, float x, double *worst) {
  double ref = atan2((double)y, (double)x);
  float gotf = uavjam_atan2f(y, x);
  double got = (double)gotf;
  double e = fabs(got - ref);
  if (!(e <= 3e-7))
    fail_msg("uavjam_atan2f(%a, %a) = %.9g, atan2 = %.9g, err %.3g > 3e-7", (double)y, (double)x,
             got, ref, e);
  /* (-pi, pi] as far as float rounding allows: never beyond the float nearest pi. */
  if (!(gotf >= -UAVJAM_PI_F && gotf <= UAVJAM_PI_F))
    fail_msg("uavjam_atan2f(%a, %a) = %.9g outside [-pi_f, pi_f]", (double)y, (double)x, got);
  if (e / 3e-7 > *worst) *worst = e / 3e-7;
}

static void test_atan2f_accuracy(void **state) {
  static const double radii[] = {1e-30, 1e-3, 1.0, 50.0, 1e3, 1e30};
  double worst = 0.0;
  const long n = 400000;
  for (size_t j = 0; j < sizeof radii / sizeof radii[0]; j++) {
    for (long i = 0; i < n; i++) {
      double th = -3.141592653589793 + 6.283185307179586 * ((double)i + 0.5) / (double)n;
      check_atan2((float)(radii[j] * sin(th)), (float)(radii[j] * cos(th)), &worst);
    }
  }
  /* Random signs and magnitudes 2^-140 .. 2^127, so ratios span the whole range. */
  for (long i = 0; i < 1000000; i++) {
    double my = ldexp(1.0 + rng_unit(), (int)(rng_u32() % 267u) - 140);
    double mx = ldexp(1.0 + rng_unit(), (int)(rng_u32() % 267u) - 140);
    float y = (float)((rng_u32() & 1u) ? -my : my);
    float x = (float)((rng_u32() & 1u) ? -mx : mx);
    check_atan2(y, x, &worst);
  }
  /* Extremes. */
  check_atan2(FLT_TRUE_MIN, FLT_TRUE_MIN, &worst);
  check_atan2(-FLT_TRUE_MIN, -FLT_TRUE_MIN, &worst);
  check_atan2(FLT_TRUE_MIN, 1.0f, &worst);
  check_atan2(1.0f, FLT_TRUE_MIN, &worst);
  check_atan2(-FLT_TRUE_MIN, -1.0f, &worst);
  check_atan2(FLT_MAX, FLT_MAX, &worst);
  check_atan2(-FLT_MAX, FLT_MAX, &worst);
  check_atan2(FLT_MAX, -FLT_MAX, &worst);
  check_atan2(FLT_MAX, 1.0f, &worst);
  check_atan2(1.0f, FLT_MAX, &worst);
  check_atan2(FLT_MAX, FLT_TRUE_MIN, &worst);
  check_atan2(FLT_TRUE_MIN, -FLT_MAX, &worst);
  print_message("atan2f: worst error %.3f of allowed\n", worst);
}

static void test_atan2f_axes_and_quadrants(void **state) {
  const double pi = 3.141592653589793;
  /* Axes. */
  assert_close(uavjam_atan2f(0.0f, 1.0f), 0.0, 3e-7);
  assert_close(uavjam_atan2f(0.0f, 2.5f), 0.0, 3e-7);
  assert_close(uavjam_atan2f(1.0f, 0.0f), pi / 2, 3e-7);
  assert_close(uavjam_atan2f(3.0f, 0.0f), pi / 2, 3e-7);
  assert_close(uavjam_atan2f(-1.0f, 0.0f), -pi / 2, 3e-7);
  assert_close(uavjam_atan2f(0.0f, -1.0f), pi, 3e-7);
  assert_close(uavjam_atan2f(0.0f, -7.0f), pi, 3e-7);
  /* The negative x axis with y = -0 is still +pi: the range is (-pi, pi]. */
  assert_close(uavjam_atan2f(-0.0f, -1.0f), pi, 3e-7);
  /* Quadrants. */
  assert_close(uavjam_atan2f(1.0f, 1.0f), pi / 4, 3e-7);
  assert_close(uavjam_atan2f(1.0f, -1.0f), 3 * pi / 4, 3e-7);
  assert_close(uavjam_atan2f(-1.0f, -1.0f), -3 * pi / 4, 3e-7);
  assert_close(uavjam_atan2f(-1.0f, 1.0f), -pi / 4, 3e-7);
  assert_close(uavjam_atan2f(2.0f, 1.0f), atan2(2.0, 1.0), 3e-7);
  assert_close(uavjam_atan2f(2.0f, -1.0f), atan2(2.0, -1.0), 3e-7);
  assert_close(uavjam_atan2f(-2.0f, -1.0f), atan2(-2.0, -1.0), 3e-7);
  assert_close(uavjam_atan2f(-2.0f, 1.0f), atan2(-2.0, 1.0), 3e-7);
  /* Just either side of the negative x axis. */
  assert_true(uavjam_atan2f(1e-6f, -1.0f) > 3.0f);
  assert_true(uavjam_atan2f(-1e-6f, -1.0f) < -3.0f);
}

static void test_atan2f_origin(void **state) {
  /* atan2(0, 0) = 0, for either sign of either zero. */
  assert_true(uavjam_atan2f(0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_atan2f(-0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_atan2f(0.0f, -0.0f) == 0.0f);
  assert_true(uavjam_atan2f(-0.0f, -0.0f) == 0.0f);
}

/* ---------------------------------------------------------------- isfinitef */

static void test_isfinitef(void **state) {
  assert_int_equal(uavjam_isfinitef(0.0f), 1);
  assert_int_equal(uavjam_isfinitef(-0.0f), 1);
  assert_int_equal(uavjam_isfinitef(1.0f), 1);
  assert_int_equal(uavjam_isfinitef(FLT_TRUE_MIN), 1);
  assert_int_equal(uavjam_isfinitef(FLT_MIN), 1);
  assert_int_equal(uavjam_isfinitef(FLT_MAX), 1);
  assert_int_equal(uavjam_isfinitef(-FLT_MAX), 1);
  assert_int_equal(uavjam_isfinitef(INFINITY), 0);
  assert_int_equal(uavjam_isfinitef(-INFINITY), 0);
  assert_int_equal(uavjam_isfinitef(NAN), 0);
  assert_int_equal(uavjam_isfinitef(-NAN), 0);
  assert_int_equal(uavjam_isfinitef(f_of_bits(0x7f800001u)), 0); /* signalling NaN */
  assert_int_equal(uavjam_isfinitef(f_of_bits(0xffffffffu)), 0);
  /* Sweep of bit patterns, both signs, against the classification of math.h. */
  for (uint32_t u = 0; u < 0xffff0000u; u += 65521u) {
    float x = f_of_bits(u);
    if (uavjam_isfinitef(x) != (isfinite(x) ? 1 : 0)) fail_msg("uavjam_isfinitef(bits 0x%08x)", u);
  }
  /* Every exponent, a few mantissas. */
  for (uint32_t e = 0; e < 256u; e++) {
    for (uint32_t m = 0; m < 4u; m++) {
      uint32_t mant = m == 0 ? 0u : m == 1 ? 1u : m == 2 ? 0x400000u : 0x7fffffu;
      uint32_t u = (e << 23) | mant;
      int want = e == 255u ? 0 : 1;
      if (uavjam_isfinitef(f_of_bits(u)) != want) fail_msg("uavjam_isfinitef(bits 0x%08x)", u);
      if (uavjam_isfinitef(f_of_bits(u | BITS_SIGN)) != want)
        fail_msg("uavjam_isfinitef(bits 0x%08x)", u | BITS_SIGN);
    }
  }
}

/* ---------------------------------------------------------------- determinism */

#define DET_N 20000
static float det_in[DET_N];
static uint32_t det_a[DET_N][8];

static void eval_all(float x, float y, uint32_t out[8]) {
  float s, c;
  uavjam_sincosf(x, &s, &c);
  out[0] = bits_of_f(uavjam_sqrtf(fabsf(x)));
  out[1] = bits_of_f(uavjam_log2f(fabsf(x)));
  out[2] = bits_of_f(uavjam_exp2f(x * 0.01f));
  out[3] = bits_of_f(uavjam_powf(fabsf(x), y));
  out[4] = bits_of_f(s);
  out[5] = bits_of_f(c);
  out[6] = bits_of_f(uavjam_atan2f(y, x));
  out[7] = (uint32_t)uavjam_isfinitef(x);
}

static void test_determinism(void **state) {
  for (int i = 0; i < DET_N; i++) det_in[i] = (float)(-6.0 + 12.0 * rng_unit());
  for (int i = 0; i < DET_N; i++) eval_all(det_in[i], det_in[(i + 7) % DET_N], det_a[i]);
  /* Second pass in reverse order: no hidden state, same bits. */
  for (int i = DET_N - 1; i >= 0; i--) {
    uint32_t b[8];
    eval_all(det_in[i], det_in[(i + 7) % DET_N], b);
    if (memcmp(b, det_a[i], sizeof b) != 0) fail_msg("different bits for input %a", (double)det_in[i]);
  }
  /* Immediately repeated calls. */
  for (int i = 0; i < 1000; i++) {
    float x = det_in[i];
    assert_true(bits_of_f(uavjam_log2f(fabsf(x))) == bits_of_f(uavjam_log2f(fabsf(x))));
    assert_true(bits_of_f(uavjam_powf(fabsf(x), 1.25f)) == bits_of_f(uavjam_powf(fabsf(x), 1.25f)));
    assert_true(bits_of_f(uavjam_atan2f(x, 1.0f)) == bits_of_f(uavjam_atan2f(x, 1.0f)));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sqrtf_correctly_rounded),
      cmocka_unit_test(test_sqrtf_edges),
      cmocka_unit_test(test_log2f_accuracy),
      cmocka_unit_test(test_log2f_edges),
      cmocka_unit_test(test_exp2f_accuracy),
      cmocka_unit_test(test_exp2f_edges),
      cmocka_unit_test(test_powf_general),
      cmocka_unit_test(test_powf_fast_paths),
      cmocka_unit_test(test_powf_nonpositive_base),
      cmocka_unit_test(test_sincosf_accuracy),
      cmocka_unit_test(test_sincosf_large_arguments),
      cmocka_unit_test(test_sincosf_null_outputs),
      cmocka_unit_test(test_atan2f_accuracy),
      cmocka_unit_test(test_atan2f_axes_and_quadrants),
      cmocka_unit_test(test_atan2f_origin),
      cmocka_unit_test(test_isfinitef),
      cmocka_unit_test(test_determinism),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
