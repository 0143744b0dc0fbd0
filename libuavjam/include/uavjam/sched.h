/**
 * @file sched.h
 * @brief TDMA scheduling (paper eqs. 7-8) and the remaining-data ledger.
 *
 * The UAV talks to at most one node per step: the active node of largest SINR.
 * The SINR of node n is computed from the radio report as rsrp_w[n] / in_w,
 * where in_w is the measured interference-plus-noise.
 *
 * The ledger holds the data left at each node. It subtracts exactly the amount
 * the radio reports as received from a node (the world computes that amount with
 * the same rate function), clamped so it is never negative. A node is active
 * while its remaining data is > 0, silent afterwards. The world simulator keeps
 * its own copy of the same struct and applies the same calls, so both agree to
 * the bit.
 */
#ifndef UAVJAM_SCHED_H
#define UAVJAM_SCHED_H

#include "uavjam/config.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Pick the active node of largest SINR.
 * @param rsrp_w   received power per node (W), n_nodes entries, finite, >= 0.
 * @param active   1 for active nodes, 0 for silent ones, n_nodes entries.
 * @param n_nodes  number of nodes, 0..UAVJAM_MAX_NODES.
 * @param in_w     interference plus noise (W), finite, > 0.
 * @param node_out receives the node index (ties go to the lowest index), or
 *                 UAVJAM_NO_NODE if no node is active. Not written on error.
 * @param sinr_out if not NULL, receives the SINR of the chosen node (0 if none).
 * @return UAVJAM_OK, UAVJAM_EINVAL (NULL arrays or node_out, in_w <= 0, a
 *         negative rsrp), UAVJAM_ERANGE (n_nodes too large), UAVJAM_ENONFINITE.
 */
int uavjam_schedule(const float *rsrp_w, const uint8_t *active, uint32_t n_nodes, float in_w,
                    int32_t *node_out, float *sinr_out);

/** Remaining data per node, in the units of the rate (bit/Hz). Transparent; use the calls. */
typedef struct {
  uint32_t n_nodes;
  float initial[UAVJAM_MAX_NODES];
  float remaining[UAVJAM_MAX_NODES];
} uavjam_ledger_t;

/**
 * @brief Start a ledger with the initial data of each node.
 * @param data finite, >= 0, n_nodes entries (NULL allowed when n_nodes == 0).
 * @return UAVJAM_OK, UAVJAM_EINVAL, UAVJAM_ERANGE (n_nodes), UAVJAM_ENONFINITE;
 *         on error *ledger is left unchanged.
 */
int uavjam_ledger_init(uavjam_ledger_t *ledger, const float *data, uint32_t n_nodes);

/**
 * @brief Check that a radio report's reception can be applied, without changing anything.
 * @param node   index of the node the data came from, or UAVJAM_NO_NODE.
 * @param amount data received, finite, >= 0; must be 0 when node is UAVJAM_NO_NODE.
 * @return UAVJAM_OK or the error uavjam_ledger_apply would return.
 */
int uavjam_ledger_check(const uavjam_ledger_t *ledger, int32_t node, float amount);

/**
 * @brief Subtract a received amount: remaining = max(0, remaining - amount).
 * @return UAVJAM_OK; UAVJAM_EINVAL (NULL, negative amount, data with no node),
 *         UAVJAM_ERANGE (node index), UAVJAM_ENONFINITE. Nothing changes on error.
 */
int uavjam_ledger_apply(uavjam_ledger_t *ledger, int32_t node, float amount);

/** @brief 1 if node n still has data (remaining > 0), 0 if silent or out of range. */
int uavjam_ledger_is_active(const uavjam_ledger_t *ledger, uint32_t n);

/** @brief Number of active nodes. */
uint32_t uavjam_ledger_n_active(const uavjam_ledger_t *ledger);

/** @brief Sum of the remaining data over all nodes (summed in index order). */
float uavjam_ledger_total_remaining(const uavjam_ledger_t *ledger);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_SCHED_H */
