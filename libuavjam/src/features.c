/* State parameterisation (see features.h for the layout). */
#include "uavjam/features.h"

#include <string.h>

#include "uavjam/mathf.h"

#define UJ_STR2(x) #x
#define UJ_STR(x) UJ_STR2(x)

#define UJ_DESC_COMMON                                                                      \
  " own=" UJ_STR(UAVJAM_FEAT_OWN) " nfz=" UJ_STR(UAVJAM_FEAT_NFZ) "x" UJ_STR(                \
      UAVJAM_FEAT_NFZ_W) " nb=" UJ_STR(UAVJAM_FEAT_NEIGHBOURS) "x" UJ_STR(UAVJAM_FEAT_NB_W)   \
      " nodes=" UJ_STR(UAVJAM_FEAT_NODES) "x" UJ_STR(UAVJAM_FEAT_NODE_W) " time=" UJ_STR(     \
          UAVJAM_FEAT_TIME) " norm=" UJ_STR(UAVJAM_FEAT_POS_NORM_M) "," UJ_STR(              \
          UAVJAM_FEAT_AREA_NORM_M) "," UJ_STR(UAVJAM_FEAT_SENSE_NORM_M) "," UJ_STR(          \
          UAVJAM_FEAT_RADIUS_NORM_M) "," UJ_STR(UAVJAM_FEAT_SPEED_NORM_MPS) "," UJ_STR(      \
          UAVJAM_FEAT_DATA_NORM) "," UJ_STR(UAVJAM_FEAT_RSRP_REF_W) "," UJ_STR(              \
          UAVJAM_FEAT_RSRP_LOG2_NORM)

static const char k_desc_base[] = "uavjam.features.v1 layout=base" UJ_DESC_COMMON;
static const char k_desc_ijdef[] = "uavjam.features.v1 layout=ijdef" UJ_DESC_COMMON
    " jam=" UJ_STR(UAVJAM_TAU) "x" UJ_STR(UAVJAM_FEAT_JAM_W);

static const char k_desc_jammer[] = "uavjam.features.v1 layout=jammer" UJ_DESC_COMMON
    " uav=" UJ_STR(UAVJAM_TAU) "x" UJ_STR(UAVJAM_FEAT_JUAV_W) " jnodes=" UJ_STR(UAVJAM_FEAT_NODES) "x" UJ_STR(
        UAVJAM_FEAT_JNODE_W);

const char *uavjam_features_descriptor(uint32_t layout) {
  if (layout == UAVJAM_LAYOUT_BASE) return k_desc_base;
  if (layout == UAVJAM_LAYOUT_IJDEF) return k_desc_ijdef;
  if (layout == UAVJAM_LAYOUT_JAMMER) return k_desc_jammer;
  return NULL;
}

uint32_t uavjam_features_hash(uint32_t layout) {
  const char *s = uavjam_features_descriptor(layout);
  uint32_t h = 2166136261u;
  if (!s) return 0u;
  while (*s) {
    h ^= (uint32_t)(unsigned char)*s++;
    h *= 16777619u;
  }
  return h;
}

uint32_t uavjam_features_size(uint32_t layout) {
  if (layout == UAVJAM_LAYOUT_BASE) return UAVJAM_FEAT_N_BASE;
  if (layout == UAVJAM_LAYOUT_IJDEF) return UAVJAM_FEAT_N_IJDEF;
  if (layout == UAVJAM_LAYOUT_JAMMER) return UAVJAM_FEAT_N_JAMMER;
  return 0u;
}

static float clipf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Frame: x along u (unit vector to the destination). */
typedef struct {
  float ux, uy;
} frame_t;

static void to_frame(const frame_t *f, float wx, float wy, float *fx, float *fy) {
  *fx = wx * f->ux + wy * f->uy;
  *fy = -wx * f->uy + wy * f->ux;
}

/* Offsets (nx, ny) from the UAV to the nearest point of each no-fly zone. */
typedef struct {
  float nx[UAVJAM_MAX_NFZ > 0 ? UAVJAM_MAX_NFZ : 1], ny[UAVJAM_MAX_NFZ > 0 ? UAVJAM_MAX_NFZ : 1];
} nfz_near_t;

/* What next_nearest orders: no-fly zones (by their nearest point), sensed UAVs, active nodes. */
enum { UJ_NEAR_NFZ, UJ_NEAR_NEIGHBOUR, UJ_NEAR_NODE };

/* Nearest first without sort buffers (they were most of uavjam_step's stack): each slot takes the
 * next element in ascending (key, index) order after the previous slot's, the order of a stable sort
 * by key. Keys are squared distances recomputed with the same float operations every time, so the
 * order is the same bit for bit; silent nodes are left out. O(n * slots) keys, no call through a
 * pointer (the static stack analysis of make size sees every call).
 * On entry (*k, *j) is the previous pick (*j == n: none yet); on return the next one. 0 when none is left. */
static int next_nearest(const uavjam_feat_in_t *in, const nfz_near_t *nn, int kind, uint32_t n, float *k,
                        uint32_t *j) {
  uint32_t i, best = n;
  float bk = 0.0f;
  for (i = 0; i < n; ++i) {
    float dx, dy, ki;
    if (kind == UJ_NEAR_NFZ) {
      dx = nn->nx[i];
      dy = nn->ny[i];
    } else if (kind == UJ_NEAR_NEIGHBOUR) {
      dx = in->neighbours[i].pos_m[0] - in->pos_m[0];
      dy = in->neighbours[i].pos_m[1] - in->pos_m[1];
    } else {
      if (!(in->node_remaining[i] > 0.0f)) continue; /* silent node: not in the block */
      dx = in->node_pos_m[i][0] - in->pos_m[0];
      dy = in->node_pos_m[i][1] - in->pos_m[1];
    }
    ki = dx * dx + dy * dy;
    if (*j < n && (ki < *k || (ki == *k && i <= *j))) continue; /* at or before the previous pick */
    if (best == n || ki < bk) { /* strictly smaller: equal keys keep the lower index */
      best = i;
      bk = ki;
    }
  }
  if (best == n) return 0;
  *k = bk;
  *j = best;
  return 1;
}

/* Relative position (dx, dy) in frame, distance and bearing, written as
 * [dx/norm, dy/norm, (extra...), d/norm, bx, by] by the callers. */
static void rel(const frame_t *f, float dx_w, float dy_w, float *fx, float *fy, float *d, float *bx,
                float *by) {
  float dd;
  to_frame(f, dx_w, dy_w, fx, fy);
  dd = uavjam_sqrtf(*fx * *fx + *fy * *fy);
  *d = dd;
  if (dd > 1e-6f) {
    *bx = *fx / dd;
    *by = *fy / dd;
  } else {
    *bx = 0.0f;
    *by = 0.0f;
  }
}

/* The UAV-centric frame: x towards the destination (world x within 1 mm of it); *dg = distance. */
static void make_frame(const uavjam_feat_in_t *in, frame_t *fr, float *dg) {
  const float gx = in->dest_m[0] - in->pos_m[0];
  const float gy = in->dest_m[1] - in->pos_m[1];
  const float d = uavjam_sqrtf(gx * gx + gy * gy);
  *dg = d;
  if (d > 1e-3f) {
    fr->ux = gx / d;
    fr->uy = gy / d;
  } else {
    fr->ux = 1.0f;
    fr->uy = 0.0f;
  }
}

/* Own block: distance to go, velocity and heading in frame, the frame axis, own position, sizes. */
static void build_own(const uavjam_feat_in_t *in, const frame_t *fr, float dg, float *o) {
  float tmp_x, tmp_y;
  o[0] = clipf(dg / UAVJAM_FEAT_POS_NORM_M, 0.0f, 4.0f);
  to_frame(fr, in->vel_mps[0], in->vel_mps[1], &tmp_x, &tmp_y);
  o[1] = clipf(tmp_x / in->vmax_mps, -2.0f, 2.0f);
  o[2] = clipf(tmp_y / in->vmax_mps, -2.0f, 2.0f);
  to_frame(fr, in->heading_unit[0], in->heading_unit[1], &tmp_x, &tmp_y);
  o[3] = clipf(tmp_x, -1.0f, 1.0f);
  o[4] = clipf(tmp_y, -1.0f, 1.0f);
  o[5] = fr->ux;
  o[6] = fr->uy;
  o[7] = clipf(in->pos_m[0] / UAVJAM_FEAT_AREA_NORM_M, -4.0f, 4.0f);
  o[8] = clipf(in->pos_m[1] / UAVJAM_FEAT_AREA_NORM_M, -4.0f, 4.0f);
  o[9] = clipf(in->radius_m / UAVJAM_FEAT_RADIUS_NORM_M, 0.0f, 4.0f);
  o[10] = clipf(in->vmax_mps / UAVJAM_FEAT_SPEED_NORM_MPS, 0.0f, 4.0f);
}

/* No-fly zones: nearest point of each rectangle, nearest first. */
static void build_nfz(const uavjam_feat_in_t *in, const frame_t *fr, float *out) {
  nfz_near_t nn;
  float k = 0.0f;
  uint8_t inside[UAVJAM_MAX_NFZ > 0 ? UAVJAM_MAX_NFZ : 1];
  uint32_t i, j = in->n_nfz;
  for (i = 0; i < in->n_nfz; ++i) {
    const uavjam_rect_t *r = &in->nfz[i];
    float px = clipf(in->pos_m[0], r->min_m[0], r->max_m[0]);
    float py = clipf(in->pos_m[1], r->min_m[1], r->max_m[1]);
    nn.nx[i] = px - in->pos_m[0];
    nn.ny[i] = py - in->pos_m[1];
    inside[i] = (uint8_t)(in->pos_m[0] >= r->min_m[0] && in->pos_m[0] <= r->max_m[0] &&
                          in->pos_m[1] >= r->min_m[1] && in->pos_m[1] <= r->max_m[1]);
  }
  for (i = 0; i < UAVJAM_FEAT_NFZ && next_nearest(in, &nn, UJ_NEAR_NFZ, in->n_nfz, &k, &j); ++i) {
    float fx, fy, d, bx, by;
    float *o = out + UAVJAM_FEAT_OFF_NFZ + i * UAVJAM_FEAT_NFZ_W;
    rel(fr, nn.nx[j], nn.ny[j], &fx, &fy, &d, &bx, &by);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_SENSE_NORM_M, -4.0f, 4.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_SENSE_NORM_M, -4.0f, 4.0f);
    o[3] = clipf(d / UAVJAM_FEAT_SENSE_NORM_M, 0.0f, 4.0f);
    o[4] = inside[j] ? 1.0f : 0.0f;
  }
}

/* Sensed UAVs, nearest first. */
static void build_neighbours(const uavjam_feat_in_t *in, const frame_t *fr, float *out) {
  float k = 0.0f;
  uint32_t i, j = in->n_neighbours;
  for (i = 0; i < UAVJAM_FEAT_NEIGHBOURS && next_nearest(in, NULL, UJ_NEAR_NEIGHBOUR, in->n_neighbours, &k, &j); ++i) {
    const uavjam_neighbour_t *nb = &in->neighbours[j];
    float fx, fy, d, bx, by, vx, vy;
    float *o = out + UAVJAM_FEAT_OFF_NB + i * UAVJAM_FEAT_NB_W;
    rel(fr, nb->pos_m[0] - in->pos_m[0], nb->pos_m[1] - in->pos_m[1], &fx, &fy, &d, &bx, &by);
    to_frame(fr, nb->vel_mps[0], nb->vel_mps[1], &vx, &vy);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_SENSE_NORM_M, -4.0f, 4.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_SENSE_NORM_M, -4.0f, 4.0f);
    o[3] = clipf(vx / in->vmax_mps, -4.0f, 4.0f);
    o[4] = clipf(vy / in->vmax_mps, -4.0f, 4.0f);
    o[5] = clipf(d / UAVJAM_FEAT_SENSE_NORM_M, 0.0f, 4.0f);
    o[6] = bx;
    o[7] = by;
    o[8] = clipf(nb->radius_m / UAVJAM_FEAT_RADIUS_NORM_M, 0.0f, 4.0f);
  }
}

/* Active nodes (data left), nearest first. */
static void build_nodes(const uavjam_feat_in_t *in, const frame_t *fr, float *out) {
  float k = 0.0f;
  uint32_t i, j = in->n_nodes;
  for (i = 0; i < UAVJAM_FEAT_NODES && next_nearest(in, NULL, UJ_NEAR_NODE, in->n_nodes, &k, &j); ++i) {
    float fx, fy, d, bx, by;
    float *o = out + UAVJAM_FEAT_OFF_NODES + i * UAVJAM_FEAT_NODE_W;
    rel(fr, in->node_pos_m[j][0] - in->pos_m[0], in->node_pos_m[j][1] - in->pos_m[1], &fx, &fy, &d, &bx,
        &by);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[3] = clipf(d / UAVJAM_FEAT_POS_NORM_M, 0.0f, 2.0f);
    o[4] = bx;
    o[5] = by;
    o[6] = clipf(in->node_remaining[j] / UAVJAM_FEAT_DATA_NORM, 0.0f, 4.0f);
    o[7] = clipf(uavjam_log2f(in->node_rsrp_w[j] / UAVJAM_FEAT_RSRP_REF_W) / UAVJAM_FEAT_RSRP_LOG2_NORM,
                 -4.0f, 4.0f);
  }
}

/* Time block: time left and slack, both over the deadline. */
static void build_time(const uavjam_feat_in_t *in, float dg, float *o) {
  float left = in->deadline_s - in->elapsed_s;
  o[0] = clipf(left / in->deadline_s, -1.0f, 1.0f);
  o[1] = clipf((left - dg / in->vmax_mps) / in->deadline_s, -1.0f, 1.0f);
}

/* Jammer history (ijdef), newest first. */
static void build_jammer(const uavjam_feat_in_t *in, const frame_t *fr, float *out) {
  uint32_t i;
  for (i = 0; i < in->n_jam; ++i) {
    float fx, fy, d, bx, by;
    float *o = out + UAVJAM_FEAT_OFF_JAM + i * UAVJAM_FEAT_JAM_W;
    rel(fr, in->jam_pos_m[i][0] - in->pos_m[0], in->jam_pos_m[i][1] - in->pos_m[1], &fx, &fy, &d, &bx, &by);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[3] = clipf(d / UAVJAM_FEAT_POS_NORM_M, 0.0f, 2.0f);
    o[4] = in->jam_observed[i] ? 1.0f : 0.0f;
  }
}

/* Counts in range and every array a count needs present. */
static int check_in(const uavjam_feat_in_t *in, uint32_t layout) {
  if (!(in->vmax_mps > 0.0f) || !(in->deadline_s > 0.0f)) return UAVJAM_EINVAL;
  if (in->n_nfz > UAVJAM_MAX_NFZ || in->n_neighbours > UAVJAM_MAX_NEIGHBOURS ||
      in->n_nodes > UAVJAM_MAX_NODES || in->n_jam > UAVJAM_TAU) {
    return UAVJAM_ERANGE;
  }
  if ((in->n_nfz && !in->nfz) || (in->n_neighbours && !in->neighbours) ||
      (in->n_nodes && (!in->node_pos_m || !in->node_remaining || !in->node_rsrp_w)) ||
      (layout == UAVJAM_LAYOUT_IJDEF && in->n_jam && (!in->jam_pos_m || !in->jam_observed))) {
    return UAVJAM_EINVAL;
  }
  return UAVJAM_OK;
}

int uavjam_features_build(const uavjam_feat_in_t *in, uint32_t layout, float *out, uint32_t n_out) {
  uint32_t n_feat = uavjam_features_size(layout);
  frame_t fr;
  float dg;
  int err;

  if (!in || !out || n_feat == 0u || layout == UAVJAM_LAYOUT_JAMMER) return UAVJAM_EINVAL;
  if (n_out < n_feat) return UAVJAM_ESCRATCH;
  err = check_in(in, layout);
  if (err != UAVJAM_OK) return err;
  memset(out, 0, sizeof(float) * n_feat);
  make_frame(in, &fr, &dg);
  build_own(in, &fr, dg, out + UAVJAM_FEAT_OFF_OWN);
  build_nfz(in, &fr, out);
  build_neighbours(in, &fr, out);
  build_nodes(in, &fr, out);
  build_time(in, dg, out + UAVJAM_FEAT_OFF_TIME);
  if (layout == UAVJAM_LAYOUT_IJDEF) build_jammer(in, &fr, out);
  return (int)n_feat;
}

/* ------------------------------------------------------------ layout jammer */

static int finite_in(float x, float lim) { return uavjam_isfinitef(x) && x >= -lim && x <= lim; }

/* Finite, inside the input domain of config.h, counts in range, arrays present. */
static int check_jin(const uavjam_jfeat_in_t *in) {
  uint32_t i;
  const float scal[] = {in->pos_m[0], in->pos_m[1], in->vel_mps[0], in->vel_mps[1], in->heading_unit[0],
                        in->heading_unit[1], in->dest_m[0], in->dest_m[1], in->radius_m, in->vmax_mps,
                        in->deadline_s, in->elapsed_s, in->height_diff_m};
  for (i = 0; i < sizeof scal / sizeof scal[0]; ++i) {
    if (!uavjam_isfinitef(scal[i])) return UAVJAM_ENONFINITE;
  }
  if (!finite_in(in->pos_m[0], UAVJAM_MAX_ABS_POS_M) || !finite_in(in->pos_m[1], UAVJAM_MAX_ABS_POS_M) ||
      !finite_in(in->dest_m[0], UAVJAM_MAX_ABS_POS_M) || !finite_in(in->dest_m[1], UAVJAM_MAX_ABS_POS_M) ||
      !finite_in(in->vel_mps[0], UAVJAM_MAX_ABS_VEL_MPS) || !finite_in(in->vel_mps[1], UAVJAM_MAX_ABS_VEL_MPS) ||
      !finite_in(in->heading_unit[0], 2.0f) || !finite_in(in->heading_unit[1], 2.0f) ||
      !(in->vmax_mps >= UAVJAM_MIN_VMAX_MPS && in->vmax_mps <= UAVJAM_MAX_VMAX_MPS) ||
      !(in->deadline_s > 0.0f && in->deadline_s <= UAVJAM_MAX_DEADLINE_S) ||
      !(in->elapsed_s >= 0.0f && in->elapsed_s <= UAVJAM_MAX_T_S) ||
      !(in->radius_m >= 0.0f && in->radius_m <= UAVJAM_MAX_RADIUS_M) ||
      !(in->height_diff_m >= 0.0f && in->height_diff_m <= UAVJAM_MAX_ABS_POS_M)) {
    return UAVJAM_EINVAL;
  }
  if (in->n_nfz > UAVJAM_MAX_NFZ || in->n_neighbours > UAVJAM_MAX_NEIGHBOURS || in->n_nodes > UAVJAM_MAX_NODES ||
      in->n_uav > UAVJAM_TAU) {
    return UAVJAM_ERANGE;
  }
  if ((in->n_nfz && !in->nfz) || (in->n_neighbours && !in->neighbours) ||
      (in->n_nodes && (!in->node_pos_m || !in->node_remaining)) ||
      (in->n_uav && (!in->uav_pos_m || !in->uav_vel_mps))) {
    return UAVJAM_EINVAL;
  }
  for (i = 0; i < in->n_nfz; ++i) {
    const uavjam_rect_t *r = &in->nfz[i];
    if (!finite_in(r->min_m[0], UAVJAM_MAX_ABS_POS_M) || !finite_in(r->min_m[1], UAVJAM_MAX_ABS_POS_M) ||
        !finite_in(r->max_m[0], UAVJAM_MAX_ABS_POS_M) || !finite_in(r->max_m[1], UAVJAM_MAX_ABS_POS_M)) {
      return uavjam_isfinitef(r->min_m[0] + r->min_m[1] + r->max_m[0] + r->max_m[1]) ? UAVJAM_EINVAL
                                                                                  : UAVJAM_ENONFINITE;
    }
    if (!(r->min_m[0] <= r->max_m[0] && r->min_m[1] <= r->max_m[1])) return UAVJAM_EINVAL;
  }
  for (i = 0; i < in->n_neighbours; ++i) {
    const uavjam_neighbour_t *nb = &in->neighbours[i];
    if (!uavjam_isfinitef(nb->pos_m[0]) || !uavjam_isfinitef(nb->pos_m[1]) || !uavjam_isfinitef(nb->vel_mps[0]) ||
        !uavjam_isfinitef(nb->vel_mps[1]) || !uavjam_isfinitef(nb->radius_m)) {
      return UAVJAM_ENONFINITE;
    }
    if (!finite_in(nb->pos_m[0], UAVJAM_MAX_ABS_POS_M) || !finite_in(nb->pos_m[1], UAVJAM_MAX_ABS_POS_M) ||
        !finite_in(nb->vel_mps[0], UAVJAM_MAX_ABS_VEL_MPS) || !finite_in(nb->vel_mps[1], UAVJAM_MAX_ABS_VEL_MPS) ||
        !(nb->radius_m >= 0.0f && nb->radius_m <= UAVJAM_MAX_RADIUS_M)) {
      return UAVJAM_EINVAL;
    }
  }
  for (i = 0; i < in->n_uav; ++i) {
    if (!uavjam_isfinitef(in->uav_pos_m[i][0]) || !uavjam_isfinitef(in->uav_pos_m[i][1]) ||
        !uavjam_isfinitef(in->uav_vel_mps[i][0]) || !uavjam_isfinitef(in->uav_vel_mps[i][1])) {
      return UAVJAM_ENONFINITE;
    }
    if (!finite_in(in->uav_pos_m[i][0], UAVJAM_MAX_ABS_POS_M) || !finite_in(in->uav_pos_m[i][1], UAVJAM_MAX_ABS_POS_M) ||
        !finite_in(in->uav_vel_mps[i][0], UAVJAM_MAX_ABS_VEL_MPS) ||
        !finite_in(in->uav_vel_mps[i][1], UAVJAM_MAX_ABS_VEL_MPS)) {
      return UAVJAM_EINVAL;
    }
  }
  for (i = 0; i < in->n_nodes; ++i) {
    if (!uavjam_isfinitef(in->node_pos_m[i][0]) || !uavjam_isfinitef(in->node_pos_m[i][1]) ||
        !uavjam_isfinitef(in->node_remaining[i])) {
      return UAVJAM_ENONFINITE;
    }
    if (!finite_in(in->node_pos_m[i][0], UAVJAM_MAX_ABS_POS_M) || !finite_in(in->node_pos_m[i][1], UAVJAM_MAX_ABS_POS_M)) {
      return UAVJAM_EINVAL;
    }
  }
  return UAVJAM_OK;
}

/* The typical UAV's history, newest first, in the jammer's current frame. */
static void build_juav(const uavjam_jfeat_in_t *in, const frame_t *fr, float *out) {
  uint32_t i;
  for (i = 0; i < in->n_uav; ++i) {
    float fx, fy, d, bx, by, vx, vy;
    float *o = out + UAVJAM_FEAT_OFF_JUAV + i * UAVJAM_FEAT_JUAV_W;
    rel(fr, in->uav_pos_m[i][0] - in->pos_m[0], in->uav_pos_m[i][1] - in->pos_m[1], &fx, &fy, &d, &bx, &by);
    to_frame(fr, in->uav_vel_mps[i][0], in->uav_vel_mps[i][1], &vx, &vy);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[3] = clipf(d / UAVJAM_FEAT_POS_NORM_M, 0.0f, 2.0f);
    o[4] = clipf(vx / in->vmax_mps, -4.0f, 4.0f);
    o[5] = clipf(vy / in->vmax_mps, -4.0f, 4.0f);
    o[6] = clipf(in->height_diff_m / UAVJAM_FEAT_POS_NORM_M, 0.0f, 4.0f);
  }
}

/* Active nodes nearest to the typical UAV (ref) first: position from the jammer, distance and bearing from ref. */
static void build_jnodes(const uavjam_jfeat_in_t *in, const frame_t *fr, float *out) {
  uavjam_feat_in_t v; /* next_nearest's view: the reference point and the nodes */
  float k = 0.0f;
  uint32_t i, j = in->n_nodes;
  memset(&v, 0, sizeof v);
  if (in->n_uav > 0u) {
    v.pos_m[0] = in->uav_pos_m[0][0];
    v.pos_m[1] = in->uav_pos_m[0][1];
  } else {
    v.pos_m[0] = in->pos_m[0];
    v.pos_m[1] = in->pos_m[1];
  }
  v.n_nodes = in->n_nodes;
  v.node_pos_m = in->node_pos_m;
  v.node_remaining = in->node_remaining;
  for (i = 0; i < UAVJAM_FEAT_NODES && next_nearest(&v, NULL, UJ_NEAR_NODE, in->n_nodes, &k, &j); ++i) {
    float fx, fy, d, bx, by, ux, uy, dv, bvx, bvy;
    float *o = out + UAVJAM_FEAT_OFF_JNODES + i * UAVJAM_FEAT_JNODE_W;
    rel(fr, in->node_pos_m[j][0] - in->pos_m[0], in->node_pos_m[j][1] - in->pos_m[1], &fx, &fy, &d, &bx, &by);
    rel(fr, in->node_pos_m[j][0] - v.pos_m[0], in->node_pos_m[j][1] - v.pos_m[1], &ux, &uy, &dv, &bvx, &bvy);
    o[0] = 1.0f;
    o[1] = clipf(fx / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[2] = clipf(fy / UAVJAM_FEAT_POS_NORM_M, -2.0f, 2.0f);
    o[3] = clipf(dv / UAVJAM_FEAT_POS_NORM_M, 0.0f, 2.0f);
    o[4] = bvx;
    o[5] = bvy;
  }
}

int uavjam_jammer_features_build(const uavjam_jfeat_in_t *in, float *out, uint32_t n_out) {
  /* The blocks the jammer shares with `base` (own, no-fly zones, neighbours, time) come from the base
   * builder itself, with the jammer as its aircraft and no nodes: one copy of that code, and its
   * helpers keep their single caller (inlined there: the stack of uavjam_step stays as it was). */
  uavjam_feat_in_t v;
  float base[UAVJAM_FEAT_N_BASE];
  frame_t fr;
  int err;

  if (!in || !out) return UAVJAM_EINVAL;
  if (n_out < UAVJAM_FEAT_N_JAMMER) return UAVJAM_ESCRATCH;
  err = check_jin(in);
  if (err != UAVJAM_OK) return err;
  memset(&v, 0, sizeof v);
  memcpy(v.pos_m, in->pos_m, sizeof v.pos_m);
  memcpy(v.vel_mps, in->vel_mps, sizeof v.vel_mps);
  memcpy(v.heading_unit, in->heading_unit, sizeof v.heading_unit);
  memcpy(v.dest_m, in->dest_m, sizeof v.dest_m);
  v.radius_m = in->radius_m;
  v.vmax_mps = in->vmax_mps;
  v.deadline_s = in->deadline_s;
  v.elapsed_s = in->elapsed_s;
  v.n_nfz = in->n_nfz;
  v.nfz = in->nfz;
  v.n_neighbours = in->n_neighbours;
  v.neighbours = in->neighbours;
  err = uavjam_features_build(&v, UAVJAM_LAYOUT_BASE, base, UAVJAM_FEAT_N_BASE);
  if (err < 0) return err; /* not reached: check_jin accepted the input */
  memset(out, 0, sizeof(float) * UAVJAM_FEAT_N_JAMMER);
  memcpy(out, base, sizeof(float) * UAVJAM_FEAT_OFF_NODES); /* own, no-fly zones, neighbours */
  memcpy(out + UAVJAM_FEAT_OFF_JTIME, base + UAVJAM_FEAT_OFF_TIME, sizeof(float) * UAVJAM_FEAT_TIME);
  fr.ux = base[UAVJAM_FEAT_OFF_OWN + 5]; /* the frame axis, as the own block reports it */
  fr.uy = base[UAVJAM_FEAT_OFF_OWN + 6];
  build_juav(in, &fr, out);
  build_jnodes(in, &fr, out);
  return (int)UAVJAM_FEAT_N_JAMMER;
}
