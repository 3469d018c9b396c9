#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

#define TICK_IRQ_PRIORITY 0x40u /* below the faults, above anything the board might add */

void stm32g474_timers_start(uint32_t timer_clock_hz, uint32_t tick_us) {
  RCC_APB1ENR1 |= RCC_APB1ENR1_TIM2EN | RCC_APB1ENR1_TIM6EN;
  (void)RCC_APB1ENR1;
  DBGMCU_APB1FZR1 |= DBGMCU_TIM6_STOP | DBGMCU_IWDG_STOP;
  const uint32_t prescaler = timer_clock_hz / 1000000u - 1u; /* both count microseconds */

  TIM_PSC(TIM2_BASE) = prescaler;
  TIM_ARR(TIM2_BASE) = 0xFFFFFFFFu;
  TIM_EGR(TIM2_BASE) = TIM_EGR_UG; /* load the prescaler now */
  TIM_CR1(TIM2_BASE) = TIM_CR1_CEN;

  TIM_PSC(TIM6_BASE) = prescaler;
  TIM_ARR(TIM6_BASE) = tick_us - 1u;
  TIM_CR1(TIM6_BASE) = TIM_CR1_URS; /* only overflows interrupt, not the UG below */
  TIM_EGR(TIM6_BASE) = TIM_EGR_UG;
  TIM_SR(TIM6_BASE) = 0u;
  TIM_DIER(TIM6_BASE) = TIM_DIER_UIE;
  NVIC_IPR_BYTE(TIM6_DAC_IRQN) = TICK_IRQ_PRIORITY;
  NVIC_ISER(TIM6_DAC_IRQN / 32u) = 1u << (TIM6_DAC_IRQN % 32u);
  TIM_CR1(TIM6_BASE) = TIM_CR1_URS | TIM_CR1_CEN;
}

uint32_t stm32g474_micros32(void) { return TIM_CNT(TIM2_BASE); }
