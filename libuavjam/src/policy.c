/* Dueling Q-network forward pass: float32 reference and int8 fixed point (see policy.h). */
#include "uavjam/policy.h"

#include <stddef.h>

static int layer_ok_f32(const uavjam_layer_t *l) {
  return l->w_f32 != NULL && l->b_f32 != NULL && l->n_in > 0u && l->n_out > 0u;
}

/* Largest |accumulator| from the products alone: n_in * 127 * 127. */
#define Q8_PROD_MAX 16129

/* Arrays present, multipliers in [2^30, 2^31), shifts in [1, 62], and
 * |bias| + n_in * 127 * 127 < 2^31 so the int32 accumulator cannot overflow. */
static int layer_ok_q8(const uavjam_layer_t *l) {
  uint32_t o;
  int64_t room;
  if (l->w_q8 == NULL || l->b_q32 == NULL || l->mult == NULL || l->shift == NULL) return 0;
  if (l->n_in == 0u || l->n_out == 0u) return 0;
  room = (int64_t)INT32_MAX - (int64_t)l->n_in * Q8_PROD_MAX;
  for (o = 0; o < l->n_out; ++o) {
    if (l->mult[o] < (INT32_C(1) << 30)) return 0; /* also refuses negatives */
    if (l->shift[o] < 1 || l->shift[o] > 62) return 0;
    if ((int64_t)l->b_q32[o] > room || (int64_t)l->b_q32[o] < -room) return 0;
  }
  return 1;
}

static int scale_ok(float s) { return s > 0.0f && s <= 3.4e38f; /* NaN fails both */ }

static int layer_ok(uint32_t kind, const uavjam_layer_t *l) {
  return kind == UAVJAM_MODEL_Q8 ? layer_ok_q8(l) : layer_ok_f32(l);
}

static int has_value(const uavjam_model_t *m) {
  return m->kind == UAVJAM_MODEL_Q8 ? m->value.w_q8 != NULL : m->value.w_f32 != NULL;
}

int uavjam_model_check(const uavjam_model_t *model, uint32_t layout_hash, uint32_t n_inputs,
                       uint32_t n_actions) {
  uint32_t i, prev, kind;
  if (!model) return UAVJAM_EINVAL;
  if (model->magic != UAVJAM_MODEL_MAGIC || model->format_version != UAVJAM_MODEL_FORMAT_VERSION) {
    return UAVJAM_EMODEL;
  }
  kind = model->kind;
  if (kind != UAVJAM_MODEL_F32 && kind != UAVJAM_MODEL_Q8) return UAVJAM_EMODEL;
  if (model->layout_hash != layout_hash) return UAVJAM_ELAYOUT;
  if (model->n_hidden < 1u || model->n_hidden > UAVJAM_MAX_LAYERS) return UAVJAM_ESHAPE;
  if (!model->hidden) return UAVJAM_EMODEL;
  if (model->n_inputs != n_inputs || model->n_actions != n_actions) return UAVJAM_ESHAPE;
  if (kind == UAVJAM_MODEL_Q8) {
    if (model->in_scale_inv == NULL || model->in_bits != 8u) return UAVJAM_EMODEL;
    if (!scale_ok(model->adv_scale) || !scale_ok(model->value_scale)) return UAVJAM_EMODEL;
    if (n_inputs > UAVJAM_MAX_WIDTH || n_actions > UAVJAM_MAX_ACTIONS) return UAVJAM_ESHAPE;
  }
  prev = model->n_inputs;
  for (i = 0; i < model->n_hidden; ++i) {
    const uavjam_layer_t *l = &model->hidden[i];
    if (!layer_ok(kind, l)) return UAVJAM_EMODEL;
    if (l->n_in != prev || l->n_out > UAVJAM_MAX_WIDTH) return UAVJAM_ESHAPE;
    prev = l->n_out;
  }
  if (!layer_ok(kind, &model->adv)) return UAVJAM_EMODEL;
  if (model->adv.n_in != prev || model->adv.n_out != n_actions || n_actions > UAVJAM_MAX_WIDTH) {
    return UAVJAM_ESHAPE;
  }
  if (has_value(model)) {
    if (!layer_ok(kind, &model->value)) return UAVJAM_EMODEL;
    if (model->value.n_in != prev || model->value.n_out != 1u) return UAVJAM_ESHAPE;
  }
  return UAVJAM_OK;
}

uint32_t uavjam_policy_scratch_len(void) { return 2u * UAVJAM_MAX_WIDTH; }

/* y = W x + b, optionally ReLU. Row-major W; plain loops the compiler may vectorise. */
static void dense_f32(const uavjam_layer_t *l, const float *x, float *y, int relu) {
  uint32_t o, i;
  for (o = 0; o < l->n_out; ++o) {
    const float *w = l->w_f32 + (size_t)o * l->n_in;
    float acc = l->b_f32[o];
    for (i = 0; i < l->n_in; ++i) acc += w[i] * x[i];
    y[o] = (relu && acc < 0.0f) ? 0.0f : acc;
  }
}

/* ---------------------------------------------------------------- int8 path */

/* rnd(prod / 2^shift), half away from zero, computed on the magnitude so no
 * negative number is shifted. |prod| < 2^62 (int32 x [2^30, 2^31)), shift in [1, 62]. */
static int64_t shift_round(int64_t prod, int shift) {
  uint64_t mag = prod < 0 ? (uint64_t)(-prod) : (uint64_t)prod;
  uint64_t r = (mag + ((uint64_t)1 << (unsigned)(shift - 1))) >> (unsigned)shift;
  return prod < 0 ? -(int64_t)r : (int64_t)r;
}

static int64_t requant(int32_t acc, int32_t mult, int8_t shift) {
  return shift_round((int64_t)acc * (int64_t)mult, (int)shift);
}

/* q_j = rnd(x_j * inv_j) clamped to [-127, 127] (NaN -> -127): the float32 product,
 * then truncation and the exact fraction (|v| <= 127), no libm. */
static void quantise_input_q8(const float *x, const float *inv, uint32_t n, int8_t *q) {
  uint32_t i;
  for (i = 0; i < n; ++i) {
    float v = x[i] * inv[i];
    float frac;
    int32_t t;
    if (v > 127.0f) v = 127.0f;
    if (!(v >= -127.0f)) v = -127.0f;
    t = (int32_t)v;
    frac = v - (float)t;
    if (frac >= 0.5f) {
      ++t;
    } else if (frac <= -0.5f) {
      --t;
    }
    q[i] = (int8_t)t;
  }
}

/* int32 dot product of int8 vectors: a plain loop the compiler may vectorise. */
static int32_t dot_q8(const int8_t *w, const int8_t *x, uint32_t n) {
  int32_t acc = 0;
  uint32_t i;
  for (i = 0; i < n; ++i) acc += (int32_t)w[i] * (int32_t)x[i];
  return acc;
}

/* Hidden layer: int8 in, int8 out in [0, 127] (ReLU as the clamp). */
static void dense_q8_relu(const uavjam_layer_t *l, const int8_t *x, int8_t *y) {
  uint32_t o;
  for (o = 0; o < l->n_out; ++o) {
    int32_t acc = l->b_q32[o] + dot_q8(l->w_q8 + (size_t)o * l->n_in, x, l->n_in);
    int64_t r = requant(acc, l->mult[o], l->shift[o]);
    y[o] = (int8_t)(r < 0 ? 0 : (r > 127 ? 127 : r));
  }
}

/* Head: int8 in, int32 out in one common scale, saturating to +-(2^31 - 1). */
static void dense_q8_head(const uavjam_layer_t *l, const int8_t *x, int32_t *y) {
  uint32_t o;
  for (o = 0; o < l->n_out; ++o) {
    int32_t acc = l->b_q32[o] + dot_q8(l->w_q8 + (size_t)o * l->n_in, x, l->n_in);
    int64_t r = requant(acc, l->mult[o], l->shift[o]);
    if (r > (int64_t)INT32_MAX) r = INT32_MAX;
    if (r < -(int64_t)INT32_MAX) r = -(int64_t)INT32_MAX;
    y[o] = (int32_t)r;
  }
}

/* The scratch (floats) is used as bytes: int8 input, then two int8 ping-pong buffers. */
static int forward_q8(const uavjam_model_t *m, const float *x, float *scratch,
                      uavjam_policy_out_t *out, float *adv_out, int8_t *t_in, int8_t *t_hidden,
                      int32_t *t_adv, int32_t *t_value) {
  int8_t *qin = (int8_t *)(void *)scratch;
  int8_t *a = qin + UAVJAM_MAX_WIDTH;
  int8_t *b = a + UAVJAM_MAX_WIDTH;
  int8_t *t;
  const int8_t *in;
  int32_t adv[UAVJAM_MAX_ACTIONS];
  int32_t v = 0;
  int64_t sum = 0;
  uint32_t i, k, best = 0, off = 0;
  if (!m->in_scale_inv || m->n_actions > UAVJAM_MAX_ACTIONS || m->n_inputs > UAVJAM_MAX_WIDTH) {
    return UAVJAM_EMODEL;
  }
  quantise_input_q8(x, m->in_scale_inv, m->n_inputs, qin);
  if (t_in) {
    for (i = 0; i < m->n_inputs; ++i) t_in[i] = qin[i];
  }
  in = qin;
  for (k = 0; k < m->n_hidden; ++k) {
    const uavjam_layer_t *l = &m->hidden[k];
    dense_q8_relu(l, in, a);
    if (t_hidden) {
      for (i = 0; i < l->n_out; ++i) t_hidden[off + i] = a[i];
      off += l->n_out;
    }
    in = a;
    t = a;
    a = b;
    b = t;
  }
  dense_q8_head(&m->adv, in, adv);
  for (i = 0; i < m->n_actions; ++i) {
    sum += adv[i];
    if (adv[i] > adv[best]) best = i;
  }
  if (m->value.w_q8 != NULL) dense_q8_head(&m->value, in, &v);
  out->action = best;
  out->value = (float)v * m->value_scale;
  out->adv_mean = (float)sum * m->adv_scale / (float)m->n_actions;
  out->q = out->value + (float)adv[best] * m->adv_scale - out->adv_mean;
  if (adv_out) {
    for (i = 0; i < m->n_actions; ++i) adv_out[i] = (float)adv[i] * m->adv_scale;
  }
  if (t_adv) {
    for (i = 0; i < m->n_actions; ++i) t_adv[i] = adv[i];
  }
  if (t_value) *t_value = v;
  return UAVJAM_OK;
}

int uavjam_policy_trace_q8(const uavjam_model_t *model, const float *x, float *scratch,
                           uint32_t scratch_len, uavjam_policy_out_t *out, int8_t *q_in,
                           int8_t *q_hidden, int32_t *q_adv, int32_t *q_value) {
  if (!model || !x || !scratch || !out || !model->hidden) return UAVJAM_EINVAL;
  if (model->kind != UAVJAM_MODEL_Q8) return UAVJAM_EMODEL;
  if (scratch_len < uavjam_policy_scratch_len()) return UAVJAM_ESCRATCH;
  return forward_q8(model, x, scratch, out, NULL, q_in, q_hidden, q_adv, q_value);
}

int uavjam_policy_forward(const uavjam_model_t *model, const float *x, float *scratch,
                          uint32_t scratch_len, uavjam_policy_out_t *out, float *adv_out) {
  float *a, *b, *t;
  const float *in;
  uint32_t i, best;
  float sum, v;
  if (!model || !x || !scratch || !out || !model->hidden) return UAVJAM_EINVAL;
  if (model->kind != UAVJAM_MODEL_F32 && model->kind != UAVJAM_MODEL_Q8) return UAVJAM_EMODEL;
  if (scratch_len < uavjam_policy_scratch_len()) return UAVJAM_ESCRATCH;
  if (model->kind == UAVJAM_MODEL_Q8) {
    return forward_q8(model, x, scratch, out, adv_out, NULL, NULL, NULL, NULL);
  }
  a = scratch;
  b = scratch + UAVJAM_MAX_WIDTH;
  in = x;
  for (i = 0; i < model->n_hidden; ++i) {
    dense_f32(&model->hidden[i], in, a, 1);
    in = a;
    t = a;
    a = b;
    b = t;
  }
  /* `in` holds the last hidden activation; `a` is free for the advantages */
  dense_f32(&model->adv, in, a, 0);
  best = 0;
  sum = 0.0f;
  for (i = 0; i < model->n_actions; ++i) {
    sum += a[i];
    if (a[i] > a[best]) best = i;
  }
  v = 0.0f;
  if (model->value.w_f32 != NULL) dense_f32(&model->value, in, &v, 0);
  out->action = best;
  out->value = v;
  out->adv_mean = sum / (float)model->n_actions;
  out->q = v + a[best] - out->adv_mean;
  if (adv_out) {
    for (i = 0; i < model->n_actions; ++i) adv_out[i] = a[i];
  }
  return UAVJAM_OK;
}
