/* An autopilot-side flight with a committed policy, built against an installed copy of libuavjam
 * (tests/integration/run.sh; README "Integrating"):
 *   cc -std=c99 fly_policy.c $(pkg-config --cflags --libs uavjam) -o fly_policy
 * The mission takes the policy's envelope (deadline, dt, speed, turn, no-fly zones), six nodes in
 * the trained node area and the destination (45, 45); uavjam_mission_check must accept it. The
 * aircraft is a point that follows the command, the radio a free-space link without jammer. */
#include <stdio.h>

#include "uavjam/uavjam.h"
#include "none_d100.h" /* policy header: ${policydir} of pkg-config uavjam */

static uavjam_ctx_t ctx; /* caller-owned, fixed size, no heap */

static int mission_start(const uavjam_model_t *policy) {
  static const float nodes[6][2] = {{-25, -10}, {-10, 15}, {5, -25}, {20, 5}, {25, 25}, {-5, 0}};
  uavjam_mission_t m;
  uint32_t field = UAVJAM_FIELD_NONE;
  unsigned i;
  int err = uavjam_mission_default(&m);                  /* refuses a caller with other limits */
  if (err == UAVJAM_OK) err = uavjam_mission_from_envelope(&m, policy); /* trained no-fly zones etc. */
  m.n_nodes = 6;
  for (i = 0; i < 6; ++i) {
    m.node_pos_m[i][0] = nodes[i][0];                    /* local frame: x east, y north, metres */
    m.node_pos_m[i][1] = nodes[i][1];
    m.node_data[i] = 10.0f;                              /* bit/Hz */
  }
  m.dest_m[0] = 45.0f;
  m.dest_m[1] = 45.0f;
  if (err == UAVJAM_OK) err = uavjam_mission_check(&m, policy, &field);
  if (err == UAVJAM_OK) err = uavjam_init(&ctx, &m, policy);
  if (err != UAVJAM_OK) {
    fprintf(stderr, "mission refused: %s (%s)\n", uavjam_strerror(err), uavjam_field_name(field));
    return err;
  }
  return UAVJAM_OK;
}

int main(void) {
  uavjam_sensor_t s = {0};
  uavjam_radio_t r = {0};
  uavjam_cmd_t cmd;
  float pos[2] = {-45.0f, -45.0f}, rx = 0.0f;
  int32_t node = UAVJAM_NO_NODE;
  unsigned k, i;
  if (mission_start(&uavjam_policy_none_d100) != UAVJAM_OK) return 1;
  for (k = 0; k <= 150; ++k) {                           /* one control step per dt_s = 1 s */
    s.t_s = (float)k;
    s.pos_m[0] = pos[0];
    s.pos_m[1] = pos[1];
    s.heading_rad = k == 0 ? 0.785398f : cmd.heading_rad; /* counter-clockwise from east */
    r.seq = k;                                           /* a new radio report each step */
    r.n_nodes = ctx.mission.n_nodes;
    r.in_w = 1e-6f;                                      /* W, not dBm: uavjam_w_from_dbm(-30) */
    for (i = 0; i < r.n_nodes; ++i) {
      float dx = ctx.mission.node_pos_m[i][0] - pos[0], dy = ctx.mission.node_pos_m[i][1] - pos[1];
      r.rsrp_w[i] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 50.0f);
    }
    r.rx_node = node;                                    /* what arrived during the last step */
    r.rx_data = rx;
    if (uavjam_step(&ctx, &s, &r, &cmd) != UAVJAM_OK) {
      fprintf(stderr, "step refused: %s (%s)\n", uavjam_strerror(cmd.status), uavjam_field_name(cmd.detail));
      return 1;
    }
    if (cmd.flags & UAVJAM_CMD_ARRIVED) break;
    node = cmd.sched_node;                               /* listen to it during the next step */
    rx = 0.0f;
    if (node >= 0) {
      float got = uavjam_rate_eff(uavjam_sinr(r.rsrp_w[node], r.in_w, 0.0f), ctx.mission.sinr_threshold);
      float left = ctx.ledger.remaining[node];
      rx = got < left ? got : left;
    }
    pos[0] += cmd.vel_mps[0];                            /* 1 s at the commanded velocity */
    pos[1] += cmd.vel_mps[1];
    s.vel_mps[0] = cmd.vel_mps[0];
    s.vel_mps[1] = cmd.vel_mps[1];
  }
  printf("arrived=%d t=%u s collected=%.2f of 60 flags=0x%x\n", (cmd.flags & UAVJAM_CMD_ARRIVED) != 0, k,
         (double)(60.0f - ctx.obs.remaining_total), (unsigned)cmd.flags);
  return (cmd.flags & UAVJAM_CMD_ARRIVED) ? 0 : 2;
}
