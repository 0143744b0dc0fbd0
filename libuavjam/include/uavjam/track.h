/**
 * @file track.h
 * @brief Jammer track: the velocity filter of paper Section VI-C-3.
 *
 * While a UAV jammer is inside the sensing region its observed position and
 * velocity are used directly and its velocity is pushed into a history of the
 * UAVJAM_TAU latest observed velocities. While it is outside, the next velocity
 * is estimated as the mean of that history, the next position as the last
 * position (observed or estimated) plus that velocity times the elapsed time,
 * and the heading as the direction of that velocity. Predictions are never
 * pushed into the velocity history. Separately, the UAVJAM_TAU latest positions
 * (observed or estimated, one per step) are kept for the `ijdef` features.
 */
#ifndef UAVJAM_TRACK_H
#define UAVJAM_TRACK_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint32_t n_vel;                  /**< observed velocities held, 0..UAVJAM_TAU */
  uint32_t vel_head;               /**< ring index of the next write */
  float vel_mps[UAVJAM_TAU][2];    /**< observed velocities (ring) */
  uint32_t n_pos;                  /**< positions held, 0..UAVJAM_TAU */
  uint32_t pos_head;               /**< ring index of the next write */
  float pos_m[UAVJAM_TAU][2];      /**< observed or estimated positions (ring) */
  uint8_t pos_observed[UAVJAM_TAU];/**< 1 if that position was observed */
  uint8_t valid;                   /**< 1 once the jammer has been seen */
  uint8_t predicted;               /**< 1 if the current estimate is a prediction */
  float est_pos_m[2];              /**< current position estimate */
  float est_vel_mps[2];            /**< current velocity estimate */
  float est_heading_unit[2];       /**< current heading estimate (unit vector) */
  float last_t_s;                  /**< time of the current estimate */
} uavjam_track_t;

/** @brief Empty the track (no jammer seen yet). NULL is ignored. */
void uavjam_track_reset(uavjam_track_t *track);

/**
 * @brief Record a sighting at time t_s: the estimate becomes the observation,
 * the velocity joins the history, the position joins the position history.
 * @return UAVJAM_OK, UAVJAM_EINVAL, UAVJAM_ENONFINITE, UAVJAM_ETIME (t_s earlier
 *         than the last update). Nothing changes on error.
 */
int uavjam_track_observe(uavjam_track_t *track, float t_s, const float pos_m[2],
                         const float vel_mps[2]);

/**
 * @brief Advance the estimate to t_s without a sighting (the velocity filter).
 * Does nothing (returns UAVJAM_OK) if the jammer was never seen.
 * @return UAVJAM_OK, UAVJAM_EINVAL, UAVJAM_ENONFINITE, UAVJAM_ETIME.
 */
int uavjam_track_predict(uavjam_track_t *track, float t_s);

/**
 * @brief Copy the position history, newest first.
 * @param pos_m    out: UAVJAM_TAU rows; rows beyond the history are zero.
 * @param observed out (may be NULL): 1 observed, 0 estimated, per row.
 * @return the number of valid rows (0..UAVJAM_TAU), or UAVJAM_EINVAL.
 */
int uavjam_track_positions(const uavjam_track_t *track, float pos_m[UAVJAM_TAU][2],
                           uint8_t observed[UAVJAM_TAU]);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_TRACK_H */
