// CMocka from C++ for the world's test programs (tests/world/test_*.cpp).
//
// CMocka runs the tests and writes the report (TAP with CMOCKA_MESSAGE_OUTPUT=TAP, which
// tools/build/run_tests.sh sets). A test body is a plain `void f()` made of CHECKs:
//   CHECK(cond, fmt, ...)  one check; a failed one prints "# FAIL file:line: cond: message"
//                          (at most 40 per test) and the test goes on, so one run shows them all;
//   WT_TEST("name", f)     the CMUnitTest for f: it fails if any CHECK failed, if f threw a C++
//                          exception (never let one cross CMocka's C frames), or if no CHECK ran.
// Each test also prints "# N checks, T s" (the work it did and how long it took).
#pragma once

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
}

namespace wt {

inline int g_pass = 0;  // checks of the running test that held
inline int g_fail = 0;  // and that failed

// Runs Body as one CMocka test (see the top of this file).
template <void (*Body)()>
void run(void** state) {
  (void)state;
  static char what[512];
  g_pass = g_fail = 0;
  what[0] = '\0';
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Body();
  } catch (const std::exception& e) {
    std::snprintf(what, sizeof what, "%s", e.what());
  } catch (...) {
    std::snprintf(what, sizeof what, "%s", "an exception not derived from std::exception");
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int nchecks = g_pass + g_fail;
  print_message("# %d checks, %.2f s\n", nchecks, secs);
  // The reason on stdout, in the TAP stream (fail_msg would write it to stderr), then fail.
  if (what[0] != '\0') print_message("# FAIL exception after %d checks: %s\n", nchecks, what);
  else if (g_fail != 0) print_message("# FAIL %d of %d checks failed\n", g_fail, nchecks);
  else if (nchecks == 0) print_message("# FAIL no check ran\n");
  else return;
  fail();
}

}  // namespace wt

#define CHECK(cond, ...)                                                  \
  do {                                                                    \
    if (cond) {                                                           \
      ++wt::g_pass;                                                       \
    } else if (++wt::g_fail <= 40) {                                      \
      print_message("# FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);     \
      print_message(__VA_ARGS__);                                         \
      print_message("\n");                                                \
    }                                                                     \
  } while (0)

#define WT_TEST(name, fn) \
  { name, wt::run<fn>, nullptr, nullptr, nullptr }
