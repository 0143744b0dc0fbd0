/*
 * CMocka tests of the integrator contract of uavjam.h: the rate contract (radio data counted
 * once per seq, the held command between decisions, time jumps), atomic re-init, the error
 * detail, the mission domain (no accepted mission gives a NaN/Inf feature), the operating
 * envelope of a generated policy (shifted frame, missing no-fly zones, REPORT mode), the
 * frame and unit helpers, and the version.
 */
#include "test_util.h"

#include <stdio.h>

#include "uavjam/blob.h"
#include "../../libuavjam/policies/none_d100.h"

#define PI_D 3.14159265358979323846
#define M0 uavjam_policy_none_d100

static uavjam_ctx_t g_ctx, g_ctx1, g_snap;
static uavjam_mission_t g_m;
static uavjam_sensor_t g_s;
static uavjam_radio_t g_r;

static const float k_nodes[5][2] = {{-20.0f, -5.0f}, {-5.0f, 12.0f}, {10.0f, -20.0f}, {22.0f, 18.0f}, {0.0f, 0.0f}};

/* A mission inside the envelope of the committed policies: 5 nodes, destination (45, 45),
 * the trained no-fly zones (from the model's envelope). */
static void envelope_mission(uavjam_mission_t *m) {
  assert_int_equal(uavjam_mission_default(m), UAVJAM_OK);
  assert_int_equal(uavjam_mission_from_envelope(m, &M0), UAVJAM_OK);
  m->n_nodes = 5u;
  for (uint32_t i = 0; i < 5u; ++i) {
    m->node_pos_m[i][0] = k_nodes[i][0];
    m->node_pos_m[i][1] = k_nodes[i][1];
    m->node_data[i] = 10.0f;
  }
  m->dest_m[0] = 45.0f;
  m->dest_m[1] = 45.0f;
}

/* Reports of a straight flight from (-45, -45) at 2 m/s along the diagonal, at time t. */
static void reports_at(float t, uint32_t radio_seq, int32_t rx_node, float rx_data) {
  const float v = 2.0f / 1.41421356f;
  memset(&g_s, 0, sizeof g_s);
  memset(&g_r, 0, sizeof g_r);
  g_s.t_s = t;
  g_s.pos_m[0] = -45.0f + v * t;
  g_s.pos_m[1] = -45.0f + v * t;
  g_s.vel_mps[0] = v;
  g_s.vel_mps[1] = v;
  g_s.heading_rad = (float)(PI_D / 4.0);
  g_r.seq = radio_seq;
  g_r.n_nodes = g_m.n_nodes;
  for (uint32_t i = 0; i < g_m.n_nodes; ++i) {
    const float dx = g_m.node_pos_m[i][0] - g_s.pos_m[0], dy = g_m.node_pos_m[i][1] - g_s.pos_m[1];
    g_r.rsrp_w[i] = uavjam_rx_power_w(0.01f, 2.0f, uavjam_sqrtf(dx * dx + dy * dy), 50.0f);
  }
  g_r.in_w = 1e-6f;
  g_r.rx_node = rx_node;
  g_r.rx_data = rx_data;
}

/* ------------------------------------------------------------ rate contract */

static void test_repeated_radio_seq_counts_once(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  envelope_mission(&g_m);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  /* the same report (seq 2: 2 units from node 1) five times, one per second */
  for (int k = 1; k <= 5; ++k) {
    reports_at((float)k, 2u, 1, 2.0f);
    assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
    assert_close(g_ctx.ledger.remaining[1], 8.0, 0.0);
    assert_int_equal((cmd.flags & UAVJAM_CMD_RADIO_REPEAT) != 0u, k > 1);
    assert_int_equal((g_ctx.obs.flags & UAVJAM_OBS_RADIO_REPEAT) != 0u, k > 1);
  }
  /* an older seq is not counted either; a newer one is */
  reports_at(6.0f, 1u, 1, 2.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_close(g_ctx.ledger.remaining[1], 8.0, 0.0);
  assert_true((cmd.flags & UAVJAM_CMD_RADIO_REPEAT) != 0u);
  reports_at(7.0f, 3u, 1, 2.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_close(g_ctx.ledger.remaining[1], 6.0, 0.0);
  assert_true((cmd.flags & UAVJAM_CMD_RADIO_REPEAT) == 0u);
  /* serial-number order: seq wraps around from 2^32 - 1 to 0 */
  const uint32_t seqs[5] = {0x40000000u, 0x80000000u, 0xc0000000u, 0xffffffffu, 0u};
  for (int k = 0; k < 5; ++k) {
    reports_at(8.0f + (float)k, seqs[k], 1, 1.0f);
    assert_int_equal(uavjam_observe(&g_ctx, &g_s, &g_r, NULL), UAVJAM_OK);
  }
  assert_close(g_ctx.ledger.remaining[1], 1.0, 0.0);
}

/* A 50 Hz loop reusing the latest radio report decides at the same times, with the same bits,
 * and subtracts the same data as a 1 Hz loop. */
static void test_50hz_loop_holds_and_matches_1hz(void **state) {
  (void)state;
  uavjam_cmd_t c50, c1;
  uint32_t decisions = 0, held = 0;
  envelope_mission(&g_m);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  assert_int_equal(uavjam_init(&g_ctx1, &g_m, &M0), UAVJAM_OK);
  int32_t rx = UAVJAM_NO_NODE;
  for (int sec = 0; sec < 20; ++sec) {
    /* 1 Hz: one step per second */
    reports_at((float)sec, (uint32_t)sec + 1u, rx, rx >= 0 ? 2.0f : 0.0f);
    assert_int_equal(uavjam_step(&g_ctx1, &g_s, &g_r, &c1), UAVJAM_OK);
    /* 50 Hz: the same radio report (same seq) in every tick of the second */
    for (int tick = 0; tick < 50; ++tick) {
      const float t = (float)sec + 0.02f * (float)tick;
      reports_at(t, (uint32_t)sec + 1u, rx, rx >= 0 ? 2.0f : 0.0f);
      assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &c50), UAVJAM_OK);
      if (tick == 0) {
        ++decisions;
        assert_true((c50.flags & UAVJAM_CMD_HELD) == 0u);
        assert_int_equal(c50.action, c1.action);
        assert_memory_equal(c50.vel_mps, c1.vel_mps, sizeof c1.vel_mps);
        assert_memory_equal(&c50.q, &c1.q, sizeof c1.q);
        assert_memory_equal(g_ctx.obs.x, g_ctx1.obs.x, sizeof g_ctx.obs.x);
      } else {
        ++held;
        assert_true((c50.flags & UAVJAM_CMD_HELD) != 0u);
        assert_int_equal(c50.action, c1.action);
      }
      assert_memory_equal(g_ctx.ledger.remaining, g_ctx1.ledger.remaining, sizeof g_ctx.ledger.remaining);
    }
    rx = c1.sched_node;
  }
  assert_int_equal(decisions, 20u);
  assert_int_equal(g_ctx.n_decisions, 20u);
  assert_int_equal(held, 20u * 49u);
  assert_true(g_ctx.obs.remaining_total < 50.0f); /* data was collected, once per report */
}

static void test_time_jump_flagged(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  envelope_mission(&g_m);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  reports_at(3.0f, 2u, UAVJAM_NO_NODE, 0.0f); /* 3 dt: not a jump */
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_TIME_JUMP) == 0u);
  reports_at(10.0f, 3u, UAVJAM_NO_NODE, 0.0f); /* 7 dt */
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_TIME_JUMP) != 0u);
  assert_true((g_ctx.obs.flags & UAVJAM_OBS_TIME_JUMP) != 0u);
  reports_at(11.0f, 4u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_TIME_JUMP) == 0u);
}

/* ------------------------------------------------------- re-init and detail */

static void test_refused_reinit_keeps_mission(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  uavjam_mission_t bad;
  uint32_t field = 0;
  envelope_mission(&g_m);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  bad = g_m;
  bad.deadline_s = NAN;
  assert_int_equal(uavjam_init(&g_ctx, &bad, &M0), UAVJAM_ENONFINITE);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  assert_int_equal(uavjam_mission_check(&bad, &M0, &field), UAVJAM_ENONFINITE);
  assert_int_equal(field, UAVJAM_FIELD_DEADLINE);
  assert_string_equal(uavjam_field_name(field), "mission.deadline_s");
  bad = g_m;
  bad.n_headings = 8u; /* the policy has 37 actions */
  assert_int_equal(uavjam_init(&g_ctx, &bad, &M0), UAVJAM_ESHAPE);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  assert_int_equal(uavjam_init(&g_ctx, NULL, &M0), UAVJAM_EINVAL);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  /* the running mission keeps flying */
  reports_at(1.0f, 2u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_int_equal(cmd.status, UAVJAM_OK);
  assert_int_equal(cmd.detail, UAVJAM_FIELD_NONE);
}

static void test_error_detail_names_field(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  uint32_t field;
  envelope_mission(&g_m);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  g_r.in_w = -1.0f;
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_EINVAL);
  assert_int_equal(cmd.detail, UAVJAM_FIELD_IN);
  assert_string_equal(uavjam_field_name(cmd.detail), "radio.in_w");
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  g_s.vel_mps[1] = INFINITY;
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_ENONFINITE);
  assert_int_equal(cmd.detail, UAVJAM_FIELD_VEL);
  assert_int_equal(uavjam_reports_check(&g_ctx, &g_s, &g_r, &field), UAVJAM_ENONFINITE);
  assert_int_equal(field, UAVJAM_FIELD_VEL);
  reports_at(0.0f, 1u, 7, 1.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_ERANGE);
  assert_int_equal(cmd.detail, UAVJAM_FIELD_RX);
  /* every field has a name, distinct ones */
  for (uint32_t f = 0; f < UAVJAM_FIELD_COUNT; ++f) {
    assert_string_not_equal(uavjam_field_name(f), "unknown field");
    for (uint32_t g = 0; g < f; ++g) assert_string_not_equal(uavjam_field_name(f), uavjam_field_name(g));
  }
  assert_string_equal(uavjam_field_name(UAVJAM_FIELD_COUNT), "unknown field");
  assert_string_not_equal(uavjam_strerror(UAVJAM_EABI), "unknown error");
  assert_string_not_equal(uavjam_strerror(UAVJAM_EENVELOPE), "unknown error");
  assert_string_not_equal(uavjam_strerror(UAVJAM_EBLOB), "unknown error");
}

static void test_abi_mismatch_refused(void **state) {
  (void)state;
  uavjam_mission_default(&g_m);
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  assert_int_equal(uavjam_init_abi(&g_ctx, &g_m, NULL, UAVJAM_ABI_HASH ^ 1u, sizeof g_ctx), UAVJAM_EABI);
  assert_int_equal(uavjam_init_abi(&g_ctx, &g_m, NULL, UAVJAM_ABI_HASH, sizeof g_ctx - 8u), UAVJAM_EABI);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  assert_int_equal(uavjam_abi_hash(), UAVJAM_ABI_HASH);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, NULL), UAVJAM_OK);
}

/* ---------------------------------------------------------- mission domain */

static void expect_mission_refused(const uavjam_mission_t *m, int code, uint32_t want_field, const char *what) {
  uint32_t field = 0;
  int rc = uavjam_mission_check(m, NULL, &field);
  if (rc != code || field != want_field) {
    fail_msg("%s: code %d field %s, expected %d field %s", what, rc, uavjam_field_name(field), code,
             uavjam_field_name(want_field));
  }
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  rc = uavjam_init(&g_ctx, m, NULL);
  if (rc != code) fail_msg("%s: init returned %d", what, rc);
  if (memcmp(&g_ctx, &g_snap, sizeof g_ctx) != 0) fail_msg("%s: refused init changed the context", what);
}

static void test_mission_domain(void **state) {
  (void)state;
  uavjam_mission_t m;
  uavjam_sensor_t s;
  uavjam_radio_t r;
  /* the fuzzer's case: deadline 3.4e38, vmax 1.2e-38, a first report at t = -3.4e38 */
  uavjam_mission_default(&m);
  m.deadline_s = 3.4e38f;
  expect_mission_refused(&m, UAVJAM_EINVAL, UAVJAM_FIELD_DEADLINE, "deadline 3.4e38");
  uavjam_mission_default(&m);
  m.vmax_mps = 1.2e-38f;
  expect_mission_refused(&m, UAVJAM_EINVAL, UAVJAM_FIELD_VMAX, "vmax 1.2e-38");
  uavjam_mission_default(&m);
  assert_int_equal(uavjam_init(&g_ctx, &m, NULL), UAVJAM_OK);
  memset(&s, 0, sizeof s);
  memset(&r, 0, sizeof r);
  r.in_w = 1e-6f;
  r.rx_node = UAVJAM_NO_NODE;
  s.t_s = -3.4e38f;
  uint32_t field = 0;
  assert_int_equal(uavjam_reports_check(&g_ctx, &s, &r, &field), UAVJAM_EINVAL);
  assert_int_equal(field, UAVJAM_FIELD_T);
  /* each bound, just outside */
  const struct {
    float *f;
    float v;
    uint32_t field;
  } cases[] = {
      {&m.arrival_radius_m, 0.0f, UAVJAM_FIELD_ARRIVAL_RADIUS}, {&m.arrival_radius_m, 2e4f, UAVJAM_FIELD_ARRIVAL_RADIUS},
      {&m.deadline_s, 0.5f, UAVJAM_FIELD_DEADLINE},               {&m.deadline_s, 2e6f, UAVJAM_FIELD_DEADLINE},
      {&m.dt_s, 1e-4f, UAVJAM_FIELD_DT},                          {&m.dt_s, 4000.0f, UAVJAM_FIELD_DT},
      {&m.vmax_mps, 1e-3f, UAVJAM_FIELD_VMAX},                    {&m.vmax_mps, 2e3f, UAVJAM_FIELD_VMAX},
      {&m.sinr_threshold, 0.0f, UAVJAM_FIELD_SINR_THRESHOLD},     {&m.sinr_threshold, 2e6f, UAVJAM_FIELD_SINR_THRESHOLD},
      {&m.radius_m, -1.0f, UAVJAM_FIELD_RADIUS},                  {&m.radius_m, 2e3f, UAVJAM_FIELD_RADIUS},
      {&m.sensing_radius_m, 0.0f, UAVJAM_FIELD_SENSING_RADIUS},   {&m.sensing_radius_m, 2e5f, UAVJAM_FIELD_SENSING_RADIUS},
      {&m.max_turn_rad, 4.0f, UAVJAM_FIELD_MAX_TURN},             {&m.dest_m[0], 2e6f, UAVJAM_FIELD_DEST},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    char what[64];
    uavjam_mission_default(&m);
    *cases[i].f = cases[i].v;
    snprintf(what, sizeof what, "case %zu (%s = %g)", i, uavjam_field_name(cases[i].field), (double)cases[i].v);
    expect_mission_refused(&m, UAVJAM_EINVAL, cases[i].field, what);
  }
  uavjam_mission_default(&m);
  m.n_nodes = 1u;
  m.node_data[0] = 2e9f;
  expect_mission_refused(&m, UAVJAM_EINVAL, UAVJAM_FIELD_NODE_DATA, "node data 2e9");
  uavjam_mission_default(&m);
  m.envelope_mode = 7u;
  expect_mission_refused(&m, UAVJAM_EINVAL, UAVJAM_FIELD_ENVELOPE_MODE, "envelope mode 7");
}

/* Random missions and reports at the edges of the accepted domains: every feature finite. */
static float edge(float lo, float hi) {
  switch (rng_u32() % 4u) {
    case 0: return lo;
    case 1: return hi;
    default: return lo + (float)rng_unit() * (hi - lo);
  }
}

static void test_no_accepted_input_gives_nonfinite_feature(void **state) {
  (void)state;
  uavjam_mission_t m;
  uavjam_obs_t o;
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    uavjam_mission_default(&m);
    m.layout = rng_u32() % 2u ? UAVJAM_LAYOUT_IJDEF : UAVJAM_LAYOUT_BASE;
    m.dt_s = edge(UAVJAM_MIN_DT_S, UAVJAM_MAX_DT_S);
    m.deadline_s = edge(m.dt_s, UAVJAM_MAX_DEADLINE_S);
    m.vmax_mps = edge(UAVJAM_MIN_VMAX_MPS, UAVJAM_MAX_VMAX_MPS);
    m.radius_m = edge(0.0f, UAVJAM_MAX_RADIUS_M);
    m.arrival_radius_m = edge(1e-6f, UAVJAM_MAX_ARRIVAL_RADIUS_M);
    m.dest_m[0] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
    m.dest_m[1] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
    m.n_nodes = 3u;
    m.n_nfz = 1u;
    m.nfz[0].min_m[0] = m.nfz[0].min_m[1] = -UAVJAM_MAX_ABS_POS_M;
    m.nfz[0].max_m[0] = m.nfz[0].max_m[1] = edge(-UAVJAM_MAX_ABS_POS_M + 1.0f, UAVJAM_MAX_ABS_POS_M);
    for (uint32_t i = 0; i < 3u; ++i) {
      m.node_pos_m[i][0] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      m.node_pos_m[i][1] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      m.node_data[i] = edge(0.0f, UAVJAM_MAX_NODE_DATA);
    }
    if (uavjam_init(&g_ctx, &m, NULL) != UAVJAM_OK) continue;
    for (int k = 0; k < 3; ++k) {
      memset(&g_s, 0, sizeof g_s);
      memset(&g_r, 0, sizeof g_r);
      g_s.t_s = edge(0.0f, UAVJAM_MAX_T_S);
      if (k > 0 && g_s.t_s < g_ctx.last_t_s) g_s.t_s = g_ctx.last_t_s;
      g_s.pos_m[0] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      g_s.pos_m[1] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      g_s.vel_mps[0] = edge(-UAVJAM_MAX_ABS_VEL_MPS, UAVJAM_MAX_ABS_VEL_MPS);
      g_s.vel_mps[1] = edge(-UAVJAM_MAX_ABS_VEL_MPS, UAVJAM_MAX_ABS_VEL_MPS);
      g_s.heading_rad = edge(-UAVJAM_MAX_ABS_HEADING_RAD, UAVJAM_MAX_ABS_HEADING_RAD);
      g_s.n_neighbours = 1u;
      g_s.neighbours[0].pos_m[0] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      g_s.neighbours[0].vel_mps[1] = edge(-UAVJAM_MAX_ABS_VEL_MPS, UAVJAM_MAX_ABS_VEL_MPS);
      g_s.neighbours[0].radius_m = edge(0.0f, UAVJAM_MAX_ABS_POS_M);
      g_s.jammer_seen = (uint8_t)(rng_u32() % 2u);
      g_s.jammer_pos_m[0] = edge(-UAVJAM_MAX_ABS_POS_M, UAVJAM_MAX_ABS_POS_M);
      g_s.jammer_vel_mps[0] = edge(-UAVJAM_MAX_ABS_VEL_MPS, UAVJAM_MAX_ABS_VEL_MPS);
      g_r.seq = (uint32_t)k;
      g_r.n_nodes = 3u;
      for (uint32_t i = 0; i < 3u; ++i) g_r.rsrp_w[i] = edge(0.0f, UAVJAM_MAX_POWER_W);
      g_r.in_w = edge(1e-38f, UAVJAM_MAX_POWER_W);
      g_r.rx_node = UAVJAM_NO_NODE;
      int rc = uavjam_observe(&g_ctx, &g_s, &g_r, &o);
      if (rc != UAVJAM_OK) fail_msg("trial %d report %d refused: %s", trial, k, uavjam_strerror(rc));
      ++accepted;
      for (uint32_t j = 0; j < o.n; ++j) {
        if (!isfinite(o.x[j])) fail_msg("trial %d report %d: feature %u = %g", trial, k, j, (double)o.x[j]);
      }
    }
  }
  assert_true(accepted > 3000);
}

/* --------------------------------------------------------------- envelope */

static void test_envelope_of_committed_policy(void **state) {
  (void)state;
  const uavjam_envelope_t *e = M0.envelope;
  assert_non_null(e);
  assert_int_equal(e->n_nfz, 2u);
  assert_close(e->area_min_m[0], -50.0, 0.0);
  assert_close(e->node_area_max_m[1], 30.0, 0.0);
  assert_int_equal(e->n_nodes_min, 5u);
  assert_int_equal(e->n_nodes_max, 10u);
  assert_close(e->altitude_m, 50.0, 0.0);
  assert_close(e->node_power_w, 0.01, 1e-9);
  envelope_mission(&g_m);
  assert_int_equal(uavjam_envelope_check(&M0, &g_m, NULL), UAVJAM_OK);
  assert_int_equal(uavjam_init(&g_ctx, &g_m, &M0), UAVJAM_OK);
  assert_int_equal(g_ctx.envelope_status, UAVJAM_OK);
}

static void expect_outside(const uavjam_mission_t *m, uint32_t want_field, const char *what) {
  uint32_t field = 0;
  uavjam_cmd_t cmd;
  int rc = uavjam_mission_check(m, &M0, &field);
  if (rc != UAVJAM_EENVELOPE || field != want_field) {
    fail_msg("%s: %d (%s), expected UAVJAM_EENVELOPE (%s)", what, rc, uavjam_field_name(field),
             uavjam_field_name(want_field));
  }
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  assert_int_equal(uavjam_init(&g_ctx, m, &M0), UAVJAM_EENVELOPE);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  /* REPORT mode: accepted, every command flagged */
  uavjam_mission_t rep = *m;
  rep.envelope_mode = UAVJAM_ENVELOPE_REPORT;
  assert_int_equal(uavjam_init(&g_ctx, &rep, &M0), UAVJAM_OK);
  assert_int_equal(g_ctx.envelope_status, UAVJAM_EENVELOPE);
  assert_int_equal(g_ctx.envelope_field, want_field);
  g_m = rep;
  reports_at(0.0f, 1u, UAVJAM_NO_NODE, 0.0f);
  assert_int_equal(uavjam_step(&g_ctx, &g_s, &g_r, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_OUTSIDE_ENVELOPE) != 0u);
}

static void test_shifted_frame_outside_envelope(void **state) {
  (void)state;
  uavjam_mission_t m;
  /* the same mission shifted by 45 m and by 500 m east in the local frame */
  const float shifts[2] = {45.0f, 500.0f};
  for (int k = 0; k < 2; ++k) {
    envelope_mission(&m);
    for (uint32_t i = 0; i < m.n_nodes; ++i) m.node_pos_m[i][0] += shifts[k];
    m.dest_m[0] += shifts[k];
    for (uint32_t z = 0; z < m.n_nfz; ++z) {
      m.nfz[z].min_m[0] += shifts[k];
      m.nfz[z].max_m[0] += shifts[k];
    }
    expect_outside(&m, UAVJAM_FIELD_NODE_POS, shifts[k] < 100.0f ? "shift 45 m" : "shift 500 m");
  }
  /* only the destination outside */
  envelope_mission(&m);
  m.dest_m[1] = 60.0f;
  expect_outside(&m, UAVJAM_FIELD_DEST, "destination at y = 60");
}

static void test_mission_without_trained_nfz_outside(void **state) {
  (void)state;
  uavjam_mission_t m;
  envelope_mission(&m);
  m.n_nfz = 0u; /* the old README snippet: no no-fly zones */
  expect_outside(&m, UAVJAM_FIELD_NFZ, "no no-fly zones");
  envelope_mission(&m);
  m.nfz[1].max_m[0] += 1.0f;
  expect_outside(&m, UAVJAM_FIELD_NFZ, "a zone 1 m wider");
  /* the zones in the other order are the same set */
  envelope_mission(&m);
  uavjam_rect_t t = m.nfz[0];
  m.nfz[0] = m.nfz[1];
  m.nfz[1] = t;
  assert_int_equal(uavjam_mission_check(&m, &M0, NULL), UAVJAM_OK);
  envelope_mission(&m);
  m.n_nodes = 3u;
  expect_outside(&m, UAVJAM_FIELD_N_NODES, "3 nodes");
  envelope_mission(&m);
  m.deadline_s = 80.0f;
  expect_outside(&m, UAVJAM_FIELD_DEADLINE, "deadline 80 s");
  envelope_mission(&m);
  m.vmax_mps = 5.0f;
  expect_outside(&m, UAVJAM_FIELD_VMAX, "vmax 5");
  /* no envelope, no check */
  uavjam_model_t bare = M0;
  bare.envelope = NULL;
  m.vmax_mps = 3.0f;
  m.n_nfz = 0u;
  assert_int_equal(uavjam_mission_check(&m, &bare, NULL), UAVJAM_OK);
  assert_int_equal(uavjam_mission_from_envelope(&m, &bare), UAVJAM_EINVAL);
}

/* ------------------------------------------------------ frames and version */

static void test_frames_and_units(void **state) {
  (void)state;
  const float origin[2] = {100.0f, -200.0f}; /* NED of the mission-area centre */
  const float ned[2] = {130.0f, -150.0f};    /* 30 m north, 50 m east of it */
  float xy[2], back[2], v[2];
  uavjam_local_from_ned(origin, ned, xy);
  assert_close(xy[0], 50.0, 0.0);
  assert_close(xy[1], 30.0, 0.0);
  uavjam_ned_from_local(origin, xy, back);
  assert_close(back[0], ned[0], 0.0);
  assert_close(back[1], ned[1], 0.0);
  const float vned[2] = {1.0f, 2.0f};
  uavjam_local_vel_from_ned(vned, v);
  assert_close(v[0], 2.0, 0.0);
  assert_close(v[1], 1.0, 0.0);
  uavjam_ned_vel_from_local(v, back);
  assert_close(back[0], 1.0, 0.0);
  /* yaw 0 (north) is heading pi/2; yaw pi/2 (east) is heading 0; west is pi */
  assert_close(uavjam_heading_from_yaw_ned(0.0f), PI_D / 2.0, 1e-6);
  assert_close(uavjam_heading_from_yaw_ned((float)(PI_D / 2.0)), 0.0, 1e-6);
  assert_close(fabs(uavjam_heading_from_yaw_ned((float)(-PI_D / 2.0))), PI_D, 1e-6);
  for (int k = -20; k <= 20; ++k) {
    const float yaw = 0.3f * (float)k;
    const float h = uavjam_heading_from_yaw_ned(yaw);
    assert_true(h > -3.1416f && h <= 3.1416f);
    assert_close(cos(h), sin((double)yaw), 1e-5);
    assert_close(sin(h), cos((double)yaw), 1e-5);
    const float y2 = uavjam_yaw_ned_from_heading(h);
    assert_close(cos(y2), cos((double)yaw), 1e-5);
    assert_close(sin(y2), sin((double)yaw), 1e-5);
  }
  assert_rclose(uavjam_w_from_dbm(30.0f), 1.0, 1e-6, 0.0);
  assert_rclose(uavjam_w_from_dbm(10.0f), 0.01, 1e-5, 0.0);
  assert_rclose(uavjam_w_from_dbm(-60.0f), 1e-9, 1e-5, 0.0);
  assert_close(uavjam_dbm_from_w(1e-3f), 0.0, 1e-4);
  assert_close(uavjam_dbm_from_w(1e-6f), -30.0, 1e-4);
  assert_close(uavjam_dbm_from_w(0.01f), 10.0, 1e-4);
}

/* The formats of each release. A change of the model or blob format without a new version (and
 * a row here and a CHANGELOG.md entry) fails this test. */
static const struct {
  int version;
  unsigned model_format, blob_format;
} k_releases[] = {{200, 3u, 1u}};

static void test_version(void **state) {
  (void)state;
  char want[32], line[256];
  size_t i;
  int found = 0;
  for (i = 0; i < sizeof k_releases / sizeof k_releases[0]; ++i) {
    if (k_releases[i].version != UAVJAM_VERSION_NUMBER) continue;
    found = 1;
    assert_int_equal(k_releases[i].model_format, UAVJAM_MODEL_FORMAT_VERSION);
    assert_int_equal(k_releases[i].blob_format, UAVJAM_BLOB_VERSION);
  }
  if (!found) fail_msg("version %d has no row in k_releases (formats of the release)", UAVJAM_VERSION_NUMBER);
  /* CHANGELOG.md has a section for this version */
  snprintf(want, sizeof want, "## %d.%d.%d", UAVJAM_VERSION_MAJOR, UAVJAM_VERSION_MINOR, UAVJAM_VERSION_PATCH);
  {
    FILE *f = fopen("CHANGELOG.md", "r");
    found = 0;
    if (!f) fail_msg("cannot open CHANGELOG.md (run from the repository root)");
    while (fgets(line, sizeof line, f)) {
      if (strncmp(line, want, strlen(want)) == 0 && (line[strlen(want)] == '\n' || line[strlen(want)] == ' ')) found = 1;
    }
    fclose(f);
    if (!found) fail_msg("CHANGELOG.md has no '%s' section", want);
  }
  assert_int_equal(uavjam_version(), UAVJAM_VERSION_NUMBER);
  assert_int_equal(UAVJAM_VERSION_NUMBER,
                   UAVJAM_VERSION_MAJOR * 10000 + UAVJAM_VERSION_MINOR * 100 + UAVJAM_VERSION_PATCH);
  snprintf(want, sizeof want, "%d.%d.%d", UAVJAM_VERSION_MAJOR, UAVJAM_VERSION_MINOR, UAVJAM_VERSION_PATCH);
  assert_string_equal(uavjam_version_string(), want);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_repeated_radio_seq_counts_once),
      cmocka_unit_test(test_50hz_loop_holds_and_matches_1hz),
      cmocka_unit_test(test_time_jump_flagged),
      cmocka_unit_test(test_refused_reinit_keeps_mission),
      cmocka_unit_test(test_error_detail_names_field),
      cmocka_unit_test(test_abi_mismatch_refused),
      cmocka_unit_test(test_mission_domain),
      cmocka_unit_test(test_no_accepted_input_gives_nonfinite_feature),
      cmocka_unit_test(test_envelope_of_committed_policy),
      cmocka_unit_test(test_shifted_frame_outside_envelope),
      cmocka_unit_test(test_mission_without_trained_nfz_outside),
      cmocka_unit_test(test_frames_and_units),
      cmocka_unit_test(test_version),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
