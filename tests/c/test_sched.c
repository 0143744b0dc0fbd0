/* test_sched.c: TDMA scheduling and the remaining-data ledger of sched.h.
 *
 * uavjam_schedule: the active node of largest SINR = rsrp / in_w (paper eq. 8),
 * ties to the lowest index, silent nodes skipped even when strongest, all silent
 * -> UAVJAM_NO_NODE, the SINR written to sinr_out, and every error path (NULL,
 * n_nodes > UAVJAM_MAX_NODES, in_w <= 0, NaN/Inf, negative rsrp) with node_out
 * left unwritten.
 * Ledger: init copies, apply subtracts exactly (remaining = max(0, r - a) in
 * float), never negative, a node turns silent exactly when its remaining data
 * reaches 0, n_active / total_remaining, uavjam_ledger_check agrees with apply,
 * and every refused call leaves the struct bytes unchanged.
 */
#include <float.h>

#ifndef FLT_TRUE_MIN /* C11; the smallest subnormal */
#define FLT_TRUE_MIN 0x1p-149f
#endif

#include "test_util.h"


/* ---------------------------------------------------------------- schedule */

/* Schedule that must succeed; returns the chosen node. */
static int32_t pick(const float *rsrp, const uint8_t *active, uint32_t n, float in_w, float *sinr) {
  int32_t node = -12345;
  int r = uavjam_schedule(rsrp, active, n, in_w, &node, sinr);
  if (r != UAVJAM_OK) fail_msg("uavjam_schedule(n = %u, in_w = %g) = %d", n, (double)in_w, r);
  return node;
}

/* Schedule that must be refused with `code`, leaving node_out unwritten. */
static void refused(const float *rsrp, const uint8_t *active, uint32_t n, float in_w, int code,
                    const char *what) {
  int32_t node = -12345;
  float sinr = 0.0f;
  int r = uavjam_schedule(rsrp, active, n, in_w, &node, &sinr);
  if (r != code) fail_msg("%s: uavjam_schedule = %d, want %d", what, r, code);
  if (node != -12345) fail_msg("%s: node_out written on error (%d)", what, (int)node);
}

static void test_schedule_largest_sinr(void **state) {
  const float rsrp[4] = {1e-6f, 5e-6f, 3e-6f, 4.9e-6f};
  const uint8_t active[4] = {1, 1, 1, 1};
  float sinr = -1.0f;
  assert_int_equal(pick(rsrp, active, 4, 1e-6f, &sinr), 1);
  assert_rclose(sinr, (double)5e-6f / (double)1e-6f, 2e-7, 0.0);
  /* in_w scales every SINR alike: the choice does not change, the SINR does. */
  assert_int_equal(pick(rsrp, active, 4, 2.5e-6f, &sinr), 1);
  assert_rclose(sinr, (double)5e-6f / (double)2.5e-6f, 2e-7, 0.0);
  /* sinr_out may be NULL. */
  assert_int_equal(pick(rsrp, active, 4, 1e-6f, NULL), 1);
  /* One node. */
  assert_int_equal(pick(rsrp, active, 1, 1e-6f, &sinr), 0);
  assert_rclose(sinr, 1.0, 2e-7, 0.0);
  /* The last index can win. */
  const float rsrp2[3] = {1e-7f, 2e-7f, 3e-7f};
  assert_int_equal(pick(rsrp2, active, 3, 1e-6f, &sinr), 2);
  assert_rclose(sinr, (double)3e-7f / (double)1e-6f, 2e-7, 0.0);
}

static void test_schedule_ties_lowest_index(void **state) {
  const float eq[4] = {2e-6f, 5e-6f, 5e-6f, 1e-6f};
  const uint8_t all[5] = {1, 1, 1, 1, 1};
  assert_int_equal(pick(eq, all, 4, 1e-6f, NULL), 1);
  const float same[5] = {3e-6f, 3e-6f, 3e-6f, 3e-6f, 3e-6f};
  assert_int_equal(pick(same, all, 5, 1e-6f, NULL), 0);
  /* The first of the tie silent: the next tied active one. */
  const uint8_t some[5] = {0, 0, 1, 1, 1};
  assert_int_equal(pick(same, some, 5, 1e-6f, NULL), 2);
  /* All zero but active: still an active node, the first one, SINR 0. */
  const float zeros[3] = {0.0f, 0.0f, 0.0f};
  float sinr = -1.0f;
  assert_int_equal(pick(zeros, all, 3, 1e-6f, &sinr), 0);
  assert_true(sinr == 0.0f);
}

static void test_schedule_skips_silent(void **state) {
  const float rsrp[4] = {9e-6f, 2e-6f, 3e-6f, 8e-6f};
  const uint8_t active[4] = {0, 1, 1, 0};
  float sinr = -1.0f;
  assert_int_equal(pick(rsrp, active, 4, 1e-6f, &sinr), 2);
  assert_rclose(sinr, (double)3e-6f / (double)1e-6f, 2e-7, 0.0);
  /* All silent: no node, SINR 0. */
  const uint8_t none[4] = {0, 0, 0, 0};
  sinr = -1.0f;
  assert_int_equal(pick(rsrp, none, 4, 1e-6f, &sinr), UAVJAM_NO_NODE);
  assert_true(sinr == 0.0f);
  /* No nodes at all. */
  sinr = -1.0f;
  assert_int_equal(pick(rsrp, active, 0, 1e-6f, &sinr), UAVJAM_NO_NODE);
  assert_true(sinr == 0.0f);
}

static void test_schedule_random_vs_reference(void **state) {
  float rsrp[UAVJAM_MAX_NODES];
  uint8_t active[UAVJAM_MAX_NODES];
  for (int trial = 0; trial < 20000; trial++) {
    uint32_t n = rng_u32() % (UAVJAM_MAX_NODES + 1u);
    float in_w = 1e-7f + 1e-5f * rng_unit();
    for (uint32_t i = 0; i < n; i++) {
      /* a grid of levels: ties happen, and distinct levels stay distinct after
       * dividing by in_w in float (they differ by far more than rounding) */
      rsrp[i] = (trial & 1) ? 1e-6f * (float)(rng_u32() % 6u) : 1e-8f * (float)(rng_u32() % 1000u);
      active[i] = (uint8_t)((rng_u32() % 3u) != 0u);
    }
    int32_t want = UAVJAM_NO_NODE;
    double best = -1.0;
    for (uint32_t i = 0; i < n; i++) {
      double s = (double)rsrp[i] / (double)in_w;
      if (active[i] && s > best) {
        best = s;
        want = (int32_t)i;
      }
    }
    float sinr = -1.0f;
    int32_t got = pick(rsrp, active, n, in_w, &sinr);
    if (got != want) fail_msg("trial %d: schedule = %d, want %d", trial, (int)got, (int)want);
    if (want == UAVJAM_NO_NODE)
      assert_true(sinr == 0.0f);
    else
      assert_rclose(sinr, best, 2e-7, 0.0);
  }
}

static void test_schedule_max_nodes(void **state) {
  float rsrp[UAVJAM_MAX_NODES];
  uint8_t active[UAVJAM_MAX_NODES];
  for (uint32_t i = 0; i < UAVJAM_MAX_NODES; i++) {
    rsrp[i] = 1e-7f * (float)(i + 1u);
    active[i] = 1;
  }
  assert_int_equal(pick(rsrp, active, UAVJAM_MAX_NODES, 1e-6f, NULL), UAVJAM_MAX_NODES - 1);
}

static void test_schedule_errors(void **state) {
  float rsrp[UAVJAM_MAX_NODES + 1];
  uint8_t active[UAVJAM_MAX_NODES + 1];
  for (uint32_t i = 0; i <= UAVJAM_MAX_NODES; i++) {
    rsrp[i] = 1e-6f;
    active[i] = 1;
  }
  float sinr = 0.0f;
  refused(NULL, active, 3, 1e-6f, UAVJAM_EINVAL, "NULL rsrp");
  refused(rsrp, NULL, 3, 1e-6f, UAVJAM_EINVAL, "NULL active");
  assert_int_equal(uavjam_schedule(rsrp, active, 3, 1e-6f, NULL, &sinr), UAVJAM_EINVAL);
  refused(rsrp, active, UAVJAM_MAX_NODES + 1u, 1e-6f, UAVJAM_ERANGE, "n_nodes = MAX + 1");
  refused(rsrp, active, 0xffffffffu, 1e-6f, UAVJAM_ERANGE, "n_nodes = 2^32 - 1");
  refused(rsrp, active, 3, 0.0f, UAVJAM_EINVAL, "in_w = 0");
  refused(rsrp, active, 3, -0.0f, UAVJAM_EINVAL, "in_w = -0");
  refused(rsrp, active, 3, -1e-6f, UAVJAM_EINVAL, "in_w < 0");
  refused(rsrp, active, 3, NAN, UAVJAM_ENONFINITE, "in_w NaN");
  refused(rsrp, active, 3, INFINITY, UAVJAM_ENONFINITE, "in_w Inf");
  /* NaN / Inf / negative received power on an active node, anywhere in the list. */
  for (uint32_t k = 0; k < 3; k++) {
    rsrp[k] = NAN;
    refused(rsrp, active, 3, 1e-6f, UAVJAM_ENONFINITE, "rsrp NaN");
    rsrp[k] = INFINITY;
    refused(rsrp, active, 3, 1e-6f, UAVJAM_ENONFINITE, "rsrp +Inf");
    rsrp[k] = -INFINITY;
    refused(rsrp, active, 3, 1e-6f, UAVJAM_ENONFINITE, "rsrp -Inf");
    rsrp[k] = -1e-9f;
    refused(rsrp, active, 3, 1e-6f, UAVJAM_EINVAL, "rsrp < 0");
    rsrp[k] = 1e-6f;
  }
  /* ... and on a silent one: every entry must be finite and >= 0. */
  active[1] = 0;
  rsrp[1] = NAN;
  refused(rsrp, active, 3, 1e-6f, UAVJAM_ENONFINITE, "rsrp NaN on a silent node");
  rsrp[1] = INFINITY;
  refused(rsrp, active, 3, 1e-6f, UAVJAM_ENONFINITE, "rsrp Inf on a silent node");
  rsrp[1] = -1.0f;
  refused(rsrp, active, 3, 1e-6f, UAVJAM_EINVAL, "rsrp < 0 on a silent node");
  rsrp[1] = 1e-6f;
  active[1] = 1;
  /* Entries beyond n_nodes are not read. */
  rsrp[3] = NAN;
  assert_int_equal(pick(rsrp, active, 3, 1e-6f, NULL), 0);
  /* Valid again after the errors. */
  rsrp[3] = 1e-6f;
  assert_int_equal(pick(rsrp, active, 3, 1e-6f, NULL), 0);
}

/* ---------------------------------------------------------------- ledger */

/* remaining = max(0, remaining - amount), correctly rounded to float. */
static float ref_sub(float r, float a) {
  double v = (double)r - (double)a;
  float f = (float)v;
  return f > 0.0f ? f : 0.0f;
}

static void test_ledger_init(void **state) {
  const float data[4] = {10.0f, 0.0f, 5.5f, 2.25f};
  uavjam_ledger_t l;
  memset(&l, 0xA5, sizeof l);
  assert_int_equal(uavjam_ledger_init(&l, data, 4), UAVJAM_OK);
  assert_int_equal(l.n_nodes, 4);
  for (int i = 0; i < 4; i++) {
    assert_true(l.initial[i] == data[i]);
    assert_true(l.remaining[i] == data[i]);
  }
  assert_int_equal(uavjam_ledger_n_active(&l), 3); /* no data: silent from the start */
  assert_int_equal(uavjam_ledger_is_active(&l, 0), 1);
  assert_int_equal(uavjam_ledger_is_active(&l, 1), 0);
  assert_int_equal(uavjam_ledger_is_active(&l, 2), 1);
  assert_int_equal(uavjam_ledger_is_active(&l, 3), 1);
  assert_int_equal(uavjam_ledger_is_active(&l, 4), 0);   /* out of range */
  assert_int_equal(uavjam_ledger_is_active(&l, 1000), 0);
  assert_true(uavjam_ledger_total_remaining(&l) == 17.75f);
  /* Empty ledger, NULL data allowed. */
  assert_int_equal(uavjam_ledger_init(&l, NULL, 0), UAVJAM_OK);
  assert_int_equal(l.n_nodes, 0);
  assert_int_equal(uavjam_ledger_n_active(&l), 0);
  assert_true(uavjam_ledger_total_remaining(&l) == 0.0f);
  assert_int_equal(uavjam_ledger_is_active(&l, 0), 0);
  /* Full size. */
  float big[UAVJAM_MAX_NODES];
  for (uint32_t i = 0; i < UAVJAM_MAX_NODES; i++) big[i] = (float)i;
  assert_int_equal(uavjam_ledger_init(&l, big, UAVJAM_MAX_NODES), UAVJAM_OK);
  assert_int_equal(uavjam_ledger_n_active(&l), UAVJAM_MAX_NODES - 1u);
}

static void test_ledger_init_errors_change_nothing(void **state) {
  float data[3] = {10.0f, 10.0f, 10.0f};
  uavjam_ledger_t l, before;
  memset(&l, 0x5A, sizeof l);
  memcpy(&before, &l, sizeof l);
  assert_int_equal(uavjam_ledger_init(NULL, data, 3), UAVJAM_EINVAL);
  assert_int_equal(uavjam_ledger_init(&l, NULL, 3), UAVJAM_EINVAL);
  assert_memory_equal(&l, &before, sizeof l);
  assert_int_equal(uavjam_ledger_init(&l, data, UAVJAM_MAX_NODES + 1u), UAVJAM_ERANGE);
  assert_memory_equal(&l, &before, sizeof l);
  data[2] = NAN;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_ENONFINITE);
  assert_memory_equal(&l, &before, sizeof l);
  data[2] = INFINITY;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_ENONFINITE);
  assert_memory_equal(&l, &before, sizeof l);
  data[2] = -1.0f;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_EINVAL);
  assert_memory_equal(&l, &before, sizeof l);
  /* A good ledger is not disturbed by a failed re-init either. */
  data[2] = 10.0f;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_OK);
  memcpy(&before, &l, sizeof l);
  data[0] = NAN;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_ENONFINITE);
  assert_memory_equal(&l, &before, sizeof l);
}

static void test_ledger_apply_exact(void **state) {
  const float data[3] = {10.0f, 10.0f, 3.0f};
  uavjam_ledger_t l;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_OK);
  assert_int_equal(uavjam_ledger_apply(&l, 0, 2.3f), UAVJAM_OK);
  assert_true(l.remaining[0] == ref_sub(10.0f, 2.3f));
  assert_true(l.remaining[1] == 10.0f && l.remaining[2] == 3.0f); /* others untouched */
  assert_true(l.initial[0] == 10.0f);                             /* initial kept */
  /* A typical reception: the rate at threshold for one step. */
  float rate = (float)log2(4.5);
  assert_int_equal(uavjam_ledger_apply(&l, 0, rate), UAVJAM_OK);
  assert_true(l.remaining[0] == ref_sub(ref_sub(10.0f, 2.3f), rate));
  /* No reception: nothing changes. */
  uavjam_ledger_t before;
  memcpy(&before, &l, sizeof l);
  assert_int_equal(uavjam_ledger_apply(&l, UAVJAM_NO_NODE, 0.0f), UAVJAM_OK);
  assert_memory_equal(&l, &before, sizeof l);
  assert_int_equal(uavjam_ledger_apply(&l, 1, 0.0f), UAVJAM_OK);
  assert_memory_equal(&l, &before, sizeof l);
}

static void test_ledger_random_sequences(void **state) {
  /* A shadow ledger kept here in double-then-float; must agree to the bit. */
  for (int trial = 0; trial < 200; trial++) {
    uint32_t n = 1u + rng_u32() % UAVJAM_MAX_NODES;
    float data[UAVJAM_MAX_NODES], shadow[UAVJAM_MAX_NODES];
    for (uint32_t i = 0; i < n; i++) shadow[i] = data[i] = 1.0f + 20.0f * rng_unit();
    uavjam_ledger_t l;
    assert_int_equal(uavjam_ledger_init(&l, data, n), UAVJAM_OK);
    for (int step = 0; step < 300; step++) {
      int32_t node = (int32_t)(rng_u32() % n);
      float amount = (rng_u32() % 4u == 0u) ? 0.0f : 3.0f * rng_unit();
      assert_int_equal(uavjam_ledger_check(&l, node, amount), UAVJAM_OK);
      assert_int_equal(uavjam_ledger_apply(&l, node, amount), UAVJAM_OK);
      shadow[node] = ref_sub(shadow[node], amount);
      uint32_t want_active = 0;
      float want_total = 0.0f; /* summed in index order, in float */
      for (uint32_t i = 0; i < n; i++) {
        if (l.remaining[i] != shadow[i])
          fail_msg("trial %d step %d node %u: remaining %.9g, want %.9g", trial, step, i,
                   (double)l.remaining[i], (double)shadow[i]);
        if (!(l.remaining[i] >= 0.0f)) fail_msg("negative remaining %.9g", (double)l.remaining[i]);
        assert_int_equal(uavjam_ledger_is_active(&l, i), shadow[i] > 0.0f ? 1 : 0);
        if (shadow[i] > 0.0f) want_active++;
        want_total += shadow[i];
      }
      assert_int_equal(uavjam_ledger_n_active(&l), want_active);
      assert_true(uavjam_ledger_total_remaining(&l) == want_total);
    }
  }
}

static void test_ledger_saturation_and_silence(void **state) {
  const float data[3] = {1.0f, 10.0f, 4.0f};
  uavjam_ledger_t l;
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_OK);
  /* 1.0 in two halves: active after the first, silent exactly at 0. */
  assert_int_equal(uavjam_ledger_apply(&l, 0, 0.5f), UAVJAM_OK);
  assert_int_equal(uavjam_ledger_is_active(&l, 0), 1);
  assert_int_equal(uavjam_ledger_n_active(&l), 3);
  assert_int_equal(uavjam_ledger_apply(&l, 0, 0.5f), UAVJAM_OK);
  assert_true(l.remaining[0] == 0.0f);
  assert_int_equal(uavjam_ledger_is_active(&l, 0), 0);
  assert_int_equal(uavjam_ledger_n_active(&l), 2);
  /* More than is left: clamped at 0, never negative. */
  assert_int_equal(uavjam_ledger_apply(&l, 2, 100.0f), UAVJAM_OK);
  assert_true(l.remaining[2] == 0.0f);
  assert_int_equal(uavjam_ledger_is_active(&l, 2), 0);
  /* Data attributed to an already silent node stays at 0. */
  assert_int_equal(uavjam_ledger_apply(&l, 2, 1.0f), UAVJAM_OK);
  assert_true(l.remaining[2] == 0.0f);
  /* The largest float below 10: a tiny remainder keeps the node active ... */
  float almost = nextafterf(10.0f, 0.0f);
  assert_int_equal(uavjam_ledger_apply(&l, 1, almost), UAVJAM_OK);
  assert_true(l.remaining[1] == ref_sub(10.0f, almost));
  assert_true(l.remaining[1] > 0.0f);
  assert_int_equal(uavjam_ledger_is_active(&l, 1), 1);
  assert_int_equal(uavjam_ledger_n_active(&l), 1);
  /* ... until exactly that remainder arrives. */
  assert_int_equal(uavjam_ledger_apply(&l, 1, l.remaining[1]), UAVJAM_OK);
  assert_true(l.remaining[1] == 0.0f);
  assert_int_equal(uavjam_ledger_n_active(&l), 0);
  assert_true(uavjam_ledger_total_remaining(&l) == 0.0f);
  for (int i = 0; i < 3; i++) assert_true(l.initial[i] == data[i]);
}

static void test_ledger_total_remaining_order(void **state) {
  /* Values whose float sum depends on the order: index order is the contract. */
  const float data[4] = {1e8f, 1.0f, 1.0f, 3.0f};
  uavjam_ledger_t l;
  assert_int_equal(uavjam_ledger_init(&l, data, 4), UAVJAM_OK);
  float want = 0.0f;
  for (int i = 0; i < 4; i++) want += data[i];
  float reversed = 0.0f;
  for (int i = 3; i >= 0; i--) reversed += data[i];
  assert_true(reversed != want); /* the order is observable with these values */
  assert_true(uavjam_ledger_total_remaining(&l) == want);
  assert_rclose(uavjam_ledger_total_remaining(&l), 1e8 + 5.0, 1e-7, 0.0);
}

/* Calls that must be refused, with the code the header gives. */
typedef struct {
  int32_t node;
  float amount;
  int code;
} bad_call_t;

static void test_ledger_errors_change_nothing(void **state) {
  const float data[3] = {10.0f, 5.0f, 0.0f};
  uavjam_ledger_t l, before;
  memset(&l, 0, sizeof l); /* padding-free struct; zero it so memcmp is meaningful */
  assert_int_equal(uavjam_ledger_init(&l, data, 3), UAVJAM_OK);
  assert_int_equal(uavjam_ledger_apply(&l, 0, 1.5f), UAVJAM_OK);
  memcpy(&before, &l, sizeof l);
  const bad_call_t bad[] = {
      {0, -1.0f, UAVJAM_EINVAL},
      {0, -FLT_TRUE_MIN, UAVJAM_EINVAL},
      {1, -1e-3f, UAVJAM_EINVAL},
      {0, NAN, UAVJAM_ENONFINITE},
      {0, INFINITY, UAVJAM_ENONFINITE},
      {0, -INFINITY, UAVJAM_ENONFINITE},
      {3, 1.0f, UAVJAM_ERANGE},                   /* = n_nodes */
      {3, 0.0f, UAVJAM_ERANGE},
      {UAVJAM_MAX_NODES, 1.0f, UAVJAM_ERANGE},
      {UAVJAM_MAX_NODES + 7, 1.0f, UAVJAM_ERANGE},
      {-2, 1.0f, UAVJAM_ERANGE},
      {-1000, 0.0f, UAVJAM_ERANGE},
      {UAVJAM_NO_NODE, 1.0f, UAVJAM_EINVAL},      /* data with no node */
      {UAVJAM_NO_NODE, FLT_TRUE_MIN, UAVJAM_EINVAL},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    int c = uavjam_ledger_check(&l, bad[i].node, bad[i].amount);
    int a = uavjam_ledger_apply(&l, bad[i].node, bad[i].amount);
    if (c != bad[i].code || a != bad[i].code)
      fail_msg("case %zu (node %d, amount %g): check %d, apply %d, want %d", i, (int)bad[i].node,
               (double)bad[i].amount, c, a, bad[i].code);
    assert_memory_equal(&l, &before, sizeof l);
  }
  /* NULL ledger. */
  assert_int_equal(uavjam_ledger_apply(NULL, 0, 1.0f), UAVJAM_EINVAL);
  assert_int_equal(uavjam_ledger_check(NULL, 0, 1.0f), UAVJAM_EINVAL);
  /* Still usable. */
  assert_int_equal(uavjam_ledger_apply(&l, 1, 5.0f), UAVJAM_OK);
  assert_true(l.remaining[1] == 0.0f);
}

static void test_ledger_check_agrees_with_apply(void **state) {
  const float data[4] = {10.0f, 2.0f, 0.0f, 7.0f};
  static const int32_t nodes[] = {-1000, -2, UAVJAM_NO_NODE, 0, 1, 2, 3, 4, UAVJAM_MAX_NODES};
  static const float amounts[] = {0.0f, 1.0f, 2.0f, 50.0f, -1.0f, NAN, INFINITY, FLT_TRUE_MIN};
  for (size_t i = 0; i < sizeof nodes / sizeof nodes[0]; i++)
    for (size_t j = 0; j < sizeof amounts / sizeof amounts[0]; j++) {
      uavjam_ledger_t l, before, applied;
      memset(&l, 0, sizeof l);
      assert_int_equal(uavjam_ledger_init(&l, data, 4), UAVJAM_OK);
      memcpy(&before, &l, sizeof l);
      int c = uavjam_ledger_check(&l, nodes[i], amounts[j]);
      assert_memory_equal(&l, &before, sizeof l); /* check changes nothing */
      memcpy(&applied, &l, sizeof l);
      int a = uavjam_ledger_apply(&applied, nodes[i], amounts[j]);
      if (c != a)
        fail_msg("node %d amount %g: check %d, apply %d", (int)nodes[i], (double)amounts[j], c, a);
      if (a != UAVJAM_OK) assert_memory_equal(&applied, &before, sizeof l);
      if (a == UAVJAM_OK && nodes[i] >= 0) {
        assert_true(applied.remaining[nodes[i]] ==
                    ref_sub(before.remaining[nodes[i]], amounts[j]));
      }
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_schedule_largest_sinr),
      cmocka_unit_test(test_schedule_ties_lowest_index),
      cmocka_unit_test(test_schedule_skips_silent),
      cmocka_unit_test(test_schedule_random_vs_reference),
      cmocka_unit_test(test_schedule_max_nodes),
      cmocka_unit_test(test_schedule_errors),
      cmocka_unit_test(test_ledger_init),
      cmocka_unit_test(test_ledger_init_errors_change_nothing),
      cmocka_unit_test(test_ledger_apply_exact),
      cmocka_unit_test(test_ledger_random_sequences),
      cmocka_unit_test(test_ledger_saturation_and_silence),
      cmocka_unit_test(test_ledger_total_remaining_order),
      cmocka_unit_test(test_ledger_errors_change_nothing),
      cmocka_unit_test(test_ledger_check_agrees_with_apply),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
