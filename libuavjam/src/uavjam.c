/* The onboard loop: observe, act, step (see uavjam.h). */
#include "uavjam/uavjam.h"

#include <string.h>

#define UJ_CTX_MAGIC 0x43564a55u /* "UJVC" */

const char *uavjam_strerror(int err) {
  switch (err) {
    case UAVJAM_OK: return "ok";
    case UAVJAM_EINVAL: return "invalid argument";
    case UAVJAM_ENONFINITE: return "NaN or Inf in input";
    case UAVJAM_ERANGE: return "count or index out of range";
    case UAVJAM_ETIME: return "time went backwards";
    case UAVJAM_EMODEL: return "model header or kind not supported";
    case UAVJAM_ELAYOUT: return "model feature layout does not match";
    case UAVJAM_ESHAPE: return "model shapes inconsistent";
    case UAVJAM_ESTATE: return "context not initialised or call out of order";
    case UAVJAM_ESCRATCH: return "scratch buffer too small";
    default: return "unknown error";
  }
}

int uavjam_mission_default(uavjam_mission_t *m) {
  if (!m) return UAVJAM_EINVAL;
  memset(m, 0, sizeof *m);
  m->arrival_radius_m = 2.5f;
  m->deadline_s = 100.0f;
  m->sinr_threshold = 3.5f;
  m->dt_s = 1.0f;
  m->vmax_mps = 3.0f;
  m->max_turn_rad = UAVJAM_PI_F / 3.0f;
  m->n_speeds = 4u;
  m->n_headings = 9u;
  m->radius_m = 1.5f;
  m->sensing_radius_m = 25.0f;
  m->layout = UAVJAM_LAYOUT_BASE;
  return UAVJAM_OK;
}

static int fin2(const float v[2]) { return uavjam_isfinitef(v[0]) && uavjam_isfinitef(v[1]); }

static float absf(float x) { return x < 0.0f ? -x : x; }

/* Inside the input domain of config.h (assumes finite). */
static int pos_ok(const float p[2]) {
  return absf(p[0]) <= UAVJAM_MAX_ABS_POS_M && absf(p[1]) <= UAVJAM_MAX_ABS_POS_M;
}
static int vel_ok(const float v[2]) {
  return absf(v[0]) <= UAVJAM_MAX_ABS_VEL_MPS && absf(v[1]) <= UAVJAM_MAX_ABS_VEL_MPS;
}

static int check_mission(const uavjam_mission_t *m) {
  uint32_t i;
  const float scal[] = {m->dest_m[0], m->dest_m[1], m->arrival_radius_m, m->deadline_s,
                        m->sinr_threshold, m->dt_s, m->vmax_mps, m->max_turn_rad,
                        m->radius_m, m->sensing_radius_m};
  for (i = 0; i < sizeof scal / sizeof scal[0]; ++i) {
    if (!uavjam_isfinitef(scal[i])) return UAVJAM_ENONFINITE;
  }
  if (m->n_nodes > UAVJAM_MAX_NODES || m->n_nfz > UAVJAM_MAX_NFZ) return UAVJAM_ERANGE;
  if (uavjam_features_size(m->layout) == 0u || !pos_ok(m->dest_m)) return UAVJAM_EINVAL;
  if (!(m->arrival_radius_m > 0.0f) || !(m->deadline_s > 0.0f) || !(m->sinr_threshold > 0.0f) ||
      !(m->dt_s > 0.0f) || !(m->sensing_radius_m > 0.0f) || m->radius_m < 0.0f) {
    return UAVJAM_EINVAL;
  }
  for (i = 0; i < m->n_nodes; ++i) {
    if (!fin2(m->node_pos_m[i]) || !uavjam_isfinitef(m->node_data[i])) return UAVJAM_ENONFINITE;
    if (m->node_data[i] < 0.0f || !pos_ok(m->node_pos_m[i])) return UAVJAM_EINVAL;
  }
  for (i = 0; i < m->n_nfz; ++i) {
    if (!fin2(m->nfz[i].min_m) || !fin2(m->nfz[i].max_m)) return UAVJAM_ENONFINITE;
    if (!pos_ok(m->nfz[i].min_m) || !pos_ok(m->nfz[i].max_m)) return UAVJAM_EINVAL;
    if (!(m->nfz[i].min_m[0] < m->nfz[i].max_m[0]) || !(m->nfz[i].min_m[1] < m->nfz[i].max_m[1])) {
      return UAVJAM_EINVAL;
    }
  }
  return UAVJAM_OK; /* speeds, headings and turn are checked by uavjam_actions_init */
}

int uavjam_init(uavjam_ctx_t *ctx, const uavjam_mission_t *mission, const uavjam_model_t *model) {
  int err;
  uavjam_actions_t set;
  uint32_t hash;
  if (!ctx) return UAVJAM_EINVAL;
  ctx->magic = 0u;
  if (!mission) return UAVJAM_EINVAL;
  err = check_mission(mission);
  if (err != UAVJAM_OK) return err;
  err = uavjam_actions_init(&set, mission->vmax_mps, mission->max_turn_rad, mission->n_speeds,
                            mission->n_headings);
  if (err != UAVJAM_OK) return err;
  hash = uavjam_features_hash(mission->layout);
  if (model) {
    err = uavjam_model_check(model, hash, uavjam_features_size(mission->layout),
                             uavjam_actions_count(&set));
    if (err != UAVJAM_OK) return err;
  }
  memset(ctx, 0, sizeof *ctx);
  ctx->mission = *mission;
  ctx->model = model;
  ctx->actions = set;
  (void)uavjam_ledger_init(&ctx->ledger, mission->node_data, mission->n_nodes);
  uavjam_track_reset(&ctx->track);
  ctx->layout_hash = hash;
  ctx->heading_unit[0] = 1.0f;
  ctx->obs.sched_node = UAVJAM_NO_NODE;
  ctx->magic = UJ_CTX_MAGIC;
  return UAVJAM_OK;
}

/* Everything uavjam_observe reads, checked before anything is changed. */
static int check_inputs(const uavjam_ctx_t *ctx, const uavjam_sensor_t *s, const uavjam_radio_t *r) {
  uint32_t i;
  int err;
  if (!uavjam_isfinitef(s->t_s) || !fin2(s->pos_m) || !fin2(s->vel_mps) ||
      !uavjam_isfinitef(s->heading_rad)) {
    return UAVJAM_ENONFINITE;
  }
  if (!pos_ok(s->pos_m) || !vel_ok(s->vel_mps) || absf(s->heading_rad) > UAVJAM_MAX_ABS_HEADING_RAD) {
    return UAVJAM_EINVAL;
  }
  if (s->n_neighbours > UAVJAM_MAX_NEIGHBOURS) return UAVJAM_ERANGE;
  for (i = 0; i < s->n_neighbours; ++i) {
    const uavjam_neighbour_t *nb = &s->neighbours[i];
    if (!fin2(nb->pos_m) || !fin2(nb->vel_mps) || !uavjam_isfinitef(nb->radius_m)) {
      return UAVJAM_ENONFINITE;
    }
    if (nb->radius_m < 0.0f || nb->radius_m > UAVJAM_MAX_ABS_POS_M || !pos_ok(nb->pos_m) ||
        !vel_ok(nb->vel_mps)) {
      return UAVJAM_EINVAL;
    }
  }
  if (s->jammer_seen) {
    if (!fin2(s->jammer_pos_m) || !fin2(s->jammer_vel_mps)) return UAVJAM_ENONFINITE;
    if (!pos_ok(s->jammer_pos_m) || !vel_ok(s->jammer_vel_mps)) return UAVJAM_EINVAL;
  }
  if (r->n_nodes != ctx->mission.n_nodes) return UAVJAM_ERANGE;
  for (i = 0; i < r->n_nodes; ++i) {
    if (!uavjam_isfinitef(r->rsrp_w[i])) return UAVJAM_ENONFINITE;
    if (r->rsrp_w[i] < 0.0f) return UAVJAM_EINVAL;
  }
  if (!uavjam_isfinitef(r->in_w)) return UAVJAM_ENONFINITE;
  if (!(r->in_w > 0.0f)) return UAVJAM_EINVAL;
  err = uavjam_ledger_check(&ctx->ledger, r->rx_node, r->rx_data);
  if (err != UAVJAM_OK) return err;
  if (ctx->n_obs > 0u && s->t_s < ctx->last_t_s) return UAVJAM_ETIME;
  return UAVJAM_OK;
}

int uavjam_observe(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                   uavjam_obs_t *obs) {
  int err;
  uint32_t i;
  uint8_t active[UAVJAM_MAX_NODES];
  float jam_pos[UAVJAM_TAU][2];
  uint8_t jam_obs[UAVJAM_TAU];
  int n_jam;
  uavjam_feat_in_t fi;
  uavjam_obs_t *o;
  float dx, dy;

  if (!ctx || ctx->magic != UJ_CTX_MAGIC) return UAVJAM_ESTATE;
  if (!sensor || !radio) return UAVJAM_EINVAL;
  err = check_inputs(ctx, sensor, radio);
  if (err != UAVJAM_OK) return err;

  /* From here on nothing can fail. */
  (void)uavjam_ledger_apply(&ctx->ledger, radio->rx_node, radio->rx_data);
  if (sensor->jammer_seen) {
    (void)uavjam_track_observe(&ctx->track, sensor->t_s, sensor->jammer_pos_m,
                               sensor->jammer_vel_mps);
  } else {
    (void)uavjam_track_predict(&ctx->track, sensor->t_s);
  }
  uavjam_sincosf(sensor->heading_rad, &ctx->heading_unit[1], &ctx->heading_unit[0]);
  ctx->last_t_s = sensor->t_s;
  ctx->n_obs++;

  o = &ctx->obs;
  memset(o, 0, sizeof *o);
  for (i = 0; i < ctx->ledger.n_nodes; ++i) active[i] = (uint8_t)uavjam_ledger_is_active(&ctx->ledger, i);
  (void)uavjam_schedule(radio->rsrp_w, active, radio->n_nodes, radio->in_w, &o->sched_node,
                        &o->sched_sinr);
  o->n_active = uavjam_ledger_n_active(&ctx->ledger);
  o->remaining_total = uavjam_ledger_total_remaining(&ctx->ledger);
  if (o->n_active == 0u) o->flags |= UAVJAM_OBS_ALL_COLLECTED;
  if (o->sched_node != UAVJAM_NO_NODE && o->sched_sinr < ctx->mission.sinr_threshold) {
    o->flags |= UAVJAM_OBS_SCHED_BELOW_THRESHOLD;
  }
  dx = ctx->mission.dest_m[0] - sensor->pos_m[0];
  dy = ctx->mission.dest_m[1] - sensor->pos_m[1];
  if (dx * dx + dy * dy <= ctx->mission.arrival_radius_m * ctx->mission.arrival_radius_m) {
    o->flags |= UAVJAM_OBS_ARRIVED;
  }
  if (sensor->t_s > ctx->mission.deadline_s) o->flags |= UAVJAM_OBS_LATE;
  if (ctx->track.valid && ctx->track.predicted) o->flags |= UAVJAM_OBS_JAMMER_ESTIMATED;

  n_jam = uavjam_track_positions(&ctx->track, jam_pos, jam_obs);
  fi.pos_m[0] = sensor->pos_m[0];
  fi.pos_m[1] = sensor->pos_m[1];
  fi.vel_mps[0] = sensor->vel_mps[0];
  fi.vel_mps[1] = sensor->vel_mps[1];
  fi.heading_unit[0] = ctx->heading_unit[0];
  fi.heading_unit[1] = ctx->heading_unit[1];
  fi.dest_m[0] = ctx->mission.dest_m[0];
  fi.dest_m[1] = ctx->mission.dest_m[1];
  fi.radius_m = ctx->mission.radius_m;
  fi.vmax_mps = ctx->mission.vmax_mps;
  fi.deadline_s = ctx->mission.deadline_s;
  fi.elapsed_s = sensor->t_s;
  fi.n_nfz = ctx->mission.n_nfz;
  fi.nfz = ctx->mission.nfz;
  fi.n_neighbours = sensor->n_neighbours;
  fi.neighbours = sensor->neighbours;
  fi.n_nodes = ctx->ledger.n_nodes;
  fi.node_pos_m = (const float(*)[2])ctx->mission.node_pos_m;
  fi.node_remaining = ctx->ledger.remaining;
  fi.node_rsrp_w = radio->rsrp_w;
  fi.n_jam = n_jam > 0 ? (uint32_t)n_jam : 0u;
  fi.jam_pos_m = (const float(*)[2])jam_pos;
  fi.jam_observed = jam_obs;
  (void)uavjam_features_build(&fi, ctx->mission.layout, o->x, UAVJAM_OBS_MAX);
  o->n = uavjam_features_size(ctx->mission.layout);
  o->layout_hash = ctx->layout_hash;
  if (obs) *obs = *o;
  return UAVJAM_OK;
}

static void safe_cmd(const uavjam_ctx_t *ctx, uavjam_cmd_t *cmd, int status) {
  memset(cmd, 0, sizeof *cmd);
  if (ctx && ctx->magic == UJ_CTX_MAGIC) {
    cmd->heading_unit[0] = ctx->heading_unit[0];
    cmd->heading_unit[1] = ctx->heading_unit[1];
    cmd->sched_node = ctx->obs.sched_node;
  } else {
    cmd->heading_unit[0] = 1.0f;
    cmd->sched_node = UAVJAM_NO_NODE;
  }
  cmd->heading_rad = uavjam_atan2f(cmd->heading_unit[1], cmd->heading_unit[0]);
  cmd->action = UAVJAM_ACTION_HOVER;
  cmd->flags = UAVJAM_CMD_SAFE;
  cmd->status = status;
}

static void fill_cmd_flags(const uavjam_ctx_t *ctx, uavjam_cmd_t *cmd) {
  uint32_t f = ctx->obs.flags;
  if (f & UAVJAM_OBS_ARRIVED) cmd->flags |= UAVJAM_CMD_ARRIVED;
  if (f & UAVJAM_OBS_ALL_COLLECTED) cmd->flags |= UAVJAM_CMD_ALL_COLLECTED;
  if (f & UAVJAM_OBS_JAMMER_ESTIMATED) cmd->flags |= UAVJAM_CMD_JAMMER_ESTIMATED;
}

int uavjam_act(uavjam_ctx_t *ctx, uint32_t action, uavjam_cmd_t *cmd) {
  int err;
  uavjam_cmd_t c;
  if (!cmd) return UAVJAM_EINVAL;
  if (!ctx || ctx->magic != UJ_CTX_MAGIC || ctx->n_obs == 0u) {
    safe_cmd(ctx, cmd, UAVJAM_ESTATE);
    return UAVJAM_ESTATE;
  }
  memset(&c, 0, sizeof c);
  err = uavjam_actions_decode(&ctx->actions, action, ctx->heading_unit, c.vel_mps, c.heading_unit);
  if (err != UAVJAM_OK) {
    safe_cmd(ctx, cmd, err);
    return err;
  }
  c.heading_rad = uavjam_atan2f(c.heading_unit[1], c.heading_unit[0]);
  c.action = action;
  c.sched_node = ctx->obs.sched_node;
  c.status = UAVJAM_OK;
  fill_cmd_flags(ctx, &c);
  *cmd = c;
  return UAVJAM_OK;
}

int uavjam_step(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                uavjam_cmd_t *cmd) {
  int err;
  uavjam_policy_out_t po;
  if (!cmd) return UAVJAM_EINVAL;
  err = uavjam_observe(ctx, sensor, radio, NULL);
  if (err != UAVJAM_OK) {
    safe_cmd(ctx, cmd, err);
    return err;
  }
  if (!ctx->model) {
    (void)uavjam_act(ctx, UAVJAM_ACTION_HOVER, cmd);
    cmd->flags |= UAVJAM_CMD_NO_POLICY;
    return UAVJAM_OK;
  }
  err = uavjam_policy_forward(ctx->model, ctx->obs.x, &ctx->scratch, &po, NULL);
  if (err != UAVJAM_OK) { /* cannot happen for a model accepted by init */
    safe_cmd(ctx, cmd, err);
    return err;
  }
  err = uavjam_act(ctx, po.action, cmd);
  if (err != UAVJAM_OK) return err;
  cmd->q = po.q;
  cmd->value = po.value;
  return UAVJAM_OK;
}
