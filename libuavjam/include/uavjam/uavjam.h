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
 *
 * Units and frames (DESIGN.md, "Units and frames"; helpers in frames.h):
 *   position        local horizontal frame, metres: x east, y north (ENU), origin
 *                   at the centre of the mission area the policy was trained for
 *                   (the policies read the absolute position: see the envelope)
 *   velocity        m/s in the same axes
 *   heading         rad, counter-clockwise from +x (east), any finite angle in;
 *                   commands give (-pi, pi]. NED yaw (clockwise from north) is
 *                   pi/2 - heading: uavjam_heading_from_yaw_ned()
 *   time            s since mission start, t_s >= 0, never decreasing
 *   power           W (linear), never dBm: uavjam_w_from_dbm()
 *   SINR            linear ratio (not dB)
 *   data            bit/Hz: the data unit of the ledger is the Shannon rate
 *                   log2(1 + SINR) integrated over seconds of the radio link
 *
 * Rate contract of uavjam_step:
 *   - received data is counted once per radio report: a radio seq that is not
 *     newer than the last counted one (serial-number order, wrap-around allowed)
 *     does not subtract again and is flagged UAVJAM_OBS_RADIO_REPEAT;
 *   - the policy decides once per dt_s: a step earlier than
 *     dt_s * (1 - UAVJAM_RATE_TOL) after the last decision returns the held
 *     command (UAVJAM_CMD_HELD), counting new radio data and refreshing the
 *     arrival and all-collected flags, without folding the sensor report into
 *     the jammer track or the features;
 *   - a report more than UAVJAM_TIME_JUMP_STEPS * dt_s after the previous one
 *     is accepted and flagged (UAVJAM_OBS_TIME_JUMP, UAVJAM_CMD_TIME_JUMP).
 * uavjam_observe folds every report it accepts (call it once per dt_s); it
 * applies the radio-seq rule too.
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
#include "uavjam/frames.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Envelope modes of a mission (uavjam_mission_t.envelope_mode). */
#define UAVJAM_ENVELOPE_REFUSE 0u  /**< uavjam_init refuses a mission outside the model's envelope (default) */
#define UAVJAM_ENVELOPE_REPORT 1u  /**< accepted; every command carries UAVJAM_CMD_OUTSIDE_ENVELOPE */

/**
 * Mission parameters, fixed for one flight. Fill with uavjam_mission_default
 * first. The domain of each field (config.h, refused outside with the field
 * named): positions |x|, |y| <= UAVJAM_MAX_ABS_POS_M; arrival radius (0, 1e4] m;
 * deadline [dt_s, 1e6] s; threshold [1e-6, 1e6]; dt [1e-3, 3600] s; vmax
 * [0.01, 1000] m/s; radius [0, 1000] m; sensing (0, 1e5] m; node data [0, 1e9].
 */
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
  uint32_t envelope_mode;                 /**< UAVJAM_ENVELOPE_REFUSE (default) or _REPORT */
} uavjam_mission_t;

/** One sensor report. */
typedef struct {
  uint32_t seq;                 /**< sequence number (informative) */
  float t_s;                    /**< time since mission start (s), in [0, UAVJAM_MAX_T_S]; never decreases */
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
  uint32_t seq;                      /**< sequence number: rx_data is counted once per seq (rate contract) */
  uint32_t n_nodes;                  /**< must equal the mission's n_nodes */
  float rsrp_w[UAVJAM_MAX_NODES];    /**< received power per node (W), in [0, UAVJAM_MAX_POWER_W] */
  float in_w;                        /**< measured interference plus noise (W), in (0, UAVJAM_MAX_POWER_W] */
  int32_t rx_node;                   /**< node data came from during the last step, or UAVJAM_NO_NODE */
  float rx_data;                     /**< data received from it (bit/Hz), in [0, UAVJAM_MAX_RX_DATA] */
} uavjam_radio_t;

/* Observation flags. */
#define UAVJAM_OBS_ALL_COLLECTED 0x01u  /**< no node has data left */
#define UAVJAM_OBS_ARRIVED 0x02u        /**< within the arrival radius of the destination */
#define UAVJAM_OBS_LATE 0x04u           /**< elapsed time is past the deadline */
#define UAVJAM_OBS_JAMMER_ESTIMATED 0x08u /**< jammer position comes from the velocity filter */
#define UAVJAM_OBS_SCHED_BELOW_THRESHOLD 0x10u /**< scheduled node's SINR is below the threshold */
#define UAVJAM_OBS_RADIO_REPEAT 0x20u   /**< radio seq not newer than the last counted: rx_data not counted */
#define UAVJAM_OBS_TIME_JUMP 0x40u      /**< more than UAVJAM_TIME_JUMP_STEPS * dt_s since the last report */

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
#define UAVJAM_CMD_HELD 0x20u       /**< held command: less than dt_s since the last decision */
#define UAVJAM_CMD_RADIO_REPEAT 0x40u /**< the radio report repeated a seq (not counted) */
#define UAVJAM_CMD_TIME_JUMP 0x80u  /**< the report came after a time jump */
#define UAVJAM_CMD_OUTSIDE_ENVELOPE 0x100u /**< mission outside the policy's envelope (UAVJAM_ENVELOPE_REPORT) */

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
  uint32_t detail;           /**< UAVJAM_FIELD_* the error is about (UAVJAM_FIELD_NONE if OK): uavjam_field_name() */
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
  uint32_t radio_seq;        /**< seq of the last radio report whose data was counted */
  uint32_t n_decisions;      /**< policy decisions by uavjam_step so far */
  float t_decision_s;        /**< t_s of the last decision */
  uavjam_cmd_t held;         /**< the command of the last decision */
  int32_t envelope_status;   /**< UAVJAM_OK, or UAVJAM_EENVELOPE for a mission accepted in REPORT mode */
  uint32_t envelope_field;   /**< the envelope field it is outside of */
  uavjam_policy_scratch_t scratch; /**< forward-pass working memory */
} uavjam_ctx_t;

/**
 * @brief Fill a mission with the scenario defaults (DESIGN.md, "Scenario
 * defaults"): no nodes, destination (0, 0), arrival 2.5 m, deadline 100 s,
 * threshold 3.5, dt 1 s, 3 m/s, 60 deg per step, 4 speeds x 9 headings, radius
 * 1.5 m, sensing 25 m, no no-fly zones, layout base, envelope mode REFUSE.
 * The committed policies were trained with two no-fly zones, nodes in
 * [-30, 30]^2 and the destination in [-50, 50]^2: copy a model's envelope into
 * the mission with uavjam_mission_from_envelope.
 * @return UAVJAM_OK, UAVJAM_EINVAL (NULL) or UAVJAM_EABI.
 */
int uavjam_mission_default_abi(uavjam_mission_t *mission, uint32_t abi_hash, size_t mission_bytes);

/** @brief uavjam_mission_default_abi with this compilation's ABI fingerprint: refused with
 * UAVJAM_EABI (nothing written) for a caller compiled with other limits. */
#define uavjam_mission_default(mission) \
  uavjam_mission_default_abi((mission), UAVJAM_ABI_HASH, sizeof(uavjam_mission_t))

/**
 * @brief 1 if the caller was compiled with the library's limits and version (the
 * fingerprint uavjam_init checks), else 0. The other entry points trust their
 * struct sizes: an integrator that links a prebuilt library checks this once at
 * start-up (uavjam_init and uavjam_mission_default check it themselves).
 */
#define UAVJAM_ABI_MATCHES() (uavjam_abi_hash() == UAVJAM_ABI_HASH)

/**
 * @brief Set the fields of a mission that a model's envelope fixes: deadline,
 * dt, vmax, turn and the no-fly zones (the nodes and destination stay the
 * caller's).
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL, or a model without an envelope);
 *         UAVJAM_ERANGE (more zones than UAVJAM_MAX_NFZ).
 */
int uavjam_mission_from_envelope(uavjam_mission_t *mission, const uavjam_model_t *model);

/**
 * @brief Validate a mission (and a model for it) without touching any context:
 * what uavjam_init checks, in the same order.
 * @param model NULL or the model to fly; its envelope is checked when present
 *        and the mission's envelope_mode is UAVJAM_ENVELOPE_REFUSE.
 * @param field out (may be NULL): UAVJAM_FIELD_* of the refused field, or
 *        UAVJAM_FIELD_NONE.
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL or a value outside its domain);
 *         UAVJAM_ENONFINITE; UAVJAM_ERANGE (counts); the uavjam_model_check
 *         error; UAVJAM_EENVELOPE (outside the model's envelope).
 */
int uavjam_mission_check(const uavjam_mission_t *mission, const uavjam_model_t *model, uint32_t *field);

/**
 * @brief Check a mission against a model's envelope (the "checked" fields of
 * uavjam_envelope_t; positions within 1 mm, dt, vmax, turn and deadline within
 * 0.1%, the no-fly zones as a set within 1 mm).
 * @param field out (may be NULL): the first field outside it.
 * @return UAVJAM_OK (also for a model without an envelope); UAVJAM_EINVAL
 *         (NULL); UAVJAM_EENVELOPE.
 */
int uavjam_envelope_check(const uavjam_model_t *model, const uavjam_mission_t *mission, uint32_t *field);

/**
 * @brief Validate a mission, copy it into ctx and start the ledger and track.
 * Call it through the uavjam_init macro, which passes the caller's ABI
 * fingerprint and sizeof(uavjam_ctx_t): a caller compiled with other limits
 * (config.h) or another version is refused with UAVJAM_EABI.
 * @param model NULL (hover only) or a model that passes uavjam_model_check for
 *        the mission's layout and action count.
 * @return UAVJAM_OK; UAVJAM_EABI; otherwise the uavjam_mission_check error. A
 *         refused init leaves *ctx exactly as it was (a running mission keeps
 *         flying); uavjam_mission_check names the refused field.
 */
int uavjam_init_abi(uavjam_ctx_t *ctx, const uavjam_mission_t *mission, const uavjam_model_t *model,
                    uint32_t abi_hash, size_t ctx_bytes);

/** @brief uavjam_init_abi with this compilation's ABI fingerprint and context size. */
#define uavjam_init(ctx, mission, model) \
  uavjam_init_abi((ctx), (mission), (model), UAVJAM_ABI_HASH, sizeof(uavjam_ctx_t))

/**
 * @brief Check a sensor and radio report against the context without changing
 * it: what uavjam_observe and uavjam_step check.
 * @param field out (may be NULL): UAVJAM_FIELD_* of the refused field.
 * @return as uavjam_observe.
 */
int uavjam_reports_check(const uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor,
                         const uavjam_radio_t *radio, uint32_t *field);

/**
 * @brief Take one sensor and radio report: update the ledger (subtract rx_data
 * from rx_node, once per radio seq), the jammer track (observe, or predict by
 * the velocity filter), the schedule for the next step (largest SINR among
 * active nodes) and build the observation.
 * @param obs out (may be NULL): copy of the new observation (also kept in ctx).
 * @return UAVJAM_OK, or one of:
 *   - UAVJAM_ESTATE: ctx not initialised;
 *   - UAVJAM_EINVAL: NULL reports, in_w <= 0, a negative power or data, data
 *     without a node, or a time, position, velocity, heading, power or data
 *     outside the input domain of config.h (also for neighbours and the jammer);
 *   - UAVJAM_ENONFINITE: NaN or Inf in any field read;
 *   - UAVJAM_ERANGE: a count or node index out of range;
 *   - UAVJAM_ETIME: t_s earlier than the last accepted report.
 * On error nothing in ctx changes and *obs is not written;
 * uavjam_reports_check names the refused field.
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
 * @brief Observe, run the policy, act, under the rate contract above (a step
 * between decisions returns the held command). Without a model the command is
 * hover with UAVJAM_CMD_NO_POLICY (and UAVJAM_OK). On any error the command is
 * a safe hover with UAVJAM_CMD_SAFE, cmd->status and cmd->detail set, and the
 * context is unchanged.
 * @return as uavjam_observe.
 */
int uavjam_step(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                uavjam_cmd_t *cmd);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_UAVJAM_H */
