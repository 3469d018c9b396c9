#include "hycol/can_bits.hpp"

#include <cstdint>
#include <stdexcept>

#include "hycol/can/frame.h"

namespace hycol {

namespace {

// ISO 11898-1 fields as include/linux/can/length.h names them.
constexpr int kClassicHeaderSff = 19;  // SOF, ID 11, RTR, IDE, r0 (FDF), DLC 4
constexpr int kClassicHeaderEff = 39;  // SOF, ID 11, SRR, IDE, ID 18, RTR, FDF, r0, DLC 4
constexpr int kClassicCrcField = 16;   // CRC 15, delimiter
constexpr int kFdHeaderSff = 22;       // SOF, ID 11, RRS, IDE, FDF, res, BRS, ESI, DLC 4
constexpr int kFdHeaderEff = 41;       // SOF, ID 11, SRR, IDE, ID 18, RRS, FDF, res, BRS, ESI, DLC 4
constexpr int kFdArbitrationSff = 17;  // SOF .. BRS: the nominal-rate part of the FD header
constexpr int kFdArbitrationEff = 36;
constexpr int kFdCrc17Field = 28;  // stuff count 4, CRC 17, delimiter, 6 fixed stuff bits (len <= 16)
constexpr int kFdCrc21Field = 33;  // stuff count 4, CRC 21, delimiter, 7 fixed stuff bits (len > 16)
constexpr int kFooter = 9;         // ACK slot, ACK delimiter, EOF 7
constexpr int kIntermission = 3;

// Worst case: after the first bit, one stuff bit every 4 bits (1 1111o 0000i ...).
int stuff_bits(int n) { return n > 0 ? (n - 1) / 4 : 0; }

}  // namespace

int can_fd_length(int payload) {
  if (payload < 0) return 0;
  return hycol_can_fd_round_len(static_cast<std::uint32_t>(payload));
}

CanFrameBits can_frame_bits(bool fd, bool extended, int payload) {
  CanFrameBits b;
  if (!fd) {
    if (payload < 0 || payload > 8) throw std::invalid_argument("a classic CAN frame carries 0..8 bytes");
    const int stuffed_part = (extended ? kClassicHeaderEff : kClassicHeaderSff) + 8 * payload + kClassicCrcField;
    b.nominal = stuffed_part + kFooter + kIntermission;
    b.nominal_stuffed = b.nominal + stuff_bits(stuffed_part);
    return b;
  }
  if (payload < 0 || payload > 64) throw std::invalid_argument("a CAN FD frame carries 0..64 bytes");
  const int len = can_fd_length(payload);
  const int header = extended ? kFdHeaderEff : kFdHeaderSff;
  const int arbitration = extended ? kFdArbitrationEff : kFdArbitrationSff;
  const int crc_field = len <= 16 ? kFdCrc17Field : kFdCrc21Field;
  const int stuffed_part = header + 8 * len;  // dynamic stuffing: SOF to the end of the data field
  // Nominal rate: SOF .. BRS, then the CRC delimiter (counted whole: the rate
  // switches back at its sample point), ACK, EOF, intermission.
  b.nominal = arbitration + 1 + kFooter + kIntermission;
  // Data rate: ESI, DLC, data, stuff count, CRC, fixed stuff bits.
  b.data = (header - arbitration) + 8 * len + (crc_field - 1);
  const int arbitration_stuff = stuff_bits(arbitration);
  b.nominal_stuffed = b.nominal + arbitration_stuff;
  b.data_stuffed = b.data + stuff_bits(stuffed_part) - arbitration_stuff;
  return b;
}

}  // namespace hycol
