/* MIT mode: the 8-byte impedance command of the mini-cheetah motor driver
 * (Ben Katz) as also spoken by CubeMars AK actuators, and its reply.
 *
 * Wire format (classic CAN, standard id = motor id, big-endian bit fields):
 *   command, DLC 8:  p 16 | v 12 | kp 12 | kd 12 | t 12
 *   reply,   DLC 6:  id 8 | p 16 | v 12 | t 12                 (mini-cheetah)
 *            DLC 8:  ...  | temperature 8 | error 8            (CubeMars AK)
 *   special, DLC 8:  FF FF FF FF FF FF FF FC/FD/FE (enter/exit motor mode, set zero)
 *
 * Quantisation is the reference firmware's, so that both ends agree on every
 * code: x is clamped into [min, max], then
 *     code = (int)((x - min) * (2^bits - 1) / (max - min))    (float, truncated)
 *     x'   = code * (max - min) / (2^bits - 1) + min
 * Consequences a caller must know:
 *   - a symmetric range has no exact zero: with 12 bits, t = 0 encodes to
 *     2047 and decodes to -(max - min) / 8190 (e.g. -0.0043956 N*m for
 *     +-18 N*m), half a step below zero; truncation makes the encode error
 *     one-sided, up to one step (max - min) / (2^bits - 1) below x;
 *   - out-of-range inputs are clamped, as the motor would; NaN and infinity
 *     are refused (HYCOL_CAN_ERR_NOT_FINITE), never encoded;
 *   - a command at p_max, v_max, kp_max, kd_max with a torque code of
 *     0xFFC..0xFFE has the bytes of a special frame (the motor would leave
 *     motor mode or re-zero): it is refused with HYCOL_CAN_ERR_RESERVED.
 *
 * CubeMars byte 6 (temperature) is kept raw. Assumed encoding: int8 degrees
 * Celsius, as the AK Series Actuator Driver Manual V1.0.8 documents for the
 * servo-mode reply (section 5.2.1: "int8, -20..127 C, driver board"); its MIT
 * section (5.3) names the byte "motor temperature" without an encoding.
 * Byte 7 is the error code of the same section (hycol_mit_error). */
#ifndef HYCOL_CAN_MIT_H
#define HYCOL_CAN_MIT_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  HYCOL_MIT_REPLY_6 = 6, /* mini-cheetah: id, p, v, t */
  HYCOL_MIT_REPLY_8 = 8  /* CubeMars AK: id, p, v, t, temperature, error */
} hycol_mit_reply_format;

/* One motor model's ranges; min < max, kp_max > 0, kd_max > 0, every end
 * within ±1e30 (checked by every call: HYCOL_CAN_ERR_ARGUMENT otherwise). */
typedef struct {
  float p_min, p_max; /* rad */
  float v_min, v_max; /* rad/s */
  float kp_max;       /* N*m/rad, range 0..kp_max */
  float kd_max;       /* N*m*s/rad, range 0..kd_max */
  float t_min, t_max; /* N*m */
  hycol_mit_reply_format reply;
} hycol_mit_ranges;

/* Ranges from the sources named in mit.c; a motor's firmware may be
 * configured otherwise: check it before use. */
extern const hycol_mit_ranges hycol_mit_ranges_mini_cheetah;
extern const hycol_mit_ranges hycol_mit_ranges_ak80_9;
extern const hycol_mit_ranges hycol_mit_ranges_ak10_9;

typedef struct {
  float position; /* rad */
  float velocity; /* rad/s */
  float kp;
  float kd;
  float torque;   /* feed-forward, N*m */
} hycol_mit_command;

/* CubeMars error codes (manual V1.0.8, 5.2.1). */
typedef enum {
  HYCOL_MIT_ERROR_NONE = 0,
  HYCOL_MIT_ERROR_OVER_TEMPERATURE = 1,
  HYCOL_MIT_ERROR_OVER_CURRENT = 2,
  HYCOL_MIT_ERROR_OVER_VOLTAGE = 3,
  HYCOL_MIT_ERROR_UNDER_VOLTAGE = 4,
  HYCOL_MIT_ERROR_ENCODER = 5,
  HYCOL_MIT_ERROR_PHASE_UNBALANCE = 6
} hycol_mit_error;

typedef struct {
  uint8_t motor_id;
  float position; /* rad */
  float velocity; /* rad/s */
  float torque;   /* N*m */
  uint8_t has_status;      /* 1 for HYCOL_MIT_REPLY_8; the two bytes below are 0 otherwise */
  uint8_t temperature_raw; /* byte 6, see the header comment */
  uint8_t error;           /* byte 7, hycol_mit_error */
} hycol_mit_reply;

typedef enum {
  HYCOL_MIT_ENTER_MOTOR_MODE = 0xFC,
  HYCOL_MIT_EXIT_MOTOR_MODE = 0xFD,
  HYCOL_MIT_SET_ZERO = 0xFE
} hycol_mit_special;

/* motor_id: 1..255 (byte 0 of the reply carries it; 0 is the host's id). */
int32_t hycol_mit_encode_command(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                 const hycol_mit_command* command, hycol_can_frame* out);

/* Checks the length against ranges->reply and byte 0 against motor_id; not
 * the frame id, which firmwares choose differently (the mini-cheetah sends to
 * the host's id 0, CubeMars documents "0x00 + driver id"). */
int32_t hycol_mit_decode_reply(const hycol_mit_ranges* ranges, uint8_t motor_id,
                               const hycol_can_frame* frame, hycol_mit_reply* out);

/* Ranges the codec accepts: every end within ±1e30 (finite, and so is each
 * span), min < max, kp_max and kd_max > 0, a known reply format. */
bool hycol_mit_ranges_valid(const hycol_mit_ranges* ranges);

/* The same two calls without the range check on every frame, for a caller
 * that checked its ranges once with hycol_mit_ranges_valid and keeps them
 * constant (the gateway: hycol_gw_config_check at init, the configuration's
 * CRC-32 at BOOT). Ranges that fail the check give undefined results. */
int32_t hycol_mit_encode_command_prevalidated(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                              const hycol_mit_command* command, hycol_can_frame* out);
int32_t hycol_mit_decode_reply_prevalidated(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                            const hycol_can_frame* frame, hycol_mit_reply* out);

int32_t hycol_mit_encode_special(uint8_t motor_id, hycol_mit_special which, hycol_can_frame* out);

/* HYCOL_CAN_OK and *which for the three special frames, HYCOL_CAN_ERR_NOT_SPECIAL
 * for any other 8-byte payload, HYCOL_CAN_ERR_LENGTH for other lengths. */
int32_t hycol_mit_decode_special(const hycol_can_frame* frame, hycol_mit_special* which);

/* The driver's side, for simulated drivers and tests: the reply a motor
 * sends (reply->motor_id in byte 0, frame id 0 as the mini-cheetah's; 6 or 8
 * bytes as ranges->reply; values clamped to the ranges and coded as the
 * commands are) and the command it receives (HYCOL_CAN_ERR_LENGTH unless 8
 * bytes, HYCOL_CAN_ERR_RESERVED for a special frame). */
int32_t hycol_mit_encode_reply(const hycol_mit_ranges* ranges, const hycol_mit_reply* reply, hycol_can_frame* out);
int32_t hycol_mit_decode_command(const hycol_mit_ranges* ranges, const hycol_can_frame* frame,
                                 hycol_mit_command* out);

/* The temperature byte read as the assumed int8 degrees Celsius. */
int32_t hycol_mit_temperature_c(uint8_t temperature_raw);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_CAN_MIT_H */
