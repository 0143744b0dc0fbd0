/* Golden-vector tests of the Q16 integer path on libuavjam/policies/none_d100.h
 * (generated with tests/data/golden_none_d100.h by `make export`; see policy_golden.inc). */
#include "test_util.h"

#include "../../libuavjam/policies/none_d100.h"
#include "../data/golden_none_d100.h"

#define M0 uavjam_policy_none_d100
#define M0_KIND UAVJAM_MODEL_Q16
#define QA 32767

#include "policy_golden.inc"
