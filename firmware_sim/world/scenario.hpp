// Scenario parameters (one versioned JSON file). This loader is the only reader: Python gets the
// validated fields through the world's C ABI (capi.h uj_scenario_load).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace uj {

struct Rect {
  std::array<float, 2> min, max;
};

struct PeriodicJammer {
  float power_w, on_s_per_min;  // on during on_s_per_min of every 60 s
};

// Limits of the scenario's lists (the C ABI's fixed arrays, capi.h UJ_SCENARIO_MAX_*).
constexpr size_t kMaxNfz = 4;            // UAVJAM_MAX_NFZ
constexpr size_t kMaxJammerList = 8;     // test positions, periodic jammers, UAV jammer powers
constexpr size_t kMaxNameLen = 63;       // scenario name, without the terminating NUL

struct Scenario {
  std::string name;
  int version = 0;
  uint32_t hash = 0;  // FNV-1a 32 of the file bytes
  Rect area;
  bool area_outside_is_no_fly = true;  // leaving the area counts as a no-fly-zone entry
  float collision_tolerance_m = 1e-3f;  // a pass closer than r_V + r_j - tolerance is a collision
  bool goal_reward_on_time_only = true;  // alpha5 is paid only for an arrival by the deadline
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
  // jammers of the test worlds (the episode's jammer is chosen by uj_config_t, not here)
  std::vector<std::array<float, 2>> jam_test_pos_m;  // ground jammer positions of the tables
  std::vector<PeriodicJammer> jam_periodic;          // periodic ground jammers of the tables
  std::vector<float> jam_uav_powers_w;               // UAV jammer powers of the tables
  // the intelligent UAV jammer (uav_jammer.*; its altitude, powers and top speed are the jam_uav_* above)
  struct UavJammer {
    float radius_m, sensing_radius_m, max_turn_deg, arrival_radius_m, deadline_s, sinr_floor;
    int n_speeds, n_headings, tau;  // tau == UAVJAM_TAU (the loader refuses any other value)
    Rect start_area, goal_area;
    // reward (paper Section IV-C): alpha1 / S^V above the floor, closing per metre, collision (buffer),
    // no-fly zone or area, time, goal
    float a1_sinr, a_closing_per_m, a2_collision, collision_buffer_m, a3_nfz, a4_time, a5_goal;
  } uj;
  bool has_uj = false;  // the file has a uav_jammer block (version 1 files do not: no jammer agent then)
  // reward
  float a1_data, a2_collision, collision_buffer_m, a3_nfz, a4_time, a5_goal, a6_step, a7_jammer,
      jammer_buffer_m;
  // Every number of the file as parsed (double), by field name ("channel.noise_w", "area_m.min[0]",
  // "jammers.periodic[1].power_w"); the float fields above are these rounded to float.
  std::map<std::string, double> numbers;
};

// Loads and validates a scenario; throws std::runtime_error naming the file and field.
Scenario load_scenario(const std::string& path);

}  // namespace uj
