// The soft-board's SocketCAN conversions (boards/linux-vcan/src/socketcan.c):
// hycol_can_frame to the kernel's can_frame / canfd_frame and back, on the
// host without CAN (the end-to-end runs on vcan are tests/e2e).
#include <gtest/gtest.h>

#include <cstring>

extern "C" {
#include "linux_vcan/socketcan.h"
}

namespace {

hycol_can_frame frame(std::uint32_t id, std::uint8_t len, std::uint8_t flags) {
  hycol_can_frame f{};
  f.id = id;
  f.len = len;
  f.flags = flags;
  for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * (i + 1));
  return f;
}

TEST(SocketCan, ClassicAndFdFramesRoundTrip) {
  const hycol_can_frame cases[] = {
      frame(0x001, 8, 0),
      frame(0x7FF, 6, 0),
      frame(0x00008001, 16, HYCOL_CAN_FD | HYCOL_CAN_BRS | HYCOL_CAN_EXTENDED),
      frame(0x010, 64, HYCOL_CAN_FD | HYCOL_CAN_BRS),
      frame(0x1FFFFFFF, 0, HYCOL_CAN_EXTENDED),
      frame(0x020, 12, HYCOL_CAN_FD),
  };
  for (const auto& in : cases) {
    canfd_frame k;
    std::uint32_t size = 0;
    ASSERT_EQ(socketcan_to_kernel(&in, &k, &size), 0) << in.id;
    const bool fd = (in.flags & HYCOL_CAN_FD) != 0;
    EXPECT_EQ(size, fd ? CANFD_MTU : CAN_MTU);
    EXPECT_EQ((k.can_id & CAN_EFF_FLAG) != 0, (in.flags & HYCOL_CAN_EXTENDED) != 0);
    EXPECT_EQ((k.flags & CANFD_BRS) != 0, (in.flags & HYCOL_CAN_BRS) != 0);
    hycol_can_frame out;
    std::memset(&out, 0xA5, sizeof out);
    ASSERT_EQ(socketcan_from_kernel(&k, size, &out), 1);
    EXPECT_EQ(out.id, in.id);
    EXPECT_EQ(out.len, in.len);
    EXPECT_EQ(out.flags, in.flags);
    EXPECT_EQ(std::memcmp(out.data, in.data, in.len), 0);
    EXPECT_EQ(out.reserved[0], 0);
  }
}

TEST(SocketCan, FramesSocketCanCannotCarryAreRefused) {
  canfd_frame k;
  std::uint32_t size = 0;
  const hycol_can_frame bad[] = {
      frame(0x800, 8, 0),                         // 12-bit id without the extended flag
      frame(0x20000000, 8, HYCOL_CAN_EXTENDED),   // 30-bit id
      frame(0x001, 9, 0),                         // classic beyond 8 bytes
      frame(0x001, 13, HYCOL_CAN_FD),             // not an FD length
  };
  for (const auto& f : bad) EXPECT_EQ(socketcan_to_kernel(&f, &k, &size), SOCKETCAN_ERR_FRAME) << f.id;
  // From the kernel: error frames are bus errors, remote frames and odd sizes refused.
  std::memset(&k, 0, sizeof k);
  k.can_id = CAN_ERR_FLAG | 0x40;  // CAN_ERR_BUSOFF
  hycol_can_frame out{};
  EXPECT_EQ(socketcan_from_kernel(&k, CAN_MTU, &out), SOCKETCAN_ERR_BUS);
  k.can_id = CAN_RTR_FLAG | 0x10;
  EXPECT_EQ(socketcan_from_kernel(&k, CAN_MTU, &out), SOCKETCAN_ERR_FRAME);
  k.can_id = 0x10;
  k.len = 9;
  EXPECT_EQ(socketcan_from_kernel(&k, CAN_MTU, &out), SOCKETCAN_ERR_FRAME);
  k.len = 8;
  EXPECT_EQ(socketcan_from_kernel(&k, 20, &out), SOCKETCAN_ERR_FRAME);
  k.len = 13;
  EXPECT_EQ(socketcan_from_kernel(&k, CANFD_MTU, &out), SOCKETCAN_ERR_FRAME);
}

TEST(SocketCan, OpeningAMissingInterfaceIsANamedError) {
  socketcan_bus bus;
  const std::int32_t rc = socketcan_open(&bus, "hycol-none0");
  // Without CAN in the kernel the socket itself fails; with it, the interface.
  EXPECT_TRUE(rc == SOCKETCAN_ERR_SOCKET || rc == SOCKETCAN_ERR_INTERFACE) << rc;
  EXPECT_EQ(bus.fd, -1);
  EXPECT_EQ(socketcan_open(&bus, "a-name-longer-than-ifnamsiz"), SOCKETCAN_ERR_INTERFACE);
}

}  // namespace
