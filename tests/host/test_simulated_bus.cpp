// hycol-motorsim's wire (boards/linux-vcan/motorsim/wire.hpp): bit times as
// `hycol busplan` counts them, one frame at a time, arbitration by
// identifier, and the loads it reports.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "wire.hpp"

namespace {

using hycol::motorsim::Side;
using hycol::motorsim::SimulatedBus;
using hycol::motorsim::WireDelivery;

hycol_can_frame frame(std::uint32_t id, std::uint8_t len, std::uint8_t flags = 0) {
  hycol_can_frame f;
  std::memset(&f, 0, sizeof f);
  f.id = id;
  f.len = len;
  f.flags = flags;
  return f;
}

std::vector<WireDelivery> drain(SimulatedBus& bus, double until) {
  std::vector<WireDelivery> out;
  WireDelivery w;
  while (bus.next(until, &w)) out.push_back(w);
  return out;
}

TEST(SimulatedBus, BitTimesAreTheBusPlans) {
  // The busplan's figures (docs/can.md, test_busplan's hand counts):
  // classic 8 B 135 bits stuffed, 6 B 115; FD 64 B 34 nominal + 678 data bits.
  const SimulatedBus classic(1e6, 1e6), fd(1e6, 5e6);
  EXPECT_DOUBLE_EQ(classic.duration_us(frame(1, 8)), 135.0);
  EXPECT_DOUBLE_EQ(classic.duration_us(frame(1, 6)), 115.0);
  EXPECT_DOUBLE_EQ(fd.duration_us(frame(1, 64, HYCOL_CAN_FD | HYCOL_CAN_BRS)), 34.0 + 678.0 / 5.0);
  // Without the bit-rate switch the data phase runs at the nominal rate.
  EXPECT_DOUBLE_EQ(fd.duration_us(frame(1, 64, HYCOL_CAN_FD)), 712.0);
  EXPECT_THROW(SimulatedBus(1e6, 0.5e6), std::invalid_argument);
  EXPECT_THROW(SimulatedBus(0, 1e6), std::invalid_argument);
}

TEST(SimulatedBus, OneFrameAtATimeEachAtTheEndOfItsBitTime) {
  SimulatedBus bus(1e6, 1e6);
  bus.queue(frame(5, 8), Side::Gateway, 0);
  bus.queue(frame(6, 8), Side::Gateway, 0);
  // Neither has ended by 100 µs: the first is on the wire, the second waits.
  EXPECT_TRUE(drain(bus, 100).empty());
  EXPECT_EQ(bus.pending(Side::Gateway), 2u);
  auto d = drain(bus, 200);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].frame.id, 5u);
  EXPECT_DOUBLE_EQ(d[0].start_us, 0);
  EXPECT_DOUBLE_EQ(d[0].end_us, 135);
  d = drain(bus, 1000);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_DOUBLE_EQ(d[0].start_us, 135);  // back to back
  EXPECT_DOUBLE_EQ(d[0].end_us, 270);
  EXPECT_DOUBLE_EQ(bus.longest_wait_us(), 135);
  EXPECT_EQ(bus.deepest_queue(), 1u);  // the second lost the first arbitration
  // An idle bus starts a frame when it is ready, not before.
  bus.queue(frame(7, 6), Side::Peer, 500);
  d = drain(bus, 1000);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_DOUBLE_EQ(d[0].start_us, 500);
  EXPECT_EQ(d[0].sender, Side::Peer);
  EXPECT_EQ(bus.pending(Side::Gateway) + bus.pending(Side::Peer), 0u);
}

TEST(SimulatedBus, TheLowestIdentifierWinsArbitration) {
  SimulatedBus bus(1e6, 1e6);
  bus.queue(frame(0x100, 8), Side::Gateway, 0);  // alone at 0: on the wire at once
  bus.queue(frame(0x300, 8), Side::Gateway, 10);
  bus.queue(frame(0x200, 8), Side::Peer, 20);
  bus.queue(frame(0x080 << 18 | 5, 8, HYCOL_CAN_EXTENDED), Side::Peer, 30);  // base 0x080: before 0x200
  bus.queue(frame(0x080, 8), Side::Gateway, 40);  // same base, standard: before the extended one
  bus.queue(frame(0x050, 8), Side::Gateway, 2000);  // not ready when the others go
  std::vector<std::uint32_t> order;
  for (const WireDelivery& w : drain(bus, 1e6)) order.push_back(w.frame.id);
  const std::vector<std::uint32_t> expected{0x100, 0x080, 0x080 << 18 | 5, 0x200, 0x300, 0x050};
  EXPECT_EQ(order, expected);
  EXPECT_LT(SimulatedBus::arbitration_key(frame(0x7FF, 0)),
            SimulatedBus::arbitration_key(frame(0x7FF << 18, 0, HYCOL_CAN_EXTENDED)));
  EXPECT_LT(SimulatedBus::arbitration_key(frame(0x1FFFFFFF, 0, HYCOL_CAN_EXTENDED)),
            SimulatedBus::arbitration_key(frame(0x7FF, 0)) + (1u << 19));
}

TEST(SimulatedBus, SameIdentifierFromBothSidesGoesFirstComeFirstServed) {
  SimulatedBus bus(1e6, 1e6);
  bus.queue(frame(1, 8), Side::Gateway, 0);
  bus.queue(frame(9, 8), Side::Peer, 1);
  bus.queue(frame(9, 8), Side::Gateway, 1);
  const auto d = drain(bus, 1e6);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[1].sender, Side::Peer);
  EXPECT_EQ(d[2].sender, Side::Gateway);
}

TEST(SimulatedBus, CountsEachSidesBusyTime) {
  // A gateway command every 316 µs and the drive's reply at its end: the
  // load is their bit times over the time (hookquad's bus: 250 µs per
  // exchange, 79 %).
  SimulatedBus bus(1e6, 1e6);
  double t = 0;
  WireDelivery w;
  for (int k = 0; k < 100; ++k, t += 316) {
    bus.queue(frame(1 + k % 6, 8), Side::Gateway, t);
    while (bus.next(t + 316, &w))
      if (w.sender == Side::Gateway) bus.queue(frame(0, 6), Side::Peer, w.end_us);
  }
  EXPECT_EQ(bus.stats(Side::Gateway).frames, 100u);
  EXPECT_EQ(bus.stats(Side::Peer).frames, 100u);
  EXPECT_DOUBLE_EQ(bus.stats(Side::Gateway).busy_us, 100 * 135.0);
  EXPECT_DOUBLE_EQ(bus.stats(Side::Peer).busy_us, 100 * 115.0);
  EXPECT_DOUBLE_EQ(bus.longest_wait_us(), 0);  // never two at once
  EXPECT_EQ(bus.deepest_queue(), 0u);
}

}  // namespace
