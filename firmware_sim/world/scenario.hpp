// Scenario parameters (one versioned JSON file, read by C++ and Python).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace uj {

struct Rect {
  std::array<float, 2> min, max;
};

struct Scenario {
  std::string name;
  int version = 0;
  uint32_t hash = 0;  // FNV-1a 32 of the file bytes
  Rect area;
  bool area_outside_is_no_fly = true;  // leaving the area counts as a no-fly-zone entry
  float collision_tolerance_m = 1e-3f;
  bool goal_reward_on_time_only = true;  // alpha5 is paid only for an arrival by the deadline  // a pass closer than r_V + r_j - tolerance is a collision
  std::vector<Rect> nfz;
  // channel
  float altitude_m, path_loss_exp, noise_w, node_power_w, sinr_threshold, sinr_threshold_hst;
  // nodes
  int nodes_min, nodes_max;
  Rect node_area;
  float node_min_sep_m, data_per_node;
  // time
  float dt_s;
  int substeps;
  float deadline_s, horizon_factor;
  // typical UAV
  float radius_m, vmax_mps, max_turn_deg, sensing_radius_m, arrival_radius_m;
  int n_speeds, n_headings;
  Rect start_area, goal_area;
  // other UAVs
  int n_other;
  float other_radius_m, other_vmax_mps, orca_time_horizon_s, orca_neighbour_dist_m, other_goal_reached_m;
  // jammers
  float jam_continuous_power_w, jam_uav_altitude_m, jam_uav_vmax_mps;
  float vj_power_w;
  std::array<float, 2> vj_pos_m;
  // reward
  float a1_data, a2_collision, collision_buffer_m, a3_nfz, a4_time, a5_goal, a6_step, a7_jammer,
      jammer_buffer_m;
};

// Loads and validates a scenario; throws std::runtime_error naming the file and field.
Scenario load_scenario(const std::string& path);

}  // namespace uj
