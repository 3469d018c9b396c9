/* The STM32G474's clock tree to 170 MHz (RM0440 §7, "Reset and clock
 * control"): the main PLL's dividers from the crystal (HSE, its frequency
 * from the board config) or, when the crystal does not start, from the
 * internal HSI16, and the register words that set them.
 *
 * The PLL (RM0440 §7.2.4, RCC_PLLCFGR): input f_in / M, 2.66..16 MHz; VCO
 * (f_in / M) · N, 96..344 MHz, N 8..127; SYSCLK = VCO / R, R ∈ {2, 4, 6, 8};
 * the FDCAN kernel clock here = VCO / Q, Q ∈ {2, 4, 6, 8} (RCC_CCIPR FDCANSEL
 * = PLL "Q"). The plan asks for both exactly: a CAN bit rate derived from a
 * rounded clock is wrong on the wire.
 *
 * Pure logic: host-tested (tests/host/test_stm32g474_clock_tree.cpp); the
 * board's clock.c writes the words. */
#ifndef STM32G474_CLOCK_TREE_H
#define STM32G474_CLOCK_TREE_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define STM32G474_HSI16_HZ 16000000u
#define STM32G474_SYSCLK_MAX_HZ 170000000u

/* HSE: RM0440 §7.2.1, a 4..48 MHz crystal or external clock. */
#define STM32G474_HSE_MIN_HZ 4000000u
#define STM32G474_HSE_MAX_HZ 48000000u

typedef enum {
  STM32G474_CLOCK_HSE = 0,  /* the crystal: CAN FD capable */
  STM32G474_CLOCK_HSI16 = 1 /* the fallback: ±1 % over temperature (datasheet), classic CAN only */
} stm32g474_clock_source;

typedef struct {
  stm32g474_clock_source source;
  uint32_t input_hz;         /* the oscillator's frequency */
  uint8_t m, n, r, q;        /* the PLL's dividers as numbers (M 1..16, N 8..127, R and Q 2/4/6/8) */
  uint32_t vco_hz, sysclk_hz, fdcan_kernel_hz;
  uint32_t pllcfgr;          /* RCC_PLLCFGR: PLLSRC, PLLM, PLLN, PLLQEN + PLLQ, PLLREN + PLLR (P off) */
  uint8_t flash_latency;     /* FLASH_ACR LATENCY: wait states at sysclk_hz in range 1 */
  bool boost;                /* PWR_CR5 R1MODE = 0 (range 1 boost), required above 150 MHz */
} stm32g474_clock_plan;

#define STM32G474_CLOCK_OK 0
#define STM32G474_CLOCK_ERR_ARGUMENT (-1)    /* null pointer */
#define STM32G474_CLOCK_ERR_INPUT (-2)       /* oscillator frequency outside its range */
#define STM32G474_CLOCK_ERR_UNREACHABLE (-3) /* no divider set gives both frequencies exactly */

/* The dividers that give sysclk_hz and fdcan_kernel_hz exactly from
 * input_hz: of the sets that do, the one with the lowest PLL input divider M
 * whose input lies in 4..8 MHz when possible (the PLL's jitter is lowest
 * there; RM0440 allows 2.66..16), then the lowest VCO. On an error *plan is
 * untouched. */
int32_t stm32g474_clock_plan_for(stm32g474_clock_source source, uint32_t input_hz, uint32_t sysclk_hz,
                                 uint32_t fdcan_kernel_hz, stm32g474_clock_plan* plan);

/* FLASH_ACR LATENCY for HCLK in range 1 (RM0440 Table 9): boost mode (above
 * 150 MHz) needs one wait state per 34 MHz, normal mode per 30 MHz. */
uint8_t stm32g474_flash_latency(uint32_t hclk_hz, bool boost);

/* CAN FD's oscillator tolerance is below what the HSI16 guarantees: only
 * the crystal may clock an FD bus (the board leaves FD controllers off on
 * the fallback, so the gateway never arms). */
static inline bool stm32g474_clock_fd_capable(const stm32g474_clock_plan* plan) {
  return plan != 0 && plan->source == STM32G474_CLOCK_HSE;
}

#ifdef __cplusplus
}
#endif

#endif /* STM32G474_CLOCK_TREE_H */
