/* The stop flag, the wall clock and the usage text of the LCM processes (see proc.h). */
#include "proc.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

int ujp_catch_stop(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGINT, &sa, NULL) != 0) return -1;
  return sigaction(SIGTERM, &sa, NULL) != 0 ? -1 : 0;
}

int ujp_stop_requested(void) { return g_stop != 0; }

int64_t ujp_wall_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

int ujp_usage(const char *text, int rc) {
  fputs(text, stderr);
  return rc;
}
