// ORCA as in RVO2 2.0.3 (Agent.cc, Vector2.cc), agents only. See orca.h.
//
// Every expression keeps RVO2's operation order and rounding: the Vector2
// helpers below are RVO2's operators (note v / s == v * (1/s) there), and no
// Eigen reduction or division is used on the computation path.
#include "orca.h"

#include <cmath>
#include <limits>

namespace uj {
namespace {

constexpr float kRvoEpsilon = 0.00001F;  // RVO_EPSILON

inline float dot(const Vec2& a, const Vec2& b) {
  return a.x() * b.x() + a.y() * b.y();
}
inline float abs_sq(const Vec2& a) { return dot(a, a); }
inline float abs(const Vec2& a) { return std::sqrt(dot(a, a)); }
inline float det(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
inline Vec2 scale(float s, const Vec2& v) { return Vec2(s * v.x(), s * v.y()); }
inline Vec2 div(const Vec2& v, float s) {
  const float inv = 1.0F / s;
  return Vec2(v.x() * inv, v.y() * inv);
}
inline Vec2 normalize(const Vec2& v) { return div(v, abs(v)); }
inline Vec2 add(const Vec2& a, const Vec2& b) {
  return Vec2(a.x() + b.x(), a.y() + b.y());
}
inline Vec2 sub(const Vec2& a, const Vec2& b) {
  return Vec2(a.x() - b.x(), a.y() - b.y());
}

// linearProgram1: 1-D program on line lineNo, bounded by lines [0, lineNo) and
// the circle of radius `radius`.
bool linear_program1(const OrcaLine* lines, int line_no, float radius,
                     const Vec2& opt_velocity, bool direction_opt,
                     Vec2& result) {
  const OrcaLine& ln = lines[line_no];
  const float dot_product = dot(ln.point, ln.direction);
  const float discriminant =
      dot_product * dot_product + radius * radius - abs_sq(ln.point);

  if (discriminant < 0.0F) {
    return false;  // the max-speed circle fully invalidates this line
  }

  const float sqrt_discriminant = std::sqrt(discriminant);
  float t_left = -dot_product - sqrt_discriminant;
  float t_right = -dot_product + sqrt_discriminant;

  for (int i = 0; i < line_no; ++i) {
    const float denominator = det(ln.direction, lines[i].direction);
    const float numerator = det(lines[i].direction, sub(ln.point, lines[i].point));

    if (std::fabs(denominator) <= kRvoEpsilon) {
      // Lines line_no and i are (almost) parallel.
      if (numerator < 0.0F) {
        return false;
      }
      continue;
    }

    const float t = numerator / denominator;

    if (denominator >= 0.0F) {
      t_right = (t < t_right) ? t : t_right;  // std::min(tRight, t)
    } else {
      t_left = (t_left < t) ? t : t_left;  // std::max(tLeft, t)
    }

    if (t_left > t_right) {
      return false;
    }
  }

  if (direction_opt) {
    if (dot(opt_velocity, ln.direction) > 0.0F) {
      result = add(ln.point, scale(t_right, ln.direction));
    } else {
      result = add(ln.point, scale(t_left, ln.direction));
    }
  } else {
    const float t = dot(ln.direction, sub(opt_velocity, ln.point));

    if (t < t_left) {
      result = add(ln.point, scale(t_left, ln.direction));
    } else if (t > t_right) {
      result = add(ln.point, scale(t_right, ln.direction));
    } else {
      result = add(ln.point, scale(t, ln.direction));
    }
  }

  return true;
}

// linearProgram2: returns the line it fails on, or num_lines on success.
int linear_program2(const OrcaLine* lines, int num_lines, float radius,
                    const Vec2& opt_velocity, bool direction_opt,
                    Vec2& result) {
  if (direction_opt) {
    // opt_velocity is a unit vector in this case.
    result = Vec2(opt_velocity.x() * radius, opt_velocity.y() * radius);
  } else if (abs_sq(opt_velocity) > radius * radius) {
    const Vec2 u = normalize(opt_velocity);
    result = Vec2(u.x() * radius, u.y() * radius);
  } else {
    result = opt_velocity;
  }

  for (int i = 0; i < num_lines; ++i) {
    if (det(lines[i].direction, sub(lines[i].point, result)) > 0.0F) {
      // The result violates constraint i: compute a new optimum on line i.
      const Vec2 temp_result = result;
      if (!linear_program1(lines, i, radius, opt_velocity, direction_opt,
                           result)) {
        result = temp_result;
        return i;
      }
    }
  }

  return num_lines;
}

// linearProgram3 with numObstLines == 0: minimises the largest violation.
void linear_program3(const OrcaLine* lines, int num_lines, int begin_line,
                     float radius, Vec2& result) {
  float distance = 0.0F;
  OrcaLine proj_lines[ORCA_MAX_NEIGHBORS];

  for (int i = begin_line; i < num_lines; ++i) {
    if (det(lines[i].direction, sub(lines[i].point, result)) > distance) {
      // The result does not satisfy the constraint of line i.
      int num_proj = 0;

      for (int j = 0; j < i; ++j) {
        OrcaLine line;
        const float determinant = det(lines[i].direction, lines[j].direction);

        if (std::fabs(determinant) <= kRvoEpsilon) {
          // Lines i and j are parallel.
          if (dot(lines[i].direction, lines[j].direction) > 0.0F) {
            continue;  // same direction
          }
          // Opposite directions.
          line.point = scale(0.5F, add(lines[i].point, lines[j].point));
        } else {
          line.point = add(
              lines[i].point,
              scale(det(lines[j].direction, sub(lines[i].point, lines[j].point)) /
                        determinant,
                    lines[i].direction));
        }

        line.direction = normalize(sub(lines[j].direction, lines[i].direction));
        proj_lines[num_proj++] = line;
      }

      const Vec2 temp_result = result;
      if (linear_program2(proj_lines, num_proj, radius,
                          Vec2(-lines[i].direction.y(), lines[i].direction.x()),
                          true, result) < num_proj) {
        // In principle impossible (the result is already feasible for this
        // program); a floating-point failure keeps the current result.
        result = temp_result;
      }

      distance = det(lines[i].direction, sub(lines[i].point, result));
    }
  }
}

bool finite2(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

}  // namespace

int orca_validate(const OrcaAgent* agents, int n, float dt, const bool* controlled) {
  if (n < 0 || (n > 0 && agents == nullptr)) return ORCA_EINVAL;
  if (!std::isfinite(dt) || !(dt > 0.0F)) return ORCA_EINVAL;
  for (int i = 0; i < n; ++i) {
    const OrcaAgent& a = agents[i];
    // What every agent contributes as a neighbour.
    if (!finite2(a.pos) || !finite2(a.vel)) return ORCA_EINVAL;
    if (!std::isfinite(a.radius) || !(a.radius >= 0.0F)) return ORCA_EINVAL;
    if (controlled != nullptr && !controlled[i]) continue;
    // What only a controlled agent's own computation reads.
    if (!finite2(a.pref_vel)) return ORCA_EINVAL;
    if (!std::isfinite(a.max_speed) || !(a.max_speed >= 0.0F)) return ORCA_EINVAL;
    if (!std::isfinite(a.time_horizon) || !(a.time_horizon > 0.0F)) return ORCA_EINVAL;
    if (!std::isfinite(a.neighbor_dist) || !(a.neighbor_dist >= 0.0F)) return ORCA_EINVAL;
    if (a.max_neighbors < 0 || a.max_neighbors > ORCA_MAX_NEIGHBORS) return ORCA_EINVAL;
  }
  return ORCA_OK;
}

int orca_find_neighbors(const OrcaAgent* agents, int n, int self,
                        OrcaNeighbor* out) {
  const OrcaAgent& me = agents[self];
  const int max_nb = me.max_neighbors;
  if (max_nb <= 0) return 0;

  float range_sq = me.neighbor_dist * me.neighbor_dist;
  int count = 0;

  // Agent::insertAgentNeighbor, called for every other agent in index order.
  for (int j = 0; j < n; ++j) {
    if (j == self) continue;
    const float dist_sq = abs_sq(sub(me.pos, agents[j].pos));
    if (!(dist_sq < range_sq)) continue;

    if (count < max_nb) ++count;
    int k = count - 1;
    while (k != 0 && dist_sq < out[k - 1].dist_sq) {
      out[k] = out[k - 1];
      --k;
    }
    out[k].dist_sq = dist_sq;
    out[k].index = j;

    if (count == max_nb) range_sq = out[count - 1].dist_sq;
  }
  return count;
}

Vec2 orca_agent_new_velocity(const OrcaAgent* agents, int n, int self,
                             float dt, OrcaTrace* trace) {
  const OrcaAgent& me = agents[self];
  OrcaNeighbor neighbors[ORCA_MAX_NEIGHBORS];
  OrcaLine lines[ORCA_MAX_NEIGHBORS];
  int kinds[ORCA_MAX_NEIGHBORS];

  const int num_nb = orca_find_neighbors(agents, n, self, neighbors);
  const float inv_time_horizon = 1.0F / me.time_horizon;

  for (int i = 0; i < num_nb; ++i) {
    const int oi = neighbors[i].index;
    const OrcaAgent& other = agents[oi];

    const Vec2 relative_position = sub(other.pos, me.pos);
    const Vec2 relative_velocity = sub(me.vel, other.vel);
    const float dist_sq = abs_sq(relative_position);
    const float combined_radius = me.radius + other.radius;
    const float combined_radius_sq = combined_radius * combined_radius;

    OrcaLine line;
    Vec2 u;

    if (dist_sq > combined_radius_sq) {
      // No collision. w: from the cut-off centre to the relative velocity.
      const Vec2 w = sub(relative_velocity, scale(inv_time_horizon, relative_position));
      const float w_length_sq = abs_sq(w);
      const float dot_product = dot(w, relative_position);

      if (dot_product < 0.0F &&
          dot_product * dot_product > combined_radius_sq * w_length_sq) {
        // Project on the cut-off circle.
        const float w_length = std::sqrt(w_length_sq);
        const Vec2 unit_w = div(w, w_length);
        line.direction = Vec2(unit_w.y(), -unit_w.x());
        u = scale(combined_radius * inv_time_horizon - w_length, unit_w);
        kinds[i] = ORCA_LINE_CUTOFF;
      } else {
        // Project on the legs.
        const float leg = std::sqrt(dist_sq - combined_radius_sq);
        const float rx = relative_position.x();
        const float ry = relative_position.y();

        if (det(relative_position, w) > 0.0F) {
          line.direction = div(Vec2(rx * leg - ry * combined_radius,
                                    rx * combined_radius + ry * leg),
                               dist_sq);
          kinds[i] = ORCA_LINE_LEFT_LEG;
        } else {
          const Vec2 d = div(Vec2(rx * leg + ry * combined_radius,
                                  -rx * combined_radius + ry * leg),
                             dist_sq);
          line.direction = Vec2(-d.x(), -d.y());
          kinds[i] = ORCA_LINE_RIGHT_LEG;
        }

        u = sub(scale(dot(relative_velocity, line.direction), line.direction),
                relative_velocity);
      }
    } else {
      // Collision: project on the cut-off circle of time dt.
      const float inv_time_step = 1.0F / dt;
      const Vec2 w = sub(relative_velocity, scale(inv_time_step, relative_position));
      const float w_length = abs(w);
      Vec2 unit_w;
      if (w_length > 0.0F) {
        unit_w = div(w, w_length);
      } else if (dist_sq > 0.0F) {
        // RVO2 gives NaN here. Push straight away from the other agent.
        unit_w = normalize(Vec2(-relative_position.x(), -relative_position.y()));
      } else {
        // Coincident agents: separate along x, by index order.
        unit_w = Vec2(self < oi ? 1.0F : -1.0F, 0.0F);
      }
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      u = scale(combined_radius * inv_time_step - w_length, unit_w);
      kinds[i] = ORCA_LINE_COLLISION;
    }

    line.point = add(me.vel, scale(0.5F, u));
    lines[i] = line;
  }

  Vec2 new_velocity(0.0F, 0.0F);
  const int line_fail =
      linear_program2(lines, num_nb, me.max_speed, me.pref_vel, false, new_velocity);
  if (line_fail < num_nb) {
    linear_program3(lines, num_nb, line_fail, me.max_speed, new_velocity);
  }

  if (trace != nullptr) {
    trace->num_neighbors = num_nb;
    trace->num_lines = num_nb;
    for (int i = 0; i < num_nb; ++i) {
      trace->neighbors[i] = neighbors[i];
      trace->lines[i] = lines[i];
      trace->line_kind[i] = kinds[i];
    }
    trace->lp2_fail_line = line_fail < num_nb ? line_fail : -1;
  }
  return new_velocity;
}

int orca_step(const OrcaAgent* agents, int n, float dt, const bool* controlled,
              Vec2* new_vel) {
  const int rc = (new_vel == nullptr && n > 0) ? ORCA_EINVAL : orca_validate(agents, n, dt, controlled);
  if (rc != ORCA_OK) {
    if (new_vel != nullptr) {
      for (int i = 0; i < n; ++i) new_vel[i] = Vec2(0.0F, 0.0F);
    }
    return rc;
  }
  for (int i = 0; i < n; ++i) {
    if (controlled == nullptr || controlled[i]) {
      new_vel[i] = orca_agent_new_velocity(agents, n, i, dt, nullptr);
    } else {
      new_vel[i] = agents[i].vel;
    }
  }
  return ORCA_OK;
}

}  // namespace uj
