/* lcm_replay: feed a log's mission, sensor and radio messages through the onboard node's
 * logic (firmware_sim/node/node_core.c, libuavjam, the same policy) and compare every
 * command it produces with the command the node logged: bit-identical (all fields but
 * utime, which is the node's wall clock), or the first difference is reported.
 * Reads the log with the lcm_eventlog API: no network, no wall clock (the node's
 * reception time is taken from each event's log timestamp).
 * The policy is the one the log's missions name (mission_t.policy), else none_d100, and the
 * node's options those of its first status message in the log, unless given here.
 * Usage: lcm_replay LOG [--policy NAME|none] [--max-age-ms MS] [--pair-timeout-ms MS]
 *                       [--quiet]
 * Exit status: 0 identical, 1 a difference, 2 usage or log error, 3 the log is incomplete:
 * the host publishes every seq of an episode, so a sensor or radio seq that skips ahead
 * within an episode, or a replayed command whose logged counterpart is missing while later
 * ones are there, means the logger lost datagrams (UDP under load): such a log cannot
 * reproduce the node's state, and the replay says where instead of reporting a difference. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "node_core.h"
#include "registry.h"
#include "ujlcm_mission_t.h"
#include "ujlcm_node_status_t.h"
#include "wire.h"

#define QCAP 64

typedef struct {
  ujlcm_command_t cmd;
} qcmd_t;

typedef struct {
  qcmd_t fifo[QCAP];
  int head, count, overflow;
} replay_t;

static void emit(void *user, const ujlcm_command_t *cmd) {
  replay_t *r = (replay_t *)user;
  qcmd_t *slot;
  if (r->count == QCAP) {
    r->overflow = 1;
    return;
  }
  slot = &r->fifo[(r->head + r->count) % QCAP];
  slot->cmd = *cmd;
  r->count++;
}

static int feq(float a, float b) { return memcmp(&a, &b, sizeof a) == 0; }

/* First differing field, or NULL. */
static const char *diff(const ujlcm_command_t *a, const ujlcm_command_t *b, char *buf, size_t n) {
#define I64(f) if (a->f != b->f) { snprintf(buf, n, #f ": logged %lld, replayed %lld", (long long)a->f, (long long)b->f); return buf; }
#define I32(f) if (a->f != b->f) { snprintf(buf, n, #f ": logged %d, replayed %d", (int)a->f, (int)b->f); return buf; }
#define F32(f) if (!feq(a->f, b->f)) { snprintf(buf, n, #f ": logged %a, replayed %a", (double)a->f, (double)b->f); return buf; }
  I64(episode_id) I64(seq) F32(vel_mps[0]) F32(vel_mps[1]) F32(heading_unit[0]) F32(heading_unit[1])
  F32(heading_rad) I32(action) I32(sched_node) F32(q) F32(value) I32(flags) I32(status) I32(node_flags)
  return NULL;
#undef I64
#undef I32
#undef F32
}

#define MAXEP 4096

int main(int argc, char **argv) {
  const char *path = NULL, *policy = NULL;
  long max_age_ms = 1000, pair_ms = 500;
  int quiet = 0, i, policy_set = 0, age_set = 0, pair_set = 0, rc = 0;
  static replay_t r;
  static ujn_core_t core;
  static int64_t seen_eid[MAXEP];
  int n_seen = 0;
  long long events = 0, compared = 0, skipped = 0, missions = 0, reports = 0;
  lcm_eventlog_t *log;
  lcm_eventlog_event_t *ev;
  ujn_options_t opt;
  char why[256];
  int64_t gap_eid[2] = {0, 0}, gap_seq[2] = {-1, -1}; /* last logged sensor / radio (episode, seq) */

  for (i = 1; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--policy") && v) policy = v, policy_set = 1, ++i;
    else if (!strcmp(a, "--max-age-ms") && v) max_age_ms = strtol(v, NULL, 10), age_set = 1, ++i;
    else if (!strcmp(a, "--pair-timeout-ms") && v) pair_ms = strtol(v, NULL, 10), pair_set = 1, ++i;
    else if (!strcmp(a, "--quiet")) quiet = 1;
    else if (a[0] != '-' && !path) path = a;
    else {
      fprintf(stderr, "usage: lcm_replay LOG [--policy NAME|none] [--max-age-ms MS] [--pair-timeout-ms MS] "
                      "[--quiet]\n");
      return 2;
    }
  }
  if (!path) {
    fprintf(stderr, "lcm_replay: no log given\n");
    return 2;
  }
  static char from_log[257];
  {
    /* Defaults from the log: the policy the log's first mission names, and the options of
     * the node from its first status message (unless given on the command line). */
    int have_status = 0;
    log = lcm_eventlog_create(path, "r");
    if (!log) {
      fprintf(stderr, "lcm_replay: cannot open %s\n", path);
      return 2;
    }
    while ((!from_log[0] || !have_status) && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
      ujlcm_mission_t m;
      ujlcm_node_status_t st;
      if (!from_log[0] && !strcmp(ev->channel, "UJ_MISSION") &&
          ujw_check_mission(ev->data, (size_t)ev->datalen) == UJW_OK &&
          ujlcm_mission_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
        strncpy(from_log, m.policy, sizeof from_log - 1);
        ujlcm_mission_t_decode_cleanup(&m);
      } else if (!have_status && !strcmp(ev->channel, "UJ_NODE_STATUS") &&
                 ujw_check_status(ev->data, (size_t)ev->datalen) == UJW_OK &&
                 ujlcm_node_status_t_decode(ev->data, 0, ev->datalen, &st) >= 0) {
        have_status = 1;
        if (!age_set) max_age_ms = st.max_age_ms;
        if (!pair_set) pair_ms = st.pair_timeout_ms;
        ujlcm_node_status_t_decode_cleanup(&st);
      }
      lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if (!policy_set) policy = from_log[0] ? from_log : "none_d100";
  }
  if (ujn_options_from(&opt, policy, max_age_ms, pair_ms) != 0) {
    fprintf(stderr, "lcm_replay: unknown policy '%s'\n", policy);
    return 2;
  }
  ujn_init(&core, &opt, emit, &r);

  log = lcm_eventlog_create(path, "r");
  if (!log) {
    fprintf(stderr, "lcm_replay: cannot open %s\n", path);
    return 2;
  }
  while (rc == 0 && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
    const char *ch = ev->channel;
    events++;
    ujn_tick(&core, ev->timestamp);
    if (!strcmp(ch, "UJ_MISSION")) {
      ujlcm_mission_t m;
      missions++;
      if (ujw_check_mission(ev->data, (size_t)ev->datalen) == UJW_OK &&
          ujlcm_mission_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
        int k, known = 0;
        for (k = 0; k < n_seen; ++k) known |= seen_eid[k] == m.episode_id;
        if (!known && n_seen < MAXEP) seen_eid[n_seen++] = m.episode_id;
        ujlcm_mission_t_decode_cleanup(&m);
      }
      ujn_handle(&core, UJN_MISSION, ev->data, (size_t)ev->datalen, ev->timestamp);
    } else if (!strcmp(ch, "UJ_SENSOR") || !strcmp(ch, "UJ_RADIO")) {
      const int is_s = ch[3] == 'S', k = is_s ? 0 : 1;
      int64_t eid = 0, seq = -1;
      reports++;
      if (is_s && ujw_check_sensor(ev->data, (size_t)ev->datalen) == UJW_OK) {
        ujlcm_sensor_t m;
        if (ujlcm_sensor_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
          eid = m.episode_id, seq = m.seq;
          ujlcm_sensor_t_decode_cleanup(&m);
        }
      } else if (!is_s && ujw_check_radio(ev->data, (size_t)ev->datalen) == UJW_OK) {
        ujlcm_radio_t m;
        if (ujlcm_radio_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
          eid = m.episode_id, seq = m.seq;
          ujlcm_radio_t_decode_cleanup(&m);
        }
      }
      if (seq >= 0) {
        if (eid == gap_eid[k] && seq > gap_seq[k] + 1) {
          printf("lcm_replay: log incomplete at event %lld: %s of episode %lld jumps from seq %lld to %lld "
                 "(the logger lost datagrams); cannot replay past it\n",
                 (long long)ev->eventnum, ch, (long long)eid, (long long)gap_seq[k], (long long)seq);
          rc = 3;
        }
        if (eid != gap_eid[k] || seq > gap_seq[k]) gap_eid[k] = eid, gap_seq[k] = seq;
      }
      if (rc == 0) ujn_handle(&core, is_s ? UJN_SENSOR : UJN_RADIO, ev->data, (size_t)ev->datalen, ev->timestamp);
    } else if (!strcmp(ch, "UJ_COMMAND")) {
      ujlcm_command_t logged;
      int k, known = 0;
      if (ujw_check_command(ev->data, (size_t)ev->datalen) != UJW_OK ||
          ujlcm_command_t_decode(ev->data, 0, ev->datalen, &logged) < 0) {
        printf("lcm_replay: event %lld: logged command does not decode\n", (long long)ev->eventnum);
        rc = 1;
      } else {
        for (k = 0; k < n_seen; ++k) known |= seen_eid[k] == logged.episode_id;
        if (!known) {
          skipped++; /* its mission was sent before the log started */
        } else if (r.count == 0 && !(gap_eid[0] == logged.episode_id && gap_seq[0] >= logged.seq &&
                                     gap_eid[1] == logged.episode_id && gap_seq[1] >= logged.seq)) {
          printf("lcm_replay: log incomplete at event %lld: command for episode %lld seq %lld logged without "
                 "its sensor and radio reports (the logger lost datagrams); cannot replay past it\n",
                 (long long)ev->eventnum, (long long)logged.episode_id, (long long)logged.seq);
          rc = 3;
        } else if (r.count == 0) {
          printf("lcm_replay: first difference at event %lld: logged command (episode %lld seq %lld) "
                 "has no replayed counterpart\n",
                 (long long)ev->eventnum, (long long)logged.episode_id, (long long)logged.seq);
          rc = 1;
        } else {
          qcmd_t *mine = &r.fifo[r.head];
          const char *d;
          if (mine->cmd.episode_id == logged.episode_id && mine->cmd.seq < logged.seq) {
            printf("lcm_replay: log incomplete at event %lld: no logged command for episode %lld seq %lld "
                   "(the logger lost datagrams); cannot replay past it\n",
                   (long long)ev->eventnum, (long long)mine->cmd.episode_id, (long long)mine->cmd.seq);
            rc = 3;
            ujlcm_command_t_decode_cleanup(&logged);
            lcm_eventlog_free_event(ev);
            break;
          }
          d = diff(&logged, &mine->cmd, why, sizeof why);
          compared++;
          if (d) {
            printf("lcm_replay: first difference at event %lld (command %lld, episode %lld seq %lld): %s\n",
                   (long long)ev->eventnum, compared, (long long)logged.episode_id, (long long)logged.seq, d);
            rc = 1;
          }
          r.head = (r.head + 1) % QCAP;
          r.count--;
        }
        ujlcm_command_t_decode_cleanup(&logged);
      }
    }
    lcm_eventlog_free_event(ev);
    if (r.overflow) {
      printf("lcm_replay: replayed commands with no logged counterpart (more than %d pending)\n", QCAP);
      rc = 1;
    }
  }
  lcm_eventlog_destroy(log);
  if (rc == 0 && r.count > 0) {
    printf("lcm_replay: first difference: %d replayed command(s) after the last logged one (episode %lld seq %lld)\n",
           r.count, (long long)r.fifo[r.head].cmd.episode_id, (long long)r.fifo[r.head].cmd.seq);
    rc = 1;
  }
  if (rc == 0 && compared == 0) {
    printf("lcm_replay: no command to compare in %s\n", path);
    rc = 1;
  }
  if (!quiet || rc == 0) {
    printf("lcm_replay: %s (policy %s, max age %ld ms, pair timeout %ld ms): %lld events, %lld missions, %lld reports, %lld commands compared%s, %lld skipped "
           "(mission before the log); node: %lld steps, %lld malformed, %lld duplicate, %lld out of order\n",
           path, policy, max_age_ms, pair_ms, events, missions, reports, compared, rc == 0 ? " bit-identical" : "", skipped,
           (long long)core.n.steps, (long long)core.n.malformed, (long long)core.n.duplicate,
           (long long)core.n.out_of_order);
  }
  return rc;
}
