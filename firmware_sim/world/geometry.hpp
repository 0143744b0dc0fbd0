// Geometry of one step: continuous minimum distance and segment/rectangle contact.
#pragma once

#include <algorithm>

#include "scenario.hpp"
#include "world.hpp"

namespace uj {

// Does the segment p0 -> p1 touch the rectangle? (Liang-Barsky clipping.)
inline bool segment_hits(const Rect& r, const Vec2& p0, const Vec2& p1) {
  float t0 = 0.0f, t1 = 1.0f;
  const Vec2 d = p1 - p0;
  for (int ax = 0; ax < 2; ++ax) {
    const float lo = r.min[ax] - p0[ax], hi = r.max[ax] - p0[ax];
    if (d[ax] == 0.0f) {
      if (lo > 0.0f || hi < 0.0f) return false;
    } else {
      float a = lo / d[ax], b = hi / d[ax];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return false;
    }
  }
  return true;
}

// Minimum over t in [0, dt] of |r0 + vr t| (relative linear motion).
inline float min_distance(const Vec2& r0, const Vec2& vr, float dt) {
  const float vv = vr.squaredNorm();
  float t = 0.0f;
  if (vv > 0.0f) t = std::clamp(-r0.dot(vr) / vv, 0.0f, dt);
  return (r0 + vr * t).norm();
}


}  // namespace uj
