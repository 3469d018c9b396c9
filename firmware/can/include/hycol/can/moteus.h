/* moteus (mjbots) CAN-FD register protocol: position-mode command, stop,
 * brake and telemetry query encoders, and a reply decoder.
 *
 * Sources: https://mjbots.github.io/moteus/protocol/can (docs/protocol/can.md)
 * and docs/protocol/registers.md of github.com/mjbots/moteus.
 *
 * Arbitration id: can_prefix << 16 | (source | 0x80 if a reply is wanted) << 8
 * | destination. The doc requires an extended frame when the id exceeds
 * 0x7fff; this codec sets HYCOL_CAN_EXTENDED whenever the id exceeds 0x7ff,
 * i.e. whenever it does not fit an 11-bit standard id at all (as the moteus
 * python transport does). Every frame here is FD with bit-rate switch.
 *
 * Payload: subframes, little-endian. Write 0x00/0x04/0x08/0x0c, read
 * 0x10/0x14/0x18/0x1c, reply 0x20/0x24/0x28/0x2c for int8/int16/int32/float;
 * a count of 1..3 rides in the two low bits, otherwise the low bits are 0 and
 * a varuint count follows; then the varuint start register and the values.
 * Encoders pad with NOP (0x50) up to the next valid FD length.
 *
 * Integer scalings (value = count * LSB), from registers.md:
 *                 int8      int16       int32
 *   position rev  0.01      0.0001      0.00001
 *   velocity rev/s 0.1      0.00025     0.00001
 *   torque N*m    0.5       0.01        0.001
 *   kp/kd scale   1/127     1/32767     1/2147483647
 *   voltage V     0.5       0.1         0.001
 *   temperature C 1         0.1         0.001
 *   time s        0.01      0.001       0.000001
 * The most negative integer (0x80, 0x8000, 0x80000000) is NaN; for the
 * position command it means "hold the current position".
 *
 * Encoding rounds to the nearest count (moteus's own libraries truncate: in
 * double, 0.0096 / 0.0001 = 95.999..., which they would send as 95, while the
 * documented example sends 96 for 0.0096 rev). A finite value whose count
 * does not fit the chosen width is refused (HYCOL_CAN_ERR_RANGE) rather than
 * saturated as moteus does: the caller picks a wider resolution. */
#ifndef HYCOL_CAN_MOTEUS_H
#define HYCOL_CAN_MOTEUS_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  HYCOL_MOTEUS_INT8 = 0,
  HYCOL_MOTEUS_INT16 = 1,
  HYCOL_MOTEUS_INT32 = 2,
  HYCOL_MOTEUS_F32 = 3,
  HYCOL_MOTEUS_IGNORE = 4 /* register not sent */
} hycol_moteus_res;

enum {
  HYCOL_MOTEUS_REG_MODE = 0x000,
  HYCOL_MOTEUS_REG_POSITION = 0x001,
  HYCOL_MOTEUS_REG_VELOCITY = 0x002,
  HYCOL_MOTEUS_REG_TORQUE = 0x003,
  HYCOL_MOTEUS_REG_VOLTAGE = 0x00d,
  HYCOL_MOTEUS_REG_TEMPERATURE = 0x00e,
  HYCOL_MOTEUS_REG_FAULT = 0x00f,
  HYCOL_MOTEUS_REG_CMD_POSITION = 0x020,
  HYCOL_MOTEUS_REG_CMD_VELOCITY = 0x021,
  HYCOL_MOTEUS_REG_CMD_FF_TORQUE = 0x022,
  HYCOL_MOTEUS_REG_CMD_KP_SCALE = 0x023,
  HYCOL_MOTEUS_REG_CMD_KD_SCALE = 0x024,
  HYCOL_MOTEUS_REG_CMD_WATCHDOG = 0x027
};

enum {
  HYCOL_MOTEUS_MODE_STOPPED = 0,
  HYCOL_MOTEUS_MODE_FAULT = 1,
  HYCOL_MOTEUS_MODE_POSITION = 10,
  HYCOL_MOTEUS_MODE_TIMEOUT = 11,
  HYCOL_MOTEUS_MODE_ZERO_VELOCITY = 12,
  HYCOL_MOTEUS_MODE_BRAKE = 15
};

typedef struct {
  uint8_t source;      /* 0..0x7f: this host */
  uint8_t destination; /* 0..0x7f: the servo */
  uint16_t can_prefix; /* 0..0x1fff: id bits 16..28 */
} hycol_moteus_address;

typedef struct {
  float position;           /* rev; NaN = hold the current position; never infinite */
  float velocity;           /* rev/s */
  float feedforward_torque; /* N*m */
  float kp_scale;           /* 0..1 */
  float kd_scale;           /* 0..1 */
  float watchdog_timeout;   /* s, >= 0 (0: the servo's configured default); the
                               protocol's NaN, "no timeout", is refused */
} hycol_moteus_position_command;

/* Resolution of each register. position may not be IGNORE: moteus takes an
 * unsent position as 0.0 and would drive there (send NaN to hold instead).
 * Adjacent registers of equal resolution share one subframe. */
typedef struct {
  hycol_moteus_res position, velocity, feedforward_torque, kp_scale, kd_scale, watchdog_timeout;
} hycol_moteus_position_format;

/* The arbitration id and frame flags for addr. */
int32_t hycol_moteus_arbitration_id(const hycol_moteus_address* addr, bool reply, uint32_t* id,
                                    uint8_t* flags);

/* With query, each command also asks for the telemetry of
 * hycol_moteus_encode_query (and sets the reply bit of the id). */
int32_t hycol_moteus_encode_position(const hycol_moteus_address* addr,
                                     const hycol_moteus_position_command* command,
                                     const hycol_moteus_position_format* format, bool query,
                                     hycol_can_frame* out);
/* The same command in two steps, for a sender that sends the same registers
 * at the same resolutions every time (the gateway, every motor period): the
 * layout (subframe headers, the query, NOP padding, id and flags) is encoded
 * once, then each command only writes its values where they go. Same bytes
 * and same errors as hycol_moteus_encode_position. On error the frame is
 * not to be sent (fill writes each value as it goes; the next successful
 * fill rewrites them all). */
typedef struct {
  hycol_can_frame frame;
  uint8_t offset[6]; /* first byte of each value (position, velocity, feed-forward, kp, kd, watchdog); 0: not sent */
  uint8_t res[6];    /* hycol_moteus_res of each */
  uint8_t width[6];  /* its bytes; 0: not sent */
  float per_unit[6]; /* integer registers: counts per unit */
  int32_t max[6];    /* integer registers: the largest count; 0: float */
  float bound[6];    /* integer registers: max + 1/2, the scaled values that round inside ±max */
  uint8_t filled;    /* values each fill writes, from the first: 6, or 5 once the watchdog is kept */
} hycol_moteus_position_layout;

int32_t hycol_moteus_prepare_position(const hycol_moteus_address* addr, const hycol_moteus_position_format* format,
                                      bool query, hycol_moteus_position_layout* out);
int32_t hycol_moteus_fill_position(hycol_moteus_position_layout* layout,
                                   const hycol_moteus_position_command* command);
/* For a sender whose watchdog timeout never changes (the gateway): after a
 * successful fill, later fills leave the watchdog's bytes as they are and
 * ignore command->watchdog_timeout (one value less per command). */
void hycol_moteus_keep_watchdog(hycol_moteus_position_layout* layout);

int32_t hycol_moteus_encode_stop(const hycol_moteus_address* addr, bool query, hycol_can_frame* out);
int32_t hycol_moteus_encode_brake(const hycol_moteus_address* addr, bool query, hycol_can_frame* out);

/* Read mode, position, velocity, torque as int16 and voltage, temperature,
 * fault as int8: 14 04 00 13 0d. */
int32_t hycol_moteus_encode_query(const hycol_moteus_address* addr, hycol_can_frame* out);

enum {
  HYCOL_MOTEUS_HAS_MODE = 1u << 0,
  HYCOL_MOTEUS_HAS_POSITION = 1u << 1,
  HYCOL_MOTEUS_HAS_VELOCITY = 1u << 2,
  HYCOL_MOTEUS_HAS_TORQUE = 1u << 3,
  HYCOL_MOTEUS_HAS_VOLTAGE = 1u << 4,
  HYCOL_MOTEUS_HAS_TEMPERATURE = 1u << 5,
  HYCOL_MOTEUS_HAS_FAULT = 1u << 6
};

/* Fields whose HYCOL_MOTEUS_HAS_* bit is clear are 0. A float register sent
 * as the NaN integer decodes to NaN: check before use. */
typedef struct {
  uint8_t source;      /* the replying servo (id bits 8..14) */
  uint8_t destination; /* id bits 0..7: the host it answers */
  uint16_t can_prefix;
  uint32_t present;    /* HYCOL_MOTEUS_HAS_* */
  int32_t mode;
  float position;    /* rev */
  float velocity;    /* rev/s */
  float torque;      /* N*m */
  float voltage;     /* V */
  float temperature; /* C, board */
  int32_t fault;
} hycol_moteus_reply;

/* Walks every subframe: reply subframes of any resolution are decoded (other
 * registers skipped), NOPs skipped; a write/read error subframe gives
 * HYCOL_CAN_ERR_REMOTE, any other type HYCOL_CAN_ERR_MALFORMED, a subframe
 * cut by the frame end HYCOL_CAN_ERR_TRUNCATED. */
int32_t hycol_moteus_decode_reply(const hycol_can_frame* frame, hycol_moteus_reply* out);

/* The servo's side, for simulated drives and tests: the reply to the query
 * of hycol_moteus_encode_query (mode, position, velocity, torque as int16;
 * voltage, temperature, fault as int8: 16 bytes, the documented example's
 * layout), from addr->source (the servo) to addr->destination (the host).
 * present is ignored; a NaN position or velocity is sent as the NaN integer,
 * any other non-finite value is refused. */
int32_t hycol_moteus_encode_reply(const hycol_moteus_address* addr, const hycol_moteus_reply* reply,
                                  hycol_can_frame* out);

enum {
  HYCOL_MOTEUS_CMD_HAS_MODE = 1u << 0,
  HYCOL_MOTEUS_CMD_HAS_POSITION = 1u << 1,
  HYCOL_MOTEUS_CMD_HAS_VELOCITY = 1u << 2,
  HYCOL_MOTEUS_CMD_HAS_FEEDFORWARD = 1u << 3,
  HYCOL_MOTEUS_CMD_HAS_KP_SCALE = 1u << 4,
  HYCOL_MOTEUS_CMD_HAS_KD_SCALE = 1u << 5,
  HYCOL_MOTEUS_CMD_HAS_WATCHDOG = 1u << 6
};

/* What a command frame asks of a servo (the servo's side, for simulated
 * drives): the registers written, with the HYCOL_MOTEUS_CMD_HAS_* bit of each
 * (fields without it are 0; a float register sent as the NaN integer reads
 * as NaN: the position's "hold"), whether it reads any register (query), and
 * whether the id asks for a reply. */
typedef struct {
  uint8_t source;      /* id bits 8..14: the host */
  uint8_t destination; /* id bits 0..7: the servo */
  uint16_t can_prefix;
  bool reply_requested; /* id bit 15 */
  bool query;           /* a read subframe */
  uint32_t present;     /* HYCOL_MOTEUS_CMD_HAS_* */
  int32_t mode;
  hycol_moteus_position_command position; /* rev, rev/s, N*m, scales, s */
} hycol_moteus_command;

/* Walks every subframe: write subframes of any resolution set the registers
 * above (others skipped), read subframes set query, NOPs skipped; any other
 * type gives HYCOL_CAN_ERR_MALFORMED, a subframe cut by the frame end
 * HYCOL_CAN_ERR_TRUNCATED. *out is untouched on error. */
int32_t hycol_moteus_decode_command(const hycol_can_frame* frame, hycol_moteus_command* out);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_CAN_MOTEUS_H */
