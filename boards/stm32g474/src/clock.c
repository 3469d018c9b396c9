/* The clock tree to 170 MHz (RM0440 §7.2; the sequence of §6.1.5 for range
 * 1 boost and §7.2.7 for an HCLK step above 80 MHz). */
#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

/* Bounded waits, in polls of a status bit at the 16 MHz reset clock: the
 * crystal gets ~20 ms (datasheet: 2 ms typical start-up), the PLL and the
 * regulator ~2 ms (both lock in well under 100 µs). */
#define HSE_READY_POLLS 100000u
#define READY_POLLS 10000u

static bool wait_set(volatile uint32_t* reg, uint32_t mask, uint32_t value, uint32_t polls) {
  for (uint32_t i = 0; i < polls; ++i)
    if ((*reg & mask) == value) return true;
  return false;
}

static bool hse_start(void) {
  RCC_CR |= RCC_CR_HSEON;
  if (wait_set(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY, HSE_READY_POLLS)) return true;
  RCC_CR &= ~RCC_CR_HSEON;
  return false;
}

/* The tree of one plan; the core still runs on HSI16 when it fails. */
static int32_t clock_apply(const stm32g474_clock_plan* plan);

int32_t stm32g474_clock_start(uint32_t hse_hz, stm32g474_clock_plan* plan) {
  const uint32_t target = STM32G474_SYSCLK_MAX_HZ;
  if (hse_hz != 0u && hse_start()) {
    if (stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, hse_hz, target, target, plan) == STM32G474_CLOCK_OK &&
        clock_apply(plan) == STM32G474_CLOCK_OK)
      return STM32G474_CLOCK_OK;
    RCC_CR &= ~RCC_CR_HSEON; /* a crystal the PLL does not lock on is no better than none */
  }
  const int32_t planned = stm32g474_clock_plan_for(STM32G474_CLOCK_HSI16, STM32G474_HSI16_HZ, target, target, plan);
  return planned != STM32G474_CLOCK_OK ? planned : clock_apply(plan);
}

static int32_t clock_apply(const stm32g474_clock_plan* plan) {

  /* Range 1 boost before the frequency rises (PWR_CR5 R1MODE = 0). */
  RCC_APB1ENR1 |= RCC_APB1ENR1_PWREN;
  (void)RCC_APB1ENR1;
  if (plan->boost) PWR_CR5 &= ~PWR_CR5_R1MODE;
  if (!wait_set(&PWR_SR2, PWR_SR2_VOSF, 0u, READY_POLLS)) return STM32G474_CLOCK_ERR_UNREACHABLE;

  /* Wait states before the clock, read back (RM0440 §5.3.3). */
  FLASH_ACR = (FLASH_ACR & ~FLASH_ACR_LATENCY_MASK) | plan->flash_latency | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN |
              FLASH_ACR_DCEN;
  if (!wait_set(&FLASH_ACR, FLASH_ACR_LATENCY_MASK, plan->flash_latency, READY_POLLS))
    return STM32G474_CLOCK_ERR_UNREACHABLE;

  RCC_CR &= ~RCC_CR_PLLON;
  if (!wait_set(&RCC_CR, RCC_CR_PLLRDY, 0u, READY_POLLS)) return STM32G474_CLOCK_ERR_UNREACHABLE;
  RCC_PLLCFGR = plan->pllcfgr;
  RCC_CR |= RCC_CR_PLLON;
  if (!wait_set(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, READY_POLLS)) return STM32G474_CLOCK_ERR_UNREACHABLE;

  /* Above 80 MHz the switch goes through HCLK / 2 for at least 1 µs. APB1
   * and APB2 at / 1: the FDCAN's time quantum clock must not exceed its APB
   * clock. */
  RCC_CFGR = (RCC_CFGR & ~(RCC_CFGR_HPRE_MASK | RCC_CFGR_PPRE_MASK)) | RCC_CFGR_HPRE_DIV2;
  RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLL;
  if (!wait_set(&RCC_CFGR, RCC_CFGR_SW_MASK << RCC_CFGR_SWS_SHIFT, RCC_CFGR_SW_PLL << RCC_CFGR_SWS_SHIFT,
                READY_POLLS))
    return STM32G474_CLOCK_ERR_UNREACHABLE;
  for (volatile uint32_t i = 0; i < 200u; ++i) {
  } /* > 1 µs at 85 MHz */
  RCC_CFGR &= ~RCC_CFGR_HPRE_MASK;

  RCC_CCIPR = (RCC_CCIPR & ~RCC_CCIPR_FDCANSEL_MASK) | RCC_CCIPR_FDCANSEL_PLLQ;
  return STM32G474_CLOCK_OK;
}
