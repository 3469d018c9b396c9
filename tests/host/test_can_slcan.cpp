// SLCAN lines (firmware/can/src/slcan.c) against lines written by hand from
// the Lawicel protocol and Linux's slcan driver (t/T/r/R), and hycol's FD
// extension (d/D/b/B, DLC digit 0..F).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hycol/can/slcan.h"

namespace {

std::string encode(const hycol_can_frame& f) {
  char line[HYCOL_SLCAN_MAX_LINE];
  const int32_t n = hycol_slcan_encode(&f, line, sizeof line);
  EXPECT_GT(n, 0);
  return n > 0 ? std::string(line, static_cast<size_t>(n)) : std::string();
}

hycol_can_frame frame(uint32_t id, uint8_t flags, std::initializer_list<uint8_t> data) {
  hycol_can_frame f{};
  f.id = id;
  f.flags = flags;
  f.len = static_cast<uint8_t>(data.size());
  size_t i = 0;
  for (uint8_t b : data) f.data[i++] = b;
  return f;
}

TEST(CanSlcan, ClassicLinesAsLinuxSlcanWritesThem) {
  EXPECT_EQ(encode(frame(0x123, 0, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})), "t12381122334455667788\r");
  EXPECT_EQ(encode(frame(0x7FF, 0, {})), "t7FF0\r");
  EXPECT_EQ(encode(frame(0x12345678, HYCOL_CAN_EXTENDED, {0xDE, 0xAD})), "T123456782DEAD\r");
}

TEST(CanSlcan, FdLinesCarryTheDlcDigit) {
  hycol_can_frame f{};
  f.id = 0x101;
  f.flags = HYCOL_CAN_FD | HYCOL_CAN_BRS;
  f.len = 12;  // DLC 9
  for (uint8_t i = 0; i < 12; ++i) f.data[i] = i;
  EXPECT_EQ(encode(f), "b1019000102030405060708090A0B\r");
  f.flags = HYCOL_CAN_FD | HYCOL_CAN_EXTENDED;
  f.len = 64;  // DLC F
  const std::string line = encode(f);
  EXPECT_EQ(line.substr(0, 10), "D00000101F");
  EXPECT_EQ(line.size(), 1u + 8u + 1u + 128u + 1u);
  EXPECT_EQ(line.size(), HYCOL_SLCAN_MAX_LINE);
}

TEST(CanSlcan, EveryLengthAndKindRoundTrips) {
  const uint8_t kinds[] = {0u, HYCOL_CAN_EXTENDED, HYCOL_CAN_FD, HYCOL_CAN_FD | HYCOL_CAN_BRS,
                           HYCOL_CAN_FD | HYCOL_CAN_BRS | HYCOL_CAN_EXTENDED};
  for (uint8_t flags : kinds) {
    for (uint32_t len = 0; len <= 64; ++len) {
      if (!hycol_can_fd_len_ok(len) || ((flags & HYCOL_CAN_FD) == 0 && len > 8)) continue;
      hycol_can_frame f{};
      f.id = (flags & HYCOL_CAN_EXTENDED) ? 0x1ABCDEF0u : 0x5A5u;
      f.flags = flags;
      f.len = static_cast<uint8_t>(len);
      for (uint32_t i = 0; i < len; ++i) f.data[i] = static_cast<uint8_t>(i * 37u + 1u);
      const std::string line = encode(f);
      ASSERT_EQ(line.back(), '\r');
      hycol_can_frame back{};
      ASSERT_EQ(hycol_slcan_decode(line.data(), static_cast<uint32_t>(line.size() - 1), &back), HYCOL_SLCAN_FRAME)
          << line;
      EXPECT_EQ(back.id, f.id);
      EXPECT_EQ(back.flags, f.flags);
      ASSERT_EQ(back.len, f.len);
      for (uint32_t i = 0; i < len; ++i) EXPECT_EQ(back.data[i], f.data[i]);
    }
  }
}

TEST(CanSlcan, LowerCaseHexAndRemoteRequests) {
  hycol_can_frame f{};
  ASSERT_EQ(hycol_slcan_decode("t1a22beef", 9, &f), HYCOL_SLCAN_FRAME);
  EXPECT_EQ(f.id, 0x1A2u);
  EXPECT_EQ(f.data[0], 0xBE);
  ASSERT_EQ(hycol_slcan_decode("r1003", 5, &f), HYCOL_SLCAN_REMOTE);
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(f.len, 3u);
}

TEST(CanSlcan, CommandsAreHandedBack) {
  hycol_can_frame f{};
  EXPECT_EQ(hycol_slcan_decode("S8", 2, &f), HYCOL_SLCAN_COMMAND);
  EXPECT_EQ(hycol_slcan_decode("O", 1, &f), HYCOL_SLCAN_COMMAND);
  EXPECT_EQ(hycol_slcan_decode("", 0, &f), HYCOL_SLCAN_COMMAND);
}

TEST(CanSlcan, MalformedLinesRefusedOutputUntouched) {
  hycol_can_frame f{};
  f.id = 0x42;
  const char* bad[] = {"t12",          // no DLC
                       "t1239",        // classic DLC 9
                       "t8001AA",      // 12-bit id
                       "t1232AABBCC",  // longer than its DLC
                       "t1232AAB",     // shorter
                       "t1231ZZ",      // not hex
                       "T2000000000",  // 30-bit id
                       "d123G"};       // DLC digit beyond F
  for (const char* line : bad) {
    EXPECT_EQ(hycol_slcan_decode(line, static_cast<uint32_t>(strlen(line)), &f), HYCOL_CAN_ERR_MALFORMED) << line;
    EXPECT_EQ(f.id, 0x42u) << line;
  }
}

TEST(CanSlcan, EncodeRefusals) {
  char line[HYCOL_SLCAN_MAX_LINE];
  hycol_can_frame f = frame(0x800, 0, {1});
  EXPECT_EQ(hycol_slcan_encode(&f, line, sizeof line), HYCOL_CAN_ERR_ARGUMENT);  // 12-bit id
  f = frame(0x100, HYCOL_CAN_BRS, {1});
  EXPECT_EQ(hycol_slcan_encode(&f, line, sizeof line), HYCOL_CAN_ERR_ARGUMENT);  // BRS without FD
  f = frame(0x100, 0, {});
  f.len = 12;
  EXPECT_EQ(hycol_slcan_encode(&f, line, sizeof line), HYCOL_CAN_ERR_LENGTH);  // classic 12 bytes
  f.flags = HYCOL_CAN_FD;
  f.len = 13;
  EXPECT_EQ(hycol_slcan_encode(&f, line, sizeof line), HYCOL_CAN_ERR_LENGTH);  // no FD DLC
  f = frame(0x100, 0, {1, 2});
  EXPECT_EQ(hycol_slcan_encode(&f, line, 9), HYCOL_CAN_ERR_CAPACITY);  // "t1002" + 4 digits + '\r' = 10
  EXPECT_EQ(hycol_slcan_encode(&f, line, 10), 10);
}

}  // namespace
