/* Golden vectors of the committed models, one translation unit each (golden_*.c: the
 * headers of tests/data/ all use the same names), for the programs of tests/m4/. */
#ifndef UJ_GOLDEN_H
#define UJ_GOLDEN_H

#include "uavjam/policy.h"

#define UJ_GOLDEN_MAX_HIDDEN 3

typedef struct {
  const char *name;
  const uavjam_model_t *model;
  int n, n_in, n_act, n_hidden;
  int width[UJ_GOLDEN_MAX_HIDDEN];
  const float *x;          /* n * n_in inputs */
  const int16_t *q_in;     /* n * n_in */
  const int16_t *h[UJ_GOLDEN_MAX_HIDDEN]; /* n * width[k] each */
  const int32_t *adv;      /* n * n_act */
  const int32_t *value;    /* n */
  const uint32_t *action;  /* n: integer argmax */
} uj_golden_t;

extern const uj_golden_t uj_golden_none_d100;
extern const uj_golden_t uj_golden_test_q8;

#endif
