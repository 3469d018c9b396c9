/* A CAN / CAN-FD frame as the gateway's codecs see it, and the error codes
 * they share.
 *
 * Conventions of every codec in hycol/can: C11, no heap, no recursion,
 * bounded loops; a function returns HYCOL_CAN_OK (0) or one of the negative
 * HYCOL_CAN_ERR_* codes below, and on an error leaves every output untouched
 * (a frame half-written by a failed encode is never sent by mistake) — but
 * for hycol_moteus_fill_position, which refills a prepared frame in place and
 * says so. Encoders write every field of the frame, reserved included. */
#ifndef HYCOL_CAN_FRAME_H
#define HYCOL_CAN_FRAME_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
  HYCOL_CAN_EXTENDED = 1u << 0, /* 29-bit identifier */
  HYCOL_CAN_FD = 1u << 1,       /* FD frame: len may exceed 8 */
  HYCOL_CAN_BRS = 1u << 2       /* FD bit-rate switch for the data phase */
};

#define HYCOL_CAN_MAX_LEN 64u

typedef struct {
  uint32_t id;    /* 11 bits, or 29 with HYCOL_CAN_EXTENDED */
  uint8_t len;    /* payload bytes, 0..8 (classic) or an FD length up to 64 */
  uint8_t flags;  /* HYCOL_CAN_EXTENDED | HYCOL_CAN_FD | HYCOL_CAN_BRS */
  uint8_t reserved[2]; /* 0; puts data on a 4-byte boundary, so frames are copied a word at a time */
  uint8_t data[HYCOL_CAN_MAX_LEN];
} hycol_can_frame;

/* Errors, in the style of libcanard: named, negative, int32_t. */
#define HYCOL_CAN_OK 0
#define HYCOL_CAN_ERR_ARGUMENT (-1)    /* null pointer, id or configuration out of range */
#define HYCOL_CAN_ERR_NOT_FINITE (-2)  /* NaN or infinity where a number is required */
#define HYCOL_CAN_ERR_RANGE (-3)       /* value the chosen encoding cannot carry */
#define HYCOL_CAN_ERR_LENGTH (-4)      /* frame length wrong for the message */
#define HYCOL_CAN_ERR_MOTOR_ID (-5)    /* reply from another motor */
#define HYCOL_CAN_ERR_RESERVED (-6)    /* command bytes would equal a special frame */
#define HYCOL_CAN_ERR_NOT_SPECIAL (-7) /* frame is not one of the special frames */
#define HYCOL_CAN_ERR_TRUNCATED (-8)   /* subframe runs past the end of the frame */
#define HYCOL_CAN_ERR_MALFORMED (-9)   /* unknown subframe type, bad varuint, zero count */
#define HYCOL_CAN_ERR_REMOTE (-10)     /* device answered with an error subframe */
#define HYCOL_CAN_ERR_CAPACITY (-11)   /* encoding would exceed 64 bytes */

/* The payload lengths a CAN-FD DLC can express. */
static inline bool hycol_can_fd_len_ok(uint32_t len) {
  return len <= 8u || len == 12u || len == 16u || len == 20u || len == 24u || len == 32u ||
         len == 48u || len == 64u;
}

/* The payload length of a CAN-FD DLC code, 0 beyond 15 (a classic frame's
 * codes 9..15 mean 8: its callers clamp). */
static inline uint8_t hycol_can_fd_len_of_dlc(uint32_t dlc) {
  static const uint8_t kLengths[16] = {0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 12u, 16u, 20u, 24u, 32u, 48u, 64u};
  return dlc < 16u ? kLengths[dlc] : 0u;
}

/* The DLC code of a payload length, or -1 when no code expresses it. */
static inline int32_t hycol_can_fd_dlc_of_len(uint32_t len) {
  for (uint32_t code = 0; code < 16u; ++code) {
    if (hycol_can_fd_len_of_dlc(code) == len) return (int32_t)code;
  }
  return -1;
}

/* Smallest valid FD length >= len; 0 when len > 64 (no frame can hold it). */
static inline uint8_t hycol_can_fd_round_len(uint32_t len) {
  static const uint8_t kSteps[7] = {12u, 16u, 20u, 24u, 32u, 48u, 64u};
  if (len <= 8u) return len & 0xFFu; /* the mask, not a cast: C++ includes this too */
  for (uint32_t i = 0; i < 7u; ++i) {
    if (len <= kSteps[i]) return kSteps[i];
  }
  return 0u;
}

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_CAN_FRAME_H */
