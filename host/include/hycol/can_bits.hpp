// The bits of a CAN / CAN FD frame on the wire, as `hycol busplan` and
// hycol-motorsim's simulated buses count them. No dependency beyond the
// firmware's frame header, so the soft-board's tools link it alone
// (library hycol_can_bits).
#pragma once

namespace hycol {

// Bits of one frame, ISO 11898-1 counted as Linux's include/linux/can/length.h
// counts them (SOF to the end of the intermission; worst-case stuffing: one
// stuff bit after every 4 bits of the dynamically stuffed part, but the first).
// A classic frame is all nominal-rate bits; an FD frame (bit-rate switch) has
// its arbitration phase and end (CRC delimiter to intermission) at the nominal
// rate, its data phase (ESI, DLC, data, stuff count, CRC, fixed stuff bits) at
// the data rate.
struct CanFrameBits {
  int nominal = 0, data = 0;                  // without stuff bits (but FD's fixed stuff bits)
  int nominal_stuffed = 0, data_stuffed = 0;  // with worst-case dynamic stuffing
  int total() const { return nominal + data; }
  int total_stuffed() const { return nominal_stuffed + data_stuffed; }
};

// `payload` bytes: 0..8 (classic), or 0..64 for FD, rounded up to the next FD
// length (12, 16, 20, 24, 32, 48, 64). std::invalid_argument otherwise.
CanFrameBits can_frame_bits(bool fd, bool extended, int payload);
int can_fd_length(int payload);  // smallest FD length >= payload; 0 above 64

}  // namespace hycol
