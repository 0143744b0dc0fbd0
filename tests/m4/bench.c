/*
 * make m4-bench: instructions per decision of libuavjam on the Cortex-M4F, in QEMU: every
 * instruction executed inside the library's code (and the C library's memory helpers) is
 * counted by tests/m4/icount.sh (QEMU -singlestep -d exec with -dfilter on that range): the
 * figures count instructions, not cycles (no wait states, no pipeline, no flash latency). Inputs: the 1000 steps of tools/bench/step.c (10 nodes, 2 neighbours, 2 no-fly
 * zones, a jammer seen every other 20 steps; one report per control step, so that each is a
 * decision, not a held command), with the Q16 policy none_d100, the Q8 test
 * fixture and no policy; per decision: uavjam_step, and uavjam_policy_forward on the same
 * features. Also the measured stack high-water mark of uavjam_step (painted stack).
 */
#include <stdint.h>
#include <string.h>

#include "uavjam/uavjam.h"
#include "registry.h"
#include "golden.h"
#include "m4io.h"
#include "bench_inputs.h"

#define N_STEPS 1000

static uavjam_sensor_t g_sensor[N_STEPS];
static uavjam_radio_t g_radio[N_STEPS];
static uavjam_mission_t g_mission;
static uavjam_ctx_t g_ctx;
static uavjam_policy_scratch_t g_scratch;

/* The inputs of tools/bench/step.c (tools/bench/bench_inputs.h), for the base layout: the first k steps. */
static void setup(int k) { uj_bench_inputs(UAVJAM_LAYOUT_BASE, k, &g_mission, g_sensor, g_radio); }

/* The command line (QEMU -append, semihosting SYS_GET_CMDLINE): "<mode> <policy> <K>". */
static char g_cmdline[128];
static int semihost(int op, void *arg) {
  register int r0 __asm__("r0") = op;
  register void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static const char *word(const char *s, int k, char *out, size_t n) {
  size_t j = 0;
  while (k-- > 0) {
    while (*s && *s != ' ') ++s;
    while (*s == ' ') ++s;
  }
  while (*s && *s != ' ' && j + 1u < n) out[j++] = *s++;
  out[j] = '\0';
  return out;
}

static uint32_t to_u32(const char *s) {
  uint32_t v = 0;
  while (*s >= '0' && *s <= '9') v = v * 10u + (uint32_t)(*s++ - '0');
  return v;
}

static float g_feat[N_STEPS][UAVJAM_OBS_MAX];

static uint32_t macs(const uavjam_model_t *m) {
  uint32_t i, s = m->adv.n_in * m->adv.n_out + (m->value.w_q8 ? m->value.n_in : 0u);
  for (i = 0; i < m->n_hidden; ++i) s += m->hidden[i].n_in * m->hidden[i].n_out;
  return s;
}

/*
 * setup         the inputs and uavjam_init only (the baseline the others subtract)
 * step P K      then K decisions (uavjam_step) with policy P (none, q16, q8)
 * fwd P K       K decisions without a policy, then uavjam_policy_forward of P on each
 *               decision's features
 * stack P K     like step, and prints the stack high-water mark of uavjam_step
 */
int main(void) {
  struct {
    char *buf;
    int len;
  } arg = {g_cmdline, (int)sizeof g_cmdline - 1};
  char mode[16], pol[16], num[16];
  const uavjam_model_t *m = NULL;
  uavjam_cmd_t cmd;
  uavjam_policy_out_t out;
  uint32_t k, i, base;
  if (semihost(0x15, &arg) != 0) return 2; /* SYS_GET_CMDLINE */
  /* the command line starts with the image's name */
  word(g_cmdline, 1, mode, sizeof mode);
  word(g_cmdline, 2, pol, sizeof pol);
  k = to_u32(word(g_cmdline, 3, num, sizeof num));
  if (k > N_STEPS) k = N_STEPS;
  if (strcmp(pol, "q16") == 0) m = uavjam_policy_find("none_d100");
  if (strcmp(pol, "q8") == 0) m = uj_golden_test_q8.model;
  setup((int)k);
  if (uavjam_init(&g_ctx, &g_mission, strcmp(mode, "fwd") == 0 ? NULL : m) != UAVJAM_OK) return 1;
  if (strcmp(mode, "setup") == 0) return 0;
  uj_stack_fill();
  base = uj_stack_used();
  for (i = 0; i < k; ++i) {
    if (uavjam_step(&g_ctx, &g_sensor[i], &g_radio[i], &cmd) != UAVJAM_OK) return 1;
    if (strcmp(mode, "fwd") == 0) memcpy(g_feat[i], g_ctx.obs.x, sizeof g_feat[i]);
  }
  if (strcmp(mode, "stack") == 0) {
    const uint32_t used = uj_stack_used();
    uj_puts("stack ");
    uj_put_u32(used - base);
    uj_puts("\n");
  }
  if (strcmp(mode, "fwd") == 0 && m) {
    for (i = 0; i < k; ++i) (void)uavjam_policy_forward(m, g_feat[i], &g_scratch, &out, NULL);
  }
  uj_put_u32(m ? macs(m) : 0u);
  uj_puts(" macs\n");
  return 0;
}
