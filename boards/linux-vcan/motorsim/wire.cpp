#include "wire.hpp"

#include <algorithm>
#include <stdexcept>

#include "hycol/can_bits.hpp"

namespace hycol::motorsim {

SimulatedBus::SimulatedBus(double bitrate, double data_bitrate) : bitrate_(bitrate), data_bitrate_(data_bitrate) {
  if (!(bitrate > 0) || !(data_bitrate >= bitrate))
    throw std::invalid_argument("a simulated bus needs 0 < bitrate <= data_bitrate");
}

double SimulatedBus::duration_us(const hycol_can_frame& frame) const {
  const bool fd = (frame.flags & HYCOL_CAN_FD) != 0;
  const CanFrameBits bits = can_frame_bits(fd, (frame.flags & HYCOL_CAN_EXTENDED) != 0, frame.len);
  const double data_rate = fd && (frame.flags & HYCOL_CAN_BRS) != 0 ? data_bitrate_ : bitrate_;
  return 1e6 * (bits.nominal_stuffed / bitrate_ + bits.data_stuffed / data_rate);
}

std::uint64_t SimulatedBus::arbitration_key(const hycol_can_frame& frame) {
  if ((frame.flags & HYCOL_CAN_EXTENDED) == 0) return static_cast<std::uint64_t>(frame.id & 0x7FFu) << 19;
  const std::uint64_t base = (frame.id >> 18) & 0x7FFu, low = frame.id & 0x3FFFFu;
  return base << 19 | 1u << 18 | low;
}

void SimulatedBus::queue(const hycol_can_frame& frame, Side sender, double ready_us) {
  Waiting w;
  w.d.frame = frame;
  w.d.sender = sender;
  w.d.ready_us = ready_us;
  w.key = arbitration_key(frame);
  w.order = next_order_++;
  waiting_.push_back(w);
}

std::size_t SimulatedBus::pending(Side sender) const {
  std::size_t n = on_wire_ && wire_.sender == sender ? 1 : 0;
  for (const Waiting& w : waiting_) n += w.d.sender == sender ? 1 : 0;
  return n;
}

bool SimulatedBus::next(double until_us, WireDelivery* out) {
  if (!on_wire_) {
    if (waiting_.empty()) return false;
    double first_ready = waiting_.front().d.ready_us;
    for (const Waiting& w : waiting_) first_ready = std::min(first_ready, w.d.ready_us);
    const double start = std::max(idle_at_us_, first_ready);
    if (start >= until_us) return false;
    // Arbitration among the frames ready when the bus goes idle.
    auto winner = waiting_.end();
    std::size_t ready = 0;
    for (auto it = waiting_.begin(); it != waiting_.end(); ++it) {
      if (it->d.ready_us > start) continue;
      ++ready;
      if (winner == waiting_.end() || it->key < winner->key || (it->key == winner->key && it->order < winner->order))
        winner = it;
    }
    deepest_queue_ = std::max(deepest_queue_, ready - 1);  // the losers wait
    wire_ = winner->d;
    waiting_.erase(winner);
    wire_.start_us = start;
    wire_.end_us = start + duration_us(wire_.frame);
    on_wire_ = true;
    longest_wait_us_ = std::max(longest_wait_us_, start - wire_.ready_us);
  }
  if (wire_.end_us > until_us) return false;
  *out = wire_;
  on_wire_ = false;
  idle_at_us_ = wire_.end_us;
  SideStats& s = stats_[static_cast<int>(wire_.sender)];
  ++s.frames;
  s.busy_us += wire_.end_us - wire_.start_us;
  return true;
}

}  // namespace hycol::motorsim
