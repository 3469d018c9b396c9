// The G4's fixed FDCAN message RAM (boards/stm32g474/src/fdcan_message_ram.c):
// layout, filter and RXGFC words, DLC, TX / RX elements, against RM0440
// §44.3.3 worked by hand.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>

#include "stm32g474/fdcan_message_ram.h"

namespace {

constexpr std::uint32_t kFill = 0xA5A5A5A5u;
using Element = std::array<std::uint32_t, STM32G474_FDCAN_RAM_FRAME_ELEMENT_WORDS>;

Element filled_element() {
  Element e;
  e.fill(kFill);
  return e;
}

hycol_can_frame frame(std::uint32_t id, std::uint8_t len, std::uint8_t flags) {
  hycol_can_frame f{};
  f.id = id;
  f.len = len;
  f.flags = flags;
  // An out-of-range len (65) is kept for the check, the data stay within the array.
  for (int i = 0; i < len && i < static_cast<int>(HYCOL_CAN_MAX_LEN); ++i)
    f.data[i] = static_cast<std::uint8_t>(0x11 * (i + 1) + 3);
  return f;
}

TEST(Stm32g474FdcanMessageRam, LayoutMatchesRm0440) {
  // 28 x 1 word from 0x000, 8 x 2 from 0x070, 3 x 18 from 0x0B0 (FIFO 0)
  // and 0x188 (FIFO 1), 3 x 2 from 0x260 (TX events), 3 x 18 from 0x278.
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_STD_FILTERS, 0), 0x000);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_STD_FILTERS, 27), 0x06C);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_EXT_FILTERS, 0), 0x070);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_EXT_FILTERS, 7), 0x070 + 7 * 8);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_RX_FIFO0, 0), 0x0B0);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_RX_FIFO0, 2), 0x0B0 + 2 * 72);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_RX_FIFO1, 0), 0x188);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_EVENTS, 0), 0x260);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_EVENTS, 2), 0x270);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_BUFFERS, 0), 0x278);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_BUFFERS, 2), 0x308);
  // The last TX buffer ends the instance's area.
  EXPECT_EQ(0x308u + 72u, STM32G474_FDCAN_RAM_BYTES);
  EXPECT_EQ(STM32G474_FDCAN_RAM_BYTES, 0x350u);
  EXPECT_EQ(STM32G474_FDCAN_RAM_BASE(0u), 0x4000A400u);
  EXPECT_EQ(STM32G474_FDCAN_RAM_BASE(1u), 0x4000A750u);
  EXPECT_EQ(STM32G474_FDCAN_RAM_BASE(2u), 0x4000AAA0u);

  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_STD_FILTERS, 28), STM32G474_FDCAN_RAM_ERR_INDEX);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_EXT_FILTERS, 8), STM32G474_FDCAN_RAM_ERR_INDEX);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_BUFFERS, 3), STM32G474_FDCAN_RAM_ERR_INDEX);
  EXPECT_EQ(stm32g474_fdcan_ram_offset(static_cast<stm32g474_fdcan_ram_section>(6), 0),
            STM32G474_FDCAN_RAM_ERR_ARGUMENT);
}

TEST(Stm32g474FdcanMessageRam, StandardFilterWords) {
  std::uint32_t w = 0;
  // Classic (SFT 2), to FIFO 0 (SFEC 1), 0x123 exactly (mask 0x7FF):
  // 2 << 30 | 1 << 27 | 0x123 << 16 | 0x7FF = 0x80000000 | 0x08000000 | 0x01230000 | 0x7FF.
  ASSERT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, STM32G474_FDCAN_FILTER_TO_FIFO0, 0x123,
                                              0x7FF, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, 0x892307FFu);
  // Dual (1), to FIFO 1 (2): 1 << 30 | 2 << 27 | 0x010 << 16 | 0x020.
  ASSERT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_DUAL, STM32G474_FDCAN_FILTER_TO_FIFO1, 0x010,
                                              0x020, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, 0x50100020u);
  // Range (0), reject (3): 3 << 27 | 0x100 << 16 | 0x1FF.
  ASSERT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_RANGE, STM32G474_FDCAN_FILTER_REJECT, 0x100,
                                              0x1FF, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, 0x190001FFu);

  w = 7;
  EXPECT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, STM32G474_FDCAN_FILTER_TO_FIFO0, 0x800,
                                              0x7FF, &w),
            STM32G474_FDCAN_RAM_ERR_ID);
  EXPECT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, STM32G474_FDCAN_FILTER_TO_FIFO0, 0x001,
                                              0x800, &w),
            STM32G474_FDCAN_RAM_ERR_ID);
  EXPECT_EQ(stm32g474_fdcan_std_filter_encode(static_cast<stm32g474_fdcan_filter_type>(3),
                                              STM32G474_FDCAN_FILTER_TO_FIFO0, 1, 1, &w),
            STM32G474_FDCAN_RAM_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC,
                                              static_cast<stm32g474_fdcan_filter_action>(4), 1, 1, &w),
            STM32G474_FDCAN_RAM_ERR_ARGUMENT);
  EXPECT_EQ(w, 7u);  // untouched on error
}

TEST(Stm32g474FdcanMessageRam, ExtendedFilterWords) {
  std::uint32_t w[2] = {0, 0};
  // F0: EFEC 1 (FIFO 0) << 29 | 0x00008001; F1: EFT 2 (classic) << 30 | mask.
  ASSERT_EQ(stm32g474_fdcan_ext_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, STM32G474_FDCAN_FILTER_TO_FIFO0,
                                              0x00008001, 0x1FFFFFFF, w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w[0], 0x20008001u);
  EXPECT_EQ(w[1], 0x9FFFFFFFu);
  // Range 0x100..0x1FF into FIFO 1: F0 = 2 << 29 | 0x100, F1 = 0 << 30 | 0x1FF.
  ASSERT_EQ(stm32g474_fdcan_ext_filter_encode(STM32G474_FDCAN_FILTER_RANGE, STM32G474_FDCAN_FILTER_TO_FIFO1, 0x100,
                                              0x1FF, w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w[0], 0x40000100u);
  EXPECT_EQ(w[1], 0x000001FFu);
  EXPECT_EQ(stm32g474_fdcan_ext_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, STM32G474_FDCAN_FILTER_TO_FIFO0,
                                              0x20000000, 0x1FFFFFFF, w),
            STM32G474_FDCAN_RAM_ERR_ID);
  EXPECT_EQ(w[0], 0x40000100u);
}

TEST(Stm32g474FdcanMessageRam, GlobalFilterWord) {
  std::uint32_t w = 0;
  // Accept everything into FIFO 0 (ANFS = ANFE = 0), reject remote frames
  // (RRFS bit 1, RRFE bit 0), no lists.
  ASSERT_EQ(stm32g474_fdcan_rxgfc_encode(0, 0, STM32G474_FDCAN_NONMATCHING_TO_FIFO0,
                                         STM32G474_FDCAN_NONMATCHING_TO_FIFO0, true, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, 0x00000003u);
  // 3 standard, 1 extended filter, reject the rest:
  // LSE 1 << 24 | LSS 3 << 16 | ANFS 2 << 4 | ANFE 2 << 2 | 3.
  ASSERT_EQ(stm32g474_fdcan_rxgfc_encode(3, 1, STM32G474_FDCAN_NONMATCHING_REJECT, STM32G474_FDCAN_NONMATCHING_REJECT,
                                         true, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, 0x0103002Bu);
  // Non-matching standard frames to FIFO 1 (ANFS 1), remote frames kept.
  ASSERT_EQ(stm32g474_fdcan_rxgfc_encode(28, 8, STM32G474_FDCAN_NONMATCHING_TO_FIFO1,
                                         STM32G474_FDCAN_NONMATCHING_REJECT, false, &w),
            STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(w, (8u << 24) | (28u << 16) | (1u << 4) | (2u << 2));
  EXPECT_EQ(stm32g474_fdcan_rxgfc_encode(29, 0, STM32G474_FDCAN_NONMATCHING_REJECT, STM32G474_FDCAN_NONMATCHING_REJECT,
                                         true, &w),
            STM32G474_FDCAN_RAM_ERR_INDEX);
  EXPECT_EQ(stm32g474_fdcan_rxgfc_encode(0, 9, STM32G474_FDCAN_NONMATCHING_REJECT, STM32G474_FDCAN_NONMATCHING_REJECT,
                                         true, &w),
            STM32G474_FDCAN_RAM_ERR_INDEX);
  EXPECT_EQ(stm32g474_fdcan_rxgfc_encode(0, 0, static_cast<stm32g474_fdcan_nonmatching>(3),
                                         STM32G474_FDCAN_NONMATCHING_REJECT, true, &w),
            STM32G474_FDCAN_RAM_ERR_ARGUMENT);
}

TEST(Stm32g474FdcanMessageRam, DlcAndLength) {
  const std::uint8_t fd_lengths[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::uint32_t dlc = 0; dlc < 16; ++dlc) {
    EXPECT_EQ(stm32g474_fdcan_len_from_dlc(dlc, true), fd_lengths[dlc]);
    EXPECT_EQ(stm32g474_fdcan_len_from_dlc(dlc, false), dlc <= 8 ? dlc : 8u);  // classic: 9..15 mean 8
    EXPECT_EQ(stm32g474_fdcan_dlc_from_len(fd_lengths[dlc]), static_cast<std::int32_t>(dlc));
  }
  EXPECT_EQ(stm32g474_fdcan_len_from_dlc(16, true), 0u);
  for (std::uint32_t len : {9u, 13u, 33u, 63u, 65u}) {
    EXPECT_EQ(stm32g474_fdcan_dlc_from_len(len), STM32G474_FDCAN_RAM_ERR_LENGTH) << len;
  }
}

TEST(Stm32g474FdcanMessageRam, TxElementWordsMatchTheManual) {
  // Standard 0x123, classic, 8 bytes 01..08: T0 = 0x123 << 18 = 0x048C0000,
  // T1 = DLC 8 << 16, data little-endian.
  hycol_can_frame f = frame(0x123, 8, 0);
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
  Element e = filled_element();
  ASSERT_EQ(stm32g474_fdcan_tx_element_encode(&f, e.data()), STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(e[0], 0x048C0000u);
  EXPECT_EQ(e[1], 0x00080000u);
  EXPECT_EQ(e[2], 0x04030201u);
  EXPECT_EQ(e[3], 0x08070605u);
  EXPECT_EQ(e[4], kFill);  // nothing past the length

  // Extended 0x1ABCDEF0, FD + BRS, 12 bytes: T0 = XTD (1 << 30) | id,
  // T1 = FDF (1 << 21) | BRS (1 << 20) | DLC 9 << 16.
  f = frame(0x1ABCDEF0, 12, HYCOL_CAN_EXTENDED | HYCOL_CAN_FD | HYCOL_CAN_BRS);
  e = filled_element();
  ASSERT_EQ(stm32g474_fdcan_tx_element_encode(&f, e.data()), STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(e[0], 0x5ABCDEF0u);
  EXPECT_EQ(e[1], 0x00390000u);
  EXPECT_EQ(e[5], kFill);

  // 6 bytes: the second data word's two upper bytes are zero, not stale RAM.
  f = frame(0x7FF, 6, 0);
  e = filled_element();
  ASSERT_EQ(stm32g474_fdcan_tx_element_encode(&f, e.data()), STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(e[0], 0x7FFu << 18);
  EXPECT_EQ(e[3] & 0xFFFF0000u, 0u);
  EXPECT_EQ(e[3], (std::uint32_t{f.data[5]} << 8) | f.data[4]);
}

TEST(Stm32g474FdcanMessageRam, EveryLengthAndFlagCombinationRoundTrips) {
  const std::uint8_t fd_lengths[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  const std::uint8_t fd_flags[] = {HYCOL_CAN_FD, HYCOL_CAN_FD | HYCOL_CAN_BRS, HYCOL_CAN_FD | HYCOL_CAN_EXTENDED,
                                   HYCOL_CAN_FD | HYCOL_CAN_BRS | HYCOL_CAN_EXTENDED};
  const std::uint8_t classic_flags[] = {0, HYCOL_CAN_EXTENDED};
  int cases = 0;
  auto round_trip = [&cases](const hycol_can_frame& in) {
    Element e = filled_element();
    ASSERT_EQ(stm32g474_fdcan_tx_element_encode(&in, e.data()), STM32G474_FDCAN_RAM_OK);
    // An RX element shares T0's layout in R0 and T1's FDF, BRS and DLC in
    // R1 (T1's MM / EFC are 0 here, i.e. ANMF 0, FIDX 0).
    hycol_can_frame out;
    std::memset(&out, 0x5A, sizeof out);
    stm32g474_fdcan_rx_meta meta{};
    ASSERT_EQ(stm32g474_fdcan_rx_element_decode(e.data(), &out, &meta), STM32G474_FDCAN_RAM_OK);
    EXPECT_EQ(out.id, in.id);
    EXPECT_EQ(out.len, in.len);
    EXPECT_EQ(out.flags, in.flags);
    EXPECT_EQ(out.reserved[0], 0);
    EXPECT_EQ(out.reserved[1], 0);
    EXPECT_EQ(std::memcmp(out.data, in.data, in.len), 0) << int{in.len};
    for (std::uint32_t i = in.len; i < HYCOL_CAN_MAX_LEN; ++i) EXPECT_EQ(out.data[i], 0) << i;
    ++cases;
  };
  for (const auto len : fd_lengths) {
    for (const auto flags : fd_flags) {
      const std::uint32_t id = (flags & HYCOL_CAN_EXTENDED) != 0 ? 0x1F0F00F1u - len : 0x700u + len;
      round_trip(frame(id, len, flags));
    }
  }
  for (std::uint8_t len = 0; len <= 8; ++len) {
    for (const auto flags : classic_flags) round_trip(frame((flags != 0) ? 0x1FFFFFFFu : 0x000u, len, flags));
  }
  EXPECT_EQ(cases, 16 * 4 + 9 * 2);
}

TEST(Stm32g474FdcanMessageRam, FramesTheFdcanCannotSendAreRefusedWithNothingWritten) {
  struct Case {
    hycol_can_frame f;
    std::int32_t error;
  };
  const Case cases[] = {
      {frame(0x001, 9, 0), STM32G474_FDCAN_RAM_ERR_LENGTH},                    // classic beyond 8
      {frame(0x001, 13, HYCOL_CAN_FD), STM32G474_FDCAN_RAM_ERR_LENGTH},        // not an FD length
      {frame(0x001, 65, HYCOL_CAN_FD), STM32G474_FDCAN_RAM_ERR_LENGTH},
      {frame(0x800, 8, 0), STM32G474_FDCAN_RAM_ERR_ID},                        // 12-bit standard id
      {frame(0x20000000, 8, HYCOL_CAN_EXTENDED), STM32G474_FDCAN_RAM_ERR_ID},  // 30-bit id
      {frame(0x001, 8, HYCOL_CAN_BRS), STM32G474_FDCAN_RAM_ERR_FLAGS},         // BRS without FD
      {frame(0x001, 8, 0x08), STM32G474_FDCAN_RAM_ERR_FLAGS},                  // unknown flag
  };
  for (const auto& c : cases) {
    Element e = filled_element();
    EXPECT_EQ(stm32g474_fdcan_frame_check(&c.f), c.error) << c.f.id;
    EXPECT_EQ(stm32g474_fdcan_tx_element_encode(&c.f, e.data()), c.error) << c.f.id;
    for (const auto word : e) EXPECT_EQ(word, kFill);
  }
  Element e = filled_element();
  EXPECT_EQ(stm32g474_fdcan_tx_element_encode(nullptr, e.data()), STM32G474_FDCAN_RAM_ERR_ARGUMENT);
  const hycol_can_frame ok = frame(0x001, 8, 0);
  EXPECT_EQ(stm32g474_fdcan_tx_element_encode(&ok, nullptr), STM32G474_FDCAN_RAM_ERR_ARGUMENT);
  EXPECT_EQ(stm32g474_fdcan_frame_check(&ok), 8);  // its DLC
}

TEST(Stm32g474FdcanMessageRam, ReceivedElementsDecode) {
  // R0: ESI (1 << 31) | XTD (1 << 30) | 0x00008001. R1: ANMF (1 << 31) |
  // FIDX 5 << 24 | FDF | BRS | DLC 15 << 16 | RXTS 0x1234.
  Element e = filled_element();
  e[0] = 0xC0008001u;
  e[1] = 0x80000000u | (5u << 24) | (1u << 21) | (1u << 20) | (15u << 16) | 0x1234u;
  for (std::uint32_t w = 0; w < 16; ++w) e[2 + w] = 0x03020100u + 0x04040404u * w;  // bytes 0, 1, 2, ...
  hycol_can_frame f{};
  stm32g474_fdcan_rx_meta meta{};
  ASSERT_EQ(stm32g474_fdcan_rx_element_decode(e.data(), &f, &meta), STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(f.id, 0x00008001u);
  EXPECT_EQ(f.len, 64);
  EXPECT_EQ(f.flags, HYCOL_CAN_EXTENDED | HYCOL_CAN_FD | HYCOL_CAN_BRS);
  for (int i = 0; i < 64; ++i) EXPECT_EQ(f.data[i], i);
  EXPECT_EQ(meta.timestamp, 0x1234u);
  EXPECT_EQ(meta.filter_index, 5u);
  EXPECT_TRUE(meta.non_matching);
  EXPECT_TRUE(meta.error_passive);

  // Standard 0x123 (bits 28:18) with junk below; classic DLC 12 means 8 bytes.
  e = filled_element();
  e[0] = (0x123u << 18) | 0x3FFFFu;
  e[1] = 12u << 16;
  ASSERT_EQ(stm32g474_fdcan_rx_element_decode(e.data(), &f, nullptr), STM32G474_FDCAN_RAM_OK);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.flags, 0);
  EXPECT_EQ(f.data[0], 0xA5);
  EXPECT_EQ(f.data[8], 0);

  // A remote frame (RTR, bit 29) is refused and the frame left as it was.
  e[0] = (1u << 29) | (0x055u << 18);
  const hycol_can_frame before = f;
  EXPECT_EQ(stm32g474_fdcan_rx_element_decode(e.data(), &f, nullptr), STM32G474_FDCAN_RAM_ERR_REMOTE);
  EXPECT_EQ(std::memcmp(&f, &before, sizeof f), 0);
  EXPECT_EQ(stm32g474_fdcan_rx_element_decode(nullptr, &f, nullptr), STM32G474_FDCAN_RAM_ERR_ARGUMENT);
}

}  // namespace
