/* make m4-bench, x86 side: 400 forward passes of the Q16 policy none_d100 on the 40 rollout
 * inputs of its golden vectors (tests/data/golden_none_d100.h), for callgrind
 * (--toggle-collect=uavjam_policy_forward): the x86 instructions per forward pass beside the
 * M4's. The forward pass costs the same on any input up to a few data-dependent branches. */
#include <stdio.h>

#include "uavjam/uavjam.h"
#include "none_d100.h"
#include "golden_none_d100.h"

static uavjam_policy_scratch_t g_scratch;

int main(void) {
  uavjam_policy_out_t out;
  unsigned acc = 0;
  int r, n;
  for (r = 0; r < 10; ++r) {
    for (n = 0; n < GOLDEN_N_REAL; ++n) {
      if (uavjam_policy_forward(&uavjam_policy_none_d100, golden_x + n * GOLDEN_N_IN, &g_scratch, &out, NULL) != UAVJAM_OK) return 1;
      acc += out.action;
    }
  }
  printf("forward_count: %d passes (action sum %u)\n", 10 * GOLDEN_N_REAL, acc);
  return 0;
}
