// The scenario through the world's C ABI (capi.h uj_scenario_load): every field of the file as the
// loader validated it, and refusals that name the field and leave the output untouched.
//
// Reads firmware_sim/world/scenario_default.json (run from the repo root) and writes edited copies
// to /tmp.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "capi.h"
#include "cmocka_cxx.hpp"
#include "scenario.hpp"

static const char* kScenario = "firmware_sim/world/scenario_default.json";

// A copy of the default scenario with one edit, written to /tmp; returns its path.
template <typename F>
static std::string edited(const std::string& tag, F&& edit) {
  std::ifstream f(kScenario);
  nlohmann::json j = nlohmann::json::parse(f);
  edit(j);
  const std::string path = "/tmp/test_scenario_capi_" + std::to_string(static_cast<long>(getpid())) + "_" + tag + ".json";
  std::ofstream(path) << j.dump(2);
  return path;
}

static bool rect_is(const uj_rect_t& r, double x0, double y0, double x1, double y1) {
  return r.min_m[0] == x0 && r.min_m[1] == y0 && r.max_m[0] == x1 && r.max_m[1] == y1;
}

static void test_default_fields() {
  uj_scenario_t s;
  CHECK(uj_scenario_size() == sizeof(uj_scenario_t), "size %u", uj_scenario_size());
  const int rc = uj_scenario_load(kScenario, &s);
  CHECK(rc == 0, "rc %d: %s", rc, uj_world_last_error());
  if (rc != 0) return;
  CHECK(std::strcmp(s.name, "default") == 0 && s.version == 2, "name %s version %d", s.name, s.version);
  CHECK(rect_is(s.area_m, -50, -50, 50, 50) && s.area_outside_is_no_fly == 1, "area");
  CHECK(s.n_no_fly_zones == 2 && rect_is(s.no_fly_zones_m[0], -35, 10, -20, 25) &&
            rect_is(s.no_fly_zones_m[1], 15, -30, 30, -15),
        "no-fly zones");
  CHECK(rect_is(s.no_fly_zones_m[2], 0, 0, 0, 0), "unused list entries are zero");
  CHECK(s.noise_w == 1e-6 && s.node_power_w == 0.01 && s.uav_altitude_m == 50.0, "channel: the file's doubles");
  CHECK(s.sinr_threshold == 3.5 && s.sinr_threshold_train_hst == 3.9, "thresholds");
  CHECK(s.nodes_count_min == 5 && s.nodes_count_max == 10 && rect_is(s.nodes_area_m, -30, -30, 30, 30), "nodes");
  CHECK(s.dt_s == 1.0 && s.channel_substeps == 10 && s.deadline_s == 200.0 && s.horizon_factor == 1.5, "time (v2: 200 s)");
  CHECK(s.uav_n_speeds == 4 && s.uav_n_headings == 9 && rect_is(s.uav_goal_area_m, 40, 40, 50, 50), "typical UAV");
  CHECK(s.other_count == 2 && s.other_orca_time_horizon_s == 5.0, "other UAVs");
  CHECK(s.n_jam_ground_positions_test == 5 && s.jam_ground_positions_test_m[3][0] == -20.0 &&
            s.jam_ground_positions_test_m[3][1] == -10.0,
        "test jammer positions");
  CHECK(s.n_jam_periodic == 2 && s.jam_periodic_power_w[0] == 0.0004 && s.jam_periodic_on_s_per_min[0] == 50.0 &&
            s.jam_periodic_power_w[1] == 0.0005 && s.jam_periodic_on_s_per_min[1] == 40.0,
        "periodic jammers");
  CHECK(s.vj_power_w == 0.00033333333 && s.jam_ground_continuous_power_w == 0.00033333333, "jammer powers");
  CHECK(s.n_jam_uav_powers == 2 && s.jam_uav_powers_w[1] == 0.0001 && s.jam_uav_altitude_m == 30.0, "UAV jammer");
  CHECK(s.alpha2_collision == 30.0 && s.alpha3_nfz == 20.0 && s.goal_on_time_only == 0, "reward (v2: goal paid on arrival)");
  CHECK(s.uj_radius_m == 1.5 && s.uj_sensing_radius_m == 25.0 && s.uj_max_turn_deg == 60.0 && s.uj_n_speeds == 4 &&
            s.uj_n_headings == 9 && s.uj_tau == 5,
        "UAV jammer agent");
  CHECK(rect_is(s.uj_start_area_m, -50, 40, -40, 50) && rect_is(s.uj_goal_area_m, 40, 40, 50, 50) &&
            s.uj_arrival_radius_m == 2.5 && s.uj_deadline_s == 150.0 && s.uj_sinr_floor == 0.5,
        "UAV jammer areas, deadline, floor");
  CHECK(s.uj_alpha1_sinr == 5.0 && s.uj_alpha_closing_per_m == 1.0 && s.uj_alpha2_collision == 30.0 &&
            s.uj_collision_buffer_m == 3.0 && s.uj_alpha3_nfz == 20.0 && s.uj_alpha4_time == 0.5 &&
            s.uj_alpha5_goal == 20.0,
        "UAV jammer reward");
}

// Version 1 stays loadable byte for byte: the 100 s policies were trained in it.
static void test_v1_file() {
  uj_scenario_t s;
  CHECK(uj_scenario_load("firmware_sim/world/scenario_v1_d100.json", &s) == 0, "%s", uj_world_last_error());
  CHECK(s.version == 1 && s.deadline_s == 100.0 && s.goal_on_time_only == 1, "version %d, deadline %g, goal rule %d",
        s.version, s.deadline_s, s.goal_on_time_only);
}

static void test_agrees_with_the_world() {
  uj_scenario_t s;
  uj_config_t cfg;
  const uj::Scenario w = uj::load_scenario(kScenario);
  CHECK(uj_scenario_load(kScenario, &s) == 0 && uj_config_default(kScenario, &cfg) == 0, "%s", uj_world_last_error());
  CHECK(s.fnv1a32 == w.hash, "hash %08x vs %08x", s.fnv1a32, w.hash);
  // the world uses each number rounded to float
  CHECK(static_cast<float>(s.noise_w) == w.noise_w && static_cast<float>(s.node_power_w) == w.node_power_w, "channel");
  CHECK(static_cast<float>(s.vj_power_w) == w.vj_power_w && static_cast<float>(s.alpha1_data) == w.a1_data, "vj, alpha1");
  CHECK(static_cast<float>(s.deadline_s) == cfg.deadline_s && static_cast<float>(s.sinr_threshold) == cfg.sinr_threshold,
        "uj_config_default");
  CHECK(static_cast<float>(s.collision_tolerance_m) == w.collision_tolerance_m, "tolerance");
  CHECK(static_cast<float>(s.jam_periodic_power_w[1]) == w.jam_periodic[1].power_w, "periodic");
}

// rc -1, the message names the field, *out untouched.
static void refused(const std::string& path, const char* field) {
  uj_scenario_t s;
  std::memset(&s, 0x5a, sizeof s);
  uj_scenario_t before;
  std::memcpy(&before, &s, sizeof s);
  const int rc = uj_scenario_load(path.c_str(), &s);
  const std::string err = uj_world_last_error();
  CHECK(rc == -1, "%s: rc %d", field, rc);
  CHECK(err.find(field) != std::string::npos && err.find(path) != std::string::npos, "%s: message '%s'", field,
        err.c_str());
  CHECK(std::memcmp(&s, &before, sizeof s) == 0, "%s: output changed", field);
  std::remove(path.c_str());
}

static void test_refusals_name_the_field() {
  using nlohmann::json;
  refused(edited("noise", [](json& j) { j["channel"].erase("noise_w"); }), "'channel.noise_w'");
  refused(edited("periodic", [](json& j) { j["jammers"]["periodic"][1].erase("power_w"); }),
          "'jammers.periodic[1].power_w'");
  refused(edited("onsec", [](json& j) { j["jammers"]["periodic"][0]["on_s_per_min"] = 61.0; }),
          "'jammers.periodic[0].on_s_per_min'");
  refused(edited("pos", [](json& j) { j["jammers"]["ground_positions_test_m"][2][0] = 70.0; }),
          "'jammers.ground_positions_test_m[2]'");
  refused(edited("list", [](json& j) { j["jammers"]["uav_jammer_powers_w"] = json::array({1e-4, 1e-4, 1e-4, 1e-4,
                                                                                             1e-4, 1e-4, 1e-4, 1e-4,
                                                                                             1e-4}); }),
          "'jammers.uav_jammer_powers_w' has 9 entries");
  refused(edited("name", [](json& j) { j["scenario"] = std::string(64, 'x'); }), "'scenario'");
  refused(edited("tau", [](json& j) { j["uav_jammer"]["tau"] = 6; }), "'uav_jammer.tau' = 6 outside [5, 5]");
  refused(edited("jdeadline", [](json& j) { j["uav_jammer"].erase("deadline_s"); }), "'uav_jammer.deadline_s'");
  refused(edited("jfloor", [](json& j) { j["uav_jammer"]["reward"].erase("alpha1_sinr"); }),
          "'uav_jammer.reward.alpha1_sinr'");
  refused("/tmp/test_scenario_capi_no_such_file.json", "cannot open");
  uj_scenario_t s;
  CHECK(uj_scenario_load(nullptr, &s) == -1 && uj_scenario_load(kScenario, nullptr) == -1, "NULL arguments");
}

int main() {
  const struct CMUnitTest tests[] = {
      WT_TEST("uj_scenario_load: every field of the default scenario", test_default_fields),
      WT_TEST("uj_scenario_load: version 1 (100 s, goal on time only) still loads", test_v1_file),
      WT_TEST("uj_scenario_load agrees with the world's loader and uj_config_default", test_agrees_with_the_world),
      WT_TEST("uj_scenario_load refuses a broken file naming the field, output untouched", test_refusals_name_the_field),
  };
  return cmocka_run_group_tests_name("world scenario ABI", tests, nullptr, nullptr);
}
