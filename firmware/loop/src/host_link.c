#include "hycol/loop/host_link.h"

#include <stddef.h>
#include <string.h>

#include "finite.h"

#define COMMAND_HEADER 4u
#define COMMAND_STRIDE 10u
#define STATE_HEADER 8u
#define STATE_STRIDE 8u

static int16_t get_i16(const uint8_t* p) { return (int16_t)(uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8)); }

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t* p, uint32_t v) {
  for (uint32_t k = 0; k < 4u; ++k) p[k] = (uint8_t)((v >> (8u * k)) & 0xFFu);
}

static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}


/* Nearest count, refused outside the int16 range (and its reserved minimum). */
static int32_t to_count(float x, float lsb, int16_t* out) {
  if (!is_finite(x)) return HYCOL_CAN_ERR_NOT_FINITE;
  const float c = x / lsb;
  if (!(c > -32767.5f && c < 32767.5f)) return HYCOL_CAN_ERR_RANGE;
  *out = (int16_t)(c < 0.0f ? c - 0.5f : c + 0.5f);
  return HYCOL_CAN_OK;
}

/* Saturating count for reports: NaN becomes the "no value" count. A
 * multiplication by the counts per unit, not a division by the LSB: VDIV
 * costs 14 cycles on a Cortex-M4F and this runs for every joint of every
 * state frame. */
static int16_t to_count_saturated(float x, float per_unit) {
  if (x != x) return (int16_t)HYCOL_HOST_NO_VALUE;
  const float c = x * per_unit;
  if (c >= 32767.0f) return 32767;
  if (c <= -32767.0f) return -32767;
  return (int16_t)(c < 0.0f ? c - 0.5f : c + 0.5f);
}

int32_t hycol_host_decode_command(const hycol_can_frame* frame, uint8_t joint_count, hycol_host_command* out) {
  if (frame == NULL || out == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len != HYCOL_CAN_MAX_LEN || (frame->flags & HYCOL_CAN_FD) == 0u) return HYCOL_CAN_ERR_LENGTH;
  const uint8_t* d = frame->data;
  const uint8_t first = d[0], count = d[3];
  if (count == 0u || count > HYCOL_HOST_JOINTS_PER_FRAME || (uint32_t)first + count > joint_count)
    return HYCOL_CAN_ERR_RANGE;
  hycol_host_command c;
  c.first = first;
  c.count = count;
  c.sequence = d[1];
  c.flags = d[2];
  static const float kLsb[5] = {HYCOL_HOST_Q_LSB, HYCOL_HOST_V_LSB, HYCOL_HOST_KP_LSB, HYCOL_HOST_KD_LSB,
                                HYCOL_HOST_TAU_LSB};
  for (uint32_t k = 0; k < HYCOL_HOST_JOINTS_PER_FRAME; ++k) {
    float value[5] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    if (k < count) {
      for (uint32_t f = 0; f < 5u; ++f) {
        const int16_t n = get_i16(d + COMMAND_HEADER + COMMAND_STRIDE * k + 2u * f);
        if (n == HYCOL_HOST_NO_VALUE) return HYCOL_CAN_ERR_RANGE;
        value[f] = (float)n * kLsb[f];
      }
      if (value[2] < 0.0f || value[3] < 0.0f) return HYCOL_CAN_ERR_RANGE;
    }
    c.joint[k].q = value[0];
    c.joint[k].v = value[1];
    c.joint[k].kp = value[2];
    c.joint[k].kd = value[3];
    c.joint[k].tau = value[4];
  }
  *out = c;
  return HYCOL_CAN_OK;
}

int32_t hycol_host_encode_command(const hycol_host_command* command, uint32_t id, hycol_can_frame* out) {
  if (command == NULL || out == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  if (command->count == 0u || command->count > HYCOL_HOST_JOINTS_PER_FRAME) return HYCOL_CAN_ERR_RANGE;
  hycol_can_frame f;
  memset(&f, 0, sizeof f);
  f.id = id;
  f.len = HYCOL_CAN_MAX_LEN;
  f.flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (id > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  f.data[0] = command->first;
  f.data[1] = command->sequence;
  f.data[2] = command->flags;
  f.data[3] = command->count;
  for (uint32_t k = 0; k < command->count; ++k) {
    const hycol_host_joint_command* j = &command->joint[k];
    const float value[5] = {j->q, j->v, j->kp, j->kd, j->tau};
    static const float kLsb[5] = {HYCOL_HOST_Q_LSB, HYCOL_HOST_V_LSB, HYCOL_HOST_KP_LSB, HYCOL_HOST_KD_LSB,
                                  HYCOL_HOST_TAU_LSB};
    for (uint32_t v = 0; v < 5u; ++v) {
      int16_t n = 0;
      const int32_t r = to_count(value[v], kLsb[v], &n);
      if (r != HYCOL_CAN_OK) return r;
      put_u16(f.data + COMMAND_HEADER + COMMAND_STRIDE * k + 2u * v, (uint16_t)n);
    }
  }
  *out = f;
  return HYCOL_CAN_OK;
}

void hycol_host_encode_state(const hycol_host_state* state, uint32_t id, hycol_can_frame* out) {
  memset(out, 0, sizeof *out);
  out->id = id;
  out->len = HYCOL_CAN_MAX_LEN;
  out->flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (id > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  const uint8_t count = state->count > HYCOL_HOST_JOINTS_PER_FRAME ? HYCOL_HOST_JOINTS_PER_FRAME : state->count;
  out->data[0] = state->first;
  out->data[1] = state->state;
  out->data[2] = count;
  out->data[3] = state->sequence;
  put_u32(out->data + 4, state->faults);
  for (uint32_t k = 0; k < count; ++k) {
    uint8_t* p = out->data + STATE_HEADER + STATE_STRIDE * k;
    const hycol_host_joint_state* j = &state->joint[k];
    put_u16(p, (uint16_t)to_count_saturated(j->q, 1.0f / HYCOL_HOST_Q_LSB));
    put_u16(p + 2, (uint16_t)to_count_saturated(j->v, 1.0f / HYCOL_HOST_V_LSB));
    put_u16(p + 4, (uint16_t)to_count_saturated(j->tau, 1.0f / HYCOL_HOST_TAU_LSB));
    const uint32_t age = j->age_us / 10u;
    put_u16(p + 6, (uint16_t)(age > 0xFFFFu ? 0xFFFFu : age));
  }
}

int32_t hycol_host_decode_state(const hycol_can_frame* frame, hycol_host_state* out) {
  if (frame == NULL || out == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  if (frame->len != HYCOL_CAN_MAX_LEN || (frame->flags & HYCOL_CAN_FD) == 0u) return HYCOL_CAN_ERR_LENGTH;
  const uint8_t* d = frame->data;
  if (d[2] == 0u || d[2] > HYCOL_HOST_JOINTS_PER_FRAME) return HYCOL_CAN_ERR_RANGE;
  hycol_host_state s;
  memset(&s, 0, sizeof s);
  s.first = d[0];
  s.state = d[1];
  s.count = d[2];
  s.sequence = d[3];
  s.faults = get_u32(d + 4);
  for (uint32_t k = 0; k < s.count; ++k) {
    const uint8_t* p = d + STATE_HEADER + STATE_STRIDE * k;
    const int16_t q = get_i16(p), v = get_i16(p + 2), t = get_i16(p + 4);
    const float nan = __builtin_nanf("");
    s.joint[k].q = q == HYCOL_HOST_NO_VALUE ? nan : (float)q * HYCOL_HOST_Q_LSB;
    s.joint[k].v = v == HYCOL_HOST_NO_VALUE ? nan : (float)v * HYCOL_HOST_V_LSB;
    s.joint[k].tau = t == HYCOL_HOST_NO_VALUE ? nan : (float)t * HYCOL_HOST_TAU_LSB;
    s.joint[k].age_us = 10u * (uint32_t)(uint16_t)((uint16_t)p[6] | (uint16_t)((uint16_t)p[7] << 8));
  }
  *out = s;
  return HYCOL_CAN_OK;
}
