/* test_actions.c: the velocity set of actions.h (action index <-> velocity, heading).
 *
 * The DESIGN.md default set (3 m/s, 60 deg = pi/3 per step, 4 speeds x 9
 * headings = 37 actions); hover = zero velocity, heading kept; for every action
 * and many random headings: speed <= vmax, the new heading is a unit vector
 * turned by exactly offset_k (counter-clockwise positive) and never by more than
 * the turn limit, the velocity lies along the new heading at speed
 * (s+1)/n_speeds * vmax; the same limits for headings whose norm is slightly off. Encode/split round trips, symmetric offsets with 0 in
 * the middle for odd counts, n_headings == 1, and the documented error codes
 * with outputs left untouched. References are computed here in double.
 */
#include <float.h>

#include "test_util.h"

static const double PI = 3.141592653589793;


/* The offset of heading k from the header's formula, in double. */
static double ref_offset(double turn, uint32_t n_headings, uint32_t k) {
  if (n_headings == 1u) return 0.0;
  return -turn + (double)k * 2.0 * turn / (double)(n_headings - 1u);
}

static double wrap_pi(double a) {
  while (a > PI) a -= 2.0 * PI;
  while (a <= -PI) a += 2.0 * PI;
  return a;
}

static void init_ok(uavjam_actions_t *set, float vmax, float turn, uint32_t ns, uint32_t nh) {
  memset(set, 0, sizeof *set);
  int r = uavjam_actions_init(set, vmax, turn, ns, nh);
  if (r != UAVJAM_OK)
    fail_msg("actions_init(%g, %g, %u, %u) = %d", (double)vmax, (double)turn, ns, nh, r);
}

/* ---------------------------------------------------------------- the default set */

static void test_default_set(void **state) {
  uavjam_actions_t set;
  const float turn = UAVJAM_PI_F / 3.0f;
  init_ok(&set, 3.0f, turn, 4, 9);
  assert_int_equal(uavjam_actions_count(&set), 37);
  assert_int_equal(set.n_speeds, 4);
  assert_int_equal(set.n_headings, 9);
  assert_true(set.vmax_mps == 3.0f);
  assert_true(set.max_turn_rad == turn);
  for (uint32_t s = 0; s < 4; s++) assert_close(set.speed_mps[s], 0.75 * (double)(s + 1u), 1e-6);
  for (uint32_t k = 0; k < 9; k++) {
    double off = ref_offset(PI / 3.0, 9, k);
    assert_close(set.offset_rad[k], off, 1e-6);
    assert_close(set.offset_cos[k], cos((double)set.offset_rad[k]), 3e-7);
    assert_close(set.offset_sin[k], sin((double)set.offset_rad[k]), 3e-7);
  }
  assert_close(set.offset_rad[0], -PI / 3.0, 1e-6);
  assert_close(set.offset_rad[4], 0.0, 1e-6);
  assert_close(set.offset_rad[8], PI / 3.0, 1e-6);
  /* Concrete decodes from heading +x. */
  const float east[2] = {1.0f, 0.0f};
  float v[2], h[2];
  uint32_t a;
  assert_int_equal(uavjam_actions_encode(&set, 3, 4, &a), UAVJAM_OK); /* full speed, straight */
  assert_int_equal(a, 1u + 3u * 9u + 4u);
  assert_int_equal(uavjam_actions_decode(&set, a, east, v, h), UAVJAM_OK);
  assert_close(v[0], 3.0, 1e-6);
  assert_close(v[1], 0.0, 1e-6);
  assert_close(h[0], 1.0, 1e-6);
  assert_close(h[1], 0.0, 1e-6);
  /* action 1: slowest speed, hardest right turn (-60 deg). */
  assert_int_equal(uavjam_actions_decode(&set, 1, east, v, h), UAVJAM_OK);
  assert_close(v[0], 0.75 * cos(-PI / 3.0), 1e-6);
  assert_close(v[1], 0.75 * sin(-PI / 3.0), 1e-6);
  assert_close(h[0], cos(-PI / 3.0), 1e-6);
  assert_close(h[1], sin(-PI / 3.0), 1e-6);
  /* last action: full speed, hardest left turn (+60 deg), from heading +y. */
  const float north[2] = {0.0f, 1.0f};
  assert_int_equal(uavjam_actions_decode(&set, 36, north, v, h), UAVJAM_OK);
  assert_close(v[0], 3.0 * cos(PI / 2.0 + PI / 3.0), 1e-6);
  assert_close(v[1], 3.0 * sin(PI / 2.0 + PI / 3.0), 1e-6);
}

static void test_hover(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  for (int i = 0; i < 1000; i++) {
    double th = -PI + 2.0 * PI * rng_unit();
    const float hd[2] = {(float)cos(th), (float)sin(th)};
    float v[2] = {7.0f, 7.0f}, h[2] = {7.0f, 7.0f};
    assert_int_equal(uavjam_actions_decode(&set, UAVJAM_ACTION_HOVER, hd, v, h), UAVJAM_OK);
    assert_true(v[0] == 0.0f && v[1] == 0.0f);
    assert_close(h[0], hd[0], 1e-6);
    assert_close(h[1], hd[1], 1e-6);
  }
}

/* ---------------------------------------------------------------- kinematic limits */

/* Decode every action of *set for n_random headings and check the limits. */
static void check_all_actions(const uavjam_actions_t *set, int n_random) {
  const double vmax = (double)set->vmax_mps, turn = (double)set->max_turn_rad;
  const uint32_t count = uavjam_actions_count(set);
  assert_int_equal(count, 1u + set->n_speeds * set->n_headings);
  for (int i = 0; i < n_random; i++) {
    double th = -PI + 2.0 * PI * rng_unit();
    const float hd[2] = {(float)cos(th), (float)sin(th)};
    for (uint32_t a = 1; a < count; a++) {
      uint32_t s = 99, k = 99;
      assert_int_equal(uavjam_actions_split(set, a, &s, &k), UAVJAM_OK);
      float v[2], h[2];
      int r = uavjam_actions_decode(set, a, hd, v, h);
      if (r != UAVJAM_OK) fail_msg("decode(%u) = %d", a, r);
      double vx = (double)v[0], vy = (double)v[1], hx = (double)h[0], hy = (double)h[1];
      double speed = sqrt(vx * vx + vy * vy), hn = sqrt(hx * hx + hy * hy);
      double want_speed = (double)(s + 1u) / (double)set->n_speeds * vmax;
      double ang = atan2((double)hd[0] * hy - (double)hd[1] * hx,
                         (double)hd[0] * hx + (double)hd[1] * hy);
      double want_ang = ref_offset(turn, set->n_headings, k);
      double cross = vx * hy - vy * hx, dot = vx * hx + vy * hy;
      /* 1e-6 at the default 3 m/s: float rounding, scaled with vmax */
      if (!(speed <= vmax + 1e-6 * fmax(1.0, vmax / 3.0)))
        fail_msg("action %u heading %.6f: speed %.9g > vmax %.9g", a, th, speed, vmax);
      if (!(fabs(speed - want_speed) <= 1e-5 * vmax))
        fail_msg("action %u: speed %.9g, want %.9g", a, speed, want_speed);
      if (!(fabs(hn - 1.0) <= 1e-6))
        fail_msg("action %u heading %.6f: |new heading| = %.9g", a, th, hn);
      if (!(fabs(ang) <= turn + 1e-5))
        fail_msg("action %u heading %.6f: turned %.9g > limit %.9g", a, th, ang, turn);
      if (!(fabs(wrap_pi(ang - want_ang)) <= 1e-5))
        fail_msg("action %u (s %u, k %u) heading %.6f: turned %.9g, want offset %.9g", a, s, k, th,
                 ang, want_ang);
      if (!(fabs(cross) <= 2e-6 * fmax(speed, 1.0)) || !(dot > 0.0))
        fail_msg("action %u: velocity (%.9g, %.9g) not along heading (%.9g, %.9g)", a, vx, vy, hx,
                 hy);
    }
  }
}

static void test_limits_default_set(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  check_all_actions(&set, 2000);
}

static void test_limits_other_sets(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 5.0f, UAVJAM_PI_F / 2.0f, 3, 5);
  check_all_actions(&set, 300);
  init_ok(&set, 1.0f, UAVJAM_PI_F, 2, 16); /* turn limit pi is allowed */
  check_all_actions(&set, 300);
  init_ok(&set, 2.0f, 0.1f, 8, 2);
  check_all_actions(&set, 300);
  init_ok(&set, 3.0f, 1.0f, 1, 1);
  check_all_actions(&set, 300);
  init_ok(&set, 10.0f, 0.7f, UAVJAM_MAX_SPEEDS, UAVJAM_MAX_HEADINGS);
  assert_int_equal(uavjam_actions_count(&set), UAVJAM_MAX_ACTIONS);
  check_all_actions(&set, 100);
}

static void test_heading_normalised(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  const float unit[2] = {0.6f, 0.8f}, big[2] = {3.0f, 4.0f}, small[2] = {0.006f, 0.008f};
  const float zero[2] = {0.0f, 0.0f}, east[2] = {1.0f, 0.0f};
  for (uint32_t a = 1; a < 37; a++) {
    float v0[2], h0[2], v1[2], h1[2], v2[2], h2[2];
    assert_int_equal(uavjam_actions_decode(&set, a, unit, v0, h0), UAVJAM_OK);
    assert_int_equal(uavjam_actions_decode(&set, a, big, v1, h1), UAVJAM_OK);
    assert_int_equal(uavjam_actions_decode(&set, a, small, v2, h2), UAVJAM_OK);
    for (int i = 0; i < 2; i++) {
      assert_close(v1[i], v0[i], 2e-6);
      assert_close(h1[i], h0[i], 1e-6);
      assert_close(v2[i], v0[i], 2e-6);
      assert_close(h2[i], h0[i], 1e-6);
    }
    /* Zero heading: (1, 0) is used. */
    assert_int_equal(uavjam_actions_decode(&set, a, zero, v1, h1), UAVJAM_OK);
    assert_int_equal(uavjam_actions_decode(&set, a, east, v0, h0), UAVJAM_OK);
    for (int i = 0; i < 2; i++) {
      assert_close(v1[i], v0[i], 1e-6);
      assert_close(h1[i], h0[i], 1e-6);
    }
  }
}

static void test_limits_nearly_unit_headings(void **state) {
  /* A heading whose norm is slightly off (a sensor's float heading, a filtered
   * estimate) is still "normalised here": the new heading is a unit vector and
   * the commanded speed stays within vmax. */
  static const double scales[] = {1.0 - 9e-5, 1.0 - 5e-5, 1.0 - 1e-5, 1.0 + 1e-5, 1.0 + 5e-5,
                                  1.0 + 9e-5, 1.0 + 1e-3, 0.5, 2.0};
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  for (size_t j = 0; j < sizeof scales / sizeof scales[0]; j++)
    for (int i = 0; i < 50; i++) {
      double th = -PI + 2.0 * PI * rng_unit();
      const float hd[2] = {(float)(scales[j] * cos(th)), (float)(scales[j] * sin(th))};
      for (uint32_t a = 1; a < 37; a++) {
        float v[2], h[2];
        assert_int_equal(uavjam_actions_decode(&set, a, hd, v, h), UAVJAM_OK);
        double speed = sqrt((double)v[0] * v[0] + (double)v[1] * v[1]);
        double hn = sqrt((double)h[0] * h[0] + (double)h[1] * h[1]);
        if (!(speed <= 3.0 + 1e-6) || !(fabs(hn - 1.0) <= 1e-6))
          fail_msg("heading norm %.6f, action %u: speed %.9g (vmax 3), |new heading| %.9g",
                   scales[j], a, speed, hn);
      }
    }
}

/* ---------------------------------------------------------------- encode / split */

static void test_encode_split_roundtrip(void **state) {
  static const uint32_t shapes[][2] = {{4, 9}, {1, 1}, {3, 5}, {8, 2}, {UAVJAM_MAX_SPEEDS, UAVJAM_MAX_HEADINGS}};
  for (size_t j = 0; j < sizeof shapes / sizeof shapes[0]; j++) {
    uavjam_actions_t set;
    const uint32_t ns = shapes[j][0], nh = shapes[j][1];
    init_ok(&set, 3.0f, 1.0f, ns, nh);
    const uint32_t count = uavjam_actions_count(&set);
    assert_int_equal(count, 1u + ns * nh);
    uint8_t seen[UAVJAM_MAX_ACTIONS];
    memset(seen, 0, sizeof seen);
    for (uint32_t s = 0; s < ns; s++)
      for (uint32_t k = 0; k < nh; k++) {
        uint32_t a = 0, s2 = 99, k2 = 99;
        assert_int_equal(uavjam_actions_encode(&set, s, k, &a), UAVJAM_OK);
        assert_int_equal(a, 1u + s * nh + k);
        assert_true(a >= 1u && a < count);
        assert_int_equal(seen[a], 0);
        seen[a] = 1;
        assert_int_equal(uavjam_actions_split(&set, a, &s2, &k2), UAVJAM_OK);
        assert_int_equal(s2, s);
        assert_int_equal(k2, k);
      }
    /* Every non-hover action is reached exactly once. */
    for (uint32_t a = 1; a < count; a++) assert_int_equal(seen[a], 1);
  }
}

static void test_encode_split_errors(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  uint32_t a = 0, s = 0, k = 0;
  assert_int_equal(uavjam_actions_encode(NULL, 0, 0, &a), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_encode(&set, 0, 0, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_encode(&set, 4, 0, &a), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_encode(&set, 0, 9, &a), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_encode(&set, 0xffffffffu, 0, &a), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_encode(&set, 0, 0xffffffffu, &a), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_split(NULL, 1, &s, &k), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_split(&set, 1, NULL, &k), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_split(&set, 1, &s, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_split(&set, UAVJAM_ACTION_HOVER, &s, &k), UAVJAM_EINVAL);
  assert_int_equal(uavjam_actions_split(&set, 37, &s, &k), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_split(&set, 1000, &s, &k), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_split(&set, 0xffffffffu, &s, &k), UAVJAM_ERANGE);
  assert_int_equal(uavjam_actions_count(NULL), 0);
}

/* ---------------------------------------------------------------- offsets */

static void test_offsets_symmetric(void **state) {
  static const float turns[] = {0.1f, UAVJAM_PI_F / 3.0f, UAVJAM_PI_F / 2.0f, 2.0f, UAVJAM_PI_F};
  static const uint32_t nhs[] = {2, 3, 4, 5, 8, 9, 15, UAVJAM_MAX_HEADINGS};
  for (size_t t = 0; t < sizeof turns / sizeof turns[0]; t++)
    for (size_t j = 0; j < sizeof nhs / sizeof nhs[0]; j++) {
      uavjam_actions_t set;
      const uint32_t n = nhs[j];
      init_ok(&set, 3.0f, turns[t], 2, n);
      assert_close(set.offset_rad[0], -(double)turns[t], 1e-6);
      assert_close(set.offset_rad[n - 1u], (double)turns[t], 1e-6);
      for (uint32_t k = 0; k < n; k++) {
        assert_close(set.offset_rad[k], ref_offset((double)turns[t], n, k), 1e-6);
        assert_close(set.offset_rad[k], -(double)set.offset_rad[n - 1u - k], 1e-6);
        assert_close(set.offset_cos[k], set.offset_cos[n - 1u - k], 5e-7);
        assert_close(set.offset_sin[k], -(double)set.offset_sin[n - 1u - k], 5e-7);
        if (k > 0) assert_true(set.offset_rad[k] > set.offset_rad[k - 1u]);
      }
      if (n % 2u == 1u) {
        uint32_t mid = (n - 1u) / 2u;
        assert_close(set.offset_rad[mid], 0.0, 1e-6);
        assert_close(set.offset_cos[mid], 1.0, 1e-7);
        assert_close(set.offset_sin[mid], 0.0, 1e-6);
      }
    }
}

static void test_single_heading(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 1);
  assert_int_equal(uavjam_actions_count(&set), 5);
  assert_true(set.offset_rad[0] == 0.0f);
  assert_close(set.offset_cos[0], 1.0, 1e-7);
  assert_close(set.offset_sin[0], 0.0, 1e-7);
  const float hd[2] = {0.6f, -0.8f};
  for (uint32_t a = 1; a < 5; a++) {
    float v[2], h[2];
    assert_int_equal(uavjam_actions_decode(&set, a, hd, v, h), UAVJAM_OK);
    assert_close(h[0], 0.6, 1e-6);
    assert_close(h[1], -0.8, 1e-6);
    assert_close(v[0], 0.6 * 0.75 * (double)a, 2e-6);
    assert_close(v[1], -0.8 * 0.75 * (double)a, 2e-6);
  }
}

/* ---------------------------------------------------------------- bad inputs */

static void expect_init_refused(float vmax, float turn, uint32_t ns, uint32_t nh, int code) {
  uavjam_actions_t set, before;
  memset(&set, 0x3C, sizeof set);
  memcpy(&before, &set, sizeof set);
  int r = uavjam_actions_init(&set, vmax, turn, ns, nh);
  if (r != code)
    fail_msg("actions_init(%g, %g, %u, %u) = %d, want %d", (double)vmax, (double)turn, ns, nh, r,
             code);
  assert_memory_equal(&set, &before, sizeof set);
}

static void test_init_errors(void **state) {
  const float t = UAVJAM_PI_F / 3.0f;
  assert_int_equal(uavjam_actions_init(NULL, 3.0f, t, 4, 9), UAVJAM_EINVAL);
  expect_init_refused(0.0f, t, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(-0.0f, t, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(-3.0f, t, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(NAN, t, 4, 9, UAVJAM_ENONFINITE);
  expect_init_refused(INFINITY, t, 4, 9, UAVJAM_ENONFINITE);
  expect_init_refused(3.0f, 0.0f, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(3.0f, -0.5f, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(3.0f, nextafterf(UAVJAM_PI_F, 4.0f), 4, 9, UAVJAM_EINVAL);
  expect_init_refused(3.0f, 3.5f, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(3.0f, 7.0f, 4, 9, UAVJAM_EINVAL);
  expect_init_refused(3.0f, NAN, 4, 9, UAVJAM_ENONFINITE);
  expect_init_refused(3.0f, t, 0, 9, UAVJAM_ERANGE);
  expect_init_refused(3.0f, t, UAVJAM_MAX_SPEEDS + 1u, 9, UAVJAM_ERANGE);
  expect_init_refused(3.0f, t, 4, 0, UAVJAM_ERANGE);
  expect_init_refused(3.0f, t, 4, UAVJAM_MAX_HEADINGS + 1u, UAVJAM_ERANGE);
  expect_init_refused(3.0f, t, 0xffffffffu, 9, UAVJAM_ERANGE);
  /* +Inf turn is both non-finite and outside (0, pi]: either code, nothing written. */
  uavjam_actions_t set, before;
  memset(&set, 0x3C, sizeof set);
  memcpy(&before, &set, sizeof set);
  int r = uavjam_actions_init(&set, 3.0f, INFINITY, 4, 9);
  assert_true(r == UAVJAM_EINVAL || r == UAVJAM_ENONFINITE);
  assert_memory_equal(&set, &before, sizeof set);
  /* Limits themselves are accepted. */
  assert_int_equal(uavjam_actions_init(&set, 3.0f, UAVJAM_PI_F, 1, 1), UAVJAM_OK);
  assert_int_equal(uavjam_actions_init(&set, FLT_MIN, 1e-6f, 1, 1), UAVJAM_OK);
  /* A failed re-init leaves a good set as it was. */
  init_ok(&set, 3.0f, t, 4, 9);
  memcpy(&before, &set, sizeof set);
  assert_int_equal(uavjam_actions_init(&set, -1.0f, t, 4, 9), UAVJAM_EINVAL);
  assert_memory_equal(&set, &before, sizeof set);
}

static void test_decode_errors_leave_outputs(void **state) {
  uavjam_actions_t set;
  init_ok(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9);
  const float hd[2] = {1.0f, 0.0f};
  const float bad_h[4][2] = {{NAN, 0.0f}, {0.0f, NAN}, {INFINITY, 0.0f}, {1.0f, -INFINITY}};
  float v[2] = {42.0f, -42.0f}, h[2] = {17.0f, -17.0f};
#define OUTPUTS_UNTOUCHED() \
  assert_true(v[0] == 42.0f && v[1] == -42.0f && h[0] == 17.0f && h[1] == -17.0f)
  assert_int_equal(uavjam_actions_decode(NULL, 1, hd, v, h), UAVJAM_EINVAL);
  OUTPUTS_UNTOUCHED();
  assert_int_equal(uavjam_actions_decode(&set, 1, NULL, v, h), UAVJAM_EINVAL);
  OUTPUTS_UNTOUCHED();
  assert_int_equal(uavjam_actions_decode(&set, 1, hd, NULL, h), UAVJAM_EINVAL);
  OUTPUTS_UNTOUCHED();
  assert_int_equal(uavjam_actions_decode(&set, 1, hd, v, NULL), UAVJAM_EINVAL);
  OUTPUTS_UNTOUCHED();
  assert_int_equal(uavjam_actions_decode(&set, 37, hd, v, h), UAVJAM_ERANGE);
  OUTPUTS_UNTOUCHED();
  assert_int_equal(uavjam_actions_decode(&set, 0xffffffffu, hd, v, h), UAVJAM_ERANGE);
  OUTPUTS_UNTOUCHED();
  for (int i = 0; i < 4; i++) {
    assert_int_equal(uavjam_actions_decode(&set, 5, bad_h[i], v, h), UAVJAM_ENONFINITE);
    OUTPUTS_UNTOUCHED();
    assert_int_equal(uavjam_actions_decode(&set, UAVJAM_ACTION_HOVER, bad_h[i], v, h),
                     UAVJAM_ENONFINITE);
    OUTPUTS_UNTOUCHED();
  }
#undef OUTPUTS_UNTOUCHED
  /* The set itself is not changed by decoding. */
  uavjam_actions_t before;
  memcpy(&before, &set, sizeof set);
  assert_int_equal(uavjam_actions_decode(&set, 5, hd, v, h), UAVJAM_OK);
  assert_memory_equal(&set, &before, sizeof set);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_set),
      cmocka_unit_test(test_hover),
      cmocka_unit_test(test_limits_default_set),
      cmocka_unit_test(test_limits_other_sets),
      cmocka_unit_test(test_heading_normalised),
      cmocka_unit_test(test_limits_nearly_unit_headings),
      cmocka_unit_test(test_encode_split_roundtrip),
      cmocka_unit_test(test_encode_split_errors),
      cmocka_unit_test(test_offsets_symmetric),
      cmocka_unit_test(test_single_heading),
      cmocka_unit_test(test_init_errors),
      cmocka_unit_test(test_decode_errors_leave_outputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
