#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "orca.h"
#include "geometry.hpp"
#include "rng.hpp"

namespace uj {
namespace {

bool inside(const Rect& r, const Vec2& p) {
  return p.x() >= r.min[0] && p.x() <= r.max[0] && p.y() >= r.min[1] && p.y() <= r.max[1];
}

Vec2 uniform_in(Rng& g, const Rect& r) {
  float x = g.uniform(r.min[0], r.max[0]);
  float y = g.uniform(r.min[1], r.max[1]);
  return Vec2(x, y);
}

// A point uniform on the border of the area.
Vec2 border_point(Rng& g, const Rect& a) {
  const float w = a.max[0] - a.min[0], h = a.max[1] - a.min[1];
  float u = g.uniform(0.0f, 2.0f * (w + h));
  if (u < w) return Vec2(a.min[0] + u, a.min[1]);
  u -= w;
  if (u < h) return Vec2(a.max[0], a.min[1] + u);
  u -= h;
  if (u < w) return Vec2(a.max[0] - u, a.max[1]);
  u -= w;
  return Vec2(a.min[0], a.max[1] - u);
}

}  // namespace

World::World(const Scenario& s, const uj_config_t& cfg, uint32_t n_envs)
    : scn_(s), cfg_(cfg), slots_(n_envs) {
  if (n_envs == 0 || n_envs > 65536) throw std::runtime_error("n_envs must be in [1, 65536]");
  if (cfg.jammer_kind < UJ_JAMMER_NONE || cfg.jammer_kind > UJ_JAMMER_UAV) {
    throw std::runtime_error("config: unknown jammer_kind");
  }
  if (cfg.jammer_kind == UJ_JAMMER_PERIODIC && !(cfg.jammer_on_s >= 0.0f && cfg.jammer_on_s <= 60.0f)) {
    throw std::runtime_error("config: periodic jammer on-time must be in [0, 60] s");
  }
  if (!(cfg.sinr_threshold > 0.0f) || !(cfg.deadline_s > 0.0f)) {
    throw std::runtime_error("config: sinr_threshold and deadline_s must be > 0");
  }
  if (uavjam_features_size(cfg.layout) == 0) throw std::runtime_error("config: unknown feature layout");
  uavjam_mission_default(&mission_template_);
  mission_template_.arrival_radius_m = s.arrival_radius_m;
  mission_template_.deadline_s = cfg.deadline_s;
  mission_template_.sinr_threshold = s.sinr_threshold;  // the onboard flag uses the test threshold
  mission_template_.dt_s = s.dt_s;
  mission_template_.vmax_mps = s.vmax_mps;
  mission_template_.max_turn_rad = s.max_turn_deg * (UAVJAM_PI_F / 180.0f);
  mission_template_.n_speeds = static_cast<uint32_t>(s.n_speeds);
  mission_template_.n_headings = static_cast<uint32_t>(s.n_headings);
  mission_template_.radius_m = s.radius_m;
  mission_template_.sensing_radius_m = s.sensing_radius_m;
  mission_template_.n_nfz = static_cast<uint32_t>(s.nfz.size());
  for (size_t k = 0; k < s.nfz.size(); ++k) {
    mission_template_.nfz[k] = uavjam_rect_t{{s.nfz[k].min[0], s.nfz[k].min[1]},
                                             {s.nfz[k].max[0], s.nfz[k].max[1]}};
  }
  mission_template_.layout = cfg.layout;
  // The simulator also flies policies outside their training envelope (generalisation tables):
  // accepted, and every command flagged UAVJAM_CMD_OUTSIDE_ENVELOPE.
  mission_template_.envelope_mode = UAVJAM_ENVELOPE_REPORT;
  obs_size_ = uavjam_features_size(cfg.layout);
  uavjam_actions_t set;
  if (uavjam_actions_init(&set, s.vmax_mps, mission_template_.max_turn_rad, mission_template_.n_speeds,
                          mission_template_.n_headings) != UAVJAM_OK) {
    throw std::runtime_error("scenario: invalid action set");
  }
  n_actions_ = uavjam_actions_count(&set);
  horizon_s_ = cfg.deadline_s * s.horizon_factor;
}

Episode World::make_episode(uint64_t seed, uint64_t index) const {
  Episode e;
  e.seed = seed;
  e.index = index;
  Rng gn(seed, index, kStreamNodes);
  e.n_nodes = gn.integer(scn_.nodes_min, scn_.nodes_max);
  for (int n = 0; n < e.n_nodes; ++n) {
    for (int tries = 0;; ++tries) {
      if (tries > 100000) throw std::runtime_error("scenario: cannot place nodes (separation too large?)");
      Vec2 p = uniform_in(gn, scn_.node_area);
      bool ok = true;
      for (const Rect& r : scn_.nfz) ok = ok && !inside(r, p);
      for (int m = 0; m < n && ok; ++m) ok = (p - e.nodes[m]).norm() >= scn_.node_min_sep_m;
      if (ok) {
        e.nodes[n] = p;
        break;
      }
    }
  }
  e.data_total = scn_.data_per_node * static_cast<float>(e.n_nodes);
  Rng gs(seed, index, kStreamStartGoal);
  e.start = uniform_in(gs, scn_.start_area);
  e.goal = uniform_in(gs, scn_.goal_area);
  Rng go(seed, index, kStreamOthers);
  e.n_other = scn_.n_other;
  for (int k = 0; k < e.n_other; ++k) {
    for (int tries = 0;; ++tries) {
      Vec2 a = border_point(go, scn_.area), b = border_point(go, scn_.area);
      bool ok = (a - e.start).norm() >= 10.0f && (b - a).norm() >= 50.0f;
      for (int m = 0; m < k && ok; ++m) ok = (a - e.other_start[m]).norm() >= 5.0f;
      if (ok || tries > 10000) {
        e.other_start[k] = a;
        e.other_goal[k] = b;
        break;
      }
    }
  }
  Rng gj(seed, index, kStreamJammer);
  e.periodic_phase_s = gj.uniform(0.0f, 60.0f);
  e.vj_pos = cfg_.vj_random_pos ? uniform_in(gj, scn_.area) : Vec2(cfg_.vj_pos_m[0], cfg_.vj_pos_m[1]);
  return e;
}

Vec2 World::new_other_goal(Slot& s, int k) const {
  Rng g(s.ep.seed, s.ep.index, kStreamOtherGoals);
  // advance to this slot's counter so goals are a function of (seed, episode, how many so far)
  for (uint64_t c = 0; c < s.other_goal_ctr; ++c) (void)g.next_u64();
  Vec2 b;
  for (int tries = 0; tries < 1000; ++tries) {
    b = border_point(g, scn_.area);
    if ((b - s.opos[k]).norm() >= 50.0f) break;
  }
  s.other_goal_ctr = g.counter();
  return b;
}

bool World::jammer_on(const Slot& s, float t_s) const {
  switch (cfg_.jammer_kind) {
    case UJ_JAMMER_NONE: return false;
    case UJ_JAMMER_PERIODIC: {  // in double, so the on/off edges do not move by float rounding
      double u = std::fmod(static_cast<double>(t_s) - static_cast<double>(s.ep.periodic_phase_s), 60.0);
      if (u < 0.0) u += 60.0;
      return u < static_cast<double>(cfg_.jammer_on_s);
    }
    default: return true;
  }
}

float World::interference_w(const Slot& s, const Vec2& p, float t_s, Vec2 jpos) const {
  float i_w = 0.0f;
  const float a = scn_.path_loss_exp, h = scn_.altitude_m;
  if (cfg_.jammer_kind != UJ_JAMMER_NONE && jammer_on(s, t_s)) {
    const float hj = cfg_.jammer_kind == UJ_JAMMER_UAV ? cfg_.jammer_altitude_m : 0.0f;
    i_w += uavjam_jammer_interference_w(cfg_.jammer_power_w, a, (p - jpos).norm(), h, hj);
  }
  if (cfg_.vj_enabled) {
    i_w += uavjam_jammer_interference_w(cfg_.vj_power_w, a, (p - s.ep.vj_pos).norm(), h, 0.0f);
  }
  return i_w;
}

void World::sense(Slot& s, uavjam_sensor_t& sensor, uavjam_radio_t& radio) const {
  std::memset(&sensor, 0, sizeof sensor);
  std::memset(&radio, 0, sizeof radio);
  sensor.seq = s.seq;
  sensor.t_s = s.t_s;
  sensor.pos_m[0] = s.pos.x();
  sensor.pos_m[1] = s.pos.y();
  sensor.vel_mps[0] = s.vel.x();
  sensor.vel_mps[1] = s.vel.y();
  sensor.heading_rad = s.heading_rad;
  const float rs2 = scn_.sensing_radius_m * scn_.sensing_radius_m;
  for (int k = 0; k < s.ep.n_other && sensor.n_neighbours < UAVJAM_MAX_NEIGHBOURS; ++k) {
    if ((s.opos[k] - s.pos).squaredNorm() > rs2) continue;
    uavjam_neighbour_t& nb = sensor.neighbours[sensor.n_neighbours++];
    nb.pos_m[0] = s.opos[k].x();
    nb.pos_m[1] = s.opos[k].y();
    nb.vel_mps[0] = s.ovel[k].x();
    nb.vel_mps[1] = s.ovel[k].y();
    nb.radius_m = scn_.other_radius_m;
  }
  if (cfg_.jammer_kind == UJ_JAMMER_UAV && (s.jpos - s.pos).squaredNorm() <= rs2) {
    sensor.jammer_seen = 1;
    sensor.jammer_pos_m[0] = s.jpos.x();
    sensor.jammer_pos_m[1] = s.jpos.y();
    sensor.jammer_vel_mps[0] = s.jvel.x();
    sensor.jammer_vel_mps[1] = s.jvel.y();
  }
  radio.seq = s.seq;
  radio.n_nodes = static_cast<uint32_t>(s.ep.n_nodes);
  for (int n = 0; n < s.ep.n_nodes; ++n) {
    radio.rsrp_w[n] = uavjam_rx_power_w(scn_.node_power_w, scn_.path_loss_exp,
                                        (s.pos - s.ep.nodes[n]).norm(), scn_.altitude_m);
  }
  radio.in_w = scn_.noise_w + interference_w(s, s.pos, s.t_s, s.jpos);
  radio.rx_node = s.rx_node;
  radio.rx_data = s.rx_data;
}

void World::observe(Slot& s, float* obs) {
  sense(s, s.sensor, s.radio);
  if (s.ctx.model) {  // flight path: observe + forward pass + act, in libuavjam
    const int err = uavjam_step(&s.ctx, &s.sensor, &s.radio, &s.cmd);
    if (err != UAVJAM_OK) {
      throw std::runtime_error(std::string("uavjam_step refused the world's report: ") + uavjam_strerror(err));
    }
    s.onboard_action = static_cast<int32_t>(s.cmd.action);
    std::memcpy(obs, s.ctx.obs.x, sizeof(float) * obs_size_);
  } else {
    uavjam_obs_t o;
    const int err = uavjam_observe(&s.ctx, &s.sensor, &s.radio, &o);
    if (err != UAVJAM_OK) {
      throw std::runtime_error(std::string("uavjam_observe refused the world's report: ") + uavjam_strerror(err));
    }
    s.onboard_action = -1;
    std::memcpy(obs, o.x, sizeof(float) * obs_size_);
  }
  s.seq++;
}

void World::reset(uint32_t i, uint64_t seed, uint64_t episode, float* obs) {
  Slot& s = slots_[i];
  s.ep = make_episode(seed, episode);
  uavjam_mission_t m = mission_template_;
  m.n_nodes = static_cast<uint32_t>(s.ep.n_nodes);
  for (int n = 0; n < s.ep.n_nodes; ++n) {
    m.node_pos_m[n][0] = s.ep.nodes[n].x();
    m.node_pos_m[n][1] = s.ep.nodes[n].y();
    m.node_data[n] = scn_.data_per_node;
  }
  m.dest_m[0] = s.ep.goal.x();
  m.dest_m[1] = s.ep.goal.y();
  int err = uavjam_init(&s.ctx, &m, model_);
  if (err != UAVJAM_OK) throw std::runtime_error(std::string("uavjam_init: ") + uavjam_strerror(err));
  (void)uavjam_ledger_init(&s.ledger, m.node_data, m.n_nodes);
  s.pos = s.ep.start;
  s.vel = Vec2::Zero();
  const Vec2 to_goal = s.ep.goal - s.ep.start;
  s.heading_rad = uavjam_atan2f(to_goal.y(), to_goal.x());
  float sn, cs;
  uavjam_sincosf(s.heading_rad, &sn, &cs);
  s.heading = Vec2(cs, sn);
  for (int k = 0; k < s.ep.n_other; ++k) {
    s.opos[k] = s.ep.other_start[k];
    s.ovel[k] = Vec2::Zero();
    s.ogoal[k] = s.ep.other_goal[k];
  }
  s.other_goal_ctr = 0;
  s.jpos = Vec2(cfg_.jammer_pos_m[0], cfg_.jammer_pos_m[1]);
  s.jvel = Vec2::Zero();
  s.t_s = 0.0f;
  s.rx_node = UAVJAM_NO_NODE;
  s.rx_data = 0.0f;
  s.seq = 0;
  std::memset(&s.info, 0, sizeof s.info);
  s.info.seed = seed;
  s.info.episode = episode;
  s.info.total = s.ep.data_total;
  s.live = true;
  observe(s, obs);
}

// What the command makes of the UAV's motion this step (the world re-enforces the limits).
struct World::Motion {
  Vec2 vel;          // velocity over the step, m/s
  Vec2 new_heading;  // unit heading at the end of the step
};

// What happened to the UAV during the step, for the reward and the counters.
struct World::Contacts {
  float dmin_m;  // continuous minimum distance to another UAV's centre
  bool nfz;      // the straight path crossed a no-fly zone (or left the area where that is one)
  Vec2 end_m;    // the UAV's position at the end of the step
};

// 1. the command, through libuavjam's action decoder; the world re-enforces the limits
World::Motion World::command_motion(Slot& s, int32_t action) const {
  uavjam_cmd_t cmd;
  if (uavjam_act(&s.ctx, static_cast<uint32_t>(action), &cmd) != UAVJAM_OK) {
    throw std::runtime_error("uavjam_act refused a valid action");
  }
  Vec2 v(cmd.vel_mps[0], cmd.vel_mps[1]);
  const float sp = v.norm();
  if (sp > scn_.vmax_mps) v *= scn_.vmax_mps / sp;
  Vec2 new_heading = s.heading;
  if (v.squaredNorm() > 0.0f) {
    Vec2 h(cmd.heading_unit[0], cmd.heading_unit[1]);
    const float max_turn = scn_.max_turn_deg * (UAVJAM_PI_F / 180.0f);
    const float cross = s.heading.x() * h.y() - s.heading.y() * h.x();
    const float ang = uavjam_atan2f(cross, s.heading.dot(h));
    if (std::fabs(ang) > max_turn + 1e-4f) {  // never trust the command
      float sn, cs;
      uavjam_sincosf(ang > 0.0f ? max_turn : -max_turn, &sn, &cs);
      h = Vec2(s.heading.x() * cs - s.heading.y() * sn, s.heading.x() * sn + s.heading.y() * cs);
      v = h * v.norm();
    }
    new_heading = h.normalized();
  }
  return Motion{v, new_heading};
}

// 2. other UAVs: ORCA, with the typical UAV as a neighbour with its true velocity
std::array<Vec2, kMaxOther> World::other_velocities(const Slot& s) const {
  const float dt = scn_.dt_s;
  const int no = s.ep.n_other;
  std::array<Vec2, kMaxOther> onew;
  if (no > 0) {
    std::array<OrcaAgent, kMaxOther + 1> ag;
    std::array<bool, kMaxOther + 1> ctl;
    std::array<Vec2, kMaxOther + 1> nv;
    for (int k = 0; k < no; ++k) {
      Vec2 pref = s.ogoal[k] - s.opos[k];
      const float d = pref.norm();
      if (d > scn_.other_vmax_mps * dt) pref *= scn_.other_vmax_mps / d;
      else pref /= dt;
      ag[k] = OrcaAgent{s.opos[k], s.ovel[k], pref, scn_.other_radius_m, scn_.other_vmax_mps,
                        scn_.orca_time_horizon_s, scn_.orca_neighbour_dist_m, 10};
      ctl[k] = true;
    }
    ag[no] = OrcaAgent{s.pos, s.vel, s.vel, scn_.radius_m, scn_.vmax_mps, scn_.orca_time_horizon_s,
                       scn_.orca_neighbour_dist_m, 10};
    ctl[no] = false;
    if (orca_step(ag.data(), no + 1, dt, ctl.data(), nv.data()) != ORCA_OK) {
      throw std::runtime_error("orca_step refused the world's agents");
    }
    for (int k = 0; k < no; ++k) onew[k] = nv[k];
  }
  return onew;
}

// 3. UAV jammer velocity from outside (slot i of the batch), clipped to its top speed
Vec2 World::uav_jammer_velocity(uint32_t i, const float* jammer_vel) const {
  Vec2 jv = Vec2::Zero();
  if (cfg_.jammer_kind == UJ_JAMMER_UAV && jammer_vel) {
    jv = Vec2(jammer_vel[2 * i], jammer_vel[2 * i + 1]);
    const float n = jv.norm();
    if (!(n <= scn_.jam_uav_vmax_mps)) jv = n > 0.0f && std::isfinite(n) ? Vec2(jv * (scn_.jam_uav_vmax_mps / n)) : Vec2::Zero();
  }
  return jv;
}

// 4. data over sub-steps with the scheduled node at the true SINR and the threshold in force;
// the world's ledger takes it. Returns the amount received.
float World::collect_data(Slot& s, int32_t sched, const Vec2& v, const Vec2& jv) const {
  const float dt = scn_.dt_s;
  float amount = 0.0f;
  if (sched != UAVJAM_NO_NODE && uavjam_ledger_is_active(&s.ledger, static_cast<uint32_t>(sched))) {
    const int K = scn_.substeps;
    const float h = dt / static_cast<float>(K);
    const Vec2 node = s.ep.nodes[sched];
    for (int k = 0; k < K; ++k) {
      const float tau = (static_cast<float>(k) + 0.5f) * h;
      const Vec2 p = s.pos + v * tau;
      const float rx = uavjam_rx_power_w(scn_.node_power_w, scn_.path_loss_exp, (p - node).norm(), scn_.altitude_m);
      const float in = scn_.noise_w + interference_w(s, p, s.t_s + tau, s.jpos + jv * tau);
      amount += uavjam_rate_eff(uavjam_sinr(rx, in, 0.0f), cfg_.sinr_threshold) * h;
    }
    const float left = s.ledger.remaining[sched];
    if (amount > left) amount = left;
  }
  (void)uavjam_ledger_apply(&s.ledger, sched, amount);
  return amount;
}

// 5. collisions (continuous minimum distance) and no-fly zones during the step
World::Contacts World::contacts(const Slot& s, const Vec2& v, const std::array<Vec2, kMaxOther>& onew) const {
  const float dt = scn_.dt_s;
  float dmin = INFINITY;
  for (int k = 0; k < s.ep.n_other; ++k) {
    dmin = std::min(dmin, min_distance(s.opos[k] - s.pos, onew[k] - v, dt));
  }
  const Vec2 p1 = s.pos + v * dt;
  bool nfz = false;
  for (const Rect& r : scn_.nfz) nfz = nfz || segment_hits(r, s.pos, p1);
  if (scn_.area_outside_is_no_fly && !inside(scn_.area, p1)) nfz = true;
  return Contacts{dmin, nfz, p1};
}

// 6. advance the UAV, the other UAVs (new goals where they arrived), the UAV jammer and the clock
void World::advance(Slot& s, const Motion& m, const Vec2& end_m, const std::array<Vec2, kMaxOther>& onew,
                    const Vec2& jv) const {
  const float dt = scn_.dt_s;
  s.pos = end_m;
  s.vel = m.vel;
  s.heading = m.new_heading;
  s.heading_rad = uavjam_atan2f(m.new_heading.y(), m.new_heading.x());
  for (int k = 0; k < s.ep.n_other; ++k) {
    s.opos[k] += onew[k] * dt;
    s.ovel[k] = onew[k];
    if ((s.ogoal[k] - s.opos[k]).norm() <= scn_.other_goal_reached_m) s.ogoal[k] = new_other_goal(s, k);
  }
  s.jpos += jv * dt;
  s.jvel = jv;
  s.t_s += dt;
  s.info.steps++;
}

// 7. reward (paper eqs. 9-14, and the jammer term of Section V), on the slot after the step:
// data, collision (inside the tolerance: full; within the buffer: linear), no-fly zone, time
// (the goal no longer reachable by the deadline at top speed), goal, step, UAV jammer proximity.
float World::reward(const Slot& s, float amount, const Contacts& c, float dgoal_m, bool arrived) const {
  const float rsum = scn_.radius_m + scn_.other_radius_m, rcol = rsum - scn_.collision_tolerance_m;
  const float dmin = c.dmin_m;
  float r = scn_.a1_data * amount;
  if (dmin < rcol) r -= scn_.a2_collision;
  else if (dmin <= rsum + scn_.collision_buffer_m) {
    r -= scn_.a2_collision * (1.0f - std::max(dmin - rsum, 0.0f) / scn_.collision_buffer_m);
  }
  if (c.nfz) r -= scn_.a3_nfz;
  const float left_s = cfg_.deadline_s - s.t_s, tmin = dgoal_m / scn_.vmax_mps;
  if (left_s < tmin) r += scn_.a4_time * (left_s - tmin);
  if (arrived && (!scn_.goal_reward_on_time_only || s.t_s <= cfg_.deadline_s + 1e-4f)) r += scn_.a5_goal;
  r -= scn_.a6_step;
  if (cfg_.jammer_reward && cfg_.jammer_kind == UJ_JAMMER_UAV) {
    const float dj = (s.jpos - s.pos).norm();
    if (dj <= scn_.jammer_buffer_m) r -= scn_.a7_jammer * (1.0f - dj / scn_.jammer_buffer_m);
  }
  return r;
}

// 8. the episode's counters and its end: arrival (terminated) or the horizon (truncated).
// Returns whether it was truncated.
bool World::account(Slot& s, float r, float amount, const Contacts& c, bool arrived) const {
  const float rsum = scn_.radius_m + scn_.other_radius_m, rcol = rsum - scn_.collision_tolerance_m;
  s.info.ret += r;
  s.info.t_s = s.t_s;
  s.info.collected += amount;
  if (c.dmin_m < rcol) s.info.n_collisions++;
  if (c.nfz) s.info.n_nfz++;
  const bool trunc = !arrived && s.t_s >= horizon_s_ - 1e-4f;
  if (arrived) {
    s.info.arrived = 1;
    s.info.on_time = s.t_s <= cfg_.deadline_s + 1e-4f;
  }
  s.info.done = arrived || trunc;
  return trunc;
}

void World::step(uint32_t i, int32_t action, const float* jammer_vel, float* obs, float* reward_out,
                 uint8_t* terminated, uint8_t* truncated, uj_info_t* info) {
  Slot& s = slots_[i];
  if (!s.live) throw std::runtime_error("step on a slot whose episode ended: reset it first");
  if (action < 0 || static_cast<uint32_t>(action) >= n_actions_) throw std::runtime_error("action out of range");

  const Motion m = command_motion(s, action);
  const std::array<Vec2, kMaxOther> onew = other_velocities(s);
  const Vec2 jv = uav_jammer_velocity(i, jammer_vel);
  const int32_t sched = s.ctx.obs.sched_node;
  const float amount = collect_data(s, sched, m.vel, jv);
  const Contacts c = contacts(s, m.vel, onew);
  advance(s, m, c.end_m, onew, jv);
  const float dgoal = (s.ep.goal - s.pos).norm();
  const bool arrived = dgoal <= scn_.arrival_radius_m;
  const float r = reward(s, amount, c, dgoal, arrived);
  const bool trunc = account(s, r, amount, c, arrived);

  // 9. the radio reports what arrived from the scheduled node; the onboard ledger subtracts it
  s.rx_node = sched;
  s.rx_data = amount;
  observe(s, obs);
  reward_out[i] = r;
  terminated[i] = arrived;
  truncated[i] = trunc;
  info[i] = s.info;
  if (s.info.done) s.live = false;
}

int32_t World::pilot_action(uint32_t i) const {
  const Slot& s = slots_[i];
  // target: the nearest node with data left (the onboard ledger), else the goal
  int best = -1;
  float bd = INFINITY;
  for (int n = 0; n < s.ep.n_nodes; ++n) {
    if (!uavjam_ledger_is_active(&s.ctx.ledger, static_cast<uint32_t>(n))) continue;
    const float d = (s.ep.nodes[n] - s.pos).norm();
    if (d < bd) {
      bd = d;
      best = n;
    }
  }
  const Vec2 target = best >= 0 ? s.ep.nodes[best] : s.ep.goal;
  if (best >= 0 && bd <= 1.0f) return UAVJAM_ACTION_HOVER;
  // Greedy on the distance after one step, over the moving actions only: hover
  // never turns, so a target behind the UAV would otherwise trap it hovering.
  int32_t a_best = 0;
  float d_best = INFINITY;
  const float hu[2] = {s.ctx.heading_unit[0], s.ctx.heading_unit[1]};
  for (uint32_t a = 1; a < n_actions_; ++a) {
    float vel[2], nh[2];
    (void)uavjam_actions_decode(&s.ctx.actions, a, hu, vel, nh);
    const float d = (s.pos + Vec2(vel[0], vel[1]) * scn_.dt_s - target).norm();
    if (d < d_best) {
      d_best = d;
      a_best = static_cast<int32_t>(a);
    }
  }
  return a_best;
}

}  // namespace uj
