/**
 * @file proc.h
 * @brief What the LCM processes (uj_node, uj_host, lcm_replay) share around their loops:
 *        the stop flag set by SIGINT/SIGTERM, the wall clock of message utimes, the usage text.
 *
 * C99 with POSIX (sigaction, clock_gettime); usable from C++ (extern "C").
 */
#ifndef UJ_LCM_PROC_H
#define UJ_LCM_PROC_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Installs handlers for SIGINT and SIGTERM that only set the stop flag (no SA_RESTART: a
 *  blocking select returns EINTR, so a loop sees the flag at once).
 *  @return 0, or -1 if sigaction failed (errno set). */
int ujp_catch_stop(void);

/** Nonzero once SIGINT or SIGTERM arrived after ujp_catch_stop (async-signal-safe to read). */
int ujp_stop_requested(void);

/** Wall clock (CLOCK_REALTIME) in microseconds since the epoch: what every message's utime
 *  carries and what a receiver compares it with. */
int64_t ujp_wall_us(void);

/** Writes `text` (the whole usage message, "usage: PROG ..." first) to stderr.
 *  @return rc, so that `return ujp_usage(USAGE, 2);` ends a main. */
int ujp_usage(const char *text, int rc);

#ifdef __cplusplus
}
#endif

#endif
