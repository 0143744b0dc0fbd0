/* The onboard node's logic without a network: every faulty-message rule of
 * firmware_sim/README.md, fed encoded LCM bytes directly. CMocka suite (TAP output with
 * CMOCKA_MESSAGE_OUTPUT=TAP); each test starts from a fresh core. Built in the release and
 * the ASan/UBSan variants (every truncation of every message type is fed). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "node_core.h"
#include "registry.h"
#include "ujlcm_mission_t.h"
#include "wire.h"

/* One rule of the node: fails the test with the rule's name and the condition. */
#define check(cond, name)                                     \
  do {                                                        \
    if (!(cond)) fail_msg("%s [%s]", name, #cond);            \
  } while (0)

typedef struct {
  int count;
  ujlcm_command_t last;
} sink_t;
static void emit(void *user, const ujlcm_command_t *c) {
  sink_t *s = (sink_t *)user;
  s->count++;
  s->last = *c;
}

static uint8_t buf[1 << 16];

static size_t enc_mission(int64_t eid, const char *policy, int32_t n_nodes) {
  static float pos[UAVJAM_MAX_NODES + 8][2], data[UAVJAM_MAX_NODES + 8];
  static float *rows[UAVJAM_MAX_NODES + 8];
  /* The no-fly zones of none_d100's operating envelope: uavjam_init refuses a mission with others. */
  const uavjam_envelope_t *env = uavjam_policy_find("none_d100")->envelope;
  float nmin[UAVJAM_MAX_NFZ][2], nmax[UAVJAM_MAX_NFZ][2];
  float *pmin[UAVJAM_MAX_NFZ], *pmax[UAVJAM_MAX_NFZ];
  ujlcm_mission_t m;
  int k;
  memset(&m, 0, sizeof m);
  for (k = 0; k < (int)env->n_nfz && k < UAVJAM_MAX_NFZ; ++k) {
    nmin[k][0] = env->nfz_m[4 * k + 0];
    nmin[k][1] = env->nfz_m[4 * k + 1];
    nmax[k][0] = env->nfz_m[4 * k + 2];
    nmax[k][1] = env->nfz_m[4 * k + 3];
    pmin[k] = nmin[k];
    pmax[k] = nmax[k];
  }
  m.n_nfz = k;
  for (k = 0; k < UAVJAM_MAX_NODES + 8; ++k) {
    pos[k][0] = -30.0f + 6.0f * (float)k;
    pos[k][1] = 20.0f;
    data[k] = 10.0f;
    rows[k] = pos[k];
  }
  m.utime = 1000;
  m.seq = 1;
  m.episode_id = eid;
  m.policy = (char *)(uintptr_t)policy;
  m.n_nodes = n_nodes;
  m.node_pos_m = rows;
  m.node_data = data;
  m.dest_m[0] = 40.0f;
  m.dest_m[1] = 40.0f;
  m.arrival_radius_m = 2.5f;
  m.deadline_s = 100.0f;
  m.sinr_threshold = 3.5f;
  m.dt_s = 1.0f;
  m.vmax_mps = 3.0f;
  m.max_turn_rad = 1.0471976f;
  m.n_speeds = 4;
  m.n_headings = 9;
  m.radius_m = 1.5f;
  m.sensing_radius_m = 25.0f;
  m.nfz_min_m = pmin;
  m.nfz_max_m = pmax;
  m.layout = 0;
  return (size_t)ujlcm_mission_t_encode(buf, 0, sizeof buf, &m);
}

static size_t enc_sensor(int64_t eid, int64_t seq, int64_t utime, float t_s) {
  ujlcm_sensor_t s;
  ujlcm_neighbour_t nb[1];
  memset(&s, 0, sizeof s);
  memset(nb, 0, sizeof nb);
  nb[0].pos_m[0] = -35.0f;
  nb[0].pos_m[1] = -30.0f;
  nb[0].radius_m = 1.5f;
  s.utime = utime;
  s.seq = seq;
  s.episode_id = eid;
  s.t_s = t_s;
  s.pos_m[0] = -40.0f + t_s;
  s.pos_m[1] = -40.0f;
  s.heading_rad = 0.7f;
  s.n_neighbours = 1;
  s.neighbours = nb;
  return (size_t)ujlcm_sensor_t_encode(buf, 0, sizeof buf, &s);
}

static size_t enc_radio(int64_t eid, int64_t seq, int64_t utime, int32_t n_nodes, float in_w) {
  static float rsrp[UAVJAM_MAX_NODES + 8];
  ujlcm_radio_t r;
  int k;
  for (k = 0; k < UAVJAM_MAX_NODES + 8; ++k) rsrp[k] = 1e-6f * (float)(k + 1);
  memset(&r, 0, sizeof r);
  r.utime = utime;
  r.seq = seq;
  r.episode_id = eid;
  r.n_nodes = n_nodes;
  r.rsrp_w = rsrp;
  r.in_w = in_w;
  r.rx_node = -1;
  return (size_t)ujlcm_radio_t_encode(buf, 0, sizeof buf, &r);
}

static ujn_core_t core;
static sink_t sink;

static void fresh(int64_t max_age_us, int64_t pair_timeout_us) {
  ujn_options_t o;
  memset(&o, 0, sizeof o);
  o.model = uavjam_policy_find("none_d100");
  o.policy_name = "none_d100";
  o.max_age_us = max_age_us;
  o.pair_timeout_us = pair_timeout_us;
  memset(&sink, 0, sizeof sink);
  ujn_init(&core, &o, emit, &sink);
}

#define EID 77
#define NN 6
static void mission(void) { size_t n = enc_mission(EID, "none_d100", NN); ujn_handle(&core, UJN_MISSION, buf, n, 0); }
static void sensor(int64_t seq, int64_t ut) { size_t n = enc_sensor(EID, seq, ut, (float)seq); ujn_handle(&core, UJN_SENSOR, buf, n, ut); }
static void radio(int64_t seq, int64_t ut) { size_t n = enc_radio(EID, seq, ut, NN, 1e-6f); ujn_handle(&core, UJN_RADIO, buf, n, ut); }
static void pair(int64_t seq, int64_t ut) { sensor(seq, ut); radio(seq, ut); }

static void test_registry(void **state) {
  (void)state;
  check(uavjam_policy_find("none_d100") != NULL, "policy none_d100 is in the registry");
}

/* Admission and pairing: before a mission, duplicates, retransmissions, order, gaps, utime. */
static void test_pairing(void **state) {
  (void)state;
  fresh(1000000000, 0); /* max age 1000 s: the utime checks on, nothing late */
  pair(0, 10);
  check(sink.count == 0 && core.n.no_mission == 2, "reports before any mission: dropped, counted no_mission");
  mission();
  check(core.flying && core.n.missions == 1 && core.status_dirty, "mission accepted (uavjam_init), status due");
  mission();
  check(core.n.mission_dup == 1 && core.n.missions == 1, "repeated mission: ignored, mission_dup");
  pair(0, 20);
  check(sink.count == 1 && sink.last.seq == 0 && (sink.last.node_flags & UJLCM_COMMAND_T_NODE_STEPPED) &&
            !(sink.last.flags & UAVJAM_CMD_SAFE) && core.n.steps == 1,
        "matched pair: one uavjam_step, one command");
  radio(1, 30);
  check(sink.count == 0 + 1 && core.pr.has, "radio first: held until its sensor comes");
  sensor(1, 31);
  check(sink.count == 2 && sink.last.seq == 1 && core.n.steps == 2, "then its sensor: stepped");
  sensor(1, 32);
  check(sink.count == 2 && core.n.duplicate == 1, "one half of the last pair again: duplicate, no step, no command");
  radio(1, 33);
  check(sink.count == 3 && sink.last.seq == 1 && sink.last.node_flags == UJLCM_COMMAND_T_NODE_RESENT &&
            core.n.resent == 1 && core.n.steps == 2,
        "both halves again (host retransmission): the last command re-published, no step");
  pair(0, 40);
  check(sink.count == 3 && core.n.out_of_order == 2, "an older pair: out_of_order for each half, no step");
  sensor(2, 50);
  sensor(2, 51);
  check(core.n.duplicate == 3 && core.ps.has, "the same pending half twice: the second is a duplicate");
  sensor(3, 52);
  check(core.n.unpaired == 1 && core.ps.seq == 3, "a newer sensor supersedes the unpaired one: unpaired");
  radio(2, 53);
  check(core.n.out_of_order == 3 && sink.count == 3, "radio for the superseded seq: out_of_order");
  radio(3, 54);
  check(sink.count == 4 && sink.last.seq == 3 && core.n.seq_gap == 1, "pair 3 after 1: stepped, seq_gap");
  pair(4, 45);
  check(sink.count == 4 && core.n.utime_backwards == 1, "pair whose utime went back: dropped, utime_backwards");
  {
    size_t k = enc_sensor(EID + 1, 5, 60, 5.0f);
    ujn_handle(&core, UJN_SENSOR, buf, k, 60);
    check(core.n.no_mission == 3, "report of another episode: no_mission");
  }
}

/* Refused by libuavjam: in_w = 0 -> safe hover, counted, context unchanged. */
static void test_refused(void **state) {
  size_t n;
  int64_t before;
  (void)state;
  fresh(1000000000, 0);
  mission();
  before = core.n.steps;
  sensor(5, 70);
  n = enc_radio(EID, 5, 70, NN, 0.0f);
  ujn_handle(&core, UJN_RADIO, buf, n, 70);
  check(sink.count == 1 && (sink.last.flags & UAVJAM_CMD_SAFE) && sink.last.action == 0 &&
            (sink.last.node_flags & UJLCM_COMMAND_T_NODE_SAFE_REFUSED) && core.n.refused == 1 && core.n.steps == before,
        "pair refused by libuavjam: its safe hover published, refused counted");
  sensor(6, 80);
  n = enc_radio(EID, 6, 80, NN + 1, 1e-6f);
  ujn_handle(&core, UJN_RADIO, buf, n, 80);
  check(sink.count == 2 && (sink.last.flags & UAVJAM_CMD_SAFE) && core.n.refused == 2,
        "radio with the wrong node count: refused by libuavjam, safe hover");
  pair(7, 90);
  check(sink.count == 3 && !(sink.last.flags & UAVJAM_CMD_SAFE) && core.n.steps == before + 1,
        "the next good pair steps normally");
}

/* Invalid counts and malformed bytes never reach the decoder nor change the state. */
static void test_malformed(void **state) {
  size_t n, cut;
  (void)state;
  fresh(1000000000, 0);
  mission();
  n = enc_radio(EID, 8, 100, UAVJAM_MAX_NODES + 1, 1e-6f);
  ujn_handle(&core, UJN_RADIO, buf, n, 100);
  check(core.n.invalid == 1 && !core.pr.has, "radio with n_nodes > UAVJAM_MAX_NODES: invalid");
  n = enc_radio(EID, 8, 100, NN, 1e-6f);
  buf[32] = 0xff; buf[33] = 0xff; buf[34] = 0xff; buf[35] = 0xfe; /* n_nodes = -2 */
  ujn_handle(&core, UJN_RADIO, buf, n, 100);
  check(core.n.malformed == 1, "radio with a negative n_nodes: malformed (never decoded)");
  n = enc_radio(EID, 8, 100, NN, 1e-6f);
  buf[32] = 0x40; /* n_nodes = 2^30: would overflow the generated decoder's size arithmetic */
  ujn_handle(&core, UJN_RADIO, buf, n, 100);
  check(core.n.malformed == 2, "radio with n_nodes = 2^30: malformed");
  n = enc_sensor(EID, 8, 100, 8.0f);
  buf[0] ^= 0x01;
  ujn_handle(&core, UJN_SENSOR, buf, n, 100);
  check(core.n.malformed == 3, "sensor with a wrong fingerprint: malformed");
  n = enc_sensor(EID, 8, 100, 8.0f);
  ujn_handle(&core, UJN_SENSOR, buf, n + 3, 100);
  check(core.n.malformed == 4, "sensor with trailing bytes: malformed");
  {
    int64_t m0 = core.n.malformed, inv0 = core.n.invalid, total = 0;
    int kind;
    for (kind = 0; kind < 3; ++kind) {
      n = kind == 0 ? enc_mission(EID, "none_d100", NN) : kind == 1 ? enc_sensor(EID, 9, 110, 9.0f)
                                                                 : enc_radio(EID, 9, 110, NN, 1e-6f);
      for (cut = 0; cut < n; ++cut) {
        uint8_t *copy = (uint8_t *)malloc(cut ? cut : 1);
        memcpy(copy, buf, cut);
        ujn_handle(&core, (ujn_kind_t)kind, copy, cut, 110);
        free(copy);
        total++;
      }
    }
    check(core.n.malformed - m0 == total && core.n.invalid == inv0 && core.flying && core.episode_id == EID,
          "every truncation of mission, sensor and radio: malformed, nothing else changes");
  }
  {
    int64_t m0 = core.n.malformed;
    unsigned seed = 12345u;
    int k, j;
    for (k = 0; k < 2000; ++k) {
      size_t len = (size_t)(rand_r(&seed) % 300);
      for (j = 0; j < (int)len; ++j) buf[j] = (uint8_t)rand_r(&seed);
      ujn_handle(&core, (ujn_kind_t)(k % 3), buf, len, 120);
    }
    check(core.n.malformed - m0 == 2000, "2000 random byte strings: all malformed");
  }
  pair(9, 130);
  check(sink.count == 1 && sink.last.seq == 9 && !(sink.last.flags & UAVJAM_CMD_SAFE),
        "after all that the node steps the next pair");
}

/* An LCM string with a NUL inside: its length says more than C sees, so "none_d100\0..." would
 * pass for none_d100. Malformed, for the mission's policy and the status's. */
static uint8_t *find(uint8_t *hay, size_t n, const char *needle) {
  const size_t k = strlen(needle);
  size_t i;
  for (i = 0; i + k <= n; ++i)
    if (memcmp(hay + i, needle, k) == 0) return hay + i;
  return NULL;
}

static void test_embedded_nul(void **state) {
  ujlcm_mission_t m;
  ujlcm_node_status_t st;
  uint8_t b2[4096];
  size_t n;
  int len;
  (void)state;
  fresh(1000000000, 0);
  n = enc_mission(EID, "none_d100", NN);
  check(ujw_check_mission(buf, n) == UJW_OK, "the encoder's mission passes");
  (void)ujlcm_mission_t_decode(buf, 0, (int)n, &m);
  {
    /* the same mission with a policy string of 18 characters and its NUL, then a NUL at byte 9 */
    char *keep = m.policy;
    uint8_t *p;
    m.policy = (char *)(uintptr_t)"none_d100xtrailing";
    n = (size_t)ujlcm_mission_t_encode(buf, 0, sizeof buf, &m);
    m.policy = keep;
    p = find(buf, n, "none_d100xtrailing");
    check(p != NULL && p[18] == 0, "policy string found in the encoding");
    p[9] = 0; /* "none_d100\0trailing\0": the length still 19 */
  }
  ujlcm_mission_t_decode_cleanup(&m);
  check(ujw_check_mission(buf, n) == UJW_MALFORMED, "mission whose policy has a NUL before its end: malformed");
  ujn_handle(&core, UJN_MISSION, buf, n, 10);
  check(core.n.malformed == 1 && !core.flying && core.n.missions == 0,
        "the node drops it as malformed (it is not a mission for none_d100)");
  ujn_status(&core, 1, 2, &st);
  st.policy = (char *)(uintptr_t)"none_d100xtrailing";
  len = ujlcm_node_status_t_encode(b2, 0, sizeof b2, &st);
  check(len > 0 && ujw_check_status(b2, (size_t)len) == UJW_OK, "the encoder's status passes");
  {
    uint8_t *p = find(b2, (size_t)len, "none_d100xtrailing");
    check(p != NULL, "status policy found in the encoding");
    p[9] = 0;
  }
  check(ujw_check_status(b2, (size_t)len) == UJW_MALFORMED, "status whose policy has a NUL before its end: malformed");
  mission();
  check(core.flying && core.n.missions == 1, "then the real mission is accepted");
}

/* Missions the node refuses: another policy, values libuavjam refuses, too many nodes. */
static void test_missions(void **state) {
  size_t n;
  int64_t nm0;
  (void)state;
  fresh(1000000000, 0);
  mission();
  n = enc_mission(EID + 5, "some_other_policy", NN);
  ujn_handle(&core, UJN_MISSION, buf, n, 140);
  check(core.n.mission_refused == 1 && !core.flying, "mission for another policy: refused, node waits for a mission");
  nm0 = core.n.no_mission;
  pair(10, 150);
  check(sink.count == 0 && core.n.no_mission == nm0 + 2, "reports after a refused mission: no_mission");
  n = enc_mission(EID + 6, "", NN);
  ujn_handle(&core, UJN_MISSION, buf, n, 160);
  check(core.flying && core.n.missions == 2, "mission with no policy name: accepted (the node's policy flies it)");
  n = enc_mission(EID + 8, "", 0);
  ujn_handle(&core, UJN_MISSION, buf, n, 165);
  check(core.n.mission_refused == 2 && !core.flying,
        "mission with no nodes: outside the policy's operating envelope (uavjam_init), mission_refused");
  {
    ujlcm_mission_t m;
    n = enc_mission(EID + 7, "", NN);
    (void)ujlcm_mission_t_decode(buf, 0, (int)n, &m);
    m.deadline_s = -1.0f;
    n = (size_t)ujlcm_mission_t_encode(buf, 0, sizeof buf, &m);
    ujlcm_mission_t_decode_cleanup(&m);
    ujn_handle(&core, UJN_MISSION, buf, n, 170);
    check(core.n.mission_refused == 3 && !core.flying, "mission libuavjam refuses (deadline < 0): mission_refused");
  }
  n = enc_mission(EID, "none_d100", UAVJAM_MAX_NODES + 1);
  ujn_handle(&core, UJN_MISSION, buf, n, 180);
  check(core.n.invalid == 1, "mission with too many nodes: invalid");
}

/* Late reports, the pair timeout, times at the ends of int64, and the status message. */
static void test_late_and_timeout(void **state) {
  size_t n;
  (void)state;
  fresh(1000, 500);
  mission();
  sensor(0, 0);
  n = enc_radio(EID, 0, 0, NN, 1e-6f);
  ujn_handle(&core, UJN_RADIO, buf, n, 5000);
  check(core.n.late == 1 && sink.count == 0, "radio received 5 ms after its utime (max age 1 ms): late, dropped");
  check(ujn_next_deadline(&core) == 500, "pending sensor: deadline at reception + pair timeout");
  ujn_tick(&core, 400);
  check(sink.count == 0, "tick before the pair timeout: nothing");
  ujn_tick(&core, 501);
  check(sink.count == 1 && sink.last.seq == 0 && (sink.last.flags & UAVJAM_CMD_SAFE) &&
            (sink.last.node_flags & UJLCM_COMMAND_T_NODE_SAFE_MISSING) && core.n.pair_timeout == 1 && core.n.steps == 0,
        "half pair expired: safe hover for its seq, pair_timeout, no step");
  check(ujn_next_deadline(&core) == INT64_MAX, "nothing pending: no deadline");
  pair(1, 600);
  check(sink.count == 2 && sink.last.seq == 1 && core.n.steps == 1, "next pair steps");

  /* times from the wire at the ends of int64: no overflow (UBSan), defined outcome */
  {
    int64_t late0 = core.n.late;
    size_t k = enc_sensor(EID, 2, INT64_MIN, 2.0f);
    ujn_handle(&core, UJN_SENSOR, buf, k, 700);
    k = enc_sensor(EID, 2, INT64_MAX, 2.0f);
    ujn_handle(&core, UJN_SENSOR, buf, k, 700);
    k = enc_sensor(EID, 2, 700 + 5000, 2.0f);
    ujn_handle(&core, UJN_SENSOR, buf, k, 700);
    check(core.n.late - late0 == 3 && !core.ps.has, "utime INT64_MIN, INT64_MAX, 5 ms in the future: late (outside max age)");
    k = enc_sensor(EID, 2, 700, 2.0f);
    ujn_handle(&core, UJN_SENSOR, buf, k, INT64_MAX);
    check(core.n.late - late0 == 4, "reception time INT64_MAX (a crafted log): late, no overflow");
    ujn_tick(&core, INT64_MIN);
    ujn_tick(&core, INT64_MAX);
    check(ujn_next_deadline(&core) == INT64_MAX, "ticks at the ends of int64: nothing pending, no overflow");
  }
  {
    ujlcm_node_status_t st;
    ujn_status(&core, 1, 2, &st);
    check(st.steps == 1 && st.pair_timeout == 1 && st.late == 5 && st.state == UJLCM_NODE_STATUS_T_STATE_FLYING &&
              st.episode_id == EID && strcmp(st.policy, "none_d100") == 0,
          "status message carries the counters");
  }
}

/* node_flags: a bit set. Exactly one of STEPPED, SAFE_MISSING, SAFE_REFUSED says how a command
 * was made; a command published again for a host retransmission has RESENT in place of STEPPED
 * (no step this time) and keeps SAFE_MISSING or SAFE_REFUSED (it is still that safe hover). */
static void test_resent_flags(void **state) {
  size_t n;
  (void)state;
  fresh(1000, 500);
  mission();
  pair(0, 10);
  check(sink.last.node_flags == UJLCM_COMMAND_T_NODE_STEPPED, "a stepped command: STEPPED alone");
  pair(0, 20);
  check(sink.count == 2 && sink.last.node_flags == UJLCM_COMMAND_T_NODE_RESENT && core.n.resent == 1,
        "that pair again: RESENT alone (no step this time)");
  sensor(1, 30);
  ujn_tick(&core, 531);
  check(sink.count == 3 && sink.last.node_flags == UJLCM_COMMAND_T_NODE_SAFE_MISSING, "half pair expired: SAFE_MISSING alone");
  radio(1, 540);
  sensor(1, 541);
  radio(1, 542);
  check(sink.count == 4 && core.n.resent == 2 && (sink.last.flags & UAVJAM_CMD_SAFE) &&
            sink.last.node_flags == (UJLCM_COMMAND_T_NODE_SAFE_MISSING | UJLCM_COMMAND_T_NODE_RESENT),
        "the expired pair retransmitted: the safe hover again, SAFE_MISSING | RESENT");
  sensor(2, 600);
  n = enc_radio(EID, 2, 600, NN, 0.0f);
  ujn_handle(&core, UJN_RADIO, buf, n, 600);
  check(sink.count == 5 && sink.last.node_flags == UJLCM_COMMAND_T_NODE_SAFE_REFUSED, "refused pair: SAFE_REFUSED alone");
  sensor(2, 610);
  n = enc_radio(EID, 2, 600, NN, 0.0f);
  ujn_handle(&core, UJN_RADIO, buf, n, 610);
  check(sink.count == 6 && core.n.resent == 3 && (sink.last.flags & UAVJAM_CMD_SAFE) &&
            sink.last.node_flags == (UJLCM_COMMAND_T_NODE_SAFE_REFUSED | UJLCM_COMMAND_T_NODE_RESENT),
        "the refused pair retransmitted: SAFE_REFUSED | RESENT");
}

/* The node's own messages: what the encoder writes passes the check, every truncation fails. */
static void test_encoders(void **state) {
  ujlcm_node_status_t st;
  uint8_t b2[4096];
  int len, cut2, bad = 0;
  (void)state;
  fresh(1000, 500);
  mission();
  pair(0, 10);
  check(sink.count == 1, "a command to encode");
  ujn_status(&core, 1, 2, &st);
  len = ujlcm_node_status_t_encode(b2, 0, sizeof b2, &st);
  for (cut2 = 0; cut2 < len; ++cut2) bad += ujw_check_status(b2, (size_t)cut2) != UJW_MALFORMED;
  check(len > 0 && ujw_check_status(b2, (size_t)len) == UJW_OK && bad == 0,
        "status: the encoder's bytes pass the check, every truncation is malformed");
  len = ujlcm_command_t_encode(b2, 0, sizeof b2, &sink.last);
  for (cut2 = 0, bad = 0; cut2 < len; ++cut2) bad += ujw_check_command(b2, (size_t)cut2) != UJW_MALFORMED;
  check(len > 0 && ujw_check_command(b2, (size_t)len) == UJW_OK && bad == 0,
        "command: the encoder's bytes pass the check, every truncation is malformed");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_registry),     cmocka_unit_test(test_pairing),
      cmocka_unit_test(test_refused),      cmocka_unit_test(test_malformed),
      cmocka_unit_test(test_embedded_nul), cmocka_unit_test(test_missions),
      cmocka_unit_test(test_late_and_timeout), cmocka_unit_test(test_resent_flags),
      cmocka_unit_test(test_encoders),
  };
  return cmocka_run_group_tests_name("node_core", tests, NULL, NULL);
}
