// FDCAN bit timing (boards/stm32g474/src/fdcan_timing.c) against values
// worked out by hand from RM0440's NBTP / DBTP / TDCR layouts:
//   NBTP = (NSJW-1) << 25 | (NBRP-1) << 16 | (NTSEG1-1) << 8 | (NTSEG2-1)
//   DBTP = TDC << 23 | (DBRP-1) << 16 | (DTSEG1-1) << 8 | (DTSEG2-1) << 4 | (DSJW-1)
//   TDCR = TDCO << 8 | TDCF
// and bit = 1 (sync) + seg1 + seg2 tq, sample point = (1 + seg1) / bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "stm32g474/fdcan_timing.h"

namespace {

constexpr std::uint32_t kMHz = 1000000u;

stm32g474_fdcan_timing compute_ok(std::uint32_t kernel_hz, std::uint32_t nominal, std::uint32_t data, bool fd) {
  stm32g474_fdcan_timing t{};
  EXPECT_EQ(stm32g474_fdcan_timing_compute(kernel_hz, nominal, data, fd, &t), STM32G474_FDCAN_TIMING_OK)
      << kernel_hz << " " << nominal << " " << data;
  return t;
}

TEST(Stm32g474FdcanTiming, OneMbitNominalAt170MHz) {
  // 170 MHz / 1 Mbit/s = 170 clocks a bit. Prescaler 1 gives 170 tq (<= 385).
  // Sample point 80 %: 0.8 * 170 = 136 tq from the bit's start = sync + 135,
  // so NTSEG1 135, NTSEG2 170 - 136 = 34, NSJW 34. 136 / 170 = 80.0 %.
  // NBTP = 33 << 25 | 0 << 16 | 134 << 8 | 33 = 0x42000000 | 0x8600 | 0x21.
  const auto t = compute_ok(170 * kMHz, 1 * kMHz, 5 * kMHz, true);
  EXPECT_EQ(t.nbtp, 0x42008621u);
  EXPECT_EQ(t.nominal.prescaler, 1u);
  EXPECT_EQ(t.nominal.bit_tq, 170u);
  EXPECT_EQ(t.nominal.seg1, 135u);
  EXPECT_EQ(t.nominal.seg2, 34u);
  EXPECT_EQ(t.nominal.sjw, 34u);
  EXPECT_EQ(t.nominal.sample_permille, 800u);
}

TEST(Stm32g474FdcanTiming, FiveMbitDataWithTransmitterDelayCompensation) {
  // 170 / 5 = 34 clocks a bit; DBRP 1 gives 34 tq (<= 1 + 32 + 16).
  // 75 %: 0.75 * 34 = 25.5, rounded to 26 = sync + 25: DTSEG1 25, DTSEG2 8,
  // DSJW 8; 26 / 34 = 76.47 % -> 765 permille. 5 Mbit/s > 1 Mbit/s and
  // DBRP <= 2: TDC on, TDCO = 26 tq * 1 = 26 mtq.
  // DBTP = 1 << 23 | 0 << 16 | 24 << 8 | 7 << 4 | 7 = 0x00801877,
  // TDCR = 26 << 8 = 0x1A00.
  const auto t = compute_ok(170 * kMHz, 1 * kMHz, 5 * kMHz, true);
  EXPECT_TRUE(t.fd);
  EXPECT_EQ(t.dbtp, 0x00801877u);
  EXPECT_EQ(t.tdcr, 0x00001A00u);
  EXPECT_EQ(t.data.prescaler, 1u);
  EXPECT_EQ(t.data.bit_tq, 34u);
  EXPECT_EQ(t.data.seg1, 25u);
  EXPECT_EQ(t.data.seg2, 8u);
  EXPECT_EQ(t.data.sjw, 8u);
  EXPECT_EQ(t.data.sample_permille, 765u);
  EXPECT_TRUE(t.tdc);
  EXPECT_EQ(t.tdc_offset, 26u);
  EXPECT_FALSE(t.tdc_unavailable);
  EXPECT_TRUE(stm32g474_fdcan_timing_fd_ok(&t));
}

TEST(Stm32g474FdcanTiming, TwoMbitDataAt170MHzCannotHaveTdc) {
  // 170 / 2 = 85 clocks a bit = 5 * 17: DBRP 1 (85 tq) and DBRP 2 (42.5)
  // do not fit, DBRP 5 gives 17 tq. 0.75 * 17 = 12.75 -> 13 = sync + 12:
  // DTSEG1 12, DTSEG2 4; 13 / 17 = 76.5 %. TDC needs DBRP <= 2: unavailable.
  // DBTP = 4 << 16 | 11 << 8 | 3 << 4 | 3 = 0x00040B33.
  const auto t = compute_ok(170 * kMHz, 1 * kMHz, 2 * kMHz, true);
  EXPECT_EQ(t.dbtp, 0x00040B33u);
  EXPECT_EQ(t.tdcr, 0u);
  EXPECT_EQ(t.data.prescaler, 5u);
  EXPECT_EQ(t.data.bit_tq, 17u);
  EXPECT_EQ(t.data.seg1, 12u);
  EXPECT_EQ(t.data.seg2, 4u);
  EXPECT_EQ(t.data.sample_permille, 765u);
  EXPECT_FALSE(t.tdc);
  EXPECT_EQ(t.tdc_offset, 0u);
  EXPECT_TRUE(t.tdc_unavailable);
  EXPECT_FALSE(stm32g474_fdcan_timing_fd_ok(&t));
}

TEST(Stm32g474FdcanTiming, TenMbitAndOneMbitDataAt170MHz) {
  // 10 Mbit/s: 17 clocks, DBRP 1, 17 tq, DTSEG1 12, DTSEG2 4, TDCO 13.
  // DBTP = 1 << 23 | 11 << 8 | 3 << 4 | 3 = 0x00800B33, TDCR 0x0D00.
  const auto fast = compute_ok(170 * kMHz, 1 * kMHz, 10 * kMHz, true);
  EXPECT_EQ(fast.dbtp, 0x00800B33u);
  EXPECT_EQ(fast.tdcr, 0x00000D00u);
  // 1 Mbit/s data (FD without a faster data phase): 170 clocks; 170 and 85
  // tq are too many, DBRP 5 gives 34 tq as at 5 Mbit/s: DBTP 0x00041877.
  // No TDC wanted at 1 Mbit/s, so nothing is missing either.
  const auto slow = compute_ok(170 * kMHz, 1 * kMHz, 1 * kMHz, true);
  EXPECT_EQ(slow.dbtp, 0x00041877u);
  EXPECT_FALSE(slow.tdc);
  EXPECT_FALSE(slow.tdc_unavailable);
  EXPECT_TRUE(stm32g474_fdcan_timing_fd_ok(&slow));
}

TEST(Stm32g474FdcanTiming, RatesThatAreNoWholeNumberOfClocksAreRefused) {
  // 170 / 4 = 42.5 and 170 / 8 = 21.25 clocks a bit; 170 / 0.8 = 212.5.
  stm32g474_fdcan_timing t;
  std::memset(&t, 0xA5, sizeof t);
  const stm32g474_fdcan_timing before = t;
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 1 * kMHz, 4 * kMHz, true, &t),
            STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 1 * kMHz, 8 * kMHz, true, &t),
            STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 800000u, 0u, false, &t),
            STM32G474_FDCAN_TIMING_ERR_NOMINAL_UNREACHABLE);
  EXPECT_EQ(std::memcmp(&t, &before, sizeof t), 0);  // untouched on error
}

TEST(Stm32g474FdcanTiming, TheSmallestPrescalerWhoseBitSplitsIsChosen) {
  // 500 kbit/s: 340 clocks. Prescaler 1: 340 tq, 80 % = 272 -> NTSEG1 271 >
  // 256. Prescaler 2: 170 tq as at 1 Mbit/s.
  // NBTP = 33 << 25 | 1 << 16 | 134 << 8 | 33 = 0x42018621.
  const auto t500 = compute_ok(170 * kMHz, 500000u, 0u, false);
  EXPECT_EQ(t500.nominal.prescaler, 2u);
  EXPECT_EQ(t500.nbtp, 0x42018621u);
  // 125 kbit/s: 1360 clocks = 2^4 * 5 * 17. Prescalers 1, 2, 4 give 1360,
  // 680, 340 tq: too many; 5 gives 272 tq: 0.8 * 272 = 217.6 -> 218,
  // NTSEG1 217, NTSEG2 54; 218 / 272 = 80.15 % -> 801 permille.
  const auto t125 = compute_ok(170 * kMHz, 125000u, 0u, false);
  EXPECT_EQ(t125.nominal.prescaler, 5u);
  EXPECT_EQ(t125.nominal.bit_tq, 272u);
  EXPECT_EQ(t125.nominal.seg1, 217u);
  EXPECT_EQ(t125.nominal.seg2, 54u);
  EXPECT_EQ(t125.nominal.sample_permille, 801u);
}

TEST(Stm32g474FdcanTiming, OtherKernelClocksReachWhat170MHzCannot) {
  // 160 MHz: 4 Mbit/s = 40 clocks, DBRP 1, 40 tq; 0.75 * 40 = 30 -> DTSEG1
  // 29, DTSEG2 10; TDCO 30. DBTP = 1 << 23 | 28 << 8 | 9 << 4 | 9.
  const auto t4 = compute_ok(160 * kMHz, 1 * kMHz, 4 * kMHz, true);
  EXPECT_EQ(t4.dbtp, 0x00801C99u);
  EXPECT_EQ(t4.tdc_offset, 30u);
  // 160 MHz, 2 Mbit/s = 80 clocks: DBRP 1 gives 80 tq (> 49), DBRP 2 gives
  // 40: TDC still possible, TDCO = 30 tq * 2 = 60 mtq.
  const auto t2 = compute_ok(160 * kMHz, 1 * kMHz, 2 * kMHz, true);
  EXPECT_EQ(t2.data.prescaler, 2u);
  EXPECT_TRUE(t2.tdc);
  EXPECT_EQ(t2.tdc_offset, 60u);
  EXPECT_EQ(t2.tdcr, 60u << 8);
  // 80 MHz, 8 Mbit/s = 10 clocks: 10 tq, 0.75 * 10 = 7.5 -> 8: DTSEG1 7, DTSEG2 2.
  const auto t8 = compute_ok(80 * kMHz, 1 * kMHz, 8 * kMHz, true);
  EXPECT_EQ(t8.data.bit_tq, 10u);
  EXPECT_EQ(t8.data.seg1, 7u);
  EXPECT_EQ(t8.data.seg2, 2u);
  EXPECT_EQ(t8.tdc_offset, 8u);
}

TEST(Stm32g474FdcanTiming, At85MHzTwoMbitIsOutOfReach) {
  // 85 MHz (VCO 340 MHz / Q 4): 1 Mbit/s = 85 tq, 0.8 * 85 = 68 = sync + 67,
  // NTSEG2 17: NBTP = 16 << 25 | 66 << 8 | 16 = 0x20004210, 80.0 %.
  // 5 Mbit/s = 17 clocks: DBRP 1, 17 tq as at 10 Mbit/s from 170 MHz.
  const auto t = compute_ok(85 * kMHz, 1 * kMHz, 5 * kMHz, true);
  EXPECT_EQ(t.nbtp, 0x20004210u);
  EXPECT_EQ(t.nominal.sample_permille, 800u);
  EXPECT_EQ(t.dbtp, 0x00800B33u);
  EXPECT_EQ(t.tdcr, 0x00000D00u);
  // 2 Mbit/s = 42.5 clocks.
  stm32g474_fdcan_timing out{};
  EXPECT_EQ(stm32g474_fdcan_timing_compute(85 * kMHz, 1 * kMHz, 2 * kMHz, true, &out),
            STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE);
}

TEST(Stm32g474FdcanTiming, EveryComputedTimingIsExactAndWithinTheRegisterRanges) {
  const std::uint32_t clocks[] = {8 * kMHz, 16 * kMHz, 40 * kMHz, 80 * kMHz, 160 * kMHz, 170 * kMHz};
  const std::uint32_t nominals[] = {125000u, 250000u, 500000u, 1000000u};
  const std::uint32_t datas[] = {1000000u, 2000000u, 4000000u, 5000000u, 8000000u};
  int computed = 0;
  for (const auto clock : clocks) {
    for (const auto nominal : nominals) {
      for (const auto data : datas) {
        stm32g474_fdcan_timing t{};
        if (stm32g474_fdcan_timing_compute(clock, nominal, data, true, &t) != STM32G474_FDCAN_TIMING_OK) continue;
        ++computed;
        const auto& n = t.nominal;
        const auto& d = t.data;
        EXPECT_EQ(std::uint64_t{n.prescaler} * n.bit_tq * nominal, clock);
        EXPECT_EQ(std::uint64_t{d.prescaler} * d.bit_tq * data, clock);
        EXPECT_EQ(n.bit_tq, 1u + n.seg1 + n.seg2);
        EXPECT_EQ(d.bit_tq, 1u + d.seg1 + d.seg2);
        EXPECT_TRUE(n.prescaler >= 1 && n.prescaler <= 512 && n.seg1 >= 1 && n.seg1 <= 256 && n.seg2 >= 1 &&
                    n.seg2 <= 128 && n.sjw == n.seg2);
        EXPECT_TRUE(d.prescaler >= 1 && d.prescaler <= 32 && d.seg1 >= 1 && d.seg1 <= 32 && d.seg2 >= 1 &&
                    d.seg2 <= 16 && d.sjw == d.seg2);
        EXPECT_NEAR(n.sample_permille, 800, 70) << clock << " " << nominal;
        EXPECT_NEAR(d.sample_permille, 750, 70) << clock << " " << data;
        // The register words hold exactly these fields, minus one.
        EXPECT_EQ((t.nbtp >> 25) + 1u, n.sjw);
        EXPECT_EQ(((t.nbtp >> 16) & 0x1FFu) + 1u, n.prescaler);
        EXPECT_EQ(((t.nbtp >> 8) & 0xFFu) + 1u, n.seg1);
        EXPECT_EQ((t.nbtp & 0x7Fu) + 1u, n.seg2);
        EXPECT_EQ(((t.dbtp >> 16) & 0x1Fu) + 1u, d.prescaler);
        EXPECT_EQ(((t.dbtp >> 8) & 0x1Fu) + 1u, d.seg1);
        EXPECT_EQ(((t.dbtp >> 4) & 0xFu) + 1u, d.seg2);
        EXPECT_EQ((t.dbtp & 0xFu) + 1u, d.sjw);
        EXPECT_EQ((t.dbtp >> 23) & 1u, t.tdc ? 1u : 0u);
        EXPECT_EQ(t.tdc || t.tdc_unavailable, data > 1000000u);
      }
    }
  }
  EXPECT_GT(computed, 40);
}

TEST(Stm32g474FdcanTiming, TooFewTqPerBitAreRefused) {
  // 8 MHz, 1 Mbit/s: 8 tq, the shortest nominal bit accepted.
  // 0.8 * 8 = 6.4 -> 6: NTSEG1 5, NTSEG2 2, 750 permille.
  const auto t = compute_ok(8 * kMHz, 1 * kMHz, 0u, false);
  EXPECT_EQ(t.nominal.bit_tq, 8u);
  EXPECT_EQ(t.nominal.seg1, 5u);
  EXPECT_EQ(t.nominal.seg2, 2u);
  stm32g474_fdcan_timing out{};
  EXPECT_EQ(stm32g474_fdcan_timing_compute(7 * kMHz, 1 * kMHz, 0u, false, &out),
            STM32G474_FDCAN_TIMING_ERR_NOMINAL_UNREACHABLE);
  // Data phase: 5 tq is the minimum. 170 / 34 = 5; 170 / 85 = 2.
  const auto t34 = compute_ok(170 * kMHz, 1 * kMHz, 34 * kMHz, true);
  EXPECT_EQ(t34.data.bit_tq, 5u);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 1 * kMHz, 85 * kMHz, true, &out),
            STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE);
}

TEST(Stm32g474FdcanTiming, ArgumentsAreChecked) {
  stm32g474_fdcan_timing t{};
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 1 * kMHz, 5 * kMHz, true, nullptr),
            STM32G474_FDCAN_TIMING_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(0u, 1 * kMHz, 5 * kMHz, true, &t), STM32G474_FDCAN_TIMING_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 0u, 5 * kMHz, true, &t), STM32G474_FDCAN_TIMING_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 2 * kMHz, 5 * kMHz, true, &t),
            STM32G474_FDCAN_TIMING_ERR_ARGUMENT);  // nominal above 1 Mbit/s
  EXPECT_EQ(stm32g474_fdcan_timing_compute(170 * kMHz, 1 * kMHz, 500000u, true, &t),
            STM32G474_FDCAN_TIMING_ERR_ARGUMENT);  // data slower than nominal
  EXPECT_FALSE(stm32g474_fdcan_timing_fd_ok(nullptr));
}

TEST(Stm32g474FdcanTiming, ClassicLeavesTheDataPhaseAtItsReset) {
  const auto t = compute_ok(170 * kMHz, 1 * kMHz, 0u, false);  // data rate ignored
  EXPECT_FALSE(t.fd);
  EXPECT_EQ(t.dbtp, 0x00000A33u);
  EXPECT_EQ(t.tdcr, 0u);
  EXPECT_EQ(t.data.bit_tq, 0u);
  EXPECT_FALSE(t.tdc_unavailable);
  EXPECT_FALSE(stm32g474_fdcan_timing_fd_ok(&t));
}

}  // namespace
