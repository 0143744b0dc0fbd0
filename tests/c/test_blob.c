/*
 * CMocka tests of the policy blob (blob.h): the committed blobs are current (byte-equal to
 * what uavjam_blob_write makes of the compiled headers) and give bit-identical decisions;
 * every truncation, every sampled byte flip, and corruptions with a recomputed CRC (offsets,
 * sizes, counts, strings, versions) are refused with *model untouched, never read out of
 * bounds (the ASan build runs the same suite).
 */
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>

#include "uavjam/blob.h"
#include "../../libuavjam/policies/none_d100.h"
#include "../../libuavjam/policies/vj_d100.h"
#include "../../libuavjam/policies/hst_d100.h"
#include "../data/golden_none_d100.h"

#define BLOB_CAP (1u << 20)
static uint32_t g_file[BLOB_CAP / 4u]; /* 4-byte aligned buffers */
static uint32_t g_made[BLOB_CAP / 4u];
static uint32_t g_work[BLOB_CAP / 4u + 1u];
static uavjam_policy_scratch_t g_s1, g_s2;

static size_t read_file(const char *path, void *buf, size_t cap) {
  FILE *f = fopen(path, "rb");
  size_t n;
  if (!f) fail_msg("cannot open %s (run from the repository root; make blobs writes it)", path);
  n = fread(buf, 1, cap, f);
  fclose(f);
  return n;
}

static size_t make_blob(const uavjam_model_t *m, void *buf) {
  size_t len = 0;
  assert_int_equal(uavjam_blob_write(m, NULL, 0, &len), UAVJAM_ESCRATCH);
  assert_true(len > UAVJAM_BLOB_HEADER_BYTES && len <= BLOB_CAP);
  assert_int_equal(uavjam_blob_write(m, buf, len, &len), UAVJAM_OK);
  return len;
}

/* Decisions of two models on n inputs: action, q, value and advantages bit for bit. */
static void assert_same_decisions(const uavjam_model_t *a, const uavjam_model_t *b, const float *xs,
                                  uint32_t n) {
  uavjam_policy_out_t oa, ob;
  float adv_a[UAVJAM_MAX_ACTIONS], adv_b[UAVJAM_MAX_ACTIONS];
  for (uint32_t k = 0; k < n; ++k) {
    const float *x = xs + (size_t)k * a->n_inputs;
    assert_int_equal(uavjam_policy_forward(a, x, &g_s1, &oa, adv_a), UAVJAM_OK);
    assert_int_equal(uavjam_policy_forward(b, x, &g_s2, &ob, adv_b), UAVJAM_OK);
    assert_int_equal(oa.action, ob.action);
    assert_memory_equal(&oa, &ob, sizeof oa);
    assert_memory_equal(adv_a, adv_b, sizeof(float) * a->n_actions);
  }
}

static float g_xs[2000 * UAVJAM_FEAT_N_BASE];

static void random_states(uint32_t n, uint32_t n_in) {
  for (uint32_t i = 0; i < n * n_in; ++i) g_xs[i] = (float)(rng_unit() * 4.0 - 2.0);
}

static void check_committed(const uavjam_model_t *header, const char *path) {
  uavjam_model_t loaded;
  const size_t n = read_file(path, g_file, sizeof g_file);
  const size_t m = make_blob(header, g_made);
  if (n != m || memcmp(g_file, g_made, n) != 0) fail_msg("%s is not current: run make blobs", path);
  assert_int_equal(uavjam_blob_load(&loaded, g_file, n), UAVJAM_OK);
  assert_int_equal(uavjam_model_check(&loaded, header->layout_hash, header->n_inputs, header->n_actions),
                   UAVJAM_OK);
  assert_string_equal(loaded.name, header->name);
  assert_string_equal(loaded.source_sha256, header->source_sha256);
  assert_int_equal(loaded.scenario_hash, header->scenario_hash);
  assert_int_equal(loaded.envelope != NULL, header->envelope != NULL);
  if (header->envelope) {
    assert_int_equal(loaded.envelope->n_nfz, header->envelope->n_nfz);
    assert_memory_equal(loaded.envelope->nfz_m, header->envelope->nfz_m, sizeof(float) * 4u * header->envelope->n_nfz);
    assert_memory_equal(loaded.envelope->area_min_m, header->envelope->area_min_m, sizeof(float) * 8u);
  }
  random_states(2000, header->n_inputs);
  assert_same_decisions(header, &loaded, g_xs, 2000);
}

static void test_committed_none(void **state) {
  (void)state;
  uavjam_model_t loaded;
  check_committed(&uavjam_policy_none_d100, "libuavjam/policies/none_d100.ujpb");
  /* golden inputs of the header's tests: the same decisions from the blob */
  const size_t n = read_file("libuavjam/policies/none_d100.ujpb", g_file, sizeof g_file);
  assert_int_equal(uavjam_blob_load(&loaded, g_file, n), UAVJAM_OK);
  assert_same_decisions(&uavjam_policy_none_d100, &loaded, golden_x, GOLDEN_N);
}
static void test_committed_vj(void **state) {
  (void)state;
  check_committed(&uavjam_policy_vj_d100, "libuavjam/policies/vj_d100.ujpb");
}
static void test_committed_hst(void **state) {
  (void)state;
  check_committed(&uavjam_policy_hst_d100, "libuavjam/policies/hst_d100.ujpb");
}

/* A refused load leaves *model byte for byte as it was. */
static void expect_refused(const void *buf, size_t len, const char *what) {
  uavjam_model_t m, snap;
  memset(&m, 0x5a, sizeof m);
  memcpy(&snap, &m, sizeof m);
  int rc = uavjam_blob_load(&m, buf, len);
  if (rc == UAVJAM_OK) fail_msg("%s: accepted", what);
  if (memcmp(&m, &snap, sizeof m) != 0) fail_msg("%s: refused (%d) but *model was written", what, rc);
}

static void test_truncated(void **state) {
  (void)state;
  const size_t n = make_blob(&uavjam_policy_none_d100, g_made);
  for (size_t len = 0; len < n; ++len) {
    char what[64];
    snprintf(what, sizeof what, "truncated to %zu of %zu bytes", len, n);
    memcpy(g_work, g_made, len); /* the work buffer holds only the first len bytes */
    expect_refused(g_work, len, what);
  }
  memcpy(g_work, g_made, n);
  uavjam_model_t m;
  assert_int_equal(uavjam_blob_load(&m, g_work, n), UAVJAM_OK);
  /* a longer buffer holding the blob is fine (total length inside) */
  assert_int_equal(uavjam_blob_load(&m, g_work, n + 4u), UAVJAM_OK);
}

static void test_byte_flips(void **state) {
  (void)state;
  const size_t n = make_blob(&uavjam_policy_none_d100, g_made);
  unsigned char *w = (unsigned char *)g_work;
  memcpy(g_work, g_made, n);
  /* every header and table byte, then 300 random bytes of the arrays and the CRC */
  for (size_t k = 0; k < UAVJAM_BLOB_HEADER_BYTES + 5u * 32u + 300u; ++k) {
    size_t at = k < UAVJAM_BLOB_HEADER_BYTES + 5u * 32u ? k : (size_t)(rng_u32() % n);
    unsigned char bit = (unsigned char)(1u << (rng_u32() % 8u));
    char what[64];
    w[at] ^= bit;
    snprintf(what, sizeof what, "bit flip at byte %zu", at);
    expect_refused(g_work, n, what);
    w[at] ^= bit;
  }
}

/* Corrupt one uint32 at `at` to v and recompute the CRC: the container checks must catch it. */
static void corrupt_u32(size_t n, size_t at, uint32_t v, const char *what) {
  unsigned char *w = (unsigned char *)g_work;
  memcpy(g_work, g_made, n);
  w[at] = (unsigned char)v;
  w[at + 1] = (unsigned char)(v >> 8);
  w[at + 2] = (unsigned char)(v >> 16);
  w[at + 3] = (unsigned char)(v >> 24);
  const uint32_t c = uavjam_crc32(w, n - 4u);
  w[n - 4] = (unsigned char)c;
  w[n - 3] = (unsigned char)(c >> 8);
  w[n - 2] = (unsigned char)(c >> 16);
  w[n - 1] = (unsigned char)(c >> 24);
  expect_refused(g_work, n, what);
}

static void test_corrupt_with_crc(void **state) {
  (void)state;
  const size_t n = make_blob(&uavjam_policy_none_d100, g_made);
  const uint32_t bad[] = {0u, 1u, 2u, 3u, 100u, 247u, 0x7fffffffu, 0x80000000u, 0xfffffffcu, 0xffffffffu,
                          (uint32_t)n, (uint32_t)n - 4u, (uint32_t)n - 8u};
  const size_t nb = sizeof bad / sizeof bad[0];
  char what[96];
  corrupt_u32(n, 4u, UAVJAM_BLOB_VERSION + 1u, "blob version");
  corrupt_u32(n, 12u, UAVJAM_MODEL_FORMAT_VERSION + 1u, "model format version");
  corrupt_u32(n, 16u, 9u, "kind");
  for (size_t i = 0; i < nb; ++i) {
    snprintf(what, sizeof what, "n_hidden = %u", (unsigned)bad[i]);
    if (bad[i] != 3u) corrupt_u32(n, 36u, bad[i], what);
    snprintf(what, sizeof what, "n_inputs = %u", (unsigned)bad[i]);
    if (bad[i] != 149u) corrupt_u32(n, 28u, bad[i], what);
    snprintf(what, sizeof what, "in_scale offset = %u", (unsigned)bad[i]);
    corrupt_u32(n, 56u, bad[i], what);
  }
  corrupt_u32(n, 52u, 2u, "has_value = 2");
  corrupt_u32(n, 60u, 2u, "has_envelope = 2");
  corrupt_u32(n, 40u, 8u, "in_bits 8 for Q16");
  /* every word of the layer table: sizes and offsets */
  for (size_t e = 0; e < 5u; ++e) {
    for (size_t wd = 0; wd < 8u; ++wd) {
      const size_t at = UAVJAM_BLOB_HEADER_BYTES + 32u * e + 4u * wd;
      for (size_t i = 0; i < nb; ++i) {
        uint32_t orig;
        memcpy(&orig, (const unsigned char *)g_made + at, 4u);
        if (bad[i] == orig || (wd >= 2u && bad[i] == 0u && orig == 0u)) continue;
        /* offsets of absent arrays (0) turned into another valid array's offset are still a
         * valid model only if the kind ignores them: skip those that name a real offset */
        if (wd >= 2u && orig == 0u) continue;
        snprintf(what, sizeof what, "layer %zu word %zu = %u", e, wd, (unsigned)bad[i]);
        corrupt_u32(n, at, bad[i], what);
      }
    }
  }
  /* strings without NUL */
  {
    unsigned char *w = (unsigned char *)g_work;
    memcpy(g_work, g_made, n);
    memset(w + 64, 'a', 32);
    const uint32_t c = uavjam_crc32(w, n - 4u);
    memcpy(w + n - 4, &c, 4);
    expect_refused(g_work, n, "name without NUL");
  }
}

static void test_envelope_corruption(void **state) {
  (void)state;
  static float zones[8] = {-35.0f, 10.0f, -20.0f, 25.0f, 15.0f, -30.0f, 30.0f, -15.0f};
  static uavjam_envelope_t env;
  uavjam_model_t m = uavjam_policy_none_d100;
  uavjam_model_t loaded;
  memset(&env, 0, sizeof env);
  env.area_min_m[0] = env.area_min_m[1] = -50.0f;
  env.area_max_m[0] = env.area_max_m[1] = 50.0f;
  env.node_area_min_m[0] = env.node_area_min_m[1] = -30.0f;
  env.node_area_max_m[0] = env.node_area_max_m[1] = 30.0f;
  env.n_nodes_min = 5u;
  env.n_nodes_max = 10u;
  env.n_nfz = 2u;
  env.nfz_m = zones;
  env.deadline_s = 100.0f;
  env.dt_s = 1.0f;
  env.vmax_mps = 3.0f;
  env.max_turn_rad = UAVJAM_PI_F / 3.0f;
  m.envelope = &env;
  const size_t n = make_blob(&m, g_made);
  memcpy(g_work, g_made, n);
  assert_int_equal(uavjam_blob_load(&loaded, g_work, n), UAVJAM_OK);
  assert_non_null(loaded.envelope);
  assert_int_equal(loaded.envelope->n_nfz, 2u);
  assert_memory_equal(loaded.envelope->nfz_m, zones, sizeof zones);
  corrupt_u32(n, 164u + 40u, 17u, "17 no-fly zones");
  corrupt_u32(n, 164u + 40u, 0xffffffffu, "2^32 - 1 no-fly zones");
  corrupt_u32(n, 164u + 44u, 0u, "zones without offset");
  corrupt_u32(n, 164u + 44u, (uint32_t)n, "zones past the end");
  corrupt_u32(n, 164u, 0x7fc00000u, "NaN area");
  corrupt_u32(n, 164u + 32u, 11u, "n_nodes_min > n_nodes_max");
  /* a zone with min >= max inside the blob */
  zones[2] = -40.0f;
  assert_int_equal(uavjam_blob_write(&m, g_made, sizeof g_made, &(size_t){0}), UAVJAM_EMODEL);
  zones[2] = -20.0f;
}

static void test_alignment_and_nulls(void **state) {
  (void)state;
  uavjam_model_t m;
  const size_t n = make_blob(&uavjam_policy_none_d100, g_made);
  unsigned char *w = (unsigned char *)g_work;
  memcpy(w + 1, g_made, n);
  expect_refused(w + 1, n, "misaligned buffer");
  assert_int_equal(uavjam_blob_load(NULL, g_made, n), UAVJAM_EINVAL);
  assert_int_equal(uavjam_blob_load(&m, NULL, n), UAVJAM_EINVAL);
  size_t len;
  assert_int_equal(uavjam_blob_write(NULL, NULL, 0, &len), UAVJAM_EINVAL);
  assert_int_equal(uavjam_blob_write(&uavjam_policy_none_d100, NULL, 0, NULL), UAVJAM_EINVAL);
  assert_int_equal(uavjam_blob_write(&uavjam_policy_none_d100, g_work, 100, &len), UAVJAM_ESCRATCH);
  assert_int_equal(len, n);
  /* CRC-32 check value of "123456789" */
  assert_int_equal(uavjam_crc32("123456789", 9), 0xcbf43926u);
}

/* A float model round-trips too (the float arrays, no scales). */
static void test_float_model(void **state) {
  (void)state;
  static float w0[4 * 3], b0[4], wa[2 * 4], ba[2];
  static uavjam_layer_t hid[1];
  uavjam_model_t m, loaded;
  for (int i = 0; i < 12; ++i) w0[i] = (float)(rng_unit() - 0.5);
  for (int i = 0; i < 8; ++i) wa[i] = (float)(rng_unit() - 0.5);
  memset(&m, 0, sizeof m);
  m.magic = UAVJAM_MODEL_MAGIC;
  m.format_version = UAVJAM_MODEL_FORMAT_VERSION;
  m.kind = UAVJAM_MODEL_F32;
  m.layout_hash = 7u;
  m.n_inputs = 3u;
  m.n_actions = 2u;
  m.n_hidden = 1u;
  hid[0] = (uavjam_layer_t){3u, 4u, w0, b0, NULL, NULL, NULL, NULL};
  m.hidden = hid;
  m.adv = (uavjam_layer_t){4u, 2u, wa, ba, NULL, NULL, NULL, NULL};
  m.name = "tiny";
  const size_t n = make_blob(&m, g_made);
  assert_int_equal(uavjam_blob_load(&loaded, g_made, n), UAVJAM_OK);
  random_states(50, 3u);
  assert_same_decisions(&m, &loaded, g_xs, 50);
  assert_null(loaded.value.w_f32);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_committed_none),   cmocka_unit_test(test_committed_vj),
      cmocka_unit_test(test_committed_hst),    cmocka_unit_test(test_truncated),
      cmocka_unit_test(test_byte_flips),       cmocka_unit_test(test_corrupt_with_crc),
      cmocka_unit_test(test_envelope_corruption), cmocka_unit_test(test_alignment_and_nulls),
      cmocka_unit_test(test_float_model),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
