/* TDMA scheduler and data ledger (see sched.h). */
#include "uavjam/sched.h"

#include <string.h>

#include "uavjam/mathf.h"

int uavjam_schedule(const float *rsrp_w, const uint8_t *active, uint32_t n_nodes, float in_w,
                    int32_t *node_out, float *sinr_out) {
  uint32_t n;
  int32_t best = UAVJAM_NO_NODE;
  float best_p = 0.0f;
  if (!node_out) return UAVJAM_EINVAL;
  if (n_nodes > UAVJAM_MAX_NODES) return UAVJAM_ERANGE;
  if (n_nodes > 0u && (!rsrp_w || !active)) return UAVJAM_EINVAL;
  if (!uavjam_isfinitef(in_w)) return UAVJAM_ENONFINITE;
  if (!(in_w > 0.0f)) return UAVJAM_EINVAL;
  for (n = 0; n < n_nodes; ++n) {
    if (!uavjam_isfinitef(rsrp_w[n])) return UAVJAM_ENONFINITE;
    if (rsrp_w[n] < 0.0f) return UAVJAM_EINVAL;
  }
  /* SINR_n = rsrp_n / in_w has the same denominator for all nodes, so the
   * largest SINR is the largest received power; strict > keeps the lowest index on ties. */
  for (n = 0; n < n_nodes; ++n) {
    if (!active[n]) continue;
    if (best == UAVJAM_NO_NODE || rsrp_w[n] > best_p) {
      best = (int32_t)n;
      best_p = rsrp_w[n];
    }
  }
  *node_out = best;
  if (sinr_out) *sinr_out = best != UAVJAM_NO_NODE ? best_p / in_w : 0.0f;
  return UAVJAM_OK;
}

int uavjam_ledger_init(uavjam_ledger_t *ledger, const float *data, uint32_t n_nodes) {
  uint32_t n;
  if (!ledger) return UAVJAM_EINVAL;
  if (n_nodes > UAVJAM_MAX_NODES) return UAVJAM_ERANGE;
  if (n_nodes > 0u && !data) return UAVJAM_EINVAL;
  for (n = 0; n < n_nodes; ++n) {
    if (!uavjam_isfinitef(data[n])) return UAVJAM_ENONFINITE;
    if (data[n] < 0.0f) return UAVJAM_EINVAL;
  }
  memset(ledger, 0, sizeof *ledger);
  ledger->n_nodes = n_nodes;
  for (n = 0; n < n_nodes; ++n) {
    ledger->initial[n] = data[n];
    ledger->remaining[n] = data[n];
  }
  return UAVJAM_OK;
}

int uavjam_ledger_check(const uavjam_ledger_t *ledger, int32_t node, float amount) {
  if (!ledger) return UAVJAM_EINVAL;
  if (!uavjam_isfinitef(amount)) return UAVJAM_ENONFINITE;
  if (amount < 0.0f) return UAVJAM_EINVAL;
  if (node == UAVJAM_NO_NODE) return amount > 0.0f ? UAVJAM_EINVAL : UAVJAM_OK;
  if (node < 0 || (uint32_t)node >= ledger->n_nodes) return UAVJAM_ERANGE;
  return UAVJAM_OK;
}

int uavjam_ledger_apply(uavjam_ledger_t *ledger, int32_t node, float amount) {
  float r;
  int err = uavjam_ledger_check(ledger, node, amount);
  if (err != UAVJAM_OK) return err;
  if (node == UAVJAM_NO_NODE) return UAVJAM_OK;
  r = ledger->remaining[node] - amount;
  ledger->remaining[node] = r > 0.0f ? r : 0.0f;
  return UAVJAM_OK;
}

int uavjam_ledger_is_active(const uavjam_ledger_t *ledger, uint32_t n) {
  if (!ledger || n >= ledger->n_nodes) return 0;
  return ledger->remaining[n] > 0.0f;
}

uint32_t uavjam_ledger_n_active(const uavjam_ledger_t *ledger) {
  uint32_t n, k = 0;
  if (!ledger) return 0;
  for (n = 0; n < ledger->n_nodes; ++n) k += ledger->remaining[n] > 0.0f ? 1u : 0u;
  return k;
}

float uavjam_ledger_total_remaining(const uavjam_ledger_t *ledger) {
  uint32_t n;
  float s = 0.0f;
  if (!ledger) return 0.0f;
  for (n = 0; n < ledger->n_nodes; ++n) s += ledger->remaining[n];
  return s;
}
