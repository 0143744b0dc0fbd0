/**
 * @file config.h
 * @brief Compile-time limits, error codes and version of libuavjam.
 *
 * Every limit is a macro that the integrator may override on the compiler
 * command line (e.g. -DUAVJAM_MAX_NODES=16). Each is range-checked here with
 * #error so that a bad value fails the build, not the flight. The library and
 * every caller must be compiled with the same values: the ABI fingerprint
 * (UAVJAM_ABI_HASH, passed by the uavjam_init and uavjam_mission_default macros)
 * makes the library refuse a caller whose values differ (UAVJAM_EABI).
 *
 * The feature layout (features.h) depends on UAVJAM_FEAT_* and UAVJAM_TAU: a
 * policy trained for one layout carries its hash and is refused by a build whose
 * layout differs.
 */
#ifndef UAVJAM_CONFIG_H
#define UAVJAM_CONFIG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version (CHANGELOG.md). MAJOR is the shared library's SONAME (libuavjam.so.MAJOR); while
 * MAJOR is 0 every MINOR may change the ABI, which the ABI fingerprint below catches. A change
 * of the model, blob or context layout bumps MINOR (0.x) or MAJOR (>= 1). */
#define UAVJAM_VERSION_MAJOR 0
#define UAVJAM_VERSION_MINOR 2
#define UAVJAM_VERSION_PATCH 0
/** The version as one number, MAJOR * 10000 + MINOR * 100 + PATCH (uavjam_version()). */
#define UAVJAM_VERSION_NUMBER (UAVJAM_VERSION_MAJOR * 10000 + UAVJAM_VERSION_MINOR * 100 + UAVJAM_VERSION_PATCH)

/** Maximum number of IoT nodes in a mission (ledger and radio report size). */
#ifndef UAVJAM_MAX_NODES
#define UAVJAM_MAX_NODES 32
#endif
/** Maximum number of other UAVs in one sensor report. */
#ifndef UAVJAM_MAX_NEIGHBOURS
#define UAVJAM_MAX_NEIGHBOURS 8
#endif
/** Maximum number of rectangular no-fly zones in a mission. */
#ifndef UAVJAM_MAX_NFZ
#define UAVJAM_MAX_NFZ 4
#endif
/** Node slots in the observation (nearest active nodes first). */
#ifndef UAVJAM_FEAT_NODES
#define UAVJAM_FEAT_NODES 10
#endif
/** Neighbour slots in the observation (nearest sensed UAVs first). */
#ifndef UAVJAM_FEAT_NEIGHBOURS
#define UAVJAM_FEAT_NEIGHBOURS 4
#endif
/** No-fly-zone slots in the observation (nearest first). */
#ifndef UAVJAM_FEAT_NFZ
#define UAVJAM_FEAT_NFZ 4
#endif
/** Length of the jammer history (paper Section VI-C-3: tau = 5). */
#ifndef UAVJAM_TAU
#define UAVJAM_TAU 5
#endif
/** Maximum number of speed levels in the action set. */
#ifndef UAVJAM_MAX_SPEEDS
#define UAVJAM_MAX_SPEEDS 8
#endif
/** Maximum number of headings per speed in the action set. */
#ifndef UAVJAM_MAX_HEADINGS
#define UAVJAM_MAX_HEADINGS 16
#endif
/** Maximum width of any policy layer (sizes the context's scratch). */
#ifndef UAVJAM_MAX_WIDTH
#define UAVJAM_MAX_WIDTH 256
#endif
/** Maximum number of hidden layers of a policy. */
#ifndef UAVJAM_MAX_LAYERS
#define UAVJAM_MAX_LAYERS 6
#endif

#if UAVJAM_MAX_NODES < 1 || UAVJAM_MAX_NODES > 256
#error "UAVJAM_MAX_NODES must be in [1, 256]"
#endif
#if UAVJAM_MAX_NEIGHBOURS < 0 || UAVJAM_MAX_NEIGHBOURS > 64
#error "UAVJAM_MAX_NEIGHBOURS must be in [0, 64]"
#endif
#if UAVJAM_MAX_NFZ < 0 || UAVJAM_MAX_NFZ > 16
#error "UAVJAM_MAX_NFZ must be in [0, 16]"
#endif
#if UAVJAM_FEAT_NODES < 1 || UAVJAM_FEAT_NODES > UAVJAM_MAX_NODES
#error "UAVJAM_FEAT_NODES must be in [1, UAVJAM_MAX_NODES]"
#endif
#if UAVJAM_FEAT_NEIGHBOURS < 0 || UAVJAM_FEAT_NEIGHBOURS > 16
#error "UAVJAM_FEAT_NEIGHBOURS must be in [0, 16]"
#endif
#if UAVJAM_FEAT_NFZ < 0 || UAVJAM_FEAT_NFZ > UAVJAM_MAX_NFZ
#error "UAVJAM_FEAT_NFZ must be in [0, UAVJAM_MAX_NFZ]"
#endif
#if UAVJAM_TAU < 1 || UAVJAM_TAU > 32
#error "UAVJAM_TAU must be in [1, 32]"
#endif
#if UAVJAM_MAX_SPEEDS < 1 || UAVJAM_MAX_SPEEDS > 32
#error "UAVJAM_MAX_SPEEDS must be in [1, 32]"
#endif
#if UAVJAM_MAX_HEADINGS < 1 || UAVJAM_MAX_HEADINGS > 64
#error "UAVJAM_MAX_HEADINGS must be in [1, 64]"
#endif
#if UAVJAM_MAX_WIDTH < 8 || UAVJAM_MAX_WIDTH > 4096
#error "UAVJAM_MAX_WIDTH must be in [8, 4096]"
#endif
#if UAVJAM_MAX_LAYERS < 1 || UAVJAM_MAX_LAYERS > 16
#error "UAVJAM_MAX_LAYERS must be in [1, 16]"
#endif

/* Input domain of the reports (uavjam_observe refuses outside it with UAVJAM_EINVAL). */
/** Positions beyond this magnitude per axis (m) are refused. */
#define UAVJAM_MAX_ABS_POS_M 1e6f
/** Velocities beyond this magnitude per axis (m/s) are refused. */
#define UAVJAM_MAX_ABS_VEL_MPS 1e4f
/** Headings beyond this magnitude (rad) are refused. */
#define UAVJAM_MAX_ABS_HEADING_RAD 1e4f
/** Report times t_s outside [0, UAVJAM_MAX_T_S] (s since mission start) are refused. */
#define UAVJAM_MAX_T_S 1e7f
/** Received powers rsrp_w and in_w above this (W) are refused. */
#define UAVJAM_MAX_POWER_W 1e3f
/** Received data rx_data above this (bit/Hz in one report) is refused. */
#define UAVJAM_MAX_RX_DATA 1e9f

/* Mission domain (uavjam_init refuses outside it with UAVJAM_EINVAL and names the field).
 * Together with the report domain no accepted input can make a feature NaN or Inf. */
/** arrival_radius_m in (0, UAVJAM_MAX_ARRIVAL_RADIUS_M] (m). */
#define UAVJAM_MAX_ARRIVAL_RADIUS_M 1e4f
/** deadline_s in [dt_s, UAVJAM_MAX_DEADLINE_S] (s). */
#define UAVJAM_MAX_DEADLINE_S 1e6f
/** dt_s in [UAVJAM_MIN_DT_S, UAVJAM_MAX_DT_S] (s). */
#define UAVJAM_MIN_DT_S 1e-3f
#define UAVJAM_MAX_DT_S 3600.0f
/** vmax_mps in [UAVJAM_MIN_VMAX_MPS, UAVJAM_MAX_VMAX_MPS] (m/s). */
#define UAVJAM_MIN_VMAX_MPS 1e-2f
#define UAVJAM_MAX_VMAX_MPS 1e3f
/** sinr_threshold (linear) in [UAVJAM_MIN_SINR_THRESHOLD, UAVJAM_MAX_SINR_THRESHOLD]. */
#define UAVJAM_MIN_SINR_THRESHOLD 1e-6f
#define UAVJAM_MAX_SINR_THRESHOLD 1e6f
/** radius_m in [0, UAVJAM_MAX_RADIUS_M] (m). */
#define UAVJAM_MAX_RADIUS_M 1e3f
/** sensing_radius_m in (0, UAVJAM_MAX_SENSING_RADIUS_M] (m). */
#define UAVJAM_MAX_SENSING_RADIUS_M 1e5f
/** node_data in [0, UAVJAM_MAX_NODE_DATA] (bit/Hz). */
#define UAVJAM_MAX_NODE_DATA 1e9f

/* Rate contract of uavjam_step (uavjam.h). */
/** The policy decides at the first step at least dt_s * (1 - UAVJAM_RATE_TOL) after the last decision. */
#define UAVJAM_RATE_TOL 0.01f
/** A report more than this many dt_s after the previous one is flagged as a time jump. */
#define UAVJAM_TIME_JUMP_STEPS 3.0f

/** Maximum number of actions: hover plus speeds x headings. */
#define UAVJAM_MAX_ACTIONS (1 + UAVJAM_MAX_SPEEDS * UAVJAM_MAX_HEADINGS)

/** Returned when no node is scheduled (all silent) or no node was received. */
#define UAVJAM_NO_NODE (-1)

/* Error codes: every function returns UAVJAM_OK (0) or one of these. */
#define UAVJAM_OK 0
#define UAVJAM_EINVAL (-1)     /**< NULL pointer or parameter outside its domain */
#define UAVJAM_ENONFINITE (-2) /**< NaN or Inf in an input */
#define UAVJAM_ERANGE (-3)     /**< count or index out of range */
#define UAVJAM_ETIME (-4)      /**< time went backwards */
#define UAVJAM_EMODEL (-5)     /**< model magic, version or kind not supported */
#define UAVJAM_ELAYOUT (-6)    /**< model feature-layout hash differs from the context's */
#define UAVJAM_ESHAPE (-7)     /**< model shapes inconsistent or too large */
#define UAVJAM_ESTATE (-8)     /**< context not initialised, or call out of order */
#define UAVJAM_ESCRATCH (-9)   /**< caller scratch buffer too small */
#define UAVJAM_EABI (-10)      /**< caller compiled with other limits or another version (ABI fingerprint) */
#define UAVJAM_EENVELOPE (-11) /**< mission outside the operating envelope of the policy */
#define UAVJAM_EBLOB (-12)     /**< policy blob malformed: magic, version, length, CRC, offsets, strings */

/* ABI fingerprint: FNV-1a style mix of the version and of every limit that changes a public
 * struct or the feature layout. uavjam_init (a macro in uavjam.h) passes the caller's value and
 * sizeof(uavjam_ctx_t); the library refuses a caller whose values differ from its own (UAVJAM_EABI). */
#define UAVJAM_ABI_MIX(h, v) ((uint32_t)(((uint32_t)(h) ^ (uint32_t)(v)) * 16777619u))
#define UAVJAM_ABI_HASH                                                                              \
  UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(           \
  UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(UAVJAM_ABI_MIX(           \
  UAVJAM_ABI_MIX(2166136261u, UAVJAM_VERSION_MAJOR), UAVJAM_VERSION_MINOR), UAVJAM_MAX_NODES),       \
  UAVJAM_MAX_NEIGHBOURS), UAVJAM_MAX_NFZ), UAVJAM_FEAT_NODES), UAVJAM_FEAT_NEIGHBOURS),              \
  UAVJAM_FEAT_NFZ), UAVJAM_TAU), UAVJAM_MAX_SPEEDS), UAVJAM_MAX_HEADINGS), UAVJAM_MAX_WIDTH),        \
  UAVJAM_MAX_LAYERS)

/* Field identifiers of the error detail (uavjam_cmd_t.detail, uavjam_mission_check,
 * uavjam_reports_check): which input a refusal is about. uavjam_field_name() names them. */
#define UAVJAM_FIELD_NONE 0u
#define UAVJAM_FIELD_ABI 1u                 /**< ABI fingerprint or context size */
#define UAVJAM_FIELD_MISSION 2u             /**< the mission pointer */
#define UAVJAM_FIELD_N_NODES 3u
#define UAVJAM_FIELD_NODE_POS 4u
#define UAVJAM_FIELD_NODE_DATA 5u
#define UAVJAM_FIELD_DEST 6u
#define UAVJAM_FIELD_ARRIVAL_RADIUS 7u
#define UAVJAM_FIELD_DEADLINE 8u
#define UAVJAM_FIELD_SINR_THRESHOLD 9u
#define UAVJAM_FIELD_DT 10u
#define UAVJAM_FIELD_VMAX 11u
#define UAVJAM_FIELD_MAX_TURN 12u
#define UAVJAM_FIELD_ACTIONS 13u            /**< n_speeds, n_headings */
#define UAVJAM_FIELD_RADIUS 14u
#define UAVJAM_FIELD_SENSING_RADIUS 15u
#define UAVJAM_FIELD_NFZ 16u                /**< n_nfz or a zone */
#define UAVJAM_FIELD_LAYOUT 17u
#define UAVJAM_FIELD_MODEL 18u              /**< the model (uavjam_model_check) */
#define UAVJAM_FIELD_ENVELOPE_MODE 19u
#define UAVJAM_FIELD_SENSOR 20u             /**< the sensor report pointer */
#define UAVJAM_FIELD_T 21u                  /**< sensor t_s */
#define UAVJAM_FIELD_POS 22u                /**< sensor pos_m */
#define UAVJAM_FIELD_VEL 23u                /**< sensor vel_mps */
#define UAVJAM_FIELD_HEADING 24u            /**< sensor heading_rad */
#define UAVJAM_FIELD_NEIGHBOURS 25u         /**< n_neighbours or a neighbour */
#define UAVJAM_FIELD_JAMMER 26u             /**< jammer_pos_m, jammer_vel_mps */
#define UAVJAM_FIELD_RADIO 27u              /**< the radio report pointer */
#define UAVJAM_FIELD_RADIO_N_NODES 28u
#define UAVJAM_FIELD_RSRP 29u
#define UAVJAM_FIELD_IN 30u                 /**< radio in_w */
#define UAVJAM_FIELD_RX 31u                 /**< radio rx_node, rx_data */
#define UAVJAM_FIELD_CONTEXT 32u            /**< context not initialised or no observation */
#define UAVJAM_FIELD_ACTION 33u             /**< action index */
#define UAVJAM_FIELD_COUNT 34u

/**
 * @brief Short static description of an error code.
 * @param err a value returned by any libuavjam function.
 * @return a NUL-terminated constant string; "unknown error" for other values.
 */
const char *uavjam_strerror(int err);

/**
 * @brief Name of an error-detail field (UAVJAM_FIELD_*), e.g. "mission.deadline_s".
 * @return a NUL-terminated constant string; "unknown field" for other values.
 */
const char *uavjam_field_name(uint32_t field);

/**
 * @brief Version of the library as built: UAVJAM_VERSION_NUMBER of its own headers.
 * A caller compares it with its UAVJAM_VERSION_NUMBER (the headers it was compiled with).
 */
uint32_t uavjam_version(void);

/** @brief "MAJOR.MINOR.PATCH" of the library as built. */
const char *uavjam_version_string(void);

/** @brief The library's own ABI fingerprint (UAVJAM_ABI_HASH of its build). */
uint32_t uavjam_abi_hash(void);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_CONFIG_H */
