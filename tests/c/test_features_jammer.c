/*
 * CMocka tests of the jammer feature layout (features.h, UAVJAM_LAYOUT_JAMMER,
 * uavjam_jammer_features_build) through the public API: size and offsets, the
 * descriptor hash (stable, distinct, pinned), known answers for a hand-made
 * scene worked out from the header's text, the order of the nodes by distance
 * from the typical UAV (ties, silent nodes, more nodes than slots), ranges on
 * random inputs, refusals of bad input (output untouched), the layouts that
 * other entry points refuse, and the golden vectors of make golden-jammer.
 */
#include "test_util.h"

#include "../../tools/build/jfeat_pack.h"
#include "../data/golden_features_jammer.h"

#define TOL 2e-6

#if UAVJAM_FEAT_NFZ == 4 && UAVJAM_FEAT_NEIGHBOURS == 4 && UAVJAM_FEAT_NODES == 10 && UAVJAM_TAU == 5
#define DEFAULT_CONFIG 1
#else
#define DEFAULT_CONFIG 0
#endif

#define OWN(i) (UAVJAM_FEAT_OFF_OWN + (i))
#define NFZ(s, i) (UAVJAM_FEAT_OFF_NFZ + (s) * UAVJAM_FEAT_NFZ_W + (i))
#define NB(s, i) (UAVJAM_FEAT_OFF_NB + (s) * UAVJAM_FEAT_NB_W + (i))
#define UAV(r, i) (UAVJAM_FEAT_OFF_JUAV + (r) * UAVJAM_FEAT_JUAV_W + (i))
#define JN(s, i) (UAVJAM_FEAT_OFF_JNODES + (s) * UAVJAM_FEAT_JNODE_W + (i))
#define JT(i) (UAVJAM_FEAT_OFF_JTIME + (i))
#define N UAVJAM_FEAT_N_JAMMER

static float rng_uniform(float lo, float hi) { return lo + (hi - lo) * (float)rng_unit(); }

static uavjam_rect_t g_nfz[UAVJAM_MAX_NFZ > 0 ? UAVJAM_MAX_NFZ : 1];
static uavjam_neighbour_t g_nb[UAVJAM_MAX_NEIGHBOURS > 0 ? UAVJAM_MAX_NEIGHBOURS : 1];
static float g_upos[UAVJAM_TAU][2], g_uvel[UAVJAM_TAU][2];
static float g_npos[UAVJAM_MAX_NODES][2], g_nrem[UAVJAM_MAX_NODES];
static float g_out[N + 8];

/* Jammer at the origin, destination (0, 10): u = (0, 1), so a world vector v maps to (v_y, -v_x). */
static void scene(uavjam_jfeat_in_t *in) {
  memset(in, 0, sizeof *in);
  memset(g_nfz, 0, sizeof g_nfz);
  memset(g_nb, 0, sizeof g_nb);
  memset(g_upos, 0, sizeof g_upos);
  memset(g_uvel, 0, sizeof g_uvel);
  memset(g_npos, 0, sizeof g_npos);
  memset(g_nrem, 0, sizeof g_nrem);
  in->vel_mps[1] = 3.0f;
  in->heading_unit[1] = 1.0f;
  in->dest_m[1] = 10.0f;
  in->radius_m = 1.5f;
  in->vmax_mps = 3.0f;
  in->deadline_s = 150.0f;
  in->elapsed_s = 30.0f;
  in->height_diff_m = 20.0f;
  in->nfz = g_nfz;
  in->neighbours = g_nb;
  in->uav_pos_m = (const float(*)[2])g_upos;
  in->uav_vel_mps = (const float(*)[2])g_uvel;
  in->node_pos_m = (const float(*)[2])g_npos;
  in->node_remaining = g_nrem;
}

static int build(const uavjam_jfeat_in_t *in) { return uavjam_jammer_features_build(in, g_out, N + 8); }

static void test_size_and_offsets(void **state) {
  (void)state;
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_JAMMER), N);
  assert_int_equal(UAVJAM_FEAT_OFF_JUAV, UAVJAM_FEAT_OFF_NB + UAVJAM_FEAT_NEIGHBOURS * UAVJAM_FEAT_NB_W);
  assert_int_equal(UAVJAM_FEAT_OFF_JNODES, UAVJAM_FEAT_OFF_JUAV + UAVJAM_TAU * 7);
  assert_int_equal(UAVJAM_FEAT_OFF_JTIME, UAVJAM_FEAT_OFF_JNODES + UAVJAM_FEAT_NODES * 6);
  assert_int_equal(N, UAVJAM_FEAT_OFF_JTIME + 2);
  assert_true(UAVJAM_OBS_MAX >= N && UAVJAM_OBS_MAX >= UAVJAM_FEAT_N_IJDEF);
#if DEFAULT_CONFIG
  /* 11 + 4*5 + 4*9 + 5*7 + 10*6 + 2; the observation buffer keeps ijdef's 174 */
  assert_int_equal(N, 164);
  assert_int_equal(UAVJAM_OBS_MAX, 174);
#endif
}

static uint32_t fnv1a32(const char *s) {
  uint32_t h = 2166136261u;
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    h ^= *p;
    h *= 16777619u;
  }
  return h;
}

static void test_hash_stable_and_distinct(void **state) {
  (void)state;
  const char *d = uavjam_features_descriptor(UAVJAM_LAYOUT_JAMMER);
  assert_non_null(d);
  assert_non_null(strstr(d, "layout=jammer"));
  assert_non_null(strstr(d, " uav="));
  const uint32_t h = uavjam_features_hash(UAVJAM_LAYOUT_JAMMER);
  assert_int_equal(h, fnv1a32(d));
  assert_int_equal(uavjam_features_hash(UAVJAM_LAYOUT_JAMMER), h);
  assert_true(h != 0u && h != uavjam_features_hash(UAVJAM_LAYOUT_BASE) && h != uavjam_features_hash(UAVJAM_LAYOUT_IJDEF));
  assert_true(strcmp(d, uavjam_features_descriptor(UAVJAM_LAYOUT_IJDEF)) != 0);
#if DEFAULT_CONFIG
  /* pinned: a change of the layout must change this number (and retrain the jammers) */
  assert_int_equal(h, 0x7dec7b62u);
#endif
  assert_int_equal(h, GOLDEN_J_HASH);
}

/* Every value worked out by hand from the header's description. */
static void test_known_answer(void **state) {
  (void)state;
  uavjam_jfeat_in_t in;
  scene(&in);
  in.n_nfz = 1;
  g_nfz[0] = (uavjam_rect_t){{5.0f, -2.0f}, {8.0f, 2.0f}};
  in.n_neighbours = 1;
  g_nb[0] = (uavjam_neighbour_t){{0.0f, 5.0f}, {1.0f, 0.0f}, 1.5f};
  in.n_uav = 2;
  g_upos[0][0] = 10.0f; g_upos[0][1] = 20.0f; g_uvel[0][0] = 3.0f;
  g_upos[1][0] = 7.0f; g_upos[1][1] = 20.0f; g_uvel[1][0] = 3.0f;
  in.n_nodes = 4;
  g_npos[0][0] = 10.0f; g_npos[0][1] = 30.0f; g_nrem[0] = 5.0f;  /* 10 m from the UAV */
  g_npos[1][0] = 10.0f; g_npos[1][1] = 21.0f; g_nrem[1] = 1.0f;  /* 1 m */
  g_npos[2][0] = -40.0f; g_npos[2][1] = 0.0f; g_nrem[2] = 0.0f;  /* silent */
  g_npos[3][0] = 20.0f; g_npos[3][1] = 20.0f; g_nrem[3] = 9.0f;  /* 10 m: tie with node 0, after it */
  for (int i = 0; i < N + 8; ++i) g_out[i] = 7.0f;
  assert_int_equal(build(&in), N);
  const float *x = g_out;
  /* own */
  assert_close(x[OWN(0)], 0.1, TOL);
  assert_close(x[OWN(1)], 1.0, TOL);
  assert_close(x[OWN(2)], 0.0, TOL);
  assert_close(x[OWN(3)], 1.0, TOL);
  assert_close(x[OWN(4)], 0.0, TOL);
  assert_close(x[OWN(5)], 0.0, TOL);
  assert_close(x[OWN(6)], 1.0, TOL);
  assert_close(x[OWN(7)], 0.0, TOL);
  assert_close(x[OWN(8)], 0.0, TOL);
  assert_close(x[OWN(9)], 0.3, TOL);
  assert_close(x[OWN(10)], 0.6, TOL);
  /* no-fly zone: nearest point (5, 0) -> frame (0, -5) */
  assert_close(x[NFZ(0, 0)], 1.0, 0);
  assert_close(x[NFZ(0, 1)], 0.0, TOL);
  assert_close(x[NFZ(0, 2)], -0.2, TOL);
  assert_close(x[NFZ(0, 3)], 0.2, TOL);
  assert_close(x[NFZ(0, 4)], 0.0, 0);
  for (int i = NFZ(1, 0); i < NB(0, 0); ++i) assert_close(x[i], 0.0, 0);
  /* neighbour at (0, 5), velocity (1, 0) -> frame (5, 0), (0, -1) / 3 */
  assert_close(x[NB(0, 0)], 1.0, 0);
  assert_close(x[NB(0, 1)], 0.2, TOL);
  assert_close(x[NB(0, 2)], 0.0, TOL);
  assert_close(x[NB(0, 3)], 0.0, TOL);
  assert_close(x[NB(0, 4)], -1.0 / 3.0, TOL);
  assert_close(x[NB(0, 5)], 0.2, TOL);
  assert_close(x[NB(0, 6)], 1.0, TOL);
  assert_close(x[NB(0, 7)], 0.0, TOL);
  assert_close(x[NB(0, 8)], 0.3, TOL);
  for (int i = NB(1, 0); i < UAV(0, 0); ++i) assert_close(x[i], 0.0, 0);
  /* typical UAV row 0 (10, 20) -> frame (20, -10); velocity (3, 0) -> (0, -3) */
  assert_close(x[UAV(0, 0)], 1.0, 0);
  assert_close(x[UAV(0, 1)], 0.2, TOL);
  assert_close(x[UAV(0, 2)], -0.1, TOL);
  assert_close(x[UAV(0, 3)], sqrt(500.0) / 100.0, TOL);
  assert_close(x[UAV(0, 4)], 0.0, TOL);
  assert_close(x[UAV(0, 5)], -1.0, TOL);
  assert_close(x[UAV(0, 6)], 0.2, TOL);
  /* row 1 (7, 20) -> (20, -7) */
  assert_close(x[UAV(1, 0)], 1.0, 0);
  assert_close(x[UAV(1, 1)], 0.2, TOL);
  assert_close(x[UAV(1, 2)], -0.07, TOL);
  assert_close(x[UAV(1, 3)], sqrt(449.0) / 100.0, TOL);
  assert_close(x[UAV(1, 5)], -1.0, TOL);
  for (int i = UAV(2, 0); i < JN(0, 0); ++i) assert_close(x[i], 0.0, 0);
  /* nodes nearest to the UAV: node 1 (1 m), node 0 (10 m), node 3 (10 m, higher index); node 2 silent */
  assert_close(x[JN(0, 0)], 1.0, 0);
  assert_close(x[JN(0, 1)], 0.21, TOL);
  assert_close(x[JN(0, 2)], -0.10, TOL);
  assert_close(x[JN(0, 3)], 0.01, TOL);
  assert_close(x[JN(0, 4)], 1.0, TOL);
  assert_close(x[JN(0, 5)], 0.0, TOL);
  assert_close(x[JN(1, 1)], 0.3, TOL);
  assert_close(x[JN(1, 2)], -0.1, TOL);
  assert_close(x[JN(1, 3)], 0.1, TOL);
  assert_close(x[JN(1, 4)], 1.0, TOL);
  assert_close(x[JN(1, 5)], 0.0, TOL);
  assert_close(x[JN(2, 1)], 0.2, TOL);
  assert_close(x[JN(2, 2)], -0.2, TOL);
  assert_close(x[JN(2, 3)], 0.1, TOL);
  assert_close(x[JN(2, 4)], 0.0, TOL);
  assert_close(x[JN(2, 5)], -1.0, TOL);
  for (int i = JN(3, 0); i < JT(0); ++i) assert_close(x[i], 0.0, 0);
  /* time: (150 - 30) / 150, slack (120 - 10 / 3) / 150 */
  assert_close(x[JT(0)], 0.8, TOL);
  assert_close(x[JT(1)], (120.0 - 10.0 / 3.0) / 150.0, TOL);
  for (int i = N; i < N + 8; ++i) assert_close(g_out[i], 7.0, 0); /* nothing past the layout */
}

/* Nodes are ordered by distance from the typical UAV, not from the jammer; without a UAV row, from the jammer. */
static void test_node_order_from_the_typical_uav(void **state) {
  (void)state;
  uavjam_jfeat_in_t in;
  scene(&in);
  in.n_uav = 1;
  g_upos[0][0] = 40.0f; /* UAV far east of the jammer */
  in.n_nodes = 3;
  g_npos[0][0] = 1.0f;  g_nrem[0] = 1.0f;  /* nearest the jammer, farthest from the UAV */
  g_npos[1][0] = 39.0f; g_nrem[1] = 1.0f;  /* nearest the UAV */
  g_npos[2][0] = 20.0f; g_nrem[2] = 1.0f;
  assert_int_equal(build(&in), N);
  /* world x maps to frame -y: node positions in frame y = -x / 100 */
  assert_close(g_out[JN(0, 2)], -0.39, TOL);
  assert_close(g_out[JN(1, 2)], -0.20, TOL);
  assert_close(g_out[JN(2, 2)], -0.01, TOL);
  assert_close(g_out[JN(0, 3)], 0.01, TOL);
  assert_close(g_out[JN(2, 3)], 0.39, TOL);
  in.n_uav = 0; /* no row: from the jammer */
  assert_int_equal(build(&in), N);
  assert_close(g_out[JN(0, 2)], -0.01, TOL);
  assert_close(g_out[JN(0, 3)], 0.01, TOL);
  assert_close(g_out[JN(2, 2)], -0.39, TOL);
  for (int i = UAV(0, 0); i < JN(0, 0); ++i) assert_close(g_out[i], 0.0, 0);
}

/* Random scenes: the slots hold the active nodes in ascending (distance from the UAV, index) order. */
static void test_node_order_random_against_a_reference(void **state) {
  (void)state;
  uavjam_jfeat_in_t in;
  for (int rep = 0; rep < 200; ++rep) {
    scene(&in);
    in.n_uav = 1;
    g_upos[0][0] = rng_uniform(-30.0f, 30.0f);
    g_upos[0][1] = rng_uniform(-30.0f, 30.0f);
    in.n_nodes = 1u + rng_u32() % 16u;
    int n_active = 0;
    for (uint32_t i = 0; i < in.n_nodes; ++i) {
      /* a grid of whole metres, so equal distances (ties) happen */
      g_npos[i][0] = (float)((int)(rng_u32() % 9u) - 4);
      g_npos[i][1] = (float)((int)(rng_u32() % 9u) - 4);
      g_nrem[i] = rng_u32() % 3u ? 1.0f : 0.0f;
      n_active += g_nrem[i] > 0.0f;
    }
    g_upos[0][0] = 0.0f;
    g_upos[0][1] = 0.0f;
    assert_int_equal(build(&in), N);
    /* the reference: selection sort by (d^2 from the UAV, index) */
    int used[UAVJAM_MAX_NODES] = {0};
    int slot = 0;
    for (; slot < UAVJAM_FEAT_NODES && slot < n_active; ++slot) {
      int best = -1;
      float bk = 0.0f;
      for (uint32_t i = 0; i < in.n_nodes; ++i) {
        if (used[i] || !(g_nrem[i] > 0.0f)) continue;
        const float k = g_npos[i][0] * g_npos[i][0] + g_npos[i][1] * g_npos[i][1];
        if (best < 0 || k < bk) {
          best = (int)i;
          bk = k;
        }
      }
      used[best] = 1;
      /* position from the jammer (also at the origin) in frame: (y, -x) / 100 */
      assert_close(g_out[JN(slot, 0)], 1.0, 0);
      assert_close(g_out[JN(slot, 1)], g_npos[best][1] / 100.0, TOL);
      assert_close(g_out[JN(slot, 2)], -g_npos[best][0] / 100.0, TOL);
      assert_close(g_out[JN(slot, 3)], sqrt((double)bk) / 100.0, TOL);
    }
    for (int i = JN(slot, 0); i < JT(0); ++i) assert_close(g_out[i], 0.0, 0);
  }
}

static void test_ranges_on_random_inputs(void **state) {
  (void)state;
  for (int rep = 0; rep < 500; ++rep) {
    float packed[JP_SIZE];
    jp_input_t u;
    for (int i = 0; i < JP_SIZE; ++i) packed[i] = rng_uniform(-200.0f, 200.0f);
    packed[JP_AT_N_NFZ] = packed[JP_AT_N_NB] = packed[JP_AT_N_UAV] = packed[JP_AT_N_NODES] = 0.0f;
    packed[4] = rng_uniform(-1.0f, 1.0f);
    packed[5] = rng_uniform(-1.0f, 1.0f);
    packed[8] = 1.5f;
    packed[9] = rng_uniform(0.5f, 10.0f);
    packed[10] = rng_uniform(1.0f, 400.0f);
    packed[11] = rng_uniform(0.0f, 1000.0f);
    packed[12] = rng_uniform(0.0f, 500.0f);
    jp_unpack(packed, &u);
    u.in.n_nfz = 0;
    u.in.n_neighbours = rng_u32() % (UAVJAM_MAX_NEIGHBOURS + 1u);
    for (uint32_t i = 0; i < UAVJAM_MAX_NEIGHBOURS && i < JP_NB; ++i) u.nb[i].radius_m = 1.5f;
    u.in.n_uav = rng_u32() % (UAVJAM_TAU + 1u);
    u.in.n_nodes = rng_u32() % (JP_NODES + 1u);
    assert_int_equal(uavjam_jammer_features_build(&u.in, g_out, N), N);
    for (int i = 0; i < N; ++i) {
      assert_true(isfinite(g_out[i]));
      assert_true(g_out[i] >= -4.0f && g_out[i] <= 4.0f);
    }
  }
}

static void test_bad_input_refused(void **state) {
  (void)state;
  uavjam_jfeat_in_t in, bad;
  scene(&in);
  in.n_uav = 1;
  in.n_nodes = 1;
  g_nrem[0] = 1.0f;
  for (int i = 0; i < N + 8; ++i) g_out[i] = 7.0f;
#define REFUSED(expr, code)                                                   \
  do {                                                                        \
    assert_int_equal((expr), (code));                                         \
    for (int i_ = 0; i_ < N + 8; ++i_) assert_close(g_out[i_], 7.0, 0);      \
  } while (0)
  REFUSED(uavjam_jammer_features_build(NULL, g_out, N), UAVJAM_EINVAL);
  assert_int_equal(uavjam_jammer_features_build(&in, NULL, N), UAVJAM_EINVAL);
  REFUSED(uavjam_jammer_features_build(&in, g_out, N - 1), UAVJAM_ESCRATCH);
  bad = in; bad.vmax_mps = 0.0f; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.deadline_s = 0.0f; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.height_diff_m = -1.0f; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.elapsed_s = -1.0f; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.pos_m[0] = 2e6f; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.pos_m[1] = NAN; REFUSED(build(&bad), UAVJAM_ENONFINITE);
  bad = in; bad.vel_mps[0] = INFINITY; REFUSED(build(&bad), UAVJAM_ENONFINITE);
  bad = in; bad.n_uav = UAVJAM_TAU + 1u; REFUSED(build(&bad), UAVJAM_ERANGE);
  bad = in; bad.n_nodes = UAVJAM_MAX_NODES + 1u; REFUSED(build(&bad), UAVJAM_ERANGE);
  bad = in; bad.n_nfz = UAVJAM_MAX_NFZ + 1u; REFUSED(build(&bad), UAVJAM_ERANGE);
  bad = in; bad.n_neighbours = UAVJAM_MAX_NEIGHBOURS + 1u; REFUSED(build(&bad), UAVJAM_ERANGE);
  bad = in; bad.uav_pos_m = NULL; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.node_remaining = NULL; REFUSED(build(&bad), UAVJAM_EINVAL);
  bad = in; bad.n_nfz = 1; bad.nfz = NULL; REFUSED(build(&bad), UAVJAM_EINVAL);
  g_upos[0][0] = NAN; REFUSED(build(&in), UAVJAM_ENONFINITE); g_upos[0][0] = 0.0f;
  g_npos[0][1] = INFINITY; REFUSED(build(&in), UAVJAM_ENONFINITE); g_npos[0][1] = 0.0f;
  in.n_nfz = 1;
  g_nfz[0] = (uavjam_rect_t){{5.0f, 5.0f}, {1.0f, 8.0f}}; REFUSED(build(&in), UAVJAM_EINVAL);
  in.n_nfz = 0;
  in.n_neighbours = 1;
  g_nb[0].radius_m = -1.0f; REFUSED(build(&in), UAVJAM_EINVAL);
  g_nb[0].radius_m = 1.5f;
  assert_int_equal(build(&in), N); /* and the same input, repaired, is accepted */
#undef REFUSED
}

/* The jammer layout has its own builder: the UAV's builder and the onboard context refuse it. */
static void test_other_entry_points_refuse_the_jammer_layout(void **state) {
  (void)state;
  uavjam_feat_in_t fin;
  memset(&fin, 0, sizeof fin);
  fin.vmax_mps = 3.0f;
  fin.deadline_s = 100.0f;
  assert_int_equal(uavjam_features_build(&fin, UAVJAM_LAYOUT_JAMMER, g_out, N + 8), UAVJAM_EINVAL);
  uavjam_mission_t m;
  uint32_t field = 0;
  assert_int_equal(uavjam_mission_default(&m), UAVJAM_OK);
  m.n_nodes = 1;
  m.node_data[0] = 10.0f;
  m.dest_m[0] = 45.0f;
  m.dest_m[1] = 45.0f;
  assert_int_equal(uavjam_mission_check(&m, NULL, &field), UAVJAM_OK);
  m.layout = UAVJAM_LAYOUT_JAMMER;
  assert_int_equal(uavjam_mission_check(&m, NULL, &field), UAVJAM_EINVAL);
  assert_int_equal(field, UAVJAM_FIELD_LAYOUT);
}

/* make golden-jammer: the generator's inputs give the generator's features, bit for bit, on this build. */
static void test_golden_vectors(void **state) {
  (void)state;
  assert_int_equal(GOLDEN_J_IN, JP_SIZE);
  assert_int_equal(GOLDEN_J_OUT, N);
  for (int c = 0; c < GOLDEN_J_N; ++c) {
    jp_input_t u;
    jp_unpack(golden_jin[c], &u);
    assert_int_equal(uavjam_jammer_features_build(&u.in, g_out, N), N);
    for (int i = 0; i < N; ++i) {
      if (memcmp(&g_out[i], &golden_jout[c][i], sizeof(float)) != 0) {
        fail_msg("case %d feature %d: %a, golden %a", c, i, (double)g_out[i], (double)golden_jout[c][i]);
      }
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_size_and_offsets),
      cmocka_unit_test(test_hash_stable_and_distinct),
      cmocka_unit_test(test_known_answer),
      cmocka_unit_test(test_node_order_from_the_typical_uav),
      cmocka_unit_test(test_node_order_random_against_a_reference),
      cmocka_unit_test(test_ranges_on_random_inputs),
      cmocka_unit_test(test_bad_input_refused),
      cmocka_unit_test(test_other_entry_points_refuse_the_jammer_layout),
      cmocka_unit_test(test_golden_vectors),
  };
  return cmocka_run_group_tests_name("jammer feature layout", tests, NULL, NULL);
}
