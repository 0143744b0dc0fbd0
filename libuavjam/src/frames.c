/* NED <-> local frame, dBm <-> W (see frames.h). */
#include "uavjam/frames.h"

#include "uavjam/mathf.h"

/* Angle wrapped to (-pi, pi] through its unit vector (exact for the quadrant angles). */
static float wrap_pi(float a) {
  float s, c;
  uavjam_sincosf(a, &s, &c);
  return uavjam_atan2f(s, c);
}

void uavjam_local_from_ned(const float origin_ned_m[2], const float ned_m[2], float local_m[2]) {
  const float x = ned_m[1] - origin_ned_m[1], y = ned_m[0] - origin_ned_m[0];
  local_m[0] = x;
  local_m[1] = y;
}

void uavjam_ned_from_local(const float origin_ned_m[2], const float local_m[2], float ned_m[2]) {
  const float n = local_m[1] + origin_ned_m[0], e = local_m[0] + origin_ned_m[1];
  ned_m[0] = n;
  ned_m[1] = e;
}

void uavjam_local_vel_from_ned(const float ned_mps[2], float local_mps[2]) {
  const float x = ned_mps[1], y = ned_mps[0];
  local_mps[0] = x;
  local_mps[1] = y;
}

void uavjam_ned_vel_from_local(const float local_mps[2], float ned_mps[2]) {
  const float n = local_mps[1], e = local_mps[0];
  ned_mps[0] = n;
  ned_mps[1] = e;
}

float uavjam_heading_from_yaw_ned(float yaw_rad) { return wrap_pi(UAVJAM_PI_F * 0.5f - yaw_rad); }

float uavjam_yaw_ned_from_heading(float heading_rad) { return wrap_pi(UAVJAM_PI_F * 0.5f - heading_rad); }

/* log2(10) / 10 and 10 / log2(10) */
#define UJ_LOG2_10_OVER_10 0.33219280949f
#define UJ_TEN_OVER_LOG2_10 3.01029995664f

float uavjam_w_from_dbm(float dbm) { return uavjam_exp2f((dbm - 30.0f) * UJ_LOG2_10_OVER_10); }

float uavjam_dbm_from_w(float w) { return uavjam_log2f(w) * UJ_TEN_OVER_LOG2_10 + 30.0f; }
