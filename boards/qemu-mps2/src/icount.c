/* Instruction counter on SysTick. Under `qemu-system-arm -icount shift=0`
 * every instruction is 1 ns of virtual time; SysTick runs on the 25 MHz
 * processor clock, i.e. one count per 40 instructions. The 24-bit down
 * counter wraps every 2^24 counts (671 M instructions); the wraps are counted
 * by the SysTick interrupt. */
#include "qemu_mps2/board.h"

#define REG32(addr) (*(volatile uint32_t*)(addr))
#define SYST_CSR REG32(0xE000E010u)
#define SYST_RVR REG32(0xE000E014u)
#define SYST_CVR REG32(0xE000E018u)
#define SCB_ICSR REG32(0xE000ED04u)

#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_TICKINT (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2) /* processor clock */
#define ICSR_PENDSTSET (1u << 26)
#ifndef BOARD_SYSTICK_RELOAD
#define BOARD_SYSTICK_RELOAD 0x00FFFFFFu /* overridable to test the wrap handling */
#endif
#define RELOAD BOARD_SYSTICK_RELOAD

static volatile uint32_t wraps;

void SysTick_Handler(void);
void SysTick_Handler(void) { wraps = wraps + 1u; }

void board_icount_init(void) {
  if ((SYST_CSR & SYST_CSR_ENABLE) != 0u) return;
  wraps = 0u;
  SYST_RVR = RELOAD;
  SYST_CVR = 0u; /* any write clears the counter: it reloads on the next tick */
  SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
  /* The cleared counter reads 0 until the first tick reloads it (without an
   * interrupt): wait for that so that the first reading is not a false wrap. */
  while (SYST_CVR == 0u) {
  }
}

uint64_t board_icount(void) {
  uint32_t primask;
  __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
  uint32_t w = wraps;
  uint32_t c = SYST_CVR;
  /* A wrap that happened after interrupts were masked is pending, not yet
   * counted: count it and re-read the counter, which is then post-wrap. */
  if ((SCB_ICSR & ICSR_PENDSTSET) != 0u) {
    c = SYST_CVR;
    w += 1u;
  }
  __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
  const uint64_t ticks = (uint64_t)w * (RELOAD + 1u) + (RELOAD - c);
  return ticks * BOARD_INSTRUCTIONS_PER_TICK;
}
