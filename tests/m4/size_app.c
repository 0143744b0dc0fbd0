/* The minimal flight application of make m4-size: start-up, libuavjam, one compiled-in policy
 * (SIZE_POLICY, default none_d100) and a loop of uavjam_step on fixed reports. Linked with
 * --gc-sections, so its flash is what an autopilot adds for the library and that policy. */
#include <string.h>

#include "uavjam/uavjam.h"
#include "m4io.h"
#include UJ_POLICY_HEADER

static uavjam_ctx_t g_ctx;
static uavjam_mission_t g_mission;
static uavjam_sensor_t g_sensor;
static uavjam_radio_t g_radio;

int main(void) {
  uavjam_cmd_t cmd;
  uint32_t i;
  if (uavjam_mission_default(&g_mission) != UAVJAM_OK) return 1;
  g_mission.n_nodes = 5u;
  for (i = 0; i < 5u; ++i) {
    g_mission.node_pos_m[i][0] = -20.0f + 10.0f * (float)i;
    g_mission.node_pos_m[i][1] = 5.0f;
    g_mission.node_data[i] = 10.0f;
  }
  g_mission.dest_m[0] = 40.0f;
  g_mission.dest_m[1] = 40.0f;
  g_mission.n_nfz = 2u;
  g_mission.nfz[0] = (uavjam_rect_t){{-35.0f, 10.0f}, {-20.0f, 25.0f}};
  g_mission.nfz[1] = (uavjam_rect_t){{15.0f, -30.0f}, {30.0f, -15.0f}};
  if (uavjam_init(&g_ctx, &g_mission, &UJ_POLICY) != UAVJAM_OK) return 2;
  g_radio.n_nodes = 5u;
  g_radio.in_w = 1e-6f;
  g_radio.rx_node = UAVJAM_NO_NODE;
  for (i = 0; i < 5u; ++i) g_radio.rsrp_w[i] = 1e-6f;
  for (i = 0; i < 3u; ++i) {
    g_sensor.seq = i;
    g_radio.seq = i;
    g_sensor.t_s = (float)i;
    if (uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd) != UAVJAM_OK) return 3;
  }
  uj_puts("size_app: 3 steps\n");
  return 0;
}
