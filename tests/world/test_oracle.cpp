// Checks the full-knowledge oracle planner (firmware_sim/world/oracle.*) through the world's C ABI
// (uj_world_oracle_actions): argument checks, no no-fly-zone entry or exit from the area on batches
// of episodes (no jammer, continuous and periodic jammer), the on-time mode against the scripted
// pilot, and the collect-all mode's completeness.
//
// Usage: test_oracle   (from the repo root: it reads firmware_sim/world/scenario_default.json)
// Output: CMocka's report, "# ..." diagnostics; exits non-zero if any check failed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "capi.h"
#include "cmocka_cxx.hpp"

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

namespace {

const char* kScenario = "firmware_sim/world/scenario_default.json";
constexpr uint64_t kSeed = 4242;  // a seed no table and no training run uses

struct Outcome {
  int n = 0, on_time = 0, complete = 0, complete_on_time = 0, nfz = 0, collisions = 0;
  double collected_on_time = 0.0, collected = 0.0;
};

// Plays episodes 0..n-1 of kSeed in one batch with the pilot (mode < 0) or the oracle (mode).
Outcome play(const uj_config_t& cfg, uint32_t n, int mode) {
  Outcome o;
  uj_world_t* w = uj_world_create(kScenario, &cfg, n);
  CHECK(w != nullptr, "uj_world_create: %s", uj_world_last_error());
  if (!w) return o;
  const uint32_t d = uj_world_obs_size(w);
  std::vector<float> obs(static_cast<size_t>(n) * d), rew(n);
  std::vector<uint8_t> term(n), trunc(n), mask(n, 0);
  std::vector<uj_info_t> info(n);
  std::vector<uint64_t> seeds(n, kSeed), eps(n);
  std::vector<int32_t> act(n);
  std::vector<bool> done(n, false);
  for (uint32_t i = 0; i < n; ++i) eps[i] = i;
  CHECK(uj_world_reset(w, seeds.data(), eps.data(), nullptr, obs.data()) == 0, "reset: %s", uj_world_last_error());
  uint32_t left = n;
  while (left > 0) {
    const int rc = mode < 0 ? uj_world_pilot_actions(w, act.data()) : uj_world_oracle_actions(w, mode, act.data());
    if (rc != 0) {
      CHECK(false, "actions: %s", uj_world_last_error());
      break;
    }
    if (uj_world_step(w, act.data(), nullptr, obs.data(), rew.data(), term.data(), trunc.data(), info.data()) != 0) {
      CHECK(false, "step: %s", uj_world_last_error());
      break;
    }
    bool any = false;
    for (uint32_t i = 0; i < n; ++i) {
      mask[i] = 0;
      if (!info[i].done) continue;
      mask[i] = 1;
      any = true;
      if (done[i]) continue;  // a replayed filler
      done[i] = true;
      left--;
      const uj_info_t& r = info[i];
      o.n++;
      o.on_time += r.on_time;
      const bool full = r.collected >= r.total - 1e-3f;
      o.complete += full;
      o.complete_on_time += full && r.on_time;
      o.nfz += r.n_nfz > 0;
      o.collisions += r.n_collisions > 0;
      o.collected += r.collected;
      if (r.on_time) o.collected_on_time += r.collected;
    }
    if (any && left > 0) {  // finished slots replay their episode until the batch is done
      if (uj_world_reset(w, seeds.data(), eps.data(), mask.data(), obs.data()) != 0) {
        CHECK(false, "reset: %s", uj_world_last_error());
        break;
      }
    }
  }
  uj_world_destroy(w);
  return o;
}

uj_config_t base() {
  uj_config_t c;
  if (uj_config_default(kScenario, &c) != 0) std::fprintf(stderr, "%s\n", uj_world_last_error());
  c.vj_enabled = 0;
  c.deadline_s = 100.0f;  // the tight case, whatever deadline the scenario file carries
  return c;
}

void test_bad_arguments() {
  uj_config_t c = base();
  uj_world_t* w = uj_world_create(kScenario, &c, 2);
  CHECK(w != nullptr, "%s", uj_world_last_error());
  if (!w) return;
  std::vector<int32_t> act(2, -7);
  CHECK(uj_world_oracle_actions(w, UJ_ORACLE_COLLECT_ALL, act.data()) < 0, "before any reset the slots are not live");
  std::vector<float> obs(2 * uj_world_obs_size(w));
  std::vector<uint64_t> seeds(2, kSeed), eps = {0, 1};
  CHECK(uj_world_reset(w, seeds.data(), eps.data(), nullptr, obs.data()) == 0, "%s", uj_world_last_error());
  CHECK(uj_world_oracle_actions(nullptr, UJ_ORACLE_COLLECT_ALL, act.data()) < 0, "NULL world refused");
  CHECK(uj_world_oracle_actions(w, UJ_ORACLE_ON_TIME, nullptr) < 0, "NULL actions refused");
  CHECK(uj_world_oracle_actions(w, 2, act.data()) < 0 && std::string(uj_world_last_error()).find("mode") != std::string::npos,
        "mode 2 refused with a message naming the mode: %s", uj_world_last_error());
  CHECK(uj_world_oracle_actions(w, -1, act.data()) < 0, "mode -1 refused");
  CHECK(act[0] == -7 && act[1] == -7, "actions unchanged on error");
  CHECK(uj_world_oracle_actions(w, UJ_ORACLE_ON_TIME, act.data()) == 0, "%s", uj_world_last_error());
  const uint32_t na = uj_world_n_actions(w);
  CHECK(act[0] >= 0 && static_cast<uint32_t>(act[0]) < na && act[1] >= 0 && static_cast<uint32_t>(act[1]) < na,
        "valid actions %d %d of %u", act[0], act[1], na);
  uj_world_destroy(w);
}

void test_never_no_fly() {
  const uint32_t n = UJ_TEST_ASAN ? 20 : 120;
  uj_config_t none = base(), cont = base(), per = base();
  cont.jammer_kind = UJ_JAMMER_CONTINUOUS;
  cont.jammer_pos_m[0] = -20.0f;
  cont.jammer_pos_m[1] = 30.0f;  // beside a no-fly zone
  per.jammer_kind = UJ_JAMMER_PERIODIC;
  per.jammer_power_w = 5e-4f;
  per.jammer_on_s = 40.0f;
  for (const uj_config_t* c : {&none, &cont, &per}) {
    for (int mode : {UJ_ORACLE_COLLECT_ALL, UJ_ORACLE_ON_TIME}) {
      const Outcome o = play(*c, n, mode);
      print_message("# jammer %d mode %d: %d episodes, NR %d, CR %d, on time %d, complete %d\n", c->jammer_kind, mode,
                    o.n, o.nfz, o.collisions, o.on_time, o.complete);
      CHECK(o.n == static_cast<int>(n), "%d episodes", o.n);
      CHECK(o.nfz == 0, "jammer %d mode %d: %d episodes entered a no-fly zone or left the area", c->jammer_kind, mode, o.nfz);
    }
  }
}

void test_on_time_beats_the_pilot() {
  const uint32_t n = UJ_TEST_ASAN ? 40 : 200;
  const uj_config_t c = base();
  const Outcome p = play(c, n, -1), o = play(c, n, UJ_ORACLE_ON_TIME);
  print_message("# pilot: on time %d, data on time %.1f; oracle on time: on time %d, data on time %.1f, CR %d\n",
                p.on_time, p.collected_on_time, o.on_time, o.collected_on_time, o.collisions);
  CHECK(o.on_time >= p.on_time, "on-time oracle arrives on time in %d episodes, the pilot in %d", o.on_time, p.on_time);
  CHECK(o.collected_on_time > p.collected_on_time, "data delivered on time: oracle %.1f, pilot %.1f",
        o.collected_on_time, p.collected_on_time);
  CHECK(o.on_time >= static_cast<int>(0.98 * n), "on-time mode on time in %d of %u", o.on_time, n);
}

void test_collect_all_completes() {
  const uint32_t n = UJ_TEST_ASAN ? 40 : 200;
  const Outcome o = play(base(), n, UJ_ORACLE_COLLECT_ALL);
  print_message("# collect all, no jammer: complete %d, complete on time %d of %d\n", o.complete, o.complete_on_time, o.n);
  CHECK(o.complete >= static_cast<int>(std::ceil(0.98 * n)), "everything collected in %d of %u episodes", o.complete, n);
  CHECK(o.complete_on_time >= static_cast<int>(std::ceil(0.98 * n)), "everything collected on time in %d of %u",
        o.complete_on_time, n);
}

}  // namespace

int main() {
  const auto t0 = std::chrono::steady_clock::now();
  const struct CMUnitTest tests[] = {
      WT_TEST("uj_world_oracle_actions refuses NULL, an unknown mode and slots not live", test_bad_arguments),
      WT_TEST("oracle: never a no-fly zone or the area border (no jammer, continuous, periodic; both modes)", test_never_no_fly),
      WT_TEST("on-time oracle: on time at least as often as the scripted pilot, more data on time", test_on_time_beats_the_pilot),
      WT_TEST("collect-all oracle: everything collected in >= 98% of 200 no-jammer episodes", test_collect_all_completes),
  };
  const int failed = cmocka_run_group_tests_name("oracle", tests, nullptr, nullptr);
  std::printf("# wall %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return failed;
}
