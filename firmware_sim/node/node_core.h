/**
 * @file node_core.h
 * @brief The onboard node's logic, without I/O: LCM bytes in, commands and status out.
 *
 * The node process (node_main.c) feeds it what it receives, with the reception
 * time; the replay tool (firmware_sim/node/replay.c) feeds it a log's events with the
 * log's timestamps. Both therefore take the same decisions on the same input.
 * Every faulty input has one defined outcome and one counter (firmware_sim/README.md):
 * nothing is ever stepped twice, out of order, or for another episode.
 */
#ifndef UJ_NODE_CORE_H
#define UJ_NODE_CORE_H

#include <stddef.h>
#include <stdint.h>

#include "uavjam/uavjam.h"
#include "ujlcm_command_t.h"
#include "ujlcm_node_status_t.h"
#include "ujlcm_radio_t.h"
#include "ujlcm_sensor_t.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { UJN_MISSION = 0, UJN_SENSOR = 1, UJN_RADIO = 2 } ujn_kind_t;

/** Counters (published in ujlcm_node_status_t; the fields have the same meaning). */
typedef struct {
  int64_t steps, missions, mission_refused, mission_dup, malformed, invalid, no_mission, duplicate,
      out_of_order, late, utime_backwards, unpaired, pair_timeout, resent, refused, seq_gap,
      publish_failed;
} ujn_counters_t;

typedef struct {
  int has;
  int64_t seq, utime, recv_us;
} ujn_pending_t;

typedef struct ujn_core ujn_core_t;
/** Called for every command the node publishes (the core owns the message). */
typedef void (*ujn_emit_fn)(void *user, const ujlcm_command_t *cmd);

typedef struct {
  const uavjam_model_t *model; /**< NULL: hover only (UAVJAM_CMD_NO_POLICY) */
  const char *policy_name;     /**< compared with mission_t.policy when that is not empty */
  int64_t max_age_us;          /**< a report older than this at reception is late; 0: off */
  int64_t pair_timeout_us;     /**< half a pair waits at most this long; 0: forever */
} ujn_options_t;

struct ujn_core {
  ujn_options_t opt;
  ujn_emit_fn emit;
  void *user;
  uavjam_ctx_t ctx;
  int flying;
  int64_t episode_id, last_seq, last_utime;
  ujn_pending_t ps, pr;                /* pending sensor, pending radio */
  uavjam_sensor_t sensor;
  uavjam_radio_t radio;
  int resend_mask;                     /* halves of the last pair seen again (1 sensor, 2 radio) */
  int has_last;
  ujlcm_command_t last;                /* the last command, for a repeated pair */
  ujn_counters_t n;
  int status_dirty;                    /* a mission changed: publish a status now */
};

void ujn_init(ujn_core_t *core, const ujn_options_t *opt, ujn_emit_fn emit, void *user);

/** Options from the command-line form uj_node and lcm_replay share, so that a replay configures
 *  the core exactly as the node did: `policy` names a committed header in the policy registry
 *  ("none": fly without a model; the string must outlive the options), times in milliseconds.
 *  @return 0, or -1 if no policy of that name is registered (opt is then zeroed). */
int ujn_options_from(ujn_options_t *opt, const char *policy, long max_age_ms, long pair_timeout_ms);

/** One received message of the given kind; now_us is the reception time. */
void ujn_handle(ujn_core_t *core, ujn_kind_t kind, const void *buf, size_t len, int64_t now_us);

/** Expire a half pair older than the pair timeout (publishes a safe hover for it). */
void ujn_tick(ujn_core_t *core, int64_t now_us);

/** Earliest time ujn_tick has something to do, or INT64_MAX. */
int64_t ujn_next_deadline(const ujn_core_t *core);

/** Fill a status message (policy points into the options; no allocation). */
void ujn_status(const ujn_core_t *core, int64_t utime, int64_t seq, ujlcm_node_status_t *st);

#ifdef __cplusplus
}
#endif

#endif
