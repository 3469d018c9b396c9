/* Board self-test, built three ways:
 *   SELFTEST_PASS   checks the instruction counter against a loop of known
 *                   length and the stack painting, exits 0;
 *   SELFTEST_FAIL   returns 1 from main: QEMU must exit with status 1;
 *   SELFTEST_FAULT  divides by zero (DIV_0_TRP): the UsageFault handler must
 *                   report it and QEMU must exit with status 1. */
#include <stdio.h>

#include "qemu_mps2/board.h"

#define LOOP_ITERATIONS 100000u

/* Exactly 2 instructions per iteration (subs, bne). */
__attribute__((noinline, unused)) static void known_loop(uint32_t n) {
  __asm__ volatile(
      "1: subs %0, %0, #1\n\t"
      "bne 1b\n\t"
      : "+r"(n)
      :
      : "cc");
}

__attribute__((noinline, unused)) static uint32_t deep(uint32_t n) {
  volatile uint8_t buffer[1000];
  for (uint32_t i = 0; i < sizeof buffer; ++i) buffer[i] = (uint8_t)(i + n);
  return buffer[n % sizeof buffer];
}

volatile uint32_t selftest_zero;

int main(void) {
  printf("board self-test on Cortex-M%lu, FPU %s, stack %lu B\n", (unsigned long)board_cpu(),
         board_has_fpu() ? "on" : "off", (unsigned long)board_stack_size());
#if defined(SELFTEST_PASS)
  board_icount_init();
  const uint64_t t0 = board_icount();
  known_loop(LOOP_ITERATIONS);
  const uint64_t t1 = board_icount();
  const uint64_t measured = t1 - t0;
  printf("icount: loop of %lu instructions measured as %lu (resolution %u)\n",
         (unsigned long)(2u * LOOP_ITERATIONS), (unsigned long)measured, (unsigned)BOARD_INSTRUCTIONS_PER_TICK);
  /* loop + call + counter reads: at most a few ticks above the loop */
  int ok = measured >= 2u * LOOP_ITERATIONS && measured <= 2u * LOOP_ITERATIONS + 3u * BOARD_INSTRUCTIONS_PER_TICK;
  board_stack_paint();
  const uint32_t r = deep(7u);
  const uint32_t used = board_stack_used();
  printf("stack: a function with a 1000-byte buffer used %lu B (%lu)\n", (unsigned long)used, (unsigned long)r);
  ok = ok && used >= 1000u && used <= 1100u;
  printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
#elif defined(SELFTEST_FAIL)
  printf("deliberate failure: main returns 1\n");
  return 1;
#elif defined(SELFTEST_FAULT)
  printf("deliberate fault: division by zero\n");
  fflush(stdout);
  return (int)(10u / selftest_zero);
#else
#error "build with SELFTEST_PASS, SELFTEST_FAIL or SELFTEST_FAULT"
#endif
}
