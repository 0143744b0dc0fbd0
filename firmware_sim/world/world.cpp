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
  if (cfg.vj_intermittent && !(cfg.vj_on_min_s >= 0.0f && cfg.vj_on_min_s <= cfg.vj_on_max_s &&
                               cfg.vj_on_max_s <= 60.0f && (!cfg.vj_equal_energy || cfg.vj_on_min_s > 0.0f))) {
    throw std::runtime_error("config: intermittent virtual jammer needs 0 <= vj_on_min_s <= vj_on_max_s <= 60 s "
                             "(vj_on_min_s > 0 with vj_equal_energy)");
  }
  if (!(cfg.sinr_threshold > 0.0f) || !(cfg.deadline_s > 0.0f)) {
    throw std::runtime_error("config: sinr_threshold and deadline_s must be > 0");
  }
  if (uavjam_features_size(cfg.layout) == 0) throw std::runtime_error("config: unknown feature layout");
  if (cfg.layout == UAVJAM_LAYOUT_JAMMER) {
    throw std::runtime_error("config: layout 'jammer' is the jammer agent's observation, not the typical UAV's");
  }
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
  if (cfg.jammer_agent) {
    if (!s.has_uj) throw std::runtime_error("config: jammer_agent needs a scenario with a uav_jammer block");
    if (cfg.jammer_kind != UJ_JAMMER_UAV) throw std::runtime_error("config: jammer_agent needs jammer_kind UJ_JAMMER_UAV");
    if (!(cfg.jammer_deadline_s > 0.0f)) throw std::runtime_error("config: jammer_deadline_s must be > 0");
    if (!(s.jam_uav_vmax_mps > 0.0f)) throw std::runtime_error("scenario: the jammer agent needs uav_jammer_max_speed_mps > 0");
    if (uavjam_actions_init(&jset_, s.jam_uav_vmax_mps, s.uj.max_turn_deg * (UAVJAM_PI_F / 180.0f),
                            static_cast<uint32_t>(s.uj.n_speeds), static_cast<uint32_t>(s.uj.n_headings)) != UAVJAM_OK) {
      throw std::runtime_error("scenario: invalid uav_jammer action set");
    }
    jn_actions_ = uavjam_actions_count(&jset_);
  }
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
  e.vj_on_s = 60.0f;
  e.vj_phase_s = 0.0f;
  e.vj_power_w = cfg_.vj_power_w;
  if (cfg_.vj_enabled && cfg_.vj_intermittent) {  // its own stream: every other draw is unchanged
    Rng gv(seed, index, kStreamVirtualJammer);
    e.vj_on_s = gv.uniform(cfg_.vj_on_min_s, cfg_.vj_on_max_s);
    e.vj_phase_s = gv.uniform(0.0f, 60.0f);
    if (cfg_.vj_equal_energy) e.vj_power_w = cfg_.vj_power_w * (60.0f / e.vj_on_s);
  }
  if (cfg_.jammer_agent) {  // its own stream: every other episode is unchanged
    Rng ga(seed, index, kStreamJammerAgent);
    e.jstart = uniform_in(ga, scn_.uj.start_area);
    e.jgoal = uniform_in(ga, scn_.uj.goal_area);
  } else {
    e.jstart = e.jgoal = Vec2::Zero();
  }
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
  if (cfg_.jammer_agent && s.jlanded) return false;  // a landed jammer agent is silent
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

bool World::vj_on(const Slot& s, float t_s) const {
  if (!cfg_.vj_enabled) return false;
  if (!(s.ep.vj_on_s < 60.0f)) return true;
  double u = std::fmod(static_cast<double>(t_s) - static_cast<double>(s.ep.vj_phase_s), 60.0);
  if (u < 0.0) u += 60.0;
  return u < static_cast<double>(s.ep.vj_on_s);
}

float World::interference_w(const Slot& s, const Vec2& p, float t_s, Vec2 jpos) const {
  float i_w = 0.0f;
  const float a = scn_.path_loss_exp, h = scn_.altitude_m;
  if (cfg_.jammer_kind != UJ_JAMMER_NONE && jammer_on(s, t_s)) {
    const float hj = cfg_.jammer_kind == UJ_JAMMER_UAV ? cfg_.jammer_altitude_m : 0.0f;
    i_w += uavjam_jammer_interference_w(cfg_.jammer_power_w, a, (p - jpos).norm(), h, hj);
  }
  if (vj_on(s, t_s)) {
    i_w += uavjam_jammer_interference_w(s.ep.vj_power_w, a, (p - s.ep.vj_pos).norm(), h, 0.0f);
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
  if (cfg_.jammer_kind == UJ_JAMMER_UAV && (cfg_.jammer_always_sensed || (s.jpos - s.pos).squaredNorm() <= rs2)) {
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
  if (cfg_.jammer_agent) {
    s.jpos = s.ep.jstart;
    const Vec2 jg = s.ep.jgoal - s.ep.jstart;
    const float ja = uavjam_atan2f(jg.y(), jg.x());
    uavjam_sincosf(ja, &sn, &cs);
    s.jheading = Vec2(cs, sn);
    s.jlanded = false;
    s.n_uhist = 1;
    s.uhist_pos[0] = s.pos;
    s.uhist_vel[0] = s.vel;
    std::memset(&s.jinfo, 0, sizeof s.jinfo);
    s.jinfo.min_dist_m = (s.jpos - s.pos).norm();
  }
  observe(s, obs);
  if (cfg_.jammer_agent) jammer_observe(s);
}

bool World::jammer_same_height() const {
  const float dh = std::fabs(scn_.altitude_m - cfg_.jammer_altitude_m);
  return dh < scn_.uj.radius_m + std::max(scn_.radius_m, scn_.other_radius_m);
}

// The jammer agent's observation: libuavjam's jammer layout from what it senses and eavesdrops.
void World::jammer_observe(Slot& s) const {
  uavjam_jfeat_in_t in;
  std::memset(&in, 0, sizeof in);
  in.pos_m[0] = s.jpos.x();
  in.pos_m[1] = s.jpos.y();
  in.vel_mps[0] = s.jvel.x();
  in.vel_mps[1] = s.jvel.y();
  in.heading_unit[0] = s.jheading.x();
  in.heading_unit[1] = s.jheading.y();
  in.dest_m[0] = s.ep.jgoal.x();
  in.dest_m[1] = s.ep.jgoal.y();
  in.radius_m = scn_.uj.radius_m;
  in.vmax_mps = scn_.jam_uav_vmax_mps;
  in.deadline_s = cfg_.jammer_deadline_s;
  in.elapsed_s = s.t_s;
  in.n_nfz = mission_template_.n_nfz;
  in.nfz = mission_template_.nfz;
  std::array<uavjam_neighbour_t, UAVJAM_MAX_NEIGHBOURS> nb;
  if (jammer_same_height()) {  // UAVs at its height inside its sensing radius: the typical UAV, then the others
    const float rs2 = scn_.uj.sensing_radius_m * scn_.uj.sensing_radius_m;
    auto add = [&](const Vec2& p, const Vec2& v, float r) {
      if (in.n_neighbours >= UAVJAM_MAX_NEIGHBOURS || (p - s.jpos).squaredNorm() > rs2) return;
      nb[in.n_neighbours++] = uavjam_neighbour_t{{p.x(), p.y()}, {v.x(), v.y()}, r};
    };
    add(s.pos, s.vel, scn_.radius_m);
    for (int k = 0; k < s.ep.n_other; ++k) add(s.opos[k], s.ovel[k], scn_.other_radius_m);
  }
  in.neighbours = nb.data();
  float up[UAVJAM_TAU][2], uv[UAVJAM_TAU][2];
  for (int r = 0; r < s.n_uhist; ++r) {
    up[r][0] = s.uhist_pos[r].x();
    up[r][1] = s.uhist_pos[r].y();
    uv[r][0] = s.uhist_vel[r].x();
    uv[r][1] = s.uhist_vel[r].y();
  }
  in.n_uav = static_cast<uint32_t>(s.n_uhist);
  in.uav_pos_m = up;
  in.uav_vel_mps = uv;
  in.height_diff_m = std::fabs(scn_.altitude_m - cfg_.jammer_altitude_m);
  float np[UAVJAM_MAX_NODES][2];
  for (int n = 0; n < s.ep.n_nodes; ++n) {
    np[n][0] = s.ep.nodes[n].x();
    np[n][1] = s.ep.nodes[n].y();
  }
  in.n_nodes = static_cast<uint32_t>(s.ep.n_nodes);
  in.node_pos_m = np;
  in.node_remaining = s.ledger.remaining;  // which nodes are active (eavesdropped), not how much they hold
  const int n = uavjam_jammer_features_build(&in, s.jobs.data(), static_cast<uint32_t>(s.jobs.size()));
  if (n != static_cast<int>(UAVJAM_FEAT_N_JAMMER)) {
    throw std::runtime_error(std::string("uavjam_jammer_features_build refused the world's state: ") +
                             uavjam_strerror(n));
  }
  s.jonboard_action = -1;
  if (jmodel_ && !s.jlanded) {  // the jammer's own policy, through libuavjam's forward pass
    uavjam_policy_out_t out;
    const int err = uavjam_policy_forward(jmodel_, s.jobs.data(), &jscratch_, &out, nullptr);
    if (err != UAVJAM_OK) throw std::runtime_error(std::string("uavjam_policy_forward (jammer): ") + uavjam_strerror(err));
    s.jonboard_action = static_cast<int32_t>(out.action);
    s.jonboard_q = out.q;
    s.jonboard_value = out.value;
  } else if (jmodel_) {
    s.jonboard_action = static_cast<int32_t>(UAVJAM_ACTION_HOVER);  // landed: its action is ignored
  }
}

JammerReward World::jammer_reward(const JammerStep& js) const {
  const Scenario::UavJammer& u = scn_.uj;
  JammerReward r{0, 0, 0, 0, 0, 0, 0};
  if (js.sinr_next > u.sinr_floor) r.sinr = u.a1_sinr / js.sinr_next;
  r.closing = u.a_closing_per_m * (js.d0_m - js.d1_m);
  // dmin_m here is the clearance: distance minus the two radii (INFINITY: no UAV at its height)
  if (js.dmin_m < -scn_.collision_tolerance_m) r.collision = -u.a2_collision;
  else if (js.dmin_m <= u.collision_buffer_m) r.collision = -u.a2_collision * (1.0f - std::max(js.dmin_m, 0.0f) / u.collision_buffer_m);
  if (js.nfz) r.nfz = -u.a3_nfz;
  const float tmin = js.dgoal_m / scn_.jam_uav_vmax_mps;
  if (js.left_s < tmin) r.time = u.a4_time * (js.left_s - tmin);
  if (js.arrived && js.left_s >= -1e-4f) r.goal = u.a5_goal;
  r.total = r.sinr + r.closing + r.collision + r.nfz + r.time + r.goal;
  return r;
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
  if (cfg_.jammer_agent) throw std::runtime_error("the jammer is an agent in this world: step it with uj_world_step_jammer");
  step_impl(i, action, jammer_vel, -1, obs, reward_out, terminated, truncated, info, nullptr, nullptr);
}

void World::step_jammer(uint32_t i, int32_t action, int32_t jaction, float* obs, float* reward, uint8_t* terminated,
                        uint8_t* truncated, uj_info_t* info, float* jobs, float* jreward, uint8_t* jterminated,
                        uint8_t* jtruncated, uj_jammer_info_t* jinfo) {
  if (!cfg_.jammer_agent) throw std::runtime_error("no jammer agent in this world (uj_config_t.jammer_agent)");
  if (jaction < 0 || static_cast<uint32_t>(jaction) >= jn_actions_) throw std::runtime_error("jammer action out of range");
  JammerReward jr;
  JammerStep js;
  step_impl(i, action, nullptr, jaction, obs, reward, terminated, truncated, info, &jr, &js);
  Slot& s = slots_[i];
  jreward[i] = jr.total;
  // its episode is the slot's: terminated by the typical UAV's arrival or after its own landing
  jterminated[i] = s.info.done && (terminated[i] || s.jlanded);
  jtruncated[i] = s.info.done && !jterminated[i];
  jinfo[i] = s.jinfo;
  std::memcpy(jobs + static_cast<size_t>(i) * UAVJAM_FEAT_N_JAMMER, s.jobs.data(), sizeof(float) * UAVJAM_FEAT_N_JAMMER);
}

void World::step_impl(uint32_t i, int32_t action, const float* jammer_vel, int32_t jaction, float* obs,
                      float* reward_out, uint8_t* terminated, uint8_t* truncated, uj_info_t* info, JammerReward* jr,
                      JammerStep* js) {
  Slot& s = slots_[i];
  if (!s.live) throw std::runtime_error("step on a slot whose episode ended: reset it first");
  if (action < 0 || static_cast<uint32_t>(action) >= n_actions_) throw std::runtime_error("action out of range");
  const float dt = scn_.dt_s;

  const Motion m = command_motion(s, action);
  const std::array<Vec2, kMaxOther> onew = other_velocities(s);
  Vec2 jv = Vec2::Zero(), jend = s.jpos, jhead = s.jheading;
  bool jwall = false, jwas_landed = s.jlanded;
  if (jr && !s.jlanded) {  // the jammer agent's action: libuavjam's decoder with its limits; the area is a wall
    float vel[2], nh[2];
    const float hu[2] = {s.jheading.x(), s.jheading.y()};
    if (uavjam_actions_decode(&jset_, static_cast<uint32_t>(jaction), hu, vel, nh) != UAVJAM_OK) {
      throw std::runtime_error("uavjam_actions_decode refused a valid jammer action");
    }
    jv = Vec2(vel[0], vel[1]);
    const float sp = jv.norm();
    if (sp > scn_.jam_uav_vmax_mps) jv *= scn_.jam_uav_vmax_mps / sp;
    if (jv.squaredNorm() > 0.0f) jhead = Vec2(nh[0], nh[1]).normalized();
    jend = s.jpos + jv * dt;
    if (!inside(scn_.area, jend)) {
      jwall = true;
      jend = Vec2(std::clamp(jend.x(), scn_.area.min[0], scn_.area.max[0]),
                  std::clamp(jend.y(), scn_.area.min[1], scn_.area.max[1]));
      jv = (jend - s.jpos) / dt;
    }
  } else if (!jr) {
    jv = uav_jammer_velocity(i, jammer_vel);
  }
  const int32_t sched = s.ctx.obs.sched_node;
  const float amount = collect_data(s, sched, m.vel, jv);
  const Contacts c = contacts(s, m.vel, onew);
  float jclear = INFINITY;
  bool jnfz = jwall;
  if (jr && !jwas_landed) {  // the jammer's contacts during the step, from the positions before it
    if (jammer_same_height()) {
      jclear = min_distance(s.pos - s.jpos, m.vel - jv, dt) - (scn_.uj.radius_m + scn_.radius_m);
      for (int k = 0; k < s.ep.n_other; ++k) {
        jclear = std::min(jclear, min_distance(s.opos[k] - s.jpos, onew[k] - jv, dt) -
                                      (scn_.uj.radius_m + scn_.other_radius_m));
      }
    }
    for (const Rect& r : scn_.nfz) jnfz = jnfz || segment_hits(r, s.jpos, jend);
  }
  const float d0 = (s.jpos - s.pos).norm();
  advance(s, m, c.end_m, onew, jv);
  if (jr) {
    s.jpos = jend;  // exactly the (walled) end point
    s.jheading = jhead;
    for (int r = std::min(s.n_uhist, UAVJAM_TAU - 1); r > 0; --r) {  // the typical UAV as the jammer tracks it
      s.uhist_pos[r] = s.uhist_pos[r - 1];
      s.uhist_vel[r] = s.uhist_vel[r - 1];
    }
    s.uhist_pos[0] = s.pos;
    s.uhist_vel[0] = s.vel;
    s.n_uhist = std::min(s.n_uhist + 1, static_cast<int>(UAVJAM_TAU));
  }
  bool jarrived = false;
  if (jr && !jwas_landed) {  // landing first, so the typical UAV's next report has a silent jammer
    jarrived = (s.ep.jgoal - s.jpos).norm() <= scn_.uj.arrival_radius_m;
    if (jarrived) {
      s.jlanded = true;
      s.jvel = Vec2::Zero();
    }
  }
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
  if (jr) {
    // 10. the jammer's reward (paper Section IV-C): the typical UAV's SINR at t+1 from its own reports
    // (RSRP of the node it schedules next over its interference-plus-noise report), closing, contacts
    *jr = JammerReward{0, 0, 0, 0, 0, 0, 0};
    if (!jwas_landed) {
      const int32_t nsched = s.ctx.obs.sched_node;
      js->sinr_next = nsched != UAVJAM_NO_NODE && s.radio.in_w > 0.0f ? s.radio.rsrp_w[nsched] / s.radio.in_w : -1.0f;
      js->d0_m = d0;
      js->d1_m = (s.jpos - s.pos).norm();
      js->dmin_m = jclear;
      js->nfz = jnfz;
      js->left_s = cfg_.jammer_deadline_s - s.t_s;
      js->dgoal_m = (s.ep.jgoal - s.jpos).norm();
      js->arrived = jarrived;
      *jr = jammer_reward(*js);
      s.jinfo.ret += jr->total;
      s.jinfo.sinr_return += jr->sinr;
      s.jinfo.closing_return += jr->closing;
      s.jinfo.min_dist_m = std::min(s.jinfo.min_dist_m, js->d1_m);
      if (jclear < -scn_.collision_tolerance_m) s.jinfo.n_collisions++;
      if (jnfz) s.jinfo.n_nfz++;
      if (jarrived) {
        s.jinfo.landed = 1;
        s.jinfo.on_time = js->left_s >= -1e-4f;
      }
    }
    s.jinfo.steps++;
    jammer_observe(s);
  }
  if (s.info.done) s.live = false;
}

int32_t World::jammer_pursuer_action(uint32_t i) const {
  const Slot& s = slots_[i];
  if (!cfg_.jammer_agent || s.jlanded) return static_cast<int32_t>(UAVJAM_ACTION_HOVER);
  const float dt = scn_.dt_s;
  const float left_s = cfg_.jammer_deadline_s - s.t_s, need_s = (s.ep.jgoal - s.jpos).norm() / scn_.jam_uav_vmax_mps;
  const Vec2 target = left_s <= need_s + 10.0f ? s.ep.jgoal : Vec2(s.pos + s.vel * dt);
  int32_t best = static_cast<int32_t>(UAVJAM_ACTION_HOVER);
  float bd = INFINITY;
  const float hu[2] = {s.jheading.x(), s.jheading.y()};
  for (uint32_t a = 0; a < jn_actions_; ++a) {
    float vel[2], nh[2];
    (void)uavjam_actions_decode(&jset_, a, hu, vel, nh);
    const Vec2 p1 = s.jpos + Vec2(vel[0], vel[1]) * dt;
    bool hits = !inside(scn_.area, p1);
    for (const Rect& r : scn_.nfz) hits = hits || segment_hits(r, s.jpos, p1);
    const float d = (p1 - target).norm() + (hits ? 1e3f : 0.0f);
    if (d < bd) {
      bd = d;
      best = static_cast<int32_t>(a);
    }
  }
  return best;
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
