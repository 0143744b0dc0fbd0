/*
 * libFuzzer harness of libuavjam's onboard API (uavjam.h): uavjam_init, then a sequence of
 * uavjam_observe / uavjam_step / uavjam_act calls, all from the fuzzer's bytes, checking every
 * promise of the header:
 *  - a refused call (init, observe, step) leaves the context byte-identical; observe does
 *    not write *obs; step and act then write a safe hover (UAVJAM_CMD_SAFE or the act error,
 *    zero velocity, action hover, cmd->status = the error);
 *  - an accepted command keeps the speed limit (|v| <= vmax in exact arithmetic) and, for a
 *    new decision, the turn limit (heading change <= max_turn_rad from the report's heading);
 *  - nothing is NaN or infinite: command, Q, V, every feature of the observation.
 * The model is a small Q16 network on the base layout (149 -> 16 -> 37 + value), generated
 * here from a fixed seed, so that a run does thousands of executions per second.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uavjam/uavjam.h"
#include "fuzz_input.h"

#include "test_model.h"

static void fail(const char *what) {
  fprintf(stderr, "fuzz_api: broken promise: %s\n", what);
  abort();
}
#define PROMISE(c, what) \
  do {                   \
    if (!(c)) fail(what); \
  } while (0)

static uavjam_ctx_t g_ctx, g_snap;
static uavjam_mission_t g_m;
static uavjam_sensor_t g_s;
static uavjam_radio_t g_r;
static uavjam_obs_t g_obs;

static int finite_f(float v) { return isfinite(v) != 0; }

static void check_safe(const uavjam_cmd_t *c, int rc) {
  PROMISE(c->vel_mps[0] == 0.0f && c->vel_mps[1] == 0.0f, "refusal: velocity not zero");
  PROMISE(c->action == UAVJAM_ACTION_HOVER, "refusal: action not hover");
  PROMISE(c->status == rc, "refusal: status is not the error");
  PROMISE(finite_f(c->heading_unit[0]) && finite_f(c->heading_unit[1]) && finite_f(c->heading_rad),
          "refusal: heading not finite");
}

/* an accepted command: limits and finiteness; heading_rad of the report for a new decision */
static void check_cmd(const uavjam_cmd_t *c, const uavjam_ctx_t *ctx, int decision, float report_heading) {
  const double vx = c->vel_mps[0], vy = c->vel_mps[1], vmax = ctx->mission.vmax_mps;
  PROMISE(finite_f(c->vel_mps[0]) && finite_f(c->vel_mps[1]), "velocity not finite");
  PROMISE(finite_f(c->heading_unit[0]) && finite_f(c->heading_unit[1]) && finite_f(c->heading_rad),
          "heading not finite");
  PROMISE(finite_f(c->q) && finite_f(c->value), "Q or V not finite");
  PROMISE(vx * vx + vy * vy <= vmax * vmax, "speed above vmax");
  if (decision && c->action != UAVJAM_ACTION_HOVER) {
    const double h = (double)report_heading;
    const double dot = cos(h) * c->heading_unit[0] + sin(h) * c->heading_unit[1];
    PROMISE(dot >= cos((double)ctx->mission.max_turn_rad) - 1e-5, "turn above max_turn_rad");
  }
}

static void check_obs(const uavjam_ctx_t *ctx) {
  uint32_t i;
  for (i = 0; i < ctx->obs.n; ++i) PROMISE(finite_f(ctx->obs.x[i]), "feature not finite");
}

static void fuzz_mission(fz_t *f) {
  const uint8_t mask = fz_u8(f);
  uint32_t n;
  uavjam_mission_default(&g_m);
  g_m.n_nodes = fz_u8(f) % 12u;
  if (mask & 0x80u) g_m.n_nodes = fz_u8(f); /* also out of range */
  for (n = 0; n < UAVJAM_MAX_NODES && n < g_m.n_nodes; ++n) {
    g_m.node_pos_m[n][0] = fz_float(f, -60.0f, 60.0f);
    g_m.node_pos_m[n][1] = fz_float(f, -60.0f, 60.0f);
    g_m.node_data[n] = fz_float(f, 0.0f, 20.0f);
  }
  g_m.dest_m[0] = fz_float(f, -60.0f, 60.0f);
  g_m.dest_m[1] = fz_float(f, -60.0f, 60.0f);
  if (mask & 0x01u) g_m.deadline_s = fz_float(f, 1.0f, 200.0f);
  if (mask & 0x02u) g_m.vmax_mps = fz_float(f, 0.1f, 10.0f);
  if (mask & 0x04u) g_m.max_turn_rad = fz_float(f, 0.01f, 3.2f);
  if (mask & 0x08u) g_m.dt_s = fz_float(f, 0.1f, 3.0f);
  if (mask & 0x10u) {
    g_m.arrival_radius_m = fz_float(f, 0.1f, 10.0f);
    g_m.sinr_threshold = fz_float(f, 0.1f, 10.0f);
    g_m.radius_m = fz_float(f, 0.0f, 3.0f);
    g_m.sensing_radius_m = fz_float(f, 1.0f, 50.0f);
  }
  if (mask & 0x20u) {
    g_m.n_speeds = fz_u8(f) % 10u;
    g_m.n_headings = fz_u8(f) % 18u;
  }
  if (mask & 0x40u) {
    g_m.n_nfz = fz_u8(f) % 6u;
    for (n = 0; n < UAVJAM_MAX_NFZ && n < g_m.n_nfz; ++n) {
      g_m.nfz[n].min_m[0] = fz_float(f, -60.0f, 60.0f);
      g_m.nfz[n].min_m[1] = fz_float(f, -60.0f, 60.0f);
      g_m.nfz[n].max_m[0] = g_m.nfz[n].min_m[0] + fz_float(f, -5.0f, 30.0f);
      g_m.nfz[n].max_m[1] = g_m.nfz[n].min_m[1] + fz_float(f, -5.0f, 30.0f);
    }
    g_m.layout = fz_u8(f) & 1u ? UAVJAM_LAYOUT_IJDEF : UAVJAM_LAYOUT_BASE;
  }
}

/* The next reports: plausible ones from the simulated flight, then a few raw words. */
static void fuzz_reports(fz_t *f, const float pos[2], float heading, float t, uint32_t seq) {
  uint32_t n, k, nmut;
  memset(&g_s, 0, sizeof g_s);
  memset(&g_r, 0, sizeof g_r);
  g_s.seq = seq;
  g_s.t_s = t;
  g_s.pos_m[0] = pos[0];
  g_s.pos_m[1] = pos[1];
  g_s.heading_rad = heading;
  g_s.n_neighbours = fz_u8(f) % 4u;
  for (n = 0; n < g_s.n_neighbours; ++n) {
    g_s.neighbours[n].pos_m[0] = pos[0] + fz_float(f, -20.0f, 20.0f);
    g_s.neighbours[n].pos_m[1] = pos[1] + fz_float(f, -20.0f, 20.0f);
    g_s.neighbours[n].vel_mps[0] = fz_float(f, -3.0f, 3.0f);
    g_s.neighbours[n].radius_m = 1.5f;
  }
  g_s.jammer_seen = fz_u8(f) & 1u;
  g_s.jammer_pos_m[0] = pos[0] + fz_float(f, -25.0f, 25.0f);
  g_s.jammer_pos_m[1] = pos[1] + fz_float(f, -25.0f, 25.0f);
  g_r.seq = seq;
  g_r.n_nodes = g_m.n_nodes;
  for (n = 0; n < UAVJAM_MAX_NODES && n < g_m.n_nodes; ++n) g_r.rsrp_w[n] = fz_float(f, 0.0f, 1e-6f);
  g_r.in_w = fz_float(f, 1e-12f, 1e-6f);
  g_r.rx_node = (int32_t)(fz_u8(f) % 14u) - 2;
  g_r.rx_data = g_r.rx_node >= 0 ? fz_float(f, 0.0f, 3.0f) : 0.0f;
  nmut = fz_u8(f) % 8u == 0u ? fz_u8(f) % 4u : 0u; /* sometimes, a few raw 32-bit words */
  for (k = 0; k < nmut; ++k) {
    const uint32_t which = fz_u8(f), word = fz_u32(f);
    if (which & 1u) {
      memcpy((unsigned char *)&g_s + 4u * ((which >> 1) % (sizeof g_s / 4u)), &word, 4u);
    } else {
      memcpy((unsigned char *)&g_r + 4u * ((which >> 1) % (sizeof g_r / 4u)), &word, 4u);
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int ready;
  fz_t f = {data, size};
  const uavjam_model_t *m;
  float pos[2] = {0.0f, 0.0f}, heading = 0.0f, t = 0.0f;
  uint32_t seq = 0, ops = 0;
  int rc;
  if (!ready) {
    make_model();
    ready = 1;
  }
  m = fz_u8(&f) & 1u ? &model : NULL;
  fuzz_mission(&f);
  memset(&g_ctx, 0x5a, sizeof g_ctx);
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  rc = uavjam_init(&g_ctx, &g_m, m);
  if (rc != UAVJAM_OK) {
    uavjam_cmd_t c;
    PROMISE(memcmp(&g_ctx, &g_snap, sizeof g_ctx) == 0, "refused init changed the context");
    memset(&g_ctx, 0, sizeof g_ctx); /* never initialised: every call is refused */
    fuzz_reports(&f, pos, heading, t, seq);
    rc = uavjam_step(&g_ctx, &g_s, &g_r, &c);
    PROMISE(rc == UAVJAM_ESTATE, "step on an uninitialised context not ESTATE");
    check_safe(&c, rc);
    PROMISE((c.flags & UAVJAM_CMD_SAFE) != 0u, "refused step without UAVJAM_CMD_SAFE");
    return 0;
  }
  pos[0] = fz_float(&f, -50.0f, 50.0f);
  pos[1] = fz_float(&f, -50.0f, 50.0f);
  while (f.n > 0u && ops++ < 64u) {
    const uint8_t op = fz_u8(&f);
    uavjam_cmd_t c;
    memset(&c, 0xa5, sizeof c);
    t += fz_float(&f, 0.0f, 2.0f * g_m.dt_s);
    fuzz_reports(&f, pos, heading, t, ++seq);
    memcpy(&g_snap, &g_ctx, sizeof g_ctx);
    if (op % 4u == 0u) { /* observe, then act on a fuzzed action */
      memset(&g_obs, 0xc3, sizeof g_obs);
      rc = uavjam_observe(&g_ctx, &g_s, &g_r, &g_obs);
      if (rc != UAVJAM_OK) {
        uavjam_obs_t sentinel;
        memset(&sentinel, 0xc3, sizeof sentinel);
        PROMISE(memcmp(&g_ctx, &g_snap, sizeof g_ctx) == 0, "refused observe changed the context");
        PROMISE(memcmp(&g_obs, &sentinel, sizeof g_obs) == 0, "refused observe wrote *obs");
        continue;
      }
      check_obs(&g_ctx);
      rc = uavjam_act(&g_ctx, fz_u8(&f) % (N_ACT + 3u), &c);
      if (rc != UAVJAM_OK) {
        check_safe(&c, rc);
        continue;
      }
      check_cmd(&c, &g_ctx, 1, g_s.heading_rad);
    } else {
      rc = uavjam_step(&g_ctx, &g_s, &g_r, &c);
      if (rc != UAVJAM_OK) {
        PROMISE(memcmp(&g_ctx, &g_snap, sizeof g_ctx) == 0, "refused step changed the context");
        check_safe(&c, rc);
        PROMISE((c.flags & UAVJAM_CMD_SAFE) != 0u, "refused step without UAVJAM_CMD_SAFE");
        continue;
      }
      check_obs(&g_ctx);
      check_cmd(&c, &g_ctx, (c.flags & UAVJAM_CMD_HELD) == 0u, g_s.heading_rad);
    }
    if (isfinite(g_s.pos_m[0]) && isfinite(g_s.pos_m[1])) {
      pos[0] = g_s.pos_m[0] + c.vel_mps[0] * g_m.dt_s;
      pos[1] = g_s.pos_m[1] + c.vel_mps[1] * g_m.dt_s;
    }
    heading = c.heading_rad;
    if (isfinite(g_s.t_s) && g_s.t_s > t) t = g_s.t_s;
  }
  return 0;
}
