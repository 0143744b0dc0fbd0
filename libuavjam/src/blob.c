/* Policy blobs: write a compiled model, map a caller-owned blob into a model (see blob.h). */
#include "uavjam/blob.h"

#include <string.h>

#define UJ_NAME_BYTES 32u
#define UJ_SHA_BYTES 68u
#define UJ_OFF_NAME 64u
#define UJ_OFF_SHA 96u
#define UJ_OFF_ENV 164u
#define UJ_ENV_WORDS 21u
#define UJ_LAYER_WORDS 8u
/* Largest layer side a blob may declare (bounds every size computation). */
#define UJ_BLOB_MAX_SIDE 65536u

/* Length of s, or `limit` if no NUL comes before it. */
static size_t str_len(const char *s, size_t limit) {
  size_t n = 0;
  while (n < limit && s[n] != '\0') ++n;
  return n;
}

uint32_t uavjam_crc32(const void *data, size_t n) {
  const uint8_t *p = (const uint8_t *)data;
  uint32_t c = 0xffffffffu;
  size_t i;
  int k;
  for (i = 0; i < n; ++i) {
    c ^= p[i];
    for (k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

/* ------------------------------------------------------------------ writer */

/* A cursor that counts always and writes only inside the buffer. */
typedef struct {
  uint8_t *buf;
  size_t cap;
  size_t off;
} wr_t;

static void put_u32_at(wr_t *w, size_t at, uint32_t v) {
  if (w->buf && at + 4u <= w->cap) {
    w->buf[at] = (uint8_t)(v & 0xffu);
    w->buf[at + 1u] = (uint8_t)((v >> 8) & 0xffu);
    w->buf[at + 2u] = (uint8_t)((v >> 16) & 0xffu);
    w->buf[at + 3u] = (uint8_t)((v >> 24) & 0xffu);
  }
}
static uint32_t f32_bits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}
static void put_f32_at(wr_t *w, size_t at, float f) { put_u32_at(w, at, f32_bits(f)); }

/* Appends n bytes of an array (NULL: absent, returns offset 0), padded to 4 bytes. */
static uint32_t put_array(wr_t *w, const void *src, size_t n) {
  size_t at = w->off, i;
  if (!src) return 0u;
  if (w->buf && at + n <= w->cap) memcpy(w->buf + at, src, n);
  for (i = n; i % 4u != 0u; ++i) {
    if (w->buf && at + i < w->cap) w->buf[at + i] = 0u;
  }
  w->off = at + i;
  return (uint32_t)at;
}

static void put_str(wr_t *w, size_t at, const char *s, size_t slot) {
  size_t i, n = s ? str_len(s, slot) : 0u;
  for (i = 0; i < slot; ++i) {
    if (w->buf && at + i < w->cap) w->buf[at + i] = (uint8_t)(i < n ? s[i] : 0);
  }
}

static int model_has_value(const uavjam_model_t *m) {
  return m->kind == UAVJAM_MODEL_F32 ? m->value.w_f32 != NULL : m->value.w_q8 != NULL;
}

static void put_layer(wr_t *w, size_t entry, const uavjam_layer_t *l) {
  const size_t nw = (size_t)l->n_in * l->n_out, no = l->n_out;
  put_u32_at(w, entry, l->n_in);
  put_u32_at(w, entry + 4u, l->n_out);
  put_u32_at(w, entry + 8u, put_array(w, l->w_f32, nw * sizeof(float)));
  put_u32_at(w, entry + 12u, put_array(w, l->b_f32, no * sizeof(float)));
  put_u32_at(w, entry + 16u, put_array(w, l->w_q8, nw));
  put_u32_at(w, entry + 20u, put_array(w, l->b_q32, no * sizeof(int32_t)));
  put_u32_at(w, entry + 24u, put_array(w, l->mult, no * sizeof(int32_t)));
  put_u32_at(w, entry + 28u, put_array(w, l->shift, no));
}

static void put_envelope(wr_t *w, const uavjam_envelope_t *e) {
  const size_t a = UJ_OFF_ENV;
  const float f1[8] = {e->area_min_m[0], e->area_min_m[1], e->area_max_m[0], e->area_max_m[1],
                       e->node_area_min_m[0], e->node_area_min_m[1], e->node_area_max_m[0],
                       e->node_area_max_m[1]};
  const float f2[11] = {e->deadline_s, e->dt_s, e->vmax_mps, e->max_turn_rad, e->data_per_node,
                        e->altitude_m, e->node_power_w, e->noise_w, e->jammer_power_w,
                        e->sinr_threshold, e->train_sinr_threshold};
  uint32_t i;
  for (i = 0; i < 8u; ++i) put_f32_at(w, a + 4u * i, f1[i]);
  put_u32_at(w, a + 32u, e->n_nodes_min);
  put_u32_at(w, a + 36u, e->n_nodes_max);
  put_u32_at(w, a + 40u, e->n_nfz);
  put_u32_at(w, a + 44u, put_array(w, e->nfz_m, (size_t)e->n_nfz * 4u * sizeof(float)));
  for (i = 0; i < 11u; ++i) put_f32_at(w, a + 48u + 4u * i, f2[i]);
}

int uavjam_blob_write(const uavjam_model_t *model, void *buf, size_t cap_bytes, size_t *len_bytes) {
  wr_t w;
  uint32_t i, n_layers;
  size_t table;
  int err;
  const int is_int = model && model->kind != UAVJAM_MODEL_F32;
  if (!model || !len_bytes) return UAVJAM_EINVAL;
  err = uavjam_model_check(model, model->layout_hash, model->n_inputs, model->n_actions);
  if (err != UAVJAM_OK) return err;
  if ((model->name && str_len(model->name, UJ_NAME_BYTES) >= UJ_NAME_BYTES) ||
      (model->source_sha256 && str_len(model->source_sha256, UJ_SHA_BYTES) >= UJ_SHA_BYTES)) {
    return UAVJAM_EINVAL;
  }
  n_layers = model->n_hidden + 2u;
  table = UAVJAM_BLOB_HEADER_BYTES;
  w.buf = (uint8_t *)buf;
  w.cap = buf ? cap_bytes : 0u;
  w.off = table + (size_t)n_layers * UJ_LAYER_WORDS * 4u;
  if (w.buf) memset(w.buf, 0, w.off <= w.cap ? w.off : w.cap);
  put_u32_at(&w, 0u, UAVJAM_BLOB_MAGIC);
  put_u32_at(&w, 4u, UAVJAM_BLOB_VERSION);
  put_u32_at(&w, 12u, model->format_version);
  put_u32_at(&w, 16u, model->kind);
  put_u32_at(&w, 20u, model->layout_hash);
  put_u32_at(&w, 24u, model->scenario_hash);
  put_u32_at(&w, 28u, model->n_inputs);
  put_u32_at(&w, 32u, model->n_actions);
  put_u32_at(&w, 36u, model->n_hidden);
  put_u32_at(&w, 40u, is_int ? model->in_bits : 0u);
  put_f32_at(&w, 44u, model->adv_scale);
  put_f32_at(&w, 48u, model->value_scale);
  put_u32_at(&w, 52u, model_has_value(model) ? 1u : 0u);
  put_u32_at(&w, 56u, is_int ? put_array(&w, model->in_scale_inv, (size_t)model->n_inputs * sizeof(float)) : 0u);
  put_u32_at(&w, 60u, model->envelope ? 1u : 0u);
  put_str(&w, UJ_OFF_NAME, model->name, UJ_NAME_BYTES);
  put_str(&w, UJ_OFF_SHA, model->source_sha256, UJ_SHA_BYTES);
  if (model->envelope) put_envelope(&w, model->envelope);
  for (i = 0; i < model->n_hidden; ++i) put_layer(&w, table + 32u * i, &model->hidden[i]);
  put_layer(&w, table + 32u * model->n_hidden, &model->adv);
  if (model_has_value(model)) put_layer(&w, table + 32u * (model->n_hidden + 1u), &model->value);
  *len_bytes = w.off + 4u;
  if (!w.buf || w.cap < *len_bytes) return UAVJAM_ESCRATCH;
  put_u32_at(&w, 8u, (uint32_t)*len_bytes);
  put_u32_at(&w, w.off, uavjam_crc32(w.buf, w.off));
  return UAVJAM_OK;
}

/* ------------------------------------------------------------------ loader */

typedef struct {
  const uint8_t *p;
  size_t n;         /* bytes before the CRC */
  size_t next;      /* where the next present array must start (the writer's layout) */
  int bad;
} rd_t;

static uint32_t get_u32(const rd_t *r, size_t at) {
  const uint8_t *q = r->p + at;
  return (uint32_t)q[0] | ((uint32_t)q[1] << 8) | ((uint32_t)q[2] << 16) | ((uint32_t)q[3] << 24);
}
static float get_f32(const rd_t *r, size_t at) {
  const uint32_t u = get_u32(r, at);
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

/* Pointer to `count` elements of `size` bytes at the offset stored at `at` (0: NULL). The
 * arrays must follow each other in the writer's order, each padded to 4 bytes, so no array
 * overlaps the header, the table or another array, and all lie before the CRC. */
static const void *get_array(rd_t *r, size_t at, uint64_t count, uint32_t size) {
  const uint32_t off = get_u32(r, at);
  const uint64_t bytes = count * size;
  if (off == 0u) return NULL;
  if ((size_t)off != r->next || bytes > (uint64_t)(r->n - r->next)) {
    r->bad = 1;
    return NULL;
  }
  r->next += (size_t)((bytes + 3u) / 4u * 4u);
  if (r->next > r->n) r->bad = 1;
  return r->p + off;
}

static int str_ok(const rd_t *r, size_t at, size_t slot) {
  size_t i;
  for (i = 0; i < slot; ++i) {
    if (r->p[at + i] == 0u) return 1;
  }
  return 0;
}

static void get_layer(rd_t *r, size_t entry, uavjam_layer_t *l, int required) {
  memset(l, 0, sizeof *l);
  l->n_in = get_u32(r, entry);
  l->n_out = get_u32(r, entry + 4u);
  if (l->n_in > UJ_BLOB_MAX_SIDE || l->n_out > UJ_BLOB_MAX_SIDE || (required && (l->n_in == 0u || l->n_out == 0u))) {
    r->bad = 1;
    return;
  }
  {
    const uint64_t nw = (uint64_t)l->n_in * l->n_out, no = l->n_out;
    l->w_f32 = (const float *)get_array(r, entry + 8u, nw, 4u);
    l->b_f32 = (const float *)get_array(r, entry + 12u, no, 4u);
    l->w_q8 = (const int8_t *)get_array(r, entry + 16u, nw, 1u);
    l->b_q32 = (const int32_t *)get_array(r, entry + 20u, no, 4u);
    l->mult = (const int32_t *)get_array(r, entry + 24u, no, 4u);
    l->shift = (const int8_t *)get_array(r, entry + 28u, no, 1u);
  }
}

static void get_envelope(rd_t *r, uavjam_envelope_t *e) {
  const size_t a = UJ_OFF_ENV;
  memset(e, 0, sizeof *e);
  e->area_min_m[0] = get_f32(r, a);
  e->area_min_m[1] = get_f32(r, a + 4u);
  e->area_max_m[0] = get_f32(r, a + 8u);
  e->area_max_m[1] = get_f32(r, a + 12u);
  e->node_area_min_m[0] = get_f32(r, a + 16u);
  e->node_area_min_m[1] = get_f32(r, a + 20u);
  e->node_area_max_m[0] = get_f32(r, a + 24u);
  e->node_area_max_m[1] = get_f32(r, a + 28u);
  e->n_nodes_min = get_u32(r, a + 32u);
  e->n_nodes_max = get_u32(r, a + 36u);
  e->n_nfz = get_u32(r, a + 40u);
  if (e->n_nfz > UAVJAM_ENVELOPE_MAX_NFZ) {
    r->bad = 1;
    return;
  }
  e->nfz_m = (const float *)get_array(r, a + 44u, (uint64_t)e->n_nfz * 4u, 4u);
  if (e->n_nfz > 0u && !e->nfz_m) r->bad = 1;
  e->deadline_s = get_f32(r, a + 48u);
  e->dt_s = get_f32(r, a + 52u);
  e->vmax_mps = get_f32(r, a + 56u);
  e->max_turn_rad = get_f32(r, a + 60u);
  e->data_per_node = get_f32(r, a + 64u);
  e->altitude_m = get_f32(r, a + 68u);
  e->node_power_w = get_f32(r, a + 72u);
  e->noise_w = get_f32(r, a + 76u);
  e->jammer_power_w = get_f32(r, a + 80u);
  e->sinr_threshold = get_f32(r, a + 84u);
  e->train_sinr_threshold = get_f32(r, a + 88u);
}

int uavjam_blob_load(uavjam_model_t *model, const void *buf, size_t len_bytes) {
  rd_t r;
  uavjam_model_t m;
  uint32_t total, i, n_hidden, has_value, has_env;
  size_t table_end;
  int err;
  if (!model || !buf) return UAVJAM_EINVAL;
  r.p = (const uint8_t *)buf;
  r.bad = 0;
  if (((uintptr_t)buf & 3u) != 0u || len_bytes < (size_t)UAVJAM_BLOB_HEADER_BYTES + 4u) return UAVJAM_EBLOB;
  r.n = len_bytes;
  if (get_u32(&r, 0u) != UAVJAM_BLOB_MAGIC || get_u32(&r, 4u) != UAVJAM_BLOB_VERSION) return UAVJAM_EBLOB;
  total = get_u32(&r, 8u);
  if ((size_t)total > len_bytes || total < UAVJAM_BLOB_HEADER_BYTES + 4u || total % 4u != 0u) return UAVJAM_EBLOB;
  r.n = (size_t)total - 4u;
  if (uavjam_crc32(r.p, r.n) != get_u32(&r, r.n)) return UAVJAM_EBLOB;
  if (get_u32(&r, 12u) != UAVJAM_MODEL_FORMAT_VERSION) return UAVJAM_EBLOB;
  n_hidden = get_u32(&r, 36u);
  if (n_hidden < 1u || n_hidden > UAVJAM_MAX_LAYERS) return UAVJAM_EBLOB;
  table_end = (size_t)UAVJAM_BLOB_HEADER_BYTES + (size_t)(n_hidden + 2u) * UJ_LAYER_WORDS * 4u;
  if (table_end > r.n) return UAVJAM_EBLOB;
  r.next = table_end;
  has_value = get_u32(&r, 52u);
  has_env = get_u32(&r, 60u);
  if (has_value > 1u || has_env > 1u) return UAVJAM_EBLOB;
  if (!str_ok(&r, UJ_OFF_NAME, UJ_NAME_BYTES) || !str_ok(&r, UJ_OFF_SHA, UJ_SHA_BYTES)) return UAVJAM_EBLOB;

  memset(&m, 0, sizeof m);
  m.magic = UAVJAM_MODEL_MAGIC;
  m.format_version = UAVJAM_MODEL_FORMAT_VERSION;
  m.kind = get_u32(&r, 16u);
  m.layout_hash = get_u32(&r, 20u);
  m.scenario_hash = get_u32(&r, 24u);
  m.n_inputs = get_u32(&r, 28u);
  m.n_actions = get_u32(&r, 32u);
  m.n_hidden = n_hidden;
  m.in_bits = get_u32(&r, 40u);
  m.adv_scale = get_f32(&r, 44u);
  m.value_scale = get_f32(&r, 48u);
  if (m.n_inputs > UJ_BLOB_MAX_SIDE) return UAVJAM_EBLOB;
  m.in_scale_inv = (const float *)get_array(&r, 56u, m.n_inputs, 4u);
  m.name = (const char *)(r.p + UJ_OFF_NAME);
  m.source_sha256 = (const char *)(r.p + UJ_OFF_SHA);
  if (has_env) get_envelope(&r, &m.blob_envelope);
  for (i = 0; i < n_hidden; ++i) get_layer(&r, (size_t)UAVJAM_BLOB_HEADER_BYTES + 32u * i, &m.blob_hidden[i], 1);
  get_layer(&r, (size_t)UAVJAM_BLOB_HEADER_BYTES + 32u * n_hidden, &m.adv, 1);
  if (has_value) get_layer(&r, (size_t)UAVJAM_BLOB_HEADER_BYTES + 32u * (n_hidden + 1u), &m.value, 1);
  if (r.bad || r.next != r.n) return UAVJAM_EBLOB; /* every byte before the CRC accounted for */
  if (has_value && (m.kind == UAVJAM_MODEL_F32 ? !m.value.w_f32 : !m.value.w_q8)) return UAVJAM_EBLOB;
  m.hidden = m.blob_hidden;
  m.envelope = has_env ? &m.blob_envelope : NULL;
  err = uavjam_model_check(&m, m.layout_hash, m.n_inputs, m.n_actions);
  if (err != UAVJAM_OK) return err;
  if (m.kind != UAVJAM_MODEL_F32 && !m.in_scale_inv) return UAVJAM_EBLOB;
  *model = m;
  model->hidden = model->blob_hidden;
  model->envelope = has_env ? &model->blob_envelope : NULL;
  return UAVJAM_OK;
}
