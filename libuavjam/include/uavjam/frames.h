/**
 * @file frames.h
 * @brief Conversions between an autopilot's NED frame and libuavjam's local frame.
 *
 * libuavjam's local frame (DESIGN.md, "Units and frames"): horizontal, metres,
 * x east and y north (ENU), origin at the centre of the mission area; heading
 * in radians counter-clockwise from +x (east). An autopilot's local NED frame
 * has x north, y east and yaw clockwise from north. With the NED position of
 * the local origin (the mission area's centre) given:
 *   x = east - origin_east,  y = north - origin_north,  heading = pi/2 - yaw.
 * Velocities map like positions without the origin. Powers are W; dBm values
 * convert with uavjam_w_from_dbm. No libm: the library's own float32 math.
 */
#ifndef UAVJAM_FRAMES_H
#define UAVJAM_FRAMES_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Local position (x east, y north) of an NED position, given the NED position of the local origin. */
void uavjam_local_from_ned(const float origin_ned_m[2], const float ned_m[2], float local_m[2]);

/** @brief NED position (north, east) of a local position; inverse of uavjam_local_from_ned. */
void uavjam_ned_from_local(const float origin_ned_m[2], const float local_m[2], float ned_m[2]);

/** @brief Local velocity (east, north) of an NED velocity (north, east), m/s. */
void uavjam_local_vel_from_ned(const float ned_mps[2], float local_mps[2]);

/** @brief NED velocity (north, east) of a local velocity (east, north), m/s. */
void uavjam_ned_vel_from_local(const float local_mps[2], float ned_mps[2]);

/** @brief Heading (rad, counter-clockwise from east) of an NED yaw (rad, clockwise from north), in (-pi, pi]. */
float uavjam_heading_from_yaw_ned(float yaw_rad);

/** @brief NED yaw (rad, clockwise from north, in (-pi, pi]) of a heading (counter-clockwise from east). */
float uavjam_yaw_ned_from_heading(float heading_rad);

/** @brief Power in W of a power in dBm: 10^((dbm - 30) / 10). */
float uavjam_w_from_dbm(float dbm);

/** @brief Power in dBm of a power in W (> 0): 10 log10(w) + 30 (a finite floor near -355 dBm for w <= 0). */
float uavjam_dbm_from_w(float w);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_FRAMES_H */
