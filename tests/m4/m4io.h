/* I/O of the test programs of tests/m4/: on the M4 (startup.c) semihosting output, exit,
 * SysTick ticks and the stack high-water mark; on the host (host_io.c) stdout and stubs. */
#ifndef UJ_M4IO_H
#define UJ_M4IO_H

#include <stdint.h>

void uj_puts(const char *s);
void uj_exit(int code);
/** SysTick ticks (24 bits, wrapping) at the processor clock; 0 on the host. */
uint32_t uj_ticks(void);
void uj_stack_fill(void);
/** Bytes of stack used since uj_stack_fill (0 on the host). */
uint32_t uj_stack_used(void);

/** v in decimal through uj_puts (no stdio on the M4). */
static inline void uj_put_u32(uint32_t v) {
  char buf[12];
  int i = 11;
  buf[i] = '\0';
  do {
    buf[--i] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v && i > 0);
  uj_puts(buf + i);
}

#endif
