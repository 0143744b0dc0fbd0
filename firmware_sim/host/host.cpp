// uj_host: the host simulator. Runs uj::World (firmware_sim/world) in real time or as fast
// as possible, publishes the mission, sensor and radio reports over LCM, waits for the
// onboard node's command (bounded, with retransmission), applies its action with
// World::step, publishes ground truth and episode summaries, and prints SR/DR/TR/CR.
// --inproc runs the in-process C path instead (the world's own onboard context runs
// uavjam_step with the policy): same table, same per-episode CSV, no LCM.
// --jammer-blob flies an intelligent UAV jammer (a trained jammer policy blob) inside the world
// by libuavjam's forward pass; the typical UAV senses it within its sensing radius and the
// sensor message carries the sighting.
#include <lcm/lcm.h>
#include <sys/select.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "registry.h"
#include "uavjam/blob.h"
#include "world.hpp"

extern "C" {
#include "ujlcm_command_t.h"
#include "ujlcm_episode_summary_t.h"
#include "ujlcm_ground_truth_t.h"
#include "ujlcm_mission_t.h"
#include "ujlcm_radio_t.h"
#include "proc.h"
#include "ujlcm_sensor_t.h"
#include "wire.h"
}

namespace {

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Options {
  std::string url, scenario = "firmware_sim/world/scenario_default.json", policy, check, inproc, csv;
  std::string jammer = "none", jblob;
  float jpos[2] = {0.0f, 0.0f};
  float jpower = -1.0f, jon = -1.0f, deadline = -1.0f, threshold = -1.0f, jdeadline = -1.0f;
  uint64_t seed = 1000, first = 0, episodes = 20;
  double speed = 1.0;
  bool speed_set = false;
  int cmd_timeout_ms = 200, retries = 3, max_timeouts = 50;
  int64_t run_id = 0;
  bool truth = true, stats = false, quiet = false, jreward = false, jsensed = false;
};

constexpr char kUsage[] =
    "usage: uj_host [options]\n"
    "  --lcm-url URL            LCM provider (default: $LCM_DEFAULT_URL or LCM's default)\n"
    "  --scenario PATH          scenario JSON (firmware_sim/world/scenario_default.json)\n"
    "  --seed S --episodes N --first-episode K   episodes K..K+N-1 of world seed S (1000, 20, 0)\n"
    "  --jammer none|continuous|periodic|uav  [--jammer-pos X Y] [--jammer-power W] [--jammer-on S]\n"
    "  --jammer-blob FILE.ujpb  an intelligent UAV jammer flying this trained jammer policy (layout\n"
    "                           'jammer'; implies --jammer uav) [--jammer-deadline S] (its own deadline,\n"
    "                           default the scenario's uav_jammer.deadline_s); pass its training power\n"
    "                           with --jammer-power (1e-3/3 for J1/J2)\n"
    "  --jammer-reward          the typical UAV's reward gets the jammer term R^V_J (as a defence is trained)\n"
    "  --jammer-always-sensed   the typical UAV senses the UAV jammer everywhere (the paper's assumption-1)\n"
    "  --deadline S --threshold T   mission deadline and SINR threshold in force (deadline: the named\n"
    "                           policy's envelope, else the scenario's; threshold: the scenario's)\n"
    "  --speed X                1 = real time (default; --inproc: 0), 2 = twice as fast, 0 = as fast as possible\n"
    "  --policy NAME            policy the mission asks the node to fly (\"\": any, default)\n"
    "  --check NAME             also run NAME onboard in the world and count differing commands\n"
    "  --inproc NAME            no LCM: the in-process C path with policy NAME\n"
    "  --cmd-timeout-ms MS --retries N --max-timeouts N   (200, 3, 50) command wait, retransmissions,\n"
    "                           consecutive unanswered steps before giving up (exit 3)\n"
    "  --run-id N               episode ids are N*100000 + k (default: from the clock)\n"
    "  --csv FILE               per-episode outcomes (hex floats, for bit comparisons)\n"
    "  --no-truth --stats --quiet\n"
    "Without --jammer-blob a UAV jammer hovers where it starts (its velocity comes from outside).\n";
[[noreturn]] void usage(int rc) { std::exit(ujp_usage(kUsage, rc)); }

// A power in W, also as a quotient the way the paper writes it ("1e-3/3"); -1 (refused below) if
// it is not a positive number.
float parse_power(const char* text) {
  char* end = nullptr;
  double w = std::strtod(text, &end);
  if (end != text && *end == '/') {
    const char* den = end + 1;
    const double d = std::strtod(den, &end);
    w = end != den && d > 0.0 ? w / d : -1.0;
  }
  if (end == text || *end != '\0' || !(w > 0.0) || !std::isfinite(w)) {
    std::fprintf(stderr, "uj_host: --jammer-power %s: not a positive power in W (e.g. 0.01 or 1e-3/3)\n", text);
    usage(2);
  }
  return static_cast<float>(w);
}

Options parse(int argc, char** argv) {
  Options o;
  if (const char* u = std::getenv("LCM_DEFAULT_URL")) o.url = u;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto need = [&](int k) {
      if (i + k >= argc) usage(2);
    };
    if (a == "--lcm-url") { need(1); o.url = argv[++i]; }
    else if (a == "--scenario") { need(1); o.scenario = argv[++i]; }
    else if (a == "--seed") { need(1); o.seed = std::strtoull(argv[++i], nullptr, 10); }
    else if (a == "--episodes") { need(1); o.episodes = std::strtoull(argv[++i], nullptr, 10); }
    else if (a == "--first-episode") { need(1); o.first = std::strtoull(argv[++i], nullptr, 10); }
    else if (a == "--jammer") { need(1); o.jammer = argv[++i]; }
    else if (a == "--jammer-pos") { need(2); o.jpos[0] = std::strtof(argv[++i], nullptr); o.jpos[1] = std::strtof(argv[++i], nullptr); }
    else if (a == "--jammer-power") { need(1); o.jpower = parse_power(argv[++i]); }
    else if (a == "--jammer-on") { need(1); o.jon = std::strtof(argv[++i], nullptr); }
    else if (a == "--jammer-blob") { need(1); o.jblob = argv[++i]; o.jammer = "uav"; }
    else if (a == "--jammer-deadline") { need(1); o.jdeadline = std::strtof(argv[++i], nullptr); }
    else if (a == "--jammer-reward") o.jreward = true;
    else if (a == "--jammer-always-sensed") o.jsensed = true;
    else if (a == "--deadline") { need(1); o.deadline = std::strtof(argv[++i], nullptr); }
    else if (a == "--threshold") { need(1); o.threshold = std::strtof(argv[++i], nullptr); }
    else if (a == "--speed") { need(1); o.speed = std::strtod(argv[++i], nullptr); o.speed_set = true; }
    else if (a == "--policy") { need(1); o.policy = argv[++i]; }
    else if (a == "--check") { need(1); o.check = argv[++i]; }
    else if (a == "--inproc") { need(1); o.inproc = argv[++i]; }
    else if (a == "--cmd-timeout-ms") { need(1); o.cmd_timeout_ms = std::atoi(argv[++i]); }
    else if (a == "--retries") { need(1); o.retries = std::atoi(argv[++i]); }
    else if (a == "--max-timeouts") { need(1); o.max_timeouts = std::atoi(argv[++i]); }
    else if (a == "--run-id") { need(1); o.run_id = std::strtoll(argv[++i], nullptr, 10); }
    else if (a == "--csv") { need(1); o.csv = argv[++i]; }
    else if (a == "--no-truth") o.truth = false;
    else if (a == "--stats") o.stats = true;
    else if (a == "--quiet") o.quiet = true;
    else if (a == "-h" || a == "--help") usage(0);
    else { std::fprintf(stderr, "uj_host: unknown argument %s\n", a.c_str()); usage(2); }
  }
  if (o.speed < 0.0 || o.cmd_timeout_ms < 1 || o.retries < 0 || o.max_timeouts < 1) usage(2);
  if (!o.jblob.empty() && o.jammer != "uav") {
    std::fprintf(stderr, "uj_host: --jammer-blob flies a UAV jammer; it cannot go with --jammer %s\n", o.jammer.c_str());
    usage(2);
  }
  if ((o.jreward || o.jsensed) && o.jammer != "uav") {
    std::fprintf(stderr, "uj_host: --jammer-reward and --jammer-always-sensed need a UAV jammer (--jammer-blob)\n");
    usage(2);
  }
  if (o.jdeadline != -1.0f && (o.jblob.empty() || !(o.jdeadline > 0.0f))) {
    std::fprintf(stderr, "uj_host: --jammer-deadline needs --jammer-blob and a positive number of seconds\n");
    usage(2);
  }
  if (!o.inproc.empty() && !o.speed_set) o.speed = 0.0;  // the C path runs as fast as possible unless asked
  if (o.run_id <= 0) o.run_id = (ujp_wall_us() / 1000) % 1000000000 + 1;
  return o;
}

const uavjam_model_t* find_policy(const std::string& name) {
  const uavjam_model_t* m = uavjam_policy_find(name.c_str());
  if (!m) throw std::runtime_error("unknown policy '" + name + "'");
  return m;
}

uj_config_t make_config(const Options& o) {
  uj_config_t c;
  if (uj_config_default(o.scenario.c_str(), &c) != 0) throw std::runtime_error(uj_world_last_error());
  if (o.jammer == "none") c.jammer_kind = UJ_JAMMER_NONE;
  else if (o.jammer == "continuous") c.jammer_kind = UJ_JAMMER_CONTINUOUS;
  else if (o.jammer == "periodic") c.jammer_kind = UJ_JAMMER_PERIODIC;
  else if (o.jammer == "uav") c.jammer_kind = UJ_JAMMER_UAV;
  else throw std::runtime_error("unknown jammer '" + o.jammer + "'");
  c.jammer_pos_m[0] = o.jpos[0];
  c.jammer_pos_m[1] = o.jpos[1];
  if (o.jpower > 0.0f) c.jammer_power_w = o.jpower;
  if (o.jon >= 0.0f) c.jammer_on_s = o.jon;
  if (!o.jblob.empty()) {
    c.jammer_agent = 1;  // flies its own policy (set_up loads it)
    if (o.jdeadline > 0.0f) c.jammer_deadline_s = o.jdeadline;
  }
  c.jammer_reward = o.jreward ? 1 : 0;
  c.jammer_always_sensed = o.jsensed ? 1 : 0;
  // The policy the missions are for (--inproc, else --policy, else --check): its deadline and layout.
  const std::string& name = !o.inproc.empty() ? o.inproc : !o.policy.empty() ? o.policy : o.check;
  const uavjam_model_t* m = name.empty() ? nullptr : uavjam_policy_find(name.c_str());
  if (o.deadline > 0.0f) {
    c.deadline_s = o.deadline;
  } else {
    // No --deadline: fly the policy's own deadline (its envelope; uavjam_init refuses any other).
    if (m && m->envelope && m->envelope->deadline_s > 0.0f && m->envelope->deadline_s != c.deadline_s) {
      if (!o.quiet) {
        std::fprintf(stderr, "uj_host: policy %s was trained for a %g s deadline: missions of %g s (the scenario's "
                     "is %g s; --deadline overrides)\n", name.c_str(), static_cast<double>(m->envelope->deadline_s),
                     static_cast<double>(m->envelope->deadline_s), static_cast<double>(c.deadline_s));
      }
      c.deadline_s = m->envelope->deadline_s;
    }
  }
  if (o.threshold > 0.0f) c.sinr_threshold = o.threshold;
  // The feature layout the named policy was trained on (a defence against the UAV jammer: ijdef).
  if (m && m->layout_hash == uavjam_features_hash(UAVJAM_LAYOUT_IJDEF)) c.layout = UAVJAM_LAYOUT_IJDEF;
  return c;
}

// Outcomes and the metrics of training/uavjam_rl/metrics.py (SR, DR over SR episodes, TR, CR, NR).
struct Tally {
  std::vector<uj_info_t> eps;
  int64_t timeouts = 0, mismatch = 0;
  double sr() const { return rate([](const uj_info_t& i) { return i.on_time && i.n_collisions == 0; }); }
  double tr() const { return rate([](const uj_info_t& i) { return i.on_time != 0; }); }
  double cr() const { return rate([](const uj_info_t& i) { return i.n_collisions > 0; }); }
  double nr() const { return rate([](const uj_info_t& i) { return i.n_nfz > 0; }); }
  double dr() const {
    double s = 0.0;
    int n = 0;
    for (const auto& i : eps) {
      if (!(i.on_time && i.n_collisions == 0)) continue;
      s += i.total > 0.0f ? static_cast<double>(i.collected) / static_cast<double>(i.total) : 1.0;
      ++n;
    }
    return n ? s / n : NAN;
  }
  double reward() const {
    double s = 0.0;
    for (const auto& i : eps) s += i.ret;
    return eps.empty() ? NAN : s / static_cast<double>(eps.size());
  }
  template <class F>
  double rate(F f) const {
    int k = 0;
    for (const auto& i : eps) k += f(i) ? 1 : 0;
    return eps.empty() ? NAN : static_cast<double>(k) / static_cast<double>(eps.size());
  }
};

void write_csv(const std::string& path, const Tally& t) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "seed,episode,steps,t_s,ret,collected,total,arrived,on_time,n_collisions,n_nfz\n");
  for (const auto& i : t.eps) {
    std::fprintf(f, "%llu,%llu,%d,%a,%a,%a,%a,%d,%d,%d,%d\n", static_cast<unsigned long long>(i.seed),
                 static_cast<unsigned long long>(i.episode), i.steps, static_cast<double>(i.t_s),
                 static_cast<double>(i.ret), static_cast<double>(i.collected), static_cast<double>(i.total),
                 i.arrived, i.on_time, i.n_collisions, i.n_nfz);
  }
  std::fclose(f);
}

void print_table(const Options& o, const Tally& t, const char* path) {
  std::printf("== %s path: %zu episodes of seed %llu from %llu, jammer %s, policy %s\n", path, t.eps.size(),
              static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.first),
              o.jammer.c_str(), !o.inproc.empty() ? o.inproc.c_str() : (o.policy.empty() ? "(node's)" : o.policy.c_str()));
  std::printf("| SR | DR | TR | CR | NR | reward |\n| --- | --- | --- | --- | --- | --- |\n");
  std::printf("| %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.3f |\n", 100.0 * t.sr(), 100.0 * t.dr(),
              100.0 * t.tr(), 100.0 * t.cr(), 100.0 * t.nr(), t.reward());
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - (p > 0 ? 1 : 0));
  return v[k];
}

// Incoming commands: the one answering (episode_id, seq), checked and decoded.
struct Inbox {
  int64_t want_eid = 0, want_seq = -1;
  bool got = false;
  ujlcm_command_t cmd{};
  int64_t stale = 0, malformed = 0;
};

void on_command(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  Inbox* in = static_cast<Inbox*>(user);
  if (ujw_check_command(rbuf->data, rbuf->data_size) != UJW_OK) {
    in->malformed++;
    return;
  }
  ujlcm_command_t c;
  if (ujlcm_command_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &c) < 0) {
    in->malformed++;
    return;
  }
  if (!in->got && c.episode_id == in->want_eid && c.seq == in->want_seq) {
    in->got = true;
    in->cmd = c;
  } else {
    in->stale++;
  }
  ujlcm_command_t_decode_cleanup(&c);
}

// Bit comparison of the command with the world's own uavjam_step result.
bool same_bits(const ujlcm_command_t& m, const uavjam_cmd_t& c) {
  auto eq = [](float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  return eq(m.vel_mps[0], c.vel_mps[0]) && eq(m.vel_mps[1], c.vel_mps[1]) && eq(m.heading_unit[0], c.heading_unit[0]) &&
         eq(m.heading_unit[1], c.heading_unit[1]) && eq(m.heading_rad, c.heading_rad) &&
         m.action == static_cast<int32_t>(c.action) && m.sched_node == c.sched_node && eq(m.q, c.q) &&
         eq(m.value, c.value) && m.flags == static_cast<int32_t>(c.flags) && m.status == c.status;
}

class Host {
 public:
  Host(const Options& o, lcm_t* lcm) : o_(o), lcm_(lcm) {}
  void attach(lcm_t* lcm) { lcm_ = lcm; }

  void publish_mission(const uj::World& w, int64_t eid, int64_t mseq) {
    const uavjam_mission_t& m = w.mission(0);
    const uj::Slot& s = w.slot(0);
    ujlcm_mission_t msg{};
    float pos[UAVJAM_MAX_NODES][2], nmin[UAVJAM_MAX_NFZ][2], nmax[UAVJAM_MAX_NFZ][2];
    float *ppos[UAVJAM_MAX_NODES], *pmin[UAVJAM_MAX_NFZ], *pmax[UAVJAM_MAX_NFZ];  // LCM's float** rows
    std::string pol = o_.policy;
    msg.utime = ujp_wall_us();
    msg.seq = mseq;
    msg.episode_id = eid;
    msg.seed = static_cast<int64_t>(s.ep.seed);
    msg.episode = static_cast<int64_t>(s.ep.index);
    msg.policy = pol.data();
    msg.n_nodes = static_cast<int32_t>(m.n_nodes);
    for (uint32_t k = 0; k < m.n_nodes; ++k) pos[k][0] = m.node_pos_m[k][0], pos[k][1] = m.node_pos_m[k][1];
    for (uint32_t k = 0; k < UAVJAM_MAX_NODES; ++k) ppos[k] = pos[k];
    msg.node_pos_m = ppos;
    msg.node_data = const_cast<float*>(m.node_data);
    msg.dest_m[0] = m.dest_m[0];
    msg.dest_m[1] = m.dest_m[1];
    msg.arrival_radius_m = m.arrival_radius_m;
    msg.deadline_s = m.deadline_s;
    msg.sinr_threshold = m.sinr_threshold;
    msg.dt_s = m.dt_s;
    msg.vmax_mps = m.vmax_mps;
    msg.max_turn_rad = m.max_turn_rad;
    msg.n_speeds = static_cast<int32_t>(m.n_speeds);
    msg.n_headings = static_cast<int32_t>(m.n_headings);
    msg.radius_m = m.radius_m;
    msg.sensing_radius_m = m.sensing_radius_m;
    msg.n_nfz = static_cast<int32_t>(m.n_nfz);
    for (uint32_t k = 0; k < m.n_nfz; ++k) {
      nmin[k][0] = m.nfz[k].min_m[0], nmin[k][1] = m.nfz[k].min_m[1];
      nmax[k][0] = m.nfz[k].max_m[0], nmax[k][1] = m.nfz[k].max_m[1];
    }
    for (uint32_t k = 0; k < UAVJAM_MAX_NFZ; ++k) pmin[k] = nmin[k], pmax[k] = nmax[k];
    msg.nfz_min_m = pmin;
    msg.nfz_max_m = pmax;
    msg.layout = static_cast<int32_t>(m.layout);
    ujlcm_mission_t_publish(lcm_, "UJ_MISSION", &msg);
  }

  void publish_reports(const uj::Slot& s, int64_t eid) {
    const uavjam_sensor_t& a = s.sensor;
    const uavjam_radio_t& r = s.radio;
    ujlcm_sensor_t sm{};
    ujlcm_neighbour_t nb[UAVJAM_MAX_NEIGHBOURS];
    sm.utime = ujp_wall_us();
    sm.seq = a.seq;
    sm.episode_id = eid;
    sm.t_s = a.t_s;
    sm.pos_m[0] = a.pos_m[0], sm.pos_m[1] = a.pos_m[1];
    sm.vel_mps[0] = a.vel_mps[0], sm.vel_mps[1] = a.vel_mps[1];
    sm.heading_rad = a.heading_rad;
    sm.n_neighbours = static_cast<int32_t>(a.n_neighbours);
    for (uint32_t k = 0; k < a.n_neighbours; ++k) {
      nb[k].pos_m[0] = a.neighbours[k].pos_m[0], nb[k].pos_m[1] = a.neighbours[k].pos_m[1];
      nb[k].vel_mps[0] = a.neighbours[k].vel_mps[0], nb[k].vel_mps[1] = a.neighbours[k].vel_mps[1];
      nb[k].radius_m = a.neighbours[k].radius_m;
    }
    sm.neighbours = nb;
    sm.jammer_seen = a.jammer_seen ? 1 : 0;
    sm.jammer_pos_m[0] = a.jammer_pos_m[0], sm.jammer_pos_m[1] = a.jammer_pos_m[1];
    sm.jammer_vel_mps[0] = a.jammer_vel_mps[0], sm.jammer_vel_mps[1] = a.jammer_vel_mps[1];
    ujlcm_sensor_t_publish(lcm_, "UJ_SENSOR", &sm);
    ujlcm_radio_t rm{};
    rm.utime = ujp_wall_us();
    rm.seq = r.seq;
    rm.episode_id = eid;
    rm.n_nodes = static_cast<int32_t>(r.n_nodes);
    rm.rsrp_w = const_cast<float*>(r.rsrp_w);
    rm.in_w = r.in_w;
    rm.rx_node = r.rx_node;
    rm.rx_data = r.rx_data;
    ujlcm_radio_t_publish(lcm_, "UJ_RADIO", &rm);
  }

  void publish_truth(const uj::World& w, int64_t eid, int32_t action, int32_t sched, float reward,
                     const uj_info_t& info) {
    const uj::Slot& s = w.slot(0);
    ujlcm_ground_truth_t g{};
    float op[uj::kMaxOther][2], ov[uj::kMaxOther][2], np[UAVJAM_MAX_NODES][2], rem[UAVJAM_MAX_NODES];
    float *pop[uj::kMaxOther], *pov[uj::kMaxOther], *pnp[UAVJAM_MAX_NODES];  // LCM's float** rows
    for (int k = 0; k < uj::kMaxOther; ++k) pop[k] = op[k], pov[k] = ov[k];
    for (int k = 0; k < UAVJAM_MAX_NODES; ++k) pnp[k] = np[k];
    g.utime = ujp_wall_us();
    g.seq = s.seq;
    g.episode_id = eid;
    g.seed = static_cast<int64_t>(s.ep.seed);
    g.episode = static_cast<int64_t>(s.ep.index);
    g.t_s = s.t_s;
    g.pos_m[0] = s.pos.x(), g.pos_m[1] = s.pos.y();
    g.vel_mps[0] = s.vel.x(), g.vel_mps[1] = s.vel.y();
    g.heading_rad = s.heading_rad;
    g.n_other = s.ep.n_other;
    for (int k = 0; k < s.ep.n_other; ++k) {
      op[k][0] = s.opos[k].x(), op[k][1] = s.opos[k].y();
      ov[k][0] = s.ovel[k].x(), ov[k][1] = s.ovel[k].y();
    }
    g.other_pos_m = pop;
    g.other_vel_mps = pov;
    g.jammer_kind = w.config().jammer_kind;
    g.jammer_on = w.config().jammer_kind != UJ_JAMMER_NONE && w.jammer_on(s, s.t_s);
    g.jammer_pos_m[0] = s.jpos.x(), g.jammer_pos_m[1] = s.jpos.y();
    g.jammer_vel_mps[0] = s.jvel.x(), g.jammer_vel_mps[1] = s.jvel.y();
    g.n_nodes = s.ep.n_nodes;
    for (int k = 0; k < s.ep.n_nodes; ++k) {
      np[k][0] = s.ep.nodes[k].x(), np[k][1] = s.ep.nodes[k].y();
      rem[k] = s.ledger.remaining[k];
    }
    g.node_pos_m = pnp;
    g.remaining = rem;
    g.goal_m[0] = s.ep.goal.x(), g.goal_m[1] = s.ep.goal.y();
    g.action = action;
    g.sched_node = sched;
    g.rx_data = s.rx_data;
    g.reward = reward;
    g.ret = info.ret;
    g.n_collisions = info.n_collisions;
    g.n_nfz = info.n_nfz;
    g.done = info.done ? 1 : 0;
    ujlcm_ground_truth_t_publish(lcm_, "UJ_TRUTH", &g);
  }

  void publish_summary(int64_t eid, const uj_info_t& i, const Tally& t, int32_t timeouts, int32_t mism) {
    ujlcm_episode_summary_t e{};
    e.utime = ujp_wall_us();
    e.seq = static_cast<int64_t>(t.eps.size());
    e.episode_id = eid;
    e.seed = static_cast<int64_t>(i.seed);
    e.episode = static_cast<int64_t>(i.episode);
    e.steps = i.steps;
    e.t_s = i.t_s;
    e.ret = i.ret;
    e.collected = i.collected;
    e.total = i.total;
    e.arrived = i.arrived ? 1 : 0;
    e.on_time = i.on_time ? 1 : 0;
    e.n_collisions = i.n_collisions;
    e.n_nfz = i.n_nfz;
    e.cmd_timeouts = timeouts;
    e.cmd_mismatch = mism;
    e.sr = t.sr(), e.dr = t.dr(), e.tr = t.tr(), e.cr = t.cr();
    ujlcm_episode_summary_t_publish(lcm_, "UJ_EPISODE", &e);
  }

  // Wait (bounded) for the command answering (eid, seq). true if it came.
  bool wait_command(Inbox& in, double timeout_s) {
    const int fd = lcm_get_fileno(lcm_);
    const double end = mono_s() + timeout_s;
    while (!in.got && !ujp_stop_requested()) {
      const double left = end - mono_s();
      if (left <= 0.0) break;
      fd_set fds;
      FD_ZERO(&fds);
      FD_SET(fd, &fds);
      timeval tv;
      tv.tv_sec = static_cast<time_t>(left);
      tv.tv_usec = static_cast<suseconds_t>((left - static_cast<double>(tv.tv_sec)) * 1e6);
      const int r = select(fd + 1, &fds, nullptr, nullptr, &tv);
      if (r > 0 && lcm_handle(lcm_) != 0) throw std::runtime_error("lcm_handle failed");
    }
    return in.got;
  }

 private:
  const Options& o_;
  lcm_t* lcm_;
};

// One run: the world, the LCM link (none with --inproc) and what the episodes add up to.
struct Run {
  Run(const Options& opt, const uj::Scenario& scn, const uj_config_t& c)
      : o(opt), cfg(c), w(scn, c, 1), inproc(!opt.inproc.empty()), h(opt, nullptr), obs(w.obs_size()) {}
  ~Run() {
    if (lcm) lcm_destroy(lcm);
  }
  Run(const Run&) = delete;  // owns the LCM handle
  Run& operator=(const Run&) = delete;
  const Options& o;
  const uj_config_t cfg;
  uj::World w;
  const bool inproc;
  const uavjam_model_t* check = nullptr;
  lcm_t* lcm = nullptr;
  Inbox in;
  Host h;
  std::vector<float> obs;
  Tally tally;
  std::vector<uint64_t> jblob;  // the jammer policy blob's bytes (8-byte aligned), mapped by jmodel
  uavjam_model_t jmodel{};
  std::vector<float> jobs;      // the jammer's observation (World::step_jammer's output)
  std::vector<double> rtt;
  int consecutive = 0;  // unanswered steps in a row
  int64_t steps_total = 0, mseq = 0;
};

// The jammer policy blob of --jammer-blob, checked (uavjam_blob_load: format, CRC, shapes; then
// the jammer layout and this world's jammer action count), flying the world's jammer.
void load_jammer(Run& r, const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("--jammer-blob: cannot open " + path);
  std::vector<unsigned char> bytes;
  unsigned char buf[65536];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad || bytes.empty()) throw std::runtime_error("--jammer-blob: cannot read " + path + (bad ? "" : " (empty file)"));
  r.jblob.assign((bytes.size() + 7) / 8, 0);
  std::memcpy(r.jblob.data(), bytes.data(), bytes.size());
  int err = uavjam_blob_load(&r.jmodel, r.jblob.data(), bytes.size());
  if (err == UAVJAM_OK) {
    err = uavjam_model_check(&r.jmodel, uavjam_features_hash(UAVJAM_LAYOUT_JAMMER), UAVJAM_FEAT_N_JAMMER,
                             r.w.jn_actions());
  }
  if (err != UAVJAM_OK) {
    throw std::runtime_error("--jammer-blob " + path + ": not a jammer policy of this world (layout 'jammer', " +
                             std::to_string(UAVJAM_FEAT_N_JAMMER) + " inputs, " + std::to_string(r.w.jn_actions()) +
                             " actions): " + uavjam_strerror(err));
  }
  r.w.set_jammer_model(&r.jmodel);
  r.jobs.assign(r.w.jobs_size(), 0.0f);
}

// Set-up: the policy onboard the world (--inproc, --check), the policy the mission names, LCM.
void set_up(Run& r) {
  const Options& o = r.o;
  if (r.inproc) r.w.set_model(find_policy(o.inproc));
  else if (!o.check.empty()) r.w.set_model(r.check = find_policy(o.check));
  if (!o.policy.empty() && !r.inproc) (void)find_policy(o.policy);
  if (!o.jblob.empty()) load_jammer(r, o.jblob);
  if (!r.inproc) {
    r.lcm = lcm_create(o.url.empty() ? nullptr : o.url.c_str());
    if (!r.lcm) throw std::runtime_error("lcm_create failed for " + (o.url.empty() ? std::string("the default URL") : o.url));
    lcm_subscribe(r.lcm, "UJ_COMMAND", on_command, &r.in);
    r.h.attach(r.lcm);
  }
}

// What the step of one episode counts.
struct EpisodeCounts {
  int32_t timeouts = 0, mismatch = 0;
};
enum class Ask { kAction, kStopped, kGaveUp };

// The action of this step from the node: reports published (with the mission again on each
// retransmission), the command awaited; a hover when none came; the onboard check compared.
Ask action_over_lcm(Run& r, int64_t eid, uint64_t ep, EpisodeCounts& ec, int32_t& action) {
  const Options& o = r.o;
  const uj::Slot& s = r.w.slot(0);
  r.in.want_eid = eid;
  r.in.want_seq = s.sensor.seq;
  r.in.got = false;
  bool got = false;
  for (int attempt = 0; attempt <= o.retries && !got && !ujp_stop_requested(); ++attempt) {
    if (attempt > 0) r.h.publish_mission(r.w, eid, ++r.mseq);  // the node may have missed it
    const double t0 = mono_s();
    r.h.publish_reports(s, eid);
    got = r.h.wait_command(r.in, o.cmd_timeout_ms * 1e-3);
    if (got && attempt == 0) r.rtt.push_back(mono_s() - t0);
  }
  if (ujp_stop_requested()) return Ask::kStopped;
  if (!got) {
    action = static_cast<int32_t>(UAVJAM_ACTION_HOVER);
    ec.timeouts++;
    r.tally.timeouts++;
    if (++r.consecutive >= o.max_timeouts) {
      std::fprintf(stderr, "uj_host: no command for %d consecutive steps: is uj_node running?\n", r.consecutive);
      return Ask::kGaveUp;
    }
    return Ask::kAction;
  }
  r.consecutive = 0;
  action = r.in.cmd.action;
  if (action < 0 || static_cast<uint32_t>(action) >= r.w.n_actions()) {
    action = static_cast<int32_t>(UAVJAM_ACTION_HOVER);
    ec.mismatch++;
  }
  if (r.check && !same_bits(r.in.cmd, s.cmd)) {
    ec.mismatch++;
    r.tally.mismatch++;
    if (!o.quiet && r.tally.mismatch <= 5) {
      std::fprintf(stderr, "uj_host: episode %llu seq %u: node action %d, onboard check %u\n",
                   static_cast<unsigned long long>(ep), s.sensor.seq, r.in.cmd.action, s.cmd.action);
    }
  }
  return Ask::kAction;
}

// The end of an episode: its outcome kept, published and printed.
void finish_episode(Run& r, int64_t eid, uint64_t ep, const uj_info_t& info, const EpisodeCounts& ec) {
  r.tally.eps.push_back(info);
  if (!r.inproc) r.h.publish_summary(eid, info, r.tally, ec.timeouts, ec.mismatch);
  if (!r.o.quiet) {
    std::printf("episode %llu: steps %d ret %.3f collected %.2f/%.2f on_time %d collisions %d nfz %d%s\n",
                static_cast<unsigned long long>(ep), info.steps, static_cast<double>(info.ret),
                static_cast<double>(info.collected), static_cast<double>(info.total), info.on_time,
                info.n_collisions, info.n_nfz, ec.timeouts ? " (command timeouts)" : "");
    std::fflush(stdout);
  }
}

// Episode k of the run: reset, mission, then per step the action (onboard or from the node),
// World::step, ground truth, pacing, until done. false: stop the run (interrupted or gave up).
bool run_episode(Run& r, uint64_t k, double period, double& next_tick, bool& gave_up) {
  const Options& o = r.o;
  const uint64_t ep = o.first + k;
  const int64_t eid = o.run_id * 100000 + static_cast<int64_t>(k) + 1;
  const float zero_jv[2] = {0.0f, 0.0f};
  r.w.reset(0, o.seed, ep, r.obs.data());
  if (!r.inproc) r.h.publish_mission(r.w, eid, ++r.mseq);
  EpisodeCounts ec;
  for (;;) {
    if (ujp_stop_requested()) return false;
    const uj::Slot& s = r.w.slot(0);
    int32_t action = s.onboard_action;
    if (!r.inproc) {
      const Ask a = action_over_lcm(r, eid, ep, ec, action);
      if (a == Ask::kStopped) return false;
      if (a == Ask::kGaveUp) {
        gave_up = true;
        return false;
      }
    }
    const int32_t sched = s.ctx.obs.sched_node;
    float rew = 0.0f;
    uint8_t term = 0, trunc = 0;
    uj_info_t info;
    if (r.w.jammer_agent()) {  // the jammer flies its own decision, taken from the same observation time
      float jrew = 0.0f;
      uint8_t jterm = 0, jtrunc = 0;
      uj_jammer_info_t jinfo;
      r.w.step_jammer(0, action, s.jonboard_action, r.obs.data(), &rew, &term, &trunc, &info, r.jobs.data(), &jrew,
                      &jterm, &jtrunc, &jinfo);
    } else {
      r.w.step(0, action, r.cfg.jammer_kind == UJ_JAMMER_UAV ? zero_jv : nullptr, r.obs.data(), &rew, &term, &trunc,
               &info);
    }
    r.steps_total++;
    if (!r.inproc && o.truth) r.h.publish_truth(r.w, eid, action, sched, rew, info);
    if (period > 0.0) {
      next_tick += period;
      const double d = next_tick - mono_s();
      if (d > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(d));
    }
    if (info.done) {
      finish_episode(r, eid, ep, info, ec);
      return true;
    }
  }
}

// The table, the command counts, the timing (--stats) and the CSV (--csv).
void report(const Run& r, double wall) {
  const Options& o = r.o;
  print_table(o, r.tally, r.inproc ? "in-process C" : "LCM");
  if (!r.inproc) {
    std::printf("commands: %lld timeouts, %lld differing from the onboard check%s, %lld stale, %lld malformed\n",
                static_cast<long long>(r.tally.timeouts), static_cast<long long>(r.tally.mismatch),
                r.check ? "" : " (no --check)", static_cast<long long>(r.in.stale), static_cast<long long>(r.in.malformed));
  }
  if (o.stats) {
    std::printf("steps %lld in %.3f s: %.0f steps/s", static_cast<long long>(r.steps_total), wall,
                static_cast<double>(r.steps_total) / wall);
    if (!r.inproc) {
      std::printf("; round trip host->node->host per step: median %.1f us, p99 %.1f us (n=%zu)",
                  1e6 * percentile(r.rtt, 0.5), 1e6 * percentile(r.rtt, 0.99), r.rtt.size());
    }
    std::printf("\n");
  }
  if (!o.csv.empty()) write_csv(o.csv, r.tally);
}

int run(const Options& o) {
  const uj::Scenario scn = uj::load_scenario(o.scenario);
  Run r(o, scn, make_config(o));
  set_up(r);
  const double t_start = mono_s();
  double next_tick = t_start;
  const double period = o.speed > 0.0 ? static_cast<double>(scn.dt_s) / o.speed : 0.0;
  bool gave_up = false;
  for (uint64_t k = 0; k < o.episodes && !ujp_stop_requested(); ++k) {
    if (!run_episode(r, k, period, next_tick, gave_up)) break;
  }
  if (gave_up) return 3;
  report(r, mono_s() - t_start);
  if (ujp_stop_requested()) return 130;
  return (r.tally.timeouts || r.tally.mismatch) ? 4 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  (void)ujp_catch_stop();
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uj_host: %s\n", e.what());
    return 1;
  }
}
