/* test_channel.c: the air-to-ground channel model of channel.h (paper eqs. 1-6).
 *
 * Path loss, sine antenna gain, received power, jammer interference (ground
 * jammer H_J = 0, and a UAV jammer at 30 m with the UAV at 50 m), SINR, maximum
 * and effective rate (SINR exactly at the threshold is reliable), and the radius
 * of reliable transmission. Every reference is computed here in double from the
 * paper's formulas, evaluated at the same float inputs the library gets; nothing
 * is a pasted number. With the DESIGN.md defaults (H = 50 m, node 0.01 W, noise
 * 1e-6 W, alpha = 2, threshold 3.5) the no-jammer radius is about 15.3 m, and
 * the SINR computed by the channel functions at the returned radius equals the
 * threshold. alpha != 2 exercises the general pow path.
 */
#include <float.h>

#include "test_util.h"

/* DESIGN.md scenario defaults. */
#define H_UAV 50.0f
#define P_NODE 0.01f
#define NOISE 1e-6f
#define ALPHA 2.0f
#define THR 3.5f
#define THR_HST 3.9f
#define P_JAM (1e-3f / 3.0f)
#define H_UAV_JAMMER 30.0f

/* alpha = 2: a handful of float operations, no pow. */
#define RTOL_A2 1e-6
/* alpha != 2: through uavjam_powf's exp2(y log2 x) path (bound ~1e-5 for these
 * magnitudes, from the accuracy mathf.h states). */
#define RTOL_POW 2e-5

/* ---------------------------------------------------------------- references (double) */

static double ref_path_loss(double alpha, double d, double h) {
  return pow(d * d + h * h, alpha / 2.0);
}
static double ref_gain(double d, double h) { return h / sqrt(d * d + h * h); }
static double ref_rx(double p, double alpha, double d, double h) {
  return p * ref_gain(d, h) / ref_path_loss(alpha, d, h);
}
/* d^2 of the reliable radius: P h (d^2+h^2)^(-(alpha+1)/2) = T * in. Negative
 * when even overhead the SINR is below T. *a_out = d^2 + h^2 at the radius. */
static double ref_radius_sq(double p, double alpha, double h, double thr, double in_w,
                            double *a_out) {
  double a = pow(p * h / (thr * in_w), 2.0 / (alpha + 1.0));
  *a_out = a;
  return a - h * h;
}

static float frand_state_unit(uint32_t *s) {
  *s = *s * 1664525u + 1013904223u;
  return (float)((double)(*s >> 8) / 16777216.0);
}

/* ---------------------------------------------------------------- path loss, gain */

static void test_path_loss_alpha2(void **state) {
  /* Small integers: exact. */
  assert_true(uavjam_path_loss(2.0f, 3.0f, 4.0f) == 25.0f);
  assert_true(uavjam_path_loss(2.0f, 0.0f, 50.0f) == 2500.0f);
  assert_true(uavjam_path_loss(2.0f, 30.0f, 40.0f) == 2500.0f);
  assert_true(uavjam_path_loss(2.0f, 50.0f, 0.0f) == 2500.0f);
  assert_true(uavjam_path_loss(2.0f, 0.0f, 0.0f) == 1.0f);
  static const float hs[] = {0.0f, 0.5f, 20.0f, 30.0f, 50.0f, 70.0f, 100.0f};
  for (size_t j = 0; j < sizeof hs / sizeof hs[0]; j++)
    for (int i = 1; i <= 3000; i++) {
      float d = (float)i * 0.0731f;
      double ref = ref_path_loss(2.0, (double)d, (double)hs[j]);
      double got = (double)uavjam_path_loss(2.0f, d, hs[j]);
      if (!(fabs(got - ref) <= RTOL_A2 * ref))
        fail_msg("path_loss(2, %g, %g) = %.9g, want %.9g", (double)d, (double)hs[j], got, ref);
    }
}

static void test_path_loss_general_alpha(void **state) {
  static const float alphas[] = {2.5f, 3.0f, 3.5f, 4.0f, 2.2f};
  static const float hs[] = {1.0f, 20.0f, 50.0f, 100.0f};
  for (size_t a = 0; a < sizeof alphas / sizeof alphas[0]; a++) {
    assert_true(uavjam_path_loss(alphas[a], 0.0f, 0.0f) == 1.0f);
    for (size_t j = 0; j < sizeof hs / sizeof hs[0]; j++)
      for (int i = 0; i <= 1000; i++) {
        float d = (float)i * 0.2f;
        double ref = ref_path_loss((double)alphas[a], (double)d, (double)hs[j]);
        double got = (double)uavjam_path_loss(alphas[a], d, hs[j]);
        if (!(fabs(got - ref) <= RTOL_POW * ref))
          fail_msg("path_loss(%g, %g, %g) = %.9g, want %.9g", (double)alphas[a], (double)d,
                   (double)hs[j], got, ref);
      }
  }
  /* alpha = 2.5 is not alpha = 2: (d^2+h^2)^1.25. */
  assert_rclose(uavjam_path_loss(2.5f, 0.0f, 50.0f), pow(2500.0, 1.25), RTOL_POW, 0.0);
}

static void test_antenna_gain(void **state) {
  assert_true(uavjam_antenna_gain(0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_antenna_gain(10.0f, 0.0f) == 0.0f);
  assert_close(uavjam_antenna_gain(0.0f, 50.0f), 1.0, 1e-7);
  assert_true(uavjam_antenna_gain(0.0f, 50.0f) <= 1.0f);
  assert_close(uavjam_antenna_gain(50.0f, 50.0f), sqrt(0.5), 1e-7);
  assert_close(uavjam_antenna_gain(30.0f, 40.0f), 0.8, 1e-7);
  static const float hs[] = {0.1f, 20.0f, 50.0f, 100.0f};
  for (size_t j = 0; j < sizeof hs / sizeof hs[0]; j++)
    for (int i = 0; i <= 5000; i++) {
      float d = (float)i * 0.05f;
      double ref = ref_gain((double)d, (double)hs[j]);
      float gotf = uavjam_antenna_gain(d, hs[j]);
      if (!(fabs((double)gotf - ref) <= RTOL_A2 * ref) || !(gotf >= 0.0f && gotf <= 1.0f))
        fail_msg("antenna_gain(%g, %g) = %.9g, want %.9g in [0, 1]", (double)d, (double)hs[j],
                 (double)gotf, ref);
    }
}

/* ---------------------------------------------------------------- received power */

static void test_rx_power(void **state) {
  static const float alphas[] = {2.0f, 2.5f, 3.0f};
  static const float hs[] = {10.0f, 20.0f, 50.0f, 100.0f};
  for (size_t a = 0; a < sizeof alphas / sizeof alphas[0]; a++) {
    double rtol = alphas[a] == 2.0f ? RTOL_A2 : RTOL_POW;
    for (size_t j = 0; j < sizeof hs / sizeof hs[0]; j++)
      for (int i = 0; i <= 1000; i++) {
        float d = (float)i * 0.2f;
        double ref = ref_rx((double)P_NODE, (double)alphas[a], (double)d, (double)hs[j]);
        /* the same in the header's closed form */
        double ref2 = (double)P_NODE * (double)hs[j] *
                      pow((double)d * d + (double)hs[j] * hs[j], -((double)alphas[a] + 1.0) / 2.0);
        assert_rclose(ref, ref2, 1e-12, 0.0);
        double got = (double)uavjam_rx_power_w(P_NODE, alphas[a], d, hs[j]);
        if (!(fabs(got - ref) <= rtol * ref))
          fail_msg("rx_power(%g, %g, %g, %g) = %.9g, want %.9g", (double)P_NODE, (double)alphas[a],
                   (double)d, (double)hs[j], got, ref);
      }
  }
  /* Overhead at the default altitude: P / H^2 = 4e-6 W. */
  assert_rclose(uavjam_rx_power_w(P_NODE, 2.0f, 0.0f, H_UAV),
                (double)P_NODE / ((double)H_UAV * H_UAV), RTOL_A2, 0.0);
  /* Null in the antenna's own plane, and at d = h = 0; no power, no signal. */
  assert_true(uavjam_rx_power_w(P_NODE, 2.0f, 10.0f, 0.0f) == 0.0f);
  assert_true(uavjam_rx_power_w(P_NODE, 2.5f, 10.0f, 0.0f) == 0.0f);
  assert_true(uavjam_rx_power_w(P_NODE, 2.0f, 0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_rx_power_w(P_NODE, 2.5f, 0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_rx_power_w(0.0f, 2.0f, 5.0f, H_UAV) == 0.0f);
  /* Linear in power. */
  assert_rclose(uavjam_rx_power_w(2.0f * P_NODE, 2.0f, 7.0f, H_UAV),
                2.0 * ref_rx((double)P_NODE, 2.0, 7.0, (double)H_UAV), RTOL_A2, 0.0);
}

/* ---------------------------------------------------------------- jammer interference */

static void test_jammer_interference_ground(void **state) {
  for (int i = 0; i <= 1500; i++) {
    float d = (float)i * 0.1f;
    double ref = ref_rx((double)P_JAM, 2.0, (double)d, (double)H_UAV);
    float got = uavjam_jammer_interference_w(P_JAM, 2.0f, d, H_UAV, 0.0f);
    assert_rclose(got, ref, RTOL_A2, 0.0);
    /* Defined as rx_power with h = |H_V - H_J|. */
    assert_true(got == uavjam_rx_power_w(P_JAM, 2.0f, d, H_UAV));
  }
  /* Directly under the UAV: P_J / H^2. */
  assert_rclose(uavjam_jammer_interference_w(P_JAM, 2.0f, 0.0f, H_UAV, 0.0f),
                (double)P_JAM / ((double)H_UAV * H_UAV), RTOL_A2, 0.0);
  /* alpha = 2.5 through the general path. */
  assert_rclose(uavjam_jammer_interference_w(P_JAM, 2.5f, 20.0f, H_UAV, 0.0f),
                ref_rx((double)P_JAM, 2.5, 20.0, (double)H_UAV), RTOL_POW, 0.0);
}

static void test_jammer_interference_uav(void **state) {
  /* UAV jammer at 30 m, typical UAV at 50 m: h = 20 m. */
  for (int i = 0; i <= 1500; i++) {
    float d = (float)i * 0.1f;
    double ref = ref_rx((double)P_JAM, 2.0, (double)d, 20.0);
    float got = uavjam_jammer_interference_w(P_JAM, 2.0f, d, H_UAV, H_UAV_JAMMER);
    assert_rclose(got, ref, RTOL_A2, 0.0);
    /* |H_V - H_J|: a jammer 20 m above is the same as 20 m below. */
    assert_true(got == uavjam_jammer_interference_w(P_JAM, 2.0f, d, H_UAV, 70.0f));
  }
  /* Overhead, the UAV jammer is (50/20)^2 = 6.25 times stronger than a ground one. */
  double r = (double)uavjam_jammer_interference_w(P_JAM, 2.0f, 0.0f, H_UAV, H_UAV_JAMMER) /
             (double)uavjam_jammer_interference_w(P_JAM, 2.0f, 0.0f, H_UAV, 0.0f);
  assert_rclose(r, 6.25, 2 * RTOL_A2, 0.0);
  /* Same altitude: in the antenna null. */
  assert_true(uavjam_jammer_interference_w(P_JAM, 2.0f, 10.0f, H_UAV, H_UAV) == 0.0f);
  /* The weaker UAV jammer of the paper, 1e-4 W, alpha 2.5. */
  assert_rclose(uavjam_jammer_interference_w(1e-4f, 2.5f, 12.0f, H_UAV, H_UAV_JAMMER),
                ref_rx((double)1e-4f, 2.5, 12.0, 20.0), RTOL_POW, 0.0);
}

/* ---------------------------------------------------------------- SINR, rates */

static void test_sinr(void **state) {
  uint32_t s = 1;
  for (int i = 0; i < 20000; i++) {
    float rx = 1e-9f + 1e-5f * frand_state_unit(&s);
    float n = 1e-7f + 1e-6f * frand_state_unit(&s);
    float in = 2e-6f * frand_state_unit(&s);
    double ref = (double)rx / ((double)n + (double)in);
    assert_rclose(uavjam_sinr(rx, n, in), ref, 3e-7, 0.0);
  }
  assert_true(uavjam_sinr(1e-6f, 0.0f, 0.0f) == 0.0f);
  assert_true(uavjam_sinr(1e-6f, -1e-6f, 0.0f) == 0.0f);
  assert_true(uavjam_sinr(1e-6f, 1e-6f, -2e-6f) == 0.0f);
  assert_true(uavjam_sinr(1e-6f, -1e-6f, -1e-6f) == 0.0f);
  assert_true(uavjam_sinr(0.0f, NOISE, 0.0f) == 0.0f);
}

static void test_sinr_scenarios(void **state) {
  const double h = (double)H_UAV, pn = (double)P_NODE, nz = (double)NOISE, pj = (double)P_JAM;
  /* Node directly below, no jammer: peak SINR P / (H^2 N) = 4.0. */
  float rx0 = uavjam_rx_power_w(P_NODE, ALPHA, 0.0f, H_UAV);
  double ref0 = pn / (h * h) / nz;
  assert_rclose(uavjam_sinr(rx0, NOISE, 0.0f), ref0, 2e-6, 0.0);
  assert_close(ref0, 4.0, 1e-6);
  /* Ground jammer directly under the node (and the UAV). */
  float ig = uavjam_jammer_interference_w(P_JAM, ALPHA, 0.0f, H_UAV, 0.0f);
  double refg = (pn / (h * h)) / (nz + pj / (h * h));
  float sg = uavjam_sinr(rx0, NOISE, ig);
  assert_rclose(sg, refg, 2e-6, 0.0);
  assert_true(sg >= THR); /* thin margin: 3.53 */
  assert_true(uavjam_rate_eff(sg, THR) > 0.0f);
  assert_true(uavjam_rate_eff(sg, THR_HST) == 0.0f); /* HST threshold refuses it */
  /* UAV jammer at 30 m directly overhead the node: h_J = 20 m, much stronger. */
  float iu = uavjam_jammer_interference_w(P_JAM, ALPHA, 0.0f, H_UAV, H_UAV_JAMMER);
  double refu = (pn / (h * h)) / (nz + pj / 400.0);
  float su = uavjam_sinr(rx0, NOISE, iu);
  assert_rclose(su, refu, 2e-6, 0.0);
  assert_true(su < THR);
  assert_true(uavjam_rate_eff(su, THR) == 0.0f);
  /* A general geometry: node 12 m away, ground jammer 25 m away, UAV jammer 40 m away. */
  float rx = uavjam_rx_power_w(P_NODE, ALPHA, 12.0f, H_UAV);
  float i1 = uavjam_jammer_interference_w(P_JAM, ALPHA, 25.0f, H_UAV, 0.0f);
  float i2 = uavjam_jammer_interference_w(P_JAM, ALPHA, 40.0f, H_UAV, H_UAV_JAMMER);
  assert_rclose(uavjam_sinr(rx, NOISE, i1), ref_rx(pn, 2, 12, h) / (nz + ref_rx(pj, 2, 25, h)),
                3e-6, 0.0);
  assert_rclose(uavjam_sinr(rx, NOISE, i2), ref_rx(pn, 2, 12, h) / (nz + ref_rx(pj, 2, 40, 20)),
                3e-6, 0.0);
}

static void test_rate_max(void **state) {
  for (int i = 0; i <= 24000; i++) {
    float s = (float)pow(10.0, -6.0 + 12.0 * (double)i / 24000.0);
    double ref = log2(1.0 + (double)s);
    double got = (double)uavjam_rate_max(s);
    /* log2 accuracy plus the rounding of 1 + s in float. */
    if (!(fabs(got - ref) <= 1e-6 * ref + 4e-7))
      fail_msg("rate_max(%.9g) = %.9g, want %.9g", (double)s, got, ref);
  }
  assert_close(uavjam_rate_max(1.0f), 1.0, 4e-7);
  assert_close(uavjam_rate_max(3.0f), 2.0, 1e-6);
  assert_close(uavjam_rate_max(THR), log2(1.0 + (double)THR), 1e-6);
  assert_true(uavjam_rate_max(0.0f) == 0.0f);
  assert_true(uavjam_rate_max(-0.0f) == 0.0f);
  assert_true(uavjam_rate_max(-0.5f) == 0.0f); /* not log2(0.5) = -1 */
  assert_true(uavjam_rate_max(-1.0f) == 0.0f);
  assert_true(uavjam_rate_max(-5.0f) == 0.0f);
}

static void test_rate_eff_threshold(void **state) {
  static const float thrs[] = {THR, THR_HST, 1.0f, 10.0f};
  for (size_t j = 0; j < sizeof thrs / sizeof thrs[0]; j++) {
    float t = thrs[j];
    /* Exactly at the threshold counts as reliable. */
    float at = uavjam_rate_eff(t, t);
    assert_true(at > 0.0f);
    assert_close(at, log2(1.0 + (double)t), 1e-6 * log2(1.0 + (double)t) + 4e-7);
    assert_true(at == uavjam_rate_max(t));
    /* One ulp below: nothing. */
    assert_true(uavjam_rate_eff(nextafterf(t, 0.0f), t) == 0.0f);
    /* Above: the maximum rate. */
    float above = nextafterf(t, 100.0f);
    assert_true(uavjam_rate_eff(above, t) == uavjam_rate_max(above));
    assert_close(uavjam_rate_eff(2.0f * t, t), log2(1.0 + 2.0 * (double)t),
                 1e-6 * log2(1.0 + 2.0 * (double)t) + 4e-7);
    assert_true(uavjam_rate_eff(0.5f * t, t) == 0.0f);
    assert_true(uavjam_rate_eff(0.0f, t) == 0.0f);
  }
}

/* ---------------------------------------------------------------- reliable radius */

/* Checks uavjam_reliable_radius_m against the closed form. The tolerance is on
 * d^2 + h^2 (1e-5 relative), i.e. on the SINR at the radius (about 1.5e-5),
 * not on d, which is ill-conditioned when the disc is small. */
static float check_radius(float p, float alpha, float h, float thr, float in_w) {
  double a;
  double d2 = ref_radius_sq((double)p, (double)alpha, (double)h, (double)thr, (double)in_w, &a);
  double tol = 1e-5 * a;
  float got = uavjam_reliable_radius_m(p, alpha, h, thr, in_w);
  if (got == -1.0f) {
    if (!(d2 < tol))
      fail_msg("reliable_radius(%g, %g, %g, %g, %g) = -1, want %.7g", (double)p, (double)alpha,
               (double)h, (double)thr, (double)in_w, sqrt(d2));
  } else {
    double g2 = (double)got * (double)got;
    if (!(got >= 0.0f) || !(d2 > -tol) || !(fabs(g2 - fmax(d2, 0.0)) <= tol))
      fail_msg("reliable_radius(%g, %g, %g, %g, %g) = %.7g, want %.7g", (double)p, (double)alpha,
               (double)h, (double)thr, (double)in_w, (double)got, d2 >= 0 ? sqrt(d2) : -1.0);
  }
  return got;
}

static void test_reliable_radius_no_jammer(void **state) {
  double a;
  double d2 = ref_radius_sq((double)P_NODE, 2.0, (double)H_UAV, (double)THR, (double)NOISE, &a);
  double ref = sqrt(d2);
  assert_close(ref, 15.3, 0.05); /* DESIGN.md: "about 15.3 m" */
  float r = check_radius(P_NODE, ALPHA, H_UAV, THR, NOISE);
  assert_close(r, ref, 2e-3);
  /* At the returned radius the channel functions give exactly the threshold. */
  float s = uavjam_sinr(uavjam_rx_power_w(P_NODE, ALPHA, r, H_UAV), NOISE, 0.0f);
  assert_rclose(s, THR, 5e-5, 0.0);
  /* Inside the disc data flows, outside it does not. */
  float s_in = uavjam_sinr(uavjam_rx_power_w(P_NODE, ALPHA, r - 0.05f, H_UAV), NOISE, 0.0f);
  float s_out = uavjam_sinr(uavjam_rx_power_w(P_NODE, ALPHA, r + 0.05f, H_UAV), NOISE, 0.0f);
  assert_true(uavjam_rate_eff(s_in, THR) > 0.0f);
  assert_true(uavjam_rate_eff(s_out, THR) == 0.0f);
  /* HST threshold 3.9: about 6.5 m. */
  double d2h = ref_radius_sq((double)P_NODE, 2.0, (double)H_UAV, (double)THR_HST, (double)NOISE, &a);
  assert_close(sqrt(d2h), 6.5, 0.1);
  float rh = check_radius(P_NODE, ALPHA, H_UAV, THR_HST, NOISE);
  assert_close(rh, sqrt(d2h), 2e-3);
  assert_rclose(uavjam_sinr(uavjam_rx_power_w(P_NODE, ALPHA, rh, H_UAV), NOISE, 0.0f), THR_HST,
                5e-5, 0.0);
}

static void test_reliable_radius_ground_jammer(void **state) {
  const double h = (double)H_UAV;
  float r_free = check_radius(P_NODE, ALPHA, H_UAV, THR, NOISE);
  /* 1e-3/3 W ground jammer directly under the node; interference with the UAV overhead. */
  float in_under = (float)((double)NOISE + (double)P_JAM / (h * h));
  float r = check_radius(P_NODE, ALPHA, H_UAV, THR, in_under);
  double a;
  double ref = sqrt(ref_radius_sq((double)P_NODE, 2.0, h, (double)THR, (double)in_under, &a));
  assert_close(r, ref, 3e-3);
  assert_true(r > 0.0f);
  assert_true(r < 5.0f);
  assert_true(r < r_free / 3.0f);
  /* Constant interference at its overhead value is the conservative case: flying
   * out to r, the UAV also moves away from the jammer, so the true SINR is >= T. */
  float i_at_r = uavjam_jammer_interference_w(P_JAM, ALPHA, r, H_UAV, 0.0f);
  float s = uavjam_sinr(uavjam_rx_power_w(P_NODE, ALPHA, r, H_UAV), NOISE, i_at_r);
  assert_true((double)s >= (double)THR * (1.0 - 5e-5));
  /* Node 30 m from the jammer: "8 to 11 m" in DESIGN.md. */
  float in_30 = (float)((double)NOISE + ref_rx((double)P_JAM, 2.0, 30.0, h));
  float r30 = check_radius(P_NODE, ALPHA, H_UAV, THR, in_30);
  assert_true(r30 > 8.0f && r30 < 11.0f);
  assert_true(r30 > r && r30 < r_free);
}

static void test_reliable_radius_general_alpha(void **state) {
  /* alpha = 2.5, UAV 20 m above the nodes (peak SINR 5.59): about 11.1 m. */
  const float alpha = 2.5f, h = 20.0f;
  double a;
  double ref = sqrt(ref_radius_sq((double)P_NODE, 2.5, 20.0, (double)THR, (double)NOISE, &a));
  assert_true(ref > 10.0 && ref < 12.0);
  float r = check_radius(P_NODE, alpha, h, THR, NOISE);
  assert_close(r, ref, 2e-3);
  float s = uavjam_sinr(uavjam_rx_power_w(P_NODE, alpha, r, h), NOISE, 0.0f);
  assert_rclose(s, THR, 1e-4, 0.0);
  /* Not the alpha = 2 answer. */
  assert_true(fabs((double)r - (double)check_radius(P_NODE, 2.0f, h, THR, NOISE)) > 1.0);
  /* alpha = 3 at 10 m (peak 10) and alpha = 3.5 at 8 m (peak 6.9): discs. */
  assert_true(check_radius(P_NODE, 3.0f, 10.0f, THR, NOISE) > 0.0f);
  assert_true(check_radius(P_NODE, 3.5f, 8.0f, THR, NOISE) > 0.0f);
}

static void test_reliable_radius_sweep(void **state) {
  /* Dense sweep of thresholds, heights and interference levels, alpha 2 and 2.5. */
  static const float alphas[] = {2.0f, 2.5f};
  static const float hs[] = {10.0f, 20.0f, 35.0f, 50.0f, 80.0f};
  long n_disc = 0, n_none = 0;
  for (size_t ia = 0; ia < 2; ia++)
    for (size_t ih = 0; ih < sizeof hs / sizeof hs[0]; ih++)
      for (int it = 0; it <= 20; it++)
        for (int ii = 0; ii <= 60; ii++) {
          float thr = 1.0f + 0.25f * (float)it;
          float in_w = (float)(1e-7 * pow(10.0, (double)ii / 20.0));
          float r = check_radius(P_NODE, alphas[ia], hs[ih], thr, in_w);
          if (r > 0.0f) n_disc++;
          if (r == -1.0f) n_none++;
        }
  assert_true(n_disc > 1000 && n_none > 1000); /* both regimes covered */
}

static void test_reliable_radius_below_threshold(void **state) {
  /* Peak SINR 4.0 < 4.5. */
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, 4.5f, NOISE) == -1.0f);
  /* 1e-3/2 W ground jammer under the node: peak 3.33 < 3.5. */
  float in_strong = (float)((double)NOISE + 0.5e-3 / 2500.0);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, THR, in_strong) == -1.0f);
  /* alpha = 2.5 at 50 m: peak 0.57. */
  assert_true(uavjam_reliable_radius_m(P_NODE, 2.5f, H_UAV, THR, NOISE) == -1.0f);
  /* UAV jammer at 30 m overhead: peak 2.18. */
  float in_uav = (float)((double)NOISE + (double)P_JAM / 400.0);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, THR, in_uav) == -1.0f);
  /* No power, or no height (antenna null): no disc. */
  assert_true(uavjam_reliable_radius_m(0.0f, ALPHA, H_UAV, THR, NOISE) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, 0.0f, THR, NOISE) == -1.0f);
  /* Arguments outside the domain. */
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, THR, 0.0f) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, THR, -1e-6f) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, THR, NAN) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, NAN, NOISE) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, H_UAV, -1.0f, NOISE) == -1.0f);
  assert_true(uavjam_reliable_radius_m(NAN, ALPHA, H_UAV, THR, NOISE) == -1.0f);
  assert_true(uavjam_reliable_radius_m(-P_NODE, ALPHA, H_UAV, THR, NOISE) == -1.0f);
  assert_true(uavjam_reliable_radius_m(P_NODE, ALPHA, NAN, THR, NOISE) == -1.0f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_path_loss_alpha2),
      cmocka_unit_test(test_path_loss_general_alpha),
      cmocka_unit_test(test_antenna_gain),
      cmocka_unit_test(test_rx_power),
      cmocka_unit_test(test_jammer_interference_ground),
      cmocka_unit_test(test_jammer_interference_uav),
      cmocka_unit_test(test_sinr),
      cmocka_unit_test(test_sinr_scenarios),
      cmocka_unit_test(test_rate_max),
      cmocka_unit_test(test_rate_eff_threshold),
      cmocka_unit_test(test_reliable_radius_no_jammer),
      cmocka_unit_test(test_reliable_radius_ground_jammer),
      cmocka_unit_test(test_reliable_radius_general_alpha),
      cmocka_unit_test(test_reliable_radius_sweep),
      cmocka_unit_test(test_reliable_radius_below_threshold),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
