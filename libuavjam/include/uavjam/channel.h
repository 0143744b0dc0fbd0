/**
 * @file channel.h
 * @brief Air-to-ground channel model of the paper (eqs. 1-6, Sections III-IV).
 *
 * All links are line of sight. For horizontal distance d and height
 * difference h:
 *   path loss        L(d)   = (d^2 + h^2)^(alpha/2)                  (eq. 1)
 *   antenna gain     G_V(d) = sin(theta) = h / sqrt(d^2 + h^2)       (eq. 2)
 *   received power   P^r    = P * G_V(d) / L(d)                      (Sec. II-C)
 *   SINR             S      = P^r / (N_s + I^J)                      (eq. 3)
 *   jammer power     I^J    = P^J * G_V(d_JV) / L(d_JV), h = |H_V - H_J|
 *   maximum rate     R_max  = log2(1 + S)                            (eq. 5)
 *   effective rate   R      = R_max if S >= threshold else 0         (eq. 6)
 * A ground jammer has H_J = 0; a UAV jammer flies at H_J != H_V.
 * The same functions are used onboard and by the world simulator, so both see
 * exactly the same numbers. Units: metres, watts, rates in bit/s/Hz.
 * None of these functions fails: they are pure and total on finite inputs
 * (contract: inputs finite, distances and heights >= 0, powers >= 0).
 */
#ifndef UAVJAM_CHANNEL_H
#define UAVJAM_CHANNEL_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Path loss (d^2 + h^2)^(alpha/2); 1 when d = h = 0. Exact (no pow) for alpha = 2. */
float uavjam_path_loss(float alpha, float d_m, float h_m);

/** @brief Sine antenna gain h / sqrt(d^2 + h^2) in [0, 1]; 0 when d = h = 0. */
float uavjam_antenna_gain(float d_m, float h_m);

/**
 * @brief Received power P * G_V(d) / L(d) in watts, i.e.
 * P * h * (d^2 + h^2)^(-(alpha+1)/2). 0 when h = 0 (the sine antenna has a null
 * in its own horizontal plane) or when d = h = 0.
 */
float uavjam_rx_power_w(float p_tx_w, float alpha, float d_m, float h_m);

/**
 * @brief Interference at the typical UAV (altitude h_uav_m) from a jammer of
 * power p_jam_w at altitude h_jam_m (0 for a ground jammer) and horizontal
 * distance d_m: uavjam_rx_power_w(p_jam_w, alpha, d_m, |h_uav_m - h_jam_m|).
 */
float uavjam_jammer_interference_w(float p_jam_w, float alpha, float d_m, float h_uav_m,
                                   float h_jam_m);

/** @brief SINR = rx_w / (noise_w + interference_w); 0 when the denominator is <= 0. */
float uavjam_sinr(float rx_w, float noise_w, float interference_w);

/** @brief Maximum rate log2(1 + sinr) in bit/s/Hz; 0 for sinr <= 0. */
float uavjam_rate_max(float sinr);

/** @brief Effective rate: uavjam_rate_max(sinr) if sinr >= threshold, else 0. */
float uavjam_rate_eff(float sinr, float threshold);

/**
 * @brief Radius of the reliable-transmission disc around a node.
 *
 * The horizontal distance at which the SINR from a node of power p_tx_w at
 * height difference h_m, with constant interference-plus-noise in_w, equals
 * threshold: solves P h (d^2+h^2)^(-(alpha+1)/2) = threshold * in_w.
 * @return the radius in metres (>= 0), or -1 if even directly overhead the
 *         SINR is below threshold, or if an argument is outside its domain.
 */
float uavjam_reliable_radius_m(float p_tx_w, float alpha, float h_m, float threshold, float in_w);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_CHANNEL_H */
