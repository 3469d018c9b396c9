/* Start-up of the STM32G474 image: the vector table (16 system exceptions
 * and the G474's 102 interrupts, RM0440 Table 97), the reset handler and the
 * fault handlers. Linked with -nostartfiles (stm32g474.ld). */
#include <stdint.h>

#include "stm32g474/board_config.h"
#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

#define IRQ_COUNT 102

/* stm32g474.ld */
extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __ccm_load__[], __ccm_start__[], __ccm_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_top__[];
extern const uint32_t __vectors_start__[];

int main(void);
void Reset_Handler(void);
void Fault_Handler(void);
void TIM6_DAC_IRQHandler(void); /* src/main.c: the loop's tick */

/* The copies run before CCM SRAM holds anything, so they must not become
 * calls to memcpy / memset, which live there: this file is built with
 * -fno-tree-loop-distribute-patterns, and the build checks Reset_Handler's
 * code for any branch into CCM SRAM (check_startup.cmake). */
static void copy_words(uint32_t* dst, const uint32_t* end, const uint32_t* src) {
  while (dst < end) *dst++ = *src++;
}

__attribute__((noreturn, used)) void Reset_Handler(void) {
  /* CP10 and CP11 full access before the first floating-point instruction. */
  SCB_CPACR |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  copy_words(__data_start__, __data_end__, __data_load__);
  copy_words(__ccm_start__, __ccm_end__, __ccm_load__); /* the hot path, run from CCM SRAM */
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0u;
  SCB_VTOR = (uint32_t)(uintptr_t)__vectors_start__;
  SCB_SHCSR |= SHCSR_FAULTS_ENABLE;
  SCB_CCR |= CCR_DIV_0_TRP;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  (void)main();
  Fault_Handler(); /* main does not return */
}

/* Any fault or unexpected interrupt: the LED on, the core held, and the
 * watchdog (started first thing in main) resets the board; the drives
 * meanwhile see no command and the board boots into SAFE (docs/flashing.md,
 * "What the LED says"). Registers only, from flash: the fault may be in the
 * code CCM SRAM holds, or come before it is copied. */
__attribute__((noreturn, used)) void Fault_Handler(void) {
  __asm__ volatile("cpsid i" ::: "memory");
  const stm32g474_pin* led = &stm32g474_board.fault_led;
  const uint32_t bit = 1u << led->pin;
  GPIO_BSRR(led->port) = stm32g474_board.fault_led_active_high ? bit : bit << 16;
  for (;;) {
  }
}

typedef union {
  void (*handler)(void);
  void* stack;
} vector_entry;

/* Every interrupt but the tick's is unexpected. */
#define IRQ(n) [16 + (n)] = {.handler = (n) == TIM6_DAC_IRQN ? TIM6_DAC_IRQHandler : Fault_Handler}
#define IRQ10(b) \
  IRQ(b + 0), IRQ(b + 1), IRQ(b + 2), IRQ(b + 3), IRQ(b + 4), IRQ(b + 5), IRQ(b + 6), IRQ(b + 7), IRQ(b + 8), IRQ(b + 9)

__attribute__((section(".isr_vector"), used)) const vector_entry stm32g474_vectors[16 + IRQ_COUNT] = {
    [0] = {.stack = __stack_top__},
    [1] = {.handler = Reset_Handler},
    [2] = {.handler = Fault_Handler},  /* NMI */
    [3] = {.handler = Fault_Handler},  /* HardFault */
    [4] = {.handler = Fault_Handler},  /* MemManage */
    [5] = {.handler = Fault_Handler},  /* BusFault */
    [6] = {.handler = Fault_Handler},  /* UsageFault */
    [7] = {.handler = Fault_Handler},
    [8] = {.handler = Fault_Handler},
    [9] = {.handler = Fault_Handler},
    [10] = {.handler = Fault_Handler},
    [11] = {.handler = Fault_Handler}, /* SVCall */
    [12] = {.handler = Fault_Handler}, /* DebugMonitor */
    [13] = {.handler = Fault_Handler},
    [14] = {.handler = Fault_Handler}, /* PendSV */
    [15] = {.handler = Fault_Handler}, /* SysTick */
    IRQ10(0), IRQ10(10), IRQ10(20), IRQ10(30), IRQ10(40), IRQ10(50), IRQ10(60), IRQ10(70), IRQ10(80), IRQ10(90),
    IRQ(100), IRQ(101),
};
