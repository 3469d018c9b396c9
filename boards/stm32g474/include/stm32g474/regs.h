/* The STM32G474's registers this board touches, besides FDCAN
 * (stm32g474/fdcan_regs.h). No vendor HAL is available offline, so these
 * are ours, kept minimal: each address and offset is RM0440's (rev 8),
 * section given; each bit is named only where the board uses it. The core's
 * registers are the ARMv7-M Architecture Reference Manual's. Included only
 * by this board's hardware files, never by the portable logic. */
#ifndef STM32G474_REGS_H
#define STM32G474_REGS_H

#include <stdint.h>

#define STM32G474_REG(addr) (*(volatile uint32_t*)(uintptr_t)(addr))

/* ---- Cortex-M4 system control (ARMv7-M ARM B3.2, B3.4) */
#define SCB_VTOR STM32G474_REG(0xE000ED08u)
#define SCB_AIRCR STM32G474_REG(0xE000ED0Cu)
#define SCB_CCR STM32G474_REG(0xE000ED14u)
#define SCB_SHCSR STM32G474_REG(0xE000ED24u)
#define SCB_CPACR STM32G474_REG(0xE000ED88u)
#define NVIC_ISER(n) STM32G474_REG(0xE000E100u + 4u * (n))
#define NVIC_IPR_BYTE(irq) (*(volatile uint8_t*)(uintptr_t)(0xE000E400u + (irq)))
#define AIRCR_VECTKEY (0x05FAu << 16)
#define AIRCR_SYSRESETREQ (1u << 2)
#define SHCSR_FAULTS_ENABLE ((1u << 16) | (1u << 17) | (1u << 18)) /* MemManage, BusFault, UsageFault */
#define CCR_DIV_0_TRP (1u << 4)

/* ---- RCC, 0x4002 1000 (RM0440 §7.4) */
#define RCC_BASE 0x40021000u
#define RCC_CR STM32G474_REG(RCC_BASE + 0x00u)
#define RCC_CFGR STM32G474_REG(RCC_BASE + 0x08u)
#define RCC_PLLCFGR STM32G474_REG(RCC_BASE + 0x0Cu)
#define RCC_AHB2ENR STM32G474_REG(RCC_BASE + 0x4Cu)
#define RCC_APB1ENR1 STM32G474_REG(RCC_BASE + 0x58u)
#define RCC_CCIPR STM32G474_REG(RCC_BASE + 0x88u)
#define RCC_CSR STM32G474_REG(RCC_BASE + 0x94u)
#define RCC_CR_HSION (1u << 8)
#define RCC_CR_HSIRDY (1u << 10)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_CSSON (1u << 19)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_SW_MASK 0x3u       /* bits 1:0 system clock switch */
#define RCC_CFGR_SW_HSI16 0x1u
#define RCC_CFGR_SW_PLL 0x3u
#define RCC_CFGR_SWS_SHIFT 2u       /* bits 3:2 switch status */
#define RCC_CFGR_HPRE_MASK (0xFu << 4)
#define RCC_CFGR_HPRE_DIV2 (0x8u << 4)
#define RCC_CFGR_PPRE_MASK ((0x7u << 8) | (0x7u << 11)) /* APB1, APB2: /1 = 0 */
#define RCC_AHB2ENR_GPIOAEN (1u << 0)
#define RCC_AHB2ENR_GPIOBEN (1u << 1)
#define RCC_APB1ENR1_TIM2EN (1u << 0)
#define RCC_APB1ENR1_TIM6EN (1u << 4)
#define RCC_APB1ENR1_FDCANEN (1u << 25)
#define RCC_APB1ENR1_PWREN (1u << 28)
#define RCC_CCIPR_FDCANSEL_SHIFT 24u /* bits 25:24: 0 HSE, 1 PLL "Q", 2 PCLK1 */
#define RCC_CCIPR_FDCANSEL_PLLQ (1u << RCC_CCIPR_FDCANSEL_SHIFT)
#define RCC_CCIPR_FDCANSEL_MASK (3u << RCC_CCIPR_FDCANSEL_SHIFT)
#define RCC_CSR_LSION (1u << 0)
#define RCC_CSR_LSIRDY (1u << 1)
#define RCC_CSR_RMVF (1u << 23)
#define RCC_CSR_IWDGRSTF (1u << 29)

/* ---- FLASH, 0x4002 2000 (RM0440 §5.7) */
#define FLASH_ACR STM32G474_REG(0x40022000u)
#define FLASH_ACR_LATENCY_MASK 0xFu
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)

/* ---- PWR, 0x4000 7000 (RM0440 §6.4) */
#define PWR_BASE 0x40007000u
#define PWR_SR2 STM32G474_REG(PWR_BASE + 0x14u)
#define PWR_CR5 STM32G474_REG(PWR_BASE + 0x80u)
#define PWR_SR2_VOSF (1u << 10)
#define PWR_CR5_R1MODE (1u << 8) /* 1: range 1 normal; 0: boost (up to 170 MHz) */

/* ---- GPIO A 0x4800 0000, B 0x4800 0400, ... (RM0440 §9.4) */
#define GPIO_BASE(port) (0x48000000u + 0x400u * (uint32_t)(port)) /* port 0 = A */
#define GPIO_MODER(port) STM32G474_REG(GPIO_BASE(port) + 0x00u)
#define GPIO_OSPEEDR(port) STM32G474_REG(GPIO_BASE(port) + 0x08u)
#define GPIO_BSRR(port) STM32G474_REG(GPIO_BASE(port) + 0x18u)
#define GPIO_AFR(port, pin) STM32G474_REG(GPIO_BASE(port) + ((pin) < 8u ? 0x20u : 0x24u))
#define GPIO_MODE_OUTPUT 1u
#define GPIO_MODE_ALTERNATE 2u

/* ---- TIM2 (32-bit) 0x4000 0000 and TIM6 (basic) 0x4000 1000 (RM0440 §29, §30) */
#define TIM_CR1(base) STM32G474_REG((base) + 0x00u)
#define TIM_DIER(base) STM32G474_REG((base) + 0x0Cu)
#define TIM_SR(base) STM32G474_REG((base) + 0x10u)
#define TIM_EGR(base) STM32G474_REG((base) + 0x14u)
#define TIM_CNT(base) STM32G474_REG((base) + 0x24u)
#define TIM_PSC(base) STM32G474_REG((base) + 0x28u)
#define TIM_ARR(base) STM32G474_REG((base) + 0x2Cu)
#define TIM2_BASE 0x40000000u
#define TIM6_BASE 0x40001000u
#define TIM_CR1_CEN (1u << 0)
#define TIM_CR1_URS (1u << 2)
#define TIM_DIER_UIE (1u << 0)
#define TIM_SR_UIF (1u << 0)
#define TIM_EGR_UG (1u << 0)
#define TIM6_DAC_IRQN 54u /* RM0440 Table 97 */

/* ---- IWDG, 0x4000 3000 (RM0440 §42.4) */
#define IWDG_BASE 0x40003000u
#define IWDG_KR STM32G474_REG(IWDG_BASE + 0x00u)
#define IWDG_PR STM32G474_REG(IWDG_BASE + 0x04u)
#define IWDG_RLR STM32G474_REG(IWDG_BASE + 0x08u)
#define IWDG_SR STM32G474_REG(IWDG_BASE + 0x0Cu)
#define IWDG_KEY_START 0xCCCCu
#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_KEY_REFRESH 0xAAAAu
#define IWDG_SR_BUSY 0x7u /* PVU, RVU, WVU */

/* ---- DBGMCU, 0xE004 2000 (RM0440 §47.16): stop the watchdog and the
 * tick while the core is halted by a debugger, so a breakpoint does not
 * reset the board. */
#define DBGMCU_APB1FZR1 STM32G474_REG(0xE0042008u)
#define DBGMCU_TIM6_STOP (1u << 4)
#define DBGMCU_IWDG_STOP (1u << 12)

#endif /* STM32G474_REGS_H */
