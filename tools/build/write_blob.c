/* Writes the policy blob of a compiled-in policy (libuavjam/policies/<name>.h, through the
 * registry) with uavjam_blob_write, so a blob and its header cannot disagree.
 * Usage: write_blob NAME OUT.ujpb    (run by make blobs / make export; see blob.h) */
#include <stdio.h>
#include <stdlib.h>

#include "registry.h"
#include "uavjam/blob.h"

int main(int argc, char **argv) {
  const uavjam_model_t *m;
  size_t len = 0;
  unsigned char *buf;
  FILE *f;
  int err;
  if (argc != 3) {
    fprintf(stderr, "usage: %s NAME OUT.ujpb\n", argv[0]);
    return 2;
  }
  m = uavjam_policy_find(argv[1]);
  if (!m) {
    fprintf(stderr, "write_blob: no policy '%s' in the registry\n", argv[1]);
    return 2;
  }
  err = uavjam_blob_write(m, NULL, 0, &len);
  if (err != UAVJAM_ESCRATCH) {
    fprintf(stderr, "write_blob: %s: %s\n", argv[1], uavjam_strerror(err));
    return 1;
  }
  buf = malloc(len);
  if (!buf) return 1;
  err = uavjam_blob_write(m, buf, len, &len);
  if (err != UAVJAM_OK) {
    fprintf(stderr, "write_blob: %s: %s\n", argv[1], uavjam_strerror(err));
    free(buf);
    return 1;
  }
  f = fopen(argv[2], "wb");
  if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) {
    fprintf(stderr, "write_blob: cannot write %s\n", argv[2]);
    free(buf);
    return 1;
  }
  free(buf);
  printf("write_blob: %s -> %s (%zu bytes)\n", argv[1], argv[2], len);
  return 0;
}
