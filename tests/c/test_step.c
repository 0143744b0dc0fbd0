/*
 * CMocka tests of the onboard loop through uavjam.h: mission defaults, init,
 * observe (ledger, schedule, flags, jammer track), act (action decoding), step
 * (without and with a policy), and every bad-input path: the documented code,
 * a safe hover from uavjam_step, and a context left byte-for-byte unchanged.
 */
#include "test_util.h"

#include <stdio.h>

#define PI_D 3.14159265358979323846
#define N_NODES 3
#define N_ACTIONS 37

/* The context is tens of KB: file scope, zeroed before use. */
static uavjam_ctx_t g_ctx;
static uavjam_ctx_t g_ctx2;
static uavjam_ctx_t g_snap;
static uavjam_mission_t g_mission;
static uavjam_sensor_t g_sensor;
static uavjam_radio_t g_radio;
static uavjam_obs_t g_obs;
static uavjam_obs_t g_obs2;
static uavjam_obs_t g_obs_sentinel;

#define OWN(i) (UAVJAM_FEAT_OFF_OWN + (i))
#define NODE(s, i) (UAVJAM_FEAT_OFF_NODES + (s) * UAVJAM_FEAT_NODE_W + (i))
#define TIME(i) (UAVJAM_FEAT_OFF_TIME + (i))
#define JAM(r, i) (UAVJAM_FEAT_OFF_JAM + (r) * UAVJAM_FEAT_JAM_W + (i))

/* Mission: 3 nodes, destination (40, 30) (50 m from the start at the origin, u = (0.8, 0.6)). */
static void make_mission(uint32_t layout) {
  memset(&g_mission, 0, sizeof g_mission);
  assert_int_equal(uavjam_mission_default(&g_mission), UAVJAM_OK);
  g_mission.n_nodes = N_NODES;
  g_mission.node_pos_m[0][0] = 10.0f; /* d 10 from the origin */
  g_mission.node_pos_m[0][1] = 0.0f;
  g_mission.node_pos_m[1][0] = 0.0f; /* d 20 */
  g_mission.node_pos_m[1][1] = 20.0f;
  g_mission.node_pos_m[2][0] = -15.0f; /* d 21.2 */
  g_mission.node_pos_m[2][1] = -15.0f;
  g_mission.node_data[0] = 10.0f;
  g_mission.node_data[1] = 5.0f;
  g_mission.node_data[2] = 8.0f;
  g_mission.dest_m[0] = 40.0f;
  g_mission.dest_m[1] = 30.0f;
  g_mission.layout = layout;
}

static void make_sensor(float t) {
  memset(&g_sensor, 0, sizeof g_sensor);
  g_sensor.seq = (uint32_t)t;
  g_sensor.t_s = t;
  g_sensor.vel_mps[0] = 1.0f;
  g_sensor.heading_rad = 0.0f;
}

/* Every new radio report gets the next seq (the library counts data once per seq). */
static uint32_t g_radio_seq;

static void make_radio(float r0, float r1, float r2) {
  memset(&g_radio, 0, sizeof g_radio);
  g_radio.seq = ++g_radio_seq;
  g_radio.n_nodes = N_NODES;
  g_radio.rsrp_w[0] = r0;
  g_radio.rsrp_w[1] = r1;
  g_radio.rsrp_w[2] = r2;
  g_radio.in_w = 1e-9f;
  g_radio.rx_node = UAVJAM_NO_NODE;
  g_radio.rx_data = 0.0f;
}

static void init_ctx(uavjam_ctx_t *ctx, uint32_t layout, const uavjam_model_t *model) {
  memset(ctx, 0, sizeof *ctx);
  make_mission(layout);
  assert_int_equal(uavjam_init(ctx, &g_mission, model), UAVJAM_OK);
}

static void observe_ok(uavjam_ctx_t *ctx, uavjam_obs_t *obs) {
  int rc = uavjam_observe(ctx, &g_sensor, &g_radio, obs);
  if (rc != UAVJAM_OK) fail_msg("uavjam_observe: %d (%s)", rc, uavjam_strerror(rc));
}

static void assert_safe_hover(const uavjam_cmd_t *cmd, int code) {
  assert_close(cmd->vel_mps[0], 0.0, 0.0);
  assert_close(cmd->vel_mps[1], 0.0, 0.0);
  assert_true((cmd->flags & UAVJAM_CMD_SAFE) != 0u);
  assert_int_equal(cmd->status, code);
  assert_int_equal(cmd->action, UAVJAM_ACTION_HOVER);
  assert_true(isfinite(cmd->heading_unit[0]) && isfinite(cmd->heading_unit[1]));
}

/* --------------------------------------------------------------- defaults */

static void test_mission_default(void **state) {
  (void)state;
  uavjam_mission_t m;
  memset(&m, 0xab, sizeof m);
  assert_int_equal(uavjam_mission_default(&m), UAVJAM_OK);
  assert_int_equal(m.n_nodes, 0);
  assert_close(m.dest_m[0], 0.0, 0.0);
  assert_close(m.dest_m[1], 0.0, 0.0);
  assert_close(m.arrival_radius_m, 2.5, 0.0);
  assert_close(m.deadline_s, 100.0, 0.0);
  assert_close(m.sinr_threshold, 3.5, 0.0);
  assert_close(m.dt_s, 1.0, 0.0);
  assert_close(m.vmax_mps, 3.0, 0.0);
  assert_close(m.max_turn_rad, PI_D / 3.0, 1e-6);
  assert_int_equal(m.n_speeds, 4);
  assert_int_equal(m.n_headings, 9);
  assert_close(m.radius_m, 1.5, 0.0);
  assert_close(m.sensing_radius_m, 25.0, 0.0);
  assert_int_equal(m.n_nfz, 0);
  assert_int_equal(m.layout, UAVJAM_LAYOUT_BASE);
  assert_int_equal(uavjam_mission_default(NULL), UAVJAM_EINVAL);
  /* the defaults are a valid mission */
  memset(&g_ctx, 0, sizeof g_ctx);
  assert_int_equal(uavjam_init(&g_ctx, &m, NULL), UAVJAM_OK);
}

/* ------------------------------------------------------ observe and ledger */

static void test_first_observation(void **state) {
  (void)state;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  make_sensor(0.0f);
  make_radio(1e-9f, 5e-9f, 2e-9f); /* SINR 1, 5, 2 */
  memset(&g_obs, 0x5a, sizeof g_obs);
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.n, uavjam_features_size(UAVJAM_LAYOUT_BASE));
  assert_int_equal(g_obs.layout_hash, uavjam_features_hash(UAVJAM_LAYOUT_BASE));
  for (uint32_t i = g_obs.n; i < UAVJAM_OBS_MAX; ++i) assert_close(g_obs.x[i], 0.0, 0.0);
  assert_int_equal(g_obs.sched_node, 1);
  assert_rclose(g_obs.sched_sinr, 5.0, 1e-6, 0.0);
  assert_int_equal(g_obs.n_active, 3);
  assert_close(g_obs.remaining_total, 23.0, 0.0);
  assert_int_equal(g_obs.flags, 0u);
  /* the copy equals the observation kept in ctx */
  assert_memory_equal(&g_obs, &g_ctx.obs, sizeof g_obs);
  assert_int_equal(g_ctx.n_obs, 1);
  /* features: d_goal 50 m, time left 100 s, nodes nearest first with their data */
  assert_close(g_obs.x[OWN(0)], 0.5, 1e-6);
  assert_close(g_obs.x[OWN(5)], 0.8, 1e-6);
  assert_close(g_obs.x[OWN(6)], 0.6, 1e-6);
  assert_close(g_obs.x[TIME(0)], 1.0, 1e-6);
  assert_close(g_obs.x[NODE(0, 0)], 1.0, 0.0);
  assert_close(g_obs.x[NODE(0, 6)], 1.0, 1e-6); /* node 0: 10 / 10 */
  assert_close(g_obs.x[NODE(1, 6)], 0.5, 1e-6); /* node 1: 5 / 10 */
  assert_close(g_obs.x[NODE(2, 6)], 0.8, 1e-6); /* node 2: 8 / 10 */
  assert_close(g_obs.x[NODE(0, 7)], log2(1e-3) / 8.0, 1e-5);
  assert_close(g_obs.x[NODE(1, 7)], log2(5e-3) / 8.0, 1e-5);
  /* obs may be NULL */
  make_sensor(1.0f);
  assert_int_equal(uavjam_observe(&g_ctx, &g_sensor, &g_radio, NULL), UAVJAM_OK);
  assert_int_equal(g_ctx.n_obs, 2);
  assert_int_equal(g_ctx.obs.sched_node, 1);
}

static void test_ledger_follows_radio(void **state) {
  (void)state;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  make_sensor(0.0f);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.sched_node, 1);

  /* t = 1: 2.5 received from node 1 (scheduled at t = 0) */
  make_sensor(1.0f);
  make_radio(6e-9f, 1e-9f, 2e-9f);
  g_radio.rx_node = 1;
  g_radio.rx_data = 2.5f;
  observe_ok(&g_ctx, &g_obs);
  assert_close(g_ctx.ledger.remaining[0], 10.0, 0.0);
  assert_close(g_ctx.ledger.remaining[1], 2.5, 0.0);
  assert_close(g_ctx.ledger.remaining[2], 8.0, 0.0);
  assert_close(g_obs.remaining_total, 20.5, 0.0);
  assert_int_equal(g_obs.n_active, 3);
  assert_close(g_obs.x[NODE(1, 6)], 0.25, 1e-6);
  assert_int_equal(g_obs.sched_node, 0);
  assert_rclose(g_obs.sched_sinr, 6.0, 1e-6, 0.0);

  /* t = 2: 0.75 from node 0 */
  make_sensor(2.0f);
  make_radio(1e-9f, 9e-9f, 3e-9f);
  g_radio.rx_node = 0;
  g_radio.rx_data = 0.75f;
  observe_ok(&g_ctx, &g_obs);
  assert_close(g_ctx.ledger.remaining[0], 9.25, 0.0);
  assert_close(g_obs.remaining_total, 19.75, 0.0);
  assert_int_equal(g_obs.sched_node, 1);

  /* t = 3: node 1 sends more than it has left: clamped to 0, node 1 goes silent; the
   * schedule skips it although its power is the largest; SINR 3 < 3.5 */
  make_sensor(3.0f);
  make_radio(1e-9f, 9e-9f, 3e-9f);
  g_radio.rx_node = 1;
  g_radio.rx_data = 4.0f;
  observe_ok(&g_ctx, &g_obs);
  assert_close(g_ctx.ledger.remaining[1], 0.0, 0.0);
  assert_int_equal(g_obs.n_active, 2);
  assert_close(g_obs.remaining_total, 17.25, 0.0);
  assert_int_equal(g_obs.sched_node, 2);
  assert_rclose(g_obs.sched_sinr, 3.0, 1e-6, 0.0);
  assert_true((g_obs.flags & UAVJAM_OBS_SCHED_BELOW_THRESHOLD) != 0u);
  assert_true((g_obs.flags & UAVJAM_OBS_ALL_COLLECTED) == 0u);
  /* node 1 (silent) left out of the features: node 0 then node 2 */
  assert_close(g_obs.x[NODE(0, 6)], 0.925, 1e-6);
  assert_close(g_obs.x[NODE(1, 6)], 0.8, 1e-6);
  assert_close(g_obs.x[NODE(2, 0)], 0.0, 0.0);

  /* t = 4: node 2 completes */
  make_sensor(4.0f);
  make_radio(4e-9f, 9e-9f, 3e-9f);
  g_radio.rx_node = 2;
  g_radio.rx_data = 8.0f;
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.n_active, 1);
  assert_int_equal(g_obs.sched_node, 0);
  assert_true((g_obs.flags & UAVJAM_OBS_SCHED_BELOW_THRESHOLD) == 0u);

  /* t = 5: node 0 completes: everything collected, nobody scheduled */
  make_sensor(5.0f);
  make_radio(4e-9f, 9e-9f, 3e-9f);
  g_radio.rx_node = 0;
  g_radio.rx_data = 9.25f;
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.n_active, 0);
  assert_close(g_obs.remaining_total, 0.0, 0.0);
  assert_int_equal(g_obs.sched_node, UAVJAM_NO_NODE);
  assert_close(g_obs.sched_sinr, 0.0, 0.0);
  assert_true((g_obs.flags & UAVJAM_OBS_ALL_COLLECTED) != 0u);
  for (int i = UAVJAM_FEAT_OFF_NODES; i < UAVJAM_FEAT_OFF_TIME; ++i)
    assert_close(g_obs.x[i], 0.0, 0.0);
  uavjam_cmd_t cmd;
  assert_int_equal(uavjam_act(&g_ctx, UAVJAM_ACTION_HOVER, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_ALL_COLLECTED) != 0u);
  assert_int_equal(cmd.sched_node, UAVJAM_NO_NODE);
}

static void test_schedule_largest_sinr(void **state) {
  (void)state;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  static const struct {
    float r[3];
    int32_t node;
    double sinr;
  } cases[] = {
      {{7e-9f, 5e-9f, 2e-9f}, 0, 7.0},
      {{1e-9f, 5e-9f, 8e-9f}, 2, 8.0},
      {{3e-9f, 3e-9f, 1e-9f}, 0, 3.0}, /* tie: lowest index */
      {{1e-9f, 4e-9f, 4e-9f}, 1, 4.0},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    make_sensor((float)k);
    make_radio(cases[k].r[0], cases[k].r[1], cases[k].r[2]);
    g_radio.in_w = 1e-9f;
    observe_ok(&g_ctx, &g_obs);
    assert_int_equal(g_obs.sched_node, cases[k].node);
    assert_rclose(g_obs.sched_sinr, cases[k].sinr, 1e-6, 0.0);
    uint32_t below = g_obs.flags & UAVJAM_OBS_SCHED_BELOW_THRESHOLD;
    assert_int_equal(below != 0u, cases[k].sinr < 3.5);
  }
  /* the measured interference scales the SINR: 4e-9 / 2e-9 = 2 */
  make_sensor(10.0f);
  make_radio(1e-9f, 4e-9f, 2e-9f);
  g_radio.in_w = 2e-9f;
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.sched_node, 1);
  assert_rclose(g_obs.sched_sinr, 2.0, 1e-6, 0.0);
}

static void test_flags_arrived_late(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  make_sensor(10.0f);
  g_sensor.pos_m[0] = 42.0f; /* 2.83 m from the destination: not arrived */
  g_sensor.pos_m[1] = 32.0f;
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_ARRIVED) == 0u);
  make_sensor(11.0f);
  g_sensor.pos_m[0] = 41.5f; /* 2.12 m: arrived */
  g_sensor.pos_m[1] = 31.5f;
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_ARRIVED) != 0u);
  assert_true((g_obs.flags & UAVJAM_OBS_LATE) == 0u);
  assert_int_equal(uavjam_act(&g_ctx, UAVJAM_ACTION_HOVER, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_ARRIVED) != 0u);

  make_sensor(99.0f);
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_LATE) == 0u);
  assert_true((g_obs.flags & UAVJAM_OBS_ARRIVED) == 0u);
  assert_close(g_obs.x[TIME(0)], 0.01, 1e-6);
  make_sensor(101.0f);
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_LATE) != 0u);
  assert_close(g_obs.x[TIME(0)], -0.01, 1e-6);
  assert_int_equal(uavjam_act(&g_ctx, UAVJAM_ACTION_HOVER, &cmd), UAVJAM_OK);
  assert_true((cmd.flags & UAVJAM_CMD_ARRIVED) == 0u);
}

/* ------------------------------------------------------------------- act */

/* Independent decoding: action 1 + s * 9 + k flies at (s + 1) / 4 * vmax along heading + offset_k,
 * offset_k = -60 deg + k * 15 deg. */
static void expected_velocity(double heading, uint32_t action, double *vx, double *vy, double *h) {
  uint32_t s = (action - 1u) / 9u, k = (action - 1u) % 9u;
  double speed = (double)(s + 1u) / 4.0 * 3.0;
  double off = -PI_D / 3.0 + (double)k * (2.0 * PI_D / 3.0) / 8.0;
  *h = heading + off;
  *vx = speed * cos(*h);
  *vy = speed * sin(*h);
  while (*h > PI_D) *h -= 2.0 * PI_D;
  while (*h <= -PI_D) *h += 2.0 * PI_D;
}

static void test_act_decodes(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  uavjam_actions_t set;
  assert_int_equal(uavjam_actions_init(&set, 3.0f, UAVJAM_PI_F / 3.0f, 4, 9), UAVJAM_OK);
  assert_int_equal(uavjam_actions_count(&set), N_ACTIONS);
  static const float headings[] = {0.0f, 0.5f, 3.0f, -2.0f};
  static const uint32_t actions[] = {1, 5, 9, 18, 23, 32, 36};
  for (size_t hi = 0; hi < sizeof headings / sizeof headings[0]; ++hi) {
    init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
    make_sensor(0.0f);
    g_sensor.heading_rad = headings[hi];
    make_radio(1e-9f, 5e-9f, 2e-9f);
    observe_ok(&g_ctx, &g_obs);

    /* hover: zero velocity, heading kept */
    memset(&cmd, 0x5a, sizeof cmd);
    assert_int_equal(uavjam_act(&g_ctx, UAVJAM_ACTION_HOVER, &cmd), UAVJAM_OK);
    assert_close(cmd.vel_mps[0], 0.0, 0.0);
    assert_close(cmd.vel_mps[1], 0.0, 0.0);
    assert_close(cmd.heading_unit[0], cos(headings[hi]), 1e-6);
    assert_close(cmd.heading_unit[1], sin(headings[hi]), 1e-6);
    assert_close(cmd.heading_rad, headings[hi], 1e-6);
    assert_int_equal(cmd.action, 0);
    assert_int_equal(cmd.sched_node, g_obs.sched_node);
    assert_int_equal(cmd.status, UAVJAM_OK);
    assert_true((cmd.flags & (UAVJAM_CMD_SAFE | UAVJAM_CMD_NO_POLICY)) == 0u);
    assert_close(cmd.q, 0.0, 0.0);
    assert_close(cmd.value, 0.0, 0.0);
    const float h_unit[2] = {cmd.heading_unit[0], cmd.heading_unit[1]};

    for (size_t ai = 0; ai < sizeof actions / sizeof actions[0]; ++ai) {
      uint32_t a = actions[ai];
      double vx, vy, h;
      expected_velocity(headings[hi], a, &vx, &vy, &h);
      memset(&cmd, 0x5a, sizeof cmd);
      assert_int_equal(uavjam_act(&g_ctx, a, &cmd), UAVJAM_OK);
      assert_int_equal(cmd.action, a);
      assert_int_equal(cmd.status, UAVJAM_OK);
      assert_true((cmd.flags & UAVJAM_CMD_SAFE) == 0u);
      assert_close(cmd.vel_mps[0], vx, 2e-5);
      assert_close(cmd.vel_mps[1], vy, 2e-5);
      assert_close(cmd.heading_unit[0], cos(h), 2e-6);
      assert_close(cmd.heading_unit[1], sin(h), 2e-6);
      assert_close(cmd.heading_rad, h, 2e-6);
      double speed = sqrt((double)cmd.vel_mps[0] * cmd.vel_mps[0] + (double)cmd.vel_mps[1] * cmd.vel_mps[1]);
      assert_true(speed <= 3.0 * (1.0 + 1e-6));
      /* and it is what the action set decodes */
      float v[2], nh[2];
      assert_int_equal(uavjam_actions_decode(&set, a, h_unit, v, nh), UAVJAM_OK);
      assert_close(cmd.vel_mps[0], v[0], 1e-6);
      assert_close(cmd.vel_mps[1], v[1], 1e-6);
      assert_close(cmd.heading_unit[0], nh[0], 1e-6);
      assert_close(cmd.heading_unit[1], nh[1], 1e-6);
    }
  }
  /* errors: action out of range, NULL cmd, NULL ctx */
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_act(&g_ctx, N_ACTIONS, &cmd), UAVJAM_ERANGE);
  assert_safe_hover(&cmd, UAVJAM_ERANGE);
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_act(&g_ctx, 0xffffffffu, &cmd), UAVJAM_ERANGE);
  assert_safe_hover(&cmd, UAVJAM_ERANGE);
  assert_int_equal(uavjam_act(&g_ctx, 1, NULL), UAVJAM_EINVAL);
  /* NULL ctx: the header allows either reading (EINVAL for a NULL pointer, ESTATE for a
   * context that is not initialised); the command must still be a safe hover */
  memset(&cmd, 0x5a, sizeof cmd);
  {
    int rc = uavjam_act(NULL, 1, &cmd);
    assert_true(rc == UAVJAM_EINVAL || rc == UAVJAM_ESTATE);
    assert_safe_hover(&cmd, rc);
  }
}

static void test_act_before_observe(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_act(&g_ctx, 5, &cmd), UAVJAM_ESTATE);
  assert_safe_hover(&cmd, UAVJAM_ESTATE);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  /* not initialised at all */
  memset(&g_ctx, 0, sizeof g_ctx);
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_act(&g_ctx, 0, &cmd), UAVJAM_ESTATE);
  assert_safe_hover(&cmd, UAVJAM_ESTATE);
}

/* "heading_rad: own heading, any finite angle": the heading used (command and features)
 * is the unit vector of that angle, or the report is refused with a safe hover. Within
 * mathf's stated domain (|x| <= 1e4) it must match cos/sin; beyond it a float angle has
 * no meaningful fraction left, but the result must still be a finite unit vector. */
static void test_heading_any_finite_angle(void **state) {
  (void)state;
  static const float hs[] = {7.0f, -20.0f, 1000.5f, -9999.0f, 1e7f, 3e9f, -3e9f, 1e20f, 3e38f, -3e38f};
  char what[96];
  for (size_t k = 0; k < sizeof hs / sizeof hs[0]; ++k) {
    uavjam_cmd_t cmd;
    init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
    make_sensor(0.0f);
    g_sensor.heading_rad = hs[k];
    make_radio(1e-9f, 5e-9f, 2e-9f);
    memcpy(&g_snap, &g_ctx, sizeof g_ctx);
    memset(&cmd, 0x5a, sizeof cmd);
    int rc = uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd);
    snprintf(what, sizeof what, "heading_rad %g", (double)hs[k]);
    if (rc != UAVJAM_OK) { /* refusing is allowed, but then as a refusal */
      if (fabs((double)hs[k]) <= 1e4) fail_msg("%s: refused with %d", what, rc);
      assert_safe_hover(&cmd, rc);
      assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
      continue;
    }
    double hx = cmd.heading_unit[0], hy = cmd.heading_unit[1];
    if (!(isfinite(hx) && isfinite(hy) && fabs(sqrt(hx * hx + hy * hy) - 1.0) < 1e-4))
      fail_msg("%s: command heading (%g, %g) is not a unit vector", what, hx, hy);
    /* the features see the same heading (u = (0.8, 0.6) for this mission) */
    double fx = hx * 0.8 + hy * 0.6, fy = -hx * 0.6 + hy * 0.8;
    if (!(fabs(g_ctx.obs.x[OWN(3)] - fx) < 1e-4 && fabs(g_ctx.obs.x[OWN(4)] - fy) < 1e-4))
      fail_msg("%s: heading features (%g, %g), expected (%g, %g)", what, (double)g_ctx.obs.x[OWN(3)],
               (double)g_ctx.obs.x[OWN(4)], fx, fy);
    for (uint32_t i = 0; i < g_ctx.obs.n; ++i)
      if (!isfinite(g_ctx.obs.x[i])) fail_msg("%s: feature %u is %g", what, (unsigned)i, (double)g_ctx.obs.x[i]);
    if (fabs((double)hs[k]) <= 1e4) {
      assert_close(hx, cos((double)hs[k]), 1e-4);
      assert_close(hy, sin((double)hs[k]), 1e-4);
    }
    uavjam_cmd_t c2;
    assert_int_equal(uavjam_act(&g_ctx, 32, &c2), UAVJAM_OK); /* full speed straight on */
    assert_close(c2.vel_mps[0], 3.0 * hx, 1e-4);
    assert_close(c2.vel_mps[1], 3.0 * hy, 1e-4);
  }
}

/* ------------------------------------------------------------------ step */

static void test_step_without_model(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  make_sensor(0.0f);
  g_sensor.heading_rad = 1.0f;
  make_radio(1e-9f, 5e-9f, 2e-9f);
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd), UAVJAM_OK);
  assert_close(cmd.vel_mps[0], 0.0, 0.0);
  assert_close(cmd.vel_mps[1], 0.0, 0.0);
  assert_int_equal(cmd.action, UAVJAM_ACTION_HOVER);
  assert_true((cmd.flags & UAVJAM_CMD_NO_POLICY) != 0u);
  assert_true((cmd.flags & UAVJAM_CMD_SAFE) == 0u);
  assert_int_equal(cmd.status, UAVJAM_OK);
  assert_int_equal(cmd.sched_node, 1);
  assert_close(cmd.q, 0.0, 0.0);
  assert_close(cmd.value, 0.0, 0.0);
  assert_close(cmd.heading_unit[0], cos(1.0), 1e-6);
  assert_close(cmd.heading_unit[1], sin(1.0), 1e-6);
  assert_int_equal(g_ctx.n_obs, 1);
  assert_int_equal(g_ctx.obs.sched_node, 1);
}

/* A policy over the base layout: hidden unit 0 = relu(100 * x[d_goal]) = d_goal in metres,
 * unit 1 = relu(1) = 1; A[5] = unit 0, A[20] = 3 * unit 1, every other A = -1;
 * V = 0.5 * unit 0 + 1. So action 5 wins when d_goal > 3 m, action 20 otherwise. */
#define NB_IN UAVJAM_FEAT_N_BASE
static float g_pw0[2 * NB_IN];
static const float g_pb0[2] = {0.0f, 1.0f};
static float g_pwa[N_ACTIONS * 2];
static float g_pba[N_ACTIONS];
static const float g_pwv[2] = {0.5f, 0.0f};
static const float g_pbv[1] = {1.0f};
static uavjam_layer_t g_player[1];
static uavjam_model_t g_pmodel;

static void make_policy(void) {
  memset(g_pw0, 0, sizeof g_pw0);
  g_pw0[0 * NB_IN + OWN(0)] = 100.0f;
  memset(g_pwa, 0, sizeof g_pwa);
  for (int a = 0; a < N_ACTIONS; ++a) g_pba[a] = -1.0f;
  g_pwa[5 * 2 + 0] = 1.0f;
  g_pba[5] = 0.0f;
  g_pwa[20 * 2 + 1] = 3.0f;
  g_pba[20] = 0.0f;
  memset(g_player, 0, sizeof g_player);
  g_player[0].n_in = NB_IN;
  g_player[0].n_out = 2;
  g_player[0].w_f32 = g_pw0;
  g_player[0].b_f32 = g_pb0;
  memset(&g_pmodel, 0, sizeof g_pmodel);
  g_pmodel.magic = UAVJAM_MODEL_MAGIC;
  g_pmodel.format_version = UAVJAM_MODEL_FORMAT_VERSION;
  g_pmodel.kind = UAVJAM_MODEL_F32;
  g_pmodel.layout_hash = uavjam_features_hash(UAVJAM_LAYOUT_BASE);
  g_pmodel.n_inputs = uavjam_features_size(UAVJAM_LAYOUT_BASE);
  g_pmodel.n_actions = N_ACTIONS;
  g_pmodel.n_hidden = 1;
  g_pmodel.hidden = g_player;
  g_pmodel.adv.n_in = 2;
  g_pmodel.adv.n_out = N_ACTIONS;
  g_pmodel.adv.w_f32 = g_pwa;
  g_pmodel.adv.b_f32 = g_pba;
  g_pmodel.value.n_in = 2;
  g_pmodel.value.n_out = 1;
  g_pmodel.value.w_f32 = g_pwv;
  g_pmodel.value.b_f32 = g_pbv;
  g_pmodel.name = "test-policy";
}

static void check_policy_step(float px, float py, float heading, uint32_t expect_action) {
  uavjam_cmd_t cmd;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, &g_pmodel);
  make_sensor(0.0f);
  g_sensor.pos_m[0] = px;
  g_sensor.pos_m[1] = py;
  g_sensor.heading_rad = heading;
  make_radio(1e-9f, 5e-9f, 2e-9f);
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd), UAVJAM_OK);
  double d = sqrt((40.0 - px) * (40.0 - px) + (30.0 - py) * (30.0 - py));
  double adv[N_ACTIONS], sum = 0.0;
  for (int a = 0; a < N_ACTIONS; ++a) adv[a] = -1.0;
  adv[5] = d;
  adv[20] = 3.0;
  for (int a = 0; a < N_ACTIONS; ++a) sum += adv[a];
  double v = 0.5 * d + 1.0;
  double q = v + adv[expect_action] - sum / N_ACTIONS;
  assert_int_equal(cmd.action, expect_action);
  assert_int_equal(cmd.status, UAVJAM_OK);
  assert_true((cmd.flags & (UAVJAM_CMD_SAFE | UAVJAM_CMD_NO_POLICY)) == 0u);
  assert_rclose(cmd.value, v, 1e-5, 1e-5);
  assert_rclose(cmd.q, q, 1e-5, 1e-5);
  assert_int_equal(cmd.sched_node, 1);
  double vx, vy, h;
  expected_velocity(heading, expect_action, &vx, &vy, &h);
  assert_close(cmd.vel_mps[0], vx, 2e-5);
  assert_close(cmd.vel_mps[1], vy, 2e-5);
  assert_close(cmd.heading_rad, h, 2e-6);
}

static void test_step_with_model(void **state) {
  (void)state;
  make_policy();
  assert_int_equal(uavjam_model_check(&g_pmodel, uavjam_features_hash(UAVJAM_LAYOUT_BASE),
                                      uavjam_features_size(UAVJAM_LAYOUT_BASE), N_ACTIONS),
                   UAVJAM_OK);
  check_policy_step(0.0f, 0.0f, 0.0f, 5);     /* d_goal 50 m: action 5 (0.75 m/s, offset 0) */
  check_policy_step(37.6f, 28.4f, 0.3f, 20);  /* d_goal 2.88 m: action 20 (2.25 m/s, -45 deg) */
  check_policy_step(10.0f, -5.0f, -1.2f, 5);
}

/* ------------------------------------------------------------ bad inputs */

/* An initialised context with one accepted observation at t = 5. */
static void prep(uint32_t layout, uint32_t n_neighbours) {
  init_ctx(&g_ctx, layout, NULL);
  make_sensor(5.0f);
  g_sensor.n_neighbours = n_neighbours;
  for (uint32_t i = 0; i < n_neighbours; ++i) {
    g_sensor.neighbours[i].pos_m[0] = 5.0f + (float)i;
    g_sensor.neighbours[i].pos_m[1] = -3.0f;
    g_sensor.neighbours[i].vel_mps[0] = 0.5f;
    g_sensor.neighbours[i].vel_mps[1] = 0.5f;
    g_sensor.neighbours[i].radius_m = 1.5f;
  }
  if (layout == UAVJAM_LAYOUT_IJDEF) {
    g_sensor.jammer_seen = 1;
    g_sensor.jammer_pos_m[0] = 8.0f;
    g_sensor.jammer_pos_m[1] = 8.0f;
    g_sensor.jammer_vel_mps[0] = 1.0f;
    g_sensor.jammer_vel_mps[1] = 0.0f;
  }
  make_radio(1e-9f, 5e-9f, 2e-9f);
  observe_ok(&g_ctx, NULL);
  /* the next (good) report: t = 6, node 1 delivered 1 unit */
  g_sensor.t_s = 6.0f;
  g_radio.seq = ++g_radio_seq;
  g_radio.rx_node = 1;
  g_radio.rx_data = 1.0f;
}

/* The given reports must be refused with `code` by observe and step; nothing changes. */
static void expect_refused_by(uavjam_ctx_t *ctx, const uavjam_sensor_t *s, const uavjam_radio_t *r,
                              int code, const char *what) {
  uavjam_cmd_t cmd;
  memcpy(&g_snap, ctx, sizeof *ctx);
  memset(&g_obs, 0xa5, sizeof g_obs);
  memcpy(&g_obs_sentinel, &g_obs, sizeof g_obs);
  int rc = uavjam_observe(ctx, s, r, &g_obs);
  if (rc != code) fail_msg("%s: uavjam_observe returned %d, expected %d", what, rc, code);
  if (memcmp(ctx, &g_snap, sizeof *ctx) != 0) fail_msg("%s: uavjam_observe changed the context", what);
  if (memcmp(&g_obs, &g_obs_sentinel, sizeof g_obs) != 0) fail_msg("%s: uavjam_observe wrote *obs", what);
  memset(&cmd, 0x5a, sizeof cmd);
  rc = uavjam_step(ctx, s, r, &cmd);
  if (rc != code) fail_msg("%s: uavjam_step returned %d, expected %d", what, rc, code);
  if (memcmp(ctx, &g_snap, sizeof *ctx) != 0) fail_msg("%s: uavjam_step changed the context", what);
  if (cmd.vel_mps[0] != 0.0f || cmd.vel_mps[1] != 0.0f) fail_msg("%s: step command is not hover", what);
  if ((cmd.flags & UAVJAM_CMD_SAFE) == 0u) fail_msg("%s: step command lacks UAVJAM_CMD_SAFE", what);
  if (cmd.status != code) fail_msg("%s: step status %d, expected %d", what, (int)cmd.status, code);
  if (cmd.action != UAVJAM_ACTION_HOVER) fail_msg("%s: step action %u", what, (unsigned)cmd.action);
}

static void expect_refused(int code, const char *what) {
  expect_refused_by(&g_ctx, &g_sensor, &g_radio, code, what);
}

static void expect_accepted(const char *what) {
  int rc = uavjam_observe(&g_ctx, &g_sensor, &g_radio, NULL);
  if (rc != UAVJAM_OK) fail_msg("%s: uavjam_observe returned %d, expected OK", what, rc);
}

static const float k_bad[3] = {NAN, INFINITY, -INFINITY};

static void test_refuse_before_init(void **state) {
  (void)state;
  memset(&g_ctx, 0, sizeof g_ctx);
  make_sensor(0.0f);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  expect_refused(UAVJAM_ESTATE, "not initialised");
  /* a context whose init failed is not initialised either */
  make_mission(UAVJAM_LAYOUT_BASE);
  g_mission.deadline_s = 0.0f;
  memset(&g_ctx, 0, sizeof g_ctx);
  assert_int_equal(uavjam_init(&g_ctx, &g_mission, NULL), UAVJAM_EINVAL);
  expect_refused(UAVJAM_ESTATE, "init failed");
}

static void test_refuse_null(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  prep(UAVJAM_LAYOUT_BASE, 0);
  expect_refused_by(&g_ctx, NULL, &g_radio, UAVJAM_EINVAL, "NULL sensor");
  expect_refused_by(&g_ctx, &g_sensor, NULL, UAVJAM_EINVAL, "NULL radio");
  /* NULL ctx: EINVAL (NULL pointer) or ESTATE (not an initialised context) */
  {
    memset(&g_obs, 0xa5, sizeof g_obs);
    memcpy(&g_obs_sentinel, &g_obs, sizeof g_obs);
    int rc = uavjam_observe(NULL, &g_sensor, &g_radio, &g_obs);
    assert_true(rc == UAVJAM_EINVAL || rc == UAVJAM_ESTATE);
    assert_memory_equal(&g_obs, &g_obs_sentinel, sizeof g_obs);
    memset(&cmd, 0x5a, sizeof cmd);
    rc = uavjam_step(NULL, &g_sensor, &g_radio, &cmd);
    assert_true(rc == UAVJAM_EINVAL || rc == UAVJAM_ESTATE);
    assert_safe_hover(&cmd, rc);
  }
  /* step without a place for the command: refused, context unchanged */
  memcpy(&g_snap, &g_ctx, sizeof g_ctx);
  assert_int_equal(uavjam_step(&g_ctx, &g_sensor, &g_radio, NULL), UAVJAM_EINVAL);
  assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  /* the good report is still accepted afterwards */
  expect_accepted("good report after NULLs");
  assert_close(g_ctx.ledger.remaining[1], 4.0, 0.0);
}

static void test_refuse_nonfinite_sensor(void **state) {
  (void)state;
  char what[96];
  for (int b = 0; b < 3; ++b) {
    for (int field = 0; field < 6; ++field) {
      prep(UAVJAM_LAYOUT_BASE, 2);
      switch (field) {
        case 0: g_sensor.pos_m[0] = k_bad[b]; break;
        case 1: g_sensor.pos_m[1] = k_bad[b]; break;
        case 2: g_sensor.vel_mps[0] = k_bad[b]; break;
        case 3: g_sensor.vel_mps[1] = k_bad[b]; break;
        case 4: g_sensor.heading_rad = k_bad[b]; break;
        default:
          if (b == 2) continue; /* -Inf time is also "backwards" */
          g_sensor.t_s = k_bad[b];
          break;
      }
      snprintf(what, sizeof what, "sensor field %d = %g", field, (double)k_bad[b]);
      expect_refused(UAVJAM_ENONFINITE, what);
    }
  }
}

static void test_refuse_nonfinite_neighbour(void **state) {
  (void)state;
  char what[96];
  for (int b = 0; b < 3; ++b) {
    for (int field = 0; field < 5; ++field) {
      if (field == 4 && b == 2) continue; /* -Inf radius is also negative: either code */
      for (uint32_t who = 0; who < 2; ++who) {
        prep(UAVJAM_LAYOUT_BASE, 2);
        uavjam_neighbour_t *nb = &g_sensor.neighbours[who];
        switch (field) {
          case 0: nb->pos_m[0] = k_bad[b]; break;
          case 1: nb->pos_m[1] = k_bad[b]; break;
          case 2: nb->vel_mps[0] = k_bad[b]; break;
          case 3: nb->vel_mps[1] = k_bad[b]; break;
          default: nb->radius_m = k_bad[b]; break;
        }
        snprintf(what, sizeof what, "neighbour %u field %d = %g", (unsigned)who, field, (double)k_bad[b]);
        expect_refused(UAVJAM_ENONFINITE, what);
      }
    }
  }
  /* a neighbour slot beyond n_neighbours is not read */
  prep(UAVJAM_LAYOUT_BASE, 2);
  g_sensor.neighbours[2].pos_m[0] = NAN;
  g_sensor.neighbours[3].radius_m = INFINITY;
  expect_accepted("NaN beyond n_neighbours");
}

static void test_refuse_nonfinite_jammer(void **state) {
  (void)state;
  char what[96];
  for (int b = 0; b < 3; ++b) {
    for (int field = 0; field < 4; ++field) {
      prep(UAVJAM_LAYOUT_IJDEF, 0);
      g_sensor.jammer_seen = 1;
      g_sensor.jammer_pos_m[0] = 9.0f;
      g_sensor.jammer_pos_m[1] = 8.0f;
      switch (field) {
        case 0: g_sensor.jammer_pos_m[0] = k_bad[b]; break;
        case 1: g_sensor.jammer_pos_m[1] = k_bad[b]; break;
        case 2: g_sensor.jammer_vel_mps[0] = k_bad[b]; break;
        default: g_sensor.jammer_vel_mps[1] = k_bad[b]; break;
      }
      snprintf(what, sizeof what, "jammer field %d = %g", field, (double)k_bad[b]);
      expect_refused(UAVJAM_ENONFINITE, what);
    }
  }
  /* not seen: its fields are not read */
  prep(UAVJAM_LAYOUT_IJDEF, 0);
  g_sensor.jammer_seen = 0;
  g_sensor.jammer_pos_m[0] = NAN;
  g_sensor.jammer_vel_mps[1] = INFINITY;
  expect_accepted("NaN jammer not seen");
}

static void test_refuse_nonfinite_radio(void **state) {
  (void)state;
  char what[96];
  for (int b = 0; b < 2; ++b) { /* NaN and +Inf (-Inf would also be "negative") */
    for (int field = 0; field < 5; ++field) {
      prep(UAVJAM_LAYOUT_BASE, 0);
      switch (field) {
        case 0: g_radio.rsrp_w[0] = k_bad[b]; break;
        case 1: g_radio.rsrp_w[1] = k_bad[b]; break;
        case 2: g_radio.rsrp_w[2] = k_bad[b]; break;
        case 3: g_radio.in_w = k_bad[b]; break;
        default: g_radio.rx_data = k_bad[b]; break; /* rx_node = 1 */
      }
      snprintf(what, sizeof what, "radio field %d = %g", field, (double)k_bad[b]);
      expect_refused(UAVJAM_ENONFINITE, what);
    }
  }
  /* rsrp beyond n_nodes is not read */
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rsrp_w[N_NODES] = NAN;
  g_radio.rsrp_w[UAVJAM_MAX_NODES - 1] = INFINITY;
  expect_accepted("NaN beyond n_nodes");
}

static void test_refuse_counts_and_indices(void **state) {
  (void)state;
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.n_neighbours = UAVJAM_MAX_NEIGHBOURS + 1;
  expect_refused(UAVJAM_ERANGE, "n_neighbours > max");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.n_neighbours = 0xffffffffu;
  expect_refused(UAVJAM_ERANGE, "n_neighbours huge");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.n_nodes = UAVJAM_MAX_NODES + 1;
  expect_refused(UAVJAM_ERANGE, "radio n_nodes > max");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.n_nodes = N_NODES - 1;
  expect_refused(UAVJAM_ERANGE, "radio n_nodes < mission");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.n_nodes = N_NODES + 1;
  g_radio.rsrp_w[N_NODES] = 1e-9f;
  expect_refused(UAVJAM_ERANGE, "radio n_nodes > mission");
  static const int32_t bad_nodes[] = {N_NODES, N_NODES + 1, 100, -2, INT32_MIN};
  for (size_t k = 0; k < sizeof bad_nodes / sizeof bad_nodes[0]; ++k) {
    prep(UAVJAM_LAYOUT_BASE, 0);
    g_radio.rx_node = bad_nodes[k];
    char what[64];
    snprintf(what, sizeof what, "rx_node %d", (int)bad_nodes[k]);
    expect_refused(UAVJAM_ERANGE, what);
  }
}

static void test_refuse_domain(void **state) {
  (void)state;
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rx_data = -0.5f;
  expect_refused(UAVJAM_EINVAL, "negative rx_data");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rx_data = -INFINITY;
  {
    memcpy(&g_snap, &g_ctx, sizeof g_ctx);
    int rc = uavjam_observe(&g_ctx, &g_sensor, &g_radio, NULL);
    assert_true(rc == UAVJAM_EINVAL || rc == UAVJAM_ENONFINITE);
    assert_memory_equal(&g_ctx, &g_snap, sizeof g_ctx);
  }
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rx_node = UAVJAM_NO_NODE;
  g_radio.rx_data = 1.0f;
  expect_refused(UAVJAM_EINVAL, "data without a node");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.in_w = 0.0f;
  expect_refused(UAVJAM_EINVAL, "in_w = 0");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.in_w = -1e-9f;
  expect_refused(UAVJAM_EINVAL, "in_w < 0");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rsrp_w[2] = -1e-12f;
  expect_refused(UAVJAM_EINVAL, "negative rsrp");
  /* positions, velocities and headings outside the input domain of config.h */
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.pos_m[0] = 2.0f * UAVJAM_MAX_ABS_POS_M;
  expect_refused(UAVJAM_EINVAL, "own position beyond the domain");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.vel_mps[1] = -2.0f * UAVJAM_MAX_ABS_VEL_MPS;
  expect_refused(UAVJAM_EINVAL, "own velocity beyond the domain");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.heading_rad = 2.0f * UAVJAM_MAX_ABS_HEADING_RAD;
  expect_refused(UAVJAM_EINVAL, "heading beyond the domain");
  prep(UAVJAM_LAYOUT_BASE, 1);
  g_sensor.neighbours[0].pos_m[1] = -3e38f;
  expect_refused(UAVJAM_EINVAL, "neighbour position beyond the domain");
  prep(UAVJAM_LAYOUT_IJDEF, 0);
  g_sensor.jammer_pos_m[0] = 3e38f;
  expect_refused(UAVJAM_EINVAL, "jammer position beyond the domain");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.pos_m[0] = UAVJAM_MAX_ABS_POS_M; /* the edge itself is inside */
  expect_accepted("own position at the domain edge");
  /* zero data from a node and zero power are fine */
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_radio.rx_data = 0.0f;
  g_radio.rsrp_w[0] = 0.0f;
  expect_accepted("zero data, zero power");
}

static void test_refuse_time_backwards(void **state) {
  (void)state;
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.t_s = 4.0f;
  expect_refused(UAVJAM_ETIME, "t 4 after 5");
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.t_s = 4.999f;
  expect_refused(UAVJAM_ETIME, "t 4.999 after 5");
  prep(UAVJAM_LAYOUT_IJDEF, 0);
  g_sensor.t_s = 4.0f;
  expect_refused(UAVJAM_ETIME, "t 4 after 5 (ijdef)");
  g_sensor.t_s = -1.0f; /* a negative time is outside the domain, whatever came before */
  expect_refused(UAVJAM_EINVAL, "t -1 after 5 (ijdef)");
  /* after a refusal the time base is unchanged: t = 6 is accepted */
  prep(UAVJAM_LAYOUT_BASE, 0);
  g_sensor.t_s = 2.0f;
  expect_refused(UAVJAM_ETIME, "t 2 after 5");
  g_sensor.t_s = 6.0f;
  expect_accepted("t 6 after a refused t 2");
}

static void test_init_refuses_bad_model(void **state) {
  (void)state;
  static uavjam_layer_t bad_layer[1];
  make_policy();
  make_mission(UAVJAM_LAYOUT_BASE);

  /* trained for ijdef, used with base */
  g_pmodel.layout_hash = uavjam_features_hash(UAVJAM_LAYOUT_IJDEF);
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_ELAYOUT);
  make_sensor(0.0f);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  expect_refused_by(&g_ctx2, &g_sensor, &g_radio, UAVJAM_ESTATE, "after ELAYOUT init");

  /* base model for an ijdef mission */
  make_policy();
  make_mission(UAVJAM_LAYOUT_IJDEF);
  memset(&g_ctx2, 0, sizeof g_ctx2);
  { /* hash and input count both wrong: either code names a real fault */
    int rc = uavjam_init(&g_ctx2, &g_mission, &g_pmodel);
    assert_true(rc == UAVJAM_ELAYOUT || rc == UAVJAM_ESHAPE);
  }

  /* wrong input count (chains, but not the layout's size) */
  make_policy();
  make_mission(UAVJAM_LAYOUT_BASE);
  bad_layer[0] = g_player[0];
  bad_layer[0].n_in = NB_IN - 1;
  g_pmodel.hidden = bad_layer;
  g_pmodel.n_inputs = NB_IN - 1;
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_ESHAPE);
  expect_refused_by(&g_ctx2, &g_sensor, &g_radio, UAVJAM_ESTATE, "after ESHAPE init");

  /* wrong action count (36 actions for a 37-action mission) */
  make_policy();
  g_pmodel.n_actions = N_ACTIONS - 1;
  g_pmodel.adv.n_out = N_ACTIONS - 1;
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_ESHAPE);

  /* shapes that do not chain */
  make_policy();
  g_pmodel.adv.n_in = 3;
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_ESHAPE);

  /* bad magic / Q8 */
  make_policy();
  g_pmodel.magic ^= 0xffu;
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_EMODEL);
  make_policy();
  g_pmodel.kind = UAVJAM_MODEL_Q8;
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_EMODEL);
  expect_refused_by(&g_ctx2, &g_sensor, &g_radio, UAVJAM_ESTATE, "after EMODEL init");

  /* the good model is accepted */
  make_policy();
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, &g_mission, &g_pmodel), UAVJAM_OK);
}

static void test_init_refuses_bad_mission(void **state) {
  (void)state;
  static const struct {
    int field;
    int code;
    const char *what;
    int alt; /* a second acceptable code where the header does not decide, else 0 */
  } cases[] = {
      {0, UAVJAM_ERANGE, "n_nodes > max", 0},     {1, UAVJAM_EINVAL, "deadline 0", 0},
      {2, UAVJAM_ENONFINITE, "vmax NaN", 0},      {3, UAVJAM_EINVAL, "layout 5", UAVJAM_ERANGE},
      {4, UAVJAM_EINVAL, "node data < 0", 0},     {5, UAVJAM_ENONFINITE, "node data NaN", 0},
      {6, UAVJAM_ERANGE, "n_nfz > max", 0},       {7, UAVJAM_EINVAL, "turn > pi", 0},
      {8, UAVJAM_ERANGE, "n_speeds 0", 0},        {9, UAVJAM_EINVAL, "dt 0", 0},
      {10, UAVJAM_EINVAL, "vmax 0", 0},           {11, UAVJAM_ENONFINITE, "dest Inf", 0},
      {12, UAVJAM_ERANGE, "n_headings > max", 0}, {13, UAVJAM_ENONFINITE, "node pos NaN", 0},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    make_mission(UAVJAM_LAYOUT_BASE);
    switch (cases[k].field) {
      case 0: g_mission.n_nodes = UAVJAM_MAX_NODES + 1; break;
      case 1: g_mission.deadline_s = 0.0f; break;
      case 2: g_mission.vmax_mps = NAN; break;
      case 3: g_mission.layout = 5u; break;
      case 4: g_mission.node_data[1] = -1.0f; break;
      case 5: g_mission.node_data[2] = NAN; break;
      case 6: g_mission.n_nfz = UAVJAM_MAX_NFZ + 1; break;
      case 7: g_mission.max_turn_rad = 4.0f; break;
      case 8: g_mission.n_speeds = 0; break;
      case 9: g_mission.dt_s = 0.0f; break;
      case 10: g_mission.vmax_mps = 0.0f; break;
      case 11: g_mission.dest_m[0] = INFINITY; break;
      case 12: g_mission.n_headings = UAVJAM_MAX_HEADINGS + 1; break;
      default: g_mission.node_pos_m[0][1] = NAN; break;
    }
    memset(&g_ctx2, 0, sizeof g_ctx2);
    int rc = uavjam_init(&g_ctx2, &g_mission, NULL);
    if (rc != cases[k].code && (cases[k].alt == 0 || rc != cases[k].alt)) fail_msg("init with %s: %d, expected %d", cases[k].what, rc, cases[k].code);
    make_sensor(0.0f);
    make_radio(1e-9f, 5e-9f, 2e-9f);
    expect_refused_by(&g_ctx2, &g_sensor, &g_radio, UAVJAM_ESTATE, cases[k].what);
  }
  make_mission(UAVJAM_LAYOUT_BASE);
  assert_int_equal(uavjam_init(NULL, &g_mission, NULL), UAVJAM_EINVAL);
  memset(&g_ctx2, 0, sizeof g_ctx2);
  assert_int_equal(uavjam_init(&g_ctx2, NULL, NULL), UAVJAM_EINVAL);
}

/* ---------------------------------------------------------------- jammer */

/* ijdef: sightings at t = 0, 1, 2 then absence: the position comes from the velocity
 * filter and UAVJAM_OBS_JAMMER_ESTIMATED is set. UAV at the origin, u = (0.8, 0.6). */
static void jam_row(const uavjam_obs_t *o, int r, double px, double py, int observed) {
  double fx = (px * 0.8 + py * 0.6) / 100.0, fy = (-px * 0.6 + py * 0.8) / 100.0;
  assert_close(o->x[JAM(r, 0)], 1.0, 0.0);
  assert_close(o->x[JAM(r, 1)], fx, 2e-6);
  assert_close(o->x[JAM(r, 2)], fy, 2e-6);
  assert_close(o->x[JAM(r, 3)], sqrt(px * px + py * py) / 100.0, 2e-6);
  assert_close(o->x[JAM(r, 4)], observed ? 1.0 : 0.0, 0.0);
}

static void test_jammer_estimated(void **state) {
  (void)state;
  uavjam_cmd_t cmd;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_IJDEF, NULL);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  /* no sighting yet: no flag, empty jammer block */
  make_sensor(0.0f);
  observe_ok(&g_ctx, &g_obs);
  assert_int_equal(g_obs.n, uavjam_features_size(UAVJAM_LAYOUT_IJDEF));
  assert_int_equal(g_obs.layout_hash, uavjam_features_hash(UAVJAM_LAYOUT_IJDEF));
  assert_true((g_obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED) == 0u);
  for (int i = UAVJAM_FEAT_OFF_JAM; i < UAVJAM_FEAT_N_IJDEF; ++i) assert_close(g_obs.x[i], 0.0, 0.0);

  static const float jp[3][2] = {{10.0f, 5.0f}, {11.0f, 5.0f}, {12.0f, 6.0f}};
  static const float jv[3][2] = {{1.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}};
  for (int k = 0; k < 3; ++k) {
    make_sensor(1.0f + (float)k);
    g_sensor.jammer_seen = 1;
    g_sensor.jammer_pos_m[0] = jp[k][0];
    g_sensor.jammer_pos_m[1] = jp[k][1];
    g_sensor.jammer_vel_mps[0] = jv[k][0];
    g_sensor.jammer_vel_mps[1] = jv[k][1];
    observe_ok(&g_ctx, &g_obs);
    assert_true((g_obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED) == 0u);
    jam_row(&g_obs, 0, jp[k][0], jp[k][1], 1);
  }
  jam_row(&g_obs, 1, 11.0, 5.0, 1);
  jam_row(&g_obs, 2, 10.0, 5.0, 1);
  for (int i = JAM(3, 0); i < UAVJAM_FEAT_N_IJDEF; ++i) assert_close(g_obs.x[i], 0.0, 0.0);

  /* t = 4: not seen (stale values in the jammer fields must be ignored):
   * mean velocity (1, 1/3), estimate (12, 6) + (1, 1/3) * 1 = (13, 6.333) */
  make_sensor(4.0f);
  g_sensor.jammer_seen = 0;
  g_sensor.jammer_pos_m[0] = -40.0f;
  memset(&cmd, 0x5a, sizeof cmd);
  assert_int_equal(uavjam_step(&g_ctx, &g_sensor, &g_radio, &cmd), UAVJAM_OK);
  memcpy(&g_obs, &g_ctx.obs, sizeof g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED) != 0u);
  assert_true((cmd.flags & UAVJAM_CMD_JAMMER_ESTIMATED) != 0u);
  jam_row(&g_obs, 0, 13.0, 6.0 + 1.0 / 3.0, 0);
  jam_row(&g_obs, 1, 12.0, 6.0, 1);
  jam_row(&g_obs, 2, 11.0, 5.0, 1);
  jam_row(&g_obs, 3, 10.0, 5.0, 1);
  /* t = 6 (dt 2), still unseen: (13, 6.333) + (2, 0.667) = (15, 7) */
  make_sensor(6.0f);
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED) != 0u);
  jam_row(&g_obs, 0, 15.0, 7.0, 0);
  jam_row(&g_obs, 1, 13.0, 6.0 + 1.0 / 3.0, 0);
  jam_row(&g_obs, 4, 10.0, 5.0, 1);
  /* seen again: the flag clears */
  make_sensor(7.0f);
  g_sensor.jammer_seen = 1;
  g_sensor.jammer_pos_m[0] = 14.0f;
  g_sensor.jammer_pos_m[1] = 9.0f;
  g_sensor.jammer_vel_mps[0] = 0.0f;
  g_sensor.jammer_vel_mps[1] = 1.0f;
  observe_ok(&g_ctx, &g_obs);
  assert_true((g_obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED) == 0u);
  jam_row(&g_obs, 0, 14.0, 9.0, 1);
  jam_row(&g_obs, 1, 15.0, 7.0, 0);
}

/* With the base layout the observation carries no jammer information. */
static void test_base_ignores_jammer(void **state) {
  (void)state;
  init_ctx(&g_ctx, UAVJAM_LAYOUT_BASE, NULL);
  init_ctx(&g_ctx2, UAVJAM_LAYOUT_BASE, NULL);
  make_radio(1e-9f, 5e-9f, 2e-9f);
  for (int k = 0; k < 4; ++k) {
    make_sensor((float)k);
    g_sensor.pos_m[0] = (float)k;
    observe_ok(&g_ctx, &g_obs);
    g_sensor.jammer_seen = k < 2;
    g_sensor.jammer_pos_m[0] = 3.0f;
    g_sensor.jammer_pos_m[1] = 4.0f;
    g_sensor.jammer_vel_mps[0] = 1.0f;
    observe_ok(&g_ctx2, &g_obs2);
    assert_int_equal(g_obs2.n, UAVJAM_FEAT_N_BASE);
    assert_memory_equal(g_obs.x, g_obs2.x, sizeof g_obs.x);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mission_default),
      cmocka_unit_test(test_first_observation),
      cmocka_unit_test(test_ledger_follows_radio),
      cmocka_unit_test(test_schedule_largest_sinr),
      cmocka_unit_test(test_flags_arrived_late),
      cmocka_unit_test(test_act_decodes),
      cmocka_unit_test(test_act_before_observe),
      cmocka_unit_test(test_heading_any_finite_angle),
      cmocka_unit_test(test_step_without_model),
      cmocka_unit_test(test_step_with_model),
      cmocka_unit_test(test_refuse_before_init),
      cmocka_unit_test(test_refuse_null),
      cmocka_unit_test(test_refuse_nonfinite_sensor),
      cmocka_unit_test(test_refuse_nonfinite_neighbour),
      cmocka_unit_test(test_refuse_nonfinite_jammer),
      cmocka_unit_test(test_refuse_nonfinite_radio),
      cmocka_unit_test(test_refuse_counts_and_indices),
      cmocka_unit_test(test_refuse_domain),
      cmocka_unit_test(test_refuse_time_backwards),
      cmocka_unit_test(test_init_refuses_bad_model),
      cmocka_unit_test(test_init_refuses_bad_mission),
      cmocka_unit_test(test_jammer_estimated),
      cmocka_unit_test(test_base_ignores_jammer),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
