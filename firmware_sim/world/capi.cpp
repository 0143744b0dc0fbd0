// extern "C" wrapper of uj::World (see capi.h). Exceptions never cross the ABI.
#include "capi.h"

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "oracle.hpp"
#include "registry.h"
#include "uavjam/blob.h"
#include "world.hpp"

struct uj_world {
  std::unique_ptr<uj::World> w;
  std::unique_ptr<uj::Oracle> oracle;  // made on the first uj_world_oracle_actions
  // The jammer policy loaded from a blob: the bytes (8-byte aligned) and the model that points into them.
  std::vector<uint64_t> jblob;
  std::unique_ptr<uavjam_model_t> jblob_model;
};

namespace {
thread_local std::string g_err;

template <class F>
int guard(F&& f) {
  try {
    f();
    return 0;
  } catch (const std::exception& e) {
    g_err = e.what();
    return -1;
  }
}
// The flat C view of a validated scenario: real numbers as the file gives them (Scenario::numbers, by
// the file's field name), counts and flags from the loaded fields; every list already checked against
// its limit.
struct Flat {
  const uj::Scenario& s;
  double num(const std::string& field) const {
    const auto it = s.numbers.find(field);
    if (it == s.numbers.end()) throw std::logic_error("scenario: no number read for '" + field + "'");
    return it->second;
  }
  void rect(const std::string& field, uj_rect_t* out) const {
    for (int k = 0; k < 2; ++k) {
      out->min_m[k] = num(field + ".min[" + std::to_string(k) + "]");
      out->max_m[k] = num(field + ".max[" + std::to_string(k) + "]");
    }
  }
  void vec2(const std::string& field, double* out) const {
    out[0] = num(field + "[0]");
    out[1] = num(field + "[1]");
  }
};

uj_scenario_t flatten(const uj::Scenario& s) {
  static_assert(uj::kMaxNfz == UJ_SCENARIO_MAX_NFZ, "no-fly-zone limit");
  static_assert(uj::kMaxJammerList == UJ_SCENARIO_MAX_LIST, "list limit");
  static_assert(uj::kMaxNameLen + 1 == UJ_SCENARIO_NAME_LEN, "name length");
  const Flat f{s};
  uj_scenario_t o;
  std::memset(&o, 0, sizeof o);
  std::memcpy(o.name, s.name.c_str(), s.name.size() + 1);
  o.version = s.version;
  o.fnv1a32 = s.hash;
  f.rect("area_m", &o.area_m);
  o.area_outside_is_no_fly = s.area_outside_is_no_fly ? 1 : 0;
  o.collision_tolerance_m = f.num("collision_tolerance_m");
  o.n_no_fly_zones = static_cast<uint32_t>(s.nfz.size());
  for (size_t i = 0; i < s.nfz.size(); ++i) f.rect("no_fly_zones_m[" + std::to_string(i) + "]", &o.no_fly_zones_m[i]);
  o.uav_altitude_m = f.num("channel.uav_altitude_m");
  o.path_loss_exponent = f.num("channel.path_loss_exponent");
  o.noise_w = f.num("channel.noise_w");
  o.node_power_w = f.num("channel.node_power_w");
  o.sinr_threshold = f.num("channel.sinr_threshold");
  o.sinr_threshold_train_hst = f.num("channel.sinr_threshold_train_hst");
  o.nodes_count_min = s.nodes_min;
  o.nodes_count_max = s.nodes_max;
  f.rect("nodes.area_m", &o.nodes_area_m);
  o.nodes_min_separation_m = f.num("nodes.min_separation_m");
  o.nodes_data_per_node = f.num("nodes.data_per_node");
  o.dt_s = f.num("time.dt_s");
  o.channel_substeps = s.substeps;
  o.deadline_s = f.num("time.deadline_s");
  o.horizon_factor = f.num("time.horizon_factor");
  o.uav_radius_m = f.num("typical_uav.radius_m");
  o.uav_max_speed_mps = f.num("typical_uav.max_speed_mps");
  o.uav_max_turn_deg = f.num("typical_uav.max_turn_deg");
  o.uav_sensing_radius_m = f.num("typical_uav.sensing_radius_m");
  o.uav_n_speeds = s.n_speeds;
  o.uav_n_headings = s.n_headings;
  f.rect("typical_uav.start_area_m", &o.uav_start_area_m);
  f.rect("typical_uav.goal_area_m", &o.uav_goal_area_m);
  o.uav_arrival_radius_m = f.num("typical_uav.arrival_radius_m");
  o.other_count = s.n_other;
  o.other_radius_m = f.num("other_uavs.radius_m");
  o.other_max_speed_mps = f.num("other_uavs.max_speed_mps");
  o.other_orca_time_horizon_s = f.num("other_uavs.orca_time_horizon_s");
  o.other_orca_neighbour_dist_m = f.num("other_uavs.orca_neighbour_dist_m");
  o.other_goal_reached_m = f.num("other_uavs.goal_reached_m");
  o.jam_ground_continuous_power_w = f.num("jammers.ground_continuous_power_w");
  o.n_jam_ground_positions_test = static_cast<uint32_t>(s.jam_test_pos_m.size());
  for (size_t i = 0; i < s.jam_test_pos_m.size(); ++i) {
    f.vec2("jammers.ground_positions_test_m[" + std::to_string(i) + "]", o.jam_ground_positions_test_m[i]);
  }
  o.n_jam_periodic = static_cast<uint32_t>(s.jam_periodic.size());
  for (size_t i = 0; i < s.jam_periodic.size(); ++i) {
    const std::string p = "jammers.periodic[" + std::to_string(i) + "]";
    o.jam_periodic_power_w[i] = f.num(p + ".power_w");
    o.jam_periodic_on_s_per_min[i] = f.num(p + ".on_s_per_min");
  }
  f.vec2("jammers.virtual_jammer.pos_m", o.vj_pos_m);
  o.vj_power_w = f.num("jammers.virtual_jammer.power_w");
  o.jam_uav_altitude_m = f.num("jammers.uav_jammer_altitude_m");
  o.n_jam_uav_powers = static_cast<uint32_t>(s.jam_uav_powers_w.size());
  for (size_t i = 0; i < s.jam_uav_powers_w.size(); ++i) {
    o.jam_uav_powers_w[i] = f.num("jammers.uav_jammer_powers_w[" + std::to_string(i) + "]");
  }
  o.jam_uav_max_speed_mps = f.num("jammers.uav_jammer_max_speed_mps");
  o.alpha1_data = f.num("reward.alpha1_data");
  o.alpha2_collision = f.num("reward.alpha2_collision");
  o.collision_buffer_m = f.num("reward.collision_buffer_m");
  o.alpha3_nfz = f.num("reward.alpha3_nfz");
  o.alpha4_time = f.num("reward.alpha4_time");
  o.alpha5_goal = f.num("reward.alpha5_goal");
  o.alpha6_step = f.num("reward.alpha6_step");
  o.alpha7_jammer = f.num("reward.alpha7_jammer");
  o.jammer_buffer_m = f.num("reward.jammer_buffer_m");
  o.goal_on_time_only = s.goal_reward_on_time_only ? 1 : 0;
  o.has_uav_jammer = s.has_uj ? 1 : 0;
  if (!s.has_uj) return o;  // the uav_jammer block is the last of the struct
  o.uj_radius_m = f.num("uav_jammer.radius_m");
  o.uj_sensing_radius_m = f.num("uav_jammer.sensing_radius_m");
  o.uj_max_turn_deg = f.num("uav_jammer.max_turn_deg");
  o.uj_n_speeds = s.uj.n_speeds;
  o.uj_n_headings = s.uj.n_headings;
  f.rect("uav_jammer.start_area_m", &o.uj_start_area_m);
  f.rect("uav_jammer.goal_area_m", &o.uj_goal_area_m);
  o.uj_arrival_radius_m = f.num("uav_jammer.arrival_radius_m");
  o.uj_deadline_s = f.num("uav_jammer.deadline_s");
  o.uj_tau = s.uj.tau;
  o.uj_sinr_floor = f.num("uav_jammer.sinr_floor");
  o.uj_alpha1_sinr = f.num("uav_jammer.reward.alpha1_sinr");
  o.uj_alpha_closing_per_m = f.num("uav_jammer.reward.alpha_closing_per_m");
  o.uj_alpha2_collision = f.num("uav_jammer.reward.alpha2_collision");
  o.uj_collision_buffer_m = f.num("uav_jammer.reward.collision_buffer_m");
  o.uj_alpha3_nfz = f.num("uav_jammer.reward.alpha3_nfz");
  o.uj_alpha4_time = f.num("uav_jammer.reward.alpha4_time");
  o.uj_alpha5_goal = f.num("uav_jammer.reward.alpha5_goal");
  return o;
}
}  // namespace

extern "C" {

const char* uj_world_last_error(void) { return g_err.c_str(); }

int uj_scenario_load(const char* path, uj_scenario_t* out) {
  return guard([&] {
    if (!path || !out) throw std::invalid_argument("NULL argument");
    *out = flatten(uj::load_scenario(path));
  });
}

uint32_t uj_scenario_size(void) { return static_cast<uint32_t>(sizeof(uj_scenario_t)); }

int uj_config_default(const char* scenario_path, uj_config_t* cfg) {
  return guard([&] {
    if (!scenario_path || !cfg) throw std::invalid_argument("NULL argument");
    const uj::Scenario s = uj::load_scenario(scenario_path);
    std::memset(cfg, 0, sizeof *cfg);
    cfg->jammer_kind = UJ_JAMMER_NONE;
    cfg->jammer_power_w = s.jam_continuous_power_w;
    cfg->jammer_on_s = 60.0f;
    cfg->jammer_altitude_m = s.jam_uav_altitude_m;
    cfg->sinr_threshold = s.sinr_threshold;
    cfg->vj_pos_m[0] = s.vj_pos_m[0];
    cfg->vj_pos_m[1] = s.vj_pos_m[1];
    cfg->vj_power_w = s.vj_power_w;
    cfg->vj_intermittent = 0;
    cfg->vj_on_min_s = 60.0f;
    cfg->vj_on_max_s = 60.0f;
    cfg->vj_equal_energy = 0;
    cfg->deadline_s = s.deadline_s;
    cfg->layout = UAVJAM_LAYOUT_BASE;
    cfg->jammer_agent = 0;
    cfg->jammer_deadline_s = s.uj.deadline_s;
  });
}

uj_world_t* uj_world_create(const char* scenario_path, const uj_config_t* cfg, uint32_t n_envs) {
  uj_world_t* out = nullptr;
  guard([&] {
    if (!scenario_path || !cfg) throw std::invalid_argument("NULL argument");
    auto w = std::make_unique<uj::World>(uj::load_scenario(scenario_path), *cfg, n_envs);
    out = new uj_world{std::move(w), nullptr, {}, nullptr};
  });
  return out;
}

void uj_world_destroy(uj_world_t* w) { delete w; }

uint32_t uj_world_obs_size(const uj_world_t* w) { return w ? w->w->obs_size() : 0u; }
uint32_t uj_world_n_actions(const uj_world_t* w) { return w ? w->w->n_actions() : 0u; }
uint32_t uj_world_n_envs(const uj_world_t* w) { return w ? w->w->n_envs() : 0u; }
uint32_t uj_world_n_other(const uj_world_t* w) { return w ? static_cast<uint32_t>(w->w->n_other()) : 0u; }

int uj_world_reset(uj_world_t* w, const uint64_t* seeds, const uint64_t* episodes, const uint8_t* mask,
                   float* obs) {
  return guard([&] {
    if (!w || !seeds || !episodes || !obs) throw std::invalid_argument("NULL argument");
    const uint32_t n = w->w->n_envs(), d = w->w->obs_size();
    for (uint32_t i = 0; i < n; ++i) {
      if (mask && !mask[i]) continue;
      w->w->reset(i, seeds[i], episodes[i], obs + static_cast<size_t>(i) * d);
    }
  });
}

int uj_world_step(uj_world_t* w, const int32_t* actions, const float* jammer_vel, float* obs, float* reward,
                  uint8_t* terminated, uint8_t* truncated, uj_info_t* info) {
  return guard([&] {
    if (!w || !actions || !obs || !reward || !terminated || !truncated || !info) {
      throw std::invalid_argument("NULL argument");
    }
    const uint32_t n = w->w->n_envs(), d = w->w->obs_size();
    for (uint32_t i = 0; i < n; ++i) {  // all or nothing: check every slot before stepping any
      if (!w->w->slot(i).live) throw std::runtime_error("slot " + std::to_string(i) + ": episode ended, reset it first");
      if (actions[i] < 0 || static_cast<uint32_t>(actions[i]) >= w->w->n_actions()) {
        throw std::out_of_range("slot " + std::to_string(i) + ": action " + std::to_string(actions[i]) + " out of range");
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      w->w->step(i, actions[i], jammer_vel, obs + static_cast<size_t>(i) * d, reward, terminated, truncated, info);
    }
  });
}

uint32_t uj_world_jammer_obs_size(const uj_world_t* w) { return w ? w->w->jobs_size() : 0u; }
uint32_t uj_world_jammer_n_actions(const uj_world_t* w) { return w ? w->w->jn_actions() : 0u; }

int uj_world_jammer_obs(const uj_world_t* w, float* jammer_obs) {
  return guard([&] {
    if (!w || !jammer_obs) throw std::invalid_argument("NULL argument");
    if (!w->w->jammer_agent()) throw std::runtime_error("no jammer agent in this world (uj_config_t.jammer_agent)");
    const uint32_t d = w->w->jobs_size();
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      std::memcpy(jammer_obs + static_cast<size_t>(i) * d, w->w->slot(i).jobs.data(), sizeof(float) * d);
    }
  });
}

int uj_world_step_jammer(uj_world_t* w, const int32_t* actions, const int32_t* jammer_actions, float* obs,
                         float* reward, uint8_t* terminated, uint8_t* truncated, uj_info_t* info, float* jammer_obs,
                         float* jammer_reward, uint8_t* jammer_terminated, uint8_t* jammer_truncated,
                         uj_jammer_info_t* jammer_info) {
  return guard([&] {
    if (!w || !obs || !reward || !terminated || !truncated || !info || !jammer_obs ||
        !jammer_reward || !jammer_terminated || !jammer_truncated || !jammer_info) {
      throw std::invalid_argument("NULL argument");
    }
    uj::World& wd = *w->w;
    if (!wd.jammer_agent()) throw std::runtime_error("no jammer agent in this world (uj_config_t.jammer_agent)");
    const uint32_t n = wd.n_envs(), d = wd.obs_size();
    std::vector<int32_t> a(n), ja(n);
    for (uint32_t i = 0; i < n; ++i) {  // all or nothing: check every slot before stepping any
      const uj::Slot& s = wd.slot(i);
      if (jammer_actions) {
        ja[i] = jammer_actions[i];
      } else {
        if (s.jonboard_action < 0) {
          throw std::runtime_error("jammer_actions NULL needs a jammer policy (uj_world_set_jammer_policy, then reset)");
        }
        ja[i] = s.jonboard_action;
      }
      if (!s.live) throw std::runtime_error("slot " + std::to_string(i) + ": episode ended, reset it first");
      if (actions) {
        a[i] = actions[i];
      } else {
        if (s.onboard_action < 0) throw std::runtime_error("actions NULL needs an onboard policy (uj_world_set_policy, then reset)");
        a[i] = s.onboard_action;
      }
      if (a[i] < 0 || static_cast<uint32_t>(a[i]) >= wd.n_actions()) {
        throw std::out_of_range("slot " + std::to_string(i) + ": action " + std::to_string(a[i]) + " out of range");
      }
      if (ja[i] < 0 || static_cast<uint32_t>(ja[i]) >= wd.jn_actions()) {
        throw std::out_of_range("slot " + std::to_string(i) + ": jammer action " + std::to_string(ja[i]) +
                                " out of range");
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      wd.step_jammer(i, a[i], ja[i], obs + static_cast<size_t>(i) * d, reward, terminated, truncated, info,
                     jammer_obs, jammer_reward, jammer_terminated, jammer_truncated, jammer_info);
    }
  });
}

namespace {
void check_jammer_model(const uj::World& wd, const uavjam_model_t* m, const std::string& what) {
  if (!wd.jammer_agent()) throw std::runtime_error("no jammer agent in this world (uj_config_t.jammer_agent)");
  const int err = uavjam_model_check(m, uavjam_features_hash(UAVJAM_LAYOUT_JAMMER), UAVJAM_FEAT_N_JAMMER, wd.jn_actions());
  if (err != UAVJAM_OK) {
    throw std::invalid_argument(what + " does not fit this world's jammer (layout 'jammer', " +
                                std::to_string(UAVJAM_FEAT_N_JAMMER) + " inputs, " + std::to_string(wd.jn_actions()) +
                                " actions): " + uavjam_strerror(err));
  }
}
}  // namespace

int uj_world_set_jammer_policy(uj_world_t* w, const char* name) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (!name || !*name) {
      w->w->set_jammer_model(nullptr);
      return;
    }
    const uavjam_model_t* m = uavjam_policy_find(name);
    if (!m) throw std::invalid_argument(std::string("no policy named '") + name + "' in the registry");
    check_jammer_model(*w->w, m, std::string("policy '") + name + "'");
    w->w->set_jammer_model(m);
  });
}

int uj_world_set_jammer_policy_blob(uj_world_t* w, const void* blob, uint64_t len_bytes) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (!blob || len_bytes == 0) {
      w->w->set_jammer_model(nullptr);
      return;
    }
    if (len_bytes > (uint64_t{1} << 31)) throw std::invalid_argument("policy blob larger than 2 GiB");
    std::vector<uint64_t> buf((static_cast<size_t>(len_bytes) + 7) / 8);
    std::memcpy(buf.data(), blob, static_cast<size_t>(len_bytes));
    auto m = std::make_unique<uavjam_model_t>();
    const int err = uavjam_blob_load(m.get(), buf.data(), static_cast<size_t>(len_bytes));
    if (err != UAVJAM_OK) throw std::invalid_argument(std::string("policy blob refused: ") + uavjam_strerror(err));
    check_jammer_model(*w->w, m.get(), "the policy blob");
    w->w->set_jammer_model(m.get());  // the old blob (if any) is released only after the switch
    w->jblob.swap(buf);
    w->jblob_model.swap(m);
  });
}

int uj_world_jammer_onboard_actions(const uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.jonboard_action < 0) throw std::runtime_error("no jammer onboard decision: set a jammer policy, then reset");
      actions[i] = s.jonboard_action;
    }
  });
}

int uj_world_jammer_onboard_q(const uj_world_t* w, float* q, float* value) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.jonboard_action < 0) throw std::runtime_error("no jammer onboard decision: set a jammer policy, then reset");
      if (q) q[i] = s.jonboard_q;
      if (value) value[i] = s.jonboard_value;
    }
  });
}

int uj_world_jammer_pursuer_actions(const uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    if (!w->w->jammer_agent()) throw std::runtime_error("no jammer agent in this world (uj_config_t.jammer_agent)");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) actions[i] = w->w->jammer_pursuer_action(i);
  });
}

int uj_world_pilot_actions(uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) actions[i] = w->w->pilot_action(i);
  });
}

int uj_world_oracle_actions(uj_world_t* w, int32_t mode, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    if (mode != UJ_ORACLE_COLLECT_ALL && mode != UJ_ORACLE_ON_TIME) {
      throw std::invalid_argument("oracle mode " + std::to_string(mode) + " unknown (UJ_ORACLE_COLLECT_ALL or UJ_ORACLE_ON_TIME)");
    }
    const uint32_t n = w->w->n_envs();
    for (uint32_t i = 0; i < n; ++i) {
      if (!w->w->slot(i).live) throw std::runtime_error("slot " + std::to_string(i) + ": episode ended, reset it first");
    }
    static_assert(uj::kOracleCollectAll == UJ_ORACLE_COLLECT_ALL && uj::kOracleOnTime == UJ_ORACLE_ON_TIME, "modes");
    if (!w->oracle) w->oracle = std::make_unique<uj::Oracle>(*w->w);
    for (uint32_t i = 0; i < n; ++i) actions[i] = w->oracle->action(i, mode);
  });
}

int uj_world_set_policy(uj_world_t* w, const char* name) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (!name || !*name) {
      w->w->set_model(nullptr);
      return;
    }
    const uavjam_model_t* m = uavjam_policy_find(name);
    if (!m) throw std::invalid_argument(std::string("no policy named '") + name + "' in the registry");
    const uint32_t layout = w->w->config().layout;
    const int err = uavjam_model_check(m, uavjam_features_hash(layout), uavjam_features_size(layout),
                                       w->w->n_actions());
    if (err != UAVJAM_OK) {
      throw std::invalid_argument(std::string("policy '") + name + "' does not fit this world: " +
                                  uavjam_strerror(err));
    }
    w->w->set_model(m);
  });
}

int uj_world_onboard_actions(const uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.onboard_action < 0) throw std::runtime_error("no onboard decision: set a policy, then reset");
      actions[i] = s.onboard_action;
    }
  });
}

int uj_world_onboard_q(const uj_world_t* w, float* q, float* value) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.onboard_action < 0) throw std::runtime_error("no onboard decision: set a policy, then reset");
      if (q) q[i] = s.cmd.q;
      if (value) value[i] = s.cmd.value;
    }
  });
}

uint32_t uj_policy_count(void) { return uavjam_policy_count(); }
const char* uj_policy_name_at(uint32_t i) { return uavjam_policy_name_at(i); }
const char* uj_policy_source_sha256(const char* name) {
  const uavjam_model_t* m = uavjam_policy_find(name);
  return m ? m->source_sha256 : nullptr;
}
uint32_t uj_policy_kind(const char* name) {
  const uavjam_model_t* m = uavjam_policy_find(name);
  return m ? m->kind : 0u;
}

int uj_world_positions(const uj_world_t* w, float* uav_xy, float* other_xy, float* jammer_xy) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    const uint32_t n = w->w->n_envs();
    const int no = w->w->n_other();
    for (uint32_t i = 0; i < n; ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (uav_xy) {
        uav_xy[2 * i] = s.pos.x();
        uav_xy[2 * i + 1] = s.pos.y();
      }
      if (other_xy) {
        for (int k = 0; k < no; ++k) {
          other_xy[(static_cast<size_t>(i) * no + k) * 2] = s.opos[k].x();
          other_xy[(static_cast<size_t>(i) * no + k) * 2 + 1] = s.opos[k].y();
        }
      }
      if (jammer_xy) {
        jammer_xy[2 * i] = s.jpos.x();
        jammer_xy[2 * i + 1] = s.jpos.y();
      }
    }
  });
}

int uj_world_nodes(const uj_world_t* w, uint32_t slot, float* node_xy, float* remaining, float* goal_xy) {
  int n_nodes = -1;
  const int rc = guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (slot >= w->w->n_envs()) throw std::out_of_range("slot out of range");
    const uj::Slot& s = w->w->slot(slot);
    n_nodes = s.ep.n_nodes;
    for (int n = 0; n < n_nodes; ++n) {
      if (node_xy) {
        node_xy[2 * n] = s.ep.nodes[n].x();
        node_xy[2 * n + 1] = s.ep.nodes[n].y();
      }
      if (remaining) remaining[n] = s.ledger.remaining[n];
    }
    if (goal_xy) {
      goal_xy[0] = s.ep.goal.x();
      goal_xy[1] = s.ep.goal.y();
    }
  });
  return rc != 0 ? rc : n_nodes;
}

}  // extern "C"
