/*
 * CMocka tests of the jammer track (track.h): the velocity filter of paper
 * Section VI-C-3 against hand-worked sequences, the position history, and the
 * refusal of bad input with nothing changed.
 */
#include "test_util.h"

#include <float.h>

/* The hand-worked sequences below are written for the paper's tau = 5. */
#if UAVJAM_TAU != 5
#error "test_track.c assumes UAVJAM_TAU == 5"
#endif

#define TOL_V 1e-5
#define TOL_P 1e-4

static uavjam_track_t g_track;
static uavjam_track_t g_copy;

static void fresh(uavjam_track_t *t) {
  memset(t, 0, sizeof *t);
  uavjam_track_reset(t);
}

static void observe_ok(uavjam_track_t *t, float ts, float px, float py, float vx, float vy) {
  const float p[2] = {px, py};
  const float v[2] = {vx, vy};
  assert_int_equal(uavjam_track_observe(t, ts, p, v), UAVJAM_OK);
}

static void check_heading(const uavjam_track_t *t, double vx, double vy) {
  double n = sqrt(vx * vx + vy * vy);
  assert_close(t->est_heading_unit[0], vx / n, TOL_V);
  assert_close(t->est_heading_unit[1], vy / n, TOL_V);
}

/* Hand-worked sequence (all values written out below):
 * sightings at t = 0..5
 *   t  position        velocity
 *   0  (10.0, -5.0)    (1, 0)
 *   1  (12.0, -4.0)    (1, 1)
 *   2  (14.0, -3.0)    (2, 1)
 *   3  (16.5, -1.5)    (2, 2)
 *   4  (19.0,  0.5)    (3, 2)
 *   5  (22.0,  3.0)    (3, 3)
 * velocity history after t = 5 (tau = 5): v1..v5, mean = (11/5, 9/5) = (2.2, 1.8)
 * unseen at t = 6, 7, 8:
 *   p6 = (24.2, 4.8), p7 = (26.4, 6.6), p8 = (28.6, 8.4), heading = unit(2.2, 1.8)
 * sighting at t = 9: position (30, 10), velocity (0, -1)
 * history now v2, v3, v4, v5, v9 (predictions not pushed):
 *   mean = ((2+2+3+3+0)/5, (1+2+2+3-1)/5) = (2.0, 1.4)
 * unseen at t = 11 (dt = 2): p11 = (30 + 4.0, 10 + 2.8) = (34.0, 12.8)
 * (if predictions had been pushed the mean would be (2.2, 1.8)-ish, not (2, 1.4)). */
static void test_filter_hand_sequence(void **state) {
  (void)state;
  static const float pos[6][2] = {{10.0f, -5.0f}, {12.0f, -4.0f}, {14.0f, -3.0f},
                                  {16.5f, -1.5f}, {19.0f, 0.5f},  {22.0f, 3.0f}};
  static const float vel[6][2] = {{1, 0}, {1, 1}, {2, 1}, {2, 2}, {3, 2}, {3, 3}};
  uavjam_track_t *t = &g_track;
  fresh(t);
  for (int k = 0; k < 6; ++k) {
    observe_ok(t, (float)k, pos[k][0], pos[k][1], vel[k][0], vel[k][1]);
    /* the estimate is the observation itself */
    assert_int_equal(t->valid, 1);
    assert_int_equal(t->predicted, 0);
    assert_close(t->est_pos_m[0], pos[k][0], 0.0);
    assert_close(t->est_pos_m[1], pos[k][1], 0.0);
    assert_close(t->est_vel_mps[0], vel[k][0], 0.0);
    assert_close(t->est_vel_mps[1], vel[k][1], 0.0);
    assert_close(t->last_t_s, (double)k, 0.0);
    assert_int_equal(t->n_vel, (uint32_t)(k + 1 < UAVJAM_TAU ? k + 1 : UAVJAM_TAU));
  }

  static const double exp_p[3][2] = {{24.2, 4.8}, {26.4, 6.6}, {28.6, 8.4}};
  for (int k = 0; k < 3; ++k) {
    assert_int_equal(uavjam_track_predict(t, (float)(6 + k)), UAVJAM_OK);
    assert_int_equal(t->valid, 1);
    assert_int_equal(t->predicted, 1);
    assert_close(t->est_vel_mps[0], 2.2, TOL_V);
    assert_close(t->est_vel_mps[1], 1.8, TOL_V);
    assert_close(t->est_pos_m[0], exp_p[k][0], TOL_P);
    assert_close(t->est_pos_m[1], exp_p[k][1], TOL_P);
    check_heading(t, 2.2, 1.8);
    assert_close(t->last_t_s, 6.0 + k, 0.0);
    /* predictions never enter the velocity history */
    assert_int_equal(t->n_vel, UAVJAM_TAU);
  }

  observe_ok(t, 9.0f, 30.0f, 10.0f, 0.0f, -1.0f);
  assert_int_equal(t->predicted, 0);
  assert_close(t->est_pos_m[0], 30.0, 0.0);
  assert_close(t->est_pos_m[1], 10.0, 0.0);

  assert_int_equal(uavjam_track_predict(t, 11.0f), UAVJAM_OK);
  assert_int_equal(t->predicted, 1);
  assert_close(t->est_vel_mps[0], 2.0, TOL_V);
  assert_close(t->est_vel_mps[1], 1.4, TOL_V);
  assert_close(t->est_pos_m[0], 34.0, TOL_P);
  assert_close(t->est_pos_m[1], 12.8, TOL_P);
  check_heading(t, 2.0, 1.4);

  /* a second unseen step keeps the same mean (still no predicted velocity in the history) */
  assert_int_equal(uavjam_track_predict(t, 11.5f), UAVJAM_OK);
  assert_close(t->est_vel_mps[0], 2.0, TOL_V);
  assert_close(t->est_vel_mps[1], 1.4, TOL_V);
  assert_close(t->est_pos_m[0], 35.0, TOL_P);
  assert_close(t->est_pos_m[1], 13.5, TOL_P);
}

/* Position history newest first with observed flags, following the same sequence. */
static void test_positions_history(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  float rows[UAVJAM_TAU][2];
  uint8_t obs[UAVJAM_TAU];
  fresh(t);

  /* empty track: no rows, all zero */
  memset(rows, 0x7f, sizeof rows);
  assert_int_equal(uavjam_track_positions(t, rows, obs), 0);
  for (int i = 0; i < UAVJAM_TAU; ++i) {
    assert_close(rows[i][0], 0.0, 0.0);
    assert_close(rows[i][1], 0.0, 0.0);
  }

  observe_ok(t, 0.0f, 1.0f, 2.0f, 1.0f, 0.0f);
  observe_ok(t, 1.0f, 2.0f, 2.0f, 1.0f, 0.0f);
  memset(rows, 0x7f, sizeof rows);
  memset(obs, 0x55, sizeof obs);
  assert_int_equal(uavjam_track_positions(t, rows, obs), 2);
  assert_close(rows[0][0], 2.0, 0.0);
  assert_close(rows[0][1], 2.0, 0.0);
  assert_close(rows[1][0], 1.0, 0.0);
  assert_close(rows[1][1], 2.0, 0.0);
  assert_int_equal(obs[0], 1);
  assert_int_equal(obs[1], 1);
  for (int i = 2; i < UAVJAM_TAU; ++i) {
    assert_close(rows[i][0], 0.0, 0.0);
    assert_close(rows[i][1], 0.0, 0.0);
  }

  /* velocity history mean (1, 0): predictions at t = 2, 3 give (3, 2), (4, 2) */
  assert_int_equal(uavjam_track_predict(t, 2.0f), UAVJAM_OK);
  assert_int_equal(uavjam_track_predict(t, 3.0f), UAVJAM_OK);
  observe_ok(t, 4.0f, 10.0f, -1.0f, 0.0f, 1.0f);
  /* history mean is now ((1 + 1 + 0) / 3, (0 + 0 + 1) / 3) */
  assert_int_equal(uavjam_track_predict(t, 5.0f), UAVJAM_OK);
  memset(rows, 0x7f, sizeof rows);
  memset(obs, 0x55, sizeof obs);
  assert_int_equal(uavjam_track_positions(t, rows, obs), UAVJAM_TAU);
  /* newest first: t5 (pred), t4 (obs), t3 (pred), t2 (pred), t1 (obs); t0 dropped */
  static const double exp_rows[5][2] = {
      {10.0 + 2.0 / 3.0, -1.0 + 1.0 / 3.0}, {10.0, -1.0}, {4.0, 2.0}, {3.0, 2.0}, {2.0, 2.0}};
  static const uint8_t exp_obs[5] = {0, 1, 0, 0, 1};
  for (int i = 0; i < 5; ++i) {
    assert_close(rows[i][0], exp_rows[i][0], TOL_P);
    assert_close(rows[i][1], exp_rows[i][1], TOL_P);
    assert_int_equal(obs[i], exp_obs[i]);
  }
  assert_int_equal(t->n_pos, UAVJAM_TAU);

  /* observed may be NULL */
  memset(rows, 0, sizeof rows);
  assert_int_equal(uavjam_track_positions(t, rows, NULL), UAVJAM_TAU);
  assert_close(rows[0][0], exp_rows[0][0], TOL_P);
  assert_close(rows[4][1], exp_rows[4][1], TOL_P);

  /* bad arguments */
  assert_int_equal(uavjam_track_positions(NULL, rows, obs), UAVJAM_EINVAL);
  assert_int_equal(uavjam_track_positions(t, NULL, obs), UAVJAM_EINVAL);
}

/* Fewer than tau sightings: the mean is over the velocities observed so far. */
static void test_fewer_than_tau(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  fresh(t);
  observe_ok(t, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f);
  observe_ok(t, 1.0f, 1.0f, 0.0f, 0.0f, 2.0f);
  assert_int_equal(t->n_vel, 2);
  /* mean = (0.5, 1.0); dt = 2 -> (1 + 1, 0 + 2) = (2, 2) */
  assert_int_equal(uavjam_track_predict(t, 3.0f), UAVJAM_OK);
  assert_close(t->est_vel_mps[0], 0.5, TOL_V);
  assert_close(t->est_vel_mps[1], 1.0, TOL_V);
  assert_close(t->est_pos_m[0], 2.0, TOL_P);
  assert_close(t->est_pos_m[1], 2.0, TOL_P);
  check_heading(t, 0.5, 1.0);
  assert_int_equal(t->n_vel, 2);

  float rows[UAVJAM_TAU][2];
  uint8_t obs[UAVJAM_TAU];
  memset(rows, 0x7f, sizeof rows);
  assert_int_equal(uavjam_track_positions(t, rows, obs), 3);
  assert_close(rows[0][0], 2.0, TOL_P);
  assert_close(rows[0][1], 2.0, TOL_P);
  assert_int_equal(obs[0], 0);
  assert_close(rows[1][0], 1.0, 0.0);
  assert_int_equal(obs[1], 1);
  assert_close(rows[2][0], 0.0, 0.0);
  assert_int_equal(obs[2], 1);
  for (int i = 3; i < UAVJAM_TAU; ++i) {
    assert_close(rows[i][0], 0.0, 0.0);
    assert_close(rows[i][1], 0.0, 0.0);
  }

  /* a single sighting: the mean is that velocity */
  fresh(t);
  observe_ok(t, 2.0f, -4.0f, 6.0f, -1.5f, 0.5f);
  assert_int_equal(uavjam_track_predict(t, 4.0f), UAVJAM_OK);
  assert_close(t->est_vel_mps[0], -1.5, TOL_V);
  assert_close(t->est_vel_mps[1], 0.5, TOL_V);
  assert_close(t->est_pos_m[0], -7.0, TOL_P);
  assert_close(t->est_pos_m[1], 7.0, TOL_P);
  check_heading(t, -1.5, 0.5);
}

/* Predict before any sighting does nothing and returns OK. */
static void test_predict_before_sighting(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  fresh(t);
  memcpy(&g_copy, t, sizeof *t);
  assert_int_equal(uavjam_track_predict(t, 5.0f), UAVJAM_OK);
  assert_memory_equal(t, &g_copy, sizeof *t);
  assert_int_equal(t->valid, 0);
  float rows[UAVJAM_TAU][2];
  assert_int_equal(uavjam_track_positions(t, rows, NULL), 0);
}

/* Reset empties the track. */
static void test_reset(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  fresh(t);
  observe_ok(t, 0.0f, 1.0f, 1.0f, 1.0f, 1.0f);
  observe_ok(t, 1.0f, 2.0f, 2.0f, 1.0f, 1.0f);
  uavjam_track_reset(t);
  assert_int_equal(t->valid, 0);
  assert_int_equal(t->n_vel, 0);
  assert_int_equal(t->n_pos, 0);
  float rows[UAVJAM_TAU][2];
  assert_int_equal(uavjam_track_positions(t, rows, NULL), 0);
  /* after a reset an earlier time is fine again (fresh track) and the history restarts */
  observe_ok(t, 0.0f, 5.0f, 5.0f, 0.0f, 3.0f);
  assert_int_equal(uavjam_track_predict(t, 1.0f), UAVJAM_OK);
  assert_close(t->est_vel_mps[1], 3.0, TOL_V);
  assert_close(t->est_pos_m[1], 8.0, TOL_P);
  uavjam_track_reset(NULL); /* must not crash */
}

/* ETIME when time goes backwards; nothing changes. */
static void test_time_backwards(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  const float p[2] = {1.0f, 1.0f};
  const float v[2] = {0.5f, 0.0f};
  fresh(t);
  observe_ok(t, 5.0f, 0.0f, 0.0f, 1.0f, 0.0f);
  memcpy(&g_copy, t, sizeof *t);
  assert_int_equal(uavjam_track_observe(t, 4.0f, p, v), UAVJAM_ETIME);
  assert_memory_equal(t, &g_copy, sizeof *t);
  assert_int_equal(uavjam_track_predict(t, 4.5f), UAVJAM_ETIME);
  assert_memory_equal(t, &g_copy, sizeof *t);

  /* also after a prediction */
  assert_int_equal(uavjam_track_predict(t, 7.0f), UAVJAM_OK);
  memcpy(&g_copy, t, sizeof *t);
  assert_int_equal(uavjam_track_predict(t, 6.0f), UAVJAM_ETIME);
  assert_memory_equal(t, &g_copy, sizeof *t);
  assert_int_equal(uavjam_track_observe(t, 6.999f, p, v), UAVJAM_ETIME);
  assert_memory_equal(t, &g_copy, sizeof *t);
}

/* NaN / Inf refused with ENONFINITE and nothing changes; NULL refused with EINVAL. */
static void test_nonfinite_and_null(void **state) {
  (void)state;
  uavjam_track_t *t = &g_track;
  const float bad[3] = {NAN, INFINITY, -INFINITY};
  fresh(t);
  observe_ok(t, 0.0f, 1.0f, 2.0f, 1.0f, 0.0f);
  observe_ok(t, 1.0f, 2.0f, 2.0f, 1.0f, 0.0f);
  memcpy(&g_copy, t, sizeof *t);
  for (int b = 0; b < 3; ++b) {
    for (int field = 0; field < 5; ++field) {
      float ts = 2.0f;
      float p[2] = {3.0f, 2.0f};
      float v[2] = {1.0f, 0.0f};
      if (field == 0) ts = bad[b];
      if (field == 1) p[0] = bad[b];
      if (field == 2) p[1] = bad[b];
      if (field == 3) v[0] = bad[b];
      if (field == 4) v[1] = bad[b];
      if (field == 0 && b == 2) continue; /* -Inf time is also "backwards": either code */
      int rc = uavjam_track_observe(t, ts, p, v);
      if (rc != UAVJAM_ENONFINITE) fail_msg("observe field %d bad %d: rc %d", field, b, rc);
      assert_memory_equal(t, &g_copy, sizeof *t);
    }
    if (b != 2) {
      assert_int_equal(uavjam_track_predict(t, bad[b]), UAVJAM_ENONFINITE);
      assert_memory_equal(t, &g_copy, sizeof *t);
    }
  }
  const float p[2] = {3.0f, 2.0f};
  const float v[2] = {1.0f, 0.0f};
  assert_int_equal(uavjam_track_observe(NULL, 2.0f, p, v), UAVJAM_EINVAL);
  assert_int_equal(uavjam_track_observe(t, 2.0f, NULL, v), UAVJAM_EINVAL);
  assert_memory_equal(t, &g_copy, sizeof *t);
  assert_int_equal(uavjam_track_observe(t, 2.0f, p, NULL), UAVJAM_EINVAL);
  assert_memory_equal(t, &g_copy, sizeof *t);
  assert_int_equal(uavjam_track_predict(NULL, 2.0f), UAVJAM_EINVAL);

  /* the track still works after the refusals */
  assert_int_equal(uavjam_track_predict(t, 2.0f), UAVJAM_OK);
  assert_close(t->est_pos_m[0], 3.0, TOL_P);
  assert_close(t->est_pos_m[1], 2.0, TOL_P);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_filter_hand_sequence),
      cmocka_unit_test(test_positions_history),
      cmocka_unit_test(test_fewer_than_tau),
      cmocka_unit_test(test_predict_before_sighting),
      cmocka_unit_test(test_reset),
      cmocka_unit_test(test_time_backwards),
      cmocka_unit_test(test_nonfinite_and_null),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
