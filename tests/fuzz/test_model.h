/* The small Q16 test model of the fuzz harnesses (base layout: 149 -> 16 -> 37 actions +
 * value), generated from a fixed seed: thousands of executions per second instead of the
 * trained policy's 75. make_model() fills `model` and checks it. */
#ifndef UJ_FUZZ_TEST_MODEL_H
#define UJ_FUZZ_TEST_MODEL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uavjam/uavjam.h"

#define N_IN 149u
#define N_H 16u
#define N_ACT 37u

static int8_t w0[N_H * N_IN], wa[N_ACT * N_H], wv[N_H];
static int32_t b0[N_H], m0[N_H], ba[N_ACT], ma[N_ACT], bv[1], mv[1];
static int8_t s0[N_H], sa[N_ACT], sv[1];
static float inv[N_IN];
static uavjam_layer_t hid[1];
static uavjam_model_t model;

__attribute__((unused)) static void make_model(void) {
  uint32_t s = 12345u, i;
#define RND() (s = s * 1664525u + 1013904223u, s >> 8)
  for (i = 0; i < N_H * N_IN; ++i) w0[i] = (int8_t)((int32_t)(RND() % 255u) - 127);
  for (i = 0; i < N_ACT * N_H; ++i) wa[i] = (int8_t)((int32_t)(RND() % 255u) - 127);
  for (i = 0; i < N_H; ++i) {
    wv[i] = (int8_t)((int32_t)(RND() % 255u) - 127);
    b0[i] = (int32_t)(RND() % 200001u) - 100000;
    m0[i] = (int32_t)(0x40000000u + (RND() & 0x3fffffffu));
    s0[i] = 38;
  }
  for (i = 0; i < N_ACT; ++i) {
    ba[i] = (int32_t)(RND() % 200001u) - 100000;
    ma[i] = 0x40000000;
    sa[i] = 30;
  }
  bv[0] = 1000;
  mv[0] = 0x40000000;
  sv[0] = 30;
  for (i = 0; i < N_IN; ++i) inv[i] = 16384.0f;
  hid[0] = (uavjam_layer_t){N_IN, N_H, NULL, NULL, w0, b0, m0, s0};
  memset(&model, 0, sizeof model);
  model.magic = UAVJAM_MODEL_MAGIC;
  model.format_version = UAVJAM_MODEL_FORMAT_VERSION;
  model.kind = UAVJAM_MODEL_Q16;
  model.layout_hash = uavjam_features_hash(UAVJAM_LAYOUT_BASE);
  model.n_inputs = N_IN;
  model.n_actions = N_ACT;
  model.n_hidden = 1u;
  model.hidden = hid;
  model.adv = (uavjam_layer_t){N_H, N_ACT, NULL, NULL, wa, ba, ma, sa};
  model.value = (uavjam_layer_t){N_H, 1u, NULL, NULL, wv, bv, mv, sv};
  model.name = "fuzz";
  model.in_scale_inv = inv;
  model.in_bits = 16u;
  model.adv_scale = 1e-3f;
  model.value_scale = 1e-3f;
  if (uavjam_features_size(UAVJAM_LAYOUT_BASE) != N_IN ||
      uavjam_model_check(&model, model.layout_hash, N_IN, N_ACT) != UAVJAM_OK) {
    fprintf(stderr, "fuzz_api: the test model is refused\n");
    abort();
  }
}

#endif
