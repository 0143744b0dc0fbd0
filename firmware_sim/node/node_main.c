/* uj_node: the onboard process. LCM in (UJ_MISSION, UJ_SENSOR, UJ_RADIO), one
 * uavjam_step per matched sensor + radio pair, LCM out (UJ_COMMAND, UJ_NODE_STATUS).
 * Waits are bounded (select on lcm_get_fileno with a timeout): no busy loop.
 * The decisions are in node_core.c; firmware_sim/README.md has the table. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>

#include <lcm/lcm.h>

#include "node_core.h"
#include "proc.h"
#include "registry.h"

typedef struct {
  lcm_t *lcm;
  ujn_core_t core;
  int verbose;
} node_t;

static void emit(void *user, const ujlcm_command_t *cmd) {
  node_t *n = (node_t *)user;
  ujlcm_command_t m = *cmd;
  m.utime = ujp_wall_us();
  if (ujlcm_command_t_publish(n->lcm, "UJ_COMMAND", &m) != 0) n->core.n.publish_failed++;
}

static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  node_t *n = (node_t *)user;
  ujn_kind_t kind = strcmp(channel, "UJ_SENSOR") == 0   ? UJN_SENSOR
                    : strcmp(channel, "UJ_RADIO") == 0  ? UJN_RADIO
                                                        : UJN_MISSION;
  ujn_handle(&n->core, kind, rbuf->data, rbuf->data_size, rbuf->recv_utime);
}

static void publish_status(node_t *n, int64_t *seq) {
  ujlcm_node_status_t st;
  ujn_status(&n->core, ujp_wall_us(), (*seq)++, &st);
  if (ujlcm_node_status_t_publish(n->lcm, "UJ_NODE_STATUS", &st) != 0) n->core.n.publish_failed++;
  n->core.status_dirty = 0;
}

static const char USAGE[] =
    "usage: uj_node [--lcm-url URL] [--policy NAME|none] [--max-age-ms MS] [--pair-timeout-ms MS]\n"
    "               [--status-period-ms MS] [--list-policies]\n"
    "  defaults: LCM default URL ($LCM_DEFAULT_URL), policy none_d100, max age 1000 ms (0: off),\n"
    "  pair timeout 500 ms (0: off), status every 1000 ms\n";

int main(int argc, char **argv) {
  const char *url = NULL, *policy = "none_d100";
  long max_age_ms = 1000, pair_ms = 500, status_ms = 1000;
  int i, rc = 0;
  static node_t n;
  ujn_options_t opt;
  int64_t status_seq = 0, next_status;
  int fd;

  for (i = 1; i < argc; ++i) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--lcm-url") && v) url = v, ++i;
    else if (!strcmp(a, "--policy") && v) policy = v, ++i;
    else if (!strcmp(a, "--max-age-ms") && v) max_age_ms = strtol(v, NULL, 10), ++i;
    else if (!strcmp(a, "--pair-timeout-ms") && v) pair_ms = strtol(v, NULL, 10), ++i;
    else if (!strcmp(a, "--status-period-ms") && v) status_ms = strtol(v, NULL, 10), ++i;
    else if (!strcmp(a, "--list-policies")) {
      uint32_t k;
      for (k = 0; k < uavjam_policy_count(); ++k) printf("%s\n", uavjam_policy_name_at(k));
      return 0;
    } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      return ujp_usage(USAGE, 0);
    } else {
      return ujp_usage(USAGE, 2);
    }
  }
  if (status_ms < 10) status_ms = 10;
  if (ujn_options_from(&opt, policy, max_age_ms, pair_ms) != 0) {
    fprintf(stderr, "uj_node: unknown policy '%s' (--list-policies)\n", policy);
    return 2;
  }
  ujn_init(&n.core, &opt, emit, &n);

  n.lcm = lcm_create(url);
  if (!n.lcm) {
    fprintf(stderr, "uj_node: lcm_create(%s) failed\n", url ? url : "default");
    return 1;
  }
  lcm_subscribe(n.lcm, "UJ_MISSION", on_raw, &n);
  lcm_subscribe(n.lcm, "UJ_SENSOR", on_raw, &n);
  lcm_subscribe(n.lcm, "UJ_RADIO", on_raw, &n);
  fd = lcm_get_fileno(n.lcm);

  (void)ujp_catch_stop();

  fprintf(stderr, "uj_node: policy %s, listening on UJ_MISSION, UJ_SENSOR, UJ_RADIO\n",
          opt.model ? policy : "none (hover)");
  publish_status(&n, &status_seq);
  next_status = ujp_wall_us() + status_ms * 1000;
  while (!ujp_stop_requested()) {
    int64_t now = ujp_wall_us(), deadline = ujn_next_deadline(&n.core), wait;
    fd_set fds;
    struct timeval tv;
    int r;
    if (next_status < deadline) deadline = next_status;
    wait = deadline - now;
    if (wait < 0) wait = 0;
    if (wait > status_ms * 1000) wait = status_ms * 1000;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    tv.tv_sec = (time_t)(wait / 1000000);
    tv.tv_usec = (suseconds_t)(wait % 1000000);
    r = select(fd + 1, &fds, NULL, NULL, &tv);
    if (r < 0 && errno != EINTR) {
      perror("uj_node: select");
      rc = 1;
      break;
    }
    if (r > 0 && FD_ISSET(fd, &fds) && lcm_handle(n.lcm) != 0) {
      fprintf(stderr, "uj_node: lcm_handle failed\n");
      rc = 1;
      break;
    }
    now = ujp_wall_us();
    ujn_tick(&n.core, now);
    if (n.core.status_dirty || now >= next_status) {
      publish_status(&n, &status_seq);
      if (now >= next_status) next_status = now + status_ms * 1000;
    }
  }
  publish_status(&n, &status_seq);
  {
    const ujn_counters_t *c = &n.core.n;
    printf("uj_node: steps %lld missions %lld refused %lld malformed %lld invalid %lld no_mission %lld "
           "duplicate %lld out_of_order %lld late %lld unpaired %lld pair_timeout %lld resent %lld\n",
           (long long)c->steps, (long long)c->missions, (long long)c->refused, (long long)c->malformed,
           (long long)c->invalid, (long long)c->no_mission, (long long)c->duplicate,
           (long long)c->out_of_order, (long long)c->late, (long long)c->unpaired,
           (long long)c->pair_timeout, (long long)c->resent);
  }
  lcm_destroy(n.lcm);
  return rc;
}
