/**
 * @file blob.h
 * @brief Loadable policies: a binary policy blob mapped into a uavjam_model_t.
 *
 * A blob holds exactly what a generated policy header compiles to (the same
 * arrays, the same hashes, the operating envelope), so a blob and its header
 * give bit-identical decisions. `make export` / `make blobs` write
 * libuavjam/policies/<name>.ujpb beside each header (tools/build/write_blob.c,
 * which includes the header and calls uavjam_blob_write).
 *
 * Format UAVJAM_BLOB_VERSION (all fields little-endian, 4-byte units):
 *
 *   offset size  field
 *   0      4     magic UAVJAM_BLOB_MAGIC ("UJPB")
 *   4      4     blob format version (UAVJAM_BLOB_VERSION)
 *   8      4     total length in bytes, CRC included (a multiple of 4)
 *   12     4     model format version (UAVJAM_MODEL_FORMAT_VERSION)
 *   16     4     kind (UAVJAM_MODEL_F32 / _Q8 / _Q16)
 *   20     4     layout hash
 *   24     4     scenario hash
 *   28     4     n_inputs
 *   32     4     n_actions
 *   36     4     n_hidden (1..UAVJAM_MAX_LAYERS)
 *   40     4     in_bits (0 for F32)
 *   44     4     adv_scale (float32)
 *   48     4     value_scale (float32)
 *   52     4     has_value (0 or 1)
 *   56     4     offset of in_scale_inv (float32[n_inputs]; 0 for F32)
 *   60     4     has_envelope (0 or 1)
 *   64     32    name, NUL-terminated, NUL-padded
 *   96     68    source sha256 (64 hex digits), NUL-terminated, NUL-padded
 *   164    84    envelope: area min x,y, max x,y; node area min x,y, max x,y
 *                (float32); n_nodes_min, n_nodes_max, n_nfz, offset of the
 *                zones (float32[4 n_nfz]) (uint32); deadline, dt, vmax, turn,
 *                data per node, altitude, node power, noise, jammer power,
 *                threshold, training threshold (float32)
 *   248    32 L  layer table, L = n_hidden + 2 (hidden..., advantage, value)
 *                entries of 8 uint32: n_in, n_out, then the offsets of w_f32,
 *                b_f32, w_q8, b_q32, mult, shift (0 = absent; the value entry
 *                is all zero without a value head)
 *   ...          the arrays, one after the other from the end of the table in
 *                this order: in_scale_inv, the envelope's zones, then per layer
 *                (hidden..., advantage, value) w_f32, b_f32, w_q8, b_q32, mult,
 *                shift; each padded with zeros to 4 bytes; nothing else
 *   len-4  4     CRC-32 (IEEE 802.3, reflected, as zlib.crc32) of bytes [0, len-4)
 *
 * The loader maps: the model's arrays and strings point into the caller's
 * buffer, which must stay alive and unchanged while the model is used, and be
 * 4-byte aligned (a uint32_t array, for example). Blobs are little-endian: a
 * big-endian host reads a wrong magic and refuses them.
 */
#ifndef UAVJAM_BLOB_H
#define UAVJAM_BLOB_H

#include <stddef.h>

#include "uavjam/policy.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UAVJAM_BLOB_MAGIC 0x42504a55u /* "UJPB" little-endian */
#define UAVJAM_BLOB_VERSION 1u
/** Bytes before the layer table. */
#define UAVJAM_BLOB_HEADER_BYTES 248u

/**
 * @brief Map a blob in a caller-owned buffer into *model, without heap.
 * Validates it completely before writing *model: length and alignment, magic,
 * versions, CRC-32, every offset and array inside the blob (exactly the
 * layout above: no gap, no overlap, nothing past the CRC), NUL-terminated strings, then uavjam_model_check
 * of the model against its own layout hash and sizes (including the envelope).
 * Never reads outside [buf, buf + len_bytes).
 * @param model out: untouched on refusal. Do not copy it by value afterwards
 *        (hidden and envelope point into *model itself).
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL); UAVJAM_EBLOB (container: length,
 *         alignment, magic, version, CRC, offsets, strings); the
 *         uavjam_model_check error (EMODEL, ESHAPE) for a consistent blob
 *         holding an unusable model.
 */
int uavjam_blob_load(uavjam_model_t *model, const void *buf, size_t len_bytes);

/**
 * @brief Serialise a model (one that passes uavjam_model_check against its own
 * layout hash and sizes) into the blob format above.
 * @param buf out, or NULL to ask only for the size.
 * @param len_bytes out: the blob's size in bytes (also when buf is too small).
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL model or len_bytes); the
 *         uavjam_model_check error; UAVJAM_ESCRATCH (buf NULL or cap_bytes
 *         smaller than *len_bytes).
 */
int uavjam_blob_write(const uavjam_model_t *model, void *buf, size_t cap_bytes, size_t *len_bytes);

/** @brief CRC-32 (IEEE 802.3, reflected; zlib.crc32) of n bytes. */
uint32_t uavjam_crc32(const void *data, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_BLOB_H */
