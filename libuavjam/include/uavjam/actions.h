/**
 * @file actions.h
 * @brief The velocity set: action index <-> commanded velocity and heading.
 *
 * The set is sampled from the kinematic limits (paper PV.c, PV.d): action 0 is
 * hover (zero velocity, heading kept); action 1 + s * n_headings + k flies at
 * speed (s + 1) / n_speeds * vmax along the current heading rotated by
 * offset_k = -max_turn + k * 2 * max_turn / (n_headings - 1) (offset 0 when
 * n_headings == 1). DESIGN.md default: 4 speeds x 9 headings, 60 deg per step,
 * 37 actions. Headings are unit vectors: decoding is a rotation by a
 * precomputed (cos, sin) pair, so no trigonometry runs on the decision path.
 */
#ifndef UAVJAM_ACTIONS_H
#define UAVJAM_ACTIONS_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Action index of hover. */
#define UAVJAM_ACTION_HOVER 0u

typedef struct {
  uint32_t n_speeds;   /**< speed levels, 1..UAVJAM_MAX_SPEEDS */
  uint32_t n_headings; /**< headings per speed, 1..UAVJAM_MAX_HEADINGS */
  float vmax_mps;      /**< maximum speed, > 0 */
  float max_turn_rad;  /**< maximum heading change per step, in (0, pi] */
  float speed_mps[UAVJAM_MAX_SPEEDS];     /**< speed of level s */
  float offset_rad[UAVJAM_MAX_HEADINGS];  /**< heading offset k */
  float offset_cos[UAVJAM_MAX_HEADINGS];  /**< cos(offset_rad[k]) */
  float offset_sin[UAVJAM_MAX_HEADINGS];  /**< sin(offset_rad[k]) */
} uavjam_actions_t;

/**
 * @brief Build the velocity set.
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL, vmax <= 0, turn not in (0, pi]);
 *         UAVJAM_ERANGE (counts); UAVJAM_ENONFINITE. *set unchanged on error.
 */
int uavjam_actions_init(uavjam_actions_t *set, float vmax_mps, float max_turn_rad,
                        uint32_t n_speeds, uint32_t n_headings);

/** @brief Number of actions, 1 + n_speeds * n_headings (0 for NULL). */
uint32_t uavjam_actions_count(const uavjam_actions_t *set);

/**
 * @brief Decode an action given the current heading.
 * @param heading_unit current heading as a unit vector (normalised here if its
 *        norm is off; (1, 0) is used if it is zero).
 * @param vel_mps      out: commanded velocity (zero for hover).
 * @param new_heading_unit out: heading after the action (unchanged for hover).
 * @return UAVJAM_OK, UAVJAM_EINVAL (NULL), UAVJAM_ERANGE (action index),
 *         UAVJAM_ENONFINITE (heading). Outputs untouched on error.
 */
int uavjam_actions_decode(const uavjam_actions_t *set, uint32_t action, const float heading_unit[2],
                          float vel_mps[2], float new_heading_unit[2]);

/**
 * @brief Action index of speed level s and heading offset k (reverse of decode).
 * @return UAVJAM_OK, UAVJAM_EINVAL (NULL), UAVJAM_ERANGE (s or k).
 */
int uavjam_actions_encode(const uavjam_actions_t *set, uint32_t speed_level, uint32_t heading_k,
                          uint32_t *action);

/**
 * @brief Split a non-hover action into its speed level and heading offset.
 * @return UAVJAM_OK, UAVJAM_EINVAL (NULL or action is hover), UAVJAM_ERANGE.
 */
int uavjam_actions_split(const uavjam_actions_t *set, uint32_t action, uint32_t *speed_level,
                         uint32_t *heading_k);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_ACTIONS_H */
