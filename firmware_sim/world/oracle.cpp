// The full-knowledge oracle planner (oracle.hpp has the method; DESIGN.md "Oracle planner").
#include "oracle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry.hpp"

namespace uj {
namespace {

constexpr float kSinrMargin = 1.002f;  // a candidate counts as reliable at SINR >= 1.002 x threshold
constexpr float kRouteInflate = 1.5f;  // no-fly zones grown by this for planned segments (m)
constexpr float kCornerInflate = 2.0f; // detour corners this far out (m)
constexpr float kCandInflate = 1.8f;   // collection points keep this far from no-fly zones (m)
constexpr float kStepMargin = 0.2f;    // one step never ends this close to a zone or the border (m)
constexpr float kNodeOverhead = 0.5f;  // per node in the time model: turning, settling (s)
constexpr float kBerth = 2.0f;         // soft clearance from the other UAVs over the next 3 s (m)
constexpr float kDropSlack = 3.0f;     // on time: nodes dropped while the plan arrives later than deadline + this (s)
constexpr float kRadii[kOracleRadii] = {0.0f, 0.08f, 0.18f, 0.3f, 0.45f, 0.6f, 0.72f, 0.83f, 0.92f, 0.98f};

Rect grow(const Rect& r, float m) {
  return Rect{{r.min[0] - m, r.min[1] - m}, {r.max[0] + m, r.max[1] + m}};
}

bool inside_r(const Rect& r, const Vec2& p) {
  return p.x() >= r.min[0] && p.x() <= r.max[0] && p.y() >= r.min[1] && p.y() <= r.max[1];
}

}  // namespace

Oracle::Oracle(const World& w) : w_(w), st_(w.n_envs()) {
  const Scenario& sc = w.scenario();
  const int nmax = std::max(1, std::min(sc.nodes_max, static_cast<int>(UAVJAM_MAX_NODES)));
  for (OracleSlot& o : st_) o.cands.resize(static_cast<size_t>(nmax) * kOracleCands);
  const Rect inner = grow(sc.area, -1.0f);
  for (const Rect& r : sc.nfz) {
    const Rect g = grow(r, kCornerInflate);
    const Vec2 c[4] = {Vec2(g.min[0], g.min[1]), Vec2(g.max[0], g.min[1]), Vec2(g.max[0], g.max[1]),
                       Vec2(g.min[0], g.max[1])};
    for (const Vec2& p : c) {
      bool ok = inside_r(inner, p);
      for (const Rect& q : sc.nfz) ok = ok && !inside_r(grow(q, kRouteInflate), p);
      if (ok) corners_[n_corners_++] = p;
    }
  }
  rho0_ = uavjam_reliable_radius_m(sc.node_power_w, sc.path_loss_exp, sc.altitude_m,
                                   w.config().sinr_threshold * kSinrMargin, sc.noise_w);
  if (!(rho0_ > 0.0f)) rho0_ = 0.0f;
}

float Oracle::next_switch(const Slot& s, float t) const {
  const uj_config_t& c = w_.config();
  const bool vj = vj_switches();
  if (!vj && c.jammer_kind != UJ_JAMMER_PERIODIC) return INFINITY;
  const float on_s = vj ? s.ep.vj_on_s : c.jammer_on_s;
  if (!(on_s > 0.0f) || !(on_s < 60.0f)) return INFINITY;
  double u = std::fmod(static_cast<double>(t) - static_cast<double>(vj ? s.ep.vj_phase_s : s.ep.periodic_phase_s), 60.0);
  if (u < 0.0) u += 60.0;
  const double on = on_s;
  return static_cast<float>(static_cast<double>(t) + (u < on ? on - u : 60.0 - u));
}

float Oracle::rate_at(const Slot& s, int n, const Vec2& p, bool on) const {
  const Scenario& sc = w_.scenario();
  const uj_config_t& c = w_.config();
  const float rx = uavjam_rx_power_w(sc.node_power_w, sc.path_loss_exp, (p - s.ep.nodes[n]).norm(), sc.altitude_m);
  float in = sc.noise_w;
  if (on && c.jammer_kind != UJ_JAMMER_NONE) {
    const float hj = c.jammer_kind == UJ_JAMMER_UAV ? c.jammer_altitude_m : 0.0f;
    in += uavjam_jammer_interference_w(c.jammer_power_w, sc.path_loss_exp, (p - s.jpos).norm(), sc.altitude_m, hj);
  }
  // a virtual jammer (training only) at this episode's power; an intermittent one only while it is on
  if (c.vj_enabled && (on || !vj_switches())) in += uavjam_jammer_interference_w(s.ep.vj_power_w, sc.path_loss_exp, (p - s.ep.vj_pos).norm(), sc.altitude_m, 0.0f);
  const float sinr = uavjam_sinr(rx, in, 0.0f);
  return sinr >= c.sinr_threshold * kSinrMargin ? uavjam_rate_max(sinr) : 0.0f;
}

// When `rem` is collected, starting at t, at r_on / r_off as the jammer is on / off (INF: never).
float Oracle::finish_time(const Slot& s, float rem, float r_on, float r_off, float t) const {
  for (int it = 0; it < 16 && rem > 1e-6f; ++it) {
    const bool on = on_at(s, t);
    const float r = on ? r_on : r_off;
    const float ts = next_switch(s, t);
    if (r > 0.0f) {
      const float need = rem / r;
      if (t + need <= ts) return t + need;
      rem -= r * (ts - t);
    } else if (!std::isfinite(ts)) {
      return INFINITY;
    }
    t = ts + 1e-3f;
  }
  return rem > 1e-6f ? INFINITY : t;
}

bool Oracle::blocked(const Vec2& a, const Vec2& b) const {
  for (const Rect& r : w_.scenario().nfz) {
    const Rect g = grow(r, kRouteInflate);
    const float m = inside_r(g, a) || inside_r(g, b) ? 0.1f : kRouteInflate;
    if (segment_hits(grow(r, m), a, b)) return true;
  }
  return false;
}

// Length of the shortest path a -> b around the grown no-fly zones (visibility graph over their
// corners); *first (if given) is its first waypoint.
float Oracle::route(const Vec2& a, const Vec2& b, Vec2* first) const {
  if (first) *first = b;
  if (n_corners_ == 0 || !blocked(a, b)) return (b - a).norm();
  // Dijkstra: vertex 0 = a, 1..n_corners_ = corners, n_corners_ + 1 = b.
  const int nv = n_corners_ + 2;
  std::array<float, 4 * kMaxNfz + 2> dist;
  std::array<int, 4 * kMaxNfz + 2> prev;
  std::array<bool, 4 * kMaxNfz + 2> done;
  auto vtx = [&](int k) { return k == 0 ? a : k == nv - 1 ? b : corners_[k - 1]; };
  for (int k = 0; k < nv; ++k) {
    dist[k] = INFINITY;
    prev[k] = -1;
    done[k] = false;
  }
  dist[0] = 0.0f;
  for (int it = 0; it < nv; ++it) {
    int u = -1;
    for (int k = 0; k < nv; ++k) if (!done[k] && (u < 0 || dist[k] < dist[u])) u = k;
    if (u < 0 || !std::isfinite(dist[u])) break;
    done[u] = true;
    if (u == nv - 1) break;
    const Vec2 pu = vtx(u);
    for (int k = 1; k < nv; ++k) {
      if (done[k]) continue;
      const Vec2 pk = vtx(k);
      const float d = dist[u] + (pk - pu).norm();
      if (d < dist[k] && !blocked(pu, pk)) {
        dist[k] = d;
        prev[k] = u;
      }
    }
  }
  if (!std::isfinite(dist[nv - 1])) return (b - a).norm() * 1.5f;  // no clear path: a pessimistic guess
  if (first) {
    int k = nv - 1;
    while (prev[k] > 0) k = prev[k];
    *first = vtx(k);
  }
  return dist[nv - 1];
}

void Oracle::make_cands(const Slot& s, OracleSlot& o) const {
  const Scenario& sc = w_.scenario();
  const uj_config_t& c = w_.config();
  const bool periodic = c.jammer_kind == UJ_JAMMER_PERIODIC || vj_switches();
  const bool always_on = c.jammer_kind == UJ_JAMMER_CONTINUOUS || c.jammer_kind == UJ_JAMMER_UAV;
  const Rect inner = grow(sc.area, -1.0f);
  const int nmax = static_cast<int>(o.cands.size() / kOracleCands);
  for (int n = 0; n < s.ep.n_nodes && n < nmax; ++n) {
    OracleCand* cd = &o.cands[static_cast<size_t>(n) * kOracleCands];
    int k = 0;
    float ron = 0.0f, roff = 0.0f;
    for (int ri = 0; ri < kOracleRadii; ++ri) {
      const int na = ri == 0 ? 1 : kOracleAngles;
      for (int ai = 0; ai < na; ++ai) {
        const float ang = (static_cast<float>(ai) + 0.5f * static_cast<float>(ri & 1)) * (2.0f * UAVJAM_PI_F / kOracleAngles);
        const Vec2 p = s.ep.nodes[n] + rho0_ * kRadii[ri] * Vec2(std::cos(ang), std::sin(ang));
        if (!inside_r(inner, p)) continue;
        bool ok = true;
        for (const Rect& r : sc.nfz) ok = ok && !inside_r(grow(r, kCandInflate), p);
        if (!ok) continue;
        const float r_on = (periodic || always_on) ? rate_at(s, n, p, true) : 0.0f;
        const float r_off = always_on ? 0.0f : rate_at(s, n, p, false);
        if (!(r_on > 0.0f) && !(r_off > 0.0f)) continue;
        const float d = rho0_ * kRadii[ri];
        if (r_on > 0.0f) ron = std::max(ron, d);
        if (r_off > 0.0f) roff = std::max(roff, d);
        cd[k++] = OracleCand{p, r_on, r_off};
      }
    }
    o.n_cands[n] = k;
    if (o.cand[n] >= k || o.cand[n] < 0) o.cand[n] = 0;
    o.usable[n] = k > 0;
    o.rho_on[n] = ron;
    o.rho_off[n] = roff;
  }
}

// Node i at candidate c, flown to from `from` leaving at t_dep: when it is done (and *t_arr, the
// arrival at the point). Collection starts on entering the region (the approach inside it).
float Oracle::node_finish(const Slot& s, const OracleSlot& o, int i, int c, const Vec2& from, float t_dep,
                          float* t_arr) const {
  const OracleCand& cd = o.cands[static_cast<size_t>(i) * kOracleCands + c];
  const float v = w_.scenario().vmax_mps;
  const float leg = route(from, cd.p, nullptr);
  const float ta = t_dep + leg / v;
  if (t_arr) *t_arr = ta;
  const float rho = (on_at(s, ta) ? o.rho_on[i] : o.rho_off[i]) * 0.95f;
  float inside = 0.0f;
  if (leg > 1e-3f) {  // length of the incoming straight leg inside the region
    const Vec2 u = (from - cd.p) / leg, d = cd.p - s.ep.nodes[i];
    const float b = u.dot(d), disc = b * b - d.squaredNorm() + rho * rho;
    if (disc > 0.0f) inside = std::clamp(-b + std::sqrt(disc), 0.0f, leg);
  }
  const float rem = s.ledger.remaining[i];
  const float f = finish_time(s, rem, cd.r_on, cd.r_off, ta - inside / v);
  return std::max(f, ta) + kNodeOverhead;
}

// Arrival time at the goal of the plan `order` from (t0, p0); fin[k] = when order[k] is done.
float Oracle::eval(const Slot& s, const OracleSlot& o, const int* order, int n, float t0, const Vec2& p0,
                   float* fin) const {
  float t = t0;
  Vec2 p = p0;
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    t = node_finish(s, o, i, o.cand[i], p, t, nullptr);
    if (!std::isfinite(t)) return INFINITY;
    if (fin) fin[k] = t;
    p = o.cands[static_cast<size_t>(i) * kOracleCands + o.cand[i]].p;
  }
  return t + route(p, s.ep.goal, nullptr) / w_.scenario().vmax_mps;
}

void Oracle::optimise_order(const Slot& s, OracleSlot& o, int passes) {
  const int n = o.n_order;
  if (n < 2) return;
  int* ord = o.order.data();
  float best = eval(s, o, ord, n, s.t_s, s.pos, nullptr);
  std::array<int, UAVJAM_MAX_NODES> tmp;
  for (int pass = 0; pass < passes; ++pass) {
    bool improved = false;
    for (int i = 0; i < n - 1; ++i) {  // 2-opt
      for (int j = i + 1; j < n; ++j) {
        std::reverse(ord + i, ord + j + 1);
        const float c = eval(s, o, ord, n, s.t_s, s.pos, nullptr);
        if (c < best - 1e-4f) {
          best = c;
          improved = true;
        } else {
          std::reverse(ord + i, ord + j + 1);
        }
      }
    }
    for (int len = 1; len <= 3 && len < n; ++len) {  // or-opt: move a run of 1..3 elsewhere
      for (int i = 0; i + len <= n; ++i) {
        for (int j = 0; j + len <= n; ++j) {
          if (j == i) continue;
          int m = 0;
          for (int k = 0; k < n; ++k) if (k < i || k >= i + len) tmp[m++] = ord[k];
          // insert the run at position j of the remaining sequence
          std::array<int, UAVJAM_MAX_NODES> cand;
          int q = 0;
          for (int k = 0; k < j; ++k) cand[q++] = tmp[k];
          for (int k = 0; k < len; ++k) cand[q++] = ord[i + k];
          for (int k = j; k < n - len; ++k) cand[q++] = tmp[k];
          const float c = eval(s, o, cand.data(), n, s.t_s, s.pos, nullptr);
          if (c < best - 1e-4f) {
            best = c;
            std::copy(cand.begin(), cand.begin() + n, ord);
            improved = true;
          }
        }
      }
    }
    if (!improved) break;
  }
}

void Oracle::optimise_points(const Slot& s, OracleSlot& o) {
  const int n = o.n_order;
  const float v = w_.scenario().vmax_mps;
  std::array<float, UAVJAM_MAX_NODES> fin;
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (int k = 0; k < n; ++k) {
      (void)eval(s, o, o.order.data(), n, s.t_s, s.pos, fin.data());
      const int i = o.order[k];
      const Vec2 from = k == 0 ? s.pos : o.cands[static_cast<size_t>(o.order[k - 1]) * kOracleCands + o.cand[o.order[k - 1]]].p;
      const float t_dep = k == 0 ? s.t_s : fin[k - 1];
      const Vec2 to = k + 1 < n ? o.cands[static_cast<size_t>(o.order[k + 1]) * kOracleCands + o.cand[o.order[k + 1]]].p
                                : s.ep.goal;
      int best_c = o.cand[i];
      float best = INFINITY;
      for (int c = 0; c < o.n_cands[i]; ++c) {
        const float f = node_finish(s, o, i, c, from, t_dep, nullptr);
        const float cost = f + route(o.cands[static_cast<size_t>(i) * kOracleCands + c].p, to, nullptr) / v;
        if (cost < best - 1e-4f) {
          best = cost;
          best_c = c;
        }
      }
      o.cand[i] = best_c;
    }
  }
}

void Oracle::drop_for_deadline(const Slot& s, OracleSlot& o) {
  const float limit = w_.config().deadline_s + kDropSlack;
  std::array<int, UAVJAM_MAX_NODES> tmp;
  float cur = eval(s, o, o.order.data(), o.n_order, s.t_s, s.pos, nullptr);
  while (o.n_order > 0 && cur > limit) {
    int best_k = -1;
    float best_score = INFINITY, best_t = cur;
    for (int k = 0; k < o.n_order; ++k) {
      int m = 0;
      for (int q = 0; q < o.n_order; ++q) if (q != k) tmp[m++] = o.order[q];
      const float t = eval(s, o, tmp.data(), m, s.t_s, s.pos, nullptr);
      const float saved = std::isfinite(cur) ? cur - t : 1e6f;
      const float score = s.ledger.remaining[o.order[k]] / std::max(saved, 1e-3f);
      if (score < best_score) {
        best_score = score;
        best_k = k;
        best_t = t;
      }
    }
    if (best_k < 0) break;
    o.dropped[o.order[best_k]] = 1;
    for (int q = best_k; q + 1 < o.n_order; ++q) o.order[q] = o.order[q + 1];
    o.n_order--;
    cur = best_t;
  }
}

// Inserts the wanted nodes not in the order, each at its cheapest position: the nearest to the tour
// (start, goal, nodes in it) first, or the farthest first.
void Oracle::insert_missing(const Slot& s, OracleSlot& o, const uint8_t* want, int nn, bool farthest) const {
  std::array<uint8_t, UAVJAM_MAX_NODES> in;
  for (int i = 0; i < nn; ++i) in[i] = 0;
  for (int k = 0; k < o.n_order; ++k) in[o.order[k]] = 1;
  std::array<int, UAVJAM_MAX_NODES> tmp;
  for (;;) {
    int pick = -1;
    float pd = farthest ? -1.0f : INFINITY;
    for (int i = 0; i < nn; ++i) {
      if (!want[i] || in[i]) continue;
      float d = std::min((s.ep.nodes[i] - s.pos).norm(), (s.ep.nodes[i] - s.ep.goal).norm());
      for (int k = 0; k < o.n_order; ++k) d = std::min(d, (s.ep.nodes[i] - s.ep.nodes[o.order[k]]).norm());
      if (farthest ? d > pd : d < pd) {
        pd = d;
        pick = i;
      }
    }
    if (pick < 0) break;
    int bpos = 0;
    float bt = INFINITY;
    for (int pos = 0; pos <= o.n_order; ++pos) {
      int m = 0;
      for (int k = 0; k < pos; ++k) tmp[m++] = o.order[k];
      tmp[m++] = pick;
      for (int k = pos; k < o.n_order; ++k) tmp[m++] = o.order[k];
      const float t = eval(s, o, tmp.data(), m, s.t_s, s.pos, nullptr);
      if (t < bt) {
        bt = t;
        bpos = pos;
      }
    }
    for (int k = o.n_order; k > bpos; --k) o.order[k] = o.order[k - 1];
    o.order[bpos] = pick;
    o.n_order++;
    in[pick] = 1;
  }
}

// 2-opt / or-opt and point moves: the full round on a new plan, one cheap pass on a kept one.
void Oracle::improve(const Slot& s, OracleSlot& o, bool full) {
  if (full) {
    optimise_order(s, o, 4);
    optimise_points(s, o);
    optimise_order(s, o, 2);
    optimise_points(s, o);
  } else {
    optimise_points(s, o);
    optimise_order(s, o, 1);
  }
}

void Oracle::plan(const Slot& s, OracleSlot& o, bool full) {
  if (full || w_.config().jammer_kind == UJ_JAMMER_UAV) make_cands(s, o);
  const int nmax = static_cast<int>(o.cands.size() / kOracleCands);
  const int nn = std::min(s.ep.n_nodes, nmax);
  std::array<uint8_t, UAVJAM_MAX_NODES> want;
  int n_want = 0;
  for (int i = 0; i < nn; ++i) {
    want[i] = uavjam_ledger_is_active(&s.ledger, static_cast<uint32_t>(i)) && o.usable[i];
    n_want += want[i];
    o.dropped[i] = 0;
  }
  if (full) {
    for (int i = 0; i < nn; ++i) {  // first point: the best rate now
      int bc = 0;
      float br = -1.0f;
      for (int c = 0; c < o.n_cands[i]; ++c) {
        const OracleCand& cd = o.cands[static_cast<size_t>(i) * kOracleCands + c];
        const float r = std::max(cd.r_on, cd.r_off);
        if (r > br + 1e-3f) {
          br = r;
          bc = c;
        }
      }
      o.cand[i] = bc;
    }
    o.n_order = 0;
  } else {  // keep the order of the nodes still wanted
    int m = 0;
    for (int k = 0; k < o.n_order; ++k) if (o.order[k] < nn && want[o.order[k]]) o.order[m++] = o.order[k];
    o.n_order = m;
  }
  if (full) {  // two starts (nearest and farthest insertion), each improved; the better plan is kept
    const std::array<int, UAVJAM_MAX_NODES> cand0 = o.cand;
    insert_missing(s, o, want.data(), nn, false);
    improve(s, o, true);
    const float t_near = eval(s, o, o.order.data(), o.n_order, s.t_s, s.pos, nullptr);
    const std::array<int, UAVJAM_MAX_NODES> ord_near = o.order, cand_near = o.cand;
    const int n_near = o.n_order;
    o.cand = cand0;
    o.n_order = 0;
    insert_missing(s, o, want.data(), nn, true);
    improve(s, o, true);
    if (!(eval(s, o, o.order.data(), o.n_order, s.t_s, s.pos, nullptr) < t_near)) {
      o.order = ord_near;
      o.cand = cand_near;
      o.n_order = n_near;
    }
  } else {
    insert_missing(s, o, want.data(), nn, false);
    improve(s, o, false);
  }
  if (o.mode == kOracleOnTime) drop_for_deadline(s, o);
  o.steps_since_plan = 0;
  o.n_active_at_plan = uavjam_ledger_n_active(&s.ledger);
  o.jam_on_at_plan = on_at(s, s.t_s);
}

// Clear of no-fly zones (grown by the step margin) and inside the area on the segment a -> b.
bool Oracle::clear(const Vec2& a, const Vec2& b) const {
  const Scenario& sc = w_.scenario();
  if (!inside_r(grow(sc.area, -kStepMargin), b)) return false;
  for (const Rect& r : sc.nfz) if (segment_hits(grow(r, kStepMargin), a, b)) return false;
  return true;
}

// Can the UAV at p with heading h still turn away from the border and the zones? Hover never
// turns, so a UAV nosing into a wall at the slowest speed can be trapped: the heading must point
// along 3 m of clear space, or become so within `depth` slowest turning steps.
bool Oracle::escapable(const Vec2& p, const Vec2& h, int depth) const {
  const Scenario& sc = w_.scenario();
  if (clear(p, p + 3.0f * h)) return true;
  if (depth == 0) return false;
  const float mt = sc.max_turn_deg * (UAVJAM_PI_F / 180.0f), vmin = sc.vmax_mps / static_cast<float>(sc.n_speeds);
  const float c = std::cos(mt), sn = std::sin(mt);
  for (int sg = -1; sg <= 1; sg += 2) {
    const Vec2 h2(h.x() * c - sg * h.y() * sn, sg * h.x() * sn + h.y() * c);
    const Vec2 q = p + h2 * (vmin * sc.dt_s);
    if (clear(p, q) && escapable(q, h2, depth - 1)) return true;
  }
  return false;
}

// Time to the goal from p with heading h: straight legs at top speed, the turn beyond one step's.
float Oracle::goal_time(const Slot& s, const Vec2& p, const Vec2& h) const {
  const Scenario& sc = w_.scenario();
  Vec2 first;
  const float len = route(p, s.ep.goal, &first);
  const float d = std::max(0.0f, len - sc.arrival_radius_m + 0.2f);
  const Vec2 u = first - p;
  float turn = 0.0f;
  if (u.norm() > 1e-3f) {
    const float ang = std::acos(std::clamp(h.dot(u.normalized()), -1.0f, 1.0f));
    const float mt = sc.max_turn_deg * (UAVJAM_PI_F / 180.0f);
    turn = std::max(0.0f, ang - mt) / mt;
  }
  return d / sc.vmax_mps + turn;
}

int32_t Oracle::action(uint32_t i, int mode) {
  const Slot& s = w_.slot(i);
  OracleSlot& o = st_[i];
  const Scenario& sc = w_.scenario();
  const uj_config_t& cfg = w_.config();
  const float dt = sc.dt_s, v = sc.vmax_mps;
  const bool fresh = !o.init || o.seed != s.ep.seed || o.index != s.ep.index || s.t_s < o.last_t || o.mode != mode;
  if (fresh) {
    o.init = true;
    o.seed = s.ep.seed;
    o.index = s.ep.index;
    o.mode = mode;
    plan(s, o, true);
  } else if ((cfg.jammer_kind == UJ_JAMMER_PERIODIC || vj_switches()) && on_at(s, s.t_s) != o.jam_on_at_plan) {
    plan(s, o, true);
  } else if (uavjam_ledger_n_active(&s.ledger) != o.n_active_at_plan || o.steps_since_plan >= 10 ||
             (cfg.jammer_kind == UJ_JAMMER_UAV && o.steps_since_plan >= 5)) {
    plan(s, o, false);
  }
  o.last_t = s.t_s;
  o.steps_since_plan++;

  // the plan's target: the collection point of the first node with data left, else the goal
  int node = -1, after = -1;
  for (int k = 0; k < o.n_order && after < 0; ++k) {
    if (!uavjam_ledger_is_active(&s.ledger, static_cast<uint32_t>(o.order[k]))) continue;
    if (node < 0) node = o.order[k];
    else after = o.order[k];
  }
  Vec2 target = s.ep.goal;
  float r_ref = 2.0f;
  if (node >= 0) {
    const OracleCand& cd = o.cands[static_cast<size_t>(node) * kOracleCands + o.cand[node]];
    target = cd.p;
    const bool on = on_at(s, s.t_s);
    const float r = on ? cd.r_on : cd.r_off;
    if (r > 0.0f) r_ref = r;
    // Collecting while moving: inside the node's region, when flying straight on towards the
    // next point keeps it reliable long enough to finish (it is the scheduled node), go there.
    const float r_here = rate_at(s, node, s.pos, on);
    if (r_here > 0.0f && s.ctx.obs.sched_node == node) {
      const Vec2 nextp = after >= 0 ? o.cands[static_cast<size_t>(after) * kOracleCands + o.cand[after]].p : s.ep.goal;
      Vec2 first;
      (void)route(s.pos, nextp, &first);
      const Vec2 d = first - s.pos;
      const float len = d.norm();
      if (len > 1e-3f) {
        const Vec2 u = d / len;
        const float need = s.ledger.remaining[node] / r_here * sc.vmax_mps + 1.0f;  // metres of flight
        float l = 0.0f;
        const float stepm = 0.5f;
        while (l < need && l < len && rate_at(s, node, s.pos + u * (l + stepm), on) > 0.0f) l += stepm;
        if (l >= need) target = first;
      }
    }
  }
  Vec2 way;
  const float rest = route(s.pos, target, &way) - (way - s.pos).norm();  // beyond the first waypoint

  const float rsum = sc.radius_m + sc.other_radius_m;
  const float mt = sc.max_turn_deg * (UAVJAM_PI_F / 180.0f);
  const int32_t sched = s.ctx.obs.sched_node;
  const bool can_collect = sched != UAVJAM_NO_NODE && uavjam_ledger_is_active(&s.ledger, static_cast<uint32_t>(sched));
  const Rect inner = grow(sc.area, -kStepMargin);
  const float hu[2] = {s.ctx.heading_unit[0], s.ctx.heading_unit[1]};

  int32_t best_a = 0, goal_a = 0;
  float best = INFINITY, best_goal = INFINITY;
  for (uint32_t a = 0; a < w_.n_actions(); ++a) {
    float vel[2], nh[2];
    if (uavjam_actions_decode(&s.ctx.actions, a, hu, vel, nh) != UAVJAM_OK) continue;
    const Vec2 vv(vel[0], vel[1]), h(nh[0], nh[1]);
    const Vec2 p1 = s.pos + vv * dt;
    float pen = 0.0f;
    if (!inside_r(inner, p1)) pen += 1e4f;
    for (const Rect& r : sc.nfz) if (segment_hits(grow(r, kStepMargin), s.pos, p1)) pen += 1e4f;
    if (pen == 0.0f && !escapable(p1, h, 3)) pen += 1e3f;  // a heading that leads into a trap
    for (int k = 0; k < s.ep.n_other; ++k) {
      // this step at constant velocities (hard) and the next 3 s likewise (soft: ORCA bends the
      // others' paths, so keep a berth; a wider one makes a UAV flying alongside push ours away)
      const Vec2 r0 = s.opos[k] - s.pos, vr = s.ovel[k] - vv;
      const float dmin = min_distance(r0, vr, dt);
      if (dmin < rsum + 0.3f) pen += 1e3f;
      const float dh = min_distance(r0, vr, 3.0f * dt);
      if (dh < rsum + kBerth) pen += 3.0f * (rsum + kBerth - dh);
    }
    // data this step: the node the world schedules, at the world's sub-steps
    float amount = 0.0f;
    if (can_collect && node >= 0) {
      const int K = sc.substeps;
      const float hs = dt / static_cast<float>(K);
      const Vec2 nd = s.ep.nodes[sched];
      for (int q = 0; q < K; ++q) {
        const float tau = (static_cast<float>(q) + 0.5f) * hs;
        const Vec2 p = s.pos + vv * tau;
        const float rx = uavjam_rx_power_w(sc.node_power_w, sc.path_loss_exp, (p - nd).norm(), sc.altitude_m);
        const float inw = sc.noise_w + w_.interference_w(s, p, s.t_s + tau, s.jpos);
        amount += uavjam_rate_eff(uavjam_sinr(rx, inw, 0.0f), cfg.sinr_threshold) * hs;
      }
      amount = std::min(amount, s.ledger.remaining[sched]);
    }
    const Vec2 u = way - p1;
    const float du = u.norm();
    float turn = 0.0f;
    if (du > 1e-3f) turn = std::acos(std::clamp(h.dot(u / du), -1.0f, 1.0f)) / mt * 0.5f * std::min(1.0f, du);
    float score = (du + rest) / v + turn - amount / r_ref + pen;
    // hover never turns: away from the target and collecting nothing it only loses the step
    if (a == UAVJAM_ACTION_HOVER && amount <= 0.0f && du > 1.0f) score += 1.0f;
    const float tg = goal_time(s, p1, h);
    if (mode == kOracleOnTime && s.t_s + dt + tg + 1.0f > cfg.deadline_s) {
      // leaving now or later is late: this action only counts in the race to the goal
      if (tg + pen < best_goal) {
        best_goal = tg + pen;
        goal_a = static_cast<int32_t>(a);
      }
      continue;
    }
    if (tg + pen < best_goal) {
      best_goal = tg + pen;
      goal_a = static_cast<int32_t>(a);
    }
    if (score < best) {
      best = score;
      best_a = static_cast<int32_t>(a);
    }
  }
  if (!std::isfinite(best)) return goal_a;
  return best_a;
}

}  // namespace uj
