// Checks firmware_sim/world/orca.{h,cpp} against RVO2 (tests/data/orca/*.csv,
// made by tools/build/gen_orca_oracle.py with pyrvo) and with unit cases.
//
// Usage: test_orca [DATA_DIR]   (default $UAVJAM_ORCA_DATA, else tests/data/orca
//        relative to the working directory: run it from the repo root)
// Output: CMocka's report (TAP with CMOCKA_MESSAGE_OUTPUT=TAP), diagnostics as
// "# ..." lines, the count of individual checks per test (tests/world/cmocka_cxx.hpp);
// exits non-zero if any check failed.
//
// Build without FP contraction (-ffp-contract=off, no -ffast-math), as the
// project's DETERMINISM flags do: the oracle matches RVO2 bit for bit then.
// Some random.csv scenes are exact head-on pairs (velocities along the line of
// centres), on ORCA's left-leg/right-leg knife edge where rounding picks the
// branch; with FMA contraction a few of them take the other leg (|dv| ~ 3 m/s).
#include "orca.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

using uj::OrcaAgent;
using uj::OrcaLine;
using uj::OrcaTrace;
using uj::Vec2;

// ------------------------------------------------------------ heap counter
// orca_step must not allocate: count every operator new while it runs.
static long g_allocs = 0;
void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#include "cmocka_cxx.hpp"

static const float kTol = 1e-3F;  // m/s, the acceptance bound against RVO2

static float dist(const Vec2& a, const Vec2& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y();
  return std::sqrt(dx * dx + dy * dy);
}

// ------------------------------------------------------------ oracle files
struct Row {
  int scene, step, agent;
  float dt;
  bool controlled;
  OrcaAgent a;
  Vec2 new_vel;
  std::vector<int> neighbors;
  bool has_lines;
  std::vector<OrcaLine> lines;
};

static std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

static float to_f(const std::string& s) {
  char* end = nullptr;
  const float v = std::strtof(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') {
    std::fprintf(stderr, "bad number '%s'\n", s.c_str());
    std::exit(2);
  }
  return v;
}

static bool load(const std::string& path, std::vector<Row>& rows) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {  // the column line
      header_seen = true;
      continue;
    }
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != 20) {
      std::fprintf(stderr, "%s: bad row (%zu fields): %s\n", path.c_str(), f.size(), line.c_str());
      std::exit(2);
    }
    Row r;
    r.scene = std::atoi(f[0].c_str());
    r.step = std::atoi(f[1].c_str());
    r.dt = to_f(f[2]);
    r.agent = std::atoi(f[3].c_str());
    r.controlled = f[4] == "1";
    r.a.pos = Vec2(to_f(f[5]), to_f(f[6]));
    r.a.vel = Vec2(to_f(f[7]), to_f(f[8]));
    r.a.pref_vel = Vec2(to_f(f[9]), to_f(f[10]));
    r.a.radius = to_f(f[11]);
    r.a.max_speed = to_f(f[12]);
    r.a.time_horizon = to_f(f[13]);
    r.a.neighbor_dist = to_f(f[14]);
    r.a.max_neighbors = std::atoi(f[15].c_str());
    r.new_vel = Vec2(to_f(f[16]), to_f(f[17]));
    for (const std::string& t : split(f[18], ' '))
      if (!t.empty()) r.neighbors.push_back(std::atoi(t.c_str()));
    r.has_lines = f[19] != "-";
    if (r.has_lines) {
      std::vector<float> v;
      for (const std::string& t : split(f[19], ' '))
        if (!t.empty()) v.push_back(to_f(t));
      if (v.size() % 4 != 0) {
        std::fprintf(stderr, "%s: bad lines field\n", path.c_str());
        std::exit(2);
      }
      for (std::size_t k = 0; k < v.size(); k += 4) {
        OrcaLine l;
        l.point = Vec2(v[k], v[k + 1]);
        l.direction = Vec2(v[k + 2], v[k + 3]);
        r.lines.push_back(l);
      }
    }
    rows.push_back(r);
  }
  return header_seen;
}

struct OracleStats {
  int checked = 0, exact = 0, over_tol = 0, nb_mismatch = 0, nb_ties = 0, line_mismatch = 0;
  int lp3 = 0, snapshots = 0, skipped_uncontrolled = 0;
  int kinds[4] = {0, 0, 0, 0};
  float max_err = 0.0F, max_line_err = 0.0F;
};

static void check_oracle_file(const std::string& dir, const char* name, bool require_coverage) {
  std::vector<Row> rows;
  const std::string path = dir + "/" + name;
  const bool ok = load(path, rows);
  CHECK(ok && !rows.empty(), "cannot read oracle file %s", path.c_str());
  if (!ok || rows.empty()) return;

  OracleStats st;
  std::size_t b = 0;
  while (b < rows.size()) {
    std::size_t e = b;
    while (e < rows.size() && rows[e].scene == rows[b].scene && rows[e].step == rows[b].step) ++e;
    const int n = static_cast<int>(e - b);
    std::vector<OrcaAgent> agents(n);
    std::vector<Vec2> out(n);
    std::unique_ptr<bool[]> controlled(new bool[n]);
    bool order_ok = true;
    for (int i = 0; i < n; ++i) {
      agents[i] = rows[b + i].a;
      controlled[i] = rows[b + i].controlled;
      order_ok = order_ok && rows[b + i].agent == i && rows[b + i].dt == rows[b].dt;
    }
    CHECK(order_ok, "%s: scene %d step %d: rows not in agent order", name, rows[b].scene, rows[b].step);
    const float dt = rows[b].dt;

    const long allocs_before = g_allocs;
    const int rc = uj::orca_step(agents.data(), n, dt, controlled.get(), out.data());
    const long allocs = g_allocs - allocs_before;
    CHECK(rc == uj::ORCA_OK && allocs == 0, "%s: scene %d step %d: rc %d, %ld heap allocations",
          name, rows[b].scene, rows[b].step, rc, allocs);
    ++st.snapshots;

    for (int i = 0; i < n; ++i) {
      const Row& r = rows[b + i];
      if (!r.controlled) {
        ++st.skipped_uncontrolled;
        CHECK(out[i] == r.a.vel, "%s: uncontrolled agent's new_vel must be its velocity", name);
        continue;
      }
      const float err = dist(out[i], r.new_vel);
      ++st.checked;
      if (out[i] == r.new_vel) ++st.exact;
      if (err > st.max_err) st.max_err = err;
      CHECK(err <= kTol, "%s: scene %d step %d agent %d: ours (%.7g, %.7g) RVO2 (%.7g, %.7g) err %.3g",
            name, r.scene, r.step, i, out[i].x(), out[i].y(), r.new_vel.x(), r.new_vel.y(), err);
      if (!(err <= kTol)) ++st.over_tol;

      // Neighbours and ORCA lines, in RVO2's order.
      OrcaTrace tr;
      const Vec2 v = uj::orca_agent_new_velocity(agents.data(), n, i, dt, &tr);
      CHECK(v == out[i], "%s: orca_step and orca_agent_new_velocity disagree", name);
      bool same_nb = tr.num_neighbors == static_cast<int>(r.neighbors.size());
      for (int k = 0; same_nb && k < tr.num_neighbors; ++k)
        same_nb = tr.neighbors[k].index == r.neighbors[k];
      if (!same_nb) {
        // Allowed only where RVO2's kd-tree broke an exact tie of squared
        // distance differently: the squared distances, in order, must agree.
        bool tie = tr.num_neighbors == static_cast<int>(r.neighbors.size());
        for (int k = 0; tie && k < tr.num_neighbors; ++k) {
          const Vec2 d = agents[i].pos - agents[r.neighbors[k]].pos;
          tie = tr.neighbors[k].dist_sq == d.x() * d.x() + d.y() * d.y();
        }
        if (tie) {
          ++st.nb_ties;
        } else {
          ++st.nb_mismatch;
          std::printf("# %s: scene %d step %d agent %d: neighbour list differs from RVO2's\n",
                      name, r.scene, r.step, i);
        }
      }
      for (int k = 0; k < tr.num_lines; ++k) ++st.kinds[tr.line_kind[k]];
      if (tr.lp2_fail_line >= 0) ++st.lp3;
      if (r.has_lines) {
        bool same_lines = tr.num_lines == static_cast<int>(r.lines.size());
        for (int k = 0; same_lines && k < tr.num_lines; ++k) {
          const float el = std::fmax(dist(tr.lines[k].point, r.lines[k].point),
                                     dist(tr.lines[k].direction, r.lines[k].direction));
          if (el > st.max_line_err) st.max_line_err = el;
          same_lines = el <= kTol;
        }
        if (!same_lines) ++st.line_mismatch;
      }
    }
    b = e;
  }
  // Neighbour lists must be RVO2's (up to the order of exact distance ties);
  // the ORCA lines must match RVO2's, in order.
  CHECK(st.nb_mismatch == 0, "%s: %d agents with neighbour lists unlike RVO2's", name, st.nb_mismatch);
  CHECK(st.line_mismatch == 0, "%s: %d agents with ORCA lines unlike RVO2's", name, st.line_mismatch);
  if (require_coverage) {  // the data must exercise every branch of computeNewVelocity
    CHECK(st.kinds[0] > 0 && st.kinds[1] > 0 && st.kinds[2] > 0 && st.kinds[3] > 0 && st.lp3 > 0 &&
              st.skipped_uncontrolled > 0,
          "%s: branch coverage: cutoff %d left %d right %d collision %d linearProgram3 %d uncontrolled %d",
          name, st.kinds[0], st.kinds[1], st.kinds[2], st.kinds[3], st.lp3, st.skipped_uncontrolled);
  }
  std::printf(
      "# oracle %-14s %4d snapshots, %5d agent velocities checked (%d uncontrolled skipped): "
      "max |dv| %.3g m/s, %d bit-exact, %d over %.0e; max line err %.3g; "
      "%d neighbour lists in another order of exact ties; "
      "lines cutoff/left/right/collision %d/%d/%d/%d; linearProgram3 %d\n",
      name, st.snapshots, st.checked, st.skipped_uncontrolled, static_cast<double>(st.max_err),
      st.exact, st.over_tol, static_cast<double>(kTol), static_cast<double>(st.max_line_err), st.nb_ties, st.kinds[0], st.kinds[1], st.kinds[2],
      st.kinds[3], st.lp3);
}

// ------------------------------------------------------------ unit checks
static OrcaAgent make_agent(Vec2 pos, Vec2 vel, Vec2 pref, float radius = 1.5F,
                            float max_speed = 3.0F) {
  OrcaAgent a;
  a.pos = pos;
  a.vel = vel;
  a.pref_vel = pref;
  a.radius = radius;
  a.max_speed = max_speed;
  a.time_horizon = 5.0F;
  a.neighbor_dist = 25.0F;
  a.max_neighbors = 10;
  return a;
}

static void test_single_agent() {
  OrcaAgent a = make_agent(Vec2(1, 2), Vec2(0, 0), Vec2(5, 0));
  Vec2 v;
  CHECK(uj::orca_step(&a, 1, 1.0F, nullptr, &v) == uj::ORCA_OK, "rc");
  CHECK(std::fabs(v.x() - 3.0F) <= 1e-6F && std::fabs(v.y()) <= 1e-6F,
        "pref (5,0) clipped to max speed 3: got (%g, %g)", v.x(), v.y());
  a.pref_vel = Vec2(3, 4);
  uj::orca_step(&a, 1, 1.0F, nullptr, &v);
  CHECK(std::fabs(v.x() - 1.8F) <= 1e-6F && std::fabs(v.y() - 2.4F) <= 1e-6F,
        "pref (3,4) clipped to (1.8, 2.4): got (%g, %g)", v.x(), v.y());
  a.pref_vel = Vec2(1.0F, -2.0F);
  uj::orca_step(&a, 1, 1.0F, nullptr, &v);
  CHECK(v == a.pref_vel, "pref inside the speed circle is kept exactly: (%g, %g)", v.x(), v.y());

  // A second agent beyond neighbor_dist does not count.
  OrcaAgent two[2] = {make_agent(Vec2(0, 0), Vec2(0, 0), Vec2(1, 0)),
                      make_agent(Vec2(25.5F, 0), Vec2(0, 0), Vec2(-1, 0))};
  Vec2 v2[2];
  uj::orca_step(two, 2, 1.0F, nullptr, v2);
  CHECK(v2[0] == Vec2(1, 0) && v2[1] == Vec2(-1, 0), "agents 25.5 m apart ignore each other");
}

// Minimum distance between two agents moving linearly over [0, dt].
static float min_dist_segment(Vec2 p0, Vec2 v0, Vec2 p1, Vec2 v1, float dt) {
  const Vec2 d = p1 - p0, w = v1 - v0;
  const float ww = w.squaredNorm();
  float t = ww > 0.0F ? -d.dot(w) / ww : 0.0F;
  t = std::fmin(std::fmax(t, 0.0F), dt);
  return (d + t * w).norm();
}

static void test_head_on_swap(float dt, float offset) {
  OrcaAgent ag[2] = {make_agent(Vec2(-15, 0), Vec2(0, 0), Vec2(0, 0)),
                     make_agent(Vec2(15, offset), Vec2(0, 0), Vec2(0, 0))};
  const Vec2 goal[2] = {Vec2(15, offset), Vec2(-15, 0)};
  float min_d = 1e9F;
  int steps = 0, arrived = 0;
  const int max_steps = static_cast<int>(120.0F / dt);
  long allocs = 0;
  for (; steps < max_steps; ++steps) {
    arrived = 0;
    for (int i = 0; i < 2; ++i) {
      Vec2 g = goal[i] - ag[i].pos;
      const float len = g.norm();
      ag[i].pref_vel = len > ag[i].max_speed * dt ? Vec2(g * (ag[i].max_speed / len)) : Vec2(g / dt);
      if (len < 0.1F) ++arrived;
    }
    if (arrived == 2) break;
    Vec2 nv[2];
    const long a0 = g_allocs;
    uj::orca_step(ag, 2, dt, nullptr, nv);
    allocs += g_allocs - a0;
    min_d = std::fmin(min_d, min_dist_segment(ag[0].pos, nv[0], ag[1].pos, nv[1], dt));
    for (int i = 0; i < 2; ++i) {
      ag[i].vel = nv[i];
      ag[i].pos += nv[i] * dt;
    }
  }
  CHECK(arrived == 2, "head-on (dt %g, offset %g): both reach their goals (%d steps)", dt, offset, steps);
  CHECK(min_d >= 3.0F - 1e-3F, "head-on (dt %g, offset %g): min distance %.4f >= 3 m", dt, offset, min_d);
  CHECK(allocs == 0, "orca_step allocated %ld times", allocs);
  std::printf("# head-on swap dt %.2f offset %.1f: %d steps, min centre distance %.4f m (combined radius 3)\n",
              dt, offset, steps, min_d);
}

static void test_uncontrolled_neighbor() {
  // Typical UAV (index 0, not ORCA) flies straight at a hovering ORCA UAV.
  OrcaAgent ag[3] = {make_agent(Vec2(-10, 0), Vec2(3, 0), Vec2(0, 0)),
                     make_agent(Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)),
                     make_agent(Vec2(0, 20), Vec2(0, -3), Vec2(0, -3))};
  const bool ctl[3] = {false, true, true};
  Vec2 nv[3], all[3];
  CHECK(uj::orca_step(ag, 3, 1.0F, ctl, nv) == uj::ORCA_OK, "rc");
  CHECK(nv[0] == ag[0].vel, "uncontrolled agent keeps its true velocity");
  CHECK(nv[1].norm() > 0.1F, "the ORCA UAV moves out of the way: (%g, %g)", nv[1].x(), nv[1].y());
  uj::orca_step(ag, 3, 1.0F, nullptr, all);
  CHECK(all[1] == nv[1] && all[2] == nv[2], "controlled results do not depend on the mask");
  // Free run: the typical UAV never deviates; the ORCA UAV takes half the
  // avoidance each step (reciprocity assumed), which still suffices here.
  float min_d = 1e9F;
  for (int s = 0; s < 10; ++s) {
    uj::orca_step(ag, 3, 1.0F, ctl, nv);
    min_d = std::fmin(min_d, min_dist_segment(ag[0].pos, nv[0], ag[1].pos, nv[1], 1.0F));
    for (int i = 0; i < 3; ++i) {
      ag[i].vel = nv[i];
      ag[i].pos += nv[i];
    }
  }
  CHECK(ag[0].pos.isApprox(Vec2(20, 0)), "typical UAV flew straight: (%g, %g)", ag[0].pos.x(), ag[0].pos.y());
  std::printf("# uncontrolled typical UAV through a hovering ORCA UAV: min centre distance %.3f m\n", min_d);
}

static void test_neighbor_selection() {
  OrcaAgent ag[6];
  const float xs[6] = {0.0F, 9.0F, -4.0F, 6.0F, 30.0F, -2.5F};
  for (int i = 0; i < 6; ++i) ag[i] = make_agent(Vec2(xs[i], 0), Vec2(0, 0), Vec2(0, 0));
  ag[0].max_neighbors = 3;
  uj::OrcaNeighbor nb[ORCA_MAX_NEIGHBORS];
  int k = uj::orca_find_neighbors(ag, 6, 0, nb);
  CHECK(k == 3 && nb[0].index == 5 && nb[1].index == 2 && nb[2].index == 3,
        "3 nearest sorted by distance: got %d: %d %d %d", k, nb[0].index, nb[1].index, nb[2].index);
  ag[0].max_neighbors = 10;
  k = uj::orca_find_neighbors(ag, 6, 0, nb);
  CHECK(k == 4, "30 m is beyond neighbor_dist 25: got %d", k);
  ag[0].max_neighbors = 0;
  CHECK(uj::orca_find_neighbors(ag, 6, 0, nb) == 0, "max_neighbors 0: no neighbours");
}

static void test_degenerate_and_invalid() {
  // Coincident agents at equal velocity: RVO2 divides by zero (NaN); we separate them.
  OrcaAgent ag[2] = {make_agent(Vec2(1, 1), Vec2(0, 0), Vec2(0, 0)),
                     make_agent(Vec2(1, 1), Vec2(0, 0), Vec2(0, 0))};
  Vec2 nv[2];
  CHECK(uj::orca_step(ag, 2, 1.0F, nullptr, nv) == uj::ORCA_OK, "rc");
  CHECK(std::isfinite(nv[0].x()) && std::isfinite(nv[0].y()) && std::isfinite(nv[1].x()) &&
            std::isfinite(nv[1].y()), "coincident agents: finite velocities");
  CHECK(nv[0].x() > 0.0F && nv[1].x() < 0.0F, "coincident agents move apart: %g %g", nv[0].x(), nv[1].x());
  // Overlapping, relative velocity == relative position / dt.
  ag[1].pos = Vec2(2, 1);
  ag[0].vel = Vec2(0, 0);
  ag[1].vel = Vec2(-1, 0);  // v0 - v1 = (1,0) = (p1 - p0) / 1
  uj::orca_step(ag, 2, 1.0F, nullptr, nv);
  CHECK(std::isfinite(nv[0].x()) && std::isfinite(nv[1].x()) && nv[0].x() < nv[1].x(),
        "w == 0 collision: finite and apart: %g %g", nv[0].x(), nv[1].x());

  OrcaAgent good = make_agent(Vec2(0, 0), Vec2(0, 0), Vec2(1, 0));
  Vec2 v = Vec2(7, 7);
  CHECK(uj::orca_step(&good, 1, 0.0F, nullptr, &v) == uj::ORCA_EINVAL && v == Vec2(0, 0), "dt 0 refused, hover");
  CHECK(uj::orca_step(&good, -1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL, "n < 0 refused");
  CHECK(uj::orca_step(nullptr, 1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL, "null agents refused");
  CHECK(uj::orca_step(&good, 1, 1.0F, nullptr, nullptr) == uj::ORCA_EINVAL, "null output refused");
  CHECK(uj::orca_step(&good, 0, 1.0F, nullptr, nullptr) == uj::ORCA_OK, "n == 0 is fine");
  OrcaAgent bad = good;
  bad.pos.x() = NAN;
  v = Vec2(7, 7);
  CHECK(uj::orca_step(&bad, 1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL && v == Vec2(0, 0), "NaN refused");
  bad = good;
  bad.max_neighbors = ORCA_MAX_NEIGHBORS + 1;
  CHECK(uj::orca_step(&bad, 1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL, "max_neighbors too large refused");
  bad = good;
  bad.time_horizon = 0.0F;
  CHECK(uj::orca_step(&bad, 1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL, "time_horizon 0 refused");
  bad = good;
  bad.radius = -1.0F;
  CHECK(uj::orca_step(&bad, 1, 1.0F, nullptr, &v) == uj::ORCA_EINVAL, "negative radius refused");
  // An uncontrolled agent's own ORCA parameters are not read, nor checked.
  OrcaAgent pair[2] = {good, make_agent(Vec2(5, 0), Vec2(-1, 0), Vec2(0, 0))};
  pair[0].pref_vel.x() = NAN;
  pair[0].max_neighbors = -7;
  pair[0].time_horizon = 0.0F;
  const bool ctl[2] = {false, true};
  Vec2 pv[2];
  CHECK(uj::orca_step(pair, 2, 1.0F, ctl, pv) == uj::ORCA_OK && pv[0] == pair[0].vel &&
            std::isfinite(pv[1].x()), "uncontrolled agent: only pos, vel, radius matter");
  pair[0].vel.y() = INFINITY;
  CHECK(uj::orca_step(pair, 2, 1.0F, ctl, pv) == uj::ORCA_EINVAL, "uncontrolled agent's velocity is checked");
}

// The oracle's data directory (main sets it) and the parametrised cases as plain test bodies.
static std::string g_dir;
static void test_oracle_circle250() { check_oracle_file(g_dir, "circle250.csv", false); }
static void test_oracle_circle100() { check_oracle_file(g_dir, "circle100.csv", false); }
static void test_oracle_random() { check_oracle_file(g_dir, "random.csv", true); }
static void test_head_on_025() { test_head_on_swap(0.25F, 0.0F); }
static void test_head_on_1() { test_head_on_swap(1.0F, 0.0F); }
static void test_head_on_1_offset() { test_head_on_swap(1.0F, 0.5F); }

int main(int argc, char** argv) {
  const char* env = std::getenv("UAVJAM_ORCA_DATA");
  g_dir = argc > 1 ? argv[1] : (env != nullptr && *env ? env : "tests/data/orca");
  const struct CMUnitTest tests[] = {
      WT_TEST("RVO2 oracle: Circle example, 250 agents", test_oracle_circle250),
      WT_TEST("RVO2 oracle: Circle example, 100 agents", test_oracle_circle100),
      WT_TEST("RVO2 oracle: random scenes", test_oracle_random),
      WT_TEST("single agent: preferred velocity clipped to max speed", test_single_agent),
      WT_TEST("head-on swap, dt 0.25 s", test_head_on_025),
      WT_TEST("head-on swap, dt 1 s", test_head_on_1),
      WT_TEST("head-on swap, dt 1 s, 0.5 m offset", test_head_on_1_offset),
      WT_TEST("uncontrolled neighbour (typical UAV)", test_uncontrolled_neighbor),
      WT_TEST("neighbour selection", test_neighbor_selection),
      WT_TEST("degenerate and invalid input", test_degenerate_and_invalid),
  };
  return cmocka_run_group_tests_name("world ORCA", tests, nullptr, nullptr);
}
