#include "hycol/can/mit.h"

#include <float.h>

/* Mini-cheetah: the limits of Ben Katz's motor-controller firmware and its
 * SPIne host. AK80-9 and AK10-9: the MIT-mode table of the CubeMars AK Series
 * Actuator Driver Manual V1.0.8 (p. 50). */
const hycol_mit_ranges hycol_mit_ranges_mini_cheetah = {-12.5f, 12.5f, -65.0f, 65.0f, 500.0f, 5.0f,
                                                         -18.0f, 18.0f, HYCOL_MIT_REPLY_6};
const hycol_mit_ranges hycol_mit_ranges_ak80_9 = {-12.5f, 12.5f, -50.0f, 50.0f, 500.0f, 5.0f,
                                                   -18.0f, 18.0f, HYCOL_MIT_REPLY_8};
const hycol_mit_ranges hycol_mit_ranges_ak10_9 = {-12.5f, 12.5f, -50.0f, 50.0f, 500.0f, 5.0f,
                                                   -65.0f, 65.0f, HYCOL_MIT_REPLY_8};

static const uint32_t kMax16 = 65535u;
static const uint32_t kMax12 = 4095u;

/* NaN fails both comparisons: one test covers NaN and both infinities
 * without libm. */
static int is_finite(float x) { return x >= -FLT_MAX && x <= FLT_MAX; }

/* Range ends within ±1e30: finite, and so is their difference. Three
 * comparisons per range (NaN fails each), cheap enough to check the ranges
 * on every frame (the gateway encodes and decodes them every tick). */
#define END_MAX 1e30f
static int span_ok(float lo, float hi) { return lo > -END_MAX && hi < END_MAX && lo < hi; }

static int ranges_ok(const hycol_mit_ranges* r) {
  return r != 0 && span_ok(r->p_min, r->p_max) && span_ok(r->v_min, r->v_max) && r->kp_max > 0.0f &&
         r->kp_max < END_MAX && r->kd_max > 0.0f && r->kd_max < END_MAX && span_ok(r->t_min, r->t_max) &&
         (r->reply == HYCOL_MIT_REPLY_6 || r->reply == HYCOL_MIT_REPLY_8);
}

bool hycol_mit_ranges_valid(const hycol_mit_ranges* r) { return ranges_ok(r) != 0; }

/* The reference float_to_uint, operation for operation, after the clamp of
 * its pack_cmd. The final clamp only guards the cast against rounding. */
static uint32_t to_code(float x, float lo, float hi, uint32_t max_code) {
  if (x < lo) x = lo;
  if (x > hi) x = hi;
  const float code = (x - lo) * (float)max_code / (hi - lo);
  /* The cast is defined only inside the range: with valid ranges code is in
   * [0, max_code] already, with corrupt ones (the *_prevalidated calls do
   * not check them) it may be NaN or infinite. */
  if (!(code > 0.0f)) return 0u;
  if (code >= (float)max_code) return max_code;
  return (uint32_t)code;
}

static float from_code(uint32_t code, float lo, float hi, uint32_t max_code) {
  return (float)code * (hi - lo) / (float)max_code + lo;
}

int32_t hycol_mit_encode_command(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                 const hycol_mit_command* command, hycol_can_frame* out) {
  if (!ranges_ok(ranges)) return HYCOL_CAN_ERR_ARGUMENT;
  return hycol_mit_encode_command_prevalidated(ranges, motor_id, command, out);
}

int32_t hycol_mit_encode_command_prevalidated(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                              const hycol_mit_command* command, hycol_can_frame* out) {
  if (ranges == 0 || command == 0 || out == 0 || motor_id == 0u) return HYCOL_CAN_ERR_ARGUMENT;
  if (!is_finite(command->position) || !is_finite(command->velocity) || !is_finite(command->kp) ||
      !is_finite(command->kd) || !is_finite(command->torque))
    return HYCOL_CAN_ERR_NOT_FINITE;

  const uint32_t p = to_code(command->position, ranges->p_min, ranges->p_max, kMax16);
  const uint32_t v = to_code(command->velocity, ranges->v_min, ranges->v_max, kMax12);
  const uint32_t kp = to_code(command->kp, 0.0f, ranges->kp_max, kMax12);
  const uint32_t kd = to_code(command->kd, 0.0f, ranges->kd_max, kMax12);
  const uint32_t t = to_code(command->torque, ranges->t_min, ranges->t_max, kMax12);
  if (p == kMax16 && v == kMax12 && kp == kMax12 && kd == kMax12 && t >= 0xFFCu && t <= 0xFFEu)
    return HYCOL_CAN_ERR_RESERVED;

  out->id = motor_id;
  out->len = 8u;
  out->flags = 0u;
  out->reserved[0] = out->reserved[1] = 0u;
  out->data[0] = (uint8_t)(p >> 8);
  out->data[1] = (uint8_t)(p & 0xFFu);
  out->data[2] = (uint8_t)(v >> 4);
  out->data[3] = (uint8_t)(((v & 0xFu) << 4) | (kp >> 8));
  out->data[4] = (uint8_t)(kp & 0xFFu);
  out->data[5] = (uint8_t)(kd >> 4);
  out->data[6] = (uint8_t)(((kd & 0xFu) << 4) | (t >> 8));
  out->data[7] = (uint8_t)(t & 0xFFu);
  return HYCOL_CAN_OK;
}

int32_t hycol_mit_decode_reply(const hycol_mit_ranges* ranges, uint8_t motor_id,
                               const hycol_can_frame* frame, hycol_mit_reply* out) {
  if (!ranges_ok(ranges)) return HYCOL_CAN_ERR_ARGUMENT;
  return hycol_mit_decode_reply_prevalidated(ranges, motor_id, frame, out);
}

int32_t hycol_mit_decode_reply_prevalidated(const hycol_mit_ranges* ranges, uint8_t motor_id,
                                            const hycol_can_frame* frame, hycol_mit_reply* out) {
  if (ranges == 0 || frame == 0 || out == 0 || motor_id == 0u) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len != (uint8_t)ranges->reply) return HYCOL_CAN_ERR_LENGTH;
  const uint8_t* d = frame->data;
  if (d[0] != motor_id) return HYCOL_CAN_ERR_MOTOR_ID;

  const uint32_t p = ((uint32_t)d[1] << 8) | d[2];
  const uint32_t v = ((uint32_t)d[3] << 4) | ((uint32_t)d[4] >> 4);
  const uint32_t t = (((uint32_t)d[4] & 0xFu) << 8) | d[5];
  hycol_mit_reply r;
  r.motor_id = d[0];
  r.position = from_code(p, ranges->p_min, ranges->p_max, kMax16);
  r.velocity = from_code(v, ranges->v_min, ranges->v_max, kMax12);
  r.torque = from_code(t, ranges->t_min, ranges->t_max, kMax12);
  r.has_status = ranges->reply == HYCOL_MIT_REPLY_8 ? 1u : 0u;
  r.temperature_raw = r.has_status ? d[6] : 0u;
  r.error = r.has_status ? d[7] : 0u;
  *out = r;
  return HYCOL_CAN_OK;
}

int32_t hycol_mit_encode_special(uint8_t motor_id, hycol_mit_special which, hycol_can_frame* out) {
  if (out == 0 || motor_id == 0u) return HYCOL_CAN_ERR_ARGUMENT;
  if (which != HYCOL_MIT_ENTER_MOTOR_MODE && which != HYCOL_MIT_EXIT_MOTOR_MODE && which != HYCOL_MIT_SET_ZERO)
    return HYCOL_CAN_ERR_ARGUMENT;
  out->id = motor_id;
  out->len = 8u;
  out->flags = 0u;
  out->reserved[0] = out->reserved[1] = 0u;
  for (uint32_t i = 0; i < 7u; ++i) out->data[i] = 0xFFu;
  out->data[7] = (uint8_t)which;
  return HYCOL_CAN_OK;
}

int32_t hycol_mit_decode_special(const hycol_can_frame* frame, hycol_mit_special* which) {
  if (frame == 0 || which == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len != 8u) return HYCOL_CAN_ERR_LENGTH;
  for (uint32_t i = 0; i < 7u; ++i) {
    if (frame->data[i] != 0xFFu) return HYCOL_CAN_ERR_NOT_SPECIAL;
  }
  const uint8_t last = frame->data[7];
  if (last < 0xFCu || last > 0xFEu) return HYCOL_CAN_ERR_NOT_SPECIAL;
  *which = (hycol_mit_special)last;
  return HYCOL_CAN_OK;
}

int32_t hycol_mit_temperature_c(uint8_t temperature_raw) {
  return temperature_raw < 128u ? (int32_t)temperature_raw : (int32_t)temperature_raw - 256;
}

int32_t hycol_mit_encode_reply(const hycol_mit_ranges* ranges, const hycol_mit_reply* reply, hycol_can_frame* out) {
  if (!ranges_ok(ranges) || reply == 0 || out == 0 || reply->motor_id == 0u) return HYCOL_CAN_ERR_ARGUMENT;
  if (!is_finite(reply->position) || !is_finite(reply->velocity) || !is_finite(reply->torque))
    return HYCOL_CAN_ERR_NOT_FINITE;
  const uint32_t p = to_code(reply->position, ranges->p_min, ranges->p_max, kMax16);
  const uint32_t v = to_code(reply->velocity, ranges->v_min, ranges->v_max, kMax12);
  const uint32_t t = to_code(reply->torque, ranges->t_min, ranges->t_max, kMax12);
  out->id = 0u;
  out->len = (uint8_t)ranges->reply;
  out->flags = 0u;
  out->reserved[0] = out->reserved[1] = 0u;
  out->data[0] = reply->motor_id;
  out->data[1] = (uint8_t)(p >> 8);
  out->data[2] = (uint8_t)(p & 0xFFu);
  out->data[3] = (uint8_t)(v >> 4);
  out->data[4] = (uint8_t)(((v & 0xFu) << 4) | (t >> 8));
  out->data[5] = (uint8_t)(t & 0xFFu);
  out->data[6] = ranges->reply == HYCOL_MIT_REPLY_8 ? reply->temperature_raw : 0u;
  out->data[7] = ranges->reply == HYCOL_MIT_REPLY_8 ? reply->error : 0u;
  return HYCOL_CAN_OK;
}

int32_t hycol_mit_decode_command(const hycol_mit_ranges* ranges, const hycol_can_frame* frame,
                                 hycol_mit_command* out) {
  if (!ranges_ok(ranges) || frame == 0 || out == 0) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len != 8u) return HYCOL_CAN_ERR_LENGTH;
  hycol_mit_special which;
  if (hycol_mit_decode_special(frame, &which) == HYCOL_CAN_OK) return HYCOL_CAN_ERR_RESERVED;
  const uint8_t* d = frame->data;
  hycol_mit_command c;
  c.position = from_code(((uint32_t)d[0] << 8) | d[1], ranges->p_min, ranges->p_max, kMax16);
  c.velocity = from_code(((uint32_t)d[2] << 4) | ((uint32_t)d[3] >> 4), ranges->v_min, ranges->v_max, kMax12);
  c.kp = from_code((((uint32_t)d[3] & 0xFu) << 8) | d[4], 0.0f, ranges->kp_max, kMax12);
  c.kd = from_code(((uint32_t)d[5] << 4) | ((uint32_t)d[6] >> 4), 0.0f, ranges->kd_max, kMax12);
  c.torque = from_code((((uint32_t)d[6] & 0xFu) << 8) | d[7], ranges->t_min, ranges->t_max, kMax12);
  *out = c;
  return HYCOL_CAN_OK;
}
