/* Host side of m4io.h: the same test programs as the M4 image, printing to stdout. */
#include <stdio.h>
#include <stdlib.h>

#include "m4io.h"

void uj_puts(const char *s) { fputs(s, stdout); }
void uj_exit(int code) { exit(code); }
uint32_t uj_ticks(void) { return 0u; }
void uj_stack_fill(void) {}
uint32_t uj_stack_used(void) { return 0u; }
