// The FDCAN driver (boards/stm32g474/src/fdcan.c) on a register block and
// message RAM in memory. Plain memory reads back what was written and has
// no side effects, so FakeFdcan starts from the reset values of RM0440 §44.4
// and the tests play the hardware's part by hand between calls: TXFQS and
// RXFnS indexes, write-1-to-clear IR flags, INIT set on bus-off.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>

#include "stm32g474/fdcan.h"
#include "stm32g474/fdcan_regs.h"

namespace {

constexpr std::uint32_t kMHz = 1000000u;
constexpr std::uint32_t kJunk = 0xDEADBEEFu;

struct FakeFdcan {
  std::array<std::uint32_t, 0x400 / 4> regs{};  // an instance's 1 KB slot
  std::array<std::uint32_t, STM32G474_FDCAN_RAM_WORDS> ram{};

  FakeFdcan() {
    reg(STM32G474_FDCAN_CCCR) = 0x00000001u;  // INIT
    reg(STM32G474_FDCAN_NBTP) = 0x06000A03u;
    reg(STM32G474_FDCAN_DBTP) = 0x00000A33u;
    reg(STM32G474_FDCAN_PSR) = 0x00000707u;
    reg(STM32G474_FDCAN_XIDAM) = 0x1FFFFFFFu;
    reg(STM32G474_FDCAN_TXFQS) = 0x00000003u;  // 3 free, put 0
    ram.fill(kJunk);  // what the RAM holds at power-up is unknown
  }
  std::uint32_t& reg(std::uint32_t offset) { return regs[offset / 4]; }
  std::uint32_t& ram_at(stm32g474_fdcan_ram_section section, std::uint32_t index, std::uint32_t word = 0) {
    const std::int32_t offset = stm32g474_fdcan_ram_offset(section, index);
    EXPECT_GE(offset, 0);
    return ram[static_cast<std::uint32_t>(offset) / 4 + word];
  }
  // TXFQS as the controller shows it: free level, get and put index.
  void tx_fifo(std::uint32_t free, std::uint32_t get, std::uint32_t put) {
    reg(STM32G474_FDCAN_TXFQS) = free | (get << 8) | (put << 16) | (free == 0 ? (1u << 21) : 0u);
  }
  // RXFnS: fill level and get index.
  void rx_fifo(int fifo, std::uint32_t fill, std::uint32_t get) {
    reg(fifo == 0 ? STM32G474_FDCAN_RXF0S : STM32G474_FDCAN_RXF1S) = fill | (get << 8);
  }
  void rx_element(int fifo, std::uint32_t index, std::uint32_t r0, std::uint32_t r1, std::uint32_t first_data) {
    const auto section = fifo == 0 ? STM32G474_FDCAN_RAM_RX_FIFO0 : STM32G474_FDCAN_RAM_RX_FIFO1;
    ram_at(section, index, 0) = r0;
    ram_at(section, index, 1) = r1;
    ram_at(section, index, 2) = first_data;
  }
};

hycol_can_frame frame(std::uint32_t id, std::uint8_t len, std::uint8_t flags) {
  hycol_can_frame f{};
  f.id = id;
  f.len = len;
  f.flags = flags;
  for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
  return f;
}

class Stm32g474Fdcan : public ::testing::Test {
 protected:
  // FD at 1 / 5 Mbit/s from 170 MHz, no filters; IR's written flags cleared
  // as the hardware would.
  void start_fd() {
    ASSERT_EQ(stm32g474_fdcan_init(&can_, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 1 * kMHz, 5 * kMHz,
                                   true, nullptr, 0),
              STM32G474_FDCAN_OK);
    fake_.reg(STM32G474_FDCAN_IR) = 0;
  }
  FakeFdcan fake_;
  stm32g474_fdcan can_{};
};

TEST_F(Stm32g474Fdcan, InitWritesTimingFiltersAndLeavesInit) {
  const stm32g474_fdcan_filter filters[] = {
      {0x123, 0x7FF, false, 0},            // one standard id into FIFO 0
      {0x140, 0x7F0, false, 1},            // 0x140..0x14F into FIFO 1
      {0x00008001, 0x1FFFFFFF, true, 1},   // one extended id into FIFO 1
  };
  ASSERT_EQ(stm32g474_fdcan_init(&can_, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 1 * kMHz, 5 * kMHz, true,
                                 filters, 3),
            STM32G474_FDCAN_OK);
  // Timing of test_stm32g474_fdcan_timing.cpp.
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_NBTP), 0x42008621u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_DBTP), 0x00801877u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TDCR), 0x00001A00u);
  // Out of INIT (bit 0), CCE (bit 1) gone with it; FDOE (8) and BRSE (9) on.
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_CCCR), 0x00000300u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBC), 0u);  // TFQM 0: FIFO
  // LSE 1 << 24 | LSS 2 << 16 | ANFS reject 2 << 4 | ANFE reject 2 << 2 | RRFS | RRFE.
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_RXGFC), 0x0102002Bu);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_XIDAM), 0x1FFFFFFFu);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_IE), 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_ILE), 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_IR), 0x00FFFFFFu);  // every flag written 1: cleared

  // Filters: SFT classic 2 << 30 | SFEC 1 << 27 (FIFO 0) or 2 << 27 (FIFO 1)
  // | SFID1 << 16 | mask; extended F0 = EFEC 2 << 29 | id, F1 = EFT 2 << 30 | mask.
  EXPECT_EQ(fake_.ram[0], 0x892307FFu);
  EXPECT_EQ(fake_.ram[1], 0x914007F0u);
  EXPECT_EQ(fake_.ram[0x70 / 4], 0x40008001u);
  EXPECT_EQ(fake_.ram[0x70 / 4 + 1], 0x9FFFFFFFu);
  // The rest of the instance's RAM is cleared.
  for (std::size_t w = 0; w < fake_.ram.size(); ++w) {
    if (w == 0 || w == 1 || w == 0x70 / 4 || w == 0x70 / 4 + 1) continue;
    EXPECT_EQ(fake_.ram[w], 0u) << w;
  }
  EXPECT_TRUE(can_.running);
  EXPECT_TRUE(stm32g474_fdcan_fd_ok(&can_));
}

TEST_F(Stm32g474Fdcan, WithoutFiltersEveryDataFrameGoesToFifo0) {
  // Classic 500 kbit/s: prescaler 2, 170 tq; NBTP 0x42018621. DBTP keeps
  // its reset value, TDCR 0, CCCR neither FDOE nor BRSE.
  ASSERT_EQ(stm32g474_fdcan_init(&can_, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 500000u, 0u, false,
                                 nullptr, 0),
            STM32G474_FDCAN_OK);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_NBTP), 0x42018621u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_DBTP), 0x00000A33u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TDCR), 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_CCCR), 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_RXGFC), 0x00000003u);  // no lists, accept into FIFO 0, no remote frames
  EXPECT_FALSE(stm32g474_fdcan_fd_ok(&can_));
}

TEST_F(Stm32g474Fdcan, InitRefusesBadConfigurationBeforeTouchingTheHardware) {
  const FakeFdcan reset;
  auto untouched = [&]() {
    return fake_.regs == reset.regs && fake_.ram == reset.ram;
  };
  auto init = [&](std::uint32_t data, const stm32g474_fdcan_filter* filters, std::uint8_t count) {
    return stm32g474_fdcan_init(&can_, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 1 * kMHz, data, true,
                                filters, count);
  };
  EXPECT_EQ(init(4 * kMHz, nullptr, 0), STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE);
  EXPECT_TRUE(untouched());
  stm32g474_fdcan_filter many[9];
  for (std::uint32_t i = 0; i < 9; ++i) many[i] = {0x100 + i, 0x1FFFFFFF, true, 0};
  EXPECT_EQ(init(5 * kMHz, many, 9), STM32G474_FDCAN_ERR_FILTERS);  // 8 extended filter elements
  const stm32g474_fdcan_filter fifo2[] = {{0x123, 0x7FF, false, 2}};
  EXPECT_EQ(init(5 * kMHz, fifo2, 1), STM32G474_FDCAN_ERR_FILTERS);
  const stm32g474_fdcan_filter wide[] = {{0x800, 0x7FF, false, 0}};
  EXPECT_EQ(init(5 * kMHz, wide, 1), STM32G474_FDCAN_RAM_ERR_ID);
  EXPECT_EQ(init(5 * kMHz, nullptr, 1), STM32G474_FDCAN_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_init(nullptr, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 1 * kMHz, 5 * kMHz, true,
                                 nullptr, 0),
            STM32G474_FDCAN_ERR_ARGUMENT);
  EXPECT_TRUE(untouched());
  EXPECT_FALSE(can_.running);

  // All 8 extended elements are usable: the last at 0x70 + 7 * 8,
  // F0 = EFEC 1 << 29 | 0x107.
  EXPECT_EQ(init(5 * kMHz, many, 8), STM32G474_FDCAN_OK);
  EXPECT_EQ(fake_.ram[(0x70 + 7 * 8) / 4], 0x20000107u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_RXGFC) >> 24, 8u);
}

TEST_F(Stm32g474Fdcan, SendWritesThePutElementAndRequestsIt) {
  start_fd();
  fake_.tx_fifo(3, 1, 1);  // the controller has moved on to element 1
  const hycol_can_frame f = frame(0x123, 12, HYCOL_CAN_FD | HYCOL_CAN_BRS);
  ASSERT_EQ(stm32g474_fdcan_send(&can_, &f), STM32G474_FDCAN_OK);
  // Element 1 at 0x278 + 72: T0 = 0x123 << 18, T1 = FDF | BRS | DLC 9 << 16.
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 1, 0), 0x048C0000u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 1, 1), 0x00390000u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 1, 2), 0x04030201u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 1, 4), 0x0C0B0A09u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 0, 0), 0u);  // other elements untouched
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBAR), 1u << 1);
  EXPECT_EQ(can_.counters.frames_sent, 1u);

  // The hardware accepted it: put index 2.
  fake_.tx_fifo(2, 1, 2);
  const hycol_can_frame classic = frame(0x1ABCDEF0, 8, HYCOL_CAN_EXTENDED);
  ASSERT_EQ(stm32g474_fdcan_send(&can_, &classic), STM32G474_FDCAN_OK);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 2, 0), 0x5ABCDEF0u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 2, 1), 0x00080000u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBAR), 1u << 2);
  EXPECT_EQ(can_.counters.frames_sent, 2u);
}

TEST_F(Stm32g474Fdcan, SendToAFullFifoIsBusy) {
  start_fd();
  fake_.tx_fifo(0, 0, 0);  // TFQF
  const hycol_can_frame f = frame(0x010, 8, 0);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &f), STM32G474_FDCAN_ERR_BUSY);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &f), STM32G474_FDCAN_ERR_BUSY);
  EXPECT_EQ(can_.counters.tx_full, 2u);
  EXPECT_EQ(can_.counters.frames_sent, 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBAR), 0u);
  EXPECT_EQ(fake_.ram_at(STM32G474_FDCAN_RAM_TX_BUFFERS, 0, 0), 0u);
}

TEST_F(Stm32g474Fdcan, SendRefusesWhatTheControllerCannotSend) {
  const hycol_can_frame fd = frame(0x010, 16, HYCOL_CAN_FD);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &fd), STM32G474_FDCAN_ERR_OFFLINE);  // never initialized
  ASSERT_EQ(stm32g474_fdcan_init(&can_, fake_.regs.data(), fake_.ram.data(), 170 * kMHz, 1 * kMHz, 0u, false,
                                 nullptr, 0),
            STM32G474_FDCAN_OK);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &fd), STM32G474_FDCAN_ERR_NOT_FD);
  const hycol_can_frame long_classic = frame(0x010, 12, 0);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &long_classic), STM32G474_FDCAN_RAM_ERR_LENGTH);
  const hycol_can_frame wide = frame(0x800, 8, 0);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &wide), STM32G474_FDCAN_RAM_ERR_ID);
  fake_.reg(STM32G474_FDCAN_CCCR) |= STM32G474_FDCAN_CCCR_INIT;  // the controller stopped itself
  const hycol_can_frame ok = frame(0x010, 8, 0);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &ok), STM32G474_FDCAN_ERR_OFFLINE);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, nullptr), STM32G474_FDCAN_ERR_ARGUMENT);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBAR), 0u);
  EXPECT_EQ(can_.counters.frames_sent, 0u);
}

TEST_F(Stm32g474Fdcan, ReceiveReadsTheGetElementAndAcknowledgesIt) {
  start_fd();
  hycol_can_frame f{};
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), 0);  // nothing pending
  // One frame in FIFO 0 at get index 2: extended 0x00008001, FD + BRS, DLC 10
  // (16 bytes), accepted by filter 2.
  fake_.rx_fifo(0, 1, 2);
  fake_.rx_element(0, 2, (1u << 30) | 0x00008001u, (2u << 24) | (1u << 21) | (1u << 20) | (10u << 16), 0x44332211u);
  ASSERT_EQ(stm32g474_fdcan_receive(&can_, &f), 1);
  EXPECT_EQ(f.id, 0x00008001u);
  EXPECT_EQ(f.len, 16);
  EXPECT_EQ(f.flags, HYCOL_CAN_EXTENDED | HYCOL_CAN_FD | HYCOL_CAN_BRS);
  EXPECT_EQ(f.data[0], 0x11);
  EXPECT_EQ(f.data[3], 0x44);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_RXF0A), 2u);
  EXPECT_EQ(can_.counters.frames_received, 1u);
  fake_.rx_fifo(0, 0, 0);  // the acknowledge emptied it
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), 0);
  EXPECT_EQ(can_.counters.frames_received, 1u);
}

TEST_F(Stm32g474Fdcan, ReceiveSkipsRemoteFramesAndAlternatesTheFifos) {
  start_fd();
  // FIFO 1: a remote frame at get index 0, then a data frame at 1.
  fake_.rx_fifo(1, 2, 0);
  fake_.rx_element(1, 0, (1u << 29) | (0x055u << 18), 0u, 0u);
  fake_.rx_element(1, 1, 0x056u << 18, 1u << 16, 0x000000ABu);
  hycol_can_frame f{};
  ASSERT_EQ(stm32g474_fdcan_receive(&can_, &f), 1);
  EXPECT_EQ(f.id, 0x056u);
  EXPECT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0xAB);
  EXPECT_EQ(can_.counters.rx_remote, 1u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_RXF1A), 1u);  // both elements freed

  // Both FIFOs hold a frame: FIFO 1 was served last, so FIFO 0 goes first,
  // then FIFO 1 although FIFO 0 still holds one.
  fake_.rx_fifo(0, 2, 0);
  fake_.rx_element(0, 0, 0x100u << 18, 0u, 0u);
  fake_.rx_fifo(1, 1, 2);
  fake_.rx_element(1, 2, 0x200u << 18, 0u, 0u);
  ASSERT_EQ(stm32g474_fdcan_receive(&can_, &f), 1);
  EXPECT_EQ(f.id, 0x100u);
  fake_.rx_fifo(0, 1, 1);
  fake_.rx_element(0, 1, 0x101u << 18, 0u, 0u);
  ASSERT_EQ(stm32g474_fdcan_receive(&can_, &f), 1);
  EXPECT_EQ(f.id, 0x200u);
  fake_.rx_fifo(1, 0, 0);
  ASSERT_EQ(stm32g474_fdcan_receive(&can_, &f), 1);
  EXPECT_EQ(f.id, 0x101u);
  EXPECT_EQ(can_.counters.frames_received, 4u);
}

TEST_F(Stm32g474Fdcan, ReceiveRefusesImpossibleFifoStatus) {
  start_fd();
  hycol_can_frame f{};
  fake_.rx_fifo(0, 1, 3);  // get index 3 of a 3-element FIFO
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), STM32G474_FDCAN_ERR_HARDWARE);
  fake_.rx_fifo(0, 4, 0);
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), STM32G474_FDCAN_ERR_HARDWARE);
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, nullptr), STM32G474_FDCAN_ERR_ARGUMENT);
}

TEST_F(Stm32g474Fdcan, LostAndFullFifoFlagsAreCountedAndCleared) {
  start_fd();
  hycol_can_frame f{};
  // RF0L (bit 2) and RF0N (bit 0): the loss is counted, only RF0L written back.
  fake_.reg(STM32G474_FDCAN_IR) = STM32G474_FDCAN_IR_RF0L | STM32G474_FDCAN_IR_RF0N;
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), 0);
  EXPECT_EQ(can_.counters.rx_lost, 1u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_IR), STM32G474_FDCAN_IR_RF0L);
  fake_.reg(STM32G474_FDCAN_IR) = STM32G474_FDCAN_IR_RF0N;  // write-1-to-clear, as the hardware does
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), 0);
  EXPECT_EQ(can_.counters.rx_lost, 1u);  // not counted twice
  // Both FIFOs lost a frame, FIFO 1 filled up.
  fake_.reg(STM32G474_FDCAN_IR) = STM32G474_FDCAN_IR_RF0L | STM32G474_FDCAN_IR_RF1L | STM32G474_FDCAN_IR_RF1F;
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), 0);
  EXPECT_EQ(can_.counters.rx_lost, 3u);
  EXPECT_EQ(can_.counters.rx_fifo_full, 1u);
}

TEST_F(Stm32g474Fdcan, PollReadsErrorCountersAndStates) {
  start_fd();
  // ECR: TEC 0x85, REC 0x12 << 8, RP (bit 15), CEL 3 << 16.
  // PSR: LEC 3 (ack error), EP (bit 5), EW (bit 6), DLEC 6 (CRC) << 8.
  fake_.reg(STM32G474_FDCAN_ECR) = 0x85u | (0x12u << 8) | (1u << 15) | (3u << 16);
  fake_.reg(STM32G474_FDCAN_PSR) = 3u | (1u << 5) | (1u << 6) | (6u << 8);
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.last_tec, 0x85u);
  EXPECT_EQ(can_.counters.last_rec, 0x12u);
  EXPECT_TRUE(can_.counters.receive_error_passive);
  EXPECT_EQ(can_.counters.protocol_errors, 3u);
  EXPECT_EQ(can_.counters.last_error_code, 3u);
  EXPECT_EQ(can_.counters.last_data_error_code, 6u);
  EXPECT_TRUE(can_.counters.error_passive);
  EXPECT_TRUE(can_.counters.error_warning);
  EXPECT_FALSE(can_.counters.bus_off);
  // Next tick: counters back down, LEC 7 (no change) keeps the last code,
  // CEL 2 more errors.
  fake_.reg(STM32G474_FDCAN_ECR) = 0x10u | (2u << 16);
  fake_.reg(STM32G474_FDCAN_PSR) = 0x707u;
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.last_tec, 0x10u);
  EXPECT_EQ(can_.counters.last_data_error_code, 6u);
  EXPECT_EQ(can_.counters.last_rec, 0u);
  EXPECT_FALSE(can_.counters.receive_error_passive);
  EXPECT_EQ(can_.counters.protocol_errors, 5u);
  EXPECT_EQ(can_.counters.last_error_code, 3u);
  EXPECT_FALSE(can_.counters.error_passive);
  EXPECT_FALSE(can_.counters.error_warning);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_CCCR), 0x00000300u);  // nothing to recover: untouched
}

TEST_F(Stm32g474Fdcan, BusOffIsDetectedRecoveredAndCounted) {
  start_fd();
  stm32g474_fdcan_poll(&can_);  // a healthy bus: nothing to count
  EXPECT_EQ(can_.counters.bus_offs, 0u);
  EXPECT_EQ(can_.counters.recoveries, 0u);
  // The controller went bus-off: PSR.BO (bit 7) with EP, EW; it set INIT.
  fake_.reg(STM32G474_FDCAN_PSR) = (1u << 7) | (1u << 6) | (1u << 5);
  fake_.reg(STM32G474_FDCAN_ECR) = 0xFFu;
  fake_.reg(STM32G474_FDCAN_CCCR) |= STM32G474_FDCAN_CCCR_INIT;
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.bus_offs, 1u);
  EXPECT_TRUE(can_.counters.bus_off);
  EXPECT_EQ(can_.counters.recoveries, 0u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_CCCR), 0x00000300u);  // INIT cleared, FDOE / BRSE kept
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_TXBCR), 0x7u);        // stale frames cancelled
  const hycol_can_frame f = frame(0x010, 8, 0);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &f), STM32G474_FDCAN_ERR_OFFLINE);  // still recovering

  // Waiting for 129 x 11 recessive bits: BO still set, INIT clear.
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.bus_offs, 1u);
  EXPECT_EQ(can_.counters.recoveries, 0u);

  // Rejoined: BO clear, counters reset.
  fake_.reg(STM32G474_FDCAN_PSR) = 7u;
  fake_.reg(STM32G474_FDCAN_ECR) = 0u;
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.recoveries, 1u);
  EXPECT_FALSE(can_.counters.bus_off);
  EXPECT_EQ(stm32g474_fdcan_send(&can_, &f), STM32G474_FDCAN_OK);
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.recoveries, 1u);  // one exit, counted once

  // And again.
  fake_.reg(STM32G474_FDCAN_PSR) = 1u << 7;
  fake_.reg(STM32G474_FDCAN_CCCR) |= STM32G474_FDCAN_CCCR_INIT;
  stm32g474_fdcan_poll(&can_);
  EXPECT_EQ(can_.counters.bus_offs, 2u);
  EXPECT_EQ(fake_.reg(STM32G474_FDCAN_CCCR) & STM32G474_FDCAN_CCCR_INIT, 0u);
}

TEST_F(Stm32g474Fdcan, PollAndReceiveBeforeInitDoNothing) {
  stm32g474_fdcan_poll(nullptr);
  stm32g474_fdcan_poll(&can_);  // zeroed: not running, no register block
  hycol_can_frame f{};
  EXPECT_EQ(stm32g474_fdcan_receive(&can_, &f), STM32G474_FDCAN_ERR_OFFLINE);
  EXPECT_FALSE(stm32g474_fdcan_fd_ok(&can_));
  EXPECT_FALSE(stm32g474_fdcan_fd_ok(nullptr));
}

TEST_F(Stm32g474Fdcan, RegisterOffsetsAreRm0440s) {
  // The offsets the driver relies on, from the RM0440 register map.
  EXPECT_EQ(STM32G474_FDCAN_DBTP, 0x00Cu);
  EXPECT_EQ(STM32G474_FDCAN_CCCR, 0x018u);
  EXPECT_EQ(STM32G474_FDCAN_NBTP, 0x01Cu);
  EXPECT_EQ(STM32G474_FDCAN_ECR, 0x040u);
  EXPECT_EQ(STM32G474_FDCAN_PSR, 0x044u);
  EXPECT_EQ(STM32G474_FDCAN_TDCR, 0x048u);
  EXPECT_EQ(STM32G474_FDCAN_IR, 0x050u);
  EXPECT_EQ(STM32G474_FDCAN_RXGFC, 0x080u);
  EXPECT_EQ(STM32G474_FDCAN_XIDAM, 0x084u);
  EXPECT_EQ(STM32G474_FDCAN_RXF0S, 0x090u);
  EXPECT_EQ(STM32G474_FDCAN_RXF0A, 0x094u);
  EXPECT_EQ(STM32G474_FDCAN_RXF1S, 0x098u);
  EXPECT_EQ(STM32G474_FDCAN_RXF1A, 0x09Cu);
  EXPECT_EQ(STM32G474_FDCAN_TXBC, 0x0C0u);
  EXPECT_EQ(STM32G474_FDCAN_TXFQS, 0x0C4u);
  EXPECT_EQ(STM32G474_FDCAN_TXBAR, 0x0CCu);
  EXPECT_EQ(STM32G474_FDCAN_TXBCR, 0x0D0u);
  EXPECT_EQ(STM32G474_FDCAN_TXEFA, 0x0E8u);
  EXPECT_EQ(STM32G474_FDCAN_CKDIV, 0x100u);
  EXPECT_EQ(STM32G474_FDCAN_REGS_WORDS, 65u);
  EXPECT_EQ(STM32G474_FDCAN2_BASE - STM32G474_FDCAN1_BASE, 0x400u);
  EXPECT_EQ(STM32G474_FDCAN3_BASE - STM32G474_FDCAN2_BASE, 0x400u);
}

}  // namespace
