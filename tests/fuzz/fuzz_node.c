/*
 * libFuzzer harness of the onboard node's wire input: the structural checks of
 * firmware_sim/lcm/wire.h and the session logic of firmware_sim/node/node_core.h, from a
 * sequence of messages in the fuzzer's bytes (each: kind u8, length u16 little-endian,
 * that many bytes; kind % 4: 0 mission, 1 sensor, 2 radio, 3 a clock tick). Checks:
 *  - every buffer goes through all five ujw_check_* (no crash, no read outside it); one
 *    that passes a check decodes with the lcm-gen decoder of that type, and encoding the
 *    decoded message gives back exactly the same bytes (so no string is cut short by an
 *    embedded NUL and nothing is ignored);
 *  - every command the node publishes: node_flags is one of the combinations
 *    firmware_sim/README.md lists (1, 2, 4, 6, 8, 10), UAVJAM_CMD_SAFE is set exactly when
 *    NODE_SAFE_MISSING or NODE_SAFE_REFUSED is, a safe command has zero velocity, every
 *    float is finite and the speed is within the mission's vmax.
 * The node flies the small test model of test_model.h under the name none_d100.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "node_core.h"
#include "registry.h"
#include "ujlcm_command_t.h"
#include "ujlcm_mission_t.h"
#include "ujlcm_node_status_t.h"
#include "ujlcm_radio_t.h"
#include "ujlcm_sensor_t.h"
#include "wire.h"
#include "test_model.h"

static void fail(const char *what) {
  fprintf(stderr, "fuzz_node: broken promise: %s\n", what);
  abort();
}
#define PROMISE(c, what) \
  do {                   \
    if (!(c)) fail(what); \
  } while (0)

static uint8_t g_re[1 << 17];

/* decode, re-encode, compare; for a type T with the lcm-gen functions ujlcm_T_* */
#define ROUND_TRIP(T, buf, len)                                                              \
  do {                                                                                       \
    ujlcm_##T msg_;                                                                          \
    int n_, m_;                                                                              \
    memset(&msg_, 0, sizeof msg_);                                                           \
    n_ = ujlcm_##T##_decode((buf), 0, (int)(len), &msg_);                                    \
    PROMISE(n_ == (int)(len), #T ": passes the wire check but does not decode to its length"); \
    PROMISE(ujlcm_##T##_encoded_size(&msg_) == (int)(len), #T ": re-encoded size differs");    \
    m_ = ujlcm_##T##_encode(g_re, 0, (int)sizeof g_re, &msg_);                               \
    PROMISE(m_ == (int)(len) && memcmp(g_re, (buf), (len)) == 0,                             \
            #T ": decoding and encoding again changes the bytes");                           \
    ujlcm_##T##_decode_cleanup(&msg_);                                                       \
  } while (0)

static void wire_checks(const uint8_t *buf, size_t len) {
  if (len > sizeof g_re) return;
  if (ujw_check_mission(buf, len) == UJW_OK) ROUND_TRIP(mission_t, buf, len);
  if (ujw_check_sensor(buf, len) == UJW_OK) ROUND_TRIP(sensor_t, buf, len);
  if (ujw_check_radio(buf, len) == UJW_OK) ROUND_TRIP(radio_t, buf, len);
  if (ujw_check_command(buf, len) == UJW_OK) ROUND_TRIP(command_t, buf, len);
  if (ujw_check_status(buf, len) == UJW_OK) ROUND_TRIP(node_status_t, buf, len);
}

static ujn_core_t g_core;

static void emit(void *user, const ujlcm_command_t *c) {
  const ujn_core_t *core = (const ujn_core_t *)user;
  const int32_t nf = c->node_flags;
  const int safe_node = (nf & (UJLCM_COMMAND_T_NODE_SAFE_MISSING | UJLCM_COMMAND_T_NODE_SAFE_REFUSED)) != 0;
  const int safe_cmd = (c->flags & (int32_t)UAVJAM_CMD_SAFE) != 0;
  const double vx = c->vel_mps[0], vy = c->vel_mps[1], vmax = core->ctx.mission.vmax_mps;
  PROMISE(nf == 1 || nf == 2 || nf == 4 || nf == 6 || nf == 8 || nf == 10, "node_flags not a listed combination");
  PROMISE(safe_node == safe_cmd, "UAVJAM_CMD_SAFE and NODE_SAFE_* disagree");
  PROMISE(isfinite(c->vel_mps[0]) && isfinite(c->vel_mps[1]) && isfinite(c->heading_unit[0]) &&
              isfinite(c->heading_unit[1]) && isfinite(c->q) && isfinite(c->value),
          "command not finite");
  if (safe_cmd) PROMISE(vx == 0.0 && vy == 0.0, "safe command with a velocity");
  if (!safe_cmd && (c->flags & (int32_t)UAVJAM_CMD_NO_POLICY) == 0) {
    PROMISE(vx * vx + vy * vy <= vmax * vmax, "speed above vmax");
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static ujn_options_t opt;
  static int ready;
  int64_t now = 1000000;
  size_t i = 0;
  if (!ready) {
    /* the node as uj_node runs it (policy none_d100 by name), with the small test model in
     * place of the trained one: thousands of executions per second */
    if (ujn_options_from(&opt, "none_d100", 500, 200) != 0) abort();
    make_model();
    opt.model = &model;
    ready = 1;
  }
  ujn_init(&g_core, &opt, emit, &g_core);
  while (i + 3u <= size) {
    const uint8_t kind = data[i];
    size_t len = (size_t)data[i + 1] | (size_t)data[i + 2] << 8;
    i += 3u;
    if (len > size - i) len = size - i;
    now += (int64_t)(kind >> 2) * 7919;
    if (kind % 4u == 3u) {
      ujn_tick(&g_core, now);
    } else {
      wire_checks(data + i, len);
      ujn_handle(&g_core, (ujn_kind_t)(kind % 4u), data + i, len, now);
    }
    i += len;
  }
  return 0;
}
