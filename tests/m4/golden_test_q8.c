/* Golden vectors of model test_q8 (tests/data/golden_test_q8.h, make export) as a uj_golden_t. */
#include "golden.h"

#include "../../tests/data/test_q8.h"
#include "../data/golden_test_q8.h"

#if GOLDEN_N_HIDDEN != 3
#error "golden_test_q8.c expects 3 hidden layers"
#endif

const uj_golden_t uj_golden_test_q8 = {
    "test_q8", &uavjam_policy_test_q8, GOLDEN_N, GOLDEN_N_IN, GOLDEN_N_ACT, GOLDEN_N_HIDDEN,
    {GOLDEN_H0, GOLDEN_H1, GOLDEN_H2}, golden_x, golden_q_in, {golden_h0, golden_h1, golden_h2},
    golden_adv, golden_value, golden_int_action};
