/* Dueling Q-network forward pass, float32 reference (see policy.h). */
#include "uavjam/policy.h"

#include <stddef.h>

static int layer_ok_f32(const uavjam_layer_t *l) {
  return l->w_f32 != NULL && l->b_f32 != NULL && l->n_in > 0u && l->n_out > 0u;
}

int uavjam_model_check(const uavjam_model_t *model, uint32_t layout_hash, uint32_t n_inputs,
                       uint32_t n_actions) {
  uint32_t i, prev;
  if (!model) return UAVJAM_EINVAL;
  if (model->magic != UAVJAM_MODEL_MAGIC || model->format_version != UAVJAM_MODEL_FORMAT_VERSION) {
    return UAVJAM_EMODEL;
  }
  if (model->kind != UAVJAM_MODEL_F32) return UAVJAM_EMODEL; /* int8 path: later */
  if (model->layout_hash != layout_hash) return UAVJAM_ELAYOUT;
  if (model->n_hidden < 1u || model->n_hidden > UAVJAM_MAX_LAYERS) return UAVJAM_ESHAPE;
  if (!model->hidden) return UAVJAM_EMODEL;
  if (model->n_inputs != n_inputs || model->n_actions != n_actions) return UAVJAM_ESHAPE;
  prev = model->n_inputs;
  for (i = 0; i < model->n_hidden; ++i) {
    const uavjam_layer_t *l = &model->hidden[i];
    if (!layer_ok_f32(l)) return UAVJAM_EMODEL;
    if (l->n_in != prev || l->n_out > UAVJAM_MAX_WIDTH) return UAVJAM_ESHAPE;
    prev = l->n_out;
  }
  if (!layer_ok_f32(&model->adv)) return UAVJAM_EMODEL;
  if (model->adv.n_in != prev || model->adv.n_out != n_actions || n_actions > UAVJAM_MAX_WIDTH) {
    return UAVJAM_ESHAPE;
  }
  if (model->value.w_f32 != NULL) {
    if (!layer_ok_f32(&model->value)) return UAVJAM_EMODEL;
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

int uavjam_policy_forward(const uavjam_model_t *model, const float *x, float *scratch,
                          uint32_t scratch_len, uavjam_policy_out_t *out, float *adv_out) {
  float *a, *b, *t;
  const float *in;
  uint32_t i, best;
  float sum, v;
  if (!model || !x || !scratch || !out || !model->hidden) return UAVJAM_EINVAL;
  if (model->kind != UAVJAM_MODEL_F32) return UAVJAM_EMODEL;
  if (scratch_len < uavjam_policy_scratch_len()) return UAVJAM_ESCRATCH;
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
