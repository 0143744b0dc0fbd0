#include "scenario.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "uavjam/config.h"

namespace uj {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& path;
  const json& root;
  std::map<std::string, double>& numbers;  // every number read, as parsed

  const json& at(const std::string& dotted) const {
    const json* j = &root;
    std::stringstream ss(dotted);
    std::string key;
    while (std::getline(ss, key, '.')) {
      if (!j->is_object() || !j->contains(key)) {
        throw std::runtime_error("scenario " + path + ": missing field '" + dotted + "'");
      }
      j = &(*j)[key];
    }
    return *j;
  }
  float num(const std::string& f, float lo, float hi) const { return num(at(f), f, lo, hi); }
  float num(const json& j, const std::string& f, float lo, float hi) const {
    if (!j.is_number()) throw std::runtime_error("scenario " + path + ": field '" + f + "' is not a number");
    double v = j.get<double>();
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "scenario " << path << ": field '" << f << "' = " << v << " outside [" << lo << ", " << hi << "]";
      throw std::runtime_error(m.str());
    }
    numbers[f] = v;
    return static_cast<float>(v);
  }
  int integer(const std::string& f, int lo, int hi) const {
    const json& j = at(f);
    if (!j.is_number_integer()) throw std::runtime_error("scenario " + path + ": field '" + f + "' is not an integer");
    int v = j.get<int>();
    if (v < lo || v > hi) {
      std::ostringstream m;
      m << "scenario " << path << ": field '" << f << "' = " << v << " outside [" << lo << ", " << hi << "]";
      throw std::runtime_error(m.str());
    }
    return v;
  }
  bool boolean(const std::string& f) const {
    const json& j = at(f);
    if (!j.is_boolean()) throw std::runtime_error("scenario " + path + ": field '" + f + "' is not true/false");
    return j.get<bool>();
  }
  std::array<float, 2> vec2(const json& j, const std::string& f) const {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
      throw std::runtime_error("scenario " + path + ": field '" + f + "' is not a pair of numbers");
    }
    const double x = j[0].get<double>(), y = j[1].get<double>();
    numbers[f + "[0]"] = x;
    numbers[f + "[1]"] = y;
    return {static_cast<float>(x), static_cast<float>(y)};
  }
  Rect rect(const json& j, const std::string& f) const {
    if (!j.is_object() || !j.contains("min") || !j.contains("max")) {
      throw std::runtime_error("scenario " + path + ": field '" + f + "' needs 'min' and 'max'");
    }
    Rect r{vec2(j["min"], f + ".min"), vec2(j["max"], f + ".max")};
    if (!(r.min[0] < r.max[0] && r.min[1] < r.max[1])) {
      throw std::runtime_error("scenario " + path + ": field '" + f + "' has min >= max");
    }
    return r;
  }
  Rect rect(const std::string& f) const { return rect(at(f), f); }
  const json& list(const std::string& f, size_t max_len) const {
    const json& j = at(f);
    if (!j.is_array()) throw std::runtime_error("scenario " + path + ": field '" + f + "' is not a list");
    if (j.size() > max_len) {
      throw std::runtime_error("scenario " + path + ": field '" + f + "' has " + std::to_string(j.size()) +
                               " entries, at most " + std::to_string(max_len));
    }
    return j;
  }
  // A member of the object j, which is element f of a list.
  const json& member(const json& j, const std::string& f, const std::string& key) const {
    if (!j.is_object() || !j.contains(key)) {
      throw std::runtime_error("scenario " + path + ": missing field '" + f + "." + key + "'");
    }
    return j[key];
  }
  // A position in the area.
  std::array<float, 2> point_in(const json& j, const std::string& f, const Rect& area) const {
    const std::array<float, 2> p = vec2(j, f);
    if (!(p[0] >= area.min[0] && p[0] <= area.max[0] && p[1] >= area.min[1] && p[1] <= area.max[1])) {
      std::ostringstream m;
      m << "scenario " << path << ": field '" << f << "' = (" << p[0] << ", " << p[1] << ") outside area_m";
      throw std::runtime_error(m.str());
    }
    return p;
  }
};

uint32_t fnv1a(const std::string& s) {
  uint32_t h = 2166136261u;
  for (unsigned char c : s) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("scenario " + path + ": cannot open file");
  std::stringstream buf;
  buf << f.rdbuf();
  const std::string text = buf.str();
  json root;
  try {
    root = json::parse(text);
  } catch (const std::exception& e) {
    throw std::runtime_error("scenario " + path + ": not valid JSON: " + e.what());
  }
  Scenario s;
  Reader r{path, root, s.numbers};
  s.hash = fnv1a(text);
  const json& name = r.at("scenario");
  if (!name.is_string()) throw std::runtime_error("scenario " + path + ": field 'scenario' is not a string");
  s.name = name.get<std::string>();
  if (s.name.size() > kMaxNameLen) {
    throw std::runtime_error("scenario " + path + ": field 'scenario' is longer than " + std::to_string(kMaxNameLen) +
                             " characters");
  }
  s.version = r.integer("version", 1, 1000000);
  s.area = r.rect("area_m");
  s.area_outside_is_no_fly = r.boolean("area_outside_is_no_fly");
  s.collision_tolerance_m = r.num("collision_tolerance_m", 0.0f, 1.0f);
  s.goal_reward_on_time_only = r.boolean("reward.goal_on_time_only");
  const json& nfz = r.list("no_fly_zones_m", kMaxNfz);  // UAVJAM_MAX_NFZ
  for (size_t i = 0; i < nfz.size(); ++i) s.nfz.push_back(r.rect(nfz[i], "no_fly_zones_m[" + std::to_string(i) + "]"));
  s.altitude_m = r.num("channel.uav_altitude_m", 1.0f, 1e4f);
  s.path_loss_exp = r.num("channel.path_loss_exponent", 1.0f, 6.0f);
  s.noise_w = r.num("channel.noise_w", 1e-20f, 1.0f);
  s.node_power_w = r.num("channel.node_power_w", 1e-9f, 100.0f);
  s.sinr_threshold = r.num("channel.sinr_threshold", 1e-6f, 1e6f);
  s.sinr_threshold_hst = r.num("channel.sinr_threshold_train_hst", 1e-6f, 1e6f);
  s.nodes_min = r.integer("nodes.count_min", 0, 32);
  s.nodes_max = r.integer("nodes.count_max", s.nodes_min, 32);
  s.node_area = r.rect("nodes.area_m");
  s.node_min_sep_m = r.num("nodes.min_separation_m", 0.0f, 100.0f);
  s.data_per_node = r.num("nodes.data_per_node", 0.0f, 1e6f);
  s.dt_s = r.num("time.dt_s", 1e-3f, 100.0f);
  s.substeps = r.integer("time.channel_substeps", 1, 1000);
  s.deadline_s = r.num("time.deadline_s", 1.0f, 1e5f);
  s.horizon_factor = r.num("time.horizon_factor", 1.0f, 10.0f);
  s.radius_m = r.num("typical_uav.radius_m", 0.0f, 100.0f);
  s.vmax_mps = r.num("typical_uav.max_speed_mps", 1e-3f, 1000.0f);
  s.max_turn_deg = r.num("typical_uav.max_turn_deg", 1e-3f, 180.0f);
  s.sensing_radius_m = r.num("typical_uav.sensing_radius_m", 1e-3f, 1e5f);
  s.n_speeds = r.integer("typical_uav.n_speeds", 1, 8);
  s.n_headings = r.integer("typical_uav.n_headings", 1, 16);
  s.start_area = r.rect("typical_uav.start_area_m");
  s.goal_area = r.rect("typical_uav.goal_area_m");
  s.arrival_radius_m = r.num("typical_uav.arrival_radius_m", 1e-3f, 1e4f);
  s.n_other = r.integer("other_uavs.count", 0, 8);
  s.other_radius_m = r.num("other_uavs.radius_m", 0.0f, 100.0f);
  s.other_vmax_mps = r.num("other_uavs.max_speed_mps", 0.0f, 1000.0f);
  s.orca_time_horizon_s = r.num("other_uavs.orca_time_horizon_s", 1e-3f, 1e4f);
  s.orca_neighbour_dist_m = r.num("other_uavs.orca_neighbour_dist_m", 0.0f, 1e5f);
  s.other_goal_reached_m = r.num("other_uavs.goal_reached_m", 1e-3f, 1e4f);
  s.jam_continuous_power_w = r.num("jammers.ground_continuous_power_w", 0.0f, 100.0f);
  s.jam_uav_altitude_m = r.num("jammers.uav_jammer_altitude_m", 0.0f, 1e4f);
  s.jam_uav_vmax_mps = r.num("jammers.uav_jammer_max_speed_mps", 0.0f, 1000.0f);
  s.vj_power_w = r.num("jammers.virtual_jammer.power_w", 0.0f, 100.0f);
  s.vj_pos_m = r.vec2(r.at("jammers.virtual_jammer.pos_m"), "jammers.virtual_jammer.pos_m");
  const json& test_pos = r.list("jammers.ground_positions_test_m", kMaxJammerList);
  for (size_t i = 0; i < test_pos.size(); ++i) {
    s.jam_test_pos_m.push_back(r.point_in(test_pos[i], "jammers.ground_positions_test_m[" + std::to_string(i) + "]", s.area));
  }
  const json& periodic = r.list("jammers.periodic", kMaxJammerList);
  for (size_t i = 0; i < periodic.size(); ++i) {
    const std::string fi = "jammers.periodic[" + std::to_string(i) + "]";
    s.jam_periodic.push_back({r.num(r.member(periodic[i], fi, "power_w"), fi + ".power_w", 0.0f, 100.0f),
                              r.num(r.member(periodic[i], fi, "on_s_per_min"), fi + ".on_s_per_min", 0.0f, 60.0f)});
  }
  const json& uav_powers = r.list("jammers.uav_jammer_powers_w", kMaxJammerList);
  for (size_t i = 0; i < uav_powers.size(); ++i) {
    s.jam_uav_powers_w.push_back(r.num(uav_powers[i], "jammers.uav_jammer_powers_w[" + std::to_string(i) + "]", 0.0f, 100.0f));
  }
  s.has_uj = r.root.is_object() && r.root.contains("uav_jammer");
  if (s.has_uj) {  // optional: a scenario without it (version 1) cannot run the jammer agent
    Scenario::UavJammer& j = s.uj;
    j.radius_m = r.num("uav_jammer.radius_m", 0.0f, 100.0f);
    j.sensing_radius_m = r.num("uav_jammer.sensing_radius_m", 1e-3f, 1e5f);
    j.max_turn_deg = r.num("uav_jammer.max_turn_deg", 1e-3f, 180.0f);
    j.n_speeds = r.integer("uav_jammer.n_speeds", 1, UAVJAM_MAX_SPEEDS);
    j.n_headings = r.integer("uav_jammer.n_headings", 1, UAVJAM_MAX_HEADINGS);
    j.start_area = r.rect("uav_jammer.start_area_m");
    j.goal_area = r.rect("uav_jammer.goal_area_m");
    j.arrival_radius_m = r.num("uav_jammer.arrival_radius_m", 1e-3f, 1e4f);
    j.deadline_s = r.num("uav_jammer.deadline_s", 1.0f, 1e5f);
    j.tau = r.integer("uav_jammer.tau", UAVJAM_TAU, UAVJAM_TAU);  // the jammer layout's history length
    j.sinr_floor = r.num("uav_jammer.sinr_floor", 1e-9f, 1e6f);
    j.a1_sinr = r.num("uav_jammer.reward.alpha1_sinr", 0.0f, 1e6f);
    j.a_closing_per_m = r.num("uav_jammer.reward.alpha_closing_per_m", 0.0f, 1e6f);
    j.a2_collision = r.num("uav_jammer.reward.alpha2_collision", 0.0f, 1e6f);
    j.collision_buffer_m = r.num("uav_jammer.reward.collision_buffer_m", 1e-3f, 1e4f);
    j.a3_nfz = r.num("uav_jammer.reward.alpha3_nfz", 0.0f, 1e6f);
    j.a4_time = r.num("uav_jammer.reward.alpha4_time", 0.0f, 1e6f);
    j.a5_goal = r.num("uav_jammer.reward.alpha5_goal", 0.0f, 1e6f);
    if (j.max_turn_deg > 180.0f || (j.n_speeds * j.n_headings + 1) > UAVJAM_MAX_ACTIONS) {
      throw std::runtime_error("scenario " + path + ": uav_jammer action set too large");
    }
  }
  s.a1_data = r.num("reward.alpha1_data", 0.0f, 1e6f);
  s.a2_collision = r.num("reward.alpha2_collision", 0.0f, 1e6f);
  s.collision_buffer_m = r.num("reward.collision_buffer_m", 1e-3f, 1e4f);
  s.a3_nfz = r.num("reward.alpha3_nfz", 0.0f, 1e6f);
  s.a4_time = r.num("reward.alpha4_time", 0.0f, 1e6f);
  s.a5_goal = r.num("reward.alpha5_goal", 0.0f, 1e6f);
  s.a6_step = r.num("reward.alpha6_step", 0.0f, 1e6f);
  s.a7_jammer = r.num("reward.alpha7_jammer", 0.0f, 1e6f);
  s.jammer_buffer_m = r.num("reward.jammer_buffer_m", 1e-3f, 1e4f);
  return s;
}

}  // namespace uj
