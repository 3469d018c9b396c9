#include "hycol/can/moteus.h"

#include <math.h>
#include <string.h>

enum { kWrite = 0x00, kRead = 0x10, kReply = 0x20, kWriteError = 0x30, kReadError = 0x31, kNop = 0x50 };

/* Register kinds: which row of the scaling table applies. */
typedef enum { kPosition, kVelocity, kTorque, kScale, kVoltage, kTemperature, kTime, kInteger } kind;

/* Counts per unit (the inverse of the documented LSB) for int8, int16,
 * int32. Multiplying by these, not by the LSB, keeps the scale exact: 0.0001
 * has no float, 10000 has (only 2147483647 rounds, to 2^31). */
static const float kCountsPerUnit[8][3] = {
    {100.0f, 10000.0f, 100000.0f},  /* position, rev */
    {10.0f, 4000.0f, 100000.0f},    /* velocity, rev/s */
    {2.0f, 100.0f, 1000.0f},        /* torque, N*m */
    {127.0f, 32767.0f, 2147483647.0f}, /* kp/kd scale */
    {2.0f, 10.0f, 1000.0f},         /* voltage, V */
    {1.0f, 10.0f, 1000.0f},         /* temperature, C */
    {100.0f, 1000.0f, 1000000.0f},  /* time, s */
    {1.0f, 1.0f, 1.0f}};            /* mode, fault */

static const int32_t kIntMax[3] = {127, 32767, 2147483647};
static const uint32_t kWidth[4] = {1u, 2u, 4u, 4u};

static uint32_t float_bits(float x) {
  union {
    float f;
    uint32_t u;
  } v;
  v.f = x;
  return v.u;
}

/* On the exponent bits (all ones: infinity or NaN): cheaper than two float
 * comparisons on a Cortex-M4F. */
static int is_finite(float x) {
  return (float_bits(x) & 0x7F800000u) != 0x7F800000u;
}

static float bits_float(uint32_t u) {
  union {
    uint32_t u;
    float f;
  } v;
  v.u = u;
  return v.f;
}

/* ---- encoding ------------------------------------------------------------ */

/* Errors stick: the first one wins and later writes are dropped, so the
 * builders below need no check after every byte. */
typedef struct {
  uint8_t data[HYCOL_CAN_MAX_LEN];
  uint32_t len;
  int32_t err;
} writer;

static void put(writer* w, uint32_t byte) {
  if (w->err != HYCOL_CAN_OK) return;
  if (w->len >= HYCOL_CAN_MAX_LEN) {
    w->err = HYCOL_CAN_ERR_CAPACITY;
    return;
  }
  w->data[w->len++] = (uint8_t)(byte & 0xFFu);
}

static void fail(writer* w, int32_t err) {
  if (w->err == HYCOL_CAN_OK) w->err = err;
}

static void put_varuint(writer* w, uint32_t value) {
  for (uint32_t i = 0; i < 5u; ++i) {
    const uint32_t low = value & 0x7Fu;
    value >>= 7;
    put(w, value != 0u ? (low | 0x80u) : low);
    if (value == 0u) return;
  }
}

static void put_header(writer* w, uint32_t base, hycol_moteus_res res, uint32_t count, uint32_t reg) {
  const uint32_t type = base | ((uint32_t)res << 2);
  if (count >= 1u && count <= 3u) {
    put(w, type | count);
  } else {
    put(w, type);
    put_varuint(w, count);
  }
  put_varuint(w, reg);
}

static void put_le(writer* w, uint32_t u, uint32_t width) {
  for (uint32_t i = 0; i < width; ++i) put(w, u >> (8u * i));
}

/* The count of an integer register: x · per_unit rounded half away from
 * zero, within ±max (-max - 1 is NaN: a finite value may not produce it). */
static inline int32_t integer_bits(float x, float per_unit, int32_t max, uint32_t* bits) {
  const float scaled = x * per_unit;
  /* Casts are defined only inside int32; the width check follows. */
  if (!(scaled > -2147483648.0f && scaled < 2147483648.0f)) return HYCOL_CAN_ERR_RANGE;
  int32_t count = (int32_t)scaled; /* toward zero; the fraction is exact in float */
  const float frac = scaled - (float)count;
  if (frac >= 0.5f) ++count;
  if (frac <= -0.5f) --count;
  if (count > max || count < -max) return HYCOL_CAN_ERR_RANGE;
  *bits = (uint32_t)count;
  return HYCOL_CAN_OK;
}

/* x in units of k at resolution res, as the little-endian bits to send.
 * NaN only where nan_ok (the position command), as the type's reserved most
 * negative integer. */
static int32_t value_bits(kind k, hycol_moteus_res res, float x, bool nan_ok, uint32_t* bits) {
  const bool nan = x != x;
  if (nan ? !nan_ok : !is_finite(x)) return HYCOL_CAN_ERR_NOT_FINITE;
  if (res == HYCOL_MOTEUS_F32) {
    *bits = float_bits(x);
    return HYCOL_CAN_OK;
  }
  const uint32_t r = (uint32_t)res;
  if (nan) {
    *bits = (uint32_t)(-kIntMax[r] - 1);
    return HYCOL_CAN_OK;
  }
  return integer_bits(x, kCountsPerUnit[k][r], kIntMax[r], bits);
}

static void put_value(writer* w, kind k, hycol_moteus_res res, float x, bool nan_ok) {
  uint32_t bits = 0u;
  const int32_t rc = value_bits(k, res, x, nan_ok, &bits);
  if (rc != HYCOL_CAN_OK) {
    fail(w, rc);
    return;
  }
  put_le(w, bits, kWidth[(uint32_t)res]);
}

static bool res_ok(hycol_moteus_res res) { return (uint32_t)res <= (uint32_t)HYCOL_MOTEUS_IGNORE; }

int32_t hycol_moteus_arbitration_id(const hycol_moteus_address* addr, bool reply, uint32_t* id,
                                    uint8_t* flags) {
  if (addr == 0 || id == 0 || flags == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (addr->source > 0x7Fu || addr->destination > 0x7Fu || addr->can_prefix > 0x1FFFu)
    return HYCOL_CAN_ERR_ARGUMENT;
  const uint32_t value = ((uint32_t)addr->can_prefix << 16) |
                         (((uint32_t)addr->source | (reply ? 0x80u : 0u)) << 8) | addr->destination;
  *id = value;
  *flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (value > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  return HYCOL_CAN_OK;
}

static void put_mode(writer* w, uint32_t mode) {
  put_header(w, kWrite, HYCOL_MOTEUS_INT8, 1u, HYCOL_MOTEUS_REG_MODE);
  put(w, mode);
}

static void put_query(writer* w) {
  put_header(w, kRead, HYCOL_MOTEUS_INT16, 4u, HYCOL_MOTEUS_REG_MODE);
  put_header(w, kRead, HYCOL_MOTEUS_INT8, 3u, HYCOL_MOTEUS_REG_VOLTAGE);
}

/* Pads and copies out: out is written only when everything succeeded. */
static int32_t finish(writer* w, const hycol_moteus_address* addr, bool reply, hycol_can_frame* out) {
  if (w->err != HYCOL_CAN_OK) return w->err;
  uint32_t id;
  uint8_t flags;
  const int32_t rc = hycol_moteus_arbitration_id(addr, reply, &id, &flags);
  if (rc != HYCOL_CAN_OK) return rc;
  const uint8_t len = hycol_can_fd_round_len(w->len);
  if (len == 0u) return HYCOL_CAN_ERR_CAPACITY;
  out->id = id;
  out->flags = flags;
  out->reserved[0] = out->reserved[1] = 0u;
  out->len = len;
  /* Whole blocks, not a byte loop with a branch per byte: this runs for
   * every command the gateway sends (about 600 instructions less each). */
  memcpy(out->data, w->data, w->len);
  memset(out->data + w->len, kNop, HYCOL_CAN_MAX_LEN - w->len);
  return HYCOL_CAN_OK;
}

static int32_t encode_mode(const hycol_moteus_address* addr, uint32_t mode, bool query, hycol_can_frame* out) {
  if (addr == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  writer w;
  w.len = 0u; /* data[] stays unset: only data[0..len) is ever read */
  w.err = HYCOL_CAN_OK;
  put_mode(&w, mode);
  if (query) put_query(&w);
  return finish(&w, addr, query, out);
}

/* The position command's registers in hycol_moteus_position_command order. */
#define POSITION_VALUES 6u
static const kind kPositionKinds[POSITION_VALUES] = {kPosition, kVelocity, kTorque, kScale, kScale, kTime};

int32_t hycol_moteus_prepare_position(const hycol_moteus_address* addr, const hycol_moteus_position_format* format,
                                      bool query, hycol_moteus_position_layout* out) {
  if (addr == 0 || format == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  /* 0x020..0x024 in register order, then the watchdog, 0x027. */
  const hycol_moteus_res res[POSITION_VALUES] = {format->position,  format->velocity, format->feedforward_torque,
                                                 format->kp_scale,  format->kd_scale, format->watchdog_timeout};
  for (uint32_t i = 0; i < POSITION_VALUES; ++i) {
    if (!res_ok(res[i])) return HYCOL_CAN_ERR_ARGUMENT;
  }
  if (format->position == HYCOL_MOTEUS_IGNORE) return HYCOL_CAN_ERR_ARGUMENT;

  hycol_moteus_position_layout layout;
  writer w;
  w.len = 0u;
  w.err = HYCOL_CAN_OK;
  put_mode(&w, HYCOL_MOTEUS_MODE_POSITION); /* the mode must precede the other registers */
  for (uint32_t i = 0; i < POSITION_VALUES; ++i) {
    layout.res[i] = (uint8_t)res[i];
    layout.offset[i] = 0u;
    layout.width[i] = 0u;
    layout.per_unit[i] = 0.0f;
    layout.max[i] = 0;
    layout.bound[i] = 0.0f;
    if (res[i] == HYCOL_MOTEUS_IGNORE) continue;
    if (i == 5u) {
      put_header(&w, kWrite, res[i], 1u, HYCOL_MOTEUS_REG_CMD_WATCHDOG);
    } else if (i == 0u || res[i] != res[i - 1u]) {
      uint32_t run = 1u;
      while (i + run < 5u && res[i + run] == res[i]) ++run;
      put_header(&w, kWrite, res[i], run, HYCOL_MOTEUS_REG_CMD_POSITION + i);
    }
    layout.offset[i] = (uint8_t)w.len; /* never 0: the mode subframe comes first */
    layout.width[i] = (uint8_t)kWidth[(uint32_t)res[i]];
    layout.per_unit[i] = res[i] == HYCOL_MOTEUS_F32 ? 0.0f : kCountsPerUnit[kPositionKinds[i]][(uint32_t)res[i]];
    layout.max[i] = res[i] == HYCOL_MOTEUS_F32 ? 0 : kIntMax[(uint32_t)res[i]];
    /* max + 1/2 (exact for int8 and int16; 2^31 for int32, where float has
     * nothing between 2^31 - 128 and 2^31). */
    layout.bound[i] = res[i] == HYCOL_MOTEUS_F32 ? 0.0f : (float)kIntMax[(uint32_t)res[i]] + 0.5f;
    put_le(&w, 0u, kWidth[(uint32_t)res[i]]);
  }
  if (query) put_query(&w);
  const int32_t rc = finish(&w, addr, query, &layout.frame);
  if (rc != HYCOL_CAN_OK) return rc;
  layout.filled = POSITION_VALUES;
  *out = layout;
  return HYCOL_CAN_OK;
}

void hycol_moteus_keep_watchdog(hycol_moteus_position_layout* layout) {
  if (layout != 0) layout->filled = POSITION_VALUES - 1u; /* the watchdog is the last value */
}

int32_t hycol_moteus_fill_position(hycol_moteus_position_layout* layout,
                                   const hycol_moteus_position_command* command) {
  if (layout == 0 || command == 0) return HYCOL_CAN_ERR_ARGUMENT;
  const float value[POSITION_VALUES] = {command->position, command->velocity, command->feedforward_torque,
                                        command->kp_scale, command->kd_scale, command->watchdog_timeout};
  /* Scales above 1 would amplify the configured gains, below 0 invert them
   * (non-finite ones are refused below). */
  for (uint32_t i = 3u; i < 5u; ++i) {
    if (!(value[i] >= 0.0f && value[i] <= 1.0f) && layout->width[i] != 0u && is_finite(value[i]))
      return HYCOL_CAN_ERR_RANGE;
  }
  const uint32_t filled = layout->filled < POSITION_VALUES ? layout->filled : POSITION_VALUES;
  if (filled > 5u && value[5] < 0.0f && layout->width[5] != 0u && is_finite(value[5])) return HYCOL_CAN_ERR_RANGE;
  /* This runs for every command a gateway sends: the scale and bound of
   * each value come with the layout, and the common case (an integer
   * register, the value inside its range) costs one product, one comparison
   * and the rounding. Values are written as they are converted: on error the
   * frame is not to be sent (the next fill rewrites every value it writes). */
  for (uint32_t i = 0; i < filled; ++i) {
    const uint32_t width = layout->width[i];
    if (width == 0u) continue;
    /* A layout not made by prepare could point anywhere: stay in the frame. */
    if (layout->offset[i] > HYCOL_CAN_MAX_LEN - 4u) return HYCOL_CAN_ERR_ARGUMENT;
    const float x = value[i];
    const int32_t max = layout->max[i];
    const float scaled = x * layout->per_unit[i];
    uint32_t v;
    if (max != 0 && fabsf(scaled) < layout->bound[i]) {
      /* |scaled| < max + 1/2: rounds inside ±max, and fits the cast. */
      int32_t count = (int32_t)scaled; /* toward zero; the fraction is exact in float */
      const float frac = scaled - (float)count;
      if (fabsf(frac) >= 0.5f) count += frac > 0.0f ? 1 : -1; /* half away from zero */
      v = (uint32_t)count;
    } else if (!is_finite(x)) {
      if (x == x || i != 0u) return HYCOL_CAN_ERR_NOT_FINITE; /* NaN means "hold" only for the position */
      v = max != 0 ? (uint32_t)(-max - 1) : float_bits(x);
    } else if (max == 0) {
      v = float_bits(x);
    } else {
      return HYCOL_CAN_ERR_RANGE;
    }
    uint8_t* p = layout->frame.data + layout->offset[i];
    p[0] = (uint8_t)(v & 0xFFu);
    if (width >= 2u) p[1] = (uint8_t)((v >> 8) & 0xFFu);
    if (width == 4u) {
      p[2] = (uint8_t)((v >> 16) & 0xFFu);
      p[3] = (uint8_t)(v >> 24);
    }
  }
  return HYCOL_CAN_OK;
}

int32_t hycol_moteus_encode_position(const hycol_moteus_address* addr,
                                     const hycol_moteus_position_command* command,
                                     const hycol_moteus_position_format* format, bool query,
                                     hycol_can_frame* out) {
  if (addr == 0 || command == 0 || format == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  hycol_moteus_position_layout layout;
  int32_t rc = hycol_moteus_prepare_position(addr, format, query, &layout);
  if (rc == HYCOL_CAN_OK) rc = hycol_moteus_fill_position(&layout, command);
  if (rc == HYCOL_CAN_OK) *out = layout.frame;
  return rc;
}

int32_t hycol_moteus_encode_stop(const hycol_moteus_address* addr, bool query, hycol_can_frame* out) {
  return encode_mode(addr, HYCOL_MOTEUS_MODE_STOPPED, query, out);
}

int32_t hycol_moteus_encode_brake(const hycol_moteus_address* addr, bool query, hycol_can_frame* out) {
  return encode_mode(addr, HYCOL_MOTEUS_MODE_BRAKE, query, out);
}

int32_t hycol_moteus_encode_query(const hycol_moteus_address* addr, hycol_can_frame* out) {
  if (addr == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  writer w;
  w.len = 0u;
  w.err = HYCOL_CAN_OK;
  put_query(&w);
  return finish(&w, addr, true, out);
}

/* ---- decoding ------------------------------------------------------------ */

typedef struct {
  const uint8_t* data;
  uint32_t len;
  uint32_t pos;
} reader;

static int32_t get_varuint(reader* r, uint32_t* value) {
  uint32_t result = 0u;
  for (uint32_t i = 0; i < 5u; ++i) {
    if (r->pos >= r->len) return HYCOL_CAN_ERR_TRUNCATED;
    const uint32_t byte = r->data[r->pos++];
    /* The fifth byte carries bits 28..31 only. */
    if (i == 4u && byte > 0x0Fu) return HYCOL_CAN_ERR_MALFORMED;
    result |= (byte & 0x7Fu) << (7u * i);
    if ((byte & 0x80u) == 0u) {
      *value = result;
      return HYCOL_CAN_OK;
    }
  }
  return HYCOL_CAN_ERR_MALFORMED;
}

/* A subframe's count (from the type byte, or a varuint after it when the
 * type's count bits are 0) and its first register. */
static int32_t get_subframe(reader* rd, uint32_t type, uint32_t* count, uint32_t* reg) {
  *count = type & 3u;
  int32_t rc;
  if (*count == 0u) {
    rc = get_varuint(rd, count);
    if (rc != HYCOL_CAN_OK) return rc;
    if (*count == 0u) return HYCOL_CAN_ERR_MALFORMED;
  }
  rc = get_varuint(rd, reg);
  if (rc != HYCOL_CAN_OK) return rc;
  if (*reg > 0xFFFFFFFFu - *count) return HYCOL_CAN_ERR_MALFORMED; /* register numbers would wrap */
  return HYCOL_CAN_OK;
}

/* The next value of `width` bytes, little-endian (the caller checked they are there). */
static uint32_t get_le(reader* rd, uint32_t width) {
  uint32_t raw = 0u;
  for (uint32_t b = 0; b < width; ++b) raw |= (uint32_t)rd->data[rd->pos++] << (8u * b);
  return raw;
}

/* Two's complement sign extension of an int8/16/32 register (r: its
 * hycol_moteus_res) in defined arithmetic. */
static int32_t signed_count(uint32_t raw, uint32_t r) {
  const uint32_t magnitude_mask = (1u << (8u * kWidth[r] - 1u)) - 1u;
  return (raw & ~magnitude_mask) != 0u ? (int32_t)(raw & magnitude_mask) - (int32_t)magnitude_mask - 1 : (int32_t)raw;
}

/* The most negative count (NaN) gives NaN for float registers; integer
 * registers (mode, fault) have no NaN, so it is malformed there. */
static int32_t store(hycol_moteus_reply* out, uint32_t reg, hycol_moteus_res res, uint32_t raw) {
  kind k = kInteger;
  float* real = 0;
  int32_t* integer = 0;
  uint32_t bit;
  switch (reg) {
    case HYCOL_MOTEUS_REG_MODE: integer = &out->mode; bit = HYCOL_MOTEUS_HAS_MODE; break;
    case HYCOL_MOTEUS_REG_POSITION: k = kPosition; real = &out->position; bit = HYCOL_MOTEUS_HAS_POSITION; break;
    case HYCOL_MOTEUS_REG_VELOCITY: k = kVelocity; real = &out->velocity; bit = HYCOL_MOTEUS_HAS_VELOCITY; break;
    case HYCOL_MOTEUS_REG_TORQUE: k = kTorque; real = &out->torque; bit = HYCOL_MOTEUS_HAS_TORQUE; break;
    case HYCOL_MOTEUS_REG_VOLTAGE: k = kVoltage; real = &out->voltage; bit = HYCOL_MOTEUS_HAS_VOLTAGE; break;
    case HYCOL_MOTEUS_REG_TEMPERATURE:
      k = kTemperature;
      real = &out->temperature;
      bit = HYCOL_MOTEUS_HAS_TEMPERATURE;
      break;
    case HYCOL_MOTEUS_REG_FAULT: integer = &out->fault; bit = HYCOL_MOTEUS_HAS_FAULT; break;
    default: return HYCOL_CAN_OK; /* a register this decoder does not report */
  }
  if (res == HYCOL_MOTEUS_F32) {
    const float f = bits_float(raw);
    if (integer != 0) {
      if (!(f > -2147483648.0f && f < 2147483648.0f)) return HYCOL_CAN_ERR_MALFORMED;
      *integer = (int32_t)f;
    } else {
      *real = f;
    }
  } else {
    const uint32_t r = (uint32_t)res;
    const int32_t count = signed_count(raw, r);
    const bool nan = count == -kIntMax[r] - 1;
    if (integer != 0) {
      if (nan) return HYCOL_CAN_ERR_MALFORMED;
      *integer = count;
    } else {
      *real = nan ? bits_float(0x7FC00000u) : (float)count / kCountsPerUnit[k][r];
    }
  }
  out->present |= bit;
  return HYCOL_CAN_OK;
}

/* The reply to hycol_moteus_encode_query, the one a gateway gets every
 * command: 24 04 00 <mode position velocity torque, int16> 23 0d <voltage
 * temperature fault, int8>. Read at fixed offsets, with the values the
 * subframe walk below would give, at a fraction of its cost. Any other
 * frame is walked. */
#define kStandardReplyBytes 16u
static int32_t i16_at(const uint8_t* p) {
  const uint32_t raw = (uint32_t)p[0] | ((uint32_t)p[1] << 8);
  return (int32_t)raw - (int32_t)((raw & 0x8000u) << 1);
}
static int32_t i8_at(const uint8_t* p) { return (int32_t)p[0] - (int32_t)(((uint32_t)p[0] & 0x80u) << 1); }
static float scaled(int32_t count, int32_t nan_count, float per_unit) {
  return count == nan_count ? bits_float(0x7FC00000u) : (float)count / per_unit;
}
/* 1 when the frame is exactly that reply (NOP padding after it), with
 * integers that are not the NaN count (the walk reports those malformed). */
static int32_t is_standard_reply(const uint8_t* d, uint32_t len) {
  if (len < kStandardReplyBytes || d[0] != 0x24u || d[1] != 0x04u || d[2] != 0x00u || d[11] != 0x23u ||
      d[12] != 0x0du || (d[3] == 0x00u && d[4] == 0x80u) || d[15] == 0x80u)
    return 0;
  for (uint32_t i = kStandardReplyBytes; i < len; ++i) {
    if (d[i] != kNop) return 0;
  }
  return 1;
}

static void read_standard_reply(const uint8_t* d, hycol_moteus_reply* r) {
  r->present = HYCOL_MOTEUS_HAS_MODE | HYCOL_MOTEUS_HAS_POSITION | HYCOL_MOTEUS_HAS_VELOCITY | HYCOL_MOTEUS_HAS_TORQUE |
               HYCOL_MOTEUS_HAS_VOLTAGE | HYCOL_MOTEUS_HAS_TEMPERATURE | HYCOL_MOTEUS_HAS_FAULT;
  r->mode = i16_at(d + 3);
  r->position = scaled(i16_at(d + 5), -32768, kCountsPerUnit[kPosition][1]);
  r->velocity = scaled(i16_at(d + 7), -32768, kCountsPerUnit[kVelocity][1]);
  r->torque = scaled(i16_at(d + 9), -32768, kCountsPerUnit[kTorque][1]);
  r->voltage = scaled(i8_at(d + 13), -128, kCountsPerUnit[kVoltage][0]);
  r->temperature = scaled(i8_at(d + 14), -128, kCountsPerUnit[kTemperature][0]);
  r->fault = i8_at(d + 15);
}

int32_t hycol_moteus_decode_reply(const hycol_can_frame* frame, hycol_moteus_reply* out) {
  if (frame == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len == 0u || !hycol_can_fd_len_ok(frame->len)) return HYCOL_CAN_ERR_LENGTH;
  if (is_standard_reply(frame->data, frame->len) != 0) {
    /* Cannot fail: written in place. */
    out->destination = (uint8_t)(frame->id & 0xFFu);
    out->source = (uint8_t)((frame->id >> 8) & 0x7Fu);
    out->can_prefix = (uint16_t)((frame->id >> 16) & 0x1FFFu);
    read_standard_reply(frame->data, out);
    return HYCOL_CAN_OK;
  }
  hycol_moteus_reply r = {0};
  r.destination = (uint8_t)(frame->id & 0xFFu);
  r.source = (uint8_t)((frame->id >> 8) & 0x7Fu);
  r.can_prefix = (uint16_t)((frame->id >> 16) & 0x1FFFu);
  reader rd = {frame->data, frame->len, 0u};
  /* Every pass consumes at least one byte: at most len passes. */
  for (uint32_t pass = 0; pass < HYCOL_CAN_MAX_LEN && rd.pos < rd.len; ++pass) {
    const uint32_t type = rd.data[rd.pos++];
    if (type == kNop) continue;
    if (type == kWriteError || type == kReadError) return HYCOL_CAN_ERR_REMOTE;
    if ((type & 0xF0u) != kReply) return HYCOL_CAN_ERR_MALFORMED;
    const hycol_moteus_res res = (hycol_moteus_res)((type >> 2) & 3u);
    uint32_t count, reg;
    int32_t rc = get_subframe(&rd, type, &count, &reg);
    if (rc != HYCOL_CAN_OK) return rc;
    const uint32_t width = kWidth[(uint32_t)res];
    if (count > (rd.len - rd.pos) / width) return HYCOL_CAN_ERR_TRUNCATED;
    for (uint32_t i = 0; i < count; ++i) {
      rc = store(&r, reg + i, res, get_le(&rd, width));
      if (rc != HYCOL_CAN_OK) return rc;
    }
  }
  *out = r;
  return HYCOL_CAN_OK;
}

int32_t hycol_moteus_encode_reply(const hycol_moteus_address* addr, const hycol_moteus_reply* reply,
                                  hycol_can_frame* out) {
  if (addr == 0 || reply == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (reply->mode < 0 || reply->mode > 127 || reply->fault < 0 || reply->fault > 127) return HYCOL_CAN_ERR_RANGE;
  writer w;
  w.len = 0u;
  w.err = HYCOL_CAN_OK;
  put_header(&w, kReply, HYCOL_MOTEUS_INT16, 4u, HYCOL_MOTEUS_REG_MODE);
  put_le(&w, (uint32_t)reply->mode, 2u);
  put_value(&w, kPosition, HYCOL_MOTEUS_INT16, reply->position, true);
  put_value(&w, kVelocity, HYCOL_MOTEUS_INT16, reply->velocity, true);
  put_value(&w, kTorque, HYCOL_MOTEUS_INT16, reply->torque, false);
  put_header(&w, kReply, HYCOL_MOTEUS_INT8, 3u, HYCOL_MOTEUS_REG_VOLTAGE);
  put_value(&w, kVoltage, HYCOL_MOTEUS_INT8, reply->voltage, false);
  put_value(&w, kTemperature, HYCOL_MOTEUS_INT8, reply->temperature, false);
  put(&w, (uint32_t)reply->fault);
  return finish(&w, addr, false, out);
}

/* ---- the servo's side: commands ------------------------------------------ */

/* A written register's value into the command; registers a servo's position
 * mode does not need are skipped. */
static int32_t store_command(hycol_moteus_command* out, uint32_t reg, hycol_moteus_res res, uint32_t raw) {
  float* real = 0;
  kind k = kInteger;
  uint32_t bit = 0u;
  switch (reg) {
    case HYCOL_MOTEUS_REG_MODE: bit = HYCOL_MOTEUS_CMD_HAS_MODE; break;
    case HYCOL_MOTEUS_REG_CMD_POSITION: k = kPosition; real = &out->position.position; bit = HYCOL_MOTEUS_CMD_HAS_POSITION; break;
    case HYCOL_MOTEUS_REG_CMD_VELOCITY: k = kVelocity; real = &out->position.velocity; bit = HYCOL_MOTEUS_CMD_HAS_VELOCITY; break;
    case HYCOL_MOTEUS_REG_CMD_FF_TORQUE:
      k = kTorque;
      real = &out->position.feedforward_torque;
      bit = HYCOL_MOTEUS_CMD_HAS_FEEDFORWARD;
      break;
    case HYCOL_MOTEUS_REG_CMD_KP_SCALE: k = kScale; real = &out->position.kp_scale; bit = HYCOL_MOTEUS_CMD_HAS_KP_SCALE; break;
    case HYCOL_MOTEUS_REG_CMD_KD_SCALE: k = kScale; real = &out->position.kd_scale; bit = HYCOL_MOTEUS_CMD_HAS_KD_SCALE; break;
    case HYCOL_MOTEUS_REG_CMD_WATCHDOG: k = kTime; real = &out->position.watchdog_timeout; bit = HYCOL_MOTEUS_CMD_HAS_WATCHDOG; break;
    default: return HYCOL_CAN_OK;
  }
  if (res == HYCOL_MOTEUS_F32) {
    const float f = bits_float(raw);
    if (real == 0) {
      if (!(f > -2147483648.0f && f < 2147483648.0f)) return HYCOL_CAN_ERR_MALFORMED;
      out->mode = (int32_t)f;
    } else {
      *real = f;
    }
  } else {
    const uint32_t r = (uint32_t)res;
    const int32_t count = signed_count(raw, r);
    const bool nan = count == -kIntMax[r] - 1;
    if (real == 0) {
      if (nan) return HYCOL_CAN_ERR_MALFORMED;
      out->mode = count;
    } else {
      *real = nan ? bits_float(0x7FC00000u) : (float)count / kCountsPerUnit[k][r];
    }
  }
  out->present |= bit;
  return HYCOL_CAN_OK;
}

int32_t hycol_moteus_decode_command(const hycol_can_frame* frame, hycol_moteus_command* out) {
  if (frame == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len == 0u || !hycol_can_fd_len_ok(frame->len)) return HYCOL_CAN_ERR_LENGTH;
  hycol_moteus_command c;
  memset(&c, 0, sizeof c);
  c.destination = (uint8_t)(frame->id & 0x7Fu);
  c.source = (uint8_t)((frame->id >> 8) & 0x7Fu);
  c.reply_requested = (frame->id & 0x8000u) != 0u;
  c.can_prefix = (uint16_t)((frame->id >> 16) & 0x1FFFu);
  reader rd = {frame->data, frame->len, 0u};
  /* Every pass consumes at least one byte: at most len passes. */
  for (uint32_t pass = 0; pass < HYCOL_CAN_MAX_LEN && rd.pos < rd.len; ++pass) {
    const uint32_t type = rd.data[rd.pos++];
    if (type == kNop) continue;
    const uint32_t kind_bits = type & 0xF0u;
    if (kind_bits != kWrite && kind_bits != kRead) return HYCOL_CAN_ERR_MALFORMED;
    const hycol_moteus_res res = (hycol_moteus_res)((type >> 2) & 3u);
    uint32_t count, reg;
    int32_t rc = get_subframe(&rd, type, &count, &reg);
    if (rc != HYCOL_CAN_OK) return rc;
    if (kind_bits == kRead) {
      c.query = true; /* a read carries no values */
      continue;
    }
    const uint32_t width = kWidth[(uint32_t)res];
    if (count > (rd.len - rd.pos) / width) return HYCOL_CAN_ERR_TRUNCATED;
    for (uint32_t i = 0; i < count; ++i) {
      rc = store_command(&c, reg + i, res, get_le(&rd, width));
      if (rc != HYCOL_CAN_OK) return rc;
    }
  }
  *out = c;
  return HYCOL_CAN_OK;
}
