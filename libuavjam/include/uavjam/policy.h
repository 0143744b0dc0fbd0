/**
 * @file policy.h
 * @brief Dueling Q-network forward pass (float32 reference).
 *
 * A model is a chain of hidden fully-connected layers with ReLU (batch-norm
 * already folded into them at export), then two heads on the last hidden
 * layer: advantage A (n_actions outputs) and value V (1 output, optional).
 * Q = V + A - mean(A); the greedy action is argmax A (= argmax Q), ties to the
 * lowest index. All arrays are const and owned by the caller (usually a
 * generated header in libuavjam/policies/).
 *
 * The struct also carries the fields of the int8 path (kind
 * UAVJAM_MODEL_Q8: per-output-channel int8 weights, int32 biases, requantising
 * multiplier and shift); that path is not implemented yet and such a model is
 * refused with UAVJAM_EMODEL.
 */
#ifndef UAVJAM_POLICY_H
#define UAVJAM_POLICY_H

#include "uavjam/config.h"

#define UAVJAM_MODEL_MAGIC 0x4d4a5655u /* "UVJM" little-endian */
#define UAVJAM_MODEL_FORMAT_VERSION 1u
#define UAVJAM_MODEL_F32 1u
#define UAVJAM_MODEL_Q8 2u

/** One fully-connected layer y = W x + b, W row-major [n_out][n_in]. */
typedef struct {
  uint32_t n_in;
  uint32_t n_out;
  const float *w_f32; /**< n_out * n_in weights (float path) */
  const float *b_f32; /**< n_out biases (float path) */
  const int8_t *w_q8; /**< n_out * n_in weights (int8 path, later) */
  const int32_t *b_q32; /**< n_out biases in accumulator scale (int8 path) */
  const int32_t *mult;  /**< requantisation multiplier per output (int8 path) */
  const int8_t *shift;  /**< requantisation shift per output (int8 path) */
} uavjam_layer_t;

typedef struct {
  uint32_t magic;          /**< UAVJAM_MODEL_MAGIC */
  uint32_t format_version; /**< UAVJAM_MODEL_FORMAT_VERSION */
  uint32_t kind;           /**< UAVJAM_MODEL_F32 or UAVJAM_MODEL_Q8 */
  uint32_t layout_hash;    /**< uavjam_features_hash() of the layout it was trained on */
  uint32_t scenario_hash;  /**< hash of the scenario file it was trained on (informative) */
  uint32_t n_inputs;
  uint32_t n_actions;
  uint32_t n_hidden;              /**< hidden layers, 1..UAVJAM_MAX_LAYERS */
  const uavjam_layer_t *hidden;   /**< n_hidden layers, each followed by ReLU */
  uavjam_layer_t adv;             /**< advantage head, n_out = n_actions */
  uavjam_layer_t value;           /**< value head, n_out = 1; w_f32 NULL if absent */
  const char *name;               /**< informative */
} uavjam_model_t;

/** Result of one forward pass. */
typedef struct {
  uint32_t action;  /**< argmax of the advantage head */
  float q;          /**< Q of that action: V + A[a] - mean(A) (V = 0 if absent) */
  float value;      /**< V */
  float adv_mean;   /**< mean(A) */
} uavjam_policy_out_t;

/**
 * @brief Check a model's header and shapes.
 * @param layout_hash expected layout hash, n_inputs and n_actions expected sizes.
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL); UAVJAM_EMODEL (magic, version, kind,
 *         missing arrays); UAVJAM_ELAYOUT (hash); UAVJAM_ESHAPE (sizes do not
 *         chain, or a width exceeds UAVJAM_MAX_WIDTH, or too many layers).
 */
int uavjam_model_check(const uavjam_model_t *model, uint32_t layout_hash, uint32_t n_inputs,
                       uint32_t n_actions);

/** @brief Floats of scratch uavjam_policy_forward needs: 2 * UAVJAM_MAX_WIDTH. */
uint32_t uavjam_policy_scratch_len(void);

/**
 * @brief Run the model on x (model->n_inputs floats). The model must have
 * passed uavjam_model_check (only NULLs and the scratch size are re-checked).
 * @param adv_out if not NULL, receives the n_actions advantages.
 * @return UAVJAM_OK, UAVJAM_EINVAL, UAVJAM_EMODEL, UAVJAM_ESCRATCH.
 */
int uavjam_policy_forward(const uavjam_model_t *model, const float *x, float *scratch,
                          uint32_t scratch_len, uavjam_policy_out_t *out, float *adv_out);

#endif /* UAVJAM_POLICY_H */
