/* The inputs of the decision benchmarks (tools/bench/step.c on the host, tests/m4/bench.c on the
 * Cortex-M4): a mission of 10 nodes and the two trained no-fly zones, and k steps of sensor and radio
 * reports along a diagonal, 2 neighbours, a jammer seen every other 20 steps, every node active. One
 * report per control step (dt_s), so that every step is a decision, never a held command. Precomputed,
 * so that only the library is measured. Header-only, C99, no heap, no stdio. */
#ifndef UJ_BENCH_INPUTS_H
#define UJ_BENCH_INPUTS_H

#include <stdint.h>
#include <string.h>

#include "uavjam/uavjam.h"

#define UJ_BENCH_NODES 10

static float uj_bench_frand(unsigned *s) {
  *s = *s * 1664525u + 1013904223u;
  return (float)(*s >> 8) / 16777216.0f;
}

/* Fill *mission (feature layout `layout`) and sensor[0..k), radio[0..k). */
static void uj_bench_inputs(uint32_t layout, int k, uavjam_mission_t *mission, uavjam_sensor_t *sensor,
                            uavjam_radio_t *radio) {
  unsigned seed = 12345u;
  int i, n;
  uavjam_mission_default(mission);
  mission->layout = layout;
  mission->n_nodes = UJ_BENCH_NODES;
  for (n = 0; n < UJ_BENCH_NODES; ++n) {
    mission->node_pos_m[n][0] = -30.0f + 60.0f * uj_bench_frand(&seed);
    mission->node_pos_m[n][1] = -30.0f + 60.0f * uj_bench_frand(&seed);
    mission->node_data[n] = 10.0f;
  }
  mission->dest_m[0] = 45.0f;
  mission->dest_m[1] = 45.0f;
  mission->n_nfz = 2;
  mission->nfz[0] = (uavjam_rect_t){{-35.0f, 10.0f}, {-20.0f, 25.0f}};
  mission->nfz[1] = (uavjam_rect_t){{15.0f, -30.0f}, {30.0f, -15.0f}};
  for (i = 0; i < k; ++i) {
    uavjam_sensor_t *s = &sensor[i];
    uavjam_radio_t *r = &radio[i];
    float x = -45.0f + 0.09f * (float)i, y = -45.0f + 0.085f * (float)i;
    memset(s, 0, sizeof *s);
    memset(r, 0, sizeof *r);
    s->seq = (uint32_t)i;
    s->t_s = (float)i * mission->dt_s; /* one report per control step: every step is a decision */
    s->pos_m[0] = x;
    s->pos_m[1] = y;
    s->vel_mps[0] = 2.0f;
    s->vel_mps[1] = 1.5f;
    s->heading_rad = 0.6f;
    s->n_neighbours = 2;
    for (n = 0; n < 2; ++n) {
      s->neighbours[n].pos_m[0] = x + 10.0f * uj_bench_frand(&seed) - 5.0f;
      s->neighbours[n].pos_m[1] = y + 10.0f * uj_bench_frand(&seed) - 5.0f;
      s->neighbours[n].vel_mps[0] = uj_bench_frand(&seed) * 3.0f;
      s->neighbours[n].vel_mps[1] = -uj_bench_frand(&seed) * 3.0f;
      s->neighbours[n].radius_m = 1.5f;
    }
    s->jammer_seen = (uint8_t)(((i / 20) % 2) == 0);
    s->jammer_pos_m[0] = x + 8.0f;
    s->jammer_pos_m[1] = y - 6.0f;
    s->jammer_vel_mps[0] = 1.0f;
    s->jammer_vel_mps[1] = 0.5f;
    r->seq = (uint32_t)i;
    r->n_nodes = UJ_BENCH_NODES;
    for (n = 0; n < UJ_BENCH_NODES; ++n) {
      float dx = mission->node_pos_m[n][0] - x, dy = mission->node_pos_m[n][1] - y;
      r->rsrp_w[n] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 50.0f);
    }
    r->in_w = 1e-6f;
    r->rx_node = i > 0 ? (int32_t)(i % UJ_BENCH_NODES) : UAVJAM_NO_NODE;
    r->rx_data = i > 0 ? 1e-4f : 0.0f; /* nodes stay active: every step does full work */
  }
}

#endif
