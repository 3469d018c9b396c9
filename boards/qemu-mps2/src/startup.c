/* Startup for mps2-an386 (Cortex-M4F) and mps2-an385 (Cortex-M3) under QEMU:
 * vector table, reset handler, fault handlers. Linked with -nostartfiles and
 * --specs=rdimon.specs (newlib's semihosting libgloss); see mps2.ld. */
#include <stdint.h>

#include "qemu_mps2/board.h"
#include "semihost.h"

/* System control block (ARMv7-M ARM, B3.2). */
#define REG32(addr) (*(volatile uint32_t*)(addr))
#define SCB_CPUID REG32(0xE000ED00u)
#define SCB_ICSR REG32(0xE000ED04u)
#define SCB_VTOR REG32(0xE000ED08u)
#define SCB_CCR REG32(0xE000ED14u)
#define SCB_SHCSR REG32(0xE000ED24u)
#define SCB_CFSR REG32(0xE000ED28u)
#define SCB_HFSR REG32(0xE000ED2Cu)
#define SCB_MMFAR REG32(0xE000ED34u)
#define SCB_BFAR REG32(0xE000ED38u)
#define SCB_CPACR REG32(0xE000ED88u)

#define SHCSR_MEMFAULTENA (1u << 16)
#define SHCSR_BUSFAULTENA (1u << 17)
#define SHCSR_USGFAULTENA (1u << 18)
#define CCR_DIV_0_TRP (1u << 4)

/* Linker script symbols (mps2.ld). */
extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_top__[];

int main(void);
void initialise_monitor_handles(void); /* librdimon: opens the semihosting stdin/stdout/stderr */
void __libc_init_array(void);          /* newlib: runs .preinit_array, _init, .init_array */

/* newlib's __libc_init_array / __libc_fini_array call these; crti/crtn are
 * not linked with -nostartfiles. */
void _init(void) {}
void _fini(void) {}

void Reset_Handler(void);
void board_fault_report(const uint32_t* frame, uint32_t kind);

__attribute__((noreturn, used)) void Reset_Handler(void) {
#if defined(__ARM_FP)
  /* CP10 and CP11 full access before the first floating-point instruction. */
  SCB_CPACR |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
  const uint32_t* src = __data_load__;
  for (uint32_t* dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0u;
  __asm__ volatile("dsb\n\tisb" ::: "memory");

  /* MemManage, BusFault and UsageFault get their own handlers instead of
   * escalating to HardFault; integer division by zero traps. */
  SCB_SHCSR |= SHCSR_MEMFAULTENA | SHCSR_BUSFAULTENA | SHCSR_USGFAULTENA;
  SCB_CCR |= CCR_DIV_0_TRP;

  initialise_monitor_handles();
  __libc_init_array();
  board_exit(main());
}

/* ------------------------------------------------------------- faults */

static void put_hex(const char* label, uint32_t value) {
  char buf[24];
  uint32_t n = 0;
  buf[n++] = ' ';
  while (*label != '\0' && n < 10u) buf[n++] = *label++;
  buf[n++] = '=';
  buf[n++] = '0';
  buf[n++] = 'x';
  for (int shift = 28; shift >= 0; shift -= 4) buf[n++] = "0123456789abcdef"[(value >> (uint32_t)shift) & 0xFu];
  buf[n] = '\0';
  board_puts(buf);
}

static const char* const fault_names[] = {"unexpected exception", "NMI", "HardFault", "MemManage", "BusFault",
                                          "UsageFault"};

/* Called by the handlers below with the stacked exception frame
 * (r0 r1 r2 r3 r12 lr pc xpsr). Prints and exits with status 1. */
__attribute__((noreturn, used)) void board_fault_report(const uint32_t* frame, uint32_t kind) {
  uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  board_puts("\n*** FAULT: ");
  board_puts(kind < sizeof fault_names / sizeof fault_names[0] ? fault_names[kind] : "?");
  put_hex("exception", ipsr & 0x1FFu);
  put_hex("pc", frame[6]);
  put_hex("lr", frame[5]);
  put_hex("xpsr", frame[7]);
  put_hex("cfsr", SCB_CFSR);
  put_hex("hfsr", SCB_HFSR);
  put_hex("mmfar", SCB_MMFAR);
  put_hex("bfar", SCB_BFAR);
  board_puts("\n");
  board_semihost_exit(1); /* no stdio here: the fault may have come from inside it */
}

/* Each handler passes the frame of the stack that was active (MSP or PSP,
 * EXC_RETURN bit 2) and its kind. */
#define FAULT_HANDLER(name, kind)                                                                   \
  __attribute__((naked)) void name(void);                                                          \
  __attribute__((naked)) void name(void) {                                                         \
    __asm__ volatile("tst lr, #4\n\t"                                                              \
                     "ite eq\n\t"                                                                  \
                     "mrseq r0, msp\n\t"                                                           \
                     "mrsne r0, psp\n\t"                                                           \
                     "movs r1, #" #kind "\n\t"                                                     \
                     "b board_fault_report\n\t");                                                  \
  }

FAULT_HANDLER(Default_Handler, 0)
FAULT_HANDLER(NMI_Handler, 1)
FAULT_HANDLER(HardFault_Handler, 2)
FAULT_HANDLER(MemManage_Handler, 3)
FAULT_HANDLER(BusFault_Handler, 4)
FAULT_HANDLER(UsageFault_Handler, 5)

void SysTick_Handler(void); /* src/icount.c */

/* The CMSDK UARTs' interrupts (QEMU hw/arm/mps2.c: UARTn RX on line 2n, TX
 * on 2n+1): weak, the unexpected-exception report unless a program defines
 * them (boards/qemu-mps2/gateway/uart.c). */
#define WEAK_IRQ_HANDLER(name)                                                                     \
  void name(void);                                                                                 \
  void name(void) __attribute__((weak, alias("Default_Handler")));
WEAK_IRQ_HANDLER(UARTRX0_Handler)
WEAK_IRQ_HANDLER(UARTTX0_Handler)
WEAK_IRQ_HANDLER(UARTRX1_Handler)
WEAK_IRQ_HANDLER(UARTTX1_Handler)
WEAK_IRQ_HANDLER(UARTRX2_Handler)
WEAK_IRQ_HANDLER(UARTTX2_Handler)
#undef WEAK_IRQ_HANDLER

/* ------------------------------------------------------- vector table */

typedef union {
  void (*handler)(void);
  void* stack;
} vector_entry;

/* 16 system exceptions and the 32 interrupts of the MPS2 FPGA images (none
 * is enabled by this board; a stray one is reported as unexpected; the
 * UARTs' six go to the weak handlers above). */
__attribute__((section(".isr_vector"), used)) const vector_entry board_vectors[16 + 32] = {
    [0] = {.stack = __stack_top__},
    [1] = {.handler = Reset_Handler},
    [2] = {.handler = NMI_Handler},
    [3] = {.handler = HardFault_Handler},
    [4] = {.handler = MemManage_Handler},
    [5] = {.handler = BusFault_Handler},
    [6] = {.handler = UsageFault_Handler},
    [7] = {.handler = Default_Handler},
    [8] = {.handler = Default_Handler},
    [9] = {.handler = Default_Handler},
    [10] = {.handler = Default_Handler},
    [11] = {.handler = Default_Handler}, /* SVCall */
    [12] = {.handler = Default_Handler}, /* DebugMonitor */
    [13] = {.handler = Default_Handler},
    [14] = {.handler = Default_Handler}, /* PendSV */
    [15] = {.handler = SysTick_Handler},
    [16 + 0] = {.handler = UARTRX0_Handler},
    [16 + 1] = {.handler = UARTTX0_Handler},
    [16 + 2] = {.handler = UARTRX1_Handler},
    [16 + 3] = {.handler = UARTTX1_Handler},
    [16 + 4] = {.handler = UARTRX2_Handler},
    [16 + 5] = {.handler = UARTTX2_Handler},
#define IRQ(n) [16 + (n)] = {.handler = Default_Handler}
    IRQ(6),  IRQ(7),  IRQ(8),  IRQ(9),  IRQ(10),
    IRQ(11), IRQ(12), IRQ(13), IRQ(14), IRQ(15), IRQ(16), IRQ(17), IRQ(18), IRQ(19), IRQ(20), IRQ(21),
    IRQ(22), IRQ(23), IRQ(24), IRQ(25), IRQ(26), IRQ(27), IRQ(28), IRQ(29), IRQ(30), IRQ(31),
#undef IRQ
};

/* ---------------------------------------------------------- core info */

uint32_t board_cpu(void) {
  const uint32_t part = (SCB_CPUID >> 4) & 0xFFFu;
  return part == 0xC23u ? 3u : part == 0xC24u ? 4u : part == 0xC27u ? 7u : 0u;
}

int board_has_fpu(void) {
#if defined(__ARM_FP)
  return (SCB_CPACR & (0xFu << 20)) == (0xFu << 20);
#else
  return 0;
#endif
}
