/* Structural check of ujlcm messages (see wire.h). The field walk mirrors the
 * .lcm files in firmware_sim/lcmtypes/; tests/lcm checks it accepts every message
 * lcm-gen's encoder writes and refuses truncations and bad sizes. */
#include "wire.h"

#include <string.h>

#include "uavjam/uavjam.h"
#include "ujlcm_command_t.h"
#include "ujlcm_mission_t.h"
#include "ujlcm_node_status_t.h"
#include "ujlcm_radio_t.h"
#include "ujlcm_sensor_t.h"

typedef struct {
  const uint8_t *p;
  size_t len, pos;
  int bad;
} cur_t;

static void skip(cur_t *c, size_t n) {
  if (c->bad || n > c->len - c->pos) {
    c->bad = 1;
    return;
  }
  c->pos += n;
}

static uint64_t rd_be(cur_t *c, size_t n) {
  uint64_t v = 0;
  size_t i;
  if (c->bad || n > c->len - c->pos) {
    c->bad = 1;
    return 0;
  }
  for (i = 0; i < n; ++i) v = (v << 8) | c->p[c->pos + i];
  c->pos += n;
  return v;
}

static int64_t rd_i64(cur_t *c) { return (int64_t)rd_be(c, 8); }
static int32_t rd_i32(cur_t *c) { return (int32_t)(uint32_t)rd_be(c, 4); }

static cur_t start(const void *buf, size_t len, int64_t hash) {
  cur_t c;
  c.p = (const uint8_t *)buf;
  c.len = buf ? len : 0;
  c.pos = 0;
  c.bad = buf == NULL || len > 1u << 20;
  if (rd_i64(&c) != hash) c.bad = 1;
  return c;
}

/* A dimension read from the wire: malformed if the rest cannot hold it, invalid if
 * it is outside [0, max]. */
static int dim(cur_t *c, int64_t n, int64_t max, size_t elem_bytes, int *invalid) {
  if (c->bad) return 0;
  if (n < 0 || (uint64_t)n * elem_bytes > c->len - c->pos) { /* cannot even be there */
    c->bad = 1;
    return 0;
  }
  skip(c, (size_t)n * elem_bytes);
  if (n > max) {
    *invalid = 1;
    return 0;
  }
  return 1;
}

static int finish(const cur_t *c, int invalid) {
  if (c->bad || c->pos != c->len) return UJW_MALFORMED;
  return invalid ? UJW_INVALID : UJW_OK;
}

/* An LCM string: int32 length including the NUL, the bytes, the NUL; at most 256. A NUL
 * before the last byte is malformed: C would read a shorter string than the wire carries
 * ("none_d100\0..." passing for none_d100). */
static void string(cur_t *c) {
  const int32_t slen = rd_i32(c);
  if (!c->bad && (slen < 1 || slen > 256 || (size_t)slen > c->len - c->pos)) c->bad = 1;
  if (!c->bad && c->p[c->pos + (size_t)slen - 1] != 0) c->bad = 1;
  if (!c->bad && memchr(c->p + c->pos, 0, (size_t)slen - 1) != NULL) c->bad = 1;
  if (!c->bad) skip(c, (size_t)slen);
}

int ujw_check_mission(const void *buf, size_t len) {
  int inv = 0;
  cur_t c = start(buf, len, __ujlcm_mission_t_get_hash());
  int32_t n;
  skip(&c, 5 * 8); /* utime seq episode_id seed episode */
  string(&c);      /* policy */
  n = rd_i32(&c);
  (void)dim(&c, n, UAVJAM_MAX_NODES, 8 + 4, &inv); /* node_pos_m[n][2], node_data[n] */
  skip(&c, 8 + 6 * 4 + 2 * 4 + 2 * 4);             /* dest .. sensing_radius_m */
  n = rd_i32(&c);
  (void)dim(&c, n, UAVJAM_MAX_NFZ, 16, &inv); /* nfz_min_m[n][2], nfz_max_m[n][2] */
  skip(&c, 4);                                /* layout */
  return finish(&c, inv);
}

int ujw_check_sensor(const void *buf, size_t len) {
  int inv = 0;
  cur_t c = start(buf, len, __ujlcm_sensor_t_get_hash());
  skip(&c, 3 * 8 + 4 + 8 + 8 + 4); /* utime seq episode_id t_s pos vel heading */
  (void)dim(&c, rd_i32(&c), UAVJAM_MAX_NEIGHBOURS, 5 * 4, &inv);
  skip(&c, 1 + 8 + 8); /* jammer_seen, pos, vel */
  return finish(&c, inv);
}

int ujw_check_radio(const void *buf, size_t len) {
  int inv = 0;
  cur_t c = start(buf, len, __ujlcm_radio_t_get_hash());
  skip(&c, 3 * 8);
  (void)dim(&c, rd_i32(&c), UAVJAM_MAX_NODES, 4, &inv);
  skip(&c, 4 + 4 + 4); /* in_w rx_node rx_data */
  return finish(&c, inv);
}

int ujw_check_command(const void *buf, size_t len) {
  int inv = 0;
  cur_t c = start(buf, len, __ujlcm_command_t_get_hash());
  skip(&c, 3 * 8 + 8 + 8 + 4 + 7 * 4); /* ids, vel, heading_unit, heading_rad, action..node_flags */
  return finish(&c, inv);
}

int ujw_check_status(const void *buf, size_t len) {
  cur_t c = start(buf, len, __ujlcm_node_status_t_get_hash());
  skip(&c, 3 * 8);       /* utime seq episode_id */
  string(&c);            /* policy */
  skip(&c, 3 * 4 + 18 * 8); /* max_age_ms pair_timeout_ms state, last_seq .. publish_failed */
  return finish(&c, 0);
}
