/* A uavjam_jfeat_in_t as one flat float array (tests and the golden generator only; not part of
 * libuavjam): the golden vectors of the jammer layout store their inputs in this form, so the test
 * reads exactly what the generator fed the library, whatever random source made it.
 * Order: pos 2, vel 2, heading 2, dest 2, radius, vmax, deadline, elapsed, height_diff,
 * n_nfz, nfz JP_NFZ x 4 (min x, min y, max x, max y), n_neighbours, neighbours JP_NB x 5
 * (pos 2, vel 2, radius), n_uav, uav JP_UAV x 4 (pos 2, vel 2), n_nodes, nodes JP_NODES x 3
 * (pos 2, remaining). Counts are small integers stored exactly as floats. */
#ifndef UAVJAM_JFEAT_PACK_H
#define UAVJAM_JFEAT_PACK_H

#include <string.h>

#include "uavjam/features.h"

#define JP_NFZ UAVJAM_MAX_NFZ
#define JP_NB UAVJAM_MAX_NEIGHBOURS
#define JP_UAV UAVJAM_TAU
#define JP_NODES 14 /* more than the UAVJAM_FEAT_NODES slots, at most UAVJAM_MAX_NODES */
#define JP_SIZE (13 + 1 + JP_NFZ * 4 + 1 + JP_NB * 5 + 1 + JP_UAV * 4 + 1 + JP_NODES * 3)

/* Where the counts are. */
#define JP_AT_N_NFZ 13
#define JP_AT_N_NB (JP_AT_N_NFZ + 1 + JP_NFZ * 4)
#define JP_AT_N_UAV (JP_AT_N_NB + 1 + JP_NB * 5)
#define JP_AT_N_NODES (JP_AT_N_UAV + 1 + JP_UAV * 4)

#if JP_NODES > UAVJAM_MAX_NODES
#error "JP_NODES exceeds UAVJAM_MAX_NODES"
#endif

/* Storage the unpacked input points into. */
typedef struct {
  uavjam_jfeat_in_t in;
  uavjam_rect_t nfz[JP_NFZ > 0 ? JP_NFZ : 1];
  uavjam_neighbour_t nb[JP_NB > 0 ? JP_NB : 1];
  float uav_pos[JP_UAV][2], uav_vel[JP_UAV][2];
  float node_pos[JP_NODES][2], node_rem[JP_NODES];
} jp_input_t;

static inline void jp_unpack(const float *p, jp_input_t *o) {
  uint32_t i;
  memset(o, 0, sizeof *o);
  o->in.pos_m[0] = *p++; o->in.pos_m[1] = *p++;
  o->in.vel_mps[0] = *p++; o->in.vel_mps[1] = *p++;
  o->in.heading_unit[0] = *p++; o->in.heading_unit[1] = *p++;
  o->in.dest_m[0] = *p++; o->in.dest_m[1] = *p++;
  o->in.radius_m = *p++; o->in.vmax_mps = *p++; o->in.deadline_s = *p++; o->in.elapsed_s = *p++;
  o->in.height_diff_m = *p++;
  o->in.n_nfz = (uint32_t)*p++;
  for (i = 0; i < JP_NFZ; ++i) {
    o->nfz[i].min_m[0] = *p++; o->nfz[i].min_m[1] = *p++; o->nfz[i].max_m[0] = *p++; o->nfz[i].max_m[1] = *p++;
  }
  o->in.n_neighbours = (uint32_t)*p++;
  for (i = 0; i < JP_NB; ++i) {
    o->nb[i].pos_m[0] = *p++; o->nb[i].pos_m[1] = *p++; o->nb[i].vel_mps[0] = *p++; o->nb[i].vel_mps[1] = *p++;
    o->nb[i].radius_m = *p++;
  }
  o->in.n_uav = (uint32_t)*p++;
  for (i = 0; i < JP_UAV; ++i) {
    o->uav_pos[i][0] = *p++; o->uav_pos[i][1] = *p++; o->uav_vel[i][0] = *p++; o->uav_vel[i][1] = *p++;
  }
  o->in.n_nodes = (uint32_t)*p++;
  for (i = 0; i < JP_NODES; ++i) {
    o->node_pos[i][0] = *p++; o->node_pos[i][1] = *p++; o->node_rem[i] = *p++;
  }
  o->in.nfz = o->nfz;
  o->in.neighbours = o->nb;
  o->in.uav_pos_m = (const float(*)[2])o->uav_pos;
  o->in.uav_vel_mps = (const float(*)[2])o->uav_vel;
  o->in.node_pos_m = (const float(*)[2])o->node_pos;
  o->in.node_remaining = o->node_rem;
}

#endif /* UAVJAM_JFEAT_PACK_H */
