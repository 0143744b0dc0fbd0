// extern "C" wrapper of uj::World (see capi.h). Exceptions never cross the ABI.
#include "capi.h"

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "registry.h"
#include "world.hpp"

struct uj_world {
  std::unique_ptr<uj::World> w;
};

namespace {
thread_local std::string g_err;

template <class F>
int guard(F&& f) {
  try {
    f();
    return 0;
  } catch (const std::exception& e) {
    g_err = e.what();
    return -1;
  }
}
}  // namespace

extern "C" {

const char* uj_world_last_error(void) { return g_err.c_str(); }

int uj_config_default(const char* scenario_path, uj_config_t* cfg) {
  return guard([&] {
    if (!scenario_path || !cfg) throw std::invalid_argument("NULL argument");
    const uj::Scenario s = uj::load_scenario(scenario_path);
    std::memset(cfg, 0, sizeof *cfg);
    cfg->jammer_kind = UJ_JAMMER_NONE;
    cfg->jammer_power_w = s.jam_continuous_power_w;
    cfg->jammer_on_s = 60.0f;
    cfg->jammer_altitude_m = s.jam_uav_altitude_m;
    cfg->sinr_threshold = s.sinr_threshold;
    cfg->vj_pos_m[0] = s.vj_pos_m[0];
    cfg->vj_pos_m[1] = s.vj_pos_m[1];
    cfg->vj_power_w = s.vj_power_w;
    cfg->deadline_s = s.deadline_s;
    cfg->layout = UAVJAM_LAYOUT_BASE;
  });
}

uj_world_t* uj_world_create(const char* scenario_path, const uj_config_t* cfg, uint32_t n_envs) {
  uj_world_t* out = nullptr;
  guard([&] {
    if (!scenario_path || !cfg) throw std::invalid_argument("NULL argument");
    auto w = std::make_unique<uj::World>(uj::load_scenario(scenario_path), *cfg, n_envs);
    out = new uj_world{std::move(w)};
  });
  return out;
}

void uj_world_destroy(uj_world_t* w) { delete w; }

uint32_t uj_world_obs_size(const uj_world_t* w) { return w ? w->w->obs_size() : 0u; }
uint32_t uj_world_n_actions(const uj_world_t* w) { return w ? w->w->n_actions() : 0u; }
uint32_t uj_world_n_envs(const uj_world_t* w) { return w ? w->w->n_envs() : 0u; }
uint32_t uj_world_n_other(const uj_world_t* w) { return w ? static_cast<uint32_t>(w->w->n_other()) : 0u; }

int uj_world_reset(uj_world_t* w, const uint64_t* seeds, const uint64_t* episodes, const uint8_t* mask,
                   float* obs) {
  return guard([&] {
    if (!w || !seeds || !episodes || !obs) throw std::invalid_argument("NULL argument");
    const uint32_t n = w->w->n_envs(), d = w->w->obs_size();
    for (uint32_t i = 0; i < n; ++i) {
      if (mask && !mask[i]) continue;
      w->w->reset(i, seeds[i], episodes[i], obs + static_cast<size_t>(i) * d);
    }
  });
}

int uj_world_step(uj_world_t* w, const int32_t* actions, const float* jammer_vel, float* obs, float* reward,
                  uint8_t* terminated, uint8_t* truncated, uj_info_t* info) {
  return guard([&] {
    if (!w || !actions || !obs || !reward || !terminated || !truncated || !info) {
      throw std::invalid_argument("NULL argument");
    }
    const uint32_t n = w->w->n_envs(), d = w->w->obs_size();
    for (uint32_t i = 0; i < n; ++i) {  // all or nothing: check every slot before stepping any
      if (!w->w->slot(i).live) throw std::runtime_error("slot " + std::to_string(i) + ": episode ended, reset it first");
      if (actions[i] < 0 || static_cast<uint32_t>(actions[i]) >= w->w->n_actions()) {
        throw std::out_of_range("slot " + std::to_string(i) + ": action " + std::to_string(actions[i]) + " out of range");
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      w->w->step(i, actions[i], jammer_vel, obs + static_cast<size_t>(i) * d, reward, terminated, truncated, info);
    }
  });
}

int uj_world_pilot_actions(uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) actions[i] = w->w->pilot_action(i);
  });
}

int uj_world_set_policy(uj_world_t* w, const char* name) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (!name || !*name) {
      w->w->set_model(nullptr);
      return;
    }
    const uavjam_model_t* m = uavjam_policy_find(name);
    if (!m) throw std::invalid_argument(std::string("no policy named '") + name + "' in the registry");
    const uint32_t layout = w->w->config().layout;
    const int err = uavjam_model_check(m, uavjam_features_hash(layout), uavjam_features_size(layout),
                                       w->w->n_actions());
    if (err != UAVJAM_OK) {
      throw std::invalid_argument(std::string("policy '") + name + "' does not fit this world: " +
                                  uavjam_strerror(err));
    }
    w->w->set_model(m);
  });
}

int uj_world_onboard_actions(const uj_world_t* w, int32_t* actions) {
  return guard([&] {
    if (!w || !actions) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.onboard_action < 0) throw std::runtime_error("no onboard decision: set a policy, then reset");
      actions[i] = s.onboard_action;
    }
  });
}

int uj_world_onboard_q(const uj_world_t* w, float* q, float* value) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    for (uint32_t i = 0; i < w->w->n_envs(); ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (s.onboard_action < 0) throw std::runtime_error("no onboard decision: set a policy, then reset");
      if (q) q[i] = s.cmd.q;
      if (value) value[i] = s.cmd.value;
    }
  });
}

uint32_t uj_policy_count(void) { return uavjam_policy_count(); }
const char* uj_policy_name_at(uint32_t i) { return uavjam_policy_name_at(i); }
const char* uj_policy_source_sha256(const char* name) {
  const uavjam_model_t* m = uavjam_policy_find(name);
  return m ? m->source_sha256 : nullptr;
}
uint32_t uj_policy_kind(const char* name) {
  const uavjam_model_t* m = uavjam_policy_find(name);
  return m ? m->kind : 0u;
}

int uj_world_positions(const uj_world_t* w, float* uav_xy, float* other_xy, float* jammer_xy) {
  return guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    const uint32_t n = w->w->n_envs();
    const int no = w->w->n_other();
    for (uint32_t i = 0; i < n; ++i) {
      const uj::Slot& s = w->w->slot(i);
      if (uav_xy) {
        uav_xy[2 * i] = s.pos.x();
        uav_xy[2 * i + 1] = s.pos.y();
      }
      if (other_xy) {
        for (int k = 0; k < no; ++k) {
          other_xy[(static_cast<size_t>(i) * no + k) * 2] = s.opos[k].x();
          other_xy[(static_cast<size_t>(i) * no + k) * 2 + 1] = s.opos[k].y();
        }
      }
      if (jammer_xy) {
        jammer_xy[2 * i] = s.jpos.x();
        jammer_xy[2 * i + 1] = s.jpos.y();
      }
    }
  });
}

int uj_world_nodes(const uj_world_t* w, uint32_t slot, float* node_xy, float* remaining, float* goal_xy) {
  int n_nodes = -1;
  const int rc = guard([&] {
    if (!w) throw std::invalid_argument("NULL argument");
    if (slot >= w->w->n_envs()) throw std::out_of_range("slot out of range");
    const uj::Slot& s = w->w->slot(slot);
    n_nodes = s.ep.n_nodes;
    for (int n = 0; n < n_nodes; ++n) {
      if (node_xy) {
        node_xy[2 * n] = s.ep.nodes[n].x();
        node_xy[2 * n + 1] = s.ep.nodes[n].y();
      }
      if (remaining) remaining[n] = s.ledger.remaining[n];
    }
    if (goal_xy) {
      goal_xy[0] = s.ep.goal.x();
      goal_xy[1] = s.ep.goal.y();
    }
  });
  return rc != 0 ? rc : n_nodes;
}

}  // extern "C"
