/*
 * libFuzzer harness of the policy blob loader (uavjam/blob.h): uavjam_blob_load on the
 * fuzzer's bytes (copied to an 8-byte aligned buffer, the alignment the format asks for).
 * Checks: a refusal leaves the model untouched; an accepted model passes uavjam_model_check
 * against its own layout hash and sizes, writes back to exactly the bytes it was loaded from
 * (uavjam_blob_write; bytes after the blob's own length are allowed), and runs a forward pass (ASan/UBSan watch every read). The seed
 * corpus holds the blob of the small test model of test_model.h (written by this file built
 * with -DUJ_FUZZ_WRITE_SEED, make fuzz-seeds).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uavjam/blob.h"
#include "uavjam/uavjam.h"
#include "test_model.h"

static void fail(const char *what) {
  fprintf(stderr, "fuzz_blob: broken promise: %s\n", what);
  abort();
}
#define PROMISE(c, what) \
  do {                   \
    if (!(c)) fail(what); \
  } while (0)

#define CAP (1u << 20)
static uint64_t g_buf[CAP / 8u], g_out[CAP / 8u];
static uavjam_model_t g_model, g_snap;
static uavjam_policy_scratch_t g_scratch;
static float g_x[UAVJAM_MAX_WIDTH];

#ifdef UJ_FUZZ_WRITE_SEED
int main(int argc, char **argv) {
  size_t len = 0;
  FILE *f;
  make_model();
  if (argc != 2 || uavjam_blob_write(&model, g_out, sizeof g_out, &len) != UAVJAM_OK) return 1;
  f = fopen(argv[1], "wb");
  if (!f || fwrite(g_out, 1, len, f) != len || fclose(f) != 0) return 1;
  printf("wrote %s (%zu bytes)\n", argv[1], len);
  return 0;
}
#else
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  size_t len = 0, i;
  int rc;
  uavjam_policy_out_t out;
  if (size > CAP) return 0;
  memcpy(g_buf, data, size);
  memset(&g_model, 0x77, sizeof g_model);
  memcpy(&g_snap, &g_model, sizeof g_model);
  rc = uavjam_blob_load(&g_model, g_buf, size);
  if (rc != UAVJAM_OK) {
    PROMISE(memcmp(&g_model, &g_snap, sizeof g_model) == 0, "refused blob changed the model");
    return 0;
  }
  PROMISE(uavjam_model_check(&g_model, g_model.layout_hash, g_model.n_inputs, g_model.n_actions) == UAVJAM_OK,
          "loaded model fails uavjam_model_check");
  PROMISE(uavjam_blob_write(&g_model, g_out, sizeof g_out, &len) == UAVJAM_OK, "loaded model does not write");
  /* the blob may sit in a larger buffer (its length field says where it ends) */
  PROMISE(len <= size && memcmp(g_out, g_buf, len) == 0, "written blob differs from the loaded one");
  for (i = 0; i < g_model.n_inputs && i < UAVJAM_MAX_WIDTH; ++i) g_x[i] = (float)((int)(i % 7u) - 3) * 0.25f;
  PROMISE(uavjam_policy_forward(&g_model, g_x, &g_scratch, &out, NULL) == UAVJAM_OK, "forward pass refused");
  PROMISE(out.action < g_model.n_actions, "action out of range");
  return 0;
}
#endif
