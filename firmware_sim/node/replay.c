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
#include "proc.h"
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

static const char USAGE[] =
    "usage: lcm_replay LOG [--policy NAME|none] [--max-age-ms MS] [--pair-timeout-ms MS] [--quiet]\n";

/* The command line; what is not given comes from the log (defaults_from_log). */
typedef struct {
  const char *path, *policy;
  long max_age_ms, pair_ms;
  int quiet, policy_set, age_set, pair_set;
} args_t;

/* The replay's state over the second pass of the log. */
typedef struct {
  replay_t r;        /* replayed commands not yet compared */
  ujn_core_t core;   /* the node's logic, fed the log's events */
  int64_t seen_eid[MAXEP]; /* episodes whose mission is in the log */
  int n_seen;
  long long events, compared, skipped, missions, reports;
  int64_t gap_eid[2], gap_seq[2]; /* last logged sensor / radio (episode, seq) */
  char why[256];
} state_t;

/* 0, or 2 after printing the usage. */
static int parse_args(int argc, char **argv, args_t *a) {
  int i;
  memset(a, 0, sizeof *a);
  a->max_age_ms = 1000;
  a->pair_ms = 500;
  for (i = 1; i < argc; ++i) {
    const char *s = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(s, "--policy") && v) a->policy = v, a->policy_set = 1, ++i;
    else if (!strcmp(s, "--max-age-ms") && v) a->max_age_ms = strtol(v, NULL, 10), a->age_set = 1, ++i;
    else if (!strcmp(s, "--pair-timeout-ms") && v) a->pair_ms = strtol(v, NULL, 10), a->pair_set = 1, ++i;
    else if (!strcmp(s, "--quiet")) a->quiet = 1;
    else if (s[0] != '-' && !a->path) a->path = s;
    else return ujp_usage(USAGE, 2);
  }
  if (!a->path) {
    fprintf(stderr, "lcm_replay: no log given\n");
    return 2;
  }
  return 0;
}

/* First pass: the policy the log's first mission names, and the options of the node from its
 * first status message (unless given on the command line). 0, or 2 if the log cannot be read. */
static int defaults_from_log(args_t *a) {
  static char from_log[257];
  int have_status = 0;
  lcm_eventlog_event_t *ev;
  lcm_eventlog_t *log = lcm_eventlog_create(a->path, "r");
  if (!log) {
    fprintf(stderr, "lcm_replay: cannot open %s\n", a->path);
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
      if (!a->age_set) a->max_age_ms = st.max_age_ms;
      if (!a->pair_set) a->pair_ms = st.pair_timeout_ms;
      ujlcm_node_status_t_decode_cleanup(&st);
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  if (!a->policy_set) a->policy = from_log[0] ? from_log : "none_d100";
  return 0;
}

static int seen(const state_t *s, int64_t eid) {
  int k, known = 0;
  for (k = 0; k < s->n_seen; ++k) known |= s->seen_eid[k] == eid;
  return known;
}

/* A logged mission: its episode is known from here on; the core gets it. */
static void on_mission_event(state_t *s, const lcm_eventlog_event_t *ev) {
  ujlcm_mission_t m;
  s->missions++;
  if (ujw_check_mission(ev->data, (size_t)ev->datalen) == UJW_OK &&
      ujlcm_mission_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
    if (!seen(s, m.episode_id) && s->n_seen < MAXEP) s->seen_eid[s->n_seen++] = m.episode_id;
    ujlcm_mission_t_decode_cleanup(&m);
  }
  ujn_handle(&s->core, UJN_MISSION, ev->data, (size_t)ev->datalen, ev->timestamp);
}

/* A logged sensor or radio report: a seq that skips ahead within the episode means the logger
 * lost datagrams (3); else the core gets it (0). */
static int on_report_event(state_t *s, const lcm_eventlog_event_t *ev) {
  const char *ch = ev->channel;
  const int is_s = ch[3] == 'S', k = is_s ? 0 : 1;
  int64_t eid = 0, seq = -1;
  int rc = 0;
  s->reports++;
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
    if (eid == s->gap_eid[k] && seq > s->gap_seq[k] + 1) {
      printf("lcm_replay: log incomplete at event %lld: %s of episode %lld jumps from seq %lld to %lld "
             "(the logger lost datagrams); cannot replay past it\n",
             (long long)ev->eventnum, ch, (long long)eid, (long long)s->gap_seq[k], (long long)seq);
      rc = 3;
    }
    if (eid != s->gap_eid[k] || seq > s->gap_seq[k]) s->gap_eid[k] = eid, s->gap_seq[k] = seq;
  }
  if (rc == 0) ujn_handle(&s->core, is_s ? UJN_SENSOR : UJN_RADIO, ev->data, (size_t)ev->datalen, ev->timestamp);
  return rc;
}

/* A logged command, compared with the oldest replayed one: 0 equal (or its mission was before
 * the log), 1 a difference, 3 the log lost datagrams. *stop_now: 3 found while comparing, end at
 * once (no overflow report). */
static int on_command_event(state_t *s, const lcm_eventlog_event_t *ev, int *stop_now) {
  replay_t *r = &s->r;
  ujlcm_command_t logged;
  qcmd_t *mine;
  const char *d;
  int rc = 0;
  if (ujw_check_command(ev->data, (size_t)ev->datalen) != UJW_OK ||
      ujlcm_command_t_decode(ev->data, 0, ev->datalen, &logged) < 0) {
    printf("lcm_replay: event %lld: logged command does not decode\n", (long long)ev->eventnum);
    return 1;
  }
  if (!seen(s, logged.episode_id)) {
    s->skipped++; /* its mission was sent before the log started */
  } else if (r->count == 0 && !(s->gap_eid[0] == logged.episode_id && s->gap_seq[0] >= logged.seq &&
                                s->gap_eid[1] == logged.episode_id && s->gap_seq[1] >= logged.seq)) {
    printf("lcm_replay: log incomplete at event %lld: command for episode %lld seq %lld logged without "
           "its sensor and radio reports (the logger lost datagrams); cannot replay past it\n",
           (long long)ev->eventnum, (long long)logged.episode_id, (long long)logged.seq);
    rc = 3;
  } else if (r->count == 0) {
    printf("lcm_replay: first difference at event %lld: logged command (episode %lld seq %lld) "
           "has no replayed counterpart\n",
           (long long)ev->eventnum, (long long)logged.episode_id, (long long)logged.seq);
    rc = 1;
  } else if ((mine = &r->fifo[r->head])->cmd.episode_id == logged.episode_id && mine->cmd.seq < logged.seq) {
    printf("lcm_replay: log incomplete at event %lld: no logged command for episode %lld seq %lld "
           "(the logger lost datagrams); cannot replay past it\n",
           (long long)ev->eventnum, (long long)mine->cmd.episode_id, (long long)mine->cmd.seq);
    rc = 3;
    *stop_now = 1;
  } else {
    d = diff(&logged, &mine->cmd, s->why, sizeof s->why);
    s->compared++;
    if (d) {
      printf("lcm_replay: first difference at event %lld (command %lld, episode %lld seq %lld): %s\n",
             (long long)ev->eventnum, s->compared, (long long)logged.episode_id, (long long)logged.seq, d);
      rc = 1;
    }
    r->head = (r->head + 1) % QCAP;
    r->count--;
  }
  ujlcm_command_t_decode_cleanup(&logged);
  return rc;
}

/* Second pass: every event through the core, every logged command compared. 0, 1, 2 or 3. */
static int replay_log(const args_t *a, state_t *s) {
  lcm_eventlog_event_t *ev;
  int rc = 0, stop_now = 0;
  lcm_eventlog_t *log = lcm_eventlog_create(a->path, "r");
  if (!log) {
    fprintf(stderr, "lcm_replay: cannot open %s\n", a->path);
    return 2;
  }
  while (rc == 0 && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
    const char *ch = ev->channel;
    s->events++;
    ujn_tick(&s->core, ev->timestamp);
    if (!strcmp(ch, "UJ_MISSION")) on_mission_event(s, ev);
    else if (!strcmp(ch, "UJ_SENSOR") || !strcmp(ch, "UJ_RADIO")) rc = on_report_event(s, ev);
    else if (!strcmp(ch, "UJ_COMMAND")) rc = on_command_event(s, ev, &stop_now);
    lcm_eventlog_free_event(ev);
    if (stop_now) break;
    if (s->r.overflow) {
      printf("lcm_replay: replayed commands with no logged counterpart (more than %d pending)\n", QCAP);
      rc = 1;
    }
  }
  lcm_eventlog_destroy(log);
  return rc;
}

/* After the log: replayed commands left over, nothing compared; the summary line. */
static int conclude(const args_t *a, const state_t *s, int rc) {
  const replay_t *r = &s->r;
  if (rc == 0 && r->count > 0) {
    printf("lcm_replay: first difference: %d replayed command(s) after the last logged one (episode %lld seq %lld)\n",
           r->count, (long long)r->fifo[r->head].cmd.episode_id, (long long)r->fifo[r->head].cmd.seq);
    rc = 1;
  }
  if (rc == 0 && s->compared == 0) {
    printf("lcm_replay: no command to compare in %s\n", a->path);
    rc = 1;
  }
  if (!a->quiet || rc == 0) {
    printf("lcm_replay: %s (policy %s, max age %ld ms, pair timeout %ld ms): %lld events, %lld missions, %lld reports, %lld commands compared%s, %lld skipped "
           "(mission before the log); node: %lld steps, %lld malformed, %lld duplicate, %lld out of order\n",
           a->path, a->policy, a->max_age_ms, a->pair_ms, s->events, s->missions, s->reports, s->compared,
           rc == 0 ? " bit-identical" : "", s->skipped, (long long)s->core.n.steps, (long long)s->core.n.malformed,
           (long long)s->core.n.duplicate, (long long)s->core.n.out_of_order);
  }
  return rc;
}

int main(int argc, char **argv) {
  static state_t s;
  args_t a;
  ujn_options_t opt;
  int rc = parse_args(argc, argv, &a);
  if (rc != 0) return rc;
  if ((rc = defaults_from_log(&a)) != 0) return rc;
  if (ujn_options_from(&opt, a.policy, a.max_age_ms, a.pair_ms) != 0) {
    fprintf(stderr, "lcm_replay: unknown policy '%s'\n", a.policy);
    return 2;
  }
  ujn_init(&s.core, &opt, emit, &s.r);
  s.gap_seq[0] = s.gap_seq[1] = -1;
  rc = replay_log(&a, &s);
  if (rc == 2) return rc;
  return conclude(&a, &s, rc);
}
