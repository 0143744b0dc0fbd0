// Checks the UAV jammer agent of firmware_sim/world (uj_config_t.jammer_agent, uj_world_step_jammer):
// sizes and refusals of the C ABI, every reward term against hand-computed values (the pure
// World::jammer_reward and a step on a situation built by hand, with the SINR worked out here from
// the channel formulas in double), the sign of the closing term, landing, collisions at its own
// height, the area as a wall under random actions, observations in range, bit-identical determinism
// for a seed (and across batch sizes), and the typical UAV flying its onboard policy (actions NULL).
//
// Usage: test_jammer_agent   (run from the repo root: it reads firmware_sim/world/scenario_default.json)
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "capi.h"
#include "scenario.hpp"
#include "world.hpp"

using uj::Vec2;

static const char* kScenario = "firmware_sim/world/scenario_default.json";

#include "cmocka_cxx.hpp"

static uj_config_t agent_config() {
  uj_config_t cfg;
  if (uj_config_default(kScenario, &cfg) != 0) throw std::runtime_error(uj_world_last_error());
  cfg.jammer_kind = UJ_JAMMER_UAV;
  cfg.jammer_power_w = 1e-3f / 3.0f;
  cfg.jammer_agent = 1;
  return cfg;
}

// Batched outputs of one uj_world_step_jammer / World::step_jammer.
struct Out {
  std::vector<float> obs, jobs, rew, jrew;
  std::vector<uint8_t> te, tr, jte, jtr;
  std::vector<uj_info_t> info;
  std::vector<uj_jammer_info_t> jinfo;
  explicit Out(const uj::World& w)
      : obs(w.n_envs() * w.obs_size()), jobs(w.n_envs() * w.jobs_size()), rew(w.n_envs()), jrew(w.n_envs()),
        te(w.n_envs()), tr(w.n_envs()), jte(w.n_envs()), jtr(w.n_envs()), info(w.n_envs()), jinfo(w.n_envs()) {}
};
static void step(uj::World& w, uint32_t i, int32_t a, int32_t ja, Out& o) {
  w.step_jammer(i, a, ja, o.obs.data() + i * w.obs_size(), o.rew.data(), o.te.data(), o.tr.data(), o.info.data(),
                o.jobs.data(), o.jrew.data(), o.jte.data(), o.jtr.data(), o.jinfo.data());
}
static std::vector<float> reset(uj::World& w, uint32_t i, uint64_t seed, uint64_t ep) {
  std::vector<float> obs(w.obs_size());
  w.reset(i, seed, ep, obs.data());
  return obs;
}
static int32_t jaction(const uj::World& w, uint32_t level, uint32_t k) {
  uint32_t a = 0;
  if (uavjam_actions_encode(&w.jammer_actions(), level, k, &a) != UAVJAM_OK) throw std::runtime_error("encode");
  return static_cast<int32_t>(a);
}

// ------------------------------------------------------------ C ABI: sizes, refusals
static void test_abi() {
  uj_config_t cfg = agent_config();
  uj_world_t* w = uj_world_create(kScenario, &cfg, 2);
  CHECK(w != nullptr, "create: %s", uj_world_last_error());
  if (!w) return;
  CHECK(uj_world_jammer_obs_size(w) == UAVJAM_FEAT_N_JAMMER && UAVJAM_FEAT_N_JAMMER == 164, "jammer obs size %u",
        uj_world_jammer_obs_size(w));
  CHECK(uj_world_jammer_n_actions(w) == 37, "jammer actions %u", uj_world_jammer_n_actions(w));
  CHECK(uj_world_obs_size(w) == 149 && uj_world_n_actions(w) == 37, "the typical UAV's sizes unchanged");
  std::vector<uint64_t> seeds{7, 7}, eps{0, 1};
  std::vector<float> obs(2 * 149), jobs(2 * 164), rew(2), jrew(2);
  std::vector<uint8_t> te(2), tr(2), jte(2), jtr(2);
  std::vector<uj_info_t> inf(2);
  std::vector<uj_jammer_info_t> jinf(2);
  CHECK(uj_world_reset(w, seeds.data(), eps.data(), nullptr, obs.data()) == 0, "reset");
  CHECK(uj_world_jammer_obs(w, jobs.data()) == 0, "jammer obs: %s", uj_world_last_error());
  CHECK(jobs[0] > 0.0f, "first jammer obs written (distance to its goal %g)", jobs[0]);
  std::vector<int32_t> a{0, 0}, ja{0, 37};
  CHECK(uj_world_step(w, a.data(), nullptr, obs.data(), rew.data(), te.data(), tr.data(), inf.data()) == -1 &&
            std::string(uj_world_last_error()).find("uj_world_step_jammer") != std::string::npos,
        "uj_world_step refused with an agent: %s", uj_world_last_error());
  CHECK(uj_world_step_jammer(w, a.data(), ja.data(), obs.data(), rew.data(), te.data(), tr.data(), inf.data(),
                             jobs.data(), jrew.data(), jte.data(), jtr.data(), jinf.data()) == -1 &&
            std::string(uj_world_last_error()).find("jammer action 37") != std::string::npos,
        "jammer action out of range refused: %s", uj_world_last_error());
  CHECK(uj_world_step_jammer(w, nullptr, ja.data(), obs.data(), rew.data(), te.data(), tr.data(), inf.data(),
                             jobs.data(), jrew.data(), jte.data(), jtr.data(), jinf.data()) == -1,
        "actions NULL without a policy refused");
  CHECK(inf[0].steps == 0, "all or nothing: nothing was stepped");
  ja[1] = 5;
  CHECK(uj_world_step_jammer(w, a.data(), ja.data(), obs.data(), rew.data(), te.data(), tr.data(), inf.data(),
                             jobs.data(), jrew.data(), jte.data(), jtr.data(), jinf.data()) == 0 &&
            inf[0].steps == 1 && jinf[1].steps == 1,
        "step: %s", uj_world_last_error());
  uj_world_destroy(w);

  uj_config_t plain;
  CHECK(uj_config_default(kScenario, &plain) == 0 && plain.jammer_agent == 0 && plain.jammer_deadline_s == 150.0f,
        "defaults: no agent, deadline from uav_jammer.deadline_s");
  w = uj_world_create(kScenario, &plain, 1);
  CHECK(w && uj_world_jammer_obs_size(w) == 0 && uj_world_jammer_n_actions(w) == 0 &&
            uj_world_jammer_obs(w, jobs.data()) == -1,
        "no agent: sizes 0, obs refused");
  uj_world_destroy(w);
  plain.jammer_agent = 1;  // without a UAV jammer
  CHECK(uj_world_create(kScenario, &plain, 1) == nullptr &&
            std::string(uj_world_last_error()).find("UJ_JAMMER_UAV") != std::string::npos,
        "agent without UJ_JAMMER_UAV refused: %s", uj_world_last_error());
}

// ------------------------------------------------------------ reward terms (pure)
static void test_reward_terms_by_hand() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj::World w(scn, agent_config(), 1);
  auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(1.0, std::fabs(b)); };
  uj::JammerStep js;
  js.left_s = 100.0f;
  js.dgoal_m = 30.0f;  // 10 s of flight: no time term
  js.sinr_next = 2.0f;
  uj::JammerReward r = w.jammer_reward(js);
  CHECK(near(r.sinr, 2.5) && near(r.total, 2.5), "5 / 2 = 2.5 above the floor: %g", r.sinr);
  js.sinr_next = 0.4f;
  CHECK(w.jammer_reward(js).sinr == 0.0f, "below the floor 0.5: nothing");
  js.sinr_next = 0.5f;
  CHECK(w.jammer_reward(js).sinr == 0.0f, "at the floor: nothing (strictly above)");
  js.sinr_next = -1.0f;
  CHECK(w.jammer_reward(js).total == 0.0f, "no node scheduled: nothing");
  js.d0_m = 10.0f;
  js.d1_m = 7.0f;
  CHECK(near(w.jammer_reward(js).closing, 3.0), "closing 10 -> 7 m: +3");
  std::swap(js.d0_m, js.d1_m);
  CHECK(near(w.jammer_reward(js).closing, -3.0), "opening 7 -> 10 m: -3");
  js.d0_m = js.d1_m = 0.0f;
  js.dmin_m = -0.5f;
  CHECK(near(w.jammer_reward(js).collision, -30.0), "overlap: -alpha2");
  js.dmin_m = 1.5f;
  CHECK(near(w.jammer_reward(js).collision, -15.0), "half the 3 m buffer: -15");
  js.dmin_m = 3.5f;
  CHECK(w.jammer_reward(js).collision == 0.0f, "beyond the buffer: 0");
  js.dmin_m = INFINITY;
  js.nfz = true;
  CHECK(near(w.jammer_reward(js).nfz, -20.0), "no-fly: -20");
  js.nfz = false;
  js.left_s = 10.0f;
  js.dgoal_m = 60.0f;
  CHECK(near(w.jammer_reward(js).time, -5.0), "time: 0.5 x (10 - 60 / 3) = -5: %g", w.jammer_reward(js).time);
  js.left_s = 5.0f;
  js.dgoal_m = 1.0f;
  js.arrived = true;
  r = w.jammer_reward(js);
  CHECK(near(r.goal, 20.0) && r.time == 0.0f, "arrival on time: +20");
  js.left_s = -3.0f;
  r = w.jammer_reward(js);
  CHECK(r.goal == 0.0f && near(r.time, 0.5 * (-3.0 - 1.0 / 3.0)), "late arrival: no goal, the time term");
}

// ------------------------------------------------------------ a step on a situation built by hand
static double rx_w(double p, double d, double h) { return p * h / std::pow(d * d + h * h, 1.5); }

static void test_step_by_hand() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  const uj_config_t cfg = agent_config();
  uj::World w(scn, cfg, 1);
  Out o(w);
  reset(w, 0, 11, 3);
  uj::Slot& s = w.slot_for_test(0);
  // the jammer 6 m east of the typical UAV, heading west (towards it); both hover
  s.jpos = s.pos + Vec2(6.0f, 0.0f);
  s.jheading = Vec2(-1.0f, 0.0f);
  s.ep.jgoal = s.jpos + Vec2(0.0f, 30.0f);
  const Vec2 p = s.pos, jp = s.jpos;
  step(w, 0, 0, 0, o);
  CHECK(s.pos == p && s.jpos == jp, "both hovered");
  // S^V at t+1 from the channel formulas: nearest active node scheduled, jammer 6 m away, 20 m below
  double best = 0.0;
  for (int n = 0; n < s.ep.n_nodes; ++n) best = std::max(best, rx_w(scn.node_power_w, (s.ep.nodes[n] - p).norm(), 50.0));
  const double i_j = cfg.jammer_power_w * 20.0 / std::pow(36.0 + 400.0, 1.5);
  const double sinr = best / (scn.noise_w + i_j);
  double want = sinr > 0.5 ? 5.0 / sinr : 0.0;
  const double left = 150.0 - 1.0, tmin = 30.0 / 3.0;
  if (left < tmin) want += 0.5 * (left - tmin);
  CHECK(std::fabs(o.jrew[0] - want) <= 1e-4 * std::max(1.0, want), "reward %.7g, by hand %.7g (S %.5g)", o.jrew[0], want,
        sinr);
  CHECK(std::fabs(o.jinfo[0].sinr_return - (sinr > 0.5 ? 5.0 / sinr : 0.0)) < 1e-4, "sinr term in the info");
  CHECK(o.jinfo[0].closing_return == 0.0f && std::fabs(o.jinfo[0].min_dist_m - 6.0f) < 1e-5f, "no closing, 6 m");
  // the closing term's sign: full speed straight ahead (west, towards the UAV): 6 -> 3 m
  step(w, 0, 0, jaction(w, 3, 4), o);
  CHECK(std::fabs((s.jpos - p).norm() - 3.0f) < 1e-4f, "3 m after flying at it: %g", (s.jpos - p).norm());
  CHECK(std::fabs(o.jinfo[0].closing_return - 3.0f) < 1e-4f, "closing +3: %g", o.jinfo[0].closing_return);
  // and away: turn by the full 60 deg twice and fly; the distance grows and the term is negative
  const float before = o.jinfo[0].closing_return;
  s.jheading = Vec2(1.0f, 0.0f);
  step(w, 0, 0, jaction(w, 3, 4), o);
  CHECK(o.jinfo[0].closing_return - before < -2.9f, "flying away: %g", o.jinfo[0].closing_return - before);
  CHECK(o.jinfo[0].n_collisions == 0 && o.jinfo[0].n_nfz == 0, "20 m apart in height: no collision");
}

// ------------------------------------------------------------ landing, collisions at its height, the wall
static void test_landing_and_silence() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj::World w(scn, agent_config(), 1);
  Out o(w);
  reset(w, 0, 5, 1);
  uj::Slot& s = w.slot_for_test(0);
  s.jpos = s.ep.jgoal + Vec2(1.0f, 0.0f);  // inside its 2.5 m arrival radius
  step(w, 0, 0, 0, o);
  CHECK(s.jlanded && o.jinfo[0].landed == 1 && o.jinfo[0].on_time == 1, "landed on time");
  const uj::JammerReward g = w.jammer_reward([&] {
    uj::JammerStep js;
    js.arrived = true;
    js.left_s = 149.0f;
    js.dgoal_m = 1.0f;
    return js;
  }());
  CHECK(g.goal == 20.0f, "goal +20");
  CHECK(std::fabs(s.radio.in_w - scn.noise_w) < 1e-12f, "a landed jammer is silent: in_w %g", s.radio.in_w);
  const Vec2 jp = s.jpos;
  step(w, 0, 0, jaction(w, 3, 4), o);
  CHECK(o.jrew[0] == 0.0f && s.jpos == jp, "after landing: no motion, reward 0");
  CHECK(o.jte[0] == 0 && o.jtr[0] == 0, "the slot goes on (the typical UAV's episode)");
}

static void test_collision_at_its_height() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj_config_t cfg = agent_config();
  cfg.jammer_altitude_m = scn.altitude_m;  // at the typical UAV's height
  uj::World w(scn, cfg, 1);
  CHECK(w.jammer_same_height(), "same height");
  Out o(w);
  reset(w, 0, 5, 2);
  uj::Slot& s = w.slot_for_test(0);
  s.jpos = s.pos + Vec2(2.0f, 0.0f);  // clearance 2 - 3 = -1 m
  s.ep.jgoal = s.jpos + Vec2(30.0f, 0.0f);
  step(w, 0, 0, 0, o);
  CHECK(o.jinfo[0].n_collisions == 1, "collision counted");
  CHECK(std::fabs(o.jrew[0] - o.jinfo[0].sinr_return - o.jinfo[0].closing_return + 30.0f) < 1e-4f,
        "reward = SINR term + closing - 30: %g", o.jrew[0]);
  // the typical UAV is in its observation as a sensed neighbour (2 m away)
  CHECK(s.jobs[UAVJAM_FEAT_OFF_NB] == 1.0f && std::fabs(s.jobs[UAVJAM_FEAT_OFF_NB + 5] - 2.0f / 25.0f) < 1e-6f,
        "neighbour block: present, distance 2 m / 25");
  uj::World w2(scn, agent_config(), 1);  // at 30 m: nobody at its height
  Out o2(w2);
  reset(w2, 0, 5, 2);
  w2.slot_for_test(0).jpos = w2.slot(0).pos + Vec2(2.0f, 0.0f);
  step(w2, 0, 0, 0, o2);
  CHECK(o2.jinfo[0].n_collisions == 0 && w2.slot(0).jobs[UAVJAM_FEAT_OFF_NB] == 0.0f, "20 m below: no neighbour");
}

static void test_random_actions_stay_in_the_area() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  const uint32_t n = 8;
  uj::World w(scn, agent_config(), n);
  Out o(w);
  std::mt19937 rng(42);
  std::uniform_int_distribution<int32_t> ua(0, static_cast<int32_t>(w.n_actions()) - 1),
      uja(0, static_cast<int32_t>(w.jn_actions()) - 1);
  long steps = 0, walled = 0, outside = 0, bad_obs = 0, ended = 0;
  uint64_t ep = 0;
  for (uint32_t i = 0; i < n; ++i) reset(w, i, 99, ep++);
  for (int t = 0; t < 3000; ++t) {
    for (uint32_t i = 0; i < n; ++i) {
      if (!w.slot(i).live) {
        reset(w, i, 99, ep++);
        ++ended;
      }
      step(w, i, ua(rng), uja(rng), o);
      ++steps;
      const uj::Slot& s = w.slot(i);
      if (!(s.jpos.x() >= scn.area.min[0] && s.jpos.x() <= scn.area.max[0] && s.jpos.y() >= scn.area.min[1] &&
            s.jpos.y() <= scn.area.max[1])) {
        ++outside;
      }
      for (float x : s.jobs) bad_obs += !(std::isfinite(x) && x >= -4.0f && x <= 4.0f);
      walled = std::max<long>(walled, o.jinfo[i].n_nfz);
      if (o.jte[i] || o.jtr[i]) CHECK(o.info[i].done == 1, "jammer done only with the slot");
    }
  }
  std::printf("# %ld steps, %ld episodes ended, most no-fly/wall steps in one episode %ld\n", steps, ended, walled);
  CHECK(outside == 0, "%ld steps ended outside the area", outside);
  CHECK(bad_obs == 0, "%ld jammer features non-finite or outside [-4, 4]", bad_obs);
  CHECK(walled > 0, "random actions did reach the wall (and were penalised)");
  CHECK(ended > 0, "episodes ended and were reset");
}

// ------------------------------------------------------------ determinism
static std::vector<float> run_trace(uint32_t n_envs, uint32_t slot, uint64_t seed, uint64_t episode) {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj::World w(scn, agent_config(), n_envs);
  Out o(w);
  std::vector<float> trace;
  for (uint32_t i = 0; i < n_envs; ++i) reset(w, i, seed, i == slot ? episode : episode + 100 + i);
  const std::vector<float>& j0 = w.slot(slot).jobs.size() ? std::vector<float>(w.slot(slot).jobs.begin(), w.slot(slot).jobs.end()) : trace;
  trace.insert(trace.end(), j0.begin(), j0.end());
  std::mt19937 rng(static_cast<uint32_t>(seed));
  for (int t = 0; t < 200 && w.slot(slot).live; ++t) {
    const int32_t a = static_cast<int32_t>(rng() % w.n_actions()), ja = static_cast<int32_t>(rng() % w.jn_actions());
    for (uint32_t i = 0; i < n_envs; ++i) {
      if (!w.slot(i).live) continue;
      step(w, i, i == slot ? a : (a + 1) % 37, i == slot ? ja : (ja + 3) % 37, o);
    }
    const float* ob = o.obs.data() + slot * w.obs_size();
    trace.insert(trace.end(), ob, ob + w.obs_size());
    trace.insert(trace.end(), w.slot(slot).jobs.begin(), w.slot(slot).jobs.end());
    trace.push_back(o.rew[slot]);
    trace.push_back(o.jrew[slot]);
    trace.push_back(w.slot(slot).jpos.x());
    trace.push_back(w.slot(slot).jpos.y());
  }
  return trace;
}

static void test_determinism() {
  const std::vector<float> a = run_trace(1, 0, 1234, 7), b = run_trace(1, 0, 1234, 7), c = run_trace(4, 2, 1234, 7),
                           d = run_trace(1, 0, 1234, 8);
  CHECK(a.size() > 1000, "trace of %zu values", a.size());
  CHECK(a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0, "bit-identical rerun");
  CHECK(a.size() == c.size() && std::memcmp(a.data(), c.data(), a.size() * sizeof(float)) == 0,
        "bit-identical in slot 2 of a batch of 4");
  CHECK(a.size() != d.size() || std::memcmp(a.data(), d.data(), a.size() * sizeof(float)) != 0, "another episode differs");
  // the jammer's start and goal come from their own stream: the typical UAV's episode is unchanged by the agent
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj_config_t plain;
  (void)uj_config_default(kScenario, &plain);
  uj::World wp(scn, plain, 1), wa(scn, agent_config(), 1);
  const uj::Episode ep = wp.make_episode(1234, 7), ea = wa.make_episode(1234, 7);
  CHECK(ep.start == ea.start && ep.goal == ea.goal && ep.n_nodes == ea.n_nodes, "same typical-UAV episode");
  CHECK(ea.jstart.x() >= -50.0f && ea.jstart.x() <= -40.0f && ea.jstart.y() >= 40.0f && ea.jgoal.x() >= 40.0f,
        "jammer start and goal in their areas");
}

// ------------------------------------------------------------ the typical UAV on its onboard policy
static void test_onboard_policy() {
  uj_config_t cfg = agent_config();
  uj_world_t* w = uj_world_create(kScenario, &cfg, 2);
  CHECK(w != nullptr, "%s", uj_world_last_error());
  if (!w) return;
  CHECK(uj_world_set_policy(w, "none_d100") == 0, "%s", uj_world_last_error());
  std::vector<uint64_t> seeds{3, 3}, eps{0, 1};
  std::vector<float> obs(2 * 149), jobs(2 * 164), rew(2), jrew(2);
  std::vector<uint8_t> te(2), tr(2), jte(2), jtr(2);
  std::vector<uj_info_t> inf(2);
  std::vector<uj_jammer_info_t> jinf(2);
  std::vector<int32_t> a(2), ja{1 + 3 * 9 + 4, 0};
  CHECK(uj_world_reset(w, seeds.data(), eps.data(), nullptr, obs.data()) == 0, "reset");
  int steps = 0, ok = 1;
  while (steps < 400) {
    if (uj_world_onboard_actions(w, a.data()) != 0) ok = 0;
    float pos_before[4];
    (void)uj_world_positions(w, pos_before, nullptr, nullptr);
    if (uj_world_step_jammer(w, nullptr, ja.data(), obs.data(), rew.data(), te.data(), tr.data(), inf.data(),
                             jobs.data(), jrew.data(), jte.data(), jtr.data(), jinf.data()) != 0) {
      ok = 0;
      break;
    }
    ++steps;
    if (inf[0].done || inf[1].done) break;
  }
  CHECK(ok && steps > 10, "flew %d steps on the onboard policy: %s", steps, uj_world_last_error());
  CHECK((inf[0].done ? jte[0] || jtr[0] : 1) && (inf[1].done ? jte[1] || jtr[1] : 1), "jammer done with its slot");
  uj_world_destroy(w);
}

// ------------------------------------------------------------ the scripted pursuer
static void test_pursuer() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  uj::World w(scn, agent_config(), 1);
  Out o(w);
  double pursuer = 0.0, hover = 0.0, min_d = 1e9;
  for (uint64_t e = 0; e < 6; ++e) {
    for (int mode = 0; mode < 2; ++mode) {
      reset(w, 0, 77, e);
      while (w.slot(0).live) {
        const int32_t ja = mode == 0 ? w.jammer_pursuer_action(0) : 0;
        step(w, 0, w.pilot_action(0), ja, o);
      }
      (mode == 0 ? pursuer : hover) += o.jinfo[0].ret;
      if (mode == 0) min_d = std::min(min_d, static_cast<double>(o.jinfo[0].min_dist_m));
      if (mode == 0) CHECK(o.jinfo[0].n_nfz == 0, "episode %d: the pursuer never crosses a no-fly zone or the wall", (int)e);
    }
  }
  std::printf("# jammer return over 6 episodes against the scripted pilot: pursuer %.1f, hovering %.1f; closest %.2f m\n",
              pursuer / 6, hover / 6, min_d);
  CHECK(pursuer > hover, "the pursuer earns more than a hovering jammer (%g vs %g)", pursuer, hover);
  CHECK(min_d < 3.0, "it reaches the typical UAV (closest %g m)", min_d);
}

// ------------------------------------------------------------ assumption-1 / assumption-2
static void test_sensing_assumptions() {
  const uj::Scenario scn = uj::load_scenario(kScenario);
  for (int always = 0; always < 2; ++always) {
    uj_config_t cfg = agent_config();
    cfg.layout = UAVJAM_LAYOUT_IJDEF;
    cfg.jammer_always_sensed = always;
    uj::World w(scn, cfg, 1);
    Out o(w);
    reset(w, 0, 3, 0);
    uj::Slot& s = w.slot_for_test(0);
    s.jpos = s.pos + Vec2(40.0f, 0.0f);  // outside the 25 m sensing radius
    step(w, 0, 0, 0, o);
    CHECK(s.sensor.jammer_seen == always, "always_sensed %d: jammer_seen %d at 40 m", always, s.sensor.jammer_seen);
    s.jpos = s.pos + Vec2(10.0f, 0.0f);
    step(w, 0, 0, 0, o);
    CHECK(s.sensor.jammer_seen == 1, "always_sensed %d: seen at 10 m", always);
    // the ijdef jammer block: newest row present and observed
    const float* x = o.obs.data();
    CHECK(x[UAVJAM_FEAT_OFF_JAM] == 1.0f && x[UAVJAM_FEAT_OFF_JAM + 4] == 1.0f, "ijdef row 0 observed");
  }
}

int main() {
  const struct CMUnitTest tests[] = {
      WT_TEST("C ABI: sizes, refusals, all or nothing", test_abi),
      WT_TEST("jammer reward terms against hand-computed values", test_reward_terms_by_hand),
      WT_TEST("a step built by hand: SINR term from the reports, closing sign", test_step_by_hand),
      WT_TEST("landing: goal, silence, no motion after", test_landing_and_silence),
      WT_TEST("collisions only with UAVs at its height", test_collision_at_its_height),
      WT_TEST("random actions: the jammer stays in the area, observations in range", test_random_actions_stay_in_the_area),
      WT_TEST("bit-identical for a seed, whatever the batch", test_determinism),
      WT_TEST("the typical UAV on its onboard policy (actions NULL)", test_onboard_policy),
      WT_TEST("the scripted pursuer closes in and out-earns a hovering jammer", test_pursuer),
      WT_TEST("assumption-1 (always sensed) and -2 (sensing radius) for the ijdef defence", test_sensing_assumptions),
  };
  return cmocka_run_group_tests_name("world: UAV jammer agent", tests, nullptr, nullptr);
}
