/* Board layer for QEMU's Arm MPS2 machines: mps2-an386 (Cortex-M4F) and
 * mps2-an385 (Cortex-M3). Test and measurement code only: the portable
 * firmware library never includes this header.
 *
 *   - startup (src/startup.c): vector table, reset handler (.data copy,
 *     .bss zeroing, FPU enable on M4F, fault traps), fault handlers that print
 *     the fault through semihosting and exit with status 1;
 *   - semihosting (src/semihost.c): console output and an exit whose status
 *     QEMU returns (0 for success, 1 for any failure);
 *   - instruction counter (src/icount.c): SysTick on the processor clock.
 *     Under `qemu-system-arm -icount shift=0` one instruction is 1 ns of
 *     virtual time and the 25 MHz SysTick advances one count per 40
 *     instructions, so instructions = 40 x counts (resolution 40);
 *   - stack painting (src/stack.c): the deepest stack use of a call.
 */
#ifndef QEMU_MPS2_BOARD_H
#define QEMU_MPS2_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Instructions per SysTick count under -icount shift=0 on mps2 (25 MHz). */
#define BOARD_INSTRUCTIONS_PER_TICK 40u

/* Semihosting console: a NUL-terminated string, straight to the host (no
 * stdio, usable from fault handlers). */
void board_puts(const char* s);
/* Ends the program after flushing stdio: status 0 -> QEMU exits 0; anything
 * else -> QEMU exits 1 (AArch32 SYS_EXIT: only ADP_Stopped_ApplicationExit
 * is a normal exit, every other reason is an error exit with status 1). */
__attribute__((noreturn)) void board_exit(int status);

/* Starts SysTick (free running, reload 2^24 - 1, its wrap counted by the
 * SysTick interrupt) if not running yet. */
void board_icount_init(void);
/* Instructions executed since board_icount_init (64-bit, wrap handled),
 * resolution BOARD_INSTRUCTIONS_PER_TICK. */
uint64_t board_icount(void);

/* Stack painting. board_stack_paint() fills the free stack below the
 * caller's frame with a pattern; board_stack_used() afterwards returns how
 * deep below the caller's stack pointer (at the time of painting) anything
 * was written since, i.e. the deepest stack use of the calls in between
 * (call from the same function; a result below about 80 B only says "at
 * most that", the painting function's own frame is not painted). */
void board_stack_paint_below(uintptr_t caller_sp);
uint32_t board_stack_used(void);
static inline __attribute__((always_inline)) uintptr_t board_sp(void) {
  uintptr_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}
#define board_stack_paint() board_stack_paint_below(board_sp())
/* Total stack reserved by the linker script (bytes). */
uint32_t board_stack_size(void);

/* Core identification: 3 = Cortex-M3, 4 = Cortex-M4 (from CPUID). */
uint32_t board_cpu(void);
/* Non-zero when the FPU is enabled (M4F). */
int board_has_fpu(void);

#ifdef __cplusplus
}
#endif

#endif /* QEMU_MPS2_BOARD_H */
