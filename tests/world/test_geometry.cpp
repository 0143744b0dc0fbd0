// Step geometry: a collision can happen between the ends of a step (continuous
// minimum distance), and a no-fly zone can be crossed with both ends outside it.
#include <cmath>
#include <cstdio>

#include "geometry.hpp"
#include "cmocka_cxx.hpp"

using uj::Rect;
using uj::Vec2;

static void test_min_distance_mid_step() {
  // head-on: 10 m apart at both ends of the step, they meet at t = 0.5 s
  const float d = uj::min_distance(Vec2(10.0f, 0.0f), Vec2(-20.0f, 0.0f), 1.0f);
  CHECK(d == 0.0f, "d = %g", static_cast<double>(d));
  CHECK((Vec2(10.0f, 0.0f) + Vec2(-20.0f, 0.0f)).norm() == 10.0f, "end distance");
  // passing with a 1 m offset: closest approach 1 m at mid-step
  const float d1 = uj::min_distance(Vec2(3.0f, 1.0f), Vec2(-6.0f, 0.0f), 1.0f);
  CHECK(std::fabs(d1 - 1.0f) < 1e-6f, "d1 = %g", static_cast<double>(d1));
  // moving apart: the minimum is at the start
  const float d2 = uj::min_distance(Vec2(2.0f, 0.0f), Vec2(1.0f, 0.0f), 1.0f);
  CHECK(d2 == 2.0f, "d2 = %g", static_cast<double>(d2));
  // approaching but not reaching within the step: the minimum is at the end
  const float d3 = uj::min_distance(Vec2(10.0f, 0.0f), Vec2(-3.0f, 0.0f), 1.0f);
  CHECK(std::fabs(d3 - 7.0f) < 1e-6f, "d3 = %g", static_cast<double>(d3));
  // no relative motion
  const float d4 = uj::min_distance(Vec2(3.0f, 4.0f), Vec2(0.0f, 0.0f), 1.0f);
  CHECK(d4 == 5.0f, "d4 = %g", static_cast<double>(d4));
  // against dense sampling on random cases
  unsigned s = 12345u;
  auto rnd = [&s]() {
    s = s * 1664525u + 1013904223u;
    return static_cast<float>(s >> 8) / 16777216.0f * 20.0f - 10.0f;
  };
  for (int k = 0; k < 2000; ++k) {
    const Vec2 r0(rnd(), rnd()), vr(rnd(), rnd());
    float best = 1e30f;
    for (int i = 0; i <= 10000; ++i) best = std::min(best, (r0 + vr * (static_cast<float>(i) * 1e-4f)).norm());
    const float got = uj::min_distance(r0, vr, 1.0f);
    CHECK(got <= best + 1e-4f && got >= best - 2e-3f, "case %d: %g vs sampled %g", k, static_cast<double>(got),
          static_cast<double>(best));
  }
}

static void test_segment_crosses_rectangle() {
  const Rect r{{-1.0f, -1.0f}, {1.0f, 1.0f}};
  CHECK(uj::segment_hits(r, Vec2(-3.0f, 0.0f), Vec2(3.0f, 0.0f)), "straight through, both ends outside");
  CHECK(uj::segment_hits(r, Vec2(-2.0f, -2.0f), Vec2(2.0f, 2.0f)), "diagonal through the corners");
  CHECK(!uj::segment_hits(r, Vec2(-3.0f, 1.5f), Vec2(3.0f, 1.5f)), "beside");
  CHECK(!uj::segment_hits(r, Vec2(-3.0f, 0.0f), Vec2(-1.5f, 0.0f)), "stops short");
  CHECK(uj::segment_hits(r, Vec2(0.0f, 0.0f), Vec2(0.0f, 0.0f)), "a point inside");
  CHECK(!uj::segment_hits(r, Vec2(2.0f, 0.0f), Vec2(2.0f, 0.0f)), "a point outside");
  CHECK(uj::segment_hits(r, Vec2(-2.0f, 0.5f), Vec2(0.5f, 1.5f)), "clips a corner region");
  CHECK(!uj::segment_hits(r, Vec2(-2.0f, 0.5f), Vec2(-0.5f, 3.0f)), "passes outside the corner");
}

int main() {
  const struct CMUnitTest tests[] = {
      WT_TEST("collision between the ends of a step (continuous minimum distance)", test_min_distance_mid_step),
      WT_TEST("no-fly zone crossed with both ends outside", test_segment_crosses_rectangle),
  };
  return cmocka_run_group_tests_name("world geometry", tests, nullptr, nullptr);
}
