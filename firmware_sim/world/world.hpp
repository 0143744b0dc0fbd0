// The batched world: episodes, physics, jammers, reward. Decisions and
// features come from libuavjam; the world only simulates what it senses.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "capi.h"
#include "scenario.hpp"

extern "C" {
#include "uavjam/uavjam.h"
}

namespace uj {

using Vec2 = Eigen::Vector2f;

constexpr int kMaxOther = 8;

struct Episode {
  uint64_t seed = 0, index = 0;
  int n_nodes = 0;
  std::array<Vec2, UAVJAM_MAX_NODES> nodes;
  float data_total = 0.0f;
  Vec2 start, goal;
  int n_other = 0;
  std::array<Vec2, kMaxOther> other_start, other_goal;
  float periodic_phase_s = 0.0f;
  Vec2 vj_pos;
};

struct Slot {
  Episode ep;
  bool live = false;
  uavjam_ctx_t ctx;          // onboard (features, schedule, ledger, actions)
  uavjam_ledger_t ledger;    // the world's data (same arithmetic as onboard)
  Vec2 pos, vel, heading;    // typical UAV
  float heading_rad = 0.0f;
  std::array<Vec2, kMaxOther> opos, ovel, ogoal;
  uint64_t other_goal_ctr = 0;
  Vec2 jpos, jvel;           // UAV jammer
  float t_s = 0.0f;
  int32_t rx_node = UAVJAM_NO_NODE;
  float rx_data = 0.0f;
  uint32_t seq = 0;
  uj_info_t info;
  // What the aircraft sensed at the last observation (what an LCM host publishes).
  uavjam_sensor_t sensor;
  uavjam_radio_t radio;
  // With a model set (World::set_model): the onboard decision of the last observation,
  // from uavjam_step on the slot's own context; -1 otherwise.
  int32_t onboard_action = -1;
  uavjam_cmd_t cmd;
};

class World {
 public:
  World(const Scenario& s, const uj_config_t& cfg, uint32_t n_envs);
  uint32_t obs_size() const { return obs_size_; }
  uint32_t n_actions() const { return n_actions_; }
  uint32_t n_envs() const { return static_cast<uint32_t>(slots_.size()); }
  int n_other() const { return scn_.n_other; }
  void reset(uint32_t i, uint64_t seed, uint64_t episode, float* obs);
  // One step of slot i: the command's motion, the other UAVs (ORCA), the UAV jammer, data
  // received, collisions and no-fly zones, the advance, the reward (World::reward), the
  // episode's end, the next observation. Outputs at index i of the batched arrays.
  void step(uint32_t i, int32_t action, const float* jammer_vel, float* obs, float* reward,
            uint8_t* terminated, uint8_t* truncated, uj_info_t* info);
  int32_t pilot_action(uint32_t i) const;
  // Decisions onboard: from the next reset on, each slot's context runs uavjam_step with this
  // model (checked against the layout by uavjam_init) and Slot::onboard_action holds its action.
  // nullptr: observations only (training decides outside).
  void set_model(const uavjam_model_t* model) { model_ = model; }
  const uavjam_model_t* model() const { return model_; }
  // The mission the onboard context of slot i was initialised with (what an LCM host uploads).
  const uavjam_mission_t& mission(uint32_t i) const { return slots_[i].ctx.mission; }
  const Slot& slot(uint32_t i) const { return slots_[i]; }
  const Scenario& scenario() const { return scn_; }
  const uj_config_t& config() const { return cfg_; }

  // Exposed for tests and tools.
  Episode make_episode(uint64_t seed, uint64_t episode) const;
  bool jammer_on(const Slot& s, float t_s) const;
  float interference_w(const Slot& s, const Vec2& p, float t_s, Vec2 jpos) const;

 private:
  // The parts of step, in order (world.cpp).
  struct Motion;
  struct Contacts;
  Motion command_motion(Slot& s, int32_t action) const;  // Slot: uavjam_act takes the context
  std::array<Vec2, kMaxOther> other_velocities(const Slot& s) const;
  Vec2 uav_jammer_velocity(uint32_t i, const float* jammer_vel) const;
  float collect_data(Slot& s, int32_t sched, const Vec2& v, const Vec2& jv) const;
  Contacts contacts(const Slot& s, const Vec2& v, const std::array<Vec2, kMaxOther>& onew) const;
  void advance(Slot& s, const Motion& m, const Vec2& end_m, const std::array<Vec2, kMaxOther>& onew,
               const Vec2& jv) const;
  float reward(const Slot& s, float amount, const Contacts& c, float dgoal_m, bool arrived) const;
  bool account(Slot& s, float r, float amount, const Contacts& c, bool arrived) const;

  void sense(Slot& s, uavjam_sensor_t& sensor, uavjam_radio_t& radio) const;
  void observe(Slot& s, float* obs);
  Vec2 new_other_goal(Slot& s, int k) const;

  Scenario scn_;
  uj_config_t cfg_;
  uavjam_mission_t mission_template_;
  uint32_t obs_size_, n_actions_;
  float horizon_s_;
  std::vector<Slot> slots_;
  const uavjam_model_t* model_ = nullptr;
};

}  // namespace uj
