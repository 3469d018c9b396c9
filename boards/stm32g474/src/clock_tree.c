#include "stm32g474/clock_tree.h"

/* RCC_PLLCFGR fields (RM0440 §7.4.4). */
#define PLLCFGR_PLLSRC_HSI16 2u
#define PLLCFGR_PLLSRC_HSE 3u
#define PLLCFGR_PLLM_SHIFT 4u  /* M - 1, bits 7:4 */
#define PLLCFGR_PLLN_SHIFT 8u  /* N, bits 14:8 */
#define PLLCFGR_PLLQEN (1u << 20)
#define PLLCFGR_PLLQ_SHIFT 21u /* (Q / 2) - 1, bits 22:21 */
#define PLLCFGR_PLLREN (1u << 24)
#define PLLCFGR_PLLR_SHIFT 25u /* (R / 2) - 1, bits 26:25 */

#define PLL_INPUT_MIN_HZ 2660000u
#define PLL_INPUT_MAX_HZ 16000000u
#define PLL_VCO_MIN_HZ 96000000u
#define PLL_VCO_MAX_HZ 344000000u

uint8_t stm32g474_flash_latency(uint32_t hclk_hz, bool boost) {
  const uint32_t step = boost ? 34000000u : 30000000u;
  if (hclk_hz == 0u) return 0u;
  const uint32_t latency = (hclk_hz - 1u) / step;
  return (uint8_t)(latency > 15u ? 15u : latency);
}

/* Lower is better: an input in 4..8 MHz first, then the lower VCO. */
static uint64_t plan_rank(uint32_t pll_input_hz, uint32_t vco_hz) {
  const bool preferred = pll_input_hz >= 4000000u && pll_input_hz <= 8000000u;
  return ((preferred ? 0ull : 1ull) << 32) | vco_hz;
}

int32_t stm32g474_clock_plan_for(stm32g474_clock_source source, uint32_t input_hz, uint32_t sysclk_hz,
                                 uint32_t fdcan_kernel_hz, stm32g474_clock_plan* plan) {
  if (plan == 0) return STM32G474_CLOCK_ERR_ARGUMENT;
  if (source == STM32G474_CLOCK_HSI16) {
    if (input_hz != STM32G474_HSI16_HZ) return STM32G474_CLOCK_ERR_INPUT;
  } else if (source != STM32G474_CLOCK_HSE || input_hz < STM32G474_HSE_MIN_HZ || input_hz > STM32G474_HSE_MAX_HZ) {
    return STM32G474_CLOCK_ERR_INPUT;
  }
  if (sysclk_hz == 0u || sysclk_hz > STM32G474_SYSCLK_MAX_HZ || fdcan_kernel_hz == 0u ||
      fdcan_kernel_hz > sysclk_hz)
    return STM32G474_CLOCK_ERR_UNREACHABLE;

  bool found = false;
  uint64_t best_rank = 0;
  stm32g474_clock_plan best = {0};
  for (uint32_t m = 1u; m <= 16u; ++m) {
    if (input_hz % m != 0u) continue; /* a fractional PLL input makes every frequency after it inexact */
    const uint32_t pll_input = input_hz / m;
    if (pll_input < PLL_INPUT_MIN_HZ || pll_input > PLL_INPUT_MAX_HZ) continue;
    for (uint32_t r = 2u; r <= 8u; r += 2u) {
      const uint64_t vco = (uint64_t)sysclk_hz * r;
      if (vco < PLL_VCO_MIN_HZ || vco > PLL_VCO_MAX_HZ || vco % pll_input != 0u) continue;
      const uint64_t n = vco / pll_input;
      if (n < 8u || n > 127u) continue;
      for (uint32_t q = 2u; q <= 8u; q += 2u) {
        if (vco != (uint64_t)fdcan_kernel_hz * q) continue;
        const uint64_t rank = plan_rank(pll_input, (uint32_t)vco);
        if (found && rank >= best_rank) continue;
        found = true;
        best_rank = rank;
        best.m = (uint8_t)m;
        best.n = (uint8_t)n;
        best.r = (uint8_t)r;
        best.q = (uint8_t)q;
        best.vco_hz = (uint32_t)vco;
      }
    }
  }
  if (!found) return STM32G474_CLOCK_ERR_UNREACHABLE;

  best.source = source;
  best.input_hz = input_hz;
  best.sysclk_hz = sysclk_hz;
  best.fdcan_kernel_hz = fdcan_kernel_hz;
  best.boost = sysclk_hz > 150000000u;
  best.flash_latency = stm32g474_flash_latency(sysclk_hz, best.boost);
  best.pllcfgr = (source == STM32G474_CLOCK_HSE ? PLLCFGR_PLLSRC_HSE : PLLCFGR_PLLSRC_HSI16) |
                 ((uint32_t)(best.m - 1u) << PLLCFGR_PLLM_SHIFT) | ((uint32_t)best.n << PLLCFGR_PLLN_SHIFT) |
                 PLLCFGR_PLLQEN | ((uint32_t)(best.q / 2u - 1u) << PLLCFGR_PLLQ_SHIFT) | PLLCFGR_PLLREN |
                 ((uint32_t)(best.r / 2u - 1u) << PLLCFGR_PLLR_SHIFT);
  *plan = best;
  return STM32G474_CLOCK_OK;
}
