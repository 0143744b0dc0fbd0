/* Benchmark of one decision, uavjam_step (features + scheduling + ledger + jammer
 * filter + policy forward pass + action decode), for 10 nodes and 2 neighbours.
 *   bench_step time            median ns per step over repeated batches, every case
 *   bench_step count L P       runs 1000 steps of layout L (base|ijdef) with policy P once,
 *                              for callgrind
 * P: none (no policy: hover), q16 (libuavjam/policies/none_d100.h: int8 weights, int16
 * activations), q8 (the int8 test fixture test_q8.h) or f32 (the same policy's folded
 * float32 model, generated into build/bench by `make bench`). Inputs are precomputed so that
 * only the library is measured. Reports come once per control step (dt_s), so that every
 * step is a decision (the rate contract holds the command between decisions). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "uavjam/uavjam.h"
#include "none_d100.h"
#include "test_q8.h"
#include "none_d100_f32.h"
#include "bench_inputs.h"

#define N_STEPS 1000

static uavjam_sensor_t g_sensor[N_STEPS];
static uavjam_radio_t g_radio[N_STEPS];
static uavjam_mission_t g_mission;
static uavjam_ctx_t g_ctx;

static void setup(uint32_t layout) { uj_bench_inputs(layout, N_STEPS, &g_mission, g_sensor, g_radio); }

static const uavjam_model_t *g_model;

static const uavjam_model_t *policy_by_name(const char *p) {
  if (strcmp(p, "q16") == 0) return &uavjam_policy_none_d100;
  if (strcmp(p, "q8") == 0) return &uavjam_policy_test_q8;
  if (strcmp(p, "f32") == 0) return &uavjam_policy_none_d100_f32;
  return NULL;
}

static void init_ctx(void) {
  if (uavjam_init(&g_ctx, &g_mission, g_model) != UAVJAM_OK) exit(2);
}

static uint32_t run_batch(void) {
  uavjam_cmd_t cmd;
  uint32_t acc = 0;
  int i;
  for (i = 0; i < N_STEPS; ++i) {
    if (uavjam_step(&g_ctx, &g_sensor[i], &g_radio[i], &cmd) != UAVJAM_OK) exit(3);
    if (cmd.flags & UAVJAM_CMD_HELD) exit(4); /* a held command is not a decision: the figures would mix them */
    acc += cmd.action + (uint32_t)cmd.sched_node;
  }
  return acc;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "time";
  uint32_t layouts[2] = {UAVJAM_LAYOUT_BASE, UAVJAM_LAYOUT_IJDEF};
  const char *names[2] = {"base", "ijdef"};
  /* the policies are trained on the base layout; the ijdef case runs without one */
  static const struct { int layout; const char *policy; } cases[] = {
      {0, "none"}, {1, "none"}, {0, "q16"}, {0, "q8"}, {0, "f32"}};
  size_t c;
  int l;
  volatile uint32_t sink = 0;
  if (strcmp(mode, "count") == 0) {
    l = (argc > 2 && strcmp(argv[2], "ijdef") == 0) ? 1 : 0;
    g_model = policy_by_name(argc > 3 ? argv[3] : "none");
    setup(layouts[l]);
    init_ctx();
    sink += run_batch();
    printf("layout %s, policy %s: %d steps\n", names[l], g_model ? g_model->name : "none", N_STEPS);
    return sink == 0xffffffffu;
  }
  for (c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    l = cases[c].layout;
    g_model = policy_by_name(cases[c].policy);
    setup(layouts[l]);
    {
      enum { REPS = 41 };
      double ns[REPS];
      int r;
      for (r = 0; r < 3; ++r) {
        init_ctx();
        sink += run_batch(); /* warm-up */
      }
      for (r = 0; r < REPS; ++r) {
        struct timespec t0, t1;
        init_ctx();
        clock_gettime(CLOCK_MONOTONIC, &t0);
        sink += run_batch();
        clock_gettime(CLOCK_MONOTONIC, &t1);
        ns[r] = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / N_STEPS;
      }
      qsort(ns, REPS, sizeof ns[0], cmp_d);
      printf("time %s %s median_ns %.0f p10_ns %.0f p90_ns %.0f batches %d steps %d\n", names[l],
             cases[c].policy, ns[REPS / 2], ns[REPS / 10], ns[REPS * 9 / 10], REPS, N_STEPS);
    }
  }
  return sink == 0xffffffffu;
}
