// Minimal TAP harness shared by the world's C++ test programs: CHECK counts
// individual checks, run_test turns a body into one TAP point ("ok N - name"),
// tap_finish prints the closing "N passed, N failed" line and returns the exit code.
#pragma once

#include <chrono>
#include <cstdio>
#include <exception>

static int g_pass = 0;  // individual checks
static int g_fail = 0;
static int g_fail_printed = 0;
#define CHECK(cond, ...)                                               \
  do {                                                                 \
    if (cond) {                                                        \
      ++g_pass;                                                        \
    } else {                                                           \
      ++g_fail;                                                        \
      if (++g_fail_printed <= 40) {                                    \
        std::printf("# FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
        std::printf(__VA_ARGS__);                                      \
        std::printf("\n");                                             \
      }                                                                \
    }                                                                  \
  } while (0)

// A test passes when it ran at least one check and none failed (an exception fails it).
static int g_tests = 0, g_tests_failed = 0;
template <typename F>
static void run_test(const char* name, F&& body) {
  const int fail0 = g_fail, pass0 = g_pass;
  g_fail_printed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    body();
  } catch (const std::exception& e) {
    ++g_fail;
    std::printf("# FAIL exception: %s\n", e.what());
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int nfail = g_fail - fail0, nchecks = nfail + g_pass - pass0;
  ++g_tests;
  if (nfail == 0 && nchecks > 0) {
    std::printf("ok %d - %s (%d checks, %.2f s)\n", g_tests, name, nchecks, secs);
  } else {
    ++g_tests_failed;
    std::printf("not ok %d - %s (%d of %d checks failed)\n", g_tests, name, nfail, nchecks);
  }
}

static int tap_finish() {
  std::printf("# %d checks passed, %d failed\n", g_pass, g_fail);
  std::printf("%d passed, %d failed\n", g_tests - g_tests_failed, g_tests_failed);
  return g_fail == 0 && g_tests_failed == 0 ? 0 : 1;
}
