// The STM32G474's PLL plan (boards/stm32g474/src/clock_tree.c) against
// dividers and RCC_PLLCFGR words worked out by hand from RM0440 §7.4.4:
// PLLSRC bits 1:0 (2 HSI16, 3 HSE), PLLM - 1 in 7:4, PLLN in 14:8, PLLQEN
// bit 20, Q/2 - 1 in 22:21, PLLREN bit 24, R/2 - 1 in 26:25.
#include <gtest/gtest.h>

#include "stm32g474/clock_tree.h"

namespace {

constexpr uint32_t kMHz = 1000000u;

stm32g474_clock_plan plan_or_fail(stm32g474_clock_source source, uint32_t input_hz) {
  stm32g474_clock_plan plan{};
  EXPECT_EQ(stm32g474_clock_plan_for(source, input_hz, 170 * kMHz, 170 * kMHz, &plan), STM32G474_CLOCK_OK);
  return plan;
}

TEST(Stm32g474ClockTree, EightMegahertzCrystal) {
  // 8 MHz / 2 = 4 MHz; · 85 = 340 MHz VCO; / 2 = 170 MHz (R and Q).
  // 8 MHz / 1 would need N = 42.5.
  const auto plan = plan_or_fail(STM32G474_CLOCK_HSE, 8 * kMHz);
  EXPECT_EQ(plan.m, 2);
  EXPECT_EQ(plan.n, 85);
  EXPECT_EQ(plan.r, 2);
  EXPECT_EQ(plan.q, 2);
  EXPECT_EQ(plan.vco_hz, 340 * kMHz);
  // 3 | (2-1)<<4 | 85<<8 | 1<<20 | 1<<24
  EXPECT_EQ(plan.pllcfgr, 0x01105513u);
}

TEST(Stm32g474ClockTree, NucleoTwentyFourMegahertzCrystal) {
  // NUCLEO-G474RE's 24 MHz: M 3, 4, 5 give 8, 6, 4.8 MHz, none divides 340
  // MHz; M 6 gives 4 MHz and N 85. 3 | 5<<4 | 85<<8 | 1<<20 | 1<<24.
  const auto plan = plan_or_fail(STM32G474_CLOCK_HSE, 24 * kMHz);
  EXPECT_EQ(plan.m, 6);
  EXPECT_EQ(plan.n, 85);
  EXPECT_EQ(plan.pllcfgr, 0x01105553u);
}

TEST(Stm32g474ClockTree, TwentyFiveMegahertzCrystal) {
  // 25 MHz / 5 = 5 MHz, · 68 = 340 MHz. 3 | 4<<4 | 68<<8 | 1<<20 | 1<<24.
  const auto plan = plan_or_fail(STM32G474_CLOCK_HSE, 25 * kMHz);
  EXPECT_EQ(plan.m, 5);
  EXPECT_EQ(plan.n, 68);
  EXPECT_EQ(plan.pllcfgr, 0x01104443u);
}

TEST(Stm32g474ClockTree, Hsi16Fallback) {
  // 16 MHz / 4 = 4 MHz, · 85; PLLSRC 2. 2 | 3<<4 | 85<<8 | 1<<20 | 1<<24.
  const auto plan = plan_or_fail(STM32G474_CLOCK_HSI16, STM32G474_HSI16_HZ);
  EXPECT_EQ(plan.m, 4);
  EXPECT_EQ(plan.n, 85);
  EXPECT_EQ(plan.pllcfgr, 0x01105532u);
  EXPECT_FALSE(stm32g474_clock_fd_capable(&plan));
  const auto crystal = plan_or_fail(STM32G474_CLOCK_HSE, 8 * kMHz);
  EXPECT_TRUE(stm32g474_clock_fd_capable(&crystal));
}

TEST(Stm32g474ClockTree, BoostModeAndFourWaitStatesAt170MHz) {
  const auto plan = plan_or_fail(STM32G474_CLOCK_HSE, 8 * kMHz);
  EXPECT_TRUE(plan.boost);
  EXPECT_EQ(plan.flash_latency, 4);
  // RM0440 Table 9, range 1 boost: 0 WS up to 34 MHz, 4 up to 170.
  EXPECT_EQ(stm32g474_flash_latency(34 * kMHz, true), 0);
  EXPECT_EQ(stm32g474_flash_latency(34 * kMHz + 1, true), 1);
  EXPECT_EQ(stm32g474_flash_latency(136 * kMHz, true), 3);
  // Range 1 normal: one per 30 MHz, 4 up to 150.
  EXPECT_EQ(stm32g474_flash_latency(150 * kMHz, false), 4);
  EXPECT_EQ(stm32g474_flash_latency(16 * kMHz, false), 0);
}

TEST(Stm32g474ClockTree, RefusesWhatItCannotReachExactly) {
  stm32g474_clock_plan plan{};
  plan.m = 77;
  // 7 MHz: only R 2 keeps the VCO (340 MHz) in range, and neither 7 MHz
  // (N 48.6) nor 1 MHz (below the PLL's 2.66 MHz input) divides it.
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 7 * kMHz, 170 * kMHz, 170 * kMHz, &plan),
            STM32G474_CLOCK_ERR_UNREACHABLE);
  // 80 MHz FDCAN kernel clock: 340 MHz / Q is 170, 85, 56.7 or 42.5.
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 8 * kMHz, 170 * kMHz, 80 * kMHz, &plan),
            STM32G474_CLOCK_ERR_UNREACHABLE);
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 8 * kMHz, 171 * kMHz, 171 * kMHz, &plan),
            STM32G474_CLOCK_ERR_UNREACHABLE);
  EXPECT_EQ(plan.m, 77) << "a refusal leaves the plan untouched";
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 3 * kMHz, 170 * kMHz, 170 * kMHz, &plan),
            STM32G474_CLOCK_ERR_INPUT);
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSI16, 8 * kMHz, 170 * kMHz, 170 * kMHz, &plan),
            STM32G474_CLOCK_ERR_INPUT);
  EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 8 * kMHz, 170 * kMHz, 170 * kMHz, nullptr),
            STM32G474_CLOCK_ERR_ARGUMENT);
}

TEST(Stm32g474ClockTree, EightyFiveMegahertzKernelClockFromQFour) {
  const auto plan = [] {
    stm32g474_clock_plan p{};
    EXPECT_EQ(stm32g474_clock_plan_for(STM32G474_CLOCK_HSE, 8 * kMHz, 170 * kMHz, 85 * kMHz, &p),
              STM32G474_CLOCK_OK);
    return p;
  }();
  EXPECT_EQ(plan.q, 4);
  EXPECT_EQ(plan.pllcfgr, 0x01305513u);  // Q/2 - 1 = 1 in bits 22:21
}

}  // namespace
