// The full-knowledge oracle planner: an honest upper bound on what the
// world allows. It reads everything the world knows (nodes, the world's ledger, the jammer and
// its periodic phase, the VJ, the threshold in force) and flies through the real action decoder.
//
// Planning (per slot, once per episode and cheaply again when the plan changes):
//  - candidate collection points on a polar grid around each node, each with its effective rate
//    while the jammer is on and while it is off (the reliable region: SINR >= threshold, with a
//    small margin; with a jammer it shrinks and shifts);
//  - visiting order by nearest-then-cheapest insertion, 2-opt and or-opt on a time model: flight
//    at top speed (around no-fly zones) + the time to collect the node's remaining data at the
//    rate of its collection point, collection starting on entering the region, waiting for the
//    periodic jammer to switch off where the point has no rate while it is on;
//  - collection points moved (Gauss-Seidel over the candidates) to shorten that time;
//  - on-time mode: nodes dropped (least data per second saved first) until the plan's arrival
//    fits the deadline; the node in progress is cut when the goal must be left for.
// Each step: all actions scored by a one-step lookahead through uavjam_actions_decode (time to
// the plan's target, heading, data collected this step with the TDMA node the world schedules),
// never into a no-fly zone or out of the area, clear of the other UAVs (constant-velocity
// prediction over the step). Planning ignores the other UAVs.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "world.hpp"

namespace uj {

constexpr int kOracleCollectAll = 0;  // UJ_ORACLE_COLLECT_ALL
constexpr int kOracleOnTime = 1;      // UJ_ORACLE_ON_TIME
constexpr int kOracleRadii = 10, kOracleAngles = 12;
constexpr int kOracleCands = 1 + (kOracleRadii - 1) * kOracleAngles;

struct OracleCand {
  Vec2 p;
  float r_on, r_off;  // effective rate there with the jammer on / off (0: not reliable)
};

struct OracleSlot {
  bool init = false;
  uint64_t seed = 0, index = 0;
  float last_t = -1.0f;
  int mode = 0;
  int n_order = 0;
  std::array<int, UAVJAM_MAX_NODES> order;
  std::array<int, UAVJAM_MAX_NODES> cand{};  // chosen candidate per node
  std::array<uint8_t, UAVJAM_MAX_NODES> dropped;
  std::array<uint8_t, UAVJAM_MAX_NODES> usable;  // some candidate has a rate in some state
  std::vector<OracleCand> cands;  // nodes_max x kOracleCands, sized once when the oracle is made
  std::array<int, UAVJAM_MAX_NODES> n_cands;
  std::array<float, UAVJAM_MAX_NODES> rho_on, rho_off;  // reach of the reliable candidates
  int steps_since_plan = 0;
  uint32_t n_active_at_plan = 0;
  bool jam_on_at_plan = false;
};

class Oracle {
 public:
  explicit Oracle(const World& w);
  // The oracle's action for slot i (mode kOracleCollectAll or kOracleOnTime).
  int32_t action(uint32_t i, int mode);

 private:
  // An intermittent virtual jammer without a real one (VJ training) switches like a periodic jammer: the
  // oracle plans with its on-time and phase as it does with the periodic jammer's.
  bool vj_switches() const {
    const uj_config_t& c = w_.config();
    return c.jammer_kind == UJ_JAMMER_NONE && c.vj_enabled && c.vj_intermittent;
  }
  bool on_at(const Slot& s, float t) const { return vj_switches() ? w_.vj_on(s, t) : w_.jammer_on(s, t); }
  float next_switch(const Slot& s, float t) const;
  float rate_at(const Slot& s, int n, const Vec2& p, bool on) const;
  float finish_time(const Slot& s, float rem, float r_on, float r_off, float t_start) const;
  bool blocked(const Vec2& a, const Vec2& b) const;
  float route(const Vec2& a, const Vec2& b, Vec2* first) const;
  void make_cands(const Slot& s, OracleSlot& o) const;
  float eval(const Slot& s, const OracleSlot& o, const int* order, int n, float t0, const Vec2& p0,
             float* fin) const;
  float node_finish(const Slot& s, const OracleSlot& o, int i, int c, const Vec2& from, float t_dep,
                    float* t_arr) const;
  void plan(const Slot& s, OracleSlot& o, bool full);
  void insert_missing(const Slot& s, OracleSlot& o, const uint8_t* want, int nn, bool farthest) const;
  void improve(const Slot& s, OracleSlot& o, bool full);
  void optimise_order(const Slot& s, OracleSlot& o, int passes);
  void optimise_points(const Slot& s, OracleSlot& o);
  void drop_for_deadline(const Slot& s, OracleSlot& o);
  float goal_time(const Slot& s, const Vec2& p, const Vec2& h) const;
  bool clear(const Vec2& a, const Vec2& b) const;
  bool escapable(const Vec2& p, const Vec2& h, int depth) const;

  const World& w_;
  std::vector<OracleSlot> st_;
  std::array<Vec2, 4 * kMaxNfz> corners_;
  int n_corners_ = 0;
  float rho0_ = 0.0f;  // reliable radius without interference
};

}  // namespace uj
