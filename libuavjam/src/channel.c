/* Channel model of the paper (see channel.h). */
#include "uavjam/channel.h"

#include "uavjam/mathf.h"

float uavjam_path_loss(float alpha, float d_m, float h_m) {
  float r2 = d_m * d_m + h_m * h_m;
  if (!(r2 > 0.0f)) return 1.0f;
  if (alpha == 2.0f) return r2;
  return uavjam_powf(r2, 0.5f * alpha);
}

float uavjam_antenna_gain(float d_m, float h_m) {
  float r2 = d_m * d_m + h_m * h_m;
  if (!(r2 > 0.0f)) return 0.0f;
  return h_m / uavjam_sqrtf(r2);
}

float uavjam_rx_power_w(float p_tx_w, float alpha, float d_m, float h_m) {
  float r2 = d_m * d_m + h_m * h_m;
  if (!(r2 > 0.0f) || !(h_m > 0.0f)) return 0.0f;
  if (alpha == 2.0f) return p_tx_w * h_m / (r2 * uavjam_sqrtf(r2));
  return p_tx_w * h_m * uavjam_powf(r2, -0.5f * (alpha + 1.0f));
}

float uavjam_jammer_interference_w(float p_jam_w, float alpha, float d_m, float h_uav_m,
                                   float h_jam_m) {
  float h = h_uav_m - h_jam_m;
  if (h < 0.0f) h = -h;
  return uavjam_rx_power_w(p_jam_w, alpha, d_m, h);
}

float uavjam_sinr(float rx_w, float noise_w, float interference_w) {
  float den = noise_w + interference_w;
  if (!(den > 0.0f)) return 0.0f;
  return rx_w / den;
}

float uavjam_rate_max(float sinr) {
  if (!(sinr > 0.0f)) return 0.0f;
  return uavjam_log2f(1.0f + sinr);
}

float uavjam_rate_eff(float sinr, float threshold) {
  return sinr >= threshold ? uavjam_rate_max(sinr) : 0.0f;
}

float uavjam_reliable_radius_m(float p_tx_w, float alpha, float h_m, float threshold, float in_w) {
  /* P h r^-(alpha+1) = T N  with r = sqrt(d^2 + h^2)  =>  r = (P h / (T N))^(1/(alpha+1)). */
  float k, r, d2;
  if (!(p_tx_w > 0.0f) || !(h_m > 0.0f) || !(threshold > 0.0f) || !(in_w > 0.0f) ||
      !(alpha > 0.0f) || !uavjam_isfinitef(p_tx_w) || !uavjam_isfinitef(alpha) ||
      !uavjam_isfinitef(h_m) || !uavjam_isfinitef(threshold) || !uavjam_isfinitef(in_w)) {
    return -1.0f;
  }
  k = p_tx_w * h_m / (threshold * in_w);
  r = uavjam_powf(k, 1.0f / (alpha + 1.0f));
  if (r < h_m) return -1.0f;
  d2 = r * r - h_m * h_m;
  return uavjam_sqrtf(d2);
}
