/* Golden vectors of model none_d100 (tests/data/golden_none_d100.h, make export) as a uj_golden_t. */
#include "golden.h"

#include "../../libuavjam/policies/none_d100.h"
#include "../data/golden_none_d100.h"

#if GOLDEN_N_HIDDEN != 3
#error "golden_none_d100.c expects 3 hidden layers"
#endif

const uj_golden_t uj_golden_none_d100 = {
    "none_d100", &uavjam_policy_none_d100, GOLDEN_N, GOLDEN_N_IN, GOLDEN_N_ACT, GOLDEN_N_HIDDEN,
    {GOLDEN_H0, GOLDEN_H1, GOLDEN_H2}, golden_x, golden_q_in, {golden_h0, golden_h1, golden_h2},
    golden_adv, golden_value, golden_int_action};
