/* Golden-vector tests of the Q8 integer path on tests/data/test_q8.h
 * (generated with tests/data/golden_test_q8.h by `make export`; see policy_golden.inc). */
#include "test_util.h"

#include "../data/test_q8.h"
#include "../data/golden_test_q8.h"

#define M0 uavjam_policy_test_q8
#define M0_KIND UAVJAM_MODEL_Q8
#define QA 127

#include "policy_golden.inc"
