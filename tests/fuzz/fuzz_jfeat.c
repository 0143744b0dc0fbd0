/* libFuzzer harness of the jammer feature builder (features.h, uavjam_jammer_features_build): any
 * byte string becomes a uavjam_jfeat_in_t (counts up to one past their limits, floats plausible or
 * special: zeros, extremes, subnormals, infinities, NaN; arrays sometimes NULL). The builder must
 * either refuse (a negative code, the output untouched) or write UAVJAM_FEAT_N_JAMMER features that
 * are all finite and inside [-4, 4], never reading past the counts (ASan) or hitting UB (UBSan). */
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_input.h"
#include "uavjam/features.h"

static void fail(const char *what) {
  fprintf(stderr, "broken promise: %s\n", what);
  abort();
}
#define PROMISE(c, what) \
  do {                   \
    if (!(c)) fail(what); \
  } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static uavjam_rect_t nfz[UAVJAM_MAX_NFZ + 1];
  static uavjam_neighbour_t nb[UAVJAM_MAX_NEIGHBOURS + 1];
  static float upos[UAVJAM_TAU + 1][2], uvel[UAVJAM_TAU + 1][2];
  static float npos[UAVJAM_MAX_NODES + 1][2], nrem[UAVJAM_MAX_NODES + 1];
  static float out[UAVJAM_FEAT_N_JAMMER + 4];
  fz_t f = {data, size};
  uavjam_jfeat_in_t in;
  uint32_t i, n_out;
  uint8_t nulls;
  int r;
  memset(&in, 0, sizeof in);
  in.pos_m[0] = fz_float(&f, -60.0f, 60.0f);
  in.pos_m[1] = fz_float(&f, -60.0f, 60.0f);
  in.vel_mps[0] = fz_float(&f, -4.0f, 4.0f);
  in.vel_mps[1] = fz_float(&f, -4.0f, 4.0f);
  in.heading_unit[0] = fz_float(&f, -1.0f, 1.0f);
  in.heading_unit[1] = fz_float(&f, -1.0f, 1.0f);
  in.dest_m[0] = fz_float(&f, -60.0f, 60.0f);
  in.dest_m[1] = fz_float(&f, -60.0f, 60.0f);
  in.radius_m = fz_float(&f, 0.0f, 3.0f);
  in.vmax_mps = fz_float(&f, 0.0f, 6.0f);
  in.deadline_s = fz_float(&f, 0.0f, 400.0f);
  in.elapsed_s = fz_float(&f, 0.0f, 500.0f);
  in.height_diff_m = fz_float(&f, -5.0f, 60.0f);
  in.n_nfz = fz_u8(&f) % (UAVJAM_MAX_NFZ + 2u);
  in.n_neighbours = fz_u8(&f) % (UAVJAM_MAX_NEIGHBOURS + 2u);
  in.n_uav = fz_u8(&f) % (UAVJAM_TAU + 2u);
  in.n_nodes = fz_u8(&f) % (UAVJAM_MAX_NODES + 2u);
  for (i = 0; i < UAVJAM_MAX_NFZ + 1u; ++i) {
    nfz[i].min_m[0] = fz_float(&f, -60.0f, 60.0f);
    nfz[i].min_m[1] = fz_float(&f, -60.0f, 60.0f);
    nfz[i].max_m[0] = nfz[i].min_m[0] + fz_float(&f, -1.0f, 30.0f);
    nfz[i].max_m[1] = nfz[i].min_m[1] + fz_float(&f, -1.0f, 30.0f);
  }
  for (i = 0; i < UAVJAM_MAX_NEIGHBOURS + 1u; ++i) {
    nb[i].pos_m[0] = fz_float(&f, -60.0f, 60.0f);
    nb[i].pos_m[1] = fz_float(&f, -60.0f, 60.0f);
    nb[i].vel_mps[0] = fz_float(&f, -4.0f, 4.0f);
    nb[i].vel_mps[1] = fz_float(&f, -4.0f, 4.0f);
    nb[i].radius_m = fz_float(&f, 0.0f, 3.0f);
  }
  for (i = 0; i < UAVJAM_TAU + 1u; ++i) {
    upos[i][0] = fz_float(&f, -60.0f, 60.0f);
    upos[i][1] = fz_float(&f, -60.0f, 60.0f);
    uvel[i][0] = fz_float(&f, -4.0f, 4.0f);
    uvel[i][1] = fz_float(&f, -4.0f, 4.0f);
  }
  for (i = 0; i < UAVJAM_MAX_NODES + 1u; ++i) {
    npos[i][0] = fz_float(&f, -40.0f, 40.0f);
    npos[i][1] = fz_float(&f, -40.0f, 40.0f);
    nrem[i] = fz_float(&f, -1.0f, 10.0f);
  }
  nulls = fz_u8(&f);
  in.nfz = (nulls & 1u) ? NULL : nfz;
  in.neighbours = (nulls & 2u) ? NULL : nb;
  in.uav_pos_m = (nulls & 4u) ? NULL : (const float(*)[2])upos;
  in.uav_vel_mps = (nulls & 8u) ? NULL : (const float(*)[2])uvel;
  in.node_pos_m = (nulls & 16u) ? NULL : (const float(*)[2])npos;
  in.node_remaining = (nulls & 32u) ? NULL : nrem;
  n_out = (nulls & 64u) ? UAVJAM_FEAT_N_JAMMER - 1u : UAVJAM_FEAT_N_JAMMER;
  for (i = 0; i < UAVJAM_FEAT_N_JAMMER + 4u; ++i) out[i] = 7.0f;
  r = uavjam_jammer_features_build(&in, out, n_out);
  if (r < 0) {
    for (i = 0; i < UAVJAM_FEAT_N_JAMMER + 4u; ++i) PROMISE(out[i] == 7.0f, "a refused input changed the output");
    return 0;
  }
  PROMISE(r == (int)UAVJAM_FEAT_N_JAMMER, "accepted: the layout's size");
  for (i = 0; i < UAVJAM_FEAT_N_JAMMER; ++i) {
    PROMISE(out[i] == out[i] && out[i] >= -4.0f && out[i] <= 4.0f, "a feature NaN or outside [-4, 4]");
  }
  for (i = UAVJAM_FEAT_N_JAMMER; i < UAVJAM_FEAT_N_JAMMER + 4u; ++i) PROMISE(out[i] == 7.0f, "written past the layout");
  return 0;
}
