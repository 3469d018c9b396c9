#include "hycol/can/slcan.h"

static char hex_digit(uint32_t value) { return "0123456789ABCDEF"[value & 0xFu]; }

static int32_t hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

int32_t hycol_slcan_encode(const hycol_can_frame* frame, char* out, uint32_t cap) {
  if (frame == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  const bool extended = (frame->flags & HYCOL_CAN_EXTENDED) != 0u;
  const bool fd = (frame->flags & HYCOL_CAN_FD) != 0u;
  const bool brs = (frame->flags & HYCOL_CAN_BRS) != 0u;
  if (frame->id > (extended ? 0x1FFFFFFFu : 0x7FFu) || (brs && !fd)) return HYCOL_CAN_ERR_ARGUMENT;
  const int32_t dlc = hycol_can_fd_dlc_of_len(frame->len);
  if (dlc < 0 || (!fd && dlc > 8)) return HYCOL_CAN_ERR_LENGTH;
  const uint32_t id_digits = extended ? 8u : 3u;
  const uint32_t length = 1u + id_digits + 1u + 2u * frame->len + 1u;
  if (length > cap) return HYCOL_CAN_ERR_CAPACITY;
  uint32_t n = 0;
  out[n++] = fd ? (brs ? (extended ? 'B' : 'b') : (extended ? 'D' : 'd')) : (extended ? 'T' : 't');
  for (uint32_t i = 0; i < id_digits; ++i) out[n++] = hex_digit(frame->id >> (4u * (id_digits - 1u - i)));
  out[n++] = hex_digit((uint32_t)dlc);
  for (uint32_t i = 0; i < frame->len; ++i) {
    out[n++] = hex_digit((uint32_t)frame->data[i] >> 4);
    out[n++] = hex_digit(frame->data[i]);
  }
  out[n++] = '\r';
  return (int32_t)n;
}

int32_t hycol_slcan_decode(const char* line, uint32_t len, hycol_can_frame* frame) {
  if (line == 0 || frame == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (len == 0u) return HYCOL_SLCAN_COMMAND;
  bool extended = false, fd = false, brs = false, remote = false;
  switch (line[0]) {
    case 't': break;
    case 'T': extended = true; break;
    case 'r': remote = true; break;
    case 'R': remote = extended = true; break;
    case 'd': fd = true; break;
    case 'D': fd = extended = true; break;
    case 'b': fd = brs = true; break;
    case 'B': fd = brs = extended = true; break;
    default: return HYCOL_SLCAN_COMMAND;
  }
  const uint32_t id_digits = extended ? 8u : 3u;
  if (len < 1u + id_digits + 1u) return HYCOL_CAN_ERR_MALFORMED;
  uint32_t id = 0;
  for (uint32_t i = 0; i < id_digits; ++i) {
    const int32_t v = hex_value(line[1u + i]);
    if (v < 0) return HYCOL_CAN_ERR_MALFORMED;
    id = (id << 4) | (uint32_t)v;
  }
  if (id > (extended ? 0x1FFFFFFFu : 0x7FFu)) return HYCOL_CAN_ERR_MALFORMED;
  const int32_t dlc = hex_value(line[1u + id_digits]);
  if (dlc < 0 || (!fd && dlc > 8)) return HYCOL_CAN_ERR_MALFORMED;
  const uint32_t data_len = hycol_can_fd_len_of_dlc((uint32_t)dlc);
  const uint32_t data_at = 2u + id_digits;
  if (len != data_at + (remote ? 0u : 2u * data_len)) return HYCOL_CAN_ERR_MALFORMED;
  hycol_can_frame decoded = {0};
  decoded.id = id;
  decoded.len = (uint8_t)data_len;
  decoded.flags = (uint8_t)((extended ? HYCOL_CAN_EXTENDED : 0u) | (fd ? HYCOL_CAN_FD : 0u) | (brs ? HYCOL_CAN_BRS : 0u));
  if (!remote) {
    for (uint32_t i = 0; i < data_len; ++i) {
      const int32_t hi = hex_value(line[data_at + 2u * i]);
      const int32_t lo = hex_value(line[data_at + 2u * i + 1u]);
      if (hi < 0 || lo < 0) return HYCOL_CAN_ERR_MALFORMED;
      decoded.data[i] = (uint8_t)((hi << 4) | lo);
    }
  }
  *frame = decoded;
  return remote ? HYCOL_SLCAN_REMOTE : HYCOL_SLCAN_FRAME;
}
