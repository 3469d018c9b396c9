#include "hycol/loop/host_link.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "bytes.h"
#include "finite.h"

#define COMMAND_HEADER 4u
#define COMMAND_STRIDE 10u
#define STATE_HEADER HYCOL_HOST_STATE_HEADER_BYTES
#define STATE_STRIDE HYCOL_HOST_STATE_JOINT_BYTES

/* Nearest count, refused outside the int16 range (and its reserved minimum). */
static int32_t to_count(float x, float lsb, int16_t* out) {
  if (!is_finite(x)) return HYCOL_CAN_ERR_NOT_FINITE;
  const float c = x / lsb;
  if (!(c > -32767.5f && c < 32767.5f)) return HYCOL_CAN_ERR_RANGE;
  *out = (int16_t)(c < 0.0f ? c - 0.5f : c + 0.5f);
  return HYCOL_CAN_OK;
}

/* Checks the frame and every count before anything is written: 0x8000
 * ("no value") in a position, velocity or torque, a negative gain (0x8000
 * included). */
static int32_t check_command(const hycol_can_frame* frame, uint8_t joint_count) {
  if (frame->len != HYCOL_CAN_MAX_LEN || (frame->flags & HYCOL_CAN_FD) == 0u) return HYCOL_CAN_ERR_LENGTH;
  const uint8_t* d = frame->data;
  const uint8_t first = d[0], count = d[3];
  if (count == 0u || count > HYCOL_HOST_JOINTS_PER_FRAME || (uint32_t)first + count > joint_count)
    return HYCOL_CAN_ERR_RANGE;
  for (uint32_t k = 0; k < count; ++k) {
    const uint8_t* c = d + COMMAND_HEADER + COMMAND_STRIDE * k;
    if (get_i16(c) == HYCOL_HOST_NO_VALUE || get_i16(c + 2) == HYCOL_HOST_NO_VALUE || get_i16(c + 4) < 0 ||
        get_i16(c + 6) < 0 || get_i16(c + 8) == HYCOL_HOST_NO_VALUE)
      return HYCOL_CAN_ERR_RANGE;
  }
  return HYCOL_CAN_OK;
}

/* The counts of a checked frame into joint commands. */
static void put_joints(const uint8_t* d, uint32_t count, hycol_host_joint_command* out) {
  for (uint32_t k = 0; k < count; ++k) {
    const uint8_t* c = d + COMMAND_HEADER + COMMAND_STRIDE * k;
    int16_t n[HYCOL_HOST_COUNTS_PER_JOINT];
    for (uint32_t v = 0; v < HYCOL_HOST_COUNTS_PER_JOINT; ++v) n[v] = get_i16(c + 2u * v);
    out[k] = hycol_host_joint_from_counts(n);
  }
}

static void put_header(const uint8_t* d, hycol_host_command_header* h) {
  h->first = d[0];
  h->count = d[3];
  h->sequence = d[1];
  h->flags = d[2];
}

int32_t hycol_host_decode_command(const hycol_can_frame* frame, uint8_t joint_count, hycol_host_command* out) {
  if (frame == NULL || out == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  const int32_t rc = check_command(frame, joint_count);
  if (rc != HYCOL_CAN_OK) return rc;
  hycol_host_command_header h;
  put_header(frame->data, &h);
  out->first = h.first;
  out->count = h.count;
  out->sequence = h.sequence;
  out->flags = h.flags;
  put_joints(frame->data, h.count, out->joint);
  for (uint32_t k = h.count; k < HYCOL_HOST_JOINTS_PER_FRAME; ++k) {
    hycol_host_joint_command* j = &out->joint[k];
    j->q = j->v = j->kp = j->kd = j->tau = 0.0f;
  }
  return HYCOL_CAN_OK;
}

int32_t hycol_host_decode_command_counts(const hycol_can_frame* frame, uint8_t joint_count,
                                         hycol_host_command_header* header, int16_t* counts) {
  if (frame == NULL || header == NULL || counts == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  const int32_t rc = check_command(frame, joint_count);
  if (rc != HYCOL_CAN_OK) return rc;
  put_header(frame->data, header);
  int16_t* to = counts + HYCOL_HOST_COUNTS_PER_JOINT * header->first;
  const uint32_t n = HYCOL_HOST_COUNTS_PER_JOINT * header->count;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  memcpy(to, frame->data + COMMAND_HEADER, 2u * n); /* the joints are back to back, in the core's byte order */
#else
  for (uint32_t i = 0; i < n; ++i) to[i] = get_i16(frame->data + COMMAND_HEADER + 2u * i);
#endif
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

void hycol_host_state_header(hycol_can_frame* out, uint32_t id, uint8_t first, uint8_t count, uint8_t state,
                             uint8_t sequence, uint32_t faults) {
  if (count > HYCOL_HOST_JOINTS_PER_FRAME) count = HYCOL_HOST_JOINTS_PER_FRAME;
  out->id = id;
  out->len = HYCOL_CAN_MAX_LEN;
  out->flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (id > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  out->reserved[0] = out->reserved[1] = 0u;
  out->data[0] = first;
  out->data[1] = state;
  out->data[2] = count;
  out->data[3] = sequence;
  put_u32(out->data + 4, faults);
  /* The joints' bytes are each written by hycol_host_state_joint; only the
   * unused rest is cleared. */
  const uint32_t used = STATE_HEADER + STATE_STRIDE * (uint32_t)count;
  memset(out->data + used, 0, HYCOL_CAN_MAX_LEN - used);
}

void hycol_host_state_joint(hycol_can_frame* out, uint32_t k, float q, float v, float tau, uint32_t age_us) {
  hycol_host_state_joint_counts(out, k, hycol_host_state_counts(q, v, tau), age_us);
}

void hycol_host_encode_state(const hycol_host_state* state, uint32_t id, hycol_can_frame* out) {
  const uint8_t count = state->count > HYCOL_HOST_JOINTS_PER_FRAME ? HYCOL_HOST_JOINTS_PER_FRAME : state->count;
  hycol_host_state_header(out, id, state->first, count, state->state, state->sequence, state->faults);
  for (uint32_t k = 0; k < count; ++k) {
    const hycol_host_joint_state* j = &state->joint[k];
    hycol_host_state_joint(out, k, j->q, j->v, j->tau, j->age_us);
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
