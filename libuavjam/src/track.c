/* Jammer track and velocity filter (see track.h). */
#include "uavjam/track.h"

#include <string.h>

#include "uavjam/mathf.h"

void uavjam_track_reset(uavjam_track_t *track) {
  if (!track) return;
  memset(track, 0, sizeof *track);
  track->est_heading_unit[0] = 1.0f;
}

static void push_pos(uavjam_track_t *t, const float p[2], uint8_t observed) {
  t->pos_m[t->pos_head][0] = p[0];
  t->pos_m[t->pos_head][1] = p[1];
  t->pos_observed[t->pos_head] = observed;
  t->pos_head = (t->pos_head + 1u) % UAVJAM_TAU;
  if (t->n_pos < UAVJAM_TAU) t->n_pos++;
}

static void heading_from(float out[2], const float v[2]) {
  float n2 = v[0] * v[0] + v[1] * v[1];
  if (n2 > 1e-12f) {
    float inv = 1.0f / uavjam_sqrtf(n2);
    out[0] = v[0] * inv;
    out[1] = v[1] * inv;
  } /* else: keep the previous heading */
}

int uavjam_track_observe(uavjam_track_t *track, float t_s, const float pos_m[2],
                         const float vel_mps[2]) {
  if (!track || !pos_m || !vel_mps) return UAVJAM_EINVAL;
  if (!uavjam_isfinitef(t_s) || !uavjam_isfinitef(pos_m[0]) || !uavjam_isfinitef(pos_m[1]) ||
      !uavjam_isfinitef(vel_mps[0]) || !uavjam_isfinitef(vel_mps[1])) {
    return UAVJAM_ENONFINITE;
  }
  if (track->valid && t_s < track->last_t_s) return UAVJAM_ETIME;
  track->vel_mps[track->vel_head][0] = vel_mps[0];
  track->vel_mps[track->vel_head][1] = vel_mps[1];
  track->vel_head = (track->vel_head + 1u) % UAVJAM_TAU;
  if (track->n_vel < UAVJAM_TAU) track->n_vel++;
  push_pos(track, pos_m, 1u);
  track->est_pos_m[0] = pos_m[0];
  track->est_pos_m[1] = pos_m[1];
  track->est_vel_mps[0] = vel_mps[0];
  track->est_vel_mps[1] = vel_mps[1];
  heading_from(track->est_heading_unit, vel_mps);
  track->last_t_s = t_s;
  track->valid = 1u;
  track->predicted = 0u;
  return UAVJAM_OK;
}

int uavjam_track_predict(uavjam_track_t *track, float t_s) {
  float v[2] = {0.0f, 0.0f}, dt;
  uint32_t i;
  if (!track) return UAVJAM_EINVAL;
  if (!uavjam_isfinitef(t_s)) return UAVJAM_ENONFINITE;
  if (!track->valid) return UAVJAM_OK;
  if (t_s < track->last_t_s) return UAVJAM_ETIME;
  /* mean of the observed velocities held (oldest to newest order does not
   * matter for the value, but a fixed order keeps the bits fixed) */
  for (i = 0; i < track->n_vel; ++i) {
    uint32_t j = (track->vel_head + UAVJAM_TAU - track->n_vel + i) % UAVJAM_TAU;
    v[0] += track->vel_mps[j][0];
    v[1] += track->vel_mps[j][1];
  }
  if (track->n_vel > 0u) {
    v[0] /= (float)track->n_vel;
    v[1] /= (float)track->n_vel;
  }
  dt = t_s - track->last_t_s;
  track->est_pos_m[0] += v[0] * dt;
  track->est_pos_m[1] += v[1] * dt;
  track->est_vel_mps[0] = v[0];
  track->est_vel_mps[1] = v[1];
  heading_from(track->est_heading_unit, v);
  track->last_t_s = t_s;
  track->predicted = 1u;
  push_pos(track, track->est_pos_m, 0u);
  return UAVJAM_OK;
}

int uavjam_track_positions(const uavjam_track_t *track, float pos_m[UAVJAM_TAU][2],
                           uint8_t observed[UAVJAM_TAU]) {
  uint32_t i;
  if (!track || !pos_m) return UAVJAM_EINVAL;
  for (i = 0; i < UAVJAM_TAU; ++i) {
    pos_m[i][0] = 0.0f;
    pos_m[i][1] = 0.0f;
    if (observed) observed[i] = 0u;
  }
  for (i = 0; i < track->n_pos; ++i) {
    uint32_t j = (track->pos_head + UAVJAM_TAU - 1u - i) % UAVJAM_TAU;
    pos_m[i][0] = track->pos_m[j][0];
    pos_m[i][1] = track->pos_m[j][1];
    if (observed) observed[i] = track->pos_observed[j];
  }
  return (int)track->n_pos;
}
