/*
 * Bit-identity program of libuavjam, the same source on the host (x86 gcc, clang, AVX2
 * builds) and on the Cortex-M4F (QEMU mps2-an386 image): every result is hashed (FNV-1a 64
 * over the exact bits) and printed as "hash <what> <hex>" lines, which tests/m4/compare.sh
 * requires to be equal across the builds; the "ok"/"not ok" lines are its own tests.
 *  - golden: every committed policy (the registry of libuavjam/policies/) and the Q8 test
 *    fixture on every set of golden inputs (tests/data/golden_*.h): each layer's integer
 *    outputs, the action, Q, V, mean A and the float advantages; the golden models' outputs
 *    must equal their golden vectors (the Python reference), bit for bit;
 *  - random: 160 random one-hidden-layer Q8/Q16 models of random widths (1..256 inputs,
 *    1..256 hidden, 1..129 actions) against a naive int64 reference of the arithmetic of
 *    policy.h (every kernel path: padded blocks, scalar tails, short row groups);
 *  - mission: a 120-step closed-loop mission with each policy (and none): uavjam_step's
 *    commands fly the aircraft, the radio follows the channel model, a jammer moves and
 *    every 23rd report is malformed (the refusal path).
 * Output goes through m4io.h (semihosting on the M4, stdout on the host).
 */
#include <stdint.h>
#include <string.h>

#include "uavjam/uavjam.h"
#include "registry.h"
#include "golden.h"
#include "m4io.h"

static uint32_t g_pass, g_fail;

/* ------------------------------------------------------------ output and hashing */

static void put_hex64(uint64_t v) {
  char buf[17];
  int i;
  for (i = 15; i >= 0; --i) {
    buf[i] = "0123456789abcdef"[v & 15u];
    v >>= 4;
  }
  buf[16] = '\0';
  uj_puts(buf);
}

static void hash_bytes(uint64_t *h, const void *p, size_t n) {
  const unsigned char *b = (const unsigned char *)p;
  size_t i;
  for (i = 0; i < n; ++i) {
    *h ^= b[i];
    *h *= UINT64_C(0x100000001b3);
  }
}
static void hash_u32(uint64_t *h, uint32_t v) { hash_bytes(h, &v, sizeof v); }
static void hash_f32(uint64_t *h, float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  hash_u32(h, u);
}
#define FNV_INIT UINT64_C(0xcbf29ce484222325)

static uint64_t g_total = FNV_INIT;

static void print_hash(const char *what, const char *name, uint64_t h) {
  uj_puts("hash ");
  uj_puts(what);
  uj_puts(" ");
  uj_puts(name);
  uj_puts(" ");
  put_hex64(h);
  uj_puts("\n");
  hash_bytes(&g_total, &h, sizeof h);
}

static void check(int ok, const char *what, const char *name, uint32_t bad) {
  uj_puts(ok ? "ok " : "not ok ");
  uj_put_u32(g_pass + g_fail + 1u);
  uj_puts(" - ");
  uj_puts(what);
  uj_puts(" ");
  uj_puts(name);
  if (!ok) {
    uj_puts(": ");
    uj_put_u32(bad);
    uj_puts(" mismatches");
  }
  uj_puts("\n");
  if (ok) {
    ++g_pass;
  } else {
    ++g_fail;
  }
}

/* ------------------------------------------------------------ golden vectors */

static uavjam_policy_scratch_t g_scratch;
static int16_t g_q_in[UAVJAM_MAX_WIDTH];
static int16_t g_q_hid[UAVJAM_MAX_LAYERS * UAVJAM_MAX_WIDTH];
static int32_t g_q_adv[UAVJAM_MAX_ACTIONS];
static float g_adv_f[UAVJAM_MAX_ACTIONS];

/* Hash one traced forward pass (and the float outputs of uavjam_policy_forward); 0 if the
 * two calls disagree. */
static int run_one(uint64_t *h, const uavjam_model_t *m, const float *x, uavjam_policy_out_t *out) {
  uavjam_policy_out_t o2;
  int32_t v = 0;
  uint32_t i, nh = 0;
  if (uavjam_policy_trace_q(m, x, &g_scratch, out, g_q_in, g_q_hid, g_q_adv, &v) != UAVJAM_OK) return 0;
  if (uavjam_policy_forward(m, x, &g_scratch, &o2, g_adv_f) != UAVJAM_OK) return 0;
  for (i = 0; i < m->n_hidden; ++i) nh += m->hidden[i].n_out;
  hash_bytes(h, g_q_in, m->n_inputs * sizeof g_q_in[0]);
  hash_bytes(h, g_q_hid, nh * sizeof g_q_hid[0]);
  hash_bytes(h, g_q_adv, m->n_actions * sizeof g_q_adv[0]);
  hash_u32(h, (uint32_t)v);
  hash_u32(h, out->action);
  hash_f32(h, out->q);
  hash_f32(h, out->value);
  hash_f32(h, out->adv_mean);
  for (i = 0; i < m->n_actions; ++i) hash_f32(h, g_adv_f[i]);
  return o2.action == out->action && memcmp(&o2, out, sizeof o2) == 0;
}

static uint32_t golden_mismatches(const uj_golden_t *g) {
  uint32_t bad = 0;
  int n, j, k, off;
  for (n = 0; n < g->n; ++n) {
    uavjam_policy_out_t out;
    uint64_t h = FNV_INIT;
    int32_t v;
    if (!run_one(&h, g->model, g->x + n * g->n_in, &out)) ++bad;
    (void)uavjam_policy_trace_q(g->model, g->x + n * g->n_in, &g_scratch, &out, g_q_in, g_q_hid, g_q_adv, &v);
    for (j = 0; j < g->n_in; ++j) bad += g_q_in[j] != g->q_in[n * g->n_in + j];
    for (k = 0, off = 0; k < g->n_hidden; off += g->width[k], ++k) {
      for (j = 0; j < g->width[k]; ++j) bad += g_q_hid[off + j] != g->h[k][n * g->width[k] + j];
    }
    for (j = 0; j < g->n_act; ++j) bad += g_q_adv[j] != g->adv[n * g->n_act + j];
    bad += v != g->value[n];
    bad += out.action != g->action[n];
  }
  return bad;
}

static void golden_all(void) {
  const uj_golden_t *sets[2] = {&uj_golden_none_d100, &uj_golden_test_q8};
  uint32_t p, s;
  int n;
  for (s = 0; s < 2u; ++s) {
    const uint32_t bad = golden_mismatches(sets[s]);
    check(bad == 0u, "golden vectors bit-exact:", sets[s]->name, bad);
  }
  for (p = 0; p <= uavjam_policy_count(); ++p) {
    const uavjam_model_t *m = p < uavjam_policy_count() ? uavjam_policy_find(uavjam_policy_name_at(p))
                                                        : uj_golden_test_q8.model;
    const char *name = p < uavjam_policy_count() ? uavjam_policy_name_at(p) : "test_q8";
    uint64_t h = FNV_INIT;
    uint32_t bad = 0;
    for (s = 0; s < 2u; ++s) {
      if (sets[s]->n_in != (int)m->n_inputs) continue;
      for (n = 0; n < sets[s]->n; ++n) {
        uavjam_policy_out_t out;
        if (!run_one(&h, m, sets[s]->x + n * sets[s]->n_in, &out)) ++bad;
      }
    }
    check(bad == 0u, "forward == trace on every golden input:", name, bad);
    print_hash("golden", name, h);
  }
}

/* ------------------------------------------------------------ random models */

static uint32_t g_rng = 0x9e3779b9u;
static uint32_t rnd(void) {
  g_rng ^= g_rng << 13;
  g_rng ^= g_rng >> 17;
  g_rng ^= g_rng << 5;
  return g_rng;
}
static uint32_t rnd_in(uint32_t lo, uint32_t hi) { return lo + rnd() % (hi - lo + 1u); }

static int8_t r_w0[UAVJAM_MAX_WIDTH * UAVJAM_MAX_WIDTH], r_wa[UAVJAM_MAX_ACTIONS * UAVJAM_MAX_WIDTH];
static int32_t r_b0[UAVJAM_MAX_WIDTH], r_m0[UAVJAM_MAX_WIDTH], r_ba[UAVJAM_MAX_ACTIONS], r_ma[UAVJAM_MAX_ACTIONS];
static int8_t r_s0[UAVJAM_MAX_WIDTH], r_sa[UAVJAM_MAX_ACTIONS];
static float r_inv[UAVJAM_MAX_WIDTH], r_x[UAVJAM_MAX_WIDTH];
static int16_t ref_in[UAVJAM_MAX_WIDTH], ref_h[UAVJAM_MAX_WIDTH];
static int32_t ref_adv[UAVJAM_MAX_ACTIONS];

/* rnd(p / 2^s), half away from zero, in plain int64 arithmetic */
static int64_t ref_round(int64_t p, int s) {
  const int64_t half = (int64_t)1 << (s - 1);
  return p >= 0 ? (p + half) >> s : -((-p + half) >> s);
}

static uint32_t random_case(uint64_t *h) {
  const uint32_t q16 = rnd() & 1u;
  const int32_t qa = q16 ? 32767 : 127;
  const uint32_t n_in = rnd_in(1u, UAVJAM_MAX_WIDTH), n_h = rnd_in(1u, UAVJAM_MAX_WIDTH),
                 n_a = rnd_in(1u, UAVJAM_MAX_ACTIONS);
  uavjam_layer_t hid;
  uavjam_model_t m;
  uavjam_policy_out_t out;
  uint32_t i, o, bad = 0, best = 0;
  int64_t sum = 0;
  for (i = 0; i < n_in * n_h; ++i) r_w0[i] = (int8_t)((int32_t)(rnd() % 255u) - 127);
  for (i = 0; i < n_a * n_h; ++i) r_wa[i] = (int8_t)((int32_t)(rnd() % 255u) - 127);
  for (o = 0; o < n_h; ++o) {
    r_b0[o] = (int32_t)(rnd() % 2000001u) - 1000000;
    r_m0[o] = (int32_t)((UINT32_C(1) << 30) + (rnd() >> 2));
    r_s0[o] = (int8_t)rnd_in(q16 ? 20u : 14u, q16 ? 34u : 26u);
  }
  for (o = 0; o < n_a; ++o) {
    r_ba[o] = (int32_t)(rnd() % 2000001u) - 1000000;
    r_ma[o] = (int32_t)((UINT32_C(1) << 30) + (rnd() >> 2));
    r_sa[o] = (int8_t)rnd_in(1u, 62u);
  }
  for (i = 0; i < n_in; ++i) {
    r_inv[i] = 1.0f;
    r_x[i] = (float)((int32_t)rnd_in(0u, 2u * (uint32_t)qa + 20u) - qa - 10) + ((rnd() & 3u) == 0u ? 0.5f : 0.0f);
  }
  hid = (uavjam_layer_t){n_in, n_h, NULL, NULL, r_w0, r_b0, r_m0, r_s0};
  memset(&m, 0, sizeof m);
  m.magic = UAVJAM_MODEL_MAGIC;
  m.format_version = UAVJAM_MODEL_FORMAT_VERSION;
  m.kind = q16 ? UAVJAM_MODEL_Q16 : UAVJAM_MODEL_Q8;
  m.n_inputs = n_in;
  m.n_actions = n_a;
  m.n_hidden = 1u;
  m.hidden = &hid;
  m.adv = (uavjam_layer_t){n_h, n_a, NULL, NULL, r_wa, r_ba, r_ma, r_sa};
  m.in_scale_inv = r_inv;
  m.in_bits = q16 ? 16u : 8u;
  m.adv_scale = 0.001f;
  m.value_scale = 1.0f;
  /* the reference */
  for (i = 0; i < n_in; ++i) {
    float v = r_x[i];
    int32_t t;
    if (v > (float)qa) v = (float)qa;
    if (v < (float)-qa) v = (float)-qa;
    t = (int32_t)v;
    if (v - (float)t >= 0.5f) {
      ++t;
    } else if (v - (float)t <= -0.5f) {
      --t;
    }
    ref_in[i] = (int16_t)t;
  }
  for (o = 0; o < n_h; ++o) {
    int64_t acc = r_b0[o], y;
    for (i = 0; i < n_in; ++i) acc += (int64_t)r_w0[o * n_in + i] * ref_in[i];
    y = acc <= 0 ? 0 : ref_round(acc * r_m0[o], r_s0[o]);
    ref_h[o] = (int16_t)(y > qa ? qa : y);
  }
  for (o = 0; o < n_a; ++o) {
    int64_t acc = r_ba[o], y;
    for (i = 0; i < n_h; ++i) acc += (int64_t)r_wa[o * n_h + i] * ref_h[i];
    y = ref_round(acc * r_ma[o], r_sa[o]);
    if (y > INT32_MAX) y = INT32_MAX;
    if (y < -INT32_MAX) y = -INT32_MAX;
    ref_adv[o] = (int32_t)y;
    sum += y;
    if (ref_adv[o] > ref_adv[best]) best = o;
  }
  if (!run_one(h, &m, r_x, &out)) ++bad;
  for (i = 0; i < n_in; ++i) bad += g_q_in[i] != ref_in[i];
  for (o = 0; o < n_h; ++o) bad += g_q_hid[o] != ref_h[o];
  for (o = 0; o < n_a; ++o) bad += g_q_adv[o] != ref_adv[o];
  bad += out.action != best;
  /* the mean of the advantages: the int64 -> float conversion of C, then the same float ops */
  bad += out.adv_mean != (float)sum * m.adv_scale / (float)n_a;
  return bad;
}

static void random_all(void) {
  uint64_t h = FNV_INIT;
  uint32_t bad = 0, c;
  for (c = 0; c < 160u; ++c) bad += random_case(&h);
  check(bad == 0u, "random models == int64 reference:", "160 cases", bad);
  print_hash("random", "160", h);
}

/* ------------------------------------------------------------ closed-loop mission */

#define M_NODES 8
#define M_STEPS 120
static uavjam_ctx_t g_ctx;
static uavjam_mission_t g_mission;
static uavjam_sensor_t g_sensor;
static uavjam_radio_t g_radio;

static void mission_run(const char *name, const uavjam_model_t *model) {
  /* inside the operating envelope of the committed policies: nodes in [-30, 30]^2, their two
   * no-fly zones, destination in [-50, 50]^2 */
  static const float node_xy[M_NODES][2] = {{-30.0f, 0.0f}, {-10.0f, 28.0f}, {12.0f, 26.0f}, {29.0f, 5.0f},
                                            {20.0f, -10.0f}, {-5.0f, -29.0f}, {-25.0f, -12.0f}, {5.0f, 5.0f}};
  uint64_t h = FNV_INIT;
  float pos[2] = {-40.0f, -40.0f}, heading = 0.7f;
  int32_t sched = UAVJAM_NO_NODE;
  uint32_t step, n, bad = 0, n_ok = 0;
  int rc;
  uavjam_mission_default(&g_mission);
  if (model && model->envelope) g_mission.deadline_s = model->envelope->deadline_s; /* uavjam_init checks it */
  if (model && model->layout_hash == uavjam_features_hash(UAVJAM_LAYOUT_IJDEF)) {
    g_mission.layout = UAVJAM_LAYOUT_IJDEF; /* a defence against the UAV jammer: the sighting below is its input */
  }
  g_mission.n_nodes = M_NODES;
  for (n = 0; n < M_NODES; ++n) {
    g_mission.node_pos_m[n][0] = node_xy[n][0];
    g_mission.node_pos_m[n][1] = node_xy[n][1];
    g_mission.node_data[n] = 2.0f + 0.5f * (float)n;
  }
  g_mission.dest_m[0] = 40.0f;
  g_mission.dest_m[1] = 40.0f;
  g_mission.n_nfz = 2;
  g_mission.nfz[0] = (uavjam_rect_t){{-35.0f, 10.0f}, {-20.0f, 25.0f}};
  g_mission.nfz[1] = (uavjam_rect_t){{15.0f, -30.0f}, {30.0f, -15.0f}};
  memset(&g_ctx, 0, sizeof g_ctx);
  rc = uavjam_init(&g_ctx, &g_mission, model);
  hash_u32(&h, (uint32_t)rc);
  if (rc != UAVJAM_OK) {
    uj_puts("# mission: uavjam_init refused the mission: ");
    uj_put_u32((uint32_t)-rc);
    uj_puts(" (minus the code)\n");
    ++bad;
  }
  for (step = 0; step < M_STEPS; ++step) {
    const float t = (float)step * g_mission.dt_s;
    const float jx = -20.0f + 0.4f * t, jy = 10.0f - 0.2f * t;
    uavjam_cmd_t cmd;
    float in_w, dx, dy;
    memset(&g_sensor, 0, sizeof g_sensor);
    memset(&g_radio, 0, sizeof g_radio);
    g_sensor.seq = step;
    g_sensor.t_s = t;
    g_sensor.pos_m[0] = pos[0];
    g_sensor.pos_m[1] = pos[1];
    g_sensor.heading_rad = heading;
    g_sensor.n_neighbours = 1;
    g_sensor.neighbours[0].pos_m[0] = pos[0] + 6.0f - 0.05f * t;
    g_sensor.neighbours[0].pos_m[1] = pos[1] - 4.0f;
    g_sensor.neighbours[0].vel_mps[0] = -0.05f;
    g_sensor.neighbours[0].radius_m = 1.5f;
    dx = jx - pos[0];
    dy = jy - pos[1];
    g_sensor.jammer_seen = (uint8_t)(dx * dx + dy * dy < g_mission.sensing_radius_m * g_mission.sensing_radius_m);
    g_sensor.jammer_pos_m[0] = jx;
    g_sensor.jammer_pos_m[1] = jy;
    g_sensor.jammer_vel_mps[0] = 0.4f;
    g_sensor.jammer_vel_mps[1] = -0.2f;
    in_w = 1e-10f + uavjam_rx_power_w(0.05f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 10.0f);
    g_radio.seq = step;
    g_radio.n_nodes = M_NODES;
    for (n = 0; n < M_NODES; ++n) {
      const float ex = node_xy[n][0] - pos[0], ey = node_xy[n][1] - pos[1];
      g_radio.rsrp_w[n] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(ex * ex + ey * ey), 10.0f);
    }
    g_radio.in_w = in_w;
    g_radio.rx_node = sched;
    g_radio.rx_data = 0.0f;
    if (sched >= 0) {
      const float sinr = g_radio.rsrp_w[sched] / in_w;
      g_radio.rx_data = uavjam_rate_eff(sinr, g_mission.sinr_threshold) * g_mission.dt_s * 0.05f;
    }
    if (step % 23u == 22u) g_radio.in_w = -1.0f; /* malformed: refused, safe hover, ctx unchanged */
    rc = uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd);
    hash_u32(&h, (uint32_t)rc);
    hash_f32(&h, cmd.vel_mps[0]);
    hash_f32(&h, cmd.vel_mps[1]);
    hash_f32(&h, cmd.heading_unit[0]);
    hash_f32(&h, cmd.heading_unit[1]);
    hash_f32(&h, cmd.heading_rad);
    hash_u32(&h, cmd.action);
    hash_u32(&h, (uint32_t)cmd.sched_node);
    hash_f32(&h, cmd.q);
    hash_f32(&h, cmd.value);
    hash_u32(&h, cmd.flags);
    hash_u32(&h, (uint32_t)cmd.status);
    hash_bytes(&h, g_ctx.obs.x, g_ctx.obs.n * sizeof g_ctx.obs.x[0]);
    if (rc != UAVJAM_OK) {
      bad += !(cmd.flags & UAVJAM_CMD_SAFE) || cmd.vel_mps[0] != 0.0f || cmd.vel_mps[1] != 0.0f;
      continue;
    }
    ++n_ok;
    sched = cmd.sched_node;
    pos[0] += cmd.vel_mps[0] * g_mission.dt_s;
    pos[1] += cmd.vel_mps[1] * g_mission.dt_s;
    heading = cmd.heading_rad;
  }
  hash_f32(&h, pos[0]);
  hash_f32(&h, pos[1]);
  bad += n_ok < M_STEPS / 2u; /* most reports are accepted decisions */
  check(bad == 0u, "mission: accepted by init, refusals are safe hovers:", name, bad);
  print_hash("mission", name, h);
}

static void mission_all(void) {
  uint32_t p;
  mission_run("no_policy", NULL);
  for (p = 0; p < uavjam_policy_count(); ++p) mission_run(uavjam_policy_name_at(p), uavjam_policy_find(uavjam_policy_name_at(p)));
  mission_run("test_q8", uj_golden_test_q8.model);
}

int main(void) {
  golden_all();
  random_all();
  mission_all();
  uj_puts("hash total all ");
  put_hex64(g_total);
  uj_puts("\nbitcheck: ");
  uj_put_u32(g_pass);
  uj_puts(" passed, ");
  uj_put_u32(g_fail);
  uj_puts(" failed\n");
  return g_fail == 0u ? 0 : 1;
}
