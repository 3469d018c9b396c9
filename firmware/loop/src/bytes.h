/* Private to the loop library: little-endian field access for the frames
 * gateway.c and host_link.c write and read (the host link and telemetry are
 * little-endian, docs/can.md). On a little-endian core a store or load is one
 * instruction; elsewhere byte by byte. */
#ifndef HYCOL_LOOP_BYTES_H
#define HYCOL_LOOP_BYTES_H

#include <stdint.h>
#include <string.h>

static inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static inline void put_u32(uint8_t* p, uint32_t v) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  memcpy(p, &v, sizeof v);
#else
  for (uint32_t k = 0; k < 4u; ++k) p[k] = (uint8_t)((v >> (8u * k)) & 0xFFu);
#endif
}

static inline int16_t get_i16(const uint8_t* p) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  int16_t n;
  memcpy(&n, p, sizeof n);
  return n;
#else
  return (int16_t)(uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
#endif
}

static inline uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

#endif /* HYCOL_LOOP_BYTES_H */
