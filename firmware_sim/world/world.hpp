// The batched world: episodes, physics, jammers, reward. Decisions and
// features come from libuavjam; the world only simulates what it senses.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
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
  float vj_on_s = 60.0f;     // the virtual jammer's on-time per 60 s (60: continuous)
  float vj_phase_s = 0.0f;
  float vj_power_w = 0.0f;   // its power in this episode
  Vec2 jstart, jgoal;  // the UAV jammer agent's start and destination (jammer_agent only)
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
  // The UAV jammer agent (uj_config_t.jammer_agent): heading, landing, the typical UAV as it tracks
  // it (newest first, UAVJAM_TAU steps), its last observation and episode counters.
  Vec2 jheading = Vec2(1.0f, 0.0f);
  bool jlanded = false;
  int n_uhist = 0;
  std::array<Vec2, UAVJAM_TAU> uhist_pos, uhist_vel;
  std::array<float, UAVJAM_FEAT_N_JAMMER> jobs{};
  uj_jammer_info_t jinfo;
  // With a jammer model (World::set_jammer_model): its decision for jobs, by libuavjam's forward
  // pass; -1 otherwise (or after landing).
  int32_t jonboard_action = -1;
  float jonboard_q = 0.0f, jonboard_value = 0.0f;
};

// The jammer agent's reward terms of one step (paper Section IV-C), for World::jammer_reward.
struct JammerStep {
  float sinr_next = -1.0f;  // S^V_{t+1} from the typical UAV's reports (< 0: no node scheduled)
  float d0_m = 0.0f, d1_m = 0.0f;  // jammer - typical UAV horizontal distance before and after
  float dmin_m = INFINITY;  // continuous minimum distance to a UAV at its height (INFINITY: none)
  bool nfz = false;         // its path crossed a no-fly zone or tried to leave the area
  float left_s = 0.0f;      // its deadline minus the time after the step
  float dgoal_m = 0.0f;     // its distance to its destination after the step
  bool arrived = false;     // within its arrival radius after the step
};
struct JammerReward {
  float total, sinr, closing, collision, nfz, time, goal;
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
  // The jammer agent (cfg.jammer_agent): one step of slot i with both aircraft's actions; the
  // jammer's outputs at index i of its arrays (jobs: jobs_size() per slot).
  void step_jammer(uint32_t i, int32_t action, int32_t jaction, float* obs, float* reward, uint8_t* terminated,
                   uint8_t* truncated, uj_info_t* info, float* jobs, float* jreward, uint8_t* jterminated,
                   uint8_t* jtruncated, uj_jammer_info_t* jinfo);
  // A scripted jammer for baselines and tests: the action that ends the step nearest to where the
  // typical UAV will be at its current velocity (no no-fly-zone crossing), or, once the time left is
  // within 10 s of what its destination needs, the one nearest to its destination.
  int32_t jammer_pursuer_action(uint32_t i) const;
  bool jammer_agent() const { return cfg_.jammer_agent != 0; }
  uint32_t jobs_size() const { return jammer_agent() ? static_cast<uint32_t>(UAVJAM_FEAT_N_JAMMER) : 0u; }
  uint32_t jn_actions() const { return jammer_agent() ? jn_actions_ : 0u; }
  const uavjam_actions_t& jammer_actions() const { return jset_; }
  // The jammer's reward terms for one step (pure: the scenario's constants and these inputs).
  JammerReward jammer_reward(const JammerStep& js) const;
  // Whether UAVs at the typical UAV's altitude are at the jammer's height (discs that can touch).
  bool jammer_same_height() const;
  // The jammer agent's own policy (a second model slot): from the next reset on, every jammer
  // observation runs through uavjam_policy_forward with this model (checked by the caller against
  // the jammer layout, see uj_world_set_jammer_policy); nullptr: decisions come from outside.
  void set_jammer_model(const uavjam_model_t* model) { jmodel_ = model; }
  const uavjam_model_t* jammer_model() const { return jmodel_; }
  // For tests: the slot, writable (to build a situation by hand).
  Slot& slot_for_test(uint32_t i) { return slots_[i]; }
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
  bool vj_on(const Slot& s, float t_s) const;  // the virtual jammer transmits at t_s (vj_enabled)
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

  void step_impl(uint32_t i, int32_t action, const float* jammer_vel, int32_t jaction, float* obs, float* reward,
                 uint8_t* terminated, uint8_t* truncated, uj_info_t* info, JammerReward* jr, JammerStep* js);
  void jammer_observe(Slot& s) const;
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
  uavjam_actions_t jset_{};   // the jammer agent's velocity set
  uint32_t jn_actions_ = 0;
  const uavjam_model_t* jmodel_ = nullptr;
  mutable uavjam_policy_scratch_t jscratch_;  // forward-pass working memory (one world steps one slot at a time)
};

}  // namespace uj
