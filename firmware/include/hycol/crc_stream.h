/* Feeding a canonical serialisation to the CRC-32: little-endian integers,
 * floats as their IEEE-754 bits, strings with their terminating 0. Shared by
 * the model tables (model_f32.c, model_q.c, model.h) and the gateway's
 * configuration (firmware/loop, gateway_config.h). */
#ifndef HYCOL_CRC_STREAM_H
#define HYCOL_CRC_STREAM_H

#include <stdint.h>
#include <string.h>

#include "hycol/crc32.h"

static inline uint32_t crc_u8(uint32_t crc, uint8_t v) { return hycol_crc32_update(crc, &v, 1u); }

static inline uint32_t crc_u16(uint32_t crc, uint16_t v) {
  const uint8_t b[2] = {(uint8_t)(v & 0xFFu), (uint8_t)(v >> 8)};
  return hycol_crc32_update(crc, b, 2u);
}

static inline uint32_t crc_u32(uint32_t crc, uint32_t v) {
  const uint8_t b[4] = {(uint8_t)(v & 0xFFu), (uint8_t)((v >> 8) & 0xFFu), (uint8_t)((v >> 16) & 0xFFu),
                        (uint8_t)(v >> 24)};
  return hycol_crc32_update(crc, b, 4u);
}

static inline uint32_t crc_f32(uint32_t crc, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  return crc_u32(crc, bits);
}

static inline uint32_t crc_i32s(uint32_t crc, const int32_t* v, uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) crc = crc_u32(crc, (uint32_t)v[i]);
  return crc;
}

/* A string and its terminating 0; bounded so that a corrupt pointer to
 * unterminated memory cannot run away. */
#define HYCOL_MAX_NAME_LENGTH 128u
static inline uint32_t crc_string(uint32_t crc, const char* s) {
  if (s == 0) return crc_u8(crc, 0xFFu);
  uint32_t n = 0;
  while (n < HYCOL_MAX_NAME_LENGTH && s[n] != '\0') ++n;
  crc = hycol_crc32_update(crc, (const uint8_t*)s, n);
  return crc_u8(crc, 0u);
}

#endif /* HYCOL_CRC_STREAM_H */
