/* Start-up of the bare-metal test images (tests/m4/): vector table, reset handler (copy
 * .data, zero .bss, enable the FPU, run main, exit through semihosting), fault handler, and
 * the I/O the images use: semihosting output and exit, an instruction counter (SysTick
 * under QEMU -icount) and a stack high-water mark. Not part of libuavjam. */
#include <stdint.h>
#include <string.h>

#include "m4io.h"

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
int main(void);
void uj_reset(void);
void uj_fault(void);

__attribute__((section(".vectors"), used)) static const void *const uj_vectors[16] = {
    &__stack_top, (const void *)uj_reset, (const void *)uj_fault, (const void *)uj_fault,
    (const void *)uj_fault, (const void *)uj_fault, (const void *)uj_fault, 0, 0, 0, 0,
    (const void *)uj_fault, (const void *)uj_fault, 0, (const void *)uj_fault, (const void *)uj_fault};

/* ARM semihosting call (BKPT 0xAB): QEMU with -semihosting-config enable=on,target=native. */
static int semihost(int op, const void *arg) {
  register int r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void uj_puts(const char *s) { (void)semihost(0x04, s); /* SYS_WRITE0 */ }

void uj_exit(int code) {
  /* SYS_EXIT with ADP_Stopped_ApplicationExit (QEMU exits 0) or ADP_Stopped_InternalError (1) */
  (void)semihost(0x18, (const void *)(uintptr_t)(code == 0 ? 0x20026u : 0x20024u));
  for (;;) {
  }
}

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CPACR (*(volatile uint32_t *)0xE000ED88u)

uint32_t uj_ticks(void) { return 0xFFFFFFu - SYST_CVR; }

/* Paint the stack below the current frame, to find its high-water mark later. */
#define UJ_STACK_PAINT 0x5AA5C33Cu
#define UJ_STACK_SPAN 16384u
void uj_stack_fill(void) {
  uintptr_t sp;
  volatile uint32_t *p, *lo = (volatile uint32_t *)((uintptr_t)&__stack_top - UJ_STACK_SPAN);
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  p = (volatile uint32_t *)((sp - 64u) & ~(uintptr_t)3);
  while (p > lo) *--p = UJ_STACK_PAINT;
}
uint32_t uj_stack_used(void) {
  const volatile uint32_t *p = (const volatile uint32_t *)((uintptr_t)&__stack_top - UJ_STACK_SPAN);
  while (*p == UJ_STACK_PAINT) ++p;
  return (uint32_t)((uintptr_t)&__stack_top - (uintptr_t)p);
}

void uj_reset(void) {
  uint32_t *src = &__data_load, *dst = &__data_start;
  while (dst < &__data_end) *dst++ = *src++;
  for (dst = &__bss_start; dst < &__bss_end;) *dst++ = 0u;
  CPACR |= 0xFu << 20; /* CP10, CP11: full access (the FPU) */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  SYST_RVR = 0xFFFFFFu;
  SYST_CVR = 0u;
  SYST_CSR = 5u; /* enabled, processor clock, no interrupt */
  uj_exit(main());
}

void uj_fault(void) {
  uj_puts("m4: fault\n");
  uj_exit(1);
}
