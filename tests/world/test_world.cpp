// Checks firmware_sim/world/world.{hpp,cpp}: ledger agreement (onboard vs world),
// episode generation, periodic jammer timing, deadline/horizon, reward terms,
// no-fly zones and collisions.
//
// Usage: test_world   (run it from the repo root: it reads
//        firmware_sim/world/scenario_default.json and writes temporary
//        scenario copies into /tmp)
// Output: CMocka's report (TAP with CMOCKA_MESSAGE_OUTPUT=TAP), diagnostics as
// "# ..." lines, the count of individual checks per test (tests/world/cmocka_cxx.hpp);
// exits non-zero if any check failed.
// Expected values are computed here independently (double precision, own
// geometry), not by calling the world's own helpers.
#include "world.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "capi.h"
#include "scenario.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define UJ_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UJ_TEST_ASAN 1
#endif
#endif
#ifndef UJ_TEST_ASAN
#define UJ_TEST_ASAN 0
#endif

using uj::Vec2;

static const char* kScenario = "firmware_sim/world/scenario_default.json";

#include "cmocka_cxx.hpp"

// ------------------------------------------------------------ helpers
static uj_config_t default_config() {
  uj_config_t cfg;
  if (uj_config_default(kScenario, &cfg) != 0) {
    throw std::runtime_error(std::string("uj_config_default: ") + uj_world_last_error());
  }
  return cfg;
}

// A copy of the default scenario with edits, written to /tmp; returns its path.
template <typename F>
static std::string temp_scenario(const std::string& tag, F&& edit) {
  std::ifstream f(kScenario);
  if (!f) throw std::runtime_error("cannot open default scenario");
  nlohmann::json j = nlohmann::json::parse(f);
  edit(j);
  const std::string path = "/tmp/test_world_" + std::to_string(static_cast<long>(getpid())) + "_" + tag + ".json";
  std::ofstream o(path);
  o << j.dump(2);
  if (!o) throw std::runtime_error("cannot write " + path);
  return path;
}

// One slot's step outputs.
struct StepOut {
  std::vector<float> obs;
  float reward = 0.0f;
  uint8_t term = 0, trunc = 0;
  uj_info_t info;
};

// Step slot i of w (batched output arrays sized to the world).
static void step_slot(uj::World& w, uint32_t i, int32_t a, StepOut& out) {
  const uint32_t n = w.n_envs();
  std::vector<float> rew(n, 0.0f);
  std::vector<uint8_t> te(n, 0), tr(n, 0);
  std::vector<uj_info_t> inf(n);
  out.obs.assign(w.obs_size(), 0.0f);
  w.step(i, a, nullptr, out.obs.data(), rew.data(), te.data(), tr.data(), inf.data());
  out.reward = rew[i];
  out.term = te[i];
  out.trunc = tr[i];
  out.info = inf[i];
}

static void reset_slot(uj::World& w, uint32_t i, uint64_t seed, uint64_t ep, std::vector<float>* obs_out = nullptr) {
  std::vector<float> obs(w.obs_size(), 0.0f);
  w.reset(i, seed, ep, obs.data());
  if (obs_out) *obs_out = obs;
}

static bool inside_rect(const uj::Rect& r, double x, double y) {
  return x >= r.min[0] && x <= r.max[0] && y >= r.min[1] && y <= r.max[1];
}

static bool ledgers_equal(const uavjam_ledger_t& a, const uavjam_ledger_t& b) {
  return a.n_nodes == b.n_nodes &&
         std::memcmp(a.remaining, b.remaining, sizeof(float) * a.n_nodes) == 0;
}

static double ledger_sum(const uavjam_ledger_t& l) {
  double s = 0.0;
  for (uint32_t n = 0; n < l.n_nodes; ++n) s += l.remaining[n];
  return s;
}

// Time term a4 * (left - dgoal / vmax) when negative, in double.
static double time_term(const uj::Scenario& s, double deadline, double t, const Vec2& pos, const Vec2& goal) {
  const double dx = static_cast<double>(goal.x()) - pos.x(), dy = static_cast<double>(goal.y()) - pos.y();
  const double tmin = std::sqrt(dx * dx + dy * dy) / s.vmax_mps, left = deadline - t;
  return left < tmin ? s.a4_time * (left - tmin) : 0.0;
}

// The action that flies straight ahead at full speed.
static int32_t straight_action(const uj::World& w, uint32_t i) {
  const uj::Slot& s = w.slot(i);
  int32_t best = 0;
  double bd = -1e30;
  for (uint32_t a = 1; a < w.n_actions(); ++a) {
    float vel[2], nh[2];
    (void)uavjam_actions_decode(&s.ctx.actions, a, s.ctx.heading_unit, vel, nh);
    const double d = static_cast<double>(vel[0]) * s.heading.x() + static_cast<double>(vel[1]) * s.heading.y();
    if (d > bd + 1e-6) {
      bd = d;
      best = static_cast<int32_t>(a);
    }
  }
  return best;
}

// ------------------------------------------------------------ 1. ledger
static void ledger_run(const uj::Scenario& scn, const uj_config_t& cfg, int episodes, uint64_t seed,
                       const char* label) {
  uj::World w(scn, cfg, 1);
  std::mt19937_64 rng(seed);
  long steps = 0, rx_steps = 0, mismatches = 0;
  double collected = 0.0;
  for (int e = 0; e < episodes; ++e) {
    reset_slot(w, 0, seed, static_cast<uint64_t>(e));
    if (!ledgers_equal(w.slot(0).ctx.ledger, w.slot(0).ledger)) ++mismatches;
    // mostly the scripted pilot (so data flows), with random actions mixed in
    const double p_random = (e % 4 == 0) ? 1.0 : 0.3;
    StepOut o;
    for (;;) {
      int32_t a;
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p_random) {
        a = static_cast<int32_t>(rng() % w.n_actions());
      } else {
        a = w.pilot_action(0);
      }
      step_slot(w, 0, a, o);
      ++steps;
      const uj::Slot& s = w.slot(0);
      if (s.rx_data > 0.0f) ++rx_steps;
      if (!ledgers_equal(s.ctx.ledger, s.ledger)) {
        if (++mismatches <= 5) {
          std::printf("# %s: ledger mismatch episode %d step %d\n", label, e, o.info.steps);
        }
      }
      if (o.info.done) {
        collected += o.info.collected;
        break;
      }
    }
  }
  std::printf("# %s: %d episodes, %ld steps, %ld steps with data, %.1f units collected\n", label, episodes,
              steps, rx_steps, collected);
  CHECK(mismatches == 0, "%s: %ld ledger mismatches", label, mismatches);
  CHECK(rx_steps > steps / 20, "%s: data flowed in only %ld of %ld steps", label, rx_steps, steps);
}

static void test_ledger() {
  const int episodes = UJ_TEST_ASAN ? 600 : 1000;  // per config; keeps the ASan build well under 10 s
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj_config_t cfg = default_config();
  ledger_run(scn, cfg, episodes, 101, "no jammer");
  uj_config_t hst = cfg;
  hst.sinr_threshold = 3.9f;
  ledger_run(scn, hst, episodes, 202, "HST 3.9");
  uj_config_t cj = cfg;
  cj.jammer_kind = UJ_JAMMER_CONTINUOUS;
  cj.jammer_pos_m[0] = 0.0f;
  cj.jammer_pos_m[1] = 0.0f;
  cj.jammer_power_w = scn.jam_continuous_power_w;
  ledger_run(scn, cj, episodes, 303, "continuous jammer");
}

// ------------------------------------------------------------ 2. episodes
static bool episodes_equal(const uj::Episode& a, const uj::Episode& b) {
  if (a.n_nodes != b.n_nodes || a.n_other != b.n_other) return false;
  for (int n = 0; n < a.n_nodes; ++n) if (a.nodes[n] != b.nodes[n]) return false;
  for (int k = 0; k < a.n_other; ++k) {
    if (a.other_start[k] != b.other_start[k] || a.other_goal[k] != b.other_goal[k]) return false;
  }
  return a.data_total == b.data_total && a.start == b.start && a.goal == b.goal &&
         a.periodic_phase_s == b.periodic_phase_s && a.vj_pos == b.vj_pos;
}

static void test_episodes() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  const uj_config_t cfg = default_config();
  uj::World w(scn, cfg, 1);
  int min_seen = 1000, max_seen = -1, n_same_diff = 0;
  const int N = UJ_TEST_ASAN ? 1000 : 2000;
  for (int e = 0; e < N; ++e) {
    const uint64_t seed = 7 + static_cast<uint64_t>(e % 3);
    const uj::Episode a = w.make_episode(seed, static_cast<uint64_t>(e));
    const uj::Episode b = w.make_episode(seed, static_cast<uint64_t>(e));
    CHECK(episodes_equal(a, b), "seed %llu episode %d not reproducible", (unsigned long long)seed, e);
    const uj::Episode c = w.make_episode(seed, static_cast<uint64_t>(e) + 1);
    const uj::Episode d = w.make_episode(seed + 100, static_cast<uint64_t>(e));
    const bool differ_c = !(a.start == c.start) && !(a.nodes[0] == c.nodes[0]);
    const bool differ_d = !(a.start == d.start) && !(a.nodes[0] == d.nodes[0]);
    if (!differ_c || !differ_d) ++n_same_diff;
    min_seen = std::min(min_seen, a.n_nodes);
    max_seen = std::max(max_seen, a.n_nodes);
    CHECK(a.n_nodes >= scn.nodes_min && a.n_nodes <= scn.nodes_max, "episode %d: %d nodes", e, a.n_nodes);
    CHECK(a.data_total == scn.data_per_node * static_cast<float>(a.n_nodes), "episode %d: data_total %g", e,
          a.data_total);
    bool ok_area = true, ok_nfz = true, ok_sep = true;
    double worst_sep = 1e30;
    for (int n = 0; n < a.n_nodes; ++n) {
      const double x = a.nodes[n].x(), y = a.nodes[n].y();
      ok_area = ok_area && inside_rect(scn.node_area, x, y);
      for (const uj::Rect& r : scn.nfz) ok_nfz = ok_nfz && !inside_rect(r, x, y);
      for (int m = 0; m < n; ++m) {
        const double dx = x - a.nodes[m].x(), dy = y - a.nodes[m].y();
        const double dd = std::sqrt(dx * dx + dy * dy);
        worst_sep = std::min(worst_sep, dd);
        ok_sep = ok_sep && dd >= scn.node_min_sep_m - 1e-5;
      }
    }
    CHECK(ok_area, "episode %d: a node outside the node area", e);
    CHECK(ok_nfz, "episode %d: a node inside a no-fly zone", e);
    CHECK(ok_sep, "episode %d: nodes %.4f m apart", e, worst_sep);
    CHECK(inside_rect(scn.start_area, a.start.x(), a.start.y()), "episode %d: start (%g, %g)", e, a.start.x(),
          a.start.y());
    CHECK(inside_rect(scn.goal_area, a.goal.x(), a.goal.y()), "episode %d: goal (%g, %g)", e, a.goal.x(),
          a.goal.y());
    CHECK(a.periodic_phase_s >= 0.0f && a.periodic_phase_s < 60.0f, "episode %d: phase %g", e,
          a.periodic_phase_s);
  }
  CHECK(n_same_diff == 0, "%d different (seed, episode) pairs gave the same start or first node", n_same_diff);
  CHECK(min_seen == scn.nodes_min && max_seen == scn.nodes_max, "node counts seen [%d, %d], want [%d, %d]",
        min_seen, max_seen, scn.nodes_min, scn.nodes_max);

  // reset reproduces make_episode and starts at the start
  reset_slot(w, 0, 9, 4);
  CHECK(episodes_equal(w.slot(0).ep, w.make_episode(9, 4)), "reset's episode differs from make_episode");
  CHECK(w.slot(0).pos == w.slot(0).ep.start, "reset does not start at the start");

  // batch-position independence: slot 0 of a 1-env world vs slot 5 of an 8-env world
  uj::World w1(scn, cfg, 1), w8(scn, cfg, 8);
  const int reps = UJ_TEST_ASAN ? 5 : 10;
  for (int rep = 0; rep < reps; ++rep) {
    const uint64_t seed = 42, ep = 1000 + static_cast<uint64_t>(rep);
    std::vector<float> o1, o8;
    reset_slot(w1, 0, seed, ep, &o1);
    uint64_t other_ep = 5000 + 100 * static_cast<uint64_t>(rep);
    for (uint32_t i = 0; i < 8; ++i) {
      if (i == 5) continue;
      reset_slot(w8, i, seed + i, other_ep++);
    }
    reset_slot(w8, 5, seed, ep, &o8);
    CHECK(o1 == o8, "rep %d: initial observations differ", rep);
    std::mt19937_64 rng(99 + static_cast<uint64_t>(rep));
    std::mt19937_64 rng_other(7 + static_cast<uint64_t>(rep));
    int steps = 0, diffs = 0;
    for (;;) {
      const int32_t a = rng() % 3 == 0 ? static_cast<int32_t>(rng() % w1.n_actions()) : w1.pilot_action(0);
      // interleave: the other slots of w8 step before and after slot 5
      StepOut so;
      for (uint32_t i = 0; i < 8; ++i) {
        if (i == 5) continue;
        if (!w8.slot(i).live) reset_slot(w8, i, seed + i, other_ep++);
        if (i < 5) step_slot(w8, i, static_cast<int32_t>(rng_other() % w8.n_actions()), so);
      }
      StepOut s1, s8;
      step_slot(w1, 0, a, s1);
      step_slot(w8, 5, a, s8);
      for (uint32_t i = 6; i < 8; ++i) step_slot(w8, i, static_cast<int32_t>(rng_other() % w8.n_actions()), so);
      ++steps;
      const bool same = s1.obs == s8.obs && std::memcmp(&s1.reward, &s8.reward, sizeof(float)) == 0 &&
                        s1.term == s8.term && s1.trunc == s8.trunc &&
                        std::memcmp(&s1.info, &s8.info, sizeof(uj_info_t)) == 0 &&
                        w1.slot(0).pos == w8.slot(5).pos && ledgers_equal(w1.slot(0).ledger, w8.slot(5).ledger);
      if (!same) {
        if (++diffs <= 3) std::printf("# rep %d: slot 5 of 8 differs from slot 0 of 1 at step %d\n", rep, steps);
      }
      if (s1.info.done || s8.info.done) break;
    }
    CHECK(diffs == 0, "rep %d: %d of %d steps differ", rep, diffs, steps);
  }
}

// ------------------------------------------------------------ 3. periodic jammer
static bool expected_on(double t, double phase, double on_s) {
  double u = std::fmod(t - phase, 60.0);
  if (u < 0.0) u += 60.0;
  return u < on_s;
}

static void test_periodic() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj_config_t cfg = default_config();
  cfg.jammer_kind = UJ_JAMMER_PERIODIC;
  cfg.jammer_pos_m[0] = 10.0f;
  cfg.jammer_pos_m[1] = -10.0f;
  const float on_times[2] = {50.0f, 40.0f};
  const float powers[2] = {4e-4f, 5e-4f};
  int n_on = 0, n_off = 0, n_edge = 0;
  for (int c = 0; c < 2; ++c) {
    cfg.jammer_on_s = on_times[c];
    cfg.jammer_power_w = powers[c];
    uj::World w(scn, cfg, 1);
    for (int e = 0; e < 20; ++e) {
      reset_slot(w, 0, 3, static_cast<uint64_t>(e));
      const uj::Slot& s = w.slot(0);
      const double phase = s.ep.periodic_phase_s, on_s = on_times[c];
      std::vector<double> ts;
      for (int minute = -1; minute <= 3; ++minute) {
        const double base = phase + 60.0 * minute;
        for (double off : {-0.05, -0.01, -0.001, 0.0, 0.001, 0.01, 0.05, 1.0, on_s / 2}) ts.push_back(base + off);
        for (double off : {-0.05, -0.01, -0.001, 0.0, 0.001, 0.01, 0.05}) ts.push_back(base + on_s + off);
      }
      for (int k = 0; k <= 300; ++k) ts.push_back(k * 0.7);
      const Vec2 jpos(cfg.jammer_pos_m[0], cfg.jammer_pos_m[1]);
      const Vec2 p(-3.0f, 7.0f);
      const double dx = p.x() - jpos.x(), dy = p.y() - jpos.y();
      const float d = static_cast<float>(std::sqrt(dx * dx + dy * dy));
      const float want_i = uavjam_jammer_interference_w(powers[c], scn.path_loss_exp, d, scn.altitude_m, 0.0f);
      for (double t : ts) {
        if (t < 0.0) continue;
        const float tf = static_cast<float>(t);
        // expected from the time actually passed (the float), in double; within
        // 1e-4 s of an edge (a few float ulps of t - phase) either answer is accepted
        const bool want = expected_on(static_cast<double>(tf), phase, on_s);
        if (expected_on(static_cast<double>(tf) - 1e-4, phase, on_s) != want ||
            expected_on(static_cast<double>(tf) + 1e-4, phase, on_s) != want) {
          ++n_edge;
          continue;
        }
        const bool got = w.jammer_on(s, tf);
        CHECK(got == want, "on %g s, phase %.9g, t %.9g: jammer_on %d, want %d", on_s, phase, static_cast<double>(tf), got, want);
        const float iw = w.interference_w(s, p, tf, jpos);
        if (want) {
          ++n_on;
          CHECK(std::fabs(iw - want_i) <= 1e-6f * want_i, "t %.3f: interference %g, want %g", t, iw, want_i);
        } else {
          ++n_off;
          CHECK(iw == 0.0f, "t %.3f: interference %g while off", t, iw);
        }
      }
    }
  }
  std::printf("# periodic: %d samples on, %d off, %d within 1e-4 s of an edge not judged\n", n_on, n_off, n_edge);
  CHECK(n_on > 100 && n_off > 100, "on %d, off %d samples", n_on, n_off);

  // The radio report follows the schedule too: hover and compare the interference the
  // onboard observation was given with the jammer state (via the measured in_w).
  cfg.jammer_on_s = 50.0f;
  cfg.jammer_power_w = 4e-4f;
  uj::World w(scn, cfg, 1);
  reset_slot(w, 0, 5, 1);
  const double phase = w.slot(0).ep.periodic_phase_s;
  StepOut o;
  int on_steps = 0;
  for (int k = 0; k < 120; ++k) {
    step_slot(w, 0, UAVJAM_ACTION_HOVER, o);
    if (expected_on(w.slot(0).t_s, phase, 50.0)) ++on_steps;
    if (o.info.done) break;
  }
  CHECK(on_steps >= 95 && on_steps <= 105, "%d of 120 hover steps with the jammer on (want ~100)", on_steps);
}

// ------------------------------------------------------------ 4. deadline / horizon
static void test_horizon() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  for (float deadline : {100.0f, 200.0f}) {
    uj_config_t cfg = default_config();
    cfg.deadline_s = deadline;
    uj::World w(scn, cfg, 1);
    const int want_steps = static_cast<int>(std::lround(scn.horizon_factor * deadline / scn.dt_s));
    for (int e = 0; e < 3; ++e) {
      reset_slot(w, 0, 11, static_cast<uint64_t>(e));
      StepOut o;
      int k = 0, early_end = 0;
      double ret = 0.0;
      for (;;) {
        step_slot(w, 0, UAVJAM_ACTION_HOVER, o);
        ++k;
        ret += o.reward;
        if (o.info.done) break;
        if (o.term || o.trunc) ++early_end;
        if (k > 10 * want_steps) break;
      }
      CHECK(early_end == 0, "deadline %g: terminated/truncated without done", deadline);
      CHECK(k == want_steps, "deadline %g episode %d: ended after %d steps, want %d", deadline, e, k, want_steps);
      CHECK(o.trunc == 1 && o.term == 0, "deadline %g: truncated %d terminated %d", deadline, o.trunc, o.term);
      CHECK(o.info.steps == want_steps, "info.steps %d", o.info.steps);
      CHECK(std::fabs(o.info.t_s - want_steps * scn.dt_s) < 1e-3f, "info.t_s %g", o.info.t_s);
      CHECK(o.info.arrived == 0 && o.info.on_time == 0 && o.info.done == 1, "arrived %d on_time %d done %d",
            o.info.arrived, o.info.on_time, o.info.done);
      CHECK(o.info.seed == 11 && o.info.episode == static_cast<uint64_t>(e), "info seed/episode");
      CHECK(std::fabs(o.info.ret - ret) <= 1e-3 * std::max(1.0, std::fabs(ret)), "info.ret %g, sum %g",
            o.info.ret, ret);
      CHECK(w.slot(0).pos == w.slot(0).ep.start, "hovering moved the UAV");
      CHECK(!w.slot(0).live, "slot still live after the horizon");
    }
  }
}

// ------------------------------------------------------------ 5. reward terms
static void test_rewards() {
  const uj::Scenario base = uj::load_scenario(kScenario);
  const std::string p_noother = temp_scenario("noother", [](nlohmann::json& j) { j["other_uavs"]["count"] = 0; });
  const std::string p_nodata = temp_scenario("nodata", [](nlohmann::json& j) {
    j["other_uavs"]["count"] = 0;
    j["nodes"]["data_per_node"] = 0.0;
  });
  const uj::Scenario s_noother = uj::load_scenario(p_noother), s_nodata = uj::load_scenario(p_nodata);
  CHECK(s_noother.n_other == 0 && s_nodata.data_per_node == 0.0f, "temporary scenarios loaded");
  const uj_config_t cfg = default_config();
  const double a1 = base.a1_data, a3 = base.a3_nfz, a5 = base.a5_goal, a6 = base.a6_step;

  // (a) step penalty alone: default data, no other UAVs, an episode whose nearest node is
  // far out of reach of the start; hover for 30 s (well before the time term starts).
  {
    uj::World w(s_noother, cfg, 1);
    int found = 0;
    for (uint64_t e = 0; e < 200 && found < 3; ++e) {
      const uj::Episode ep = w.make_episode(21, e);
      double dn = 1e30;
      for (int n = 0; n < ep.n_nodes; ++n) {
        const double dx = ep.nodes[n].x() - ep.start.x(), dy = ep.nodes[n].y() - ep.start.y();
        dn = std::min(dn, std::sqrt(dx * dx + dy * dy));
      }
      if (dn < 25.0) continue;
      ++found;
      reset_slot(w, 0, 21, e);
      StepOut o;
      for (int k = 0; k < 30; ++k) {
        step_slot(w, 0, UAVJAM_ACTION_HOVER, o);
        CHECK(static_cast<double>(o.reward) == -static_cast<double>(static_cast<float>(a6)),
              "episode %llu step %d: hover reward %.9g, want %.9g", (unsigned long long)e, k, o.reward, -a6);
      }
      CHECK(o.info.collected == 0.0f, "collected %g while hovering far from nodes", o.info.collected);
    }
    CHECK(found == 3, "found %d episodes with no node within 25 m of the start", found);
  }
  // (b) the same with no data at all (data_per_node 0), and (c) the time term past the deadline
  {
    uj::World w(s_nodata, cfg, 1);
    reset_slot(w, 0, 22, 0);
    StepOut o;
    int n_time = 0, n_pure = 0;
    for (;;) {
      step_slot(w, 0, UAVJAM_ACTION_HOVER, o);
      const uj::Slot& s = w.slot(0);
      const double tt = time_term(base, cfg.deadline_s, s.t_s, s.pos, s.ep.goal);
      const double want = -a6 + tt;
      if (tt != 0.0) ++n_time; else ++n_pure;
      CHECK(std::fabs(o.reward - want) <= 1e-4 * std::max(1.0, std::fabs(want)), "t %g: reward %.7g, want %.7g",
            s.t_s, o.reward, want);
      if (o.info.done) break;
    }
    CHECK(n_time >= 50 && n_pure >= 30, "time term active in %d steps, absent in %d", n_time, n_pure);
    CHECK(o.info.collected == 0.0f, "collected %g with no data", o.info.collected);
  }
  // (d) pilot episodes without other UAVs: every step's reward is a1 x (ledger drop)
  // - a3 [NFZ] + time term + a5 [arrival] - a6; the final step includes a5.
  {
    uj::World w(s_noother, cfg, 1);
    const int eps = UJ_TEST_ASAN ? 30 : 60;
    int arrivals = 0, data_steps = 0, bad = 0;
    for (int e = 0; e < eps; ++e) {
      reset_slot(w, 0, 23, static_cast<uint64_t>(e));
      StepOut o;
      int prev_nfz = 0;
      for (;;) {
        const uavjam_ledger_t before = w.slot(0).ledger;
        const double onboard_before = ledger_sum(w.slot(0).ctx.ledger);
        step_slot(w, 0, w.pilot_action(0), o);
        const uj::Slot& s = w.slot(0);
        const double drop = ledger_sum(before) - ledger_sum(s.ledger);
        const double onboard_drop = onboard_before - ledger_sum(s.ctx.ledger);
        if (drop > 0.0) ++data_steps;
        const int nfz = o.info.n_nfz - prev_nfz;
        prev_nfz = o.info.n_nfz;
        const double dgx = static_cast<double>(s.ep.goal.x()) - s.pos.x(),
                     dgy = static_cast<double>(s.ep.goal.y()) - s.pos.y();
        const bool arrived = std::sqrt(dgx * dgx + dgy * dgy) <= base.arrival_radius_m;
        const double want = a1 * drop - a3 * nfz + time_term(base, cfg.deadline_s, s.t_s, s.pos, s.ep.goal) +
                            (arrived && (!base.goal_reward_on_time_only || s.t_s <= cfg.deadline_s + 1e-4f) ? a5 : 0.0) - a6;
        const bool ok = std::fabs(o.reward - want) <= 1e-4 * std::max(1.0, std::fabs(want)) &&
                        std::fabs(onboard_drop - drop) <= 1e-6 && (arrived == (o.term != 0));
        if (!ok) {
          ++bad;
          if (bad <= 5) {
            std::printf("# episode %d t %g: reward %.7g want %.7g (drop %.6g nfz %d arrived %d term %d)\n", e,
                        s.t_s, o.reward, want, drop, nfz, arrived, o.term);
          }
        }
        if (o.info.done) break;
      }
      if (o.term) {
        ++arrivals;
        CHECK(o.info.arrived == 1, "episode %d: terminated without info.arrived", e);
        CHECK(o.reward >= a5 - a6 - a3 - 60.0 * base.a4_time, "episode %d: final reward %g lacks the goal reward",
              e, o.reward);
        CHECK(o.info.on_time == (o.info.t_s <= cfg.deadline_s + 1e-4f ? 1 : 0), "episode %d: on_time %d at %g s",
              e, o.info.on_time, o.info.t_s);
      }
      CHECK(std::fabs(o.info.collected - (o.info.total - ledger_sum(w.slot(0).ledger))) <= 1e-3,
            "episode %d: collected %g, total %g, remaining %g", e, o.info.collected, o.info.total,
            ledger_sum(w.slot(0).ledger));
    }
    CHECK(bad == 0, "%d steps with a reward that does not decompose", bad);
    CHECK(arrivals >= eps * 8 / 10, "pilot arrived in %d of %d episodes", arrivals, eps);
    CHECK(data_steps > 0, "no data collected by the pilot");
  }
}

// ------------------------------------------------------------ 6. NFZ and collisions
static bool segment_enters(const uj::Rect& r, double x0, double y0, double x1, double y1) {
  const int N = 2000;
  for (int k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) / N;
    if (inside_rect(r, x0 + (x1 - x0) * t, y0 + (y1 - y0) * t)) return true;
  }
  return false;
}

static void test_nfz_collisions() {
  // start and goal on the diagonal, an NFZ right in front of the start on it
  const std::string p_nfz = temp_scenario("nfz", [](nlohmann::json& j) {
    j["other_uavs"]["count"] = 0;
    j["nodes"]["data_per_node"] = 0.0;
    j["typical_uav"]["start_area_m"] = {{"min", {-46.0, -46.0}}, {"max", {-44.0, -44.0}}};
    j["typical_uav"]["goal_area_m"] = {{"min", {44.0, 44.0}}, {"max", {46.0, 46.0}}};
    nlohmann::json zone = {{"min", {-38.0, -38.0}}, {"max", {-32.0, -32.0}}};
    j["no_fly_zones_m"].push_back(zone);
  });
  const uj::Scenario scn = uj::load_scenario(p_nfz);
  CHECK(scn.nfz.size() == 3, "temporary scenario has %zu NFZs", scn.nfz.size());
  const uj_config_t cfg = default_config();
  uj::World w(scn, cfg, 1);
  int total_nfz = 0;
  for (int e = 0; e < 5; ++e) {
    reset_slot(w, 0, 31, static_cast<uint64_t>(e));
    StepOut o;
    int want_nfz = 0;
    for (int k = 0; k < 20; ++k) {
      const Vec2 p0 = w.slot(0).pos;
      step_slot(w, 0, straight_action(w, 0), o);
      const uj::Slot& s = w.slot(0);
      bool in = false;
      for (const uj::Rect& r : scn.nfz) in = in || segment_enters(r, p0.x(), p0.y(), s.pos.x(), s.pos.y());
      want_nfz += in ? 1 : 0;
      const double want_r = -scn.a6_step - (in ? scn.a3_nfz : 0.0) +
                            time_term(scn, cfg.deadline_s, s.t_s, s.pos, s.ep.goal);
      CHECK(std::fabs(o.reward - want_r) <= 1e-4, "episode %d step %d: reward %g, want %g (in NFZ %d)", e, k,
            o.reward, want_r, in);
      if (o.info.done) break;
    }
    CHECK(want_nfz >= 2, "episode %d: the straight flight crossed the NFZ in only %d steps", e, want_nfz);
    CHECK(o.info.n_nfz == want_nfz, "episode %d: n_nfz %d, want %d", e, o.info.n_nfz, want_nfz);
    CHECK(o.info.n_collisions == 0, "episode %d: %d collisions with no other UAVs", e, o.info.n_collisions);
    total_nfz += o.info.n_nfz;
  }
  CHECK(total_nfz > 0, "no NFZ entries at all");

  // other UAVs 0: no collision is ever recorded, whatever the actions
  const std::string p_noother = temp_scenario("noother2", [](nlohmann::json& j) { j["other_uavs"]["count"] = 0; });
  const uj::Scenario s0 = uj::load_scenario(p_noother);
  uj::World w0(s0, cfg, 1);
  std::mt19937_64 rng(5);
  const int eps = UJ_TEST_ASAN ? 100 : 200;
  int collisions = 0;
  for (int e = 0; e < eps; ++e) {
    reset_slot(w0, 0, 32, static_cast<uint64_t>(e));
    StepOut o;
    for (;;) {
      const int32_t a = (e % 2) ? static_cast<int32_t>(rng() % w0.n_actions()) : w0.pilot_action(0);
      step_slot(w0, 0, a, o);
      if (o.info.done) break;
    }
    collisions += o.info.n_collisions;
  }
  CHECK(collisions == 0, "%d collisions recorded with no other UAVs", collisions);
  std::remove(p_nfz.c_str());
  std::remove(p_noother.c_str());
}

int main() {
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("# build: %s\n", UJ_TEST_ASAN ? "sanitizers (fewer episodes)" : "release");
  const struct CMUnitTest tests[] = {
      WT_TEST("ledger: onboard == world bit for bit (no jammer, HST, continuous jammer)", test_ledger),
      WT_TEST("episode generation: reproducible, constraints, batch-position independence", test_episodes),
      WT_TEST("periodic jammer: on during [phase, phase + on_s) of every 60 s", test_periodic),
      WT_TEST("deadline and horizon: hover-only episodes truncate at horizon_factor x deadline", test_horizon),
      WT_TEST("reward terms: step, time, goal, data", test_rewards),
      WT_TEST("no-fly zones counted; no collisions without other UAVs", test_nfz_collisions),
  };
  const int failed = cmocka_run_group_tests_name("world", tests, nullptr, nullptr);
  for (const char* tag : {"noother", "nodata"}) {
    const std::string p = "/tmp/test_world_" + std::to_string(static_cast<long>(getpid())) + "_" + tag + ".json";
    std::remove(p.c_str());
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("# wall %.2f s\n", secs);
  return failed;
}
