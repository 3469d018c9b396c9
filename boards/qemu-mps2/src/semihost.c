/* Semihosting (Arm semihosting 2.0, AArch32: BKPT 0xAB on M-profile). */
#include <stdio.h>

#include "qemu_mps2/board.h"
#include "semihost.h"

int32_t board_semihost(uint32_t op, const void* arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return (int32_t)r0;
}

void board_puts(const char* s) { (void)board_semihost(SEMIHOST_SYS_WRITE0, s); }

__attribute__((noreturn)) void board_semihost_exit(int status) {
  /* AArch32 SYS_EXIT takes the reason itself in r1, not a parameter block.
   * QEMU (target/arm/arm-semi / semihosting/arm-compat-semi.c) exits 0 for
   * ADP_Stopped_ApplicationExit and 1 for every other reason. */
  const uint32_t reason = status == 0 ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN;
  (void)board_semihost(SEMIHOST_SYS_EXIT, (const void*)reason);
  for (;;) __asm__ volatile("bkpt 0"); /* not reached under QEMU */
}

__attribute__((noreturn)) void board_exit(int status) {
  (void)fflush(stdout);
  (void)fflush(stderr);
  board_semihost_exit(status);
}
