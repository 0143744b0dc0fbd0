// A C++17 autopilot module built against the installed tree only (make install; pkg-config uavjam
// uavjam-policies): includes every public header and the policy registry, flies the committed
// no-defence policy (compiled in, through the registry: the generated policy headers are C99, their
// designated initialisers are not C++17) and the same policy loaded from its installed blob, in a
// small kinematic loop at 50 Hz with a radio report per second, and checks that both arrive with
// the same decisions and collect data.
// Usage: autopilot_cpp BLOB_PATH     (prints one summary line; exit 0 on success)
#include <uavjam/actions.h>
#include <uavjam/blob.h>
#include <uavjam/channel.h>
#include <uavjam/config.h>
#include <uavjam/features.h>
#include <uavjam/frames.h>
#include <uavjam/mathf.h>
#include <uavjam/policy.h>
#include <uavjam/sched.h>
#include <uavjam/track.h>
#include <uavjam/uavjam.h>

#include "registry.h"  // from ${policydir} (pkg-config --cflags uavjam)

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

namespace {

struct Flight {
  bool arrived = false;
  float t_arrival_s = -1.0f;
  float collected = 0.0f;
  uint32_t decisions = 0, held = 0;
  std::vector<uint32_t> actions;
};

uavjam_ctx_t g_ctx;  // caller-owned, fixed size

int fly(const uavjam_model_t* model, Flight& f) {
  uavjam_mission_t m;
  if (uavjam_mission_default(&m) != UAVJAM_OK) return 9;
  if (uavjam_mission_from_envelope(&m, model) != UAVJAM_OK) return 10;
  const float nodes[6][2] = {{-25, -10}, {-10, 15}, {5, -25}, {20, 5}, {25, 25}, {-5, 0}};
  m.n_nodes = 6;
  for (uint32_t i = 0; i < m.n_nodes; ++i) {
    m.node_pos_m[i][0] = nodes[i][0];
    m.node_pos_m[i][1] = nodes[i][1];
    m.node_data[i] = 10.0f;
  }
  m.dest_m[0] = 45.0f;
  m.dest_m[1] = 45.0f;
  uint32_t field = UAVJAM_FIELD_NONE;
  int err = uavjam_mission_check(&m, model, &field);
  if (err != UAVJAM_OK) {
    std::fprintf(stderr, "mission: %s (%s)\n", uavjam_strerror(err), uavjam_field_name(field));
    return 11;
  }
  err = uavjam_init(&g_ctx, &m, model);
  if (err != UAVJAM_OK) return 12;
  // the autopilot's own state in NED around the area centre (origin at NED (0, 0))
  const float origin_ned[2] = {0.0f, 0.0f};
  float ned[2] = {-45.0f, -45.0f};  // 45 m south, 45 m west
  float yaw = 0.785398f;             // north-east
  float vel_ned[2] = {0.0f, 0.0f};
  uavjam_sensor_t s{};
  uavjam_radio_t r{};
  uavjam_cmd_t cmd{};
  int32_t listening = UAVJAM_NO_NODE;
  float rx = 0.0f;
  const float dt = 0.02f;  // 50 Hz loop, one radio report per second
  uint32_t seq = 0;
  for (int tick = 0; tick <= 150 * 50; ++tick) {
    const float t = static_cast<float>(tick) * dt;
    s.t_s = t;
    uavjam_local_from_ned(origin_ned, ned, s.pos_m);
    uavjam_local_vel_from_ned(vel_ned, s.vel_mps);
    s.heading_rad = uavjam_heading_from_yaw_ned(yaw);
    if (tick % 50 == 0) {  // a new radio report: what arrived from the node listened to
      r.seq = ++seq;
      r.n_nodes = m.n_nodes;
      r.in_w = uavjam_w_from_dbm(-30.0f);  // 1e-6 W noise
      for (uint32_t i = 0; i < m.n_nodes; ++i) {
        const float dx = m.node_pos_m[i][0] - s.pos_m[0], dy = m.node_pos_m[i][1] - s.pos_m[1];
        r.rsrp_w[i] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 50.0f);
      }
      r.rx_node = listening;
      r.rx_data = rx;
    }
    err = uavjam_step(&g_ctx, &s, &r, &cmd);
    if (err != UAVJAM_OK) {
      std::fprintf(stderr, "step: %s (%s)\n", uavjam_strerror(err), uavjam_field_name(cmd.detail));
      return 13;
    }
    if (cmd.flags & UAVJAM_CMD_HELD) {
      ++f.held;
    } else {
      ++f.decisions;
      f.actions.push_back(cmd.action);
      // the node scheduled now sends during the next second
      listening = cmd.sched_node;
      rx = 0.0f;
      if (listening >= 0) {
        const float sinr = uavjam_sinr(r.rsrp_w[listening], r.in_w, 0.0f);
        rx = std::min(uavjam_rate_eff(sinr, m.sinr_threshold), g_ctx.ledger.remaining[listening]);
      }
    }
    if (cmd.flags & UAVJAM_CMD_ARRIVED) {
      f.arrived = true;
      f.t_arrival_s = t;
      break;
    }
    uavjam_ned_vel_from_local(cmd.vel_mps, vel_ned);
    yaw = uavjam_yaw_ned_from_heading(cmd.heading_rad);
    ned[0] += vel_ned[0] * dt;
    ned[1] += vel_ned[1] * dt;
  }
  f.collected = 60.0f - g_ctx.obs.remaining_total;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  if (uavjam_version() != UAVJAM_VERSION_NUMBER) {
    std::fprintf(stderr, "library %s, headers %d\n", uavjam_version_string(), UAVJAM_VERSION_NUMBER);
    return 3;
  }
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> buf((bytes.size() + 3) / 4);  // 4-byte aligned
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(buf.data()));
  static uavjam_model_t loaded;
  int err = uavjam_blob_load(&loaded, buf.data(), bytes.size());
  if (err != UAVJAM_OK) {
    std::fprintf(stderr, "blob: %s\n", uavjam_strerror(err));
    return 4;
  }
  Flight a, b;
  const uavjam_model_t* compiled = uavjam_policy_find("none_d100");
  if (!compiled || !UAVJAM_ABI_MATCHES()) return 6;
  if (int rc = fly(compiled, a)) return rc;
  if (int rc = fly(&loaded, b)) return 20 + rc;
  std::printf("version %s: header arrived=%d t=%.2f s collected=%.2f decisions=%u held=%u; blob %s\n",
              uavjam_version_string(), a.arrived ? 1 : 0, static_cast<double>(a.t_arrival_s),
              static_cast<double>(a.collected), a.decisions, a.held,
              a.actions == b.actions ? "identical" : "DIFFERENT");
  if (!a.arrived || a.collected <= 0.0f || a.actions != b.actions || a.held == 0) return 5;
  return 0;
}
