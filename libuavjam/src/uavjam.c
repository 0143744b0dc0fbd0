/* The onboard loop: mission and report checks, observe, act, step (see uavjam.h). */
#include "uavjam/uavjam.h"

#include <string.h>

#define UJ_CTX_MAGIC 0x43564a55u /* "UJVC" */

#define UJ_STR2(x) #x
#define UJ_STR(x) UJ_STR2(x)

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
    case UAVJAM_EABI: return "caller compiled with other limits or version (ABI fingerprint)";
    case UAVJAM_EENVELOPE: return "mission outside the policy's operating envelope";
    case UAVJAM_EBLOB: return "policy blob malformed";
    default: return "unknown error";
  }
}

const char *uavjam_field_name(uint32_t field) {
  static const char *const names[UAVJAM_FIELD_COUNT] = {
      "none", "abi", "mission", "mission.n_nodes", "mission.node_pos_m", "mission.node_data",
      "mission.dest_m", "mission.arrival_radius_m", "mission.deadline_s", "mission.sinr_threshold",
      "mission.dt_s", "mission.vmax_mps", "mission.max_turn_rad", "mission.n_speeds/n_headings",
      "mission.radius_m", "mission.sensing_radius_m", "mission.nfz", "mission.layout", "model",
      "mission.envelope_mode", "sensor", "sensor.t_s", "sensor.pos_m", "sensor.vel_mps",
      "sensor.heading_rad", "sensor.neighbours", "sensor.jammer", "radio", "radio.n_nodes",
      "radio.rsrp_w", "radio.in_w", "radio.rx_node/rx_data", "context", "action"};
  return field < UAVJAM_FIELD_COUNT ? names[field] : "unknown field";
}

uint32_t uavjam_version(void) { return (uint32_t)UAVJAM_VERSION_NUMBER; }

const char *uavjam_version_string(void) {
  return UJ_STR(UAVJAM_VERSION_MAJOR) "." UJ_STR(UAVJAM_VERSION_MINOR) "." UJ_STR(UAVJAM_VERSION_PATCH);
}

uint32_t uavjam_abi_hash(void) { return UAVJAM_ABI_HASH; }

int uavjam_mission_default_abi(uavjam_mission_t *m, uint32_t abi_hash, size_t mission_bytes) {
  if (abi_hash != UAVJAM_ABI_HASH || mission_bytes != sizeof(uavjam_mission_t)) return UAVJAM_EABI;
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
  m->envelope_mode = UAVJAM_ENVELOPE_REFUSE;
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
/* lo <= x <= hi (NaN fails). */
static int in_range(float x, float lo, float hi) { return x >= lo && x <= hi; }

/* Refusal with its field. */
static int refuse(uint32_t *field, uint32_t f, int err) {
  if (field) *field = f;
  return err;
}

/* The mission's own fields (no model), in the order of uavjam_mission_t. */
static int check_mission_fields(const uavjam_mission_t *m, uint32_t *field) {
  uint32_t i;
  const struct {
    float v;
    uint32_t f;
  } scal[] = {{m->dest_m[0], UAVJAM_FIELD_DEST},
              {m->dest_m[1], UAVJAM_FIELD_DEST},
              {m->arrival_radius_m, UAVJAM_FIELD_ARRIVAL_RADIUS},
              {m->deadline_s, UAVJAM_FIELD_DEADLINE},
              {m->sinr_threshold, UAVJAM_FIELD_SINR_THRESHOLD},
              {m->dt_s, UAVJAM_FIELD_DT},
              {m->vmax_mps, UAVJAM_FIELD_VMAX},
              {m->max_turn_rad, UAVJAM_FIELD_MAX_TURN},
              {m->radius_m, UAVJAM_FIELD_RADIUS},
              {m->sensing_radius_m, UAVJAM_FIELD_SENSING_RADIUS}};
  for (i = 0; i < sizeof scal / sizeof scal[0]; ++i) {
    if (!uavjam_isfinitef(scal[i].v)) return refuse(field, scal[i].f, UAVJAM_ENONFINITE);
  }
  if (m->n_nodes > UAVJAM_MAX_NODES) return refuse(field, UAVJAM_FIELD_N_NODES, UAVJAM_ERANGE);
  if (m->n_nfz > UAVJAM_MAX_NFZ) return refuse(field, UAVJAM_FIELD_NFZ, UAVJAM_ERANGE);
  /* the jammer layout is built by uavjam_jammer_features_build, not from the UAV's reports */
  if (uavjam_features_size(m->layout) == 0u || m->layout == UAVJAM_LAYOUT_JAMMER) {
    return refuse(field, UAVJAM_FIELD_LAYOUT, UAVJAM_EINVAL);
  }
  if (m->envelope_mode != UAVJAM_ENVELOPE_REFUSE && m->envelope_mode != UAVJAM_ENVELOPE_REPORT) {
    return refuse(field, UAVJAM_FIELD_ENVELOPE_MODE, UAVJAM_EINVAL);
  }
  if (!pos_ok(m->dest_m)) return refuse(field, UAVJAM_FIELD_DEST, UAVJAM_EINVAL);
  if (!(m->arrival_radius_m > 0.0f) || m->arrival_radius_m > UAVJAM_MAX_ARRIVAL_RADIUS_M) {
    return refuse(field, UAVJAM_FIELD_ARRIVAL_RADIUS, UAVJAM_EINVAL);
  }
  if (!in_range(m->dt_s, UAVJAM_MIN_DT_S, UAVJAM_MAX_DT_S)) return refuse(field, UAVJAM_FIELD_DT, UAVJAM_EINVAL);
  if (!in_range(m->deadline_s, m->dt_s, UAVJAM_MAX_DEADLINE_S)) {
    return refuse(field, UAVJAM_FIELD_DEADLINE, UAVJAM_EINVAL);
  }
  if (!in_range(m->sinr_threshold, UAVJAM_MIN_SINR_THRESHOLD, UAVJAM_MAX_SINR_THRESHOLD)) {
    return refuse(field, UAVJAM_FIELD_SINR_THRESHOLD, UAVJAM_EINVAL);
  }
  if (!in_range(m->vmax_mps, UAVJAM_MIN_VMAX_MPS, UAVJAM_MAX_VMAX_MPS)) {
    return refuse(field, UAVJAM_FIELD_VMAX, UAVJAM_EINVAL);
  }
  if (!in_range(m->radius_m, 0.0f, UAVJAM_MAX_RADIUS_M)) return refuse(field, UAVJAM_FIELD_RADIUS, UAVJAM_EINVAL);
  if (!(m->sensing_radius_m > 0.0f) || m->sensing_radius_m > UAVJAM_MAX_SENSING_RADIUS_M) {
    return refuse(field, UAVJAM_FIELD_SENSING_RADIUS, UAVJAM_EINVAL);
  }
  for (i = 0; i < m->n_nodes; ++i) {
    if (!fin2(m->node_pos_m[i])) return refuse(field, UAVJAM_FIELD_NODE_POS, UAVJAM_ENONFINITE);
    if (!uavjam_isfinitef(m->node_data[i])) return refuse(field, UAVJAM_FIELD_NODE_DATA, UAVJAM_ENONFINITE);
    if (!pos_ok(m->node_pos_m[i])) return refuse(field, UAVJAM_FIELD_NODE_POS, UAVJAM_EINVAL);
    if (!in_range(m->node_data[i], 0.0f, UAVJAM_MAX_NODE_DATA)) {
      return refuse(field, UAVJAM_FIELD_NODE_DATA, UAVJAM_EINVAL);
    }
  }
  for (i = 0; i < m->n_nfz; ++i) {
    const uavjam_rect_t *r = &m->nfz[i];
    if (!fin2(r->min_m) || !fin2(r->max_m)) return refuse(field, UAVJAM_FIELD_NFZ, UAVJAM_ENONFINITE);
    if (!pos_ok(r->min_m) || !pos_ok(r->max_m) || !(r->min_m[0] < r->max_m[0]) || !(r->min_m[1] < r->max_m[1])) {
      return refuse(field, UAVJAM_FIELD_NFZ, UAVJAM_EINVAL);
    }
  }
  return UAVJAM_OK;
}

static int near_rel(float a, float b) { return absf(a - b) <= 1e-3f * absf(b); }
#define UJ_ENV_TOL_M 1e-3f
static int in_box(const float p[2], const float lo[2], const float hi[2]) {
  return p[0] >= lo[0] - UJ_ENV_TOL_M && p[0] <= hi[0] + UJ_ENV_TOL_M && p[1] >= lo[1] - UJ_ENV_TOL_M &&
         p[1] <= hi[1] + UJ_ENV_TOL_M;
}
static int rect_eq(const uavjam_rect_t *r, const float *e) {
  return absf(r->min_m[0] - e[0]) <= UJ_ENV_TOL_M && absf(r->min_m[1] - e[1]) <= UJ_ENV_TOL_M &&
         absf(r->max_m[0] - e[2]) <= UJ_ENV_TOL_M && absf(r->max_m[1] - e[3]) <= UJ_ENV_TOL_M;
}

int uavjam_envelope_check(const uavjam_model_t *model, const uavjam_mission_t *m, uint32_t *field) {
  const uavjam_envelope_t *e;
  uint32_t i, j;
  uint8_t used[UAVJAM_ENVELOPE_MAX_NFZ];
  if (field) *field = UAVJAM_FIELD_NONE;
  if (!model || !m) return refuse(field, model ? UAVJAM_FIELD_MISSION : UAVJAM_FIELD_MODEL, UAVJAM_EINVAL);
  e = model->envelope;
  if (!e) return UAVJAM_OK;
  if (m->n_nodes < e->n_nodes_min || m->n_nodes > e->n_nodes_max || m->n_nodes > UAVJAM_MAX_NODES) {
    return refuse(field, UAVJAM_FIELD_N_NODES, UAVJAM_EENVELOPE);
  }
  for (i = 0; i < m->n_nodes; ++i) {
    if (!in_box(m->node_pos_m[i], e->node_area_min_m, e->node_area_max_m)) {
      return refuse(field, UAVJAM_FIELD_NODE_POS, UAVJAM_EENVELOPE);
    }
  }
  if (!in_box(m->dest_m, e->area_min_m, e->area_max_m)) return refuse(field, UAVJAM_FIELD_DEST, UAVJAM_EENVELOPE);
  if (!near_rel(m->deadline_s, e->deadline_s)) return refuse(field, UAVJAM_FIELD_DEADLINE, UAVJAM_EENVELOPE);
  if (!near_rel(m->dt_s, e->dt_s)) return refuse(field, UAVJAM_FIELD_DT, UAVJAM_EENVELOPE);
  if (!near_rel(m->vmax_mps, e->vmax_mps)) return refuse(field, UAVJAM_FIELD_VMAX, UAVJAM_EENVELOPE);
  if (!near_rel(m->max_turn_rad, e->max_turn_rad)) return refuse(field, UAVJAM_FIELD_MAX_TURN, UAVJAM_EENVELOPE);
  if (m->n_nfz != e->n_nfz || e->n_nfz > UAVJAM_ENVELOPE_MAX_NFZ || (e->n_nfz && !e->nfz_m)) {
    return refuse(field, UAVJAM_FIELD_NFZ, UAVJAM_EENVELOPE);
  }
  memset(used, 0, sizeof used);
  for (i = 0; i < m->n_nfz; ++i) {
    for (j = 0; j < e->n_nfz; ++j) {
      if (!used[j] && rect_eq(&m->nfz[i], e->nfz_m + 4u * j)) break;
    }
    if (j == e->n_nfz) return refuse(field, UAVJAM_FIELD_NFZ, UAVJAM_EENVELOPE);
    used[j] = 1u;
  }
  return UAVJAM_OK;
}

int uavjam_mission_from_envelope(uavjam_mission_t *m, const uavjam_model_t *model) {
  const uavjam_envelope_t *e;
  uint32_t i;
  if (!m || !model || !model->envelope) return UAVJAM_EINVAL;
  e = model->envelope;
  if (e->n_nfz > UAVJAM_MAX_NFZ || (e->n_nfz && !e->nfz_m)) return UAVJAM_ERANGE;
  m->deadline_s = e->deadline_s;
  m->dt_s = e->dt_s;
  m->vmax_mps = e->vmax_mps;
  m->max_turn_rad = e->max_turn_rad;
  m->n_nfz = e->n_nfz;
  for (i = 0; i < e->n_nfz; ++i) {
    m->nfz[i].min_m[0] = e->nfz_m[4u * i];
    m->nfz[i].min_m[1] = e->nfz_m[4u * i + 1u];
    m->nfz[i].max_m[0] = e->nfz_m[4u * i + 2u];
    m->nfz[i].max_m[1] = e->nfz_m[4u * i + 3u];
  }
  return UAVJAM_OK;
}

/* Everything uavjam_init checks; on success *set is the mission's action set. */
static int check_all(const uavjam_mission_t *m, const uavjam_model_t *model, uavjam_actions_t *set,
                     uint32_t *field) {
  int err;
  if (field) *field = UAVJAM_FIELD_NONE;
  if (!m) return refuse(field, UAVJAM_FIELD_MISSION, UAVJAM_EINVAL);
  err = check_mission_fields(m, field);
  if (err != UAVJAM_OK) return err;
  err = uavjam_actions_init(set, m->vmax_mps, m->max_turn_rad, m->n_speeds, m->n_headings);
  if (err != UAVJAM_OK) {
    const int turn_bad = !(m->max_turn_rad > 0.0f) || m->max_turn_rad > UAVJAM_PI_F;
    return refuse(field, turn_bad ? UAVJAM_FIELD_MAX_TURN : UAVJAM_FIELD_ACTIONS, err);
  }
  if (model) {
    err = uavjam_model_check(model, uavjam_features_hash(m->layout), uavjam_features_size(m->layout),
                             uavjam_actions_count(set));
    if (err != UAVJAM_OK) return refuse(field, UAVJAM_FIELD_MODEL, err);
    if (m->envelope_mode == UAVJAM_ENVELOPE_REFUSE) {
      err = uavjam_envelope_check(model, m, field);
      if (err != UAVJAM_OK) return err;
    }
  }
  return UAVJAM_OK;
}

int uavjam_mission_check(const uavjam_mission_t *mission, const uavjam_model_t *model, uint32_t *field) {
  uavjam_actions_t set;
  return check_all(mission, model, &set, field);
}

int uavjam_init_abi(uavjam_ctx_t *ctx, const uavjam_mission_t *mission, const uavjam_model_t *model,
                    uint32_t abi_hash, size_t ctx_bytes) {
  int err;
  uavjam_actions_t set;
  uint32_t env_field = UAVJAM_FIELD_NONE;
  int env_err = UAVJAM_OK;
  if (abi_hash != UAVJAM_ABI_HASH || ctx_bytes != sizeof(uavjam_ctx_t)) return UAVJAM_EABI;
  if (!ctx) return UAVJAM_EINVAL;
  err = check_all(mission, model, &set, NULL);
  if (err != UAVJAM_OK) return err; /* *ctx untouched: a running mission keeps flying */
  if (model && mission->envelope_mode == UAVJAM_ENVELOPE_REPORT) env_err = uavjam_envelope_check(model, mission, &env_field);
  memset(ctx, 0, sizeof *ctx);
  ctx->mission = *mission;
  ctx->model = model;
  ctx->actions = set;
  (void)uavjam_ledger_init(&ctx->ledger, mission->node_data, mission->n_nodes);
  uavjam_track_reset(&ctx->track);
  ctx->layout_hash = uavjam_features_hash(mission->layout);
  ctx->heading_unit[0] = 1.0f;
  ctx->obs.sched_node = UAVJAM_NO_NODE;
  ctx->envelope_status = env_err;
  ctx->envelope_field = env_field;
  ctx->magic = UJ_CTX_MAGIC;
  return UAVJAM_OK;
}

/* Everything uavjam_observe reads, checked before anything is changed. */
static int check_inputs(const uavjam_ctx_t *ctx, const uavjam_sensor_t *s, const uavjam_radio_t *r,
                        uint32_t *field) {
  uint32_t i;
  int err;
  if (!uavjam_isfinitef(s->t_s)) return refuse(field, UAVJAM_FIELD_T, UAVJAM_ENONFINITE);
  if (!fin2(s->pos_m)) return refuse(field, UAVJAM_FIELD_POS, UAVJAM_ENONFINITE);
  if (!fin2(s->vel_mps)) return refuse(field, UAVJAM_FIELD_VEL, UAVJAM_ENONFINITE);
  if (!uavjam_isfinitef(s->heading_rad)) return refuse(field, UAVJAM_FIELD_HEADING, UAVJAM_ENONFINITE);
  if (!in_range(s->t_s, 0.0f, UAVJAM_MAX_T_S)) return refuse(field, UAVJAM_FIELD_T, UAVJAM_EINVAL);
  if (!pos_ok(s->pos_m)) return refuse(field, UAVJAM_FIELD_POS, UAVJAM_EINVAL);
  if (!vel_ok(s->vel_mps)) return refuse(field, UAVJAM_FIELD_VEL, UAVJAM_EINVAL);
  if (absf(s->heading_rad) > UAVJAM_MAX_ABS_HEADING_RAD) return refuse(field, UAVJAM_FIELD_HEADING, UAVJAM_EINVAL);
  if (s->n_neighbours > UAVJAM_MAX_NEIGHBOURS) return refuse(field, UAVJAM_FIELD_NEIGHBOURS, UAVJAM_ERANGE);
  for (i = 0; i < s->n_neighbours; ++i) {
    const uavjam_neighbour_t *nb = &s->neighbours[i];
    if (!fin2(nb->pos_m) || !fin2(nb->vel_mps) || !uavjam_isfinitef(nb->radius_m)) {
      return refuse(field, UAVJAM_FIELD_NEIGHBOURS, UAVJAM_ENONFINITE);
    }
    if (nb->radius_m < 0.0f || nb->radius_m > UAVJAM_MAX_ABS_POS_M || !pos_ok(nb->pos_m) ||
        !vel_ok(nb->vel_mps)) {
      return refuse(field, UAVJAM_FIELD_NEIGHBOURS, UAVJAM_EINVAL);
    }
  }
  if (s->jammer_seen) {
    if (!fin2(s->jammer_pos_m) || !fin2(s->jammer_vel_mps)) return refuse(field, UAVJAM_FIELD_JAMMER, UAVJAM_ENONFINITE);
    if (!pos_ok(s->jammer_pos_m) || !vel_ok(s->jammer_vel_mps)) return refuse(field, UAVJAM_FIELD_JAMMER, UAVJAM_EINVAL);
  }
  if (r->n_nodes != ctx->mission.n_nodes) return refuse(field, UAVJAM_FIELD_RADIO_N_NODES, UAVJAM_ERANGE);
  for (i = 0; i < r->n_nodes; ++i) {
    if (!uavjam_isfinitef(r->rsrp_w[i])) return refuse(field, UAVJAM_FIELD_RSRP, UAVJAM_ENONFINITE);
    if (!in_range(r->rsrp_w[i], 0.0f, UAVJAM_MAX_POWER_W)) return refuse(field, UAVJAM_FIELD_RSRP, UAVJAM_EINVAL);
  }
  if (!uavjam_isfinitef(r->in_w)) return refuse(field, UAVJAM_FIELD_IN, UAVJAM_ENONFINITE);
  if (!(r->in_w > 0.0f) || r->in_w > UAVJAM_MAX_POWER_W) return refuse(field, UAVJAM_FIELD_IN, UAVJAM_EINVAL);
  err = uavjam_ledger_check(&ctx->ledger, r->rx_node, r->rx_data);
  if (err != UAVJAM_OK) return refuse(field, UAVJAM_FIELD_RX, err);
  if (r->rx_data > UAVJAM_MAX_RX_DATA) return refuse(field, UAVJAM_FIELD_RX, UAVJAM_EINVAL);
  if (ctx->n_obs > 0u && s->t_s < ctx->last_t_s) return refuse(field, UAVJAM_FIELD_T, UAVJAM_ETIME);
  return UAVJAM_OK;
}

int uavjam_reports_check(const uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor,
                         const uavjam_radio_t *radio, uint32_t *field) {
  if (field) *field = UAVJAM_FIELD_NONE;
  if (!ctx || ctx->magic != UJ_CTX_MAGIC) return refuse(field, UAVJAM_FIELD_CONTEXT, UAVJAM_ESTATE);
  if (!sensor) return refuse(field, UAVJAM_FIELD_SENSOR, UAVJAM_EINVAL);
  if (!radio) return refuse(field, UAVJAM_FIELD_RADIO, UAVJAM_EINVAL);
  return check_inputs(ctx, sensor, radio, field);
}

/* Radio rule: the report's data counts if its seq is newer than the last counted one
 * (serial-number order) or it is the first report. Returns 1 if counted. */
static int count_radio(uavjam_ctx_t *ctx, const uavjam_radio_t *radio) {
  const uint32_t d = radio->seq - ctx->radio_seq;
  if (ctx->n_obs > 0u && (d == 0u || d > 0x7fffffffu)) return 0;
  (void)uavjam_ledger_apply(&ctx->ledger, radio->rx_node, radio->rx_data);
  ctx->radio_seq = radio->seq;
  return 1;
}

static int time_jump(const uavjam_ctx_t *ctx, float t_s) {
  return ctx->n_obs > 0u && t_s - ctx->last_t_s > UAVJAM_TIME_JUMP_STEPS * ctx->mission.dt_s;
}

static int arrived(const uavjam_ctx_t *ctx, const float pos_m[2]) {
  const float dx = ctx->mission.dest_m[0] - pos_m[0], dy = ctx->mission.dest_m[1] - pos_m[1];
  return dx * dx + dy * dy <= ctx->mission.arrival_radius_m * ctx->mission.arrival_radius_m;
}

/* Fold checked reports into ctx and build the observation; nothing here can fail. */
static void fold(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio) {
  uint32_t i;
  uint8_t active[UAVJAM_MAX_NODES];
  float jam_pos[UAVJAM_TAU][2];
  uint8_t jam_obs[UAVJAM_TAU];
  int n_jam;
  uavjam_feat_in_t fi;
  uavjam_obs_t *o;
  const int jump = time_jump(ctx, sensor->t_s);
  const int counted = count_radio(ctx, radio);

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
  if (arrived(ctx, sensor->pos_m)) o->flags |= UAVJAM_OBS_ARRIVED;
  if (sensor->t_s > ctx->mission.deadline_s) o->flags |= UAVJAM_OBS_LATE;
  if (ctx->track.valid && ctx->track.predicted) o->flags |= UAVJAM_OBS_JAMMER_ESTIMATED;
  if (!counted) o->flags |= UAVJAM_OBS_RADIO_REPEAT;
  if (jump) o->flags |= UAVJAM_OBS_TIME_JUMP;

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
}

int uavjam_observe(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                   uavjam_obs_t *obs) {
  int err = uavjam_reports_check(ctx, sensor, radio, NULL);
  if (err != UAVJAM_OK) return err;
  fold(ctx, sensor, radio);
  if (obs) *obs = ctx->obs;
  return UAVJAM_OK;
}

static void safe_cmd(const uavjam_ctx_t *ctx, uavjam_cmd_t *cmd, int status, uint32_t detail) {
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
  cmd->detail = detail;
}

static uint32_t cmd_flags_of(const uavjam_ctx_t *ctx, uint32_t obs_flags) {
  uint32_t c = 0u;
  if (obs_flags & UAVJAM_OBS_ARRIVED) c |= UAVJAM_CMD_ARRIVED;
  if (obs_flags & UAVJAM_OBS_ALL_COLLECTED) c |= UAVJAM_CMD_ALL_COLLECTED;
  if (obs_flags & UAVJAM_OBS_JAMMER_ESTIMATED) c |= UAVJAM_CMD_JAMMER_ESTIMATED;
  if (obs_flags & UAVJAM_OBS_RADIO_REPEAT) c |= UAVJAM_CMD_RADIO_REPEAT;
  if (obs_flags & UAVJAM_OBS_TIME_JUMP) c |= UAVJAM_CMD_TIME_JUMP;
  if (ctx->envelope_status != UAVJAM_OK) c |= UAVJAM_CMD_OUTSIDE_ENVELOPE;
  return c;
}

int uavjam_act(uavjam_ctx_t *ctx, uint32_t action, uavjam_cmd_t *cmd) {
  int err;
  uavjam_cmd_t c;
  if (!cmd) return UAVJAM_EINVAL;
  if (!ctx || ctx->magic != UJ_CTX_MAGIC || ctx->n_obs == 0u) {
    safe_cmd(ctx, cmd, UAVJAM_ESTATE, UAVJAM_FIELD_CONTEXT);
    return UAVJAM_ESTATE;
  }
  memset(&c, 0, sizeof c);
  err = uavjam_actions_decode(&ctx->actions, action, ctx->heading_unit, c.vel_mps, c.heading_unit);
  if (err != UAVJAM_OK) {
    safe_cmd(ctx, cmd, err, UAVJAM_FIELD_ACTION);
    return err;
  }
  c.heading_rad = uavjam_atan2f(c.heading_unit[1], c.heading_unit[0]);
  c.action = action;
  c.sched_node = ctx->obs.sched_node;
  c.status = UAVJAM_OK;
  c.flags = cmd_flags_of(ctx, ctx->obs.flags);
  *cmd = c;
  return UAVJAM_OK;
}

/* A step between decisions: count new radio data, return the held command. */
static void hold(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                 uavjam_cmd_t *cmd) {
  const int jump = time_jump(ctx, sensor->t_s);
  const int counted = count_radio(ctx, radio);
  uint32_t of = 0u;
  ctx->last_t_s = sensor->t_s;
  if (uavjam_ledger_n_active(&ctx->ledger) == 0u) of |= UAVJAM_OBS_ALL_COLLECTED;
  if (arrived(ctx, sensor->pos_m)) of |= UAVJAM_OBS_ARRIVED;
  if (!counted) of |= UAVJAM_OBS_RADIO_REPEAT;
  if (jump) of |= UAVJAM_OBS_TIME_JUMP;
  of |= ctx->obs.flags & UAVJAM_OBS_JAMMER_ESTIMATED;
  *cmd = ctx->held;
  cmd->flags = (ctx->held.flags & (UAVJAM_CMD_NO_POLICY)) | cmd_flags_of(ctx, of) | UAVJAM_CMD_HELD;
}

int uavjam_step(uavjam_ctx_t *ctx, const uavjam_sensor_t *sensor, const uavjam_radio_t *radio,
                uavjam_cmd_t *cmd) {
  int err;
  uint32_t field = UAVJAM_FIELD_NONE;
  uavjam_policy_out_t po;
  if (!cmd) return UAVJAM_EINVAL;
  err = uavjam_reports_check(ctx, sensor, radio, &field);
  if (err != UAVJAM_OK) {
    safe_cmd(ctx, cmd, err, field);
    return err;
  }
  if (ctx->n_decisions > 0u &&
      sensor->t_s - ctx->t_decision_s < ctx->mission.dt_s * (1.0f - UAVJAM_RATE_TOL)) {
    hold(ctx, sensor, radio, cmd);
    return UAVJAM_OK;
  }
  fold(ctx, sensor, radio);
  if (!ctx->model) {
    (void)uavjam_act(ctx, UAVJAM_ACTION_HOVER, cmd);
    cmd->flags |= UAVJAM_CMD_NO_POLICY;
  } else {
    err = uavjam_policy_forward(ctx->model, ctx->obs.x, &ctx->scratch, &po, NULL);
    if (err != UAVJAM_OK) { /* cannot happen for a model accepted by init */
      safe_cmd(ctx, cmd, err, UAVJAM_FIELD_MODEL);
      return err;
    }
    err = uavjam_act(ctx, po.action, cmd);
    if (err != UAVJAM_OK) return err;
    cmd->q = po.q;
    cmd->value = po.value;
  }
  ctx->held = *cmd;
  ctx->t_decision_s = sensor->t_s;
  ctx->n_decisions++;
  return UAVJAM_OK;
}
