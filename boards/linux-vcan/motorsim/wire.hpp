// A CAN bus in simulated time: what vcan lacks (#8, docs/softboard.md
// "The wire"). vcan hands a frame to every reader the instant it is sent;
// a real bus carries one frame at a time, each for its bit time, and when
// several wait, the lowest arbitration field goes first. SimulatedBus
// queues the frames its two sides send, puts them on the wire in that order,
// and gives each back at the end of its bit time. Bit times are counted as
// `hycol busplan` counts them (hycol/can_bits.hpp, worst-case stuffing), so
// the rates and loads reached compare with the plan's.
//
// Physics-free and clock-free: the caller owns simulated time (µs, double).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hycol/can/frame.h"

namespace hycol::motorsim {

// The two sides of a bus: the gateway, and what it talks to (the drives on a
// motor bus, the controller on the host bus).
enum class Side { Gateway = 0, Peer = 1 };

struct WireDelivery {
  hycol_can_frame frame;
  Side sender = Side::Gateway;
  double ready_us = 0;  // when its sender queued it
  double start_us = 0;  // its first bit (it won arbitration)
  double end_us = 0;    // the end of its intermission: its receivers have it
};

class SimulatedBus {
 public:
  // bitrate: nominal (arbitration) bit/s; data_bitrate: an FD frame's data
  // phase when it switches bit rate (HYCOL_CAN_BRS). std::invalid_argument
  // unless 0 < bitrate <= data_bitrate.
  SimulatedBus(double bitrate, double data_bitrate);

  // Worst-case-stuffed duration of a frame on this bus, µs.
  double duration_us(const hycol_can_frame& frame) const;

  // A frame its sender hands to its controller at ready_us.
  void queue(const hycol_can_frame& frame, Side sender, double ready_us);

  // The next frame whose transmission ends by until_us, in bus order: false
  // when none does (a frame on the wire past until_us stays on it). Frames
  // queued after a call, at a ready time the bus has passed, wait for the
  // bus's next idle moment.
  bool next(double until_us, WireDelivery* out);

  struct SideStats {
    std::uint64_t frames = 0;
    double busy_us = 0;  // sum of the bit times of its frames delivered
  };
  const SideStats& stats(Side side) const { return stats_[static_cast<int>(side)]; }
  double longest_wait_us() const { return longest_wait_us_; }  // ready to first bit
  // Frames that lost an arbitration at once (ready and waiting while another
  // took the bus): 0 when no frame ever waited for another.
  std::size_t deepest_queue() const { return deepest_queue_; }
  std::size_t pending(Side sender) const;  // its frames queued or on the wire

  // The arbitration field's order: the 11-bit base identifier first, then a
  // standard frame before an extended one with the same base (its RTR/RRS
  // bit, dominant, meets the extended frame's recessive SRR), then the
  // extended identifier's 18 low bits.
  static std::uint64_t arbitration_key(const hycol_can_frame& frame);

 private:
  struct Waiting {
    WireDelivery d;
    std::uint64_t key = 0;
    std::uint64_t order = 0;  // queueing order: ties (the same identifier from both sides) go first-come
  };
  double bitrate_, data_bitrate_;
  std::vector<Waiting> waiting_;
  bool on_wire_ = false;
  WireDelivery wire_{};
  double idle_at_us_ = 0;
  std::uint64_t next_order_ = 0;
  SideStats stats_[2];
  double longest_wait_us_ = 0;
  std::size_t deepest_queue_ = 0;
};

}  // namespace hycol::motorsim
