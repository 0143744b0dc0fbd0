/* Minimal autopilot-side use of libuavjam, built against an installed copy
 * (make install + pkg-config) by tests/integration/run.sh and tests/py/test_install.py.
 * It flies a scripted straight line past three nodes with no policy and prints one
 * line per step: cc autopilot.c $(pkg-config --cflags --libs uavjam) -o autopilot */
#include <stdio.h>
#include <string.h>

#include "uavjam/uavjam.h"

static uavjam_ctx_t ctx; /* caller-owned, fixed size, no heap */

int main(void) {
  uavjam_mission_t m;
  uavjam_sensor_t s;
  uavjam_radio_t r;
  uavjam_cmd_t cmd;
  const float nodes[3][2] = {{-10.0f, -10.0f}, {0.0f, 5.0f}, {12.0f, 8.0f}};
  unsigned i, k;
  int err;
  uavjam_mission_default(&m);
  m.n_nodes = 3;
  for (i = 0; i < 3; ++i) {
    m.node_pos_m[i][0] = nodes[i][0];
    m.node_pos_m[i][1] = nodes[i][1];
    m.node_data[i] = 10.0f;
  }
  m.dest_m[0] = 45.0f;
  m.dest_m[1] = 45.0f;
  err = uavjam_init(&ctx, &m, NULL);
  if (err != UAVJAM_OK) {
    fprintf(stderr, "init: %s\n", uavjam_strerror(err));
    return 1;
  }
  memset(&s, 0, sizeof s);
  memset(&r, 0, sizeof r);
  r.n_nodes = 3;
  r.in_w = 1e-6f;
  r.rx_node = UAVJAM_NO_NODE;
  for (k = 0; k < 5; ++k) {
    s.t_s = (float)k;
    s.pos_m[0] = -20.0f + 3.0f * (float)k;
    s.pos_m[1] = -20.0f + 3.0f * (float)k;
    s.heading_rad = 0.785398f;
    for (i = 0; i < 3; ++i) {
      float dx = nodes[i][0] - s.pos_m[0], dy = nodes[i][1] - s.pos_m[1];
      r.rsrp_w[i] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 50.0f);
    }
    err = uavjam_step(&ctx, &s, &r, &cmd);
    printf("t=%u err=%d action=%u sched=%d flags=0x%x remaining=%.3f\n", k, err, cmd.action,
           cmd.sched_node, cmd.flags, (double)ctx.obs.remaining_total);
    /* the node scheduled now sends during the next step: pretend 2 units arrive, in the next
     * radio report (a new seq: the library counts the data of each report once) */
    r.seq++;
    r.rx_node = cmd.sched_node;
    r.rx_data = cmd.sched_node >= 0 ? 2.0f : 0.0f;
  }
  return 0;
}
