/* Dueling Q-network forward pass: float32 reference and integer fixed point (see policy.h). */
#include "uavjam/policy.h"

#include <stddef.h>

/* The int path's dot products: portable C99 by default (GCC vectorises it to SSE2 pmaddwd on
 * the x86-64 baseline); a library built for AVX2 (e.g. -march=x86-64-v3) uses an AVX2 kernel
 * instead, and one built for an Arm core with the DSP extension (__ARM_FEATURE_DSP: Cortex-M4,
 * M7, M33) a kernel on its dual 16-bit multiply-accumulate (SMLAD, ACLE intrinsics), unless
 * UAVJAM_NO_SIMD is defined. All compute the same exact integers: the results are
 * bit-identical (tests/c/test_policy_q16.c runs in the x86 builds, tests/m4/ on the M4 in
 * QEMU, make test). */
#if defined(__AVX2__) && !defined(UAVJAM_NO_SIMD)
#define UAVJAM_DOT_AVX2 1
#include <immintrin.h>
#else
#define UAVJAM_DOT_AVX2 0
#endif
#if defined(__ARM_FEATURE_DSP) && !defined(UAVJAM_NO_SIMD) && !UAVJAM_DOT_AVX2
#define UAVJAM_DOT_DSP 1
#include <arm_acle.h>
#include <string.h>
#else
#define UAVJAM_DOT_DSP 0
#endif

static int layer_ok_f32(const uavjam_layer_t *l) {
  return l->w_f32 != NULL && l->b_f32 != NULL && l->n_in > 0u && l->n_out > 0u;
}

static int is_int_kind(uint32_t kind) { return kind == UAVJAM_MODEL_Q8 || kind == UAVJAM_MODEL_Q16; }

/* Largest activation magnitude of an integer kind. */
static int32_t act_max(uint32_t kind) { return kind == UAVJAM_MODEL_Q16 ? 32767 : 127; }

/* Arrays present, multipliers in [2^30, 2^31), shifts in [1, 62], and for every row
 * |bias| + sum_i |w_i| * QA <= 2^31 - 1, so no partial sum of the int32 accumulator can
 * overflow whatever the (clamped) inputs. */
static int layer_ok_q(const uavjam_layer_t *l, int32_t qa) {
  uint32_t o, i;
  if (l->w_q8 == NULL || l->b_q32 == NULL || l->mult == NULL || l->shift == NULL) return 0;
  if (l->n_in == 0u || l->n_out == 0u) return 0;
  for (o = 0; o < l->n_out; ++o) {
    const int8_t *w = l->w_q8 + (size_t)o * l->n_in;
    int64_t b = l->b_q32[o];
    int64_t bound = b < 0 ? -b : b;
    if (l->mult[o] < (INT32_C(1) << 30)) return 0; /* also refuses negatives */
    if (l->shift[o] < 1 || l->shift[o] > 62) return 0;
    for (i = 0; i < l->n_in; ++i) bound += (int64_t)(w[i] < 0 ? -w[i] : w[i]) * qa;
    if (bound > (int64_t)INT32_MAX) return 0;
  }
  return 1;
}

static int scale_ok(float s) { return s > 0.0f && s <= 3.4e38f; /* NaN fails both */ }

static int layer_ok(uint32_t kind, const uavjam_layer_t *l) {
  return is_int_kind(kind) ? layer_ok_q(l, act_max(kind)) : layer_ok_f32(l);
}

/* Finite values, non-empty areas and node range, at most UAVJAM_ENVELOPE_MAX_NFZ zones, each
 * with min < max (NaN fails every comparison). */
static int finite_f(float x) { return x == x && x <= 3.4028235e38f && x >= -3.4028235e38f; }

static int envelope_ok(const uavjam_envelope_t *e) {
  const float v[] = {e->area_min_m[0], e->area_min_m[1], e->area_max_m[0], e->area_max_m[1],
                     e->node_area_min_m[0], e->node_area_min_m[1], e->node_area_max_m[0],
                     e->node_area_max_m[1], e->deadline_s, e->dt_s, e->vmax_mps, e->max_turn_rad,
                     e->data_per_node, e->altitude_m, e->node_power_w, e->noise_w, e->jammer_power_w,
                     e->sinr_threshold, e->train_sinr_threshold};
  uint32_t i;
  for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
    if (!finite_f(v[i])) return 0;
  }
  if (!(e->area_min_m[0] < e->area_max_m[0]) || !(e->area_min_m[1] < e->area_max_m[1]) ||
      !(e->node_area_min_m[0] <= e->node_area_max_m[0]) || !(e->node_area_min_m[1] <= e->node_area_max_m[1]) ||
      e->n_nodes_min > e->n_nodes_max || e->n_nfz > UAVJAM_ENVELOPE_MAX_NFZ || (e->n_nfz > 0u && !e->nfz_m)) {
    return 0;
  }
  for (i = 0; i < e->n_nfz; ++i) {
    const float *z = e->nfz_m + 4u * i;
    if (!finite_f(z[0]) || !finite_f(z[1]) || !finite_f(z[2]) || !finite_f(z[3]) || !(z[0] < z[2]) ||
        !(z[1] < z[3])) {
      return 0;
    }
  }
  return 1;
}

static int has_value(const uavjam_model_t *m) {
  return is_int_kind(m->kind) ? m->value.w_q8 != NULL : m->value.w_f32 != NULL;
}

int uavjam_model_check(const uavjam_model_t *model, uint32_t layout_hash, uint32_t n_inputs,
                       uint32_t n_actions) {
  uint32_t i, prev, kind;
  if (!model) return UAVJAM_EINVAL;
  if (model->magic != UAVJAM_MODEL_MAGIC || model->format_version != UAVJAM_MODEL_FORMAT_VERSION) {
    return UAVJAM_EMODEL;
  }
  kind = model->kind;
  if (kind != UAVJAM_MODEL_F32 && !is_int_kind(kind)) return UAVJAM_EMODEL;
  if (model->envelope && !envelope_ok(model->envelope)) return UAVJAM_EMODEL;
  if (model->layout_hash != layout_hash) return UAVJAM_ELAYOUT;
  if (model->n_hidden < 1u || model->n_hidden > UAVJAM_MAX_LAYERS) return UAVJAM_ESHAPE;
  if (!model->hidden) return UAVJAM_EMODEL;
  if (model->n_inputs != n_inputs || model->n_actions != n_actions) return UAVJAM_ESHAPE;
  if (is_int_kind(kind)) {
    if (model->in_scale_inv == NULL || model->in_bits != (kind == UAVJAM_MODEL_Q16 ? 16u : 8u)) {
      return UAVJAM_EMODEL;
    }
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

uint32_t uavjam_policy_scratch_bytes(void) { return (uint32_t)sizeof(uavjam_policy_scratch_t); }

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

/* ---------------------------------------------------------------- integer paths */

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

/* q_j = rnd(x_j * inv_j) clamped to [-qa, qa] (NaN -> -qa): the float32 product,
 * then truncation and the exact fraction (|v| <= 32767 < 2^23), no libm. */
static void quantise_input(const float *x, const float *inv, uint32_t n, int32_t qa, int16_t *q) {
  const float hi = (float)qa;
  uint32_t i;
  for (i = 0; i < n; ++i) {
    float v = x[i] * inv[i];
    float frac;
    int32_t t;
    if (v > hi) v = hi;
    if (!(v >= -hi)) v = -hi;
    t = (int32_t)v;
    frac = v - (float)t;
    if (frac >= 0.5f) {
      ++t;
    } else if (frac <= -0.5f) {
      --t;
    }
    q[i] = (int16_t)t;
  }
}

/* Activations are consumed in blocks of UAVJAM_QBLK. A layer whose n_in is not a
 * multiple of it may read its activation buffer up to the next multiple (qpad), which
 * forward_q zero-fills when that still fits in the UAVJAM_MAX_WIDTH buffer: the extra
 * products are then w * 0 = 0. The weights that go with them are the first ones of the
 * next row(s) of the same array (rows are packed with stride n_in, the format is
 * unchanged), so this is done only when the read stays inside the layer's weight
 * array; otherwise (the last row(s)) the exact scalar tail. */
#define UAVJAM_QBLK 16u

static uint32_t qpad(uint32_t n) {
  uint32_t p = (n + (UAVJAM_QBLK - 1u)) / UAVJAM_QBLK * UAVJAM_QBLK;
  return p <= UAVJAM_MAX_WIDTH ? p : n;
}

/* Rows per pass over the activations (dotr_blk has that many accumulators): 8 for the
 * portable and AVX2 kernels, 4 for the Arm DSP one (13 usable core registers: 4
 * accumulators, 4 row pointers, the activation pointer and its end, 2 activation words and a
 * weight word; 8 rows spill). */
#if UAVJAM_DOT_DSP
#define UAVJAM_QROWS 4u
#else
#define UAVJAM_QROWS 8u
#endif

/* Offset binary: u = w + 128 in [0, 255] (the byte with its top bit flipped), so the
 * widening to 16 bits is a zero extension, cheaper than a sign extension without
 * SSSE3/SSE4.1. sum_i w_i x_i = sum_i u_i x_i - 128 sum_i x_i, the second term shared by
 * every row of the layer. |u_i x_i| < 2^23; the sums are taken mod 2^32 (uint32_t, no
 * overflow whatever n_in), and the true accumulator fits in int32 (uavjam_model_check),
 * so reducing it mod 2^32 gives it back exactly. */
#define UAVJAM_U8(p) ((int32_t)(uint8_t)((uint8_t)(p)[i] ^ 0x80u))


/* acc[r] = b[r] + sum_{i < 16 nb} w[r s + i] x[i] for the UAVJAM_QROWS rows w, w + s,
 * ..., with c = 128 sum_{i < 16 nb} x[i] mod 2^32: one pass over x, the rows' reductions
 * vectorised together in one loop (zero extension, multiply-add pairs). */
#if !UAVJAM_DOT_AVX2 && !UAVJAM_DOT_DSP
/* The int32 whose value is u mod 2^32 (no implementation-defined conversion). */
static int32_t u32_to_s32(uint32_t u) { return u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)~u - 1; }

static void dotr_blk(const int8_t *w, size_t s, const int16_t *x, uint32_t nb, const int32_t *b, uint32_t c,
                     int32_t *acc) {
  uint32_t a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, a6 = 0, a7 = 0;
  uint32_t i, n = nb * UAVJAM_QBLK;
  const int8_t *w1 = w + s, *w2 = w1 + s, *w3 = w2 + s, *w4 = w3 + s, *w5 = w4 + s, *w6 = w5 + s,
               *w7 = w6 + s;
  for (i = 0; i < n; ++i) {
    int32_t xi = x[i];
    a0 += (uint32_t)(UAVJAM_U8(w) * xi);
    a1 += (uint32_t)(UAVJAM_U8(w1) * xi);
    a2 += (uint32_t)(UAVJAM_U8(w2) * xi);
    a3 += (uint32_t)(UAVJAM_U8(w3) * xi);
    a4 += (uint32_t)(UAVJAM_U8(w4) * xi);
    a5 += (uint32_t)(UAVJAM_U8(w5) * xi);
    a6 += (uint32_t)(UAVJAM_U8(w6) * xi);
    a7 += (uint32_t)(UAVJAM_U8(w7) * xi);
  }
  acc[0] = u32_to_s32((uint32_t)b[0] - c + a0);
  acc[1] = u32_to_s32((uint32_t)b[1] - c + a1);
  acc[2] = u32_to_s32((uint32_t)b[2] - c + a2);
  acc[3] = u32_to_s32((uint32_t)b[3] - c + a3);
  acc[4] = u32_to_s32((uint32_t)b[4] - c + a4);
  acc[5] = u32_to_s32((uint32_t)b[5] - c + a5);
  acc[6] = u32_to_s32((uint32_t)b[6] - c + a6);
  acc[7] = u32_to_s32((uint32_t)b[7] - c + a7);
}
#endif

#if UAVJAM_DOT_AVX2
/* Sum of the 8 int32 lanes. Every lane holds a partial sum of one row's products, bounded
 * by the row's |b| + sum |w| QA <= 2^31 - 1 (uavjam_model_check), so the adds are exact. */
static int32_t hsum_avx2(__m256i v) {
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
  return _mm_cvtsi128_si32(s);
}

/* AVX2 kernel with dotr_blk's contract (c, the offset-binary term, is not needed), as two passes of
 * four rows (fewer live registers: 10% faster than one pass of eight, measured): per
 * UAVJAM_QBLK = 16 inputs and row, one sign extension of 16 int8 weights to int16
 * (vpmovsxbw), one multiply-add of pairs into 8 int32 lanes (vpmaddwd), one add. */
#define UAVJAM_MADD16(a, p) \
  a = _mm256_add_epi32(a, _mm256_madd_epi16(_mm256_cvtepi8_epi16(_mm_loadu_si128((const __m128i *)(const void *)((p) + i))), xv))
/* Four rows per pass over x (few enough live pointers and accumulators for the registers). */
static void dot4_avx2(const int8_t *w, size_t s, const int16_t *x, uint32_t n, const int32_t *b, int32_t *acc) {
  __m256i a0 = _mm256_setzero_si256(), a1 = _mm256_setzero_si256(), a2 = _mm256_setzero_si256(),
          a3 = _mm256_setzero_si256();
  const int8_t *w1 = w + s, *w2 = w1 + s, *w3 = w2 + s;
  uint32_t i;
  for (i = 0; i < n; i += UAVJAM_QBLK) {
    const __m256i xv = _mm256_loadu_si256((const __m256i *)(const void *)(x + i));
    UAVJAM_MADD16(a0, w);
    UAVJAM_MADD16(a1, w1);
    UAVJAM_MADD16(a2, w2);
    UAVJAM_MADD16(a3, w3);
  }
  acc[0] = b[0] + hsum_avx2(a0);
  acc[1] = b[1] + hsum_avx2(a1);
  acc[2] = b[2] + hsum_avx2(a2);
  acc[3] = b[3] + hsum_avx2(a3);
}

static void dotr_blk(const int8_t *w, size_t s, const int16_t *x, uint32_t nb, const int32_t *b, uint32_t c,
                     int32_t *acc) {
  (void)c;
  dot4_avx2(w, s, x, nb * UAVJAM_QBLK, b, acc);
  dot4_avx2(w + 4u * s, s, x, nb * UAVJAM_QBLK, b + 4, acc + 4);
}
#endif

#if UAVJAM_DOT_DSP
/* Arm DSP kernel with dotr_blk's contract for 4 rows (c is not needed), reading the
 * activations in the order of permute_x below: per 4 inputs and row one word of 4 int8
 * weights [w0 w1 w2 w3], SXTB16 of it ([w0, w2] as two int16) and of it rotated by 8
 * ([w1, w3]), and two SMLAD against the activation words [x0, x2] and [x1, x3]. The
 * accumulators start at the bias; every partial sum is bounded by the row's
 * |b| + sum |w| QA <= 2^31 - 1 (uavjam_model_check), so the sums are exact. */
static int32_t ld32(const void *p) {
  int32_t v;
  memcpy(&v, p, sizeof v); /* one LDR (the M4 allows unaligned word loads) */
  return v;
}

/* [w1, w3] of a word [w0 w1 w2 w3]: SXTB16 of the word rotated by 8 bits. The instruction
 * rotates its operand itself; GCC 12 does not fold the rotation into it (one more
 * instruction per weight word), so with GCC the one-instruction form is written out. */
static int32_t odd_bytes(int32_t v) {
#if defined(__GNUC__) && !defined(__clang__)
  int32_t r;
  __asm__("sxtb16 %0, %1, ror #8" : "=r"(r) : "r"(v));
  return r;
#else
  const uint32_t u = (uint32_t)v;
  return __sxtb16((int32_t)((u >> 8) | (u << 24)));
#endif
}

#define UAVJAM_DSP4(a, p, k)                                        \
  do {                                                              \
    const int32_t wv_ = ld32((p) + (k));                            \
    a = __smlad(__sxtb16(wv_), x02_, a);                            \
    a = __smlad(odd_bytes(wv_), x13_, a);                           \
  } while (0)

#define UAVJAM_DSP16(k)                                             \
  do {                                                              \
    const int32_t x02_ = ld32(x + (k)), x13_ = ld32(x + (k) + 2);   \
    UAVJAM_DSP4(a0, w, k);                                          \
    UAVJAM_DSP4(a1, w + s, k);                                      \
    UAVJAM_DSP4(a2, w2, k);                                         \
    UAVJAM_DSP4(a3, w2 + s, k);                                     \
  } while (0)

/* Not inlined, and with GCC not scheduled before register allocation: so the loop keeps its
 * 4 accumulators, 2 row pointers, the stride, the activation pointer and two activation words
 * in registers (inlined into dense_q, or with the early loads GCC's first scheduling pass
 * makes, it spills: 41 stack accesses in the loop instead of 3 at -O2, measured). */
#if defined(__GNUC__) && !defined(__clang__)
#define UAVJAM_DSP_ATTR __attribute__((noinline, optimize("no-schedule-insns")))
#else
#define UAVJAM_DSP_ATTR __attribute__((noinline))
#endif
UAVJAM_DSP_ATTR static void dotr_blk(const int8_t *w, size_t s, const int16_t *x, uint32_t nb,
                                               const int32_t *b, uint32_t c, int32_t *acc) {
  int32_t a0 = b[0], a1 = b[1], a2 = b[2], a3 = b[3];
  const int8_t *w2 = w + 2u * s;
  const int16_t *const end = x + (size_t)nb * UAVJAM_QBLK;
  (void)c;
  while (x < end) { /* 4 inputs per step, written out (GCC -O2 does not unroll) */
    UAVJAM_DSP16(0);
    UAVJAM_DSP16(4);
    UAVJAM_DSP16(8);
    UAVJAM_DSP16(12);
    x += UAVJAM_QBLK;
    w += UAVJAM_QBLK;
    w2 += UAVJAM_QBLK;
  }
  acc[0] = a0;
  acc[1] = a1;
  acc[2] = a2;
  acc[3] = a3;
}
#endif

/* The activations as the kernel reads them, into xp (n a multiple of 4): for the DSP kernel
 * each group of four x0 x1 x2 x3 becomes x0 x2 x1 x3 (so that one word holds [x0, x2], the
 * next [x1, x3]); the other kernels read x itself. */
static const int16_t *permute_x(const int16_t *x, uint32_t n, int16_t *xp) {
#if UAVJAM_DOT_DSP
  uint32_t i;
  for (i = 0; i < n; i += 4u) {
    const int16_t x1 = x[i + 1u];
    xp[i] = x[i];
    xp[i + 1u] = x[i + 2u];
    xp[i + 2u] = x1;
    xp[i + 3u] = x[i + 3u];
  }
  return xp;
#else
  (void)n;
  (void)xp;
  return x;
#endif
}

/* One row, nb blocks, and the scalar tail [from, n): plain int32 partial sums of a row,
 * bounded by uavjam_model_check in any order of summation. */
static int32_t dot1_blk(const int8_t *w, const int16_t *x, uint32_t nb) {
  int32_t a = 0;
  uint32_t i, n = nb * UAVJAM_QBLK;
  for (i = 0; i < n; ++i) a += (int32_t)w[i] * (int32_t)x[i];
  return a;
}

static int32_t dot_tail(const int8_t *w, const int16_t *x, uint32_t from, uint32_t n) {
  int32_t a = 0;
  uint32_t i;
  for (i = from; i < n; ++i) a += (int32_t)w[i] * (int32_t)x[i];
  return a;
}

/* sum_i x[i] mod 2^32 for i < n (x int16, zero-padded). */
static uint32_t sum_x(const int16_t *x, uint32_t n) {
  uint32_t a = 0, i;
  for (i = 0; i < n; ++i) {
    const int32_t v = x[i];
    a += (uint32_t)v;
  }
  return a;
}

/* Requantised hidden output in [0, qa] (ReLU as the clamp). mult > 0, so acc <= 0
 * gives rnd(acc * mult / 2^shift) <= 0, clamped to 0; for acc > 0 the product is its
 * own magnitude, and floor((p + 2^(s-1)) / 2^s) = floor((floor(p / 2^(s-1)) + 1) / 2). */
static int16_t requant_relu(int32_t acc, int32_t mult, int8_t shift, int32_t qa) {
  uint64_t p, m;
  if (acc <= 0) return 0;
  p = (uint64_t)(uint32_t)acc * (uint64_t)(uint32_t)mult;
  m = ((p >> (unsigned)(shift - 1)) + 1u) >> 1;
  return (int16_t)(m > (uint64_t)qa ? qa : (int32_t)m);
}

/* Head output: int32 in one common scale, saturating to +-(2^31 - 1). */
static int32_t requant_head(int32_t acc, int32_t mult, int8_t shift) {
  int64_t r = requant(acc, mult, shift);
  if (r > (int64_t)INT32_MAX) r = INT32_MAX;
  if (r < -(int64_t)INT32_MAX) r = -(int64_t)INT32_MAX;
  return (int32_t)r;
}

/* One layer: acc = b + W x per row, UAVJAM_QROWS rows per pass over x, then the
 * requantisation: hidden (y16 != NULL, ReLU to [0, qa]) or head (y32). x must be
 * readable and zero from n_in up to qpad(n_in); xp is permute_x(x, qpad(n_in)), what
 * the multi-row kernel reads (the one-row and tail loops read x). A group's padded
 * blocks read the first weights of the next row(s), so only when that read of its last
 * row stays inside the layer's weight array; otherwise the exact scalar tail. */
static void dense_q(const uavjam_layer_t *l, const int16_t *x, const int16_t *xp, int32_t qa, int16_t *y16,
                    int32_t *y32) {
  const uint32_t n_in = l->n_in, n_out = l->n_out, np = qpad(n_in);
  const uint32_t nb = n_in / UAVJAM_QBLK, done = nb * UAVJAM_QBLK;
  const size_t w_end = (size_t)n_out * n_in;
  const int8_t *w = l->w_q8;
  const int32_t *b = l->b_q32, *mult = l->mult;
  const int8_t *shift = l->shift;
  /* 128 sum x over the unpadded blocks, and over all of x (= the padded blocks) */
  const uint32_t sx0 = UAVJAM_DOT_AVX2 || UAVJAM_DOT_DSP ? 0u : 128u * sum_x(x, done),
                 sx1 = UAVJAM_DOT_AVX2 || UAVJAM_DOT_DSP ? 0u : sx0 + 128u * sum_x(x + done, n_in - done);
  int32_t acc[UAVJAM_QROWS];
  uint32_t o, r;
  for (o = 0; o < n_out; o += UAVJAM_QROWS) {
    const int8_t *wo = w + (size_t)o * n_in;
    uint32_t cnt = n_out - o >= UAVJAM_QROWS ? UAVJAM_QROWS : n_out - o;
    const int pad = np > n_in && (size_t)(o + cnt - 1u) * n_in + np <= w_end;
    if (cnt == UAVJAM_QROWS) {
      dotr_blk(wo, n_in, xp, pad ? np / UAVJAM_QBLK : nb, b + o, pad ? sx1 : sx0, acc);
    } else {
      for (r = 0; r < cnt; ++r) {
        const int pr = np > n_in && (size_t)(o + r) * n_in + np <= w_end;
        acc[r] = b[o + r] + dot1_blk(wo + (size_t)r * n_in, x, pr ? np / UAVJAM_QBLK : nb);
        if (!pr) acc[r] += dot_tail(wo + (size_t)r * n_in, x, done, n_in);
      }
    }
    if (cnt == UAVJAM_QROWS && !pad && done < n_in) {
      for (r = 0; r < cnt; ++r) acc[r] += dot_tail(wo + (size_t)r * n_in, x, done, n_in);
    }
    if (y16) {
      for (r = 0; r < cnt; ++r) y16[o + r] = requant_relu(acc[r], mult[o + r], shift[o + r], qa);
    } else {
      for (r = 0; r < cnt; ++r) y32[o + r] = requant_head(acc[r], mult[o + r], shift[o + r]);
    }
  }
}

/* Zero a buffer of UAVJAM_MAX_WIDTH from n up to qpad(n). */
static void zero_pad(int16_t *q, uint32_t n) {
  uint32_t i, p = qpad(n);
  for (i = n; i < p; ++i) q[i] = 0;
}

/* (float)v for |v| < 2^63, rounded to nearest even like the C conversion of int64_t, in
 * 32-bit integer and float operations only (no compiler-runtime helper such as the Arm EABI's
 * __aeabi_l2f): the top 24 significant bits, rounded on the rest, times an exact power of 2. */
static float i64_to_f32(int64_t v) {
  const uint64_t mag = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
  uint64_t m = mag;
  uint32_t k = 0, lo;
  float r, p2 = 1.0f;
  if (mag < (UINT64_C(1) << 24)) {
    r = (float)(uint32_t)mag;
  } else {
    uint64_t rem, half;
    while ((m >> k) >= (UINT64_C(1) << 24)) ++k;
    rem = mag & ((UINT64_C(1) << k) - 1u);
    half = UINT64_C(1) << (k - 1u);
    lo = (uint32_t)(mag >> k);
    if (rem > half || (rem == half && (lo & 1u))) ++lo; /* may reach 2^24: still exact */
    while (k--) p2 *= 2.0f;
    r = (float)lo * p2; /* exact: a 25-bit integer times a power of two below 2^40 */
  }
  return v < 0 ? -r : r;
}

/* Rows of the advantage head per requantisation pass (the int32 outputs of one pass live on
 * the stack: UAVJAM_MAX_ACTIONS of them would take 516 B). */
#define UAVJAM_HEAD_ROWS 8u

static int forward_q(const uavjam_model_t *m, const float *x, uavjam_policy_scratch_t *scratch,
                     uavjam_policy_out_t *out, float *adv_out, int16_t *t_in, int16_t *t_hidden,
                     int32_t *t_adv, int32_t *t_value) {
  const int32_t qa = act_max(m->kind);
  int16_t *qin = scratch->q;
  int16_t *a = qin + UAVJAM_MAX_WIDTH;
  int16_t *b = a + UAVJAM_MAX_WIDTH;
  int16_t *t;
  const int16_t *in, *xp;
  int32_t adv[UAVJAM_HEAD_ROWS];
  int32_t v = 0, adv_best = 0;
  int64_t sum = 0;
  uint32_t i, k, o, best = 0, off = 0;
  uavjam_layer_t head;
  if (!m->in_scale_inv || m->n_actions > UAVJAM_MAX_ACTIONS || m->n_inputs > UAVJAM_MAX_WIDTH) {
    return UAVJAM_EMODEL;
  }
  quantise_input(x, m->in_scale_inv, m->n_inputs, qa, qin);
  zero_pad(qin, m->n_inputs);
  if (t_in) {
    for (i = 0; i < m->n_inputs; ++i) t_in[i] = qin[i];
  }
  in = qin;
  for (k = 0; k < m->n_hidden; ++k) {
    const uavjam_layer_t *l = &m->hidden[k];
    /* the third buffer (b for the first layer, then qin) is free for the permuted input */
    xp = permute_x(in, qpad(l->n_in), k == 0u ? b : qin);
    dense_q(l, in, xp, qa, a, NULL);
    zero_pad(a, l->n_out);
    if (t_hidden) {
      for (i = 0; i < l->n_out; ++i) t_hidden[off + i] = a[i];
      off += l->n_out;
    }
    in = a;
    t = a;
    a = b;
    b = t;
  }
  xp = permute_x(in, qpad(m->adv.n_in), qin == in ? a : qin);
  /* the advantage head UAVJAM_HEAD_ROWS rows at a time: the running sum, the first
   * largest (ties to the lowest index), and the caller's copies */
  head = m->adv;
  for (o = 0; o < m->n_actions; o += UAVJAM_HEAD_ROWS) {
    const uint32_t cnt = m->n_actions - o < UAVJAM_HEAD_ROWS ? m->n_actions - o : UAVJAM_HEAD_ROWS;
    head.n_out = cnt;
    head.w_q8 = m->adv.w_q8 + (size_t)o * m->adv.n_in;
    head.b_q32 = m->adv.b_q32 + o;
    head.mult = m->adv.mult + o;
    head.shift = m->adv.shift + o;
    dense_q(&head, in, xp, qa, NULL, adv);
    for (i = 0; i < cnt; ++i) {
      sum += adv[i];
      if (o + i == 0u || adv[i] > adv_best) {
        adv_best = adv[i];
        best = o + i;
      }
      if (adv_out) adv_out[o + i] = (float)adv[i] * m->adv_scale;
      if (t_adv) t_adv[o + i] = adv[i];
    }
  }
  if (m->value.w_q8 != NULL) dense_q(&m->value, in, xp, qa, NULL, &v);
  out->action = best;
  out->value = (float)v * m->value_scale;
  out->adv_mean = i64_to_f32(sum) * m->adv_scale / (float)m->n_actions;
  out->q = out->value + (float)adv_best * m->adv_scale - out->adv_mean;
  if (t_value) *t_value = v;
  return UAVJAM_OK;
}

int uavjam_policy_trace_q(const uavjam_model_t *model, const float *x, uavjam_policy_scratch_t *scratch,
                          uavjam_policy_out_t *out, int16_t *q_in, int16_t *q_hidden, int32_t *q_adv,
                          int32_t *q_value) {
  if (!model || !x || !scratch || !out || !model->hidden) return UAVJAM_EINVAL;
  if (!is_int_kind(model->kind)) return UAVJAM_EMODEL;
  return forward_q(model, x, scratch, out, NULL, q_in, q_hidden, q_adv, q_value);
}

int uavjam_policy_forward(const uavjam_model_t *model, const float *x, uavjam_policy_scratch_t *scratch,
                          uavjam_policy_out_t *out, float *adv_out) {
  float *a, *b, *t;
  const float *in;
  uint32_t i, best;
  float sum, v;
  if (!model || !x || !scratch || !out || !model->hidden) return UAVJAM_EINVAL;
  if (is_int_kind(model->kind)) return forward_q(model, x, scratch, out, adv_out, NULL, NULL, NULL, NULL);
  if (model->kind != UAVJAM_MODEL_F32) return UAVJAM_EMODEL;
  a = scratch->f32;
  b = scratch->f32 + UAVJAM_MAX_WIDTH;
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
