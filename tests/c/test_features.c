/*
 * CMocka tests of the feature builder (features.h): layout sizes and hashes,
 * the UAV-centric frame, ordering, padding, clipping, normalisation and the
 * ijdef jammer block. Every offset comes from the UAVJAM_FEAT_OFF_* macros;
 * expected values are worked out by hand or by a double-precision reference
 * written here from the header's text.
 */
#include "test_util.h"

#include <stdio.h>

#define TOL 2e-5

/* Default-config sizes, written out (11 + 4*5 + 4*9 + 10*8 + 2 and + 5*5). */
#if UAVJAM_FEAT_NFZ == 4 && UAVJAM_FEAT_NEIGHBOURS == 4 && UAVJAM_FEAT_NODES == 10 && \
    UAVJAM_TAU == 5
#define DEFAULT_CONFIG 1
#else
#define DEFAULT_CONFIG 0
#endif

/* Slot offsets inside each block (from the header's description). */
#define OWN(i) (UAVJAM_FEAT_OFF_OWN + (i))
#define NFZ(s, i) (UAVJAM_FEAT_OFF_NFZ + (s) * UAVJAM_FEAT_NFZ_W + (i))
#define NB(s, i) (UAVJAM_FEAT_OFF_NB + (s) * UAVJAM_FEAT_NB_W + (i))
#define NODE(s, i) (UAVJAM_FEAT_OFF_NODES + (s) * UAVJAM_FEAT_NODE_W + (i))
#define TIME(i) (UAVJAM_FEAT_OFF_TIME + (i))
#define JAM(r, i) (UAVJAM_FEAT_OFF_JAM + (r) * UAVJAM_FEAT_JAM_W + (i))

/* ---------------------------------------------------------------- inputs */

static uavjam_rect_t g_nfz[UAVJAM_MAX_NFZ];
static uavjam_neighbour_t g_nb[UAVJAM_MAX_NEIGHBOURS];
static float g_node_pos[UAVJAM_MAX_NODES][2];
static float g_node_rem[UAVJAM_MAX_NODES];
static float g_node_rsrp[UAVJAM_MAX_NODES];
static float g_jam_pos[UAVJAM_TAU][2];
static uint8_t g_jam_obs[UAVJAM_TAU];
static float g_out[UAVJAM_OBS_MAX + 8];
static float g_out2[UAVJAM_OBS_MAX + 8];
static double g_ref[UAVJAM_OBS_MAX];

static void base_input(uavjam_feat_in_t *in) {
  memset(in, 0, sizeof *in);
  memset(g_nfz, 0, sizeof g_nfz);
  memset(g_nb, 0, sizeof g_nb);
  memset(g_node_pos, 0, sizeof g_node_pos);
  memset(g_node_rem, 0, sizeof g_node_rem);
  memset(g_node_rsrp, 0, sizeof g_node_rsrp);
  memset(g_jam_pos, 0, sizeof g_jam_pos);
  memset(g_jam_obs, 0, sizeof g_jam_obs);
  in->pos_m[0] = 0.0f;
  in->pos_m[1] = 0.0f;
  in->vel_mps[0] = 0.0f;
  in->vel_mps[1] = 0.0f;
  in->heading_unit[0] = 1.0f;
  in->heading_unit[1] = 0.0f;
  in->dest_m[0] = 0.0f;
  in->dest_m[1] = 10.0f;
  in->radius_m = 1.5f;
  in->vmax_mps = 3.0f;
  in->deadline_s = 100.0f;
  in->elapsed_s = 30.0f;
  in->nfz = g_nfz;
  in->neighbours = g_nb;
  in->node_pos_m = (const float(*)[2])g_node_pos;
  in->node_remaining = g_node_rem;
  in->node_rsrp_w = g_node_rsrp;
  in->jam_pos_m = (const float(*)[2])g_jam_pos;
  in->jam_observed = g_jam_obs;
}

static int build(const uavjam_feat_in_t *in, uint32_t layout, float *out) {
  memset(out, 0x7f, sizeof g_out); /* garbage: the builder must write every slot */
  return uavjam_features_build(in, layout, out, UAVJAM_OBS_MAX + 8);
}

static void assert_zero_range(const float *x, int from, int to) {
  for (int i = from; i < to; ++i)
    if (x[i] != 0.0f) fail_msg("feature %d = %.9g, expected 0 (absent slot)", i, (double)x[i]);
}

/* ------------------------------------------------ double reference builder */

static double clipd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

typedef struct {
  double ux, uy;
} frame_t;

static void to_frame(const frame_t *f, double vx, double vy, double *fx, double *fy) {
  *fx = vx * f->ux + vy * f->uy;
  *fy = -vx * f->uy + vy * f->ux;
}

/* Sort indices by key ascending (insertion sort, stable). */
static void sort_by(int *idx, const double *key, int n) {
  for (int i = 1; i < n; ++i) {
    int v = idx[i];
    int j = i - 1;
    while (j >= 0 && key[idx[j]] > key[v]) {
      idx[j + 1] = idx[j];
      --j;
    }
    idx[j + 1] = v;
  }
}

/* Reference of the header's description. Not for inputs whose NFZ contains the UAV
 * (the header does not say where the "nearest point" is then) and not for zero
 * distances (bearing undefined). */
static int ref_build(const uavjam_feat_in_t *in, uint32_t layout, double *x) {
  int n = layout == UAVJAM_LAYOUT_IJDEF ? UAVJAM_FEAT_N_IJDEF : UAVJAM_FEAT_N_BASE;
  for (int i = 0; i < n; ++i) x[i] = 0.0;
  double px = in->pos_m[0], py = in->pos_m[1];
  double gx = in->dest_m[0] - px, gy = in->dest_m[1] - py;
  double dg = sqrt(gx * gx + gy * gy);
  frame_t f = {1.0, 0.0};
  if (dg >= 1e-3) {
    f.ux = gx / dg;
    f.uy = gy / dg;
  }
  double vmax = in->vmax_mps, fx, fy;
  x[OWN(0)] = clipd(dg / UAVJAM_FEAT_POS_NORM_M, 0, 4);
  to_frame(&f, in->vel_mps[0], in->vel_mps[1], &fx, &fy);
  x[OWN(1)] = clipd(fx / vmax, -2, 2);
  x[OWN(2)] = clipd(fy / vmax, -2, 2);
  to_frame(&f, in->heading_unit[0], in->heading_unit[1], &fx, &fy);
  x[OWN(3)] = fx;
  x[OWN(4)] = fy;
  x[OWN(5)] = f.ux;
  x[OWN(6)] = f.uy;
  x[OWN(7)] = clipd(px / UAVJAM_FEAT_AREA_NORM_M, -4, 4);
  x[OWN(8)] = clipd(py / UAVJAM_FEAT_AREA_NORM_M, -4, 4);
  x[OWN(9)] = clipd(in->radius_m / UAVJAM_FEAT_RADIUS_NORM_M, 0, 4);
  x[OWN(10)] = clipd(vmax / UAVJAM_FEAT_SPEED_NORM_MPS, 0, 4);

  int idx[64] = {0};
  double key[64] = {0};
  /* no-fly zones */
  for (uint32_t i = 0; i < in->n_nfz; ++i) {
    const uavjam_rect_t *r = &in->nfz[i];
    double nx = clipd(px, r->min_m[0], r->max_m[0]), ny = clipd(py, r->min_m[1], r->max_m[1]);
    key[i] = sqrt((nx - px) * (nx - px) + (ny - py) * (ny - py));
    idx[i] = (int)i;
  }
  sort_by(idx, key, (int)in->n_nfz);
  for (uint32_t s = 0; s < in->n_nfz && s < UAVJAM_FEAT_NFZ; ++s) {
    const uavjam_rect_t *r = &in->nfz[idx[s]];
    double nx = clipd(px, r->min_m[0], r->max_m[0]), ny = clipd(py, r->min_m[1], r->max_m[1]);
    to_frame(&f, nx - px, ny - py, &fx, &fy);
    x[NFZ(s, 0)] = 1;
    x[NFZ(s, 1)] = clipd(fx / UAVJAM_FEAT_SENSE_NORM_M, -4, 4);
    x[NFZ(s, 2)] = clipd(fy / UAVJAM_FEAT_SENSE_NORM_M, -4, 4);
    x[NFZ(s, 3)] = clipd(key[idx[s]] / UAVJAM_FEAT_SENSE_NORM_M, 0, 4);
    x[NFZ(s, 4)] = (px > r->min_m[0] && px < r->max_m[0] && py > r->min_m[1] && py < r->max_m[1]);
  }
  /* neighbours */
  for (uint32_t i = 0; i < in->n_neighbours; ++i) {
    double rx = in->neighbours[i].pos_m[0] - px, ry = in->neighbours[i].pos_m[1] - py;
    key[i] = sqrt(rx * rx + ry * ry);
    idx[i] = (int)i;
  }
  sort_by(idx, key, (int)in->n_neighbours);
  for (uint32_t s = 0; s < in->n_neighbours && s < UAVJAM_FEAT_NEIGHBOURS; ++s) {
    const uavjam_neighbour_t *nb = &in->neighbours[idx[s]];
    double rx = nb->pos_m[0] - px, ry = nb->pos_m[1] - py, d = key[idx[s]];
    x[NB(s, 0)] = 1;
    to_frame(&f, rx, ry, &fx, &fy);
    x[NB(s, 1)] = clipd(fx / UAVJAM_FEAT_SENSE_NORM_M, -4, 4);
    x[NB(s, 2)] = clipd(fy / UAVJAM_FEAT_SENSE_NORM_M, -4, 4);
    x[NB(s, 6)] = fx / d;
    x[NB(s, 7)] = fy / d;
    to_frame(&f, nb->vel_mps[0], nb->vel_mps[1], &fx, &fy);
    x[NB(s, 3)] = clipd(fx / vmax, -4, 4);
    x[NB(s, 4)] = clipd(fy / vmax, -4, 4);
    x[NB(s, 5)] = clipd(d / UAVJAM_FEAT_SENSE_NORM_M, 0, 4);
    x[NB(s, 8)] = clipd(nb->radius_m / UAVJAM_FEAT_RADIUS_NORM_M, 0, 4);
  }
  /* active nodes */
  int na = 0;
  for (uint32_t i = 0; i < in->n_nodes; ++i) {
    if (!(in->node_remaining[i] > 0.0f)) continue;
    double rx = in->node_pos_m[i][0] - px, ry = in->node_pos_m[i][1] - py;
    key[i] = sqrt(rx * rx + ry * ry);
    idx[na++] = (int)i;
  }
  sort_by(idx, key, na);
  for (int s = 0; s < na && s < UAVJAM_FEAT_NODES; ++s) {
    int i = idx[s];
    double rx = in->node_pos_m[i][0] - px, ry = in->node_pos_m[i][1] - py, d = key[i];
    to_frame(&f, rx, ry, &fx, &fy);
    x[NODE(s, 0)] = 1;
    x[NODE(s, 1)] = clipd(fx / UAVJAM_FEAT_POS_NORM_M, -2, 2);
    x[NODE(s, 2)] = clipd(fy / UAVJAM_FEAT_POS_NORM_M, -2, 2);
    x[NODE(s, 3)] = clipd(d / UAVJAM_FEAT_POS_NORM_M, 0, 2);
    x[NODE(s, 4)] = fx / d;
    x[NODE(s, 5)] = fy / d;
    x[NODE(s, 6)] = clipd(in->node_remaining[i] / UAVJAM_FEAT_DATA_NORM, 0, 4);
    double ratio = (double)in->node_rsrp_w[i] / (double)UAVJAM_FEAT_RSRP_REF_W;
    x[NODE(s, 7)] =
        ratio > 0 ? clipd(log2(ratio) / UAVJAM_FEAT_RSRP_LOG2_NORM, -4, 4) : -4.0;
  }
  /* time */
  double tl = (double)in->deadline_s - (double)in->elapsed_s;
  x[TIME(0)] = clipd(tl / in->deadline_s, -1, 1);
  x[TIME(1)] = clipd((tl - dg / vmax) / in->deadline_s, -1, 1);
  /* jammer */
  if (layout == UAVJAM_LAYOUT_IJDEF) {
    for (uint32_t r = 0; r < in->n_jam; ++r) {
      double rx = in->jam_pos_m[r][0] - px, ry = in->jam_pos_m[r][1] - py;
      double d = sqrt(rx * rx + ry * ry);
      to_frame(&f, rx, ry, &fx, &fy);
      x[JAM(r, 0)] = 1;
      x[JAM(r, 1)] = clipd(fx / UAVJAM_FEAT_POS_NORM_M, -2, 2);
      x[JAM(r, 2)] = clipd(fy / UAVJAM_FEAT_POS_NORM_M, -2, 2);
      x[JAM(r, 3)] = clipd(d / UAVJAM_FEAT_POS_NORM_M, 0, 2);
      x[JAM(r, 4)] = in->jam_observed[r] ? 1 : 0;
    }
  }
  return n;
}

static void assert_matches_ref(const float *x, const double *ref, int n) {
  for (int i = 0; i < n; ++i)
    if (!(fabs((double)x[i] - ref[i]) <= TOL))
      fail_msg("feature %d = %.9g, reference %.9g", i, (double)x[i], ref[i]);
}

static void add_node(uint32_t i, float x, float y, float rem, float rsrp) {
  g_node_pos[i][0] = x;
  g_node_pos[i][1] = y;
  g_node_rem[i] = rem;
  g_node_rsrp[i] = rsrp;
}

static void add_nb(uint32_t i, float x, float y, float vx, float vy, float r) {
  g_nb[i].pos_m[0] = x;
  g_nb[i].pos_m[1] = y;
  g_nb[i].vel_mps[0] = vx;
  g_nb[i].vel_mps[1] = vy;
  g_nb[i].radius_m = r;
}

static void set_rect(uint32_t i, float x0, float y0, float x1, float y1) {
  g_nfz[i].min_m[0] = x0;
  g_nfz[i].min_m[1] = y0;
  g_nfz[i].max_m[0] = x1;
  g_nfz[i].max_m[1] = y1;
}

/* ------------------------------------------------------------------ tests */

static void test_layout_sizes(void **state) {
  (void)state;
  assert_int_equal(UAVJAM_FEAT_OFF_OWN, 0);
  assert_int_equal(UAVJAM_FEAT_OFF_NFZ, UAVJAM_FEAT_OWN);
  assert_int_equal(UAVJAM_FEAT_OFF_NB, UAVJAM_FEAT_OWN + UAVJAM_FEAT_NFZ * 5);
  assert_int_equal(UAVJAM_FEAT_OFF_NODES,
                   UAVJAM_FEAT_OWN + UAVJAM_FEAT_NFZ * 5 + UAVJAM_FEAT_NEIGHBOURS * 9);
  assert_int_equal(UAVJAM_FEAT_OFF_TIME, UAVJAM_FEAT_OFF_NODES + UAVJAM_FEAT_NODES * 8);
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_BASE), UAVJAM_FEAT_N_BASE);
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_IJDEF), UAVJAM_FEAT_N_IJDEF);
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_IJDEF) - uavjam_features_size(UAVJAM_LAYOUT_BASE),
                   UAVJAM_TAU * 5);
#if DEFAULT_CONFIG
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_BASE), 149);
  assert_int_equal(uavjam_features_size(UAVJAM_LAYOUT_IJDEF), 174);
#endif
  assert_true(UAVJAM_OBS_MAX >= UAVJAM_FEAT_N_IJDEF);
  assert_int_equal(uavjam_features_size(3), 0);
  assert_int_equal(uavjam_features_size(0xffffffffu), 0);
}

static uint32_t fnv1a32(const char *s) {
  uint32_t h = 2166136261u;
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    h ^= *p;
    h *= 16777619u;
  }
  return h;
}

static void test_layout_hashes(void **state) {
  (void)state;
  const char *db = uavjam_features_descriptor(UAVJAM_LAYOUT_BASE);
  const char *dj = uavjam_features_descriptor(UAVJAM_LAYOUT_IJDEF);
  assert_non_null(db);
  assert_non_null(dj);
  assert_true(strlen(db) > 0);
  assert_true(strlen(dj) > 0);
  assert_true(strcmp(db, dj) != 0);
  uint32_t hb = uavjam_features_hash(UAVJAM_LAYOUT_BASE);
  uint32_t hj = uavjam_features_hash(UAVJAM_LAYOUT_IJDEF);
  assert_true(hb != 0u);
  assert_true(hj != 0u);
  assert_true(hb != hj);
  assert_int_equal(hb, fnv1a32(db));
  assert_int_equal(hj, fnv1a32(dj));
  /* stable across calls */
  assert_int_equal(uavjam_features_hash(UAVJAM_LAYOUT_BASE), hb);
  assert_int_equal(uavjam_features_hash(3), 0);
  assert_null(uavjam_features_descriptor(3));
}

/* UAV at (0, 0), destination (0, 10): u = (0, 1); a world vector v maps to
 * (v.u, -v_x u_y + v_y u_x) = (v_y, -v_x). */
static void test_frame_rotation(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.vel_mps[0] = 1.0f; /* frame (2, -1) */
  in.vel_mps[1] = 2.0f;
  in.heading_unit[0] = 1.0f; /* frame (0, -1) */
  in.heading_unit[1] = 0.0f;
  in.n_nodes = 2;
  add_node(0, 0.0f, 5.0f, 5.0f, 8e-6f);   /* frame (5, 0), distance 5 */
  add_node(1, -3.0f, 0.0f, 2.0f, 1e-6f);  /* frame (0, +3), distance 3 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);

  const float *x = g_out;
  assert_close(x[OWN(0)], 10.0 / 100.0, TOL);
  assert_close(x[OWN(1)], 2.0 / 3.0, TOL);
  assert_close(x[OWN(2)], -1.0 / 3.0, TOL);
  assert_close(x[OWN(3)], 0.0, TOL);
  assert_close(x[OWN(4)], -1.0, TOL);
  assert_close(x[OWN(5)], 0.0, TOL);
  assert_close(x[OWN(6)], 1.0, TOL);
  assert_close(x[OWN(7)], 0.0, TOL);
  assert_close(x[OWN(8)], 0.0, TOL);
  assert_close(x[OWN(9)], 1.5 / 5.0, TOL);
  assert_close(x[OWN(10)], 3.0 / 5.0, TOL);

  /* nearest first: node 1 at (-3, 0) -> frame (0, +3) */
  assert_close(x[NODE(0, 0)], 1.0, 0.0);
  assert_close(x[NODE(0, 1)], 0.0, TOL);
  assert_close(x[NODE(0, 2)], 3.0 / 100.0, TOL);
  assert_close(x[NODE(0, 3)], 3.0 / 100.0, TOL);
  assert_close(x[NODE(0, 4)], 0.0, TOL);
  assert_close(x[NODE(0, 5)], 1.0, TOL);
  assert_close(x[NODE(0, 6)], 2.0 / 10.0, TOL);
  assert_close(x[NODE(0, 7)], 0.0, TOL); /* rsrp = RSRP_REF: log2(1) = 0 */
  /* node 0 at (0, 5) -> frame (5, 0) */
  assert_close(x[NODE(1, 0)], 1.0, 0.0);
  assert_close(x[NODE(1, 1)], 5.0 / 100.0, TOL);
  assert_close(x[NODE(1, 2)], 0.0, TOL);
  assert_close(x[NODE(1, 3)], 5.0 / 100.0, TOL);
  assert_close(x[NODE(1, 4)], 1.0, TOL);
  assert_close(x[NODE(1, 5)], 0.0, TOL);
  assert_close(x[NODE(1, 6)], 5.0 / 10.0, TOL);
  assert_close(x[NODE(1, 7)], 3.0 / 8.0, TOL); /* rsrp = 8 x RSRP_REF */
  assert_zero_range(x, NODE(2, 0), UAVJAM_FEAT_OFF_TIME);
  /* nothing else present */
  assert_zero_range(x, UAVJAM_FEAT_OFF_NFZ, UAVJAM_FEAT_OFF_NODES);
  /* time left 70 of 100; slack (70 - 10/3) / 100 */
  assert_close(x[TIME(0)], 0.7, TOL);
  assert_close(x[TIME(1)], (70.0 - 10.0 / 3.0) / 100.0, TOL);

  /* Destination straight along -x from a UAV off the origin: u = (-1, 0), frame
   * x = -world x, frame y = -world y. */
  base_input(&in);
  in.pos_m[0] = 20.0f;
  in.pos_m[1] = -10.0f;
  in.dest_m[0] = -30.0f;
  in.dest_m[1] = -10.0f;
  in.n_nodes = 1;
  add_node(0, 24.0f, -7.0f, 1.0f, 1e-6f); /* rel (4, 3) -> frame (-4, -3) */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(x[OWN(0)], 0.5, TOL);
  assert_close(x[OWN(5)], -1.0, TOL);
  assert_close(x[OWN(6)], 0.0, TOL);
  assert_close(x[OWN(7)], 20.0 / 50.0, TOL);
  assert_close(x[OWN(8)], -10.0 / 50.0, TOL);
  assert_close(x[OWN(3)], -1.0, TOL); /* heading (1, 0) world */
  assert_close(x[OWN(4)], 0.0, TOL);
  assert_close(x[NODE(0, 1)], -0.04, TOL);
  assert_close(x[NODE(0, 2)], -0.03, TOL);
  assert_close(x[NODE(0, 3)], 0.05, TOL);
  assert_close(x[NODE(0, 4)], -0.8, TOL);
  assert_close(x[NODE(0, 5)], -0.6, TOL);
}

/* Destination within 1 mm of the UAV: the frame is the world frame. */
static void test_frame_degenerate(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.pos_m[0] = 5.0f;
  in.pos_m[1] = 5.0f;
  in.dest_m[0] = 5.0f;
  in.dest_m[1] = 5.0005f;
  in.vel_mps[0] = 0.0f;
  in.vel_mps[1] = 1.5f;
  in.n_nodes = 1;
  add_node(0, 5.0f, 9.0f, 3.0f, 1e-6f); /* rel (0, 4) */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  const float *x = g_out;
  assert_close(x[OWN(0)], 0.0, 1e-5);
  assert_close(x[OWN(1)], 0.0, TOL);
  assert_close(x[OWN(2)], 0.5, TOL);
  assert_close(x[OWN(3)], 1.0, TOL);
  assert_close(x[OWN(4)], 0.0, TOL);
  assert_close(x[OWN(5)], 1.0, TOL);
  assert_close(x[OWN(6)], 0.0, TOL);
  assert_close(x[NODE(0, 1)], 0.0, TOL);
  assert_close(x[NODE(0, 2)], 0.04, TOL);
  assert_close(x[NODE(0, 4)], 0.0, TOL);
  assert_close(x[NODE(0, 5)], 1.0, TOL);
}

/* A full scene in a rotated frame (u = (0.6, 0.8)) against the double reference. */
static void test_general_scene_reference(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.pos_m[0] = 10.0f;
  in.pos_m[1] = -20.0f;
  in.dest_m[0] = 40.0f; /* rel (30, 40): d = 50, u = (0.6, 0.8) */
  in.dest_m[1] = 20.0f;
  in.vel_mps[0] = 1.2f;
  in.vel_mps[1] = -0.7f;
  in.heading_unit[0] = 0.8f;
  in.heading_unit[1] = -0.6f;
  in.radius_m = 1.5f;
  in.vmax_mps = 3.0f;
  in.elapsed_s = 42.0f;
  in.n_nfz = 2;
  set_rect(0, 20.0f, -30.0f, 30.0f, -25.0f); /* nearest point (20, -25) */
  set_rect(1, -5.0f, -18.0f, 2.0f, -10.0f);  /* nearest point (2, -18) */
  in.n_neighbours = 3;
  add_nb(0, 25.0f, -15.0f, -1.0f, 2.0f, 1.5f);
  add_nb(1, 5.0f, -22.0f, 0.5f, 0.5f, 1.0f);
  add_nb(2, 12.0f, -8.0f, 3.0f, -1.0f, 2.5f);
  in.n_nodes = 7;
  add_node(0, 30.0f, 10.0f, 10.0f, 2e-6f);
  add_node(1, 12.0f, -25.0f, 0.0f, 5e-5f); /* silent */
  add_node(2, -20.0f, -30.0f, 7.5f, 3e-7f);
  add_node(3, 15.0f, -12.0f, 2.25f, 1.5e-5f);
  add_node(4, 0.0f, 0.0f, 4.0f, 1e-7f);
  add_node(5, 11.0f, -21.0f, -1.0f, 9e-5f); /* silent (negative) */
  add_node(6, -1.0f, -45.0f, 0.5f, 6e-7f);
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_BASE, g_ref), UAVJAM_FEAT_N_BASE);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_BASE);

  /* spot checks worked by hand: node 3 is nearest (rel (5, 8), d = sqrt(89)),
   * frame (5*0.6 + 8*0.8, -5*0.8 + 8*0.6) = (9.4, 0.8) */
  assert_close(g_out[NODE(0, 1)], 0.094, TOL);
  assert_close(g_out[NODE(0, 2)], 0.008, TOL);
  assert_close(g_out[NODE(0, 3)], sqrt(89.0) / 100.0, TOL);
  assert_close(g_out[NODE(0, 6)], 0.225, TOL);
  /* neighbour 1 is nearest: rel (-5, -2) -> frame (-4.6, 2.8) / 25 */
  assert_close(g_out[NB(0, 1)], -4.6 / 25.0, TOL);
  assert_close(g_out[NB(0, 2)], 2.8 / 25.0, TOL);
  /* its velocity (0.5, 0.5) -> frame (0.7, -0.1) / vmax */
  assert_close(g_out[NB(0, 3)], 0.7 / 3.0, TOL);
  assert_close(g_out[NB(0, 4)], -0.1 / 3.0, TOL);
  assert_close(g_out[NB(0, 8)], 1.0 / 5.0, TOL);
  /* 5 active nodes: slots 5.. empty */
  assert_zero_range(g_out, NODE(5, 0), UAVJAM_FEAT_OFF_TIME);
  /* own velocity (1.2, -0.7) -> frame (0.16, -1.38) / 3 */
  assert_close(g_out[OWN(1)], 0.16 / 3.0, TOL);
  assert_close(g_out[OWN(2)], -1.38 / 3.0, TOL);
  /* time left 58 s, slack (58 - 50/3) / 100 */
  assert_close(g_out[TIME(0)], 0.58, TOL);
  assert_close(g_out[TIME(1)], (58.0 - 50.0 / 3.0) / 100.0, TOL);
}

/* Nodes nearest first, silent nodes left out, absent slots all zero. */
static void test_node_order_silent_padding(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.dest_m[0] = 50.0f; /* u = (1, 0): frame = world */
  in.dest_m[1] = 0.0f;
  in.n_nodes = 5;
  add_node(0, 20.0f, 0.0f, 1.0f, 1e-6f);   /* d 20 */
  add_node(1, 0.0f, 5.0f, 0.0f, 1e-3f);    /* d 5, silent */
  add_node(2, 0.0f, -10.0f, 2.0f, 1e-6f);  /* d 10 */
  add_node(3, -30.0f, 0.0f, -2.0f, 1e-6f); /* d 30, silent */
  add_node(4, 0.0f, 40.0f, 4.0f, 1e-6f);   /* d 40 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  const float *x = g_out;
  assert_close(x[NODE(0, 0)], 1.0, 0.0);
  assert_close(x[NODE(0, 6)], 0.2, TOL);
  assert_close(x[NODE(0, 2)], -0.1, TOL);
  assert_close(x[NODE(1, 0)], 1.0, 0.0);
  assert_close(x[NODE(1, 6)], 0.1, TOL);
  assert_close(x[NODE(1, 1)], 0.2, TOL);
  assert_close(x[NODE(2, 0)], 1.0, 0.0);
  assert_close(x[NODE(2, 6)], 0.4, TOL);
  assert_close(x[NODE(2, 2)], 0.4, TOL);
  assert_zero_range(x, NODE(3, 0), UAVJAM_FEAT_OFF_TIME);

  /* all silent: the node block is entirely zero */
  for (int i = 0; i < 5; ++i) g_node_rem[i] = 0.0f;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_zero_range(g_out, UAVJAM_FEAT_OFF_NODES, UAVJAM_FEAT_OFF_TIME);
}

/* More active nodes than slots: the nearest UAVJAM_FEAT_NODES are kept, in order. */
static void test_more_nodes_than_slots(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.dest_m[0] = 50.0f;
  in.dest_m[1] = 0.0f;
  const uint32_t n = UAVJAM_FEAT_NODES + 3 <= UAVJAM_MAX_NODES ? UAVJAM_FEAT_NODES + 3
                                                               : UAVJAM_MAX_NODES;
  in.n_nodes = n;
  /* node i at distance 2 * (n - i) along a spread of directions; remaining = distance / 10 */
  for (uint32_t i = 0; i < n; ++i) {
    double d = 2.0 * (double)(n - i);
    double a = 0.7 * (double)i;
    add_node(i, (float)(d * cos(a)), (float)(d * sin(a)), (float)(d / 10.0), 1e-6f);
  }
  /* plus a silent node nearer than all of them, which must not take a slot */
  if (n < UAVJAM_MAX_NODES) {
    add_node(n, 0.5f, 0.0f, 0.0f, 1e-3f);
    in.n_nodes = n + 1;
  }
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_BASE, g_ref), UAVJAM_FEAT_N_BASE);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_BASE);
  for (uint32_t s = 0; s < UAVJAM_FEAT_NODES && s < n; ++s) {
    /* slot s holds the node at distance 2 (s + 1) */
    assert_close(g_out[NODE(s, 0)], 1.0, 0.0);
    assert_close(g_out[NODE(s, 3)], 2.0 * (s + 1) / 100.0, TOL);
    assert_close(g_out[NODE(s, 6)], 2.0 * (s + 1) / 100.0, TOL);
  }
}

/* Neighbours nearest first and padded; more than the slots keeps the nearest. */
static void test_neighbours(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.dest_m[0] = 50.0f;
  in.dest_m[1] = 0.0f;
  in.n_neighbours = 2;
  add_nb(0, 0.0f, 12.0f, 0.0f, -3.0f, 1.5f); /* d 12 */
  add_nb(1, -6.0f, 8.0f, 1.5f, 0.0f, 2.0f);  /* d 10 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  const float *x = g_out;
  /* slot 0 = neighbour 1 */
  assert_close(x[NB(0, 0)], 1.0, 0.0);
  assert_close(x[NB(0, 1)], -6.0 / 25.0, TOL);
  assert_close(x[NB(0, 2)], 8.0 / 25.0, TOL);
  assert_close(x[NB(0, 3)], 0.5, TOL);
  assert_close(x[NB(0, 4)], 0.0, TOL);
  assert_close(x[NB(0, 5)], 10.0 / 25.0, TOL);
  assert_close(x[NB(0, 6)], -0.6, TOL);
  assert_close(x[NB(0, 7)], 0.8, TOL);
  assert_close(x[NB(0, 8)], 2.0 / 5.0, TOL);
  /* slot 1 = neighbour 0 */
  assert_close(x[NB(1, 0)], 1.0, 0.0);
  assert_close(x[NB(1, 1)], 0.0, TOL);
  assert_close(x[NB(1, 2)], 12.0 / 25.0, TOL);
  assert_close(x[NB(1, 3)], 0.0, TOL);
  assert_close(x[NB(1, 4)], -1.0, TOL);
  assert_close(x[NB(1, 5)], 12.0 / 25.0, TOL);
  assert_close(x[NB(1, 6)], 0.0, TOL);
  assert_close(x[NB(1, 7)], 1.0, TOL);
  assert_close(x[NB(1, 8)], 1.5 / 5.0, TOL);
  assert_zero_range(x, NB(2, 0), UAVJAM_FEAT_OFF_NODES);

  /* more neighbours than slots: the nearest UAVJAM_FEAT_NEIGHBOURS, nearest first */
  const uint32_t n = UAVJAM_MAX_NEIGHBOURS;
  in.n_neighbours = n;
  for (uint32_t i = 0; i < n; ++i) {
    float d = 3.0f * (float)(n - i); /* index 0 farthest */
    add_nb(i, 0.0f, -d, 0.1f * (float)i, 0.0f, 0.5f + 0.1f * (float)i);
  }
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_BASE, g_ref), UAVJAM_FEAT_N_BASE);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_BASE);
  for (uint32_t s = 0; s < UAVJAM_FEAT_NEIGHBOURS && s < n; ++s) {
    uint32_t i = n - 1 - s;
    assert_close(x[NB(s, 5)], 3.0 * (s + 1) / 25.0, TOL);
    assert_close(x[NB(s, 8)], (0.5 + 0.1 * i) / 5.0, TOL);
  }
}

/* No-fly zones: nearest point, distance, inside flag, nearest first, padding. */
static void test_nfz(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.dest_m[0] = 50.0f; /* frame = world */
  in.dest_m[1] = 0.0f;
  in.n_nfz = 2;
  set_rect(0, -10.0f, 3.0f, -6.0f, 8.0f); /* nearest point (-6, 3), d = sqrt(45) */
  set_rect(1, 5.0f, -2.0f, 10.0f, 2.0f);  /* nearest point (5, 0), d = 5 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  const float *x = g_out;
  assert_close(x[NFZ(0, 0)], 1.0, 0.0);
  assert_close(x[NFZ(0, 1)], 5.0 / 25.0, TOL);
  assert_close(x[NFZ(0, 2)], 0.0, TOL);
  assert_close(x[NFZ(0, 3)], 5.0 / 25.0, TOL);
  assert_close(x[NFZ(0, 4)], 0.0, 0.0);
  assert_close(x[NFZ(1, 0)], 1.0, 0.0);
  assert_close(x[NFZ(1, 1)], -6.0 / 25.0, TOL);
  assert_close(x[NFZ(1, 2)], 3.0 / 25.0, TOL);
  assert_close(x[NFZ(1, 3)], sqrt(45.0) / 25.0, TOL);
  assert_close(x[NFZ(1, 4)], 0.0, 0.0);
  assert_zero_range(x, NFZ(2, 0), UAVJAM_FEAT_OFF_NB);

  /* rotated frame: destination (0, 10) -> u = (0, 1); (5, 0) -> frame (0, -5) */
  in.dest_m[0] = 0.0f;
  in.dest_m[1] = 10.0f;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(x[NFZ(0, 1)], 0.0, TOL);
  assert_close(x[NFZ(0, 2)], -5.0 / 25.0, TOL);
  assert_close(x[NFZ(1, 1)], 3.0 / 25.0, TOL);  /* (-6, 3) -> (3, 6) */
  assert_close(x[NFZ(1, 2)], 6.0 / 25.0, TOL);

  /* inside a zone: flag set; that zone (distance 0 or to its border, 1 m here) is nearest */
  in.dest_m[0] = 50.0f;
  in.dest_m[1] = 0.0f;
  in.n_nfz = 3;
  set_rect(2, -1.0f, -1.0f, 1.0f, 1.0f);
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(x[NFZ(0, 0)], 1.0, 0.0);
  assert_close(x[NFZ(0, 4)], 1.0, 0.0);
  assert_true(x[NFZ(0, 3)] >= 0.0f && x[NFZ(0, 3)] <= 1.0f / 25.0f + 1e-6f);
  assert_close(x[NFZ(1, 3)], 5.0 / 25.0, TOL);
  assert_close(x[NFZ(1, 4)], 0.0, 0.0);
  assert_close(x[NFZ(2, 3)], sqrt(45.0) / 25.0, TOL);
  assert_close(x[NFZ(2, 4)], 0.0, 0.0);
  assert_zero_range(x, NFZ(3, 0), UAVJAM_FEAT_OFF_NB);
}

/* Time left: (deadline - elapsed) / deadline, negative after the deadline, clipped. */
static void test_time_left(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in); /* d_goal = 10, vmax = 3, deadline 100 */
  static const struct {
    float elapsed;
    double t0, t1;
  } cases[] = {
      {0.0f, 1.0, (100.0 - 10.0 / 3.0) / 100.0},
      {30.0f, 0.7, (70.0 - 10.0 / 3.0) / 100.0},
      {98.0f, 0.02, (2.0 - 10.0 / 3.0) / 100.0},
      {120.0f, -0.2, (-20.0 - 10.0 / 3.0) / 100.0},
      {250.0f, -1.0, -1.0},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    in.elapsed_s = cases[k].elapsed;
    assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
    assert_close(g_out[TIME(0)], cases[k].t0, TOL);
    assert_close(g_out[TIME(1)], cases[k].t1, TOL);
  }
  /* a far goal makes the slack clip at -1 while time left is still positive */
  in.elapsed_s = 10.0f;
  in.dest_m[1] = 400.0f; /* 400 / 3 s needed, 90 s left */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(g_out[TIME(0)], 0.9, TOL);
  assert_close(g_out[TIME(1)], -0.4333333333, TOL);
  in.dest_m[1] = 900.0f;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(g_out[TIME(1)], -1.0, TOL);
}

/* Far and large values are clipped to the documented ranges. */
static void test_clipping(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.pos_m[0] = 300.0f; /* / 50 = 6 -> 4 */
  in.pos_m[1] = -260.0f; /* -5.2 -> -4 */
  in.dest_m[0] = 800.0f; /* d_goal = 500 -> 5 -> 4; u = (1, 0) */
  in.dest_m[1] = -260.0f;
  in.vel_mps[0] = 9.0f;   /* / 3 = 3 -> 2 */
  in.vel_mps[1] = -7.5f;  /* -2.5 -> -2 */
  in.radius_m = 30.0f;    /* 6 -> 4 */
  in.n_nfz = 1;
  set_rect(0, 400.0f, -600.0f, 420.0f, -500.0f); /* nearest (400, -500): rel (100, -240) */
  in.n_neighbours = 1;
  add_nb(0, 420.0f, -260.0f, 15.0f, -14.0f, 25.0f); /* rel (120, 0): 4.8 -> 4; vel 5 -> 4 */
  in.n_nodes = 2;
  add_node(0, 600.0f, -260.0f, 50.0f, 1e6f); /* rel (300, 0): 3 -> 2; data 5 -> 4; rsrp -> 4 */
  add_node(1, 100.0f, -260.0f, 1.0f, 0.0f);  /* rel (-200, 0): -2; rsrp 0 -> -4 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  const float *x = g_out;
  assert_close(x[OWN(0)], 4.0, TOL);
  assert_close(x[OWN(1)], 2.0, TOL);
  assert_close(x[OWN(2)], -2.0, TOL); /* frame (9, -7.5) / 3 = (3, -2.5) -> (2, -2) */
  assert_close(x[OWN(7)], 4.0, TOL);
  assert_close(x[OWN(8)], -4.0, TOL);
  assert_close(x[OWN(9)], 4.0, TOL);
  assert_close(x[NFZ(0, 1)], 4.0, TOL);
  assert_close(x[NFZ(0, 2)], -4.0, TOL);
  assert_close(x[NFZ(0, 3)], 4.0, TOL);
  assert_close(x[NB(0, 1)], 4.0, TOL);
  assert_close(x[NB(0, 2)], 0.0, TOL);
  assert_close(x[NB(0, 3)], 4.0, TOL);
  assert_close(x[NB(0, 4)], -4.0, TOL);
  assert_close(x[NB(0, 5)], 4.0, TOL);
  assert_close(x[NB(0, 6)], 1.0, TOL);
  assert_close(x[NB(0, 8)], 4.0, TOL);
  /* nearer node (200 m) first */
  assert_close(x[NODE(0, 1)], -2.0, TOL);
  assert_close(x[NODE(0, 3)], 2.0, TOL);
  assert_close(x[NODE(0, 4)], -1.0, TOL);
  assert_close(x[NODE(0, 7)], -4.0, TOL);
  assert_close(x[NODE(1, 1)], 2.0, TOL);
  assert_close(x[NODE(1, 3)], 2.0, TOL);
  assert_close(x[NODE(1, 6)], 4.0, TOL);
  assert_close(x[NODE(1, 7)], 4.0, TOL);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_BASE, g_ref), UAVJAM_FEAT_N_BASE);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_BASE);
  for (int i = 0; i < UAVJAM_FEAT_N_BASE; ++i) assert_true(fabsf(g_out[i]) <= 4.0f);
}

/* rsrp feature = log2(rsrp / RSRP_REF) / RSRP_LOG2_NORM. */
static void test_rsrp_feature(void **state) {
  (void)state;
  static const float rsrp[] = {8e-6f, 2.5e-7f, 3e-7f, 1e-6f, 1e-3f, 4.2e-9f};
  uavjam_feat_in_t in;
  base_input(&in);
  in.dest_m[0] = 50.0f;
  in.dest_m[1] = 0.0f;
  for (size_t k = 0; k < sizeof rsrp / sizeof rsrp[0]; ++k) {
    in.n_nodes = 1;
    add_node(0, 10.0f, 0.0f, 1.0f, rsrp[k]);
    assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
    double expect = log2((double)rsrp[k] / 1e-6) / 8.0;
    assert_close(g_out[NODE(0, 7)], expect, TOL);
  }
  /* worked values */
  add_node(0, 10.0f, 0.0f, 1.0f, 8e-6f);
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(g_out[NODE(0, 7)], 0.375, TOL);
  add_node(0, 10.0f, 0.0f, 1.0f, 2.5e-7f);
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(g_out[NODE(0, 7)], -0.25, TOL);
  add_node(0, 10.0f, 0.0f, 1.0f, 1e-3f); /* log2(1000) / 8 = 1.2457 */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  assert_close(g_out[NODE(0, 7)], 1.24572, 1e-4);
}

/* ijdef: base followed by the jammer rows, newest first, with the observed flag. */
static void test_ijdef_jammer_block(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in); /* UAV (0, 0), destination (0, 10): frame (v_y, -v_x) */
  in.n_nodes = 1;
  add_node(0, 4.0f, 4.0f, 3.0f, 2e-6f);
  in.n_jam = 3;
  g_jam_pos[0][0] = -6.0f; /* newest: estimated; frame (8, 6), d 10 */
  g_jam_pos[0][1] = 8.0f;
  g_jam_obs[0] = 0;
  g_jam_pos[1][0] = 0.0f; /* observed; frame (20, 0) */
  g_jam_pos[1][1] = 20.0f;
  g_jam_obs[1] = 1;
  g_jam_pos[2][0] = 300.0f; /* observed, far: frame (0, -300) -> clipped */
  g_jam_pos[2][1] = 0.0f;
  g_jam_obs[2] = 1;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_IJDEF, g_out), UAVJAM_FEAT_N_IJDEF);
  const float *x = g_out;
  assert_close(x[JAM(0, 0)], 1.0, 0.0);
  assert_close(x[JAM(0, 1)], 0.08, TOL);
  assert_close(x[JAM(0, 2)], 0.06, TOL);
  assert_close(x[JAM(0, 3)], 0.10, TOL);
  assert_close(x[JAM(0, 4)], 0.0, 0.0);
  assert_close(x[JAM(1, 0)], 1.0, 0.0);
  assert_close(x[JAM(1, 1)], 0.20, TOL);
  assert_close(x[JAM(1, 2)], 0.0, TOL);
  assert_close(x[JAM(1, 3)], 0.20, TOL);
  assert_close(x[JAM(1, 4)], 1.0, 0.0);
  assert_close(x[JAM(2, 0)], 1.0, 0.0);
  assert_close(x[JAM(2, 1)], 0.0, TOL);
  assert_close(x[JAM(2, 2)], -2.0, TOL);
  assert_close(x[JAM(2, 3)], 2.0, TOL);
  assert_close(x[JAM(2, 4)], 1.0, 0.0);
  assert_zero_range(x, JAM(3, 0), UAVJAM_FEAT_N_IJDEF);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_IJDEF, g_ref), UAVJAM_FEAT_N_IJDEF);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_IJDEF);

  /* the first N_BASE values of ijdef are exactly the base layout */
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out2), UAVJAM_FEAT_N_BASE);
  assert_memory_equal(g_out, g_out2, UAVJAM_FEAT_N_BASE * sizeof(float));

  /* no jammer rows: the jammer block is all zero */
  in.n_jam = 0;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_IJDEF, g_out), UAVJAM_FEAT_N_IJDEF);
  assert_zero_range(g_out, UAVJAM_FEAT_OFF_JAM, UAVJAM_FEAT_N_IJDEF);

  /* all tau rows */
  in.n_jam = UAVJAM_TAU;
  for (int r = 0; r < UAVJAM_TAU; ++r) {
    g_jam_pos[r][0] = 1.0f + (float)r;
    g_jam_pos[r][1] = 2.0f;
    g_jam_obs[r] = (uint8_t)(r % 2);
  }
  assert_int_equal(build(&in, UAVJAM_LAYOUT_IJDEF, g_out), UAVJAM_FEAT_N_IJDEF);
  assert_int_equal(ref_build(&in, UAVJAM_LAYOUT_IJDEF, g_ref), UAVJAM_FEAT_N_IJDEF);
  assert_matches_ref(g_out, g_ref, UAVJAM_FEAT_N_IJDEF);
}

/* The base layout never carries jammer information. */
static void test_base_has_no_jammer(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.pos_m[0] = 3.0f;
  in.pos_m[1] = -4.0f;
  in.n_nodes = 2;
  add_node(0, 4.0f, 4.0f, 3.0f, 2e-6f);
  add_node(1, -8.0f, 1.0f, 6.0f, 7e-6f);
  in.n_neighbours = 1;
  add_nb(0, 10.0f, 0.0f, 1.0f, 1.0f, 1.5f);
  in.n_jam = 0;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out), UAVJAM_FEAT_N_BASE);
  in.n_jam = 3;
  for (int r = 0; r < 3; ++r) {
    g_jam_pos[r][0] = 2.0f * (float)r;
    g_jam_pos[r][1] = 5.0f;
    g_jam_obs[r] = 1;
  }
  assert_int_equal(build(&in, UAVJAM_LAYOUT_BASE, g_out2), UAVJAM_FEAT_N_BASE);
  assert_memory_equal(g_out, g_out2, UAVJAM_FEAT_N_BASE * sizeof(float));
  /* and the base vector is not longer than N_BASE: a capacity of exactly N_BASE works */
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, g_out2, UAVJAM_FEAT_N_BASE),
                   UAVJAM_FEAT_N_BASE);
  assert_memory_equal(g_out, g_out2, UAVJAM_FEAT_N_BASE * sizeof(float));
}

/* "Every feature is clipped to the range given": also for finite inputs so large that
 * differences and squares overflow float (the builder is documented to assume finite
 * input only). Every value must be finite and inside [-4, 4]. */
static void test_extreme_finite_inputs_stay_in_range(void **state) {
  (void)state;
  /* the edges of the input domain that uavjam_observe enforces (config.h) */
  static const float big[] = {UAVJAM_MAX_ABS_POS_M, -UAVJAM_MAX_ABS_POS_M, 1e5f, -1e5f};
  uavjam_feat_in_t in;
  char what[160];
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      base_input(&in);
      in.pos_m[0] = big[a];
      in.pos_m[1] = 1.0f;
      in.vel_mps[0] = big[b];
      in.n_nfz = 1;
      set_rect(0, -5.0f, -5.0f, 5.0f, 5.0f);
      in.n_neighbours = 1;
      add_nb(0, big[b], 0.0f, big[a], 1.0f, 1.5f);
      in.n_nodes = 2;
      add_node(0, big[b], 0.0f, 3.0f, 3e38f);
      add_node(1, 10.0f, 0.0f, 3e38f, 1e-45f);
      in.n_jam = 2;
      g_jam_pos[0][0] = big[b];
      g_jam_pos[1][1] = big[a];
      g_jam_obs[0] = 1;
      assert_int_equal(build(&in, UAVJAM_LAYOUT_IJDEF, g_out), UAVJAM_FEAT_N_IJDEF);
      for (int i = 0; i < UAVJAM_FEAT_N_IJDEF; ++i) {
        if (!(isfinite(g_out[i]) && fabsf(g_out[i]) <= 4.0f)) {
          snprintf(what, sizeof what, "own x %g, other x %g: feature %d = %g", (double)big[a],
                   (double)big[b], i, (double)g_out[i]);
          fail_msg("%s", what);
        }
      }
    }
  }
}

/* Zero counts with NULL arrays are fine. */
static void test_null_arrays_with_zero_counts(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  in.nfz = NULL;
  in.neighbours = NULL;
  in.node_pos_m = NULL;
  in.node_remaining = NULL;
  in.node_rsrp_w = NULL;
  in.jam_pos_m = NULL;
  in.jam_observed = NULL;
  assert_int_equal(build(&in, UAVJAM_LAYOUT_IJDEF, g_out), UAVJAM_FEAT_N_IJDEF);
  assert_zero_range(g_out, UAVJAM_FEAT_OFF_NFZ, UAVJAM_FEAT_OFF_TIME);
  assert_zero_range(g_out, UAVJAM_FEAT_OFF_JAM, UAVJAM_FEAT_N_IJDEF);
  assert_close(g_out[OWN(0)], 0.1, TOL);
}

static void test_build_errors(void **state) {
  (void)state;
  uavjam_feat_in_t in;
  base_input(&in);
  float *o = g_out;
  assert_int_equal(uavjam_features_build(NULL, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, NULL, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  assert_int_equal(uavjam_features_build(&in, 3u, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_FEAT_N_BASE - 1),
                   UAVJAM_ESCRATCH);
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_IJDEF, o, UAVJAM_FEAT_N_IJDEF - 1),
                   UAVJAM_ESCRATCH);
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_IJDEF, o, 0), UAVJAM_ESCRATCH);
  in.vmax_mps = 0.0f;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  in.vmax_mps = -1.0f;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  base_input(&in);
  in.deadline_s = 0.0f;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  base_input(&in);
  in.n_nodes = UAVJAM_MAX_NODES + 1;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_ERANGE);
  base_input(&in);
  in.n_neighbours = UAVJAM_MAX_NEIGHBOURS + 1;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_ERANGE);
  base_input(&in);
  in.n_nfz = UAVJAM_MAX_NFZ + 1;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_ERANGE);
  base_input(&in);
  in.n_jam = UAVJAM_TAU + 1;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_IJDEF, o, UAVJAM_OBS_MAX), UAVJAM_ERANGE);
  /* NULL arrays with a non-zero count */
  base_input(&in);
  in.n_nodes = 2;
  in.node_pos_m = NULL;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
  base_input(&in);
  in.n_neighbours = 1;
  in.neighbours = NULL;
  assert_int_equal(uavjam_features_build(&in, UAVJAM_LAYOUT_BASE, o, UAVJAM_OBS_MAX), UAVJAM_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layout_sizes),
      cmocka_unit_test(test_layout_hashes),
      cmocka_unit_test(test_frame_rotation),
      cmocka_unit_test(test_frame_degenerate),
      cmocka_unit_test(test_general_scene_reference),
      cmocka_unit_test(test_node_order_silent_padding),
      cmocka_unit_test(test_more_nodes_than_slots),
      cmocka_unit_test(test_neighbours),
      cmocka_unit_test(test_nfz),
      cmocka_unit_test(test_time_left),
      cmocka_unit_test(test_clipping),
      cmocka_unit_test(test_rsrp_feature),
      cmocka_unit_test(test_ijdef_jammer_block),
      cmocka_unit_test(test_base_has_no_jammer),
      cmocka_unit_test(test_extreme_finite_inputs_stay_in_range),
      cmocka_unit_test(test_null_arrays_with_zero_counts),
      cmocka_unit_test(test_build_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
