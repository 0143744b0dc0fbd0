/**
 * @file capi.h
 * @brief Batched C ABI of the world simulator (loaded by Python with ctypes).
 *
 * One world holds n_envs independent episodes. Episode k of seed s is fully
 * determined by (s, k) and the actions taken (counter-based RNG), whatever the
 * batch size or slot. Observations are built by libuavjam (uavjam_observe) from
 * what the aircraft senses; actions are decoded by libuavjam (uavjam_act). All
 * output arrays are caller-owned, sized n_envs x (per-env size).
 * Functions return 0 or a negative error code; uj_world_last_error gives text.
 */
#ifndef UAVJAM_WORLD_CAPI_H
#define UAVJAM_WORLD_CAPI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define UJ_JAMMER_NONE 0
#define UJ_JAMMER_CONTINUOUS 1 /* ground, fixed position, always on */
#define UJ_JAMMER_PERIODIC 2   /* ground, fixed position, on [phase, phase + on_s) of every 60 s */
#define UJ_JAMMER_UAV 3        /* flying at altitude_m, velocity from uj_world_step's jammer_vel */

/** Episode configuration, beside the scenario file. uj_config_default fills it. */
typedef struct {
  int32_t jammer_kind;        /**< UJ_JAMMER_* */
  float jammer_pos_m[2];      /**< ground jammer position (or UAV jammer start) */
  float jammer_power_w;
  float jammer_on_s;          /**< periodic: on-time per 60 s */
  float jammer_altitude_m;    /**< UAV jammer altitude */
  float sinr_threshold;       /**< threshold in force for data transfer (HST trains at 3.9) */
  int32_t vj_enabled;         /**< virtual jammer (training only): continuous, adds interference */
  int32_t vj_random_pos;      /**< 1: VJ position uniform in the area per episode */
  float vj_pos_m[2];
  float vj_power_w;
  float deadline_s;           /**< mission deadline; horizon = horizon_factor x deadline */
  uint32_t layout;            /**< UAVJAM_LAYOUT_BASE or UAVJAM_LAYOUT_IJDEF */
  int32_t jammer_reward;      /**< 1: add the jammer-distance reward term (ijdef defence) */
  /** 1: the UAV jammer is an agent (needs UJ_JAMMER_UAV): it starts and lands in the scenario's
   *  uav_jammer areas, flies the actions given to uj_world_step_jammer (its own velocity set,
   *  decoded by libuavjam) and gets its observation (layout UAVJAM_LAYOUT_JAMMER) and reward
   *  (paper Section IV-C). uj_world_step is refused while it is on. */
  int32_t jammer_agent;
  float jammer_deadline_s;    /**< the jammer agent's deadline (uj_config_default: uav_jammer.deadline_s) */
  /** 1: the typical UAV senses a UAV jammer wherever it is (the paper's assumption-1, Section V-A);
   *  0 (default): only inside its sensing radius, libuavjam's velocity filter estimates it outside
   *  (assumption-2, Section VI-C-3). */
  int32_t jammer_always_sensed;
  /** Intermittent virtual jammer (training only; needs vj_enabled). 0 (default): continuous at vj_power_w,
   *  the paper's. 1: per episode, drawn from its own random stream (every other draw of the episode is
   *  unchanged), the VJ is on during [phase, phase + on) of every 60 s, on uniform in
   *  [vj_on_min_s, vj_on_max_s] (0 <= min <= max <= 60; 60 is always on) and phase uniform in [0, 60), so
   *  that a defence also rehearses a jammer that comes and goes. Its power is vj_power_w, or with
   *  vj_equal_energy = 1 vj_power_w x 60 / on: the energy of the continuous VJ, as the paper builds its
   *  periodic jammers from the continuous one (needs vj_on_min_s > 0). */
  int32_t vj_intermittent;
  float vj_on_min_s;
  float vj_on_max_s;
  int32_t vj_equal_energy;
} uj_config_t;

/** Per-episode outcome, valid in the step where the episode ends (and kept until reset). */
typedef struct {
  uint64_t seed;
  uint64_t episode;
  float ret;              /**< undiscounted return so far */
  float t_s;              /**< elapsed time */
  float collected;        /**< data collected */
  float total;            /**< data at start */
  int32_t arrived;        /**< reached the goal (any time) */
  int32_t on_time;        /**< reached the goal by the deadline */
  int32_t n_collisions;   /**< steps with a collision */
  int32_t n_nfz;          /**< steps with a no-fly-zone entry */
  int32_t steps;
  int32_t done;           /**< 1 when the episode ended in this step */
} uj_info_t;

/** The jammer agent's episode so far (uj_world_step_jammer), valid like uj_info_t. */
typedef struct {
  float ret;              /**< undiscounted jammer return so far */
  float sinr_return;      /**< of which the SINR term (alpha1 / S^V above the floor) */
  float closing_return;   /**< of which the closing term */
  float min_dist_m;       /**< smallest horizontal distance to the typical UAV at a step's end */
  int32_t landed;         /**< reached its destination (it lands: no motion, no jamming after) */
  int32_t on_time;        /**< landed by its deadline */
  int32_t n_collisions;   /**< steps with a collision (UAVs at its height only) */
  int32_t n_nfz;          /**< steps whose path crossed a no-fly zone or tried to leave the area */
  int32_t steps;
} uj_jammer_info_t;

typedef struct uj_world uj_world_t;

/* ------------------------------------------------------------------ scenario */

#define UJ_SCENARIO_NAME_LEN 64       /* name buffer, NUL included */
#define UJ_SCENARIO_MAX_NFZ 4         /* = UAVJAM_MAX_NFZ */
#define UJ_SCENARIO_MAX_LIST 8        /* test jammer positions, periodic jammers, UAV jammer powers */

/** Axis-aligned rectangle [min_m, max_m] (x, y), min < max on both axes. */
typedef struct {
  double min_m[2];
  double max_m[2];
} uj_rect_t;

/**
 * Every field of a scenario file, as the world's validating loader (scenario.cpp) read it.
 * Field names follow the file's keys (comment: the key). Real numbers are the file's values as
 * parsed (double); the world uses each rounded to float. Lists hold n_* valid entries, the rest
 * is zero.
 */
typedef struct {
  char name[UJ_SCENARIO_NAME_LEN];    /**< scenario */
  int32_t version;                    /**< version */
  uint32_t fnv1a32;                   /**< FNV-1a 32 of the file bytes (the world's scenario hash) */
  uj_rect_t area_m;                   /**< area_m */
  int32_t area_outside_is_no_fly;     /**< area_outside_is_no_fly (0/1) */
  double collision_tolerance_m;        /**< collision_tolerance_m */
  uint32_t n_no_fly_zones;
  uj_rect_t no_fly_zones_m[UJ_SCENARIO_MAX_NFZ]; /**< no_fly_zones_m */
  /* channel.* */
  double uav_altitude_m;
  double path_loss_exponent;
  double noise_w;
  double node_power_w;
  double sinr_threshold;               /**< the test threshold */
  double sinr_threshold_train_hst;     /**< the HST defence's training threshold */
  /* nodes.* */
  int32_t nodes_count_min;
  int32_t nodes_count_max;
  uj_rect_t nodes_area_m;
  double nodes_min_separation_m;
  double nodes_data_per_node;
  /* time.* */
  double dt_s;
  int32_t channel_substeps;
  double deadline_s;                   /**< mission deadline */
  double horizon_factor;               /**< episode horizon = horizon_factor x deadline_s */
  /* typical_uav.* */
  double uav_radius_m;
  double uav_max_speed_mps;
  double uav_max_turn_deg;
  double uav_sensing_radius_m;
  int32_t uav_n_speeds;
  int32_t uav_n_headings;
  uj_rect_t uav_start_area_m;
  uj_rect_t uav_goal_area_m;
  double uav_arrival_radius_m;
  /* other_uavs.* */
  int32_t other_count;
  double other_radius_m;
  double other_max_speed_mps;
  double other_orca_time_horizon_s;
  double other_orca_neighbour_dist_m;
  double other_goal_reached_m;
  /* jammers.* */
  double jam_ground_continuous_power_w;
  uint32_t n_jam_ground_positions_test;
  double jam_ground_positions_test_m[UJ_SCENARIO_MAX_LIST][2];
  uint32_t n_jam_periodic;
  double jam_periodic_power_w[UJ_SCENARIO_MAX_LIST];     /**< periodic[i].power_w */
  double jam_periodic_on_s_per_min[UJ_SCENARIO_MAX_LIST]; /**< periodic[i].on_s_per_min */
  double vj_pos_m[2];                  /**< virtual_jammer.pos_m */
  double vj_power_w;                   /**< virtual_jammer.power_w */
  double jam_uav_altitude_m;           /**< uav_jammer_altitude_m */
  uint32_t n_jam_uav_powers;
  double jam_uav_powers_w[UJ_SCENARIO_MAX_LIST]; /**< uav_jammer_powers_w */
  double jam_uav_max_speed_mps;        /**< uav_jammer_max_speed_mps */
  /* reward.* */
  double alpha1_data;
  double alpha2_collision;
  double collision_buffer_m;
  double alpha3_nfz;
  double alpha4_time;
  double alpha5_goal;
  double alpha6_step;
  double alpha7_jammer;
  double jammer_buffer_m;
  int32_t goal_on_time_only;          /**< reward.goal_on_time_only (0/1) */
  /* uav_jammer.* (the intelligent UAV jammer; altitude, powers, top speed: jam_uav_* above). The block is
   * optional: has_uav_jammer 0 (a version 1 file) leaves the uj_* fields 0, and a world with
   * uj_config_t.jammer_agent is refused for such a scenario. */
  int32_t has_uav_jammer;
  double uj_radius_m;
  double uj_sensing_radius_m;
  double uj_max_turn_deg;
  int32_t uj_n_speeds;
  int32_t uj_n_headings;
  uj_rect_t uj_start_area_m;
  uj_rect_t uj_goal_area_m;
  double uj_arrival_radius_m;
  double uj_deadline_s;                /**< the jammer's deadline (uj_config_t.jammer_deadline_s defaults to it) */
  int32_t uj_tau;                      /**< history length, = UAVJAM_TAU */
  double uj_sinr_floor;                /**< S_b: the SINR term pays only above it */
  double uj_alpha1_sinr;               /**< uav_jammer.reward.alpha1_sinr (x 1/S^V) */
  double uj_alpha_closing_per_m;       /**< uav_jammer.reward.alpha_closing_per_m (x (d_JV(t) - d_JV(t+1))) */
  double uj_alpha2_collision;
  double uj_collision_buffer_m;
  double uj_alpha3_nfz;
  double uj_alpha4_time;
  double uj_alpha5_goal;
} uj_scenario_t;

/**
 * Load and validate the scenario file at `path` (the loader the world uses) into *out.
 * Returns 0, or -1 with *out unchanged and uj_world_last_error() naming the file and the
 * refused field (missing, wrong type, out of range, list too long).
 */
int uj_scenario_load(const char *path, uj_scenario_t *out);

/** sizeof(uj_scenario_t), for bindings to check their layout against. */
uint32_t uj_scenario_size(void);

/** Fill *cfg with the scenario's defaults (no jammer, threshold and deadline from the file). */
int uj_config_default(const char *scenario_path, uj_config_t *cfg);

/** Create a world of n_envs episodes from a scenario JSON file; NULL on error (see last_error). */
uj_world_t *uj_world_create(const char *scenario_path, const uj_config_t *cfg, uint32_t n_envs);
void uj_world_destroy(uj_world_t *w);
const char *uj_world_last_error(void);

uint32_t uj_world_obs_size(const uj_world_t *w);
uint32_t uj_world_n_actions(const uj_world_t *w);
uint32_t uj_world_n_envs(const uj_world_t *w);

/** Start episode episodes[i] of seeds[i] in slot i, for every slot with mask[i] != 0 (mask NULL: all). */
int uj_world_reset(uj_world_t *w, const uint64_t *seeds, const uint64_t *episodes,
                   const uint8_t *mask, float *obs);

/**
 * Step every slot with its action. jammer_vel (NULL unless UJ_JAMMER_UAV) gives the UAV
 * jammer's velocity per slot (2 floats). Writes obs (the next observation; for a slot whose
 * episode ended, the final observation), reward, terminated (arrival), truncated (horizon)
 * and info. A slot whose episode ended must be reset before it is stepped again. The call is
 * all or nothing: if any slot is not live or any action is out of range, no slot is stepped.
 */
int uj_world_step(uj_world_t *w, const int32_t *actions, const float *jammer_vel, float *obs,
                  float *reward, uint8_t *terminated, uint8_t *truncated, uj_info_t *info);

/**
 * Size of the jammer agent's observation (UAVJAM_FEAT_N_JAMMER) and its number of actions
 * (1 + uav_jammer.n_speeds x n_headings); 0 for a world without a jammer agent.
 */
uint32_t uj_world_jammer_obs_size(const uj_world_t *w);
uint32_t uj_world_jammer_n_actions(const uj_world_t *w);

/**
 * The jammer agent's current observation per slot (n_envs x uj_world_jammer_obs_size): after
 * uj_world_reset this is its first observation. Fails without a jammer agent.
 */
int uj_world_jammer_obs(const uj_world_t *w, float *jammer_obs);

/**
 * Step every slot with the typical UAV's action and the jammer agent's action (the world must
 * have jammer_agent set). actions NULL: the typical UAV flies its onboard decision
 * (uj_world_set_policy; refused without one). Writes what uj_world_step writes, and per slot the
 * jammer's next observation, reward, terminated (the episode ended by the typical UAV's arrival or
 * after the jammer landed), truncated (the horizon, the jammer still flying) and its info. The
 * jammer's episode is the slot's: after it lands its reward is 0 until the slot ends. Its action
 * set is libuavjam's (uavjam_actions_*) with the jammer's limits; the area is a wall for it (a
 * step that would leave it stops at the border and is penalised like a no-fly-zone entry).
 * All or nothing like uj_world_step (slots live, both actions in range).
 */
/* jammer_actions NULL: the jammer flies its onboard policy (uj_world_set_jammer_policy(_blob)). */
int uj_world_step_jammer(uj_world_t *w, const int32_t *actions, const int32_t *jammer_actions, float *obs,
                         float *reward, uint8_t *terminated, uint8_t *truncated, uj_info_t *info,
                         float *jammer_obs, float *jammer_reward, uint8_t *jammer_terminated,
                         uint8_t *jammer_truncated, uj_jammer_info_t *jammer_info);

/**
 * The jammer agent's own policy (a second model slot, beside uj_world_set_policy's): from the next
 * reset on, every jammer observation runs through libuavjam's forward pass (uavjam_policy_forward,
 * fixed point or float as the model says) and a NULL jammer_actions in uj_world_step_jammer flies
 * its decisions. uj_world_set_jammer_policy takes a committed header by name (the registry);
 * uj_world_set_jammer_policy_blob a policy blob (blob.h, e.g. a .ujpb file's bytes), which the world
 * copies and validates (uavjam_blob_load). Either fails, changing nothing, for an unknown name, a
 * malformed blob, or a model whose layout is not UAVJAM_LAYOUT_JAMMER or whose sizes do not match
 * the world (uavjam_model_check); NULL or "" (blob: NULL or len 0) goes back to outside decisions.
 */
int uj_world_set_jammer_policy(uj_world_t *w, const char *name);
int uj_world_set_jammer_policy_blob(uj_world_t *w, const void *blob, uint64_t len_bytes);

/** The jammer's onboard decision per slot from its last observation (hover after landing); fails
 *  without a jammer policy or before the reset that follows setting it. */
int uj_world_jammer_onboard_actions(const uj_world_t *w, int32_t *actions);

/** Q (of the chosen action) and V of the jammer's onboard decision per slot; either may be NULL. */
int uj_world_jammer_onboard_q(const uj_world_t *w, float *q, float *value);

/** A scripted jammer per slot (a pursuer: the action ending nearest to where the typical UAV will be,
 *  never across a no-fly zone; towards its destination once time runs short; hover after landing).
 *  For baselines and the defences' tests against jammers they were not trained on. */
int uj_world_jammer_pursuer_actions(const uj_world_t *w, int32_t *actions);

/** The scripted pilot's action per slot (nearest active node, collect, then the goal). */
int uj_world_pilot_actions(uj_world_t *w, int32_t *actions);

#define UJ_ORACLE_COLLECT_ALL 0 /* collect every node's data, late if need be, then the goal */
#define UJ_ORACLE_ON_TIME 1     /* skip nodes / cut collection so as to arrive by the deadline */

/**
 * The full-knowledge oracle planner's action per slot (firmware_sim/world/oracle.hpp; DESIGN.md
 * "Oracle planner"): it reads the world's truth (nodes, the world's ledger, jammer position, power
 * and periodic phase, the VJ, the threshold in force), plans a visiting order and collection
 * points once per episode (again cheaply when a node is done, the periodic jammer switches or
 * every 10 steps) and scores every action through the decoder each step. It plans without the
 * other UAVs (each step keeps clear of them on a constant-velocity prediction), never commands a
 * step into a no-fly zone or out of the area. The planner state is per slot and follows the
 * slot's episode (a reset is noticed by the episode's seed, index and clock); call it once per
 * step before uj_world_step. mode: UJ_ORACLE_COLLECT_ALL or UJ_ORACLE_ON_TIME.
 * Returns 0, or -1 (NULL argument, unknown mode, a slot whose episode ended) with
 * uj_world_last_error set and actions unchanged.
 */
int uj_world_oracle_actions(uj_world_t *w, int32_t mode, int32_t *actions);

/**
 * Decisions onboard (the flight path): from the next reset on, every slot's libuavjam context
 * runs uavjam_step with the committed policy `name` (libuavjam/policies/<name>.h, through the
 * policy registry), fixed point or float as the model says. NULL or "" goes back to
 * observations only. Fails (and changes nothing) for an unknown name or a model whose
 * layout or sizes do not match the world's (uavjam_model_check).
 */
int uj_world_set_policy(uj_world_t *w, const char *name);

/** The onboard decision per slot from the last observation (uj_world_set_policy must be set). */
int uj_world_onboard_actions(const uj_world_t *w, int32_t *actions);

/** The onboard Q (of the chosen action) and V per slot from the last observation; either may be NULL. */
int uj_world_onboard_q(const uj_world_t *w, float *q, float *value);

/** Policies in the registry: their count, and the name of policy i (NULL past the end). */
uint32_t uj_policy_count(void);
const char *uj_policy_name_at(uint32_t i);
/** The sha256 (hex) of the trained policy file a registry policy was exported from; NULL if unknown. */
const char *uj_policy_source_sha256(const char *name);
/** Its kind (UAVJAM_MODEL_F32 / Q8 / Q16), or 0 if unknown. */
uint32_t uj_policy_kind(const char *name);

/** Ground truth for plots: typical UAV (x, y), other UAVs (n_other x 2), jammer (x, y), per slot. */
uint32_t uj_world_n_other(const uj_world_t *w);
int uj_world_positions(const uj_world_t *w, float *uav_xy, float *other_xy, float *jammer_xy);

/** Episode layout of slot i: node positions (n x 2) and remaining data, goal; returns n_nodes. */
int uj_world_nodes(const uj_world_t *w, uint32_t slot, float *node_xy, float *remaining,
                   float *goal_xy);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_WORLD_CAPI_H */
