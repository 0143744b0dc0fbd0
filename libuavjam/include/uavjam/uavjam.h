/**
 * @file uavjam.h
 * @brief libuavjam onboard loop: the one header an autopilot includes.
 *
 * Per control step the autopilot hands over what the aircraft senses (own
 * navigation state, UAVs within the sensing radius, a UAV jammer's sighting)
 * and the radio report (received power per node, measured
 * interference-plus-noise, data received from the node scheduled during the
 * last step) and gets a command back. Three calls, shared by flight and training:
 *   uavjam_observe  ledger, jammer track, schedule for the next step, features;
 *   uavjam_act      decode an action index into a command within the limits;
 *   uavjam_step     observe, policy forward pass, act (flight).
 * The context is caller-owned (no heap, no I/O); its size is fixed at compile
 * time. Every call returns UAVJAM_OK or a negative error code. A refused input
 * changes nothing in the context; uavjam_step still writes a safe command
 * (hover, UAVJAM_CMD_SAFE set). Float32 throughout; the same inputs give the
 * same bits out on every IEEE 754 platform built with -ffp-contract=off.
 */
#ifndef UAVJAM_UAVJAM_H
#define UAVJAM_UAVJAM_H

#include "uavjam/config.h"
#include "uavjam/mathf.h"
#include "uavjam/channel.h"
#include "uavjam/sched.h"
#include "uavjam/actions.h"
#include "uavjam/track.h"
#include "uavjam/features.h"
#include "uavjam/policy.h"

/** Mission parameters, fixed for one flight. Fill with uavjam_mission_default first. */
typedef struct {
  uint32_t n_nodes;                       /**< 0..UAVJAM_MAX_NODES */
  float node_pos_m[UAVJAM_MAX_NODES][2];  /**< ground positions of the nodes */
  float node_data[UAVJAM_MAX_NODES];      /**< data to collect per node (bit/Hz), >= 0 */
  float dest_m[2];                        /**< destination */
  float arrival_radius_m;                 /**< arrival when within this of dest, > 0 (2.5) */
  float deadline_s;                       /**< mission completion deadline, > 0 (100) */
  float sinr_threshold;                   /**< linear SINR threshold, > 0 (3.5) */
  float dt_s;                             /**< control step, > 0 (1) */
  float vmax_mps;                         /**< maximum speed, > 0 (3) */
  float max_turn_rad;                     /**< maximum heading change per step, (0, pi] (pi/3) */
  uint32_t n_speeds;                      /**< speed levels of the action set (4) */
  uint32_t n_headings;                    /**< headings per speed (9) */
  float radius_m;                         /**< own radius, >= 0 (1.5) */
  float sensing_radius_m;                 /**< sensing radius, > 0 (25) */
  uint32_t n_nfz;                         /**< no-fly zones, 0..UAVJAM_MAX_NFZ */
  uavjam_rect_t nfz[UAVJAM_MAX_NFZ];
  uint32_t layout;                        /**< UAVJAM_LAYOUT_BASE or UAVJAM_LAYOUT_IJDEF */
} uavjam_mission_t;

/** One sensor report. */
typedef struct {
  uint32_t seq;                 /**< sequence number (informative here; checked by the node) */
  float t_s;                    /**< time since mission start; never decreases */
  float pos_m[2];               /**< own position, |x|, |y| <= UAVJAM_MAX_ABS_POS_M */
  float vel_mps[2];             /**< own velocity, per axis <= UAVJAM_MAX_ABS_VEL_MPS */
  float heading_rad;            /**< own heading, |angle| <= UAVJAM_MAX_ABS_HEADING_RAD */
  uint32_t n_neighbours;        /**< 0..UAVJAM_MAX_NEIGHBOURS */
  uavjam_neighbour_t neighbours[UAVJAM_MAX_NEIGHBOURS];
  uint8_t jammer_seen;          /**< 1 if a UAV jammer is inside the sensing region */
  float jammer_pos_m[2];        /**< its position, if seen */
  float jammer_vel_mps[2];      /**< its velocity, if seen */
} uavjam_sensor_t;

/** One radio report. */
typedef struct {
  uint32_t seq;                      /**< sequence number (informative here) */
  uint32_t n_nodes;                  /**< must equal the mission's n_nodes */
  float rsrp_w[UAVJAM_MAX_NODES];    /**< received power per node, >= 0 */
  float in_w;                        /**< measured interference plus noise, > 0 */
  int32_t rx_node;                   /**< node data came from during the last step, or UAVJAM_NO_NODE */
  float rx_data;                     /**< data received from it (bit/Hz), >= 0 */
} uavjam_radio_t;

/* Observation flags. */
#define UAVJAM_OBS_ALL_COLLECTED 0x01u  /**< no node has data left */
#define UAVJAM_OBS_ARRIVED 0x02u        /**< within the arrival radius of the destination */
#define UAVJAM_OBS_LATE 0x04u           /**< elapsed time is past the deadline */
#define UAVJAM_OBS_JAMMER_ESTIMATED 0x08u /**< jammer position comes from the velocity filter */
#define UAVJAM_OBS_SCHED_BELOW_THRESHOLD 0x10u /**< scheduled node's SINR is below the threshold */

typedef struct {
  uint32_t n;                 /**< number of features, uavjam_features_size(layout) */
  uint32_t layout_hash;
  float x[UAVJAM_OBS_MAX];    /**< features; entries >= n are zero */
  int32_t sched_node;         /**< node scheduled for the next step, or UAVJAM_NO_NODE */
  float sched_sinr;           /**< its SINR from the radio report (0 if none) */
  uint32_t n_active;          /**< nodes with data left */
  float remaining_total;      /**< data left over all nodes */
  uint32_t flags;             /**< UAVJAM_OBS_* */
} uavjam_obs_t;

/* Command flags. */
#define UAVJAM_CMD_SAFE 0x01u       /**< safe hover after a refused input */
#define UAVJAM_CMD_NO_POLICY 0x02u  /**< no model loaded: hover */
#define UAVJAM_CMD_ARRIVED 0x04u    /**< copied from the observation */
#define UAVJAM_CMD_ALL_COLLECTED 0x08u
#define UAVJAM_CMD_JAMMER_ESTIMATED 0x10u

typedef struct {
  float vel_mps[2];          /**< commanded velocity (world frame) */
  float heading_unit[2];     /**< commanded heading, unit vector */
  float heading_rad;         /**< the same as an angle in (-pi, pi] */
  uint32_t action;           /**< action index */
  int32_t sched_node;        /**< node to listen to during the next step, or UAVJAM_NO_NODE */
  float q;                   /**< Q of the chosen action (0 without a policy) */
  float value;               /**< V of the state (0 without a policy) */
  uint32_t flags;            /**< UAVJAM_CMD_* */
  int32_t status;            /**< UAVJAM_OK or the error that made this command safe */
} uavjam_cmd_t;

/** Onboard context. Transparent for inspection; change it only through the calls. */
typedef struct {
  uint32_t magic;            /**< set by uavjam_init */
  uavjam_mission_t mission;
  const uavjam_model_t *model;
  uavjam_actions_t actions;
  uavjam_ledger_t ledger;
  uavjam_track_t track;
  uint32_t layout_hash;
  uint32_t n_obs;            /**< observations accepted so far */
  float last_t_s;
  float heading_unit[2];     /**< heading at the last observation */
  uavjam_obs_t obs;          /**< the last observation */
  uavjam_policy_scratch_t scratch; /**< forward-pass working memory */
} uavjam_ctx_t;

/**
 * @brief Fill a mission with the DESIGN.md defaults: no nodes, destination
 * (0, 0), arrival 2.5 m, deadline 100 s, threshold 3.5, dt 1 s, 3 m/s, 60 deg per
 * step, 4 speeds x 9 headings, radius 1.5 m, sensing 25 m, no no-fly zones, layout base.
 * @return UAVJAM_OK or UAVJAM_EINVAL (NULL).
 */
int uavjam_mission_default(uavjam_mission_t *mission);

/**
 * @brief Validate a mission, copy it into ctx and start the ledger and track.
 * @param model NULL (hover only) or a model that passes uavjam_model_check for
 *        the mission's layout and action count.
 * @return UAVJAM_OK; UAVJAM_EINVAL, UAVJAM_ERANGE, UAVJAM_ENONFINITE for a bad
 *         mission; the uavjam_model_check error for a bad model. On error ctx
 *         is not initialised (later calls return UAVJAM_ESTATE).
 */
int uavjam_init(uavjam_ctx_t *ctx, const uavjam_mission_t *mission, const uavjam_model_t *model);

/**
 * @brief Take one sensor and radio report: update ledger (subtract rx_data from
 * rx_node), jammer track (observe, or predict by the velocity filter), the
 * schedule for the next step (largest SINR among active nodes) and build the
 * observation.
 * @param obs out (may be NULL): copy of the new observation (also kept in ctx).
 * @return UAVJAM_OK; UAVJAM_ESTATE (ctx not initialised); UAVJAM_EINVAL (NULL
 *         reports, in_w <= 0, negative power or data, data without a node);
 *         positions, velocities or headings outside the input domain of
 *         config.h, also for neighbours and the jammer, and node positions);
 *         UAVJAM_ENONFINITE (NaN/Inf in any field read); UAVJAM_ERANGE (counts,
 *         node index); UAVJAM_ETIME (t_s earlier than the last accepted report).
 *         On error nothing in ctx changes and *obs is not written.
 */
int uavjam_observe(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                   uavjam_obs_t *obs);

/**
 * @brief Decode an action for the heading of the last observation into a command.
 * @return UAVJAM_OK; UAVJAM_ESTATE (no observation yet); UAVJAM_EINVAL (NULL);
 *         UAVJAM_ERANGE (action index). On error *cmd is a safe hover.
 */
int uavjam_act(uavjam_ctx_t *ctx, uint32_t action, uavjam_cmd_t *cmd);

/**
 * @brief Observe, run the policy, act. Without a model the command is hover
 * with UAVJAM_CMD_NO_POLICY (and UAVJAM_OK). On any error the command is a safe
 * hover with UAVJAM_CMD_SAFE and cmd->status set, and the context is unchanged.
 * @return as uavjam_observe.
 */
int uavjam_step(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                uavjam_cmd_t *cmd);

#endif /* UAVJAM_UAVJAM_H */
