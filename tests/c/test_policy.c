/*
 * CMocka tests of the dueling Q-network forward pass and model checks
 * (policy.h). A tiny hand-made float model (3 inputs, hidden 4 and 3,
 * 5 actions, value head) is written below as const arrays; the expected Q
 * values come from an independent double-precision forward pass in this file.
 */
#include "test_util.h"

#define N_IN 3
#define H0 4
#define H1 3
#define N_ACT 5
#define HASH 0x1234abcdu

static const float W0[H0 * N_IN] = {0.5f,  -1.0f, 0.25f, -0.75f, 0.5f,  1.0f,
                                    1.5f,  0.25f, -0.5f, -0.2f,  -0.3f, 0.4f};
static const float B0[H0] = {0.1f, -0.2f, 0.05f, 0.3f};
static const float W1[H1 * H0] = {1.0f, -0.5f, 0.25f, 0.75f, -0.6f, 1.2f,
                                  0.4f, -0.3f, 0.3f,  0.2f,  -1.1f, 0.9f};
static const float B1[H1] = {0.0f, 0.1f, -0.05f};
static const float WA[N_ACT * H1] = {0.4f,  -0.2f, 0.1f, -0.3f, 0.8f, 0.5f, 0.9f, 0.1f,
                                     -0.4f, 0.2f,  0.3f, 0.6f,  -0.5f, -0.6f, 0.7f};
static const float BA[N_ACT] = {0.05f, -0.1f, 0.2f, 0.0f, 0.15f};
static const float WV[H1] = {0.7f, -0.4f, 0.2f};
static const float BV[1] = {0.3f};

static uavjam_layer_t g_hidden[UAVJAM_MAX_LAYERS + 2];
static uavjam_model_t g_model;
static uavjam_policy_scratch_t g_scratch;

static uavjam_layer_t layer(uint32_t n_in, uint32_t n_out, const float *w, const float *b) {
  uavjam_layer_t l;
  memset(&l, 0, sizeof l);
  l.n_in = n_in;
  l.n_out = n_out;
  l.w_f32 = w;
  l.b_f32 = b;
  return l;
}

static void make_model(uavjam_model_t *m) {
  memset(m, 0, sizeof *m);
  memset(g_hidden, 0, sizeof g_hidden);
  g_hidden[0] = layer(N_IN, H0, W0, B0);
  g_hidden[1] = layer(H0, H1, W1, B1);
  m->magic = UAVJAM_MODEL_MAGIC;
  m->format_version = UAVJAM_MODEL_FORMAT_VERSION;
  m->kind = UAVJAM_MODEL_F32;
  m->layout_hash = HASH;
  m->scenario_hash = 7u;
  m->n_inputs = N_IN;
  m->n_actions = N_ACT;
  m->n_hidden = 2;
  m->hidden = g_hidden;
  m->adv = layer(H1, N_ACT, WA, BA);
  m->value = layer(H1, 1, WV, BV);
  m->name = "tiny";
}

/* Independent double-precision forward pass: explicit loops. */
typedef struct {
  double a[64];
  double v, mean, q[64];
  uint32_t best;
} ref_out_t;

static void ref_forward(const uavjam_model_t *m, const float *x, ref_out_t *r) {
  double cur[UAVJAM_MAX_WIDTH + 8], nxt[UAVJAM_MAX_WIDTH + 8];
  uint32_t n = m->n_inputs;
  for (uint32_t i = 0; i < n; ++i) cur[i] = x[i];
  for (uint32_t l = 0; l < m->n_hidden; ++l) {
    const uavjam_layer_t *L = &m->hidden[l];
    for (uint32_t o = 0; o < L->n_out; ++o) {
      double s = L->b_f32[o];
      for (uint32_t i = 0; i < L->n_in; ++i) s += (double)L->w_f32[o * L->n_in + i] * cur[i];
      nxt[o] = s > 0.0 ? s : 0.0; /* ReLU */
    }
    n = L->n_out;
    for (uint32_t o = 0; o < n; ++o) cur[o] = nxt[o];
  }
  double sum = 0.0;
  for (uint32_t a = 0; a < m->n_actions; ++a) {
    double s = m->adv.b_f32[a];
    for (uint32_t i = 0; i < n; ++i) s += (double)m->adv.w_f32[a * n + i] * cur[i];
    r->a[a] = s;
    sum += s;
  }
  r->mean = sum / m->n_actions;
  r->v = 0.0;
  if (m->value.w_f32 != NULL) {
    double s = m->value.b_f32[0];
    for (uint32_t i = 0; i < n; ++i) s += (double)m->value.w_f32[i] * cur[i];
    r->v = s;
  }
  r->best = 0;
  for (uint32_t a = 0; a < m->n_actions; ++a) {
    r->q[a] = r->v + r->a[a] - r->mean;
    if (r->a[a] > r->a[r->best]) r->best = a;
  }
}

static int forward(const uavjam_model_t *m, const float *x, uavjam_policy_out_t *out, float *adv) {
  return uavjam_policy_forward(m, x, &g_scratch, out, adv);
}

/* ------------------------------------------------------------------ tests */

static void test_scratch_len(void **state) {
  (void)state;
  assert_int_equal(uavjam_policy_scratch_bytes(), sizeof(uavjam_policy_scratch_t));
  assert_true(sizeof(uavjam_policy_scratch_t) >= 2 * UAVJAM_MAX_WIDTH * sizeof(float));
}

static void test_forward_matches_reference(void **state) {
  (void)state;
  static const float xs[][N_IN] = {{1.0f, 2.0f, -1.0f}, {-2.0f, 0.5f, 1.5f}, {0.3f, -1.2f, 2.0f},
                                   {3.0f, -1.0f, 0.5f}, {0.0f, 0.0f, 0.0f},  {-1.0f, -1.0f, -1.0f}};
  /* greedy actions worked out beside the weights (margins >= 0.03) */
  static const uint32_t expect_action[] = {2, 1, 3, 2, 2, 2};
  make_model(&g_model);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_OK);
  for (size_t k = 0; k < sizeof xs / sizeof xs[0]; ++k) {
    ref_out_t r;
    ref_forward(&g_model, xs[k], &r);
    assert_int_equal(r.best, expect_action[k]); /* the test's own arithmetic */
    uavjam_policy_out_t out;
    float adv[N_ACT + 1];
    memset(&out, 0xff, sizeof out);
    adv[N_ACT] = 12345.0f;
    assert_int_equal(forward(&g_model, xs[k], &out, adv), UAVJAM_OK);
    assert_int_equal(out.action, r.best);
    for (uint32_t a = 0; a < N_ACT; ++a) assert_rclose(adv[a], r.a[a], 1e-5, 1e-6);
    assert_close(adv[N_ACT], 12345.0, 0.0); /* nothing written beyond n_actions */
    assert_rclose(out.value, r.v, 1e-5, 1e-6);
    assert_rclose(out.adv_mean, r.mean, 1e-5, 1e-6);
    assert_rclose(out.q, r.q[r.best], 1e-5, 1e-6);
    /* adv_out may be NULL: same result */
    uavjam_policy_out_t out2;
    assert_int_equal(forward(&g_model, xs[k], &out2, NULL), UAVJAM_OK);
    assert_int_equal(out2.action, out.action);
    assert_close(out2.q, out.q, 0.0);
  }
  /* first input, worked by hand: h0 = relu(-1.65, -0.95, 2.55, -0.9) = (0, 0, 2.55, 0);
   * h1 = relu(0.6375, 1.12, -2.855) = (0.6375, 1.12, 0); A[2] = 0.9*0.6375 + 0.1*1.12 + 0.2
   * = 0.88575; V = 0.7*0.6375 - 0.4*1.12 + 0.3 = 0.29825 */
  uavjam_policy_out_t out;
  float adv[N_ACT];
  assert_int_equal(forward(&g_model, xs[0], &out, adv), UAVJAM_OK);
  assert_close(adv[2], 0.88575, 1e-5);
  assert_close(out.value, 0.29825, 1e-5);
}

/* Without a value head V = 0 and Q = A - mean(A). */
static void test_forward_without_value_head(void **state) {
  (void)state;
  static const float x[N_IN] = {-2.0f, 0.5f, 1.5f};
  make_model(&g_model);
  g_model.value.w_f32 = NULL;
  g_model.value.b_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_OK);
  ref_out_t r;
  ref_forward(&g_model, x, &r);
  uavjam_policy_out_t out;
  assert_int_equal(forward(&g_model, x, &out, NULL), UAVJAM_OK);
  assert_int_equal(out.action, 1);
  assert_close(out.value, 0.0, 0.0);
  assert_rclose(out.adv_mean, r.mean, 1e-5, 1e-6);
  assert_rclose(out.q, r.a[1] - r.mean, 1e-5, 1e-6);
}

/* Argmax ties go to the lowest index. */
static void test_argmax_ties(void **state) {
  (void)state;
  static const float wa0[N_ACT * H1] = {0};
  static const float ba_tie[N_ACT] = {0.5f, 2.0f, 1.0f, 2.0f, -1.0f};
  static const float ba_all[N_ACT] = {0.25f, 0.25f, 0.25f, 0.25f, 0.25f};
  static const float ba_last[N_ACT] = {-3.0f, -1.0f, -2.0f, -1.5f, 4.0f};
  static const float x[N_IN] = {1.0f, 2.0f, -1.0f};
  uavjam_policy_out_t out;
  make_model(&g_model);
  g_model.adv = layer(H1, N_ACT, wa0, ba_tie);
  assert_int_equal(forward(&g_model, x, &out, NULL), UAVJAM_OK);
  assert_int_equal(out.action, 1);
  /* mean(A) = 4.5 / 5 = 0.9; Q[1] = V + 2 - 0.9 */
  ref_out_t r;
  ref_forward(&g_model, x, &r);
  assert_close(out.adv_mean, 0.9, 1e-6);
  assert_rclose(out.q, r.v + 1.1, 1e-5, 1e-6);
  g_model.adv = layer(H1, N_ACT, wa0, ba_all);
  assert_int_equal(forward(&g_model, x, &out, NULL), UAVJAM_OK);
  assert_int_equal(out.action, 0);
  g_model.adv = layer(H1, N_ACT, wa0, ba_last);
  assert_int_equal(forward(&g_model, x, &out, NULL), UAVJAM_OK);
  assert_int_equal(out.action, 4);
}

/* The widest legal model (UAVJAM_MAX_WIDTH) runs in one uavjam_policy_scratch_t. */
#define WMAX UAVJAM_MAX_WIDTH
static float g_wide_w0[WMAX * N_IN], g_wide_b0[WMAX], g_wide_w1[WMAX * WMAX], g_wide_b1[WMAX];
static float g_wide_wa[N_ACT * WMAX], g_wide_wv[WMAX];

static void test_forward_max_width(void **state) {
  (void)state;
  for (int o = 0; o < WMAX; ++o) {
    for (int i = 0; i < N_IN; ++i) g_wide_w0[o * N_IN + i] = (float)(((o * 7 + i * 3) % 11) - 5) / 8.0f;
    g_wide_b0[o] = (float)((o % 5) - 2) / 16.0f;
    for (int i = 0; i < WMAX; ++i) g_wide_w1[o * WMAX + i] = (float)(((o * 13 + i * 5) % 9) - 4) / 64.0f;
    g_wide_b1[o] = (float)((o % 3) - 1) / 32.0f;
    g_wide_wv[o] = (float)((o % 7) - 3) / 128.0f;
  }
  for (int a = 0; a < N_ACT; ++a)
    for (int i = 0; i < WMAX; ++i) g_wide_wa[a * WMAX + i] = (float)(((a * 17 + i * 3) % 13) - 6) / 64.0f;
  static const float ba[N_ACT] = {0.0f, 0.1f, -0.1f, 0.2f, 0.05f};
  static const float bv[1] = {-0.5f};
  make_model(&g_model);
  g_hidden[0] = layer(N_IN, WMAX, g_wide_w0, g_wide_b0);
  g_hidden[1] = layer(WMAX, WMAX, g_wide_w1, g_wide_b1);
  g_model.adv = layer(WMAX, N_ACT, g_wide_wa, ba);
  g_model.value = layer(WMAX, 1, g_wide_wv, bv);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_OK);
  static const float x[N_IN] = {0.7f, -1.3f, 2.1f};
  ref_out_t r;
  ref_forward(&g_model, x, &r);
  static uavjam_policy_scratch_t scratch_exact; /* ASan catches any overrun */
  uavjam_policy_out_t out;
  float adv[N_ACT];
  assert_int_equal(uavjam_policy_forward(&g_model, x, &scratch_exact, &out, adv),
                   UAVJAM_OK);
  for (uint32_t a = 0; a < N_ACT; ++a) assert_rclose(adv[a], r.a[a], 1e-4, 2e-4);
  assert_rclose(out.value, r.v, 1e-4, 2e-4);
  assert_rclose(out.q, r.q[r.best], 1e-4, 2e-4);
  /* only check the action when the reference is not a near tie */
  double second = -1e300;
  for (uint32_t a = 0; a < N_ACT; ++a)
    if (a != r.best && r.a[a] > second) second = r.a[a];
  if (r.a[r.best] - second > 1e-3) assert_int_equal(out.action, r.best);
}

static void test_model_check_header(void **state) {
  (void)state;
  make_model(&g_model);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_OK);
  assert_int_equal(uavjam_model_check(NULL, HASH, N_IN, N_ACT), UAVJAM_EINVAL);

  make_model(&g_model);
  g_model.magic = 0x4d4a5656u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.magic = 0u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.format_version = UAVJAM_MODEL_FORMAT_VERSION + 1u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.format_version = 0u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.kind = 0u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.kind = 3u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  /* Q8 is refused for now, even with the float arrays present */
  make_model(&g_model);
  g_model.kind = UAVJAM_MODEL_Q8;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);

  /* layout hash mismatch */
  make_model(&g_model);
  assert_int_equal(uavjam_model_check(&g_model, HASH ^ 1u, N_IN, N_ACT), UAVJAM_ELAYOUT);
  assert_int_equal(uavjam_model_check(&g_model, 0u, N_IN, N_ACT), UAVJAM_ELAYOUT);
  g_model.layout_hash = 0u;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ELAYOUT);
}

static void test_model_check_shapes(void **state) {
  (void)state;
  /* expected sizes differ from the model's */
  make_model(&g_model);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN + 1, N_ACT), UAVJAM_ESHAPE);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT + 1), UAVJAM_ESHAPE);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT - 1), UAVJAM_ESHAPE);
  /* first layer does not take n_inputs */
  make_model(&g_model);
  g_hidden[0].n_in = N_IN + 1;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  /* hidden layers do not chain */
  make_model(&g_model);
  g_hidden[1].n_in = H0 - 1;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  /* advantage head does not take the last hidden width / wrong action count */
  make_model(&g_model);
  g_model.adv.n_in = H0;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  make_model(&g_model);
  g_model.adv.n_out = N_ACT - 1;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  /* value head shapes */
  make_model(&g_model);
  g_model.value.n_out = 2;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  make_model(&g_model);
  g_model.value.n_in = H0;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
  /* no hidden layer is not a valid model */
  make_model(&g_model);
  g_model.n_hidden = 0;
  assert_true(uavjam_model_check(&g_model, HASH, N_IN, N_ACT) < 0);
  /* zero-width layer */
  make_model(&g_model);
  g_hidden[0].n_out = 0;
  g_hidden[1].n_in = 0;
  assert_true(uavjam_model_check(&g_model, HASH, N_IN, N_ACT) < 0);
}

static float g_big_w0[(UAVJAM_MAX_WIDTH + 1) * N_IN], g_big_b0[UAVJAM_MAX_WIDTH + 1];
static float g_big_w1[H1 * (UAVJAM_MAX_WIDTH + 1)];
static const float W33[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
static const float B3[3] = {0, 0, 0};

static void test_model_check_limits(void **state) {
  (void)state;
  /* a hidden width beyond UAVJAM_MAX_WIDTH */
  make_model(&g_model);
  g_hidden[0] = layer(N_IN, UAVJAM_MAX_WIDTH + 1, g_big_w0, g_big_b0);
  g_hidden[1] = layer(UAVJAM_MAX_WIDTH + 1, H1, g_big_w1, B1);
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);

  /* UAVJAM_MAX_LAYERS hidden layers is fine, one more is too many */
  make_model(&g_model);
  for (int l = 0; l < UAVJAM_MAX_LAYERS + 1; ++l) g_hidden[l] = layer(3, 3, W33, B3);
  g_model.n_hidden = UAVJAM_MAX_LAYERS;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_OK);
  uavjam_policy_out_t out;
  static const float x[N_IN] = {0.5f, -0.25f, 2.0f};
  assert_int_equal(forward(&g_model, x, &out, NULL), UAVJAM_OK);
  ref_out_t r;
  ref_forward(&g_model, x, &r);
  assert_int_equal(out.action, r.best);
  assert_rclose(out.q, r.q[r.best], 1e-5, 1e-6);
  g_model.n_hidden = UAVJAM_MAX_LAYERS + 1;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_ESHAPE);
}

static void test_model_check_null_arrays(void **state) {
  (void)state;
  make_model(&g_model);
  g_model.hidden = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_hidden[0].w_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_hidden[1].b_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.adv.w_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  make_model(&g_model);
  g_model.adv.b_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
  /* value head present (weights) but without its bias */
  make_model(&g_model);
  g_model.value.b_f32 = NULL;
  assert_int_equal(uavjam_model_check(&g_model, HASH, N_IN, N_ACT), UAVJAM_EMODEL);
}

static void test_forward_errors(void **state) {
  (void)state;
  static const float x[N_IN] = {1.0f, 2.0f, -1.0f};
  uavjam_policy_out_t out;
  make_model(&g_model);
  assert_int_equal(uavjam_policy_forward(NULL, x, &g_scratch, &out, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_forward(&g_model, NULL, &g_scratch, &out, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_forward(&g_model, x, NULL, &out, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_policy_forward(&g_model, x, &g_scratch, NULL, NULL), UAVJAM_EINVAL);
  /* a NULL layer list is refused, not dereferenced (a model with NULL weights inside a
   * layer violates the "must have passed uavjam_model_check" precondition: not tested) */
  make_model(&g_model);
  g_model.hidden = NULL;
  int rc = uavjam_policy_forward(&g_model, x, &g_scratch, &out, NULL);
  assert_true(rc == UAVJAM_EINVAL || rc == UAVJAM_EMODEL);
  /* the good model still runs */
  make_model(&g_model);
  assert_int_equal(uavjam_policy_forward(&g_model, x, &g_scratch, &out, NULL), UAVJAM_OK);
  assert_int_equal(out.action, 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_scratch_len),
      cmocka_unit_test(test_forward_matches_reference),
      cmocka_unit_test(test_forward_without_value_head),
      cmocka_unit_test(test_argmax_ties),
      cmocka_unit_test(test_forward_max_width),
      cmocka_unit_test(test_model_check_header),
      cmocka_unit_test(test_model_check_shapes),
      cmocka_unit_test(test_model_check_limits),
      cmocka_unit_test(test_model_check_null_arrays),
      cmocka_unit_test(test_forward_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
