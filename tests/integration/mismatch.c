/* A caller compiled with other limits than the installed library (run.sh builds it with
 * -DUAVJAM_MAX_NODES=16 and with -DUAVJAM_MAX_NODES=64): uavjam_mission_default and uavjam_init
 * must refuse it with UAVJAM_EABI and leave its mission and context alone. Prints "refused" and exits 0 when it does. */
#include <stdio.h>
#include <string.h>

#include "uavjam/uavjam.h"

static uavjam_ctx_t ctx;

int main(void) {
  uavjam_mission_t m;
  int err;
  memset(&ctx, 0x5a, sizeof ctx);
  memset(&m, 0, sizeof m);
  err = uavjam_mission_default(&m);
  if (err != UAVJAM_EABI || m.deadline_s != 0.0f) {
    printf("UAVJAM_MAX_NODES=%d: uavjam_mission_default returned %d or wrote the mission\n", UAVJAM_MAX_NODES, err);
    return 1;
  }
  m.n_nodes = 3;
  err = uavjam_init(&ctx, &m, NULL);
  if (err != UAVJAM_EABI) {
    printf("UAVJAM_MAX_NODES=%d: uavjam_init returned %d (%s), expected UAVJAM_EABI\n", UAVJAM_MAX_NODES, err,
           uavjam_strerror(err));
    return 1;
  }
  if (ctx.magic != 0x5a5a5a5au) {
    printf("refused but the context was written\n");
    return 1;
  }
  printf("UAVJAM_MAX_NODES=%d: refused: %s (caller 0x%08x, library 0x%08x)\n", UAVJAM_MAX_NODES,
         uavjam_strerror(err), (unsigned)UAVJAM_ABI_HASH, (unsigned)uavjam_abi_hash());
  return 0;
}
