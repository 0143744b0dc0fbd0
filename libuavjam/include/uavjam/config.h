/**
 * @file config.h
 * @brief Compile-time limits, error codes and version of libuavjam.
 *
 * Every limit is a macro that the integrator may override on the compiler
 * command line (e.g. -DUAVJAM_MAX_NODES=16). Each is range-checked here with
 * #error so that a bad value fails the build, not the flight.
 *
 * The feature layout (features.h) depends on UAVJAM_FEAT_* and UAVJAM_TAU: a
 * policy trained for one layout carries its hash and is refused by a build whose
 * layout differs.
 */
#ifndef UAVJAM_CONFIG_H
#define UAVJAM_CONFIG_H

#include <stdint.h>

#define UAVJAM_VERSION_MAJOR 0
#define UAVJAM_VERSION_MINOR 1
#define UAVJAM_VERSION_PATCH 0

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

/** Input domain: positions beyond this magnitude (m) are refused with UAVJAM_EINVAL. */
#define UAVJAM_MAX_ABS_POS_M 1e6f
/** Input domain: velocities beyond this magnitude per axis (m/s) are refused. */
#define UAVJAM_MAX_ABS_VEL_MPS 1e4f
/** Input domain: headings beyond this magnitude (rad) are refused. */
#define UAVJAM_MAX_ABS_HEADING_RAD 1e4f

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

/**
 * @brief Short static description of an error code.
 * @param err a value returned by any libuavjam function.
 * @return a NUL-terminated constant string; "unknown error" for other values.
 */
const char *uavjam_strerror(int err);

#endif /* UAVJAM_CONFIG_H */
