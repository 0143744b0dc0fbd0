/**
 * @file wire.h
 * @brief Structural check of an LCM-encoded ujlcm message before it is decoded.
 *
 * The code lcm-gen generates trusts the array sizes it reads: a negative or huge
 * size makes it allocate or write out of bounds. Every buffer the node, the host
 * and the replay take from the wire goes through ujw_check_* first, which walks
 * the encoding with bounds checks: fingerprint, every dimension in the range the
 * onboard limits allow, exact total length. A buffer that passes decodes without
 * error and without surprise.
 */
#ifndef UJ_LCM_WIRE_H
#define UJ_LCM_WIRE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define UJW_OK 0
#define UJW_MALFORMED (-1) /**< wrong fingerprint, truncated, trailing bytes, bad string (no final NUL, a NUL inside, over 256 bytes) */
#define UJW_INVALID (-2)   /**< well formed but a count is outside the onboard limits */

int ujw_check_mission(const void *buf, size_t len);
int ujw_check_sensor(const void *buf, size_t len);
int ujw_check_radio(const void *buf, size_t len);
int ujw_check_command(const void *buf, size_t len);
int ujw_check_status(const void *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif
