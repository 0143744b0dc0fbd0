/**
 * @file features.h
 * @brief State parameterisation (paper Section V) in the UAV-centric frame.
 *
 * Frame: origin at the UAV, x-axis towards the destination (the world x-axis
 * if the UAV is within 1 mm of it). A world vector v maps to
 * (v . u, -v_x u_y + v_y u_x) where u is the unit vector to the destination.
 * Bearings are unit vectors (no angles, no trigonometry). Every feature is
 * clipped to the range given below. Absent slots are all zero, including their
 * presence flag.
 *
 * Layout `base` (UAVJAM_LAYOUT_BASE; no-defence, VJ and HST policies; the
 * jammer is never seen and there is no interference feature):
 *   own block, UAVJAM_FEAT_OWN = 11 values at offset UAVJAM_FEAT_OFF_OWN:
 *     0 d_goal / POS_NORM [0, 4]        1,2 velocity in frame / vmax [-2, 2]
 *     3,4 heading unit in frame         5,6 destination direction u in world frame
 *     7,8 own world position / AREA_NORM [-4, 4]
 *     9 radius / RADIUS_NORM [0, 4]     10 vmax / SPEED_NORM [0, 4]
 *   no-fly zones, UAVJAM_FEAT_NFZ slots x 5, nearest first:
 *     present, nearest point of the rectangle relative to the UAV in frame
 *     (x, y) / SENSE_NORM [-4, 4], distance / SENSE_NORM [0, 4], inside (0/1)
 *   neighbours, UAVJAM_FEAT_NEIGHBOURS slots x 9, nearest first:
 *     present, relative position in frame / SENSE_NORM [-4, 4], their velocity
 *     in frame / vmax [-4, 4], distance / SENSE_NORM [0, 4], bearing unit in
 *     frame (2), radius / RADIUS_NORM [0, 4]
 *   active nodes, UAVJAM_FEAT_NODES slots x 8, nearest first (silent nodes
 *   are left out): present, relative position in frame / POS_NORM [-2, 2],
 *   distance / POS_NORM [0, 2], bearing unit in frame (2),
 *   remaining data / DATA_NORM [0, 4], log2(rsrp / RSRP_REF) / RSRP_LOG2_NORM [-4, 4]
 *   time block, 2 values: (deadline - elapsed) / deadline [-1, 1] (negative
 *   after the deadline), and the slack (time left - d_goal / vmax) / deadline [-1, 1]
 * Layout `ijdef` (UAVJAM_LAYOUT_IJDEF): `base` followed by the jammer block,
 *   UAVJAM_TAU rows x 5, newest first: present, relative position in frame /
 *   POS_NORM [-2, 2], distance / POS_NORM [0, 2], observed (1) or estimated by
 *   the velocity filter (0).
 *
 * Layout `jammer` (UAVJAM_LAYOUT_JAMMER; the intelligent UAV jammer, paper
 * Section IV-C) is built by uavjam_jammer_features_build from a
 * uavjam_jfeat_in_t (uavjam_features_build refuses it with UAVJAM_EINVAL). Frame:
 * jammer-centric, origin at the jammer, x-axis towards the jammer's destination
 * (as above). Blocks:
 *   own block, 11 values at UAVJAM_FEAT_OFF_OWN: as in `base`, of the jammer
 *     (its distance to its destination, velocity and heading in frame / its
 *     vmax, destination direction, world position, radius, vmax).
 *   no-fly zones, UAVJAM_FEAT_NFZ slots x 5 at UAVJAM_FEAT_OFF_NFZ: as in `base`.
 *   neighbours, UAVJAM_FEAT_NEIGHBOURS slots x 9 at UAVJAM_FEAT_OFF_NB: the UAVs
 *     sensed at the jammer's height, as in `base` (velocities / the jammer's vmax).
 *   typical UAV, UAVJAM_TAU rows x 7 at UAVJAM_FEAT_OFF_JUAV, newest first (row 0
 *     is the current step): present, position relative to the jammer in frame /
 *     POS_NORM [-2, 2] (2), distance / POS_NORM [0, 2], velocity in frame / the
 *     jammer's vmax [-4, 4] (2), height difference |H_V - H_J| / POS_NORM [0, 4].
 *     Every row is in the current frame (the history is not re-based per row).
 *   active nodes, UAVJAM_FEAT_NODES slots x 6 at UAVJAM_FEAT_OFF_JNODES, nearest
 *     to the typical UAV's newest position first (ties: lower index; silent nodes
 *     left out; with no typical-UAV row, nearest to the jammer): present,
 *     position relative to the jammer in frame / POS_NORM [-2, 2] (2), distance
 *     from the typical UAV / POS_NORM [0, 2], bearing from the typical UAV, unit
 *     vector in frame (2) (from the jammer when there is no typical-UAV row).
 *   time block, 2 values at UAVJAM_FEAT_OFF_JTIME: as in `base`, with the
 *     jammer's deadline, elapsed time, distance to its destination and vmax.
 *
 * The layout hash is FNV-1a (32 bit) of a descriptor string that names the
 * layout, every block size and every normalisation constant, so any change in
 * the layout changes the hash.
 */
#ifndef UAVJAM_FEATURES_H
#define UAVJAM_FEATURES_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UAVJAM_LAYOUT_BASE 0u
#define UAVJAM_LAYOUT_IJDEF 1u
#define UAVJAM_LAYOUT_JAMMER 2u

/* Normalisation constants (part of the layout hash). */
#define UAVJAM_FEAT_POS_NORM_M 100.0f
#define UAVJAM_FEAT_AREA_NORM_M 50.0f
#define UAVJAM_FEAT_SENSE_NORM_M 25.0f
#define UAVJAM_FEAT_RADIUS_NORM_M 5.0f
#define UAVJAM_FEAT_SPEED_NORM_MPS 5.0f
#define UAVJAM_FEAT_DATA_NORM 10.0f
#define UAVJAM_FEAT_RSRP_REF_W 1e-6f
#define UAVJAM_FEAT_RSRP_LOG2_NORM 8.0f

/* Block sizes and offsets. */
#define UAVJAM_FEAT_OWN 11
#define UAVJAM_FEAT_NFZ_W 5
#define UAVJAM_FEAT_NB_W 9
#define UAVJAM_FEAT_NODE_W 8
#define UAVJAM_FEAT_TIME 2
#define UAVJAM_FEAT_JAM_W 5
#define UAVJAM_FEAT_OFF_OWN 0
#define UAVJAM_FEAT_OFF_NFZ (UAVJAM_FEAT_OFF_OWN + UAVJAM_FEAT_OWN)
#define UAVJAM_FEAT_OFF_NB (UAVJAM_FEAT_OFF_NFZ + UAVJAM_FEAT_NFZ * UAVJAM_FEAT_NFZ_W)
#define UAVJAM_FEAT_OFF_NODES (UAVJAM_FEAT_OFF_NB + UAVJAM_FEAT_NEIGHBOURS * UAVJAM_FEAT_NB_W)
#define UAVJAM_FEAT_OFF_TIME (UAVJAM_FEAT_OFF_NODES + UAVJAM_FEAT_NODES * UAVJAM_FEAT_NODE_W)
#define UAVJAM_FEAT_N_BASE (UAVJAM_FEAT_OFF_TIME + UAVJAM_FEAT_TIME)
#define UAVJAM_FEAT_OFF_JAM UAVJAM_FEAT_N_BASE
#define UAVJAM_FEAT_N_IJDEF (UAVJAM_FEAT_OFF_JAM + UAVJAM_TAU * UAVJAM_FEAT_JAM_W)
/* Layout `jammer`: own, no-fly zones and neighbours at the offsets of `base`, then these. */
#define UAVJAM_FEAT_JUAV_W 7
#define UAVJAM_FEAT_JNODE_W 6
#define UAVJAM_FEAT_OFF_JUAV UAVJAM_FEAT_OFF_NODES
#define UAVJAM_FEAT_OFF_JNODES (UAVJAM_FEAT_OFF_JUAV + UAVJAM_TAU * UAVJAM_FEAT_JUAV_W)
#define UAVJAM_FEAT_OFF_JTIME (UAVJAM_FEAT_OFF_JNODES + UAVJAM_FEAT_NODES * UAVJAM_FEAT_JNODE_W)
#define UAVJAM_FEAT_N_JAMMER (UAVJAM_FEAT_OFF_JTIME + UAVJAM_FEAT_TIME)
/** Size of the largest observation vector (of every layout). */
#define UAVJAM_OBS_MAX (UAVJAM_FEAT_N_IJDEF > UAVJAM_FEAT_N_JAMMER ? UAVJAM_FEAT_N_IJDEF : UAVJAM_FEAT_N_JAMMER)

/** Axis-aligned rectangle (a no-fly zone), world frame. */
typedef struct {
  float min_m[2];
  float max_m[2];
} uavjam_rect_t;

/** Another UAV as sensed. */
typedef struct {
  float pos_m[2];
  float vel_mps[2];
  float radius_m;
} uavjam_neighbour_t;

/**
 * Everything the feature builder reads. Pointers to arrays of the stated
 * lengths; the builder only reads them.
 */
typedef struct {
  float pos_m[2];          /**< own position */
  float vel_mps[2];        /**< own velocity */
  float heading_unit[2];   /**< own heading, unit vector */
  float dest_m[2];         /**< destination */
  float radius_m;          /**< own radius */
  float vmax_mps;          /**< own maximum speed, > 0 */
  float deadline_s;        /**< mission deadline, > 0 */
  float elapsed_s;         /**< time since mission start */
  uint32_t n_nfz;          /**< no-fly zones, 0..UAVJAM_MAX_NFZ */
  const uavjam_rect_t *nfz;
  uint32_t n_neighbours;   /**< sensed UAVs, 0..UAVJAM_MAX_NEIGHBOURS */
  const uavjam_neighbour_t *neighbours;
  uint32_t n_nodes;        /**< nodes, 0..UAVJAM_MAX_NODES */
  const float (*node_pos_m)[2];
  const float *node_remaining; /**< data left per node; <= 0 means silent */
  const float *node_rsrp_w;    /**< received power per node */
  uint32_t n_jam;          /**< jammer rows, 0..UAVJAM_TAU (ijdef only) */
  const float (*jam_pos_m)[2]; /**< newest first */
  const uint8_t *jam_observed;
} uavjam_feat_in_t;

/**
 * Everything the jammer's feature builder reads (layout `jammer`). Pointers to
 * arrays of the stated lengths; the builder only reads them.
 */
typedef struct {
  float pos_m[2];          /**< jammer position */
  float vel_mps[2];        /**< jammer velocity */
  float heading_unit[2];   /**< jammer heading, unit vector */
  float dest_m[2];         /**< jammer destination */
  float radius_m;          /**< jammer radius */
  float vmax_mps;          /**< jammer maximum speed, > 0 */
  float deadline_s;        /**< jammer deadline, > 0 */
  float elapsed_s;         /**< time since the start */
  uint32_t n_nfz;          /**< no-fly zones, 0..UAVJAM_MAX_NFZ */
  const uavjam_rect_t *nfz;
  uint32_t n_neighbours;   /**< UAVs sensed at the jammer's height, 0..UAVJAM_MAX_NEIGHBOURS */
  const uavjam_neighbour_t *neighbours;
  uint32_t n_uav;          /**< typical-UAV rows, 0..UAVJAM_TAU, newest first */
  const float (*uav_pos_m)[2];
  const float (*uav_vel_mps)[2];
  float height_diff_m;     /**< |H_V - H_J|, >= 0 */
  uint32_t n_nodes;        /**< nodes, 0..UAVJAM_MAX_NODES (eavesdropped) */
  const float (*node_pos_m)[2];
  const float *node_remaining; /**< > 0: active; <= 0: silent (only the sign is used) */
} uavjam_jfeat_in_t;

/** @brief Number of features of a layout, or 0 for an unknown layout. */
uint32_t uavjam_features_size(uint32_t layout);

/** @brief Layout hash (FNV-1a 32 of the layout descriptor), 0 for an unknown layout. */
uint32_t uavjam_features_hash(uint32_t layout);

/**
 * @brief The layout descriptor string (what the hash is computed from), or NULL.
 */
const char *uavjam_features_descriptor(uint32_t layout);

/**
 * @brief Build the observation vector.
 * @param out   receives uavjam_features_size(layout) floats.
 * @param n_out capacity of out.
 * @return the number of features written, or UAVJAM_EINVAL (NULL, unknown
 *         layout, vmax or deadline <= 0), UAVJAM_ERANGE (counts),
 *         UAVJAM_ESCRATCH (n_out too small). The input is assumed finite and
 *         inside the input domain of config.h (uavjam_observe checks both).
 */
int uavjam_features_build(const uavjam_feat_in_t *in, uint32_t layout, float *out, uint32_t n_out);

/**
 * @brief Build the jammer's observation vector (layout UAVJAM_LAYOUT_JAMMER).
 * @param out   receives UAVJAM_FEAT_N_JAMMER floats.
 * @param n_out capacity of out.
 * @return the number of features written, or UAVJAM_EINVAL (NULL, vmax or
 *         deadline <= 0, height_diff_m < 0, a counted array NULL),
 *         UAVJAM_ENONFINITE (a NaN or Inf scalar or array entry),
 *         UAVJAM_ERANGE (counts), UAVJAM_ESCRATCH (n_out too small). out is
 *         untouched on error.
 */
int uavjam_jammer_features_build(const uavjam_jfeat_in_t *in, float *out, uint32_t n_out);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_FEATURES_H */
