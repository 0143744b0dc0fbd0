/*
 * CMocka tests of the integer forward pass (policy.h, kinds UAVJAM_MODEL_Q8 and
 * UAVJAM_MODEL_Q16) against a generated model and its golden vectors. Included by
 * test_policy_q8.c and test_policy_q16.c, which define:
 *   M0       the model (from a header in libuavjam/policies/, training/uavjam_rl/export.py)
 *   M0_KIND  its kind; QA its largest activation (127 or 32767)
 * and include the golden vectors (tests/data/golden_<name>.h: inputs and every
 * layer's integer outputs from the Python reference int_forward, and the float
 * (PyTorch) Q of each input). Both are regenerated together by `make export`.
 */
#include <limits.h>
#include <stdlib.h>

static uavjam_policy_scratch_t g_scratch;
static uavjam_layer_t g_hidden[UAVJAM_MAX_LAYERS];
static int32_t g_mult[UAVJAM_MAX_WIDTH];
static int8_t g_shift[UAVJAM_MAX_WIDTH];
static int32_t g_bias[UAVJAM_MAX_WIDTH];

static const int golden_widths[GOLDEN_N_HIDDEN] = {GOLDEN_H0, GOLDEN_H1, GOLDEN_H2};
static const int16_t *const golden_hidden[GOLDEN_N_HIDDEN] = {golden_h0, golden_h1, golden_h2};

static uint32_t base_hash(void) { return uavjam_features_hash(UAVJAM_LAYOUT_BASE); }

static int check(const uavjam_model_t *m) {
  return uavjam_model_check(m, base_hash(), uavjam_features_size(UAVJAM_LAYOUT_BASE),
                            GOLDEN_N_ACT);
}

/* sum_i |w[o][i]| of one row: the bound uavjam_model_check multiplies by QA. */
static int64_t row_abs_sum(const uavjam_layer_t *l, uint32_t o) {
  int64_t row = 0;
  for (uint32_t i = 0; i < l->n_in; ++i) row += abs(l->w_q8[o * l->n_in + i]);
  return row;
}

/* A mutable copy of the fixture model (its hidden layers in g_hidden). */
static uavjam_model_t copy_model(void) {
  uavjam_model_t m = M0;
  for (uint32_t i = 0; i < M0.n_hidden; ++i) g_hidden[i] = M0.hidden[i];
  m.hidden = g_hidden;
  return m;
}

/* ------------------------------------------------------------------ tests */

static void test_fixture_matches_layout(void **state) {
  (void)state;
  assert_int_equal(M0.kind, M0_KIND);
  assert_int_equal(M0.in_bits, M0_KIND == UAVJAM_MODEL_Q16 ? 16u : 8u);
  assert_int_equal(M0.n_inputs, GOLDEN_N_IN);
  assert_int_equal(M0.n_actions, GOLDEN_N_ACT);
  assert_int_equal(M0.n_hidden, GOLDEN_N_HIDDEN);
  assert_int_equal(M0.layout_hash, base_hash());
  assert_int_equal(check(&M0), UAVJAM_OK);
  /* the model/feature mismatch is refused */
  assert_int_equal(uavjam_model_check(&M0, base_hash() ^ 1u, GOLDEN_N_IN, GOLDEN_N_ACT),
                   UAVJAM_ELAYOUT);
  assert_int_equal(uavjam_model_check(&M0, base_hash(), GOLDEN_N_IN + 1, GOLDEN_N_ACT),
                   UAVJAM_ESHAPE);
  assert_int_equal(uavjam_model_check(&M0, base_hash(), GOLDEN_N_IN, GOLDEN_N_ACT - 1),
                   UAVJAM_ESHAPE);
}

static void test_golden_bit_exact(void **state) {
  (void)state;
  static int16_t q_in[GOLDEN_N_IN];
  static int16_t q_hidden[GOLDEN_H0 + GOLDEN_H1 + GOLDEN_H2];
  int32_t q_adv[GOLDEN_N_ACT], q_value;
  uavjam_policy_out_t out;
  for (int n = 0; n < GOLDEN_N; ++n) {
    const float *x = &golden_x[n * GOLDEN_N_IN];
    assert_int_equal(uavjam_policy_trace_q(&M0, x, &g_scratch, &out,
                                            q_in, q_hidden, q_adv, &q_value),
                     UAVJAM_OK);
    for (int j = 0; j < GOLDEN_N_IN; ++j) {
      if (q_in[j] != golden_q_in[n * GOLDEN_N_IN + j])
        fail_msg("vector %d input %d: C %d, golden %d", n, j, q_in[j],
                 golden_q_in[n * GOLDEN_N_IN + j]);
    }
    int off = 0;
    for (int k = 0; k < GOLDEN_N_HIDDEN; ++k) {
      const int w = golden_widths[k];
      for (int o = 0; o < w; ++o) {
        if (q_hidden[off + o] != golden_hidden[k][n * w + o])
          fail_msg("vector %d hidden layer %d unit %d: C %d, golden %d", n, k, o,
                   q_hidden[off + o], golden_hidden[k][n * w + o]);
      }
      off += w;
    }
    for (int a = 0; a < GOLDEN_N_ACT; ++a) {
      if (q_adv[a] != golden_adv[n * GOLDEN_N_ACT + a])
        fail_msg("vector %d advantage %d: C %d, golden %d", n, a, (int)q_adv[a],
                 (int)golden_adv[n * GOLDEN_N_ACT + a]);
    }
    assert_int_equal(q_value, golden_value[n]);
    assert_int_equal(out.action, golden_int_action[n]);
  }
}

static void test_forward_equals_trace(void **state) {
  (void)state;
  int32_t q_adv[GOLDEN_N_ACT], q_value;
  float adv[GOLDEN_N_ACT];
  uavjam_policy_out_t a, b;
  for (int n = 0; n < GOLDEN_N; ++n) {
    const float *x = &golden_x[n * GOLDEN_N_IN];
    assert_int_equal(uavjam_policy_forward(&M0, x, &g_scratch, &a, adv),
                     UAVJAM_OK);
    assert_int_equal(uavjam_policy_trace_q(&M0, x, &g_scratch, &b,
                                            NULL, NULL, q_adv, &q_value),
                     UAVJAM_OK);
    assert_int_equal(a.action, b.action);
    assert_true(a.q == b.q && a.value == b.value && a.adv_mean == b.adv_mean);
    assert_true(a.value == (float)q_value * M0.value_scale);
    for (int i = 0; i < GOLDEN_N_ACT; ++i) assert_true(adv[i] == (float)q_adv[i] * M0.adv_scale);
  }
}

/* The int path decides like the float model: the same action where the float
 * decision is clear (top-2 gap > GOLDEN_Q_TOL), and never an action worse than
 * GOLDEN_Q_TOL below the float best Q on the rollout states; the reported Q is
 * close to the float Q on average (mean |Q err| < GOLDEN_Q_TOL). */
static void test_action_matches_float(void **state) {
  (void)state;
  uavjam_policy_out_t out;
  int checked = 0, same = 0;
  double qerr = 0.0;
  for (int n = 0; n < GOLDEN_N_REAL; ++n) {
    const float *x = &golden_x[n * GOLDEN_N_IN];
    const float *qf = &golden_float_q[n * GOLDEN_N_ACT];
    const uint32_t fa = golden_float_action[n];
    assert_int_equal(uavjam_policy_forward(&M0, x, &g_scratch, &out,
                                           NULL),
                     UAVJAM_OK);
    if (golden_check_action[n]) {
      ++checked;
      assert_int_equal(out.action, fa);
    }
    same += out.action == fa;
    assert_true(qf[out.action] >= qf[fa] - (float)GOLDEN_Q_TOL);
    qerr += fabs((double)out.q - (double)qf[out.action]);
  }
  qerr /= GOLDEN_N_REAL;
  assert_true(checked >= 10);
  print_message("int == float greedy action on %d of %d golden rollout states (%d clear ones); "
                "mean |Q err| %.4g\n", same, GOLDEN_N_REAL, checked, qerr);
  assert_true(qerr < GOLDEN_Q_TOL);
}

static void test_malformed_refused(void **state) {
  (void)state;
  uavjam_model_t m;
  const uavjam_layer_t *h1 = &M0.hidden[1];

  m = copy_model(); g_hidden[0].w_q8 = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); g_hidden[1].b_q32 = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); g_hidden[2].mult = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); g_hidden[0].shift = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.adv.w_q8 = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.adv.mult = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.value.shift = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.in_scale_inv = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.in_bits = M0_KIND == UAVJAM_MODEL_Q16 ? 8u : 16u; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.adv_scale = 0.0f; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.value_scale = -1.0f; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.adv_scale = NAN; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.hidden = NULL; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.kind = 7u; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.magic ^= 1u; assert_int_equal(check(&m), UAVJAM_EMODEL);
  m = copy_model(); m.format_version = UAVJAM_MODEL_FORMAT_VERSION + 1u; assert_int_equal(check(&m), UAVJAM_EMODEL);
  /* a Q8 model carries no float arrays: read as a float model it is refused */
  m = copy_model(); m.kind = UAVJAM_MODEL_F32; assert_int_equal(check(&m), UAVJAM_EMODEL);
  /* shapes that do not chain */
  m = copy_model(); g_hidden[1].n_in = h1->n_in - 1u; assert_int_equal(check(&m), UAVJAM_ESHAPE);
  m = copy_model(); m.adv.n_in = 3u; assert_int_equal(check(&m), UAVJAM_ESHAPE);

  /* multiplier, shift and bias ranges: one bad entry in an otherwise copied layer */
  static const struct {
    int what; /* 0 mult, 1 shift, 2 bias */
    int64_t value;
  } bad[] = {{0, (INT64_C(1) << 30) - 1}, {0, 0}, {0, -1}, {0, INT32_MIN},
             {1, 0},  {1, -1}, {1, 63}, {1, 127}, {2, INT32_MAX}, {2, -INT32_MAX},
             {2, 0} /* set below: one past the overflow bound of the row */};
  for (size_t t = 0; t < sizeof bad / sizeof bad[0]; ++t) {
    const uint32_t o = 17u;
    const int64_t row = row_abs_sum(h1, o);
    m = copy_model();
    memcpy(g_mult, h1->mult, h1->n_out * sizeof g_mult[0]);
    memcpy(g_shift, h1->shift, h1->n_out * sizeof g_shift[0]);
    memcpy(g_bias, h1->b_q32, h1->n_out * sizeof g_bias[0]);
    g_hidden[1].mult = g_mult;
    g_hidden[1].shift = g_shift;
    g_hidden[1].b_q32 = g_bias;
    assert_int_equal(check(&m), UAVJAM_OK); /* the copy itself is fine */
    if (bad[t].what == 0) g_mult[o] = (int32_t)bad[t].value;
    if (bad[t].what == 1) g_shift[o] = (int8_t)bad[t].value;
    if (bad[t].what == 2) {
      g_bias[o] = (int32_t)(t + 1 == sizeof bad / sizeof bad[0] ? INT32_MAX - row * QA + 1 : bad[t].value);
    }
    if (check(&m) != UAVJAM_EMODEL) fail_msg("bad entry %zu accepted", t);
  }
  /* the extremes of the valid ranges are accepted, the overflow bound included */
  {
    const uint32_t o = 17u;
    const int64_t row = row_abs_sum(h1, o);
    m = copy_model();
    memcpy(g_bias, h1->b_q32, h1->n_out * sizeof g_bias[0]);
    g_hidden[1].b_q32 = g_bias;
    g_bias[o] = (int32_t)(INT32_MAX - row * QA);
    assert_int_equal(check(&m), UAVJAM_OK);
    g_bias[o] = (int32_t)-(INT32_MAX - row * QA);
    assert_int_equal(check(&m), UAVJAM_OK);
  }
  m = copy_model();
  memcpy(g_mult, h1->mult, h1->n_out * sizeof g_mult[0]);
  memcpy(g_shift, h1->shift, h1->n_out * sizeof g_shift[0]);
  g_hidden[1].mult = g_mult;
  g_hidden[1].shift = g_shift;
  g_mult[0] = INT32_C(1) << 30;
  g_mult[1] = INT32_MAX;
  g_shift[0] = 1;
  g_shift[1] = 62;
  assert_int_equal(check(&m), UAVJAM_OK);
}

/* Extreme multiplier and shift: rounding and saturation stay defined (UBSan in the ASan build). */
static void test_extreme_requant(void **state) {
  (void)state;
  uavjam_model_t m = copy_model();
  uavjam_policy_out_t out;
  static int16_t q_hidden[GOLDEN_H0 + GOLDEN_H1 + GOLDEN_H2];
  int32_t q_adv[GOLDEN_N_ACT];
  static int32_t mult[GOLDEN_N_ACT];
  static int8_t shift[GOLDEN_N_ACT];
  for (int i = 0; i < GOLDEN_N_ACT; ++i) {
    mult[i] = INT32_MAX;
    shift[i] = (int8_t)(i % 2 ? 1 : 62);
  }
  m.adv.mult = mult;
  m.adv.shift = shift;
  assert_int_equal(check(&m), UAVJAM_OK);
  for (int n = 0; n < GOLDEN_N; ++n) {
    assert_int_equal(uavjam_policy_trace_q(&m, &golden_x[n * GOLDEN_N_IN], &g_scratch, &out, NULL, q_hidden,
                                            q_adv, NULL),
                     UAVJAM_OK);
    for (int a = 0; a < GOLDEN_N_ACT; ++a) {
      assert_true(q_adv[a] >= -INT32_MAX);
      if (a % 2 == 0) assert_true(q_adv[a] >= -1 && q_adv[a] <= 1); /* acc * ~2^31 / 2^62 */
    }
  }
  /* NaN and infinities in the input saturate instead of being undefined */
  static float x[GOLDEN_N_IN];
  static int16_t q_in[GOLDEN_N_IN];
  for (int j = 0; j < GOLDEN_N_IN; ++j) x[j] = (j % 3 == 0) ? NAN : (j % 3 == 1 ? INFINITY : -INFINITY);
  assert_int_equal(uavjam_policy_trace_q(&M0, x, &g_scratch, &out,
                                          q_in, NULL, NULL, NULL),
                   UAVJAM_OK);
  for (int j = 0; j < GOLDEN_N_IN; ++j) {
    const int expect = (j % 3 == 1 && M0.in_scale_inv[j] > 0.0f) ? QA : -QA;
    assert_int_equal(q_in[j], expect);
  }
}

/* Rounding half away from zero at the input: exact halves and their neighbours. */
static void test_input_rounding(void **state) {
  (void)state;
  static float inv[GOLDEN_N_IN];
  static float x[GOLDEN_N_IN];
  static int16_t q_in[GOLDEN_N_IN];
  static const float v[] = {0.5f, -0.5f, 1.5f, -1.5f, 0.49999997f, -0.49999997f, 2.5000002f,
                            -2.4999998f, 126.5f, -126.5f, 127.49f, -200.0f, 0.0f, -0.0f};
  static const int expect[] = {1, -1, 2, -2, 0, 0, 3, -2, 127, -127, 127, QA > 200 ? -200 : -QA, 0, 0};
  uavjam_model_t m = copy_model();
  uavjam_policy_out_t out;
  for (int j = 0; j < GOLDEN_N_IN; ++j) {
    inv[j] = 1.0f;
    x[j] = v[j % 14];
  }
  m.in_scale_inv = inv;
  assert_int_equal(uavjam_policy_trace_q(&m, x, &g_scratch, &out,
                                          q_in, NULL, NULL, NULL),
                   UAVJAM_OK);
  for (int j = 0; j < GOLDEN_N_IN; ++j) {
    if (q_in[j] != expect[j % 14]) fail_msg("x = %.9g: q = %d, expected %d", (double)x[j], q_in[j], expect[j % 14]);
  }
}

static void test_errors(void **state) {
  (void)state;
  uavjam_policy_out_t out;
  assert_int_equal(uavjam_policy_forward(&M0, golden_x, NULL, &out, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_trace_q(&M0, golden_x, NULL, &out, NULL, NULL, NULL, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_scratch_bytes(), (uint32_t)sizeof(uavjam_policy_scratch_t));
  assert_int_equal(uavjam_policy_trace_q(NULL, golden_x, &g_scratch,
                                          &out, NULL, NULL, NULL, NULL),
                   UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_trace_q(&M0, NULL, &g_scratch, &out,
                                          NULL, NULL, NULL, NULL),
                   UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_trace_q(&M0, golden_x, &g_scratch,
                                          NULL, NULL, NULL, NULL, NULL),
                   UAVJAM_EINVAL);
  uavjam_model_t m = copy_model();
  m.kind = UAVJAM_MODEL_F32;
  assert_int_equal(uavjam_policy_trace_q(&m, golden_x, &g_scratch,
                                          &out, NULL, NULL, NULL, NULL),
                   UAVJAM_EMODEL);
  m.kind = 9u;
  assert_int_equal(uavjam_policy_forward(&m, golden_x, &g_scratch, &out,
                                         NULL),
                   UAVJAM_EMODEL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fixture_matches_layout),
      cmocka_unit_test(test_golden_bit_exact),
      cmocka_unit_test(test_forward_equals_trace),
      cmocka_unit_test(test_action_matches_float),
      cmocka_unit_test(test_malformed_refused),
      cmocka_unit_test(test_extreme_requant),
      cmocka_unit_test(test_input_rounding),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
