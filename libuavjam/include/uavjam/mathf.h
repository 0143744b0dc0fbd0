/**
 * @file mathf.h
 * @brief Deterministic float32 elementary functions.
 *
 * libuavjam never calls libm transcendental functions: their results differ in
 * the last bits between C libraries, which would break bit-identical replay.
 * These are written with float32 +,-,*,/ and IEEE sqrt only (correctly rounded
 * on every IEEE 754 platform); with -ffp-contract=off the same inputs give the
 * same bits everywhere. Accuracy is stated per function (relative to the exact
 * real result, measured by the test suite over the stated domain).
 */
#ifndef UAVJAM_MATHF_H
#define UAVJAM_MATHF_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define UAVJAM_PI_F 3.14159265358979323846f

/** @brief IEEE square root; x >= 0, returns 0 for x <= 0 or NaN. */
float uavjam_sqrtf(float x);

/**
 * @brief log2(x) for finite x > 0 (normal or subnormal).
 * Relative error of log2 below 2e-7 away from x = 1, absolute below 2e-7 near 1.
 * Returns -128 for x <= 0 or NaN (a finite floor instead of -Inf), 128 for +Inf.
 */
float uavjam_log2f(float x);

/**
 * @brief 2^x. Relative error below 3e-7 for x in [-126, 127];
 * returns 0 for x < -126 (or NaN) and FLT_MAX for x > 127.
 */
float uavjam_exp2f(float x);

/**
 * @brief x^y for x > 0 via exp2(y*log2(x)); returns 0 for x <= 0.
 * Exact fast paths for y in {0, 1, -1, 2, -2, 0.5, -0.5, 1.5, -1.5}.
 */
float uavjam_powf(float x, float y);

/**
 * @brief sin and cos of x (radians), |x| <= 1e4.
 * Absolute error below 2e-7 for |x| <= 2*pi (range reduction costs accuracy
 * for larger |x|). For |x| > 1e8 or non-finite x it returns sin 0, cos 1.
 * Either output pointer may be NULL.
 */
void uavjam_sincosf(float x, float *s, float *c);

/**
 * @brief atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0. Absolute error below 3e-7.
 */
float uavjam_atan2f(float y, float x);

/** @brief 1 if x is neither NaN nor infinite, 0 otherwise (no libm, no fast-math traps). */
int uavjam_isfinitef(float x);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_MATHF_H */
