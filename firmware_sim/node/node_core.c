/* The onboard node's decisions (see node_core.h and the table in firmware_sim/README.md). */
#include "node_core.h"

#include <string.h>

#include "registry.h"
#include "ujlcm_mission_t.h"
#include "wire.h"

#define BIT_SENSOR 1
#define BIT_RADIO 2

/* |a - b| > d without signed overflow (times come from the wire and from logs). */
static int farther_than(int64_t a, int64_t b, int64_t d) {
  const uint64_t diff = a >= b ? (uint64_t)a - (uint64_t)b : (uint64_t)b - (uint64_t)a;
  return d >= 0 && diff > (uint64_t)d;
}

void ujn_init(ujn_core_t *core, const ujn_options_t *opt, ujn_emit_fn emit, void *user) {
  memset(core, 0, sizeof *core);
  core->opt = *opt;
  core->emit = emit;
  core->user = user;
  core->last_seq = -1;
  core->last_utime = INT64_MIN;
}

static void emit_cmd(ujn_core_t *core, int64_t seq, const uavjam_cmd_t *c, int32_t node_flags) {
  ujlcm_command_t *m = &core->last;
  memset(m, 0, sizeof *m);
  m->seq = seq;
  m->episode_id = core->episode_id;
  m->vel_mps[0] = c->vel_mps[0];
  m->vel_mps[1] = c->vel_mps[1];
  m->heading_unit[0] = c->heading_unit[0];
  m->heading_unit[1] = c->heading_unit[1];
  m->heading_rad = c->heading_rad;
  m->action = (int32_t)c->action;
  m->sched_node = c->sched_node;
  m->q = c->q;
  m->value = c->value;
  m->flags = (int32_t)c->flags;
  m->status = c->status;
  m->node_flags = node_flags;
  core->has_last = 1;
  core->emit(core->user, m);
}

static void do_step(ujn_core_t *core) {
  const int64_t seq = core->ps.seq;
  const int64_t ut = core->ps.utime > core->pr.utime ? core->ps.utime : core->pr.utime;
  uavjam_cmd_t c;
  int err;
  core->ps.has = core->pr.has = 0;
  if (core->opt.max_age_us > 0 && ut < core->last_utime) {
    core->n.utime_backwards++;
    return;
  }
  err = uavjam_step(&core->ctx, &core->sensor, &core->radio, &c);
  if (err == UAVJAM_OK) core->n.steps++;
  else core->n.refused++;
  if (seq != core->last_seq + 1) core->n.seq_gap++;
  core->last_seq = seq;
  core->last_utime = ut;
  core->resend_mask = 0;
  emit_cmd(core, seq, &c, err == UAVJAM_OK ? UJLCM_COMMAND_T_NODE_STEPPED : UJLCM_COMMAND_T_NODE_SAFE_REFUSED);
}

/* Admission of one half of a pair: returns 1 if it is to be stored as pending. */
static int admit(ujn_core_t *core, int bit, int64_t seq, int64_t eid, int64_t utime, int64_t now) {
  ujn_pending_t *mine = bit == BIT_SENSOR ? &core->ps : &core->pr;
  ujn_pending_t *other = bit == BIT_SENSOR ? &core->pr : &core->ps;
  if (!core->flying || eid != core->episode_id) {
    core->n.no_mission++;
    return 0;
  }
  if (core->opt.max_age_us > 0 && farther_than(now, utime, core->opt.max_age_us)) { /* stale or from the future */
    core->n.late++;
    return 0;
  }
  if (seq < core->last_seq) {
    core->n.out_of_order++;
    return 0;
  }
  if (seq == core->last_seq) {
    core->n.duplicate++;
    core->resend_mask |= bit;
    if (core->resend_mask == (BIT_SENSOR | BIT_RADIO) && core->has_last) {
      core->resend_mask = 0;
      core->n.resent++;
      core->last.node_flags = (core->last.node_flags & ~UJLCM_COMMAND_T_NODE_STEPPED) |
                              UJLCM_COMMAND_T_NODE_RESENT;
      core->emit(core->user, &core->last);
    }
    return 0;
  }
  if (mine->has) {
    if (seq == mine->seq) {
      core->n.duplicate++;
      return 0;
    }
    if (seq < mine->seq) {
      core->n.out_of_order++;
      return 0;
    }
    core->n.unpaired++; /* superseded before its partner came */
    mine->has = 0;
  }
  if (other->has && other->seq > seq) {
    core->n.out_of_order++;
    return 0;
  }
  if (other->has && other->seq < seq) {
    core->n.unpaired++;
    other->has = 0;
  }
  mine->has = 1;
  mine->seq = seq;
  mine->utime = utime;
  mine->recv_us = now;
  return 1;
}

static void on_mission(ujn_core_t *core, const ujlcm_mission_t *m) {
  uavjam_mission_t mm;
  int32_t k;
  int err;
  if (core->flying && m->episode_id == core->episode_id) {
    core->n.mission_dup++;
    return;
  }
  core->status_dirty = 1;
  core->flying = 0;
  core->episode_id = 0;
  core->ps.has = core->pr.has = 0;
  core->has_last = 0;
  if (m->policy[0] && (!core->opt.policy_name || strcmp(m->policy, core->opt.policy_name) != 0)) {
    core->n.mission_refused++;
    return;
  }
  (void)uavjam_mission_default(&mm);
  mm.n_nodes = (uint32_t)m->n_nodes;
  for (k = 0; k < m->n_nodes; ++k) {
    mm.node_pos_m[k][0] = m->node_pos_m[k][0];
    mm.node_pos_m[k][1] = m->node_pos_m[k][1];
    mm.node_data[k] = m->node_data[k];
  }
  mm.dest_m[0] = m->dest_m[0];
  mm.dest_m[1] = m->dest_m[1];
  mm.arrival_radius_m = m->arrival_radius_m;
  mm.deadline_s = m->deadline_s;
  mm.sinr_threshold = m->sinr_threshold;
  mm.dt_s = m->dt_s;
  mm.vmax_mps = m->vmax_mps;
  mm.max_turn_rad = m->max_turn_rad;
  mm.n_speeds = (uint32_t)m->n_speeds;
  mm.n_headings = (uint32_t)m->n_headings;
  mm.radius_m = m->radius_m;
  mm.sensing_radius_m = m->sensing_radius_m;
  mm.n_nfz = (uint32_t)m->n_nfz;
  for (k = 0; k < m->n_nfz; ++k) {
    mm.nfz[k].min_m[0] = m->nfz_min_m[k][0];
    mm.nfz[k].min_m[1] = m->nfz_min_m[k][1];
    mm.nfz[k].max_m[0] = m->nfz_max_m[k][0];
    mm.nfz[k].max_m[1] = m->nfz_max_m[k][1];
  }
  mm.layout = (uint32_t)m->layout;
  err = uavjam_init(&core->ctx, &mm, core->opt.model);
  if (err != UAVJAM_OK) {
    core->n.mission_refused++;
    return;
  }
  core->flying = 1;
  core->episode_id = m->episode_id;
  core->last_seq = -1;
  core->last_utime = INT64_MIN;
  core->resend_mask = 0;
  core->n.missions++;
}

void ujn_handle(ujn_core_t *core, ujn_kind_t kind, const void *buf, size_t len, int64_t now_us) {
  int chk;
  int32_t k;
  switch (kind) {
    case UJN_MISSION: chk = ujw_check_mission(buf, len); break;
    case UJN_SENSOR: chk = ujw_check_sensor(buf, len); break;
    case UJN_RADIO: chk = ujw_check_radio(buf, len); break;
    default: chk = UJW_MALFORMED; break;
  }
  if (chk == UJW_MALFORMED) {
    core->n.malformed++;
    return;
  }
  if (chk == UJW_INVALID) {
    core->n.invalid++;
    return;
  }
  if (kind == UJN_MISSION) {
    ujlcm_mission_t m;
    if (ujlcm_mission_t_decode(buf, 0, (int)len, &m) < 0) {
      core->n.malformed++;
      return;
    }
    on_mission(core, &m);
    ujlcm_mission_t_decode_cleanup(&m);
  } else if (kind == UJN_SENSOR) {
    ujlcm_sensor_t m;
    if (ujlcm_sensor_t_decode(buf, 0, (int)len, &m) < 0) {
      core->n.malformed++;
      return;
    }
    if (admit(core, BIT_SENSOR, m.seq, m.episode_id, m.utime, now_us)) {
      uavjam_sensor_t *s = &core->sensor;
      memset(s, 0, sizeof *s);
      s->seq = (uint32_t)m.seq;
      s->t_s = m.t_s;
      s->pos_m[0] = m.pos_m[0];
      s->pos_m[1] = m.pos_m[1];
      s->vel_mps[0] = m.vel_mps[0];
      s->vel_mps[1] = m.vel_mps[1];
      s->heading_rad = m.heading_rad;
      s->n_neighbours = (uint32_t)m.n_neighbours;
      for (k = 0; k < m.n_neighbours; ++k) {
        uavjam_neighbour_t *nb = &s->neighbours[k];
        nb->pos_m[0] = m.neighbours[k].pos_m[0];
        nb->pos_m[1] = m.neighbours[k].pos_m[1];
        nb->vel_mps[0] = m.neighbours[k].vel_mps[0];
        nb->vel_mps[1] = m.neighbours[k].vel_mps[1];
        nb->radius_m = m.neighbours[k].radius_m;
      }
      s->jammer_seen = m.jammer_seen ? 1u : 0u;
      s->jammer_pos_m[0] = m.jammer_pos_m[0];
      s->jammer_pos_m[1] = m.jammer_pos_m[1];
      s->jammer_vel_mps[0] = m.jammer_vel_mps[0];
      s->jammer_vel_mps[1] = m.jammer_vel_mps[1];
      if (core->pr.has && core->pr.seq == m.seq) do_step(core);
    }
    ujlcm_sensor_t_decode_cleanup(&m);
  } else {
    ujlcm_radio_t m;
    if (ujlcm_radio_t_decode(buf, 0, (int)len, &m) < 0) {
      core->n.malformed++;
      return;
    }
    if (admit(core, BIT_RADIO, m.seq, m.episode_id, m.utime, now_us)) {
      uavjam_radio_t *r = &core->radio;
      memset(r, 0, sizeof *r);
      r->seq = (uint32_t)m.seq;
      r->n_nodes = (uint32_t)m.n_nodes;
      for (k = 0; k < m.n_nodes; ++k) r->rsrp_w[k] = m.rsrp_w[k];
      r->in_w = m.in_w;
      r->rx_node = m.rx_node;
      r->rx_data = m.rx_data;
      if (core->ps.has && core->ps.seq == m.seq) do_step(core);
    }
    ujlcm_radio_t_decode_cleanup(&m);
  }
}

static void expire(ujn_core_t *core, ujn_pending_t *p) {
  uavjam_cmd_t c;
  const int64_t seq = p->seq;
  p->has = 0;
  core->n.pair_timeout++;
  /* libuavjam's own safe hover (NULL reports are refused; the context is unchanged) */
  (void)uavjam_step(&core->ctx, NULL, NULL, &c);
  core->last_seq = seq;
  core->resend_mask = 0;
  emit_cmd(core, seq, &c, UJLCM_COMMAND_T_NODE_SAFE_MISSING);
}

void ujn_tick(ujn_core_t *core, int64_t now_us) {
  const int64_t t = core->opt.pair_timeout_us;
  if (t <= 0) return;
  if (core->ps.has && now_us > core->ps.recv_us && farther_than(now_us, core->ps.recv_us, t)) expire(core, &core->ps);
  if (core->pr.has && now_us > core->pr.recv_us && farther_than(now_us, core->pr.recv_us, t)) expire(core, &core->pr);
}

int64_t ujn_next_deadline(const ujn_core_t *core) {
  int64_t d = INT64_MAX;
  const int64_t t = core->opt.pair_timeout_us;
  if (t <= 0) return d;
  if (core->ps.has && core->ps.recv_us < INT64_MAX - t && core->ps.recv_us + t < d) d = core->ps.recv_us + t;
  if (core->pr.has && core->pr.recv_us < INT64_MAX - t && core->pr.recv_us + t < d) d = core->pr.recv_us + t;
  return d;
}

void ujn_status(const ujn_core_t *core, int64_t utime, int64_t seq, ujlcm_node_status_t *st) {
  static char empty[] = "";
  const ujn_counters_t *n = &core->n;
  memset(st, 0, sizeof *st);
  st->utime = utime;
  st->seq = seq;
  st->episode_id = core->flying ? core->episode_id : 0;
  st->policy = core->opt.policy_name ? (char *)(uintptr_t)core->opt.policy_name : empty;
  st->max_age_ms = (int32_t)(core->opt.max_age_us / 1000);
  st->pair_timeout_ms = (int32_t)(core->opt.pair_timeout_us / 1000);
  st->state = core->flying ? UJLCM_NODE_STATUS_T_STATE_FLYING : UJLCM_NODE_STATUS_T_STATE_NO_MISSION;
  st->last_seq = core->last_seq;
  st->steps = n->steps;
  st->missions = n->missions;
  st->mission_refused = n->mission_refused;
  st->mission_dup = n->mission_dup;
  st->malformed = n->malformed;
  st->invalid = n->invalid;
  st->no_mission = n->no_mission;
  st->duplicate = n->duplicate;
  st->out_of_order = n->out_of_order;
  st->late = n->late;
  st->utime_backwards = n->utime_backwards;
  st->unpaired = n->unpaired;
  st->pair_timeout = n->pair_timeout;
  st->resent = n->resent;
  st->refused = n->refused;
  st->seq_gap = n->seq_gap;
  st->publish_failed = n->publish_failed;
}

int ujn_options_from(ujn_options_t *opt, const char *policy, long max_age_ms, long pair_timeout_ms) {
  memset(opt, 0, sizeof *opt);
  if (strcmp(policy, "none") != 0) {
    opt->model = uavjam_policy_find(policy);
    if (!opt->model) return -1;
    opt->policy_name = policy;
  }
  opt->max_age_us = (int64_t)max_age_ms * 1000;
  opt->pair_timeout_us = (int64_t)pair_timeout_ms * 1000;
  return 0;
}
