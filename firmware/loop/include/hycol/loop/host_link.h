/* The gateway's link to the high-level controller: 64-byte CAN FD frames on
 * a bus of its own (docs/can.md, "Host link").
 *
 * All integers little-endian. Joint quantities are int16 counts of a fixed
 * LSB, and the count -32768 (0x8000) means "no value": a command carrying it
 * is invalid, as is a negative gain.
 *
 * Command, controller -> gateway (HYCOL_HOST_COMMAND_BYTES used of 64):
 *   0  first joint index        1  sequence number (any; echoed in states)
 *   2  flags (HYCOL_HOST_ARM, HYCOL_HOST_CLEAR_FAULTS)   3  joint count 1..6
 *   4 + 10 k: joint first+k: q, v, kp, kd, tau_ff (int16 each)
 * State, gateway -> controller:
 *   0  first joint index        1  gateway state (hycol_gw_state)
 *   2  joint count 1..6         3  last command sequence number
 *   4..7 latched faults (HYCOL_GW_FAULT_* bits)
 *   8 + 8 k: joint first+k: q, v, tau measured (int16), age of that state in
 *   10 µs units (uint16, saturating)
 * 12 joints take two frames each way. */
#ifndef HYCOL_LOOP_HOST_LINK_H
#define HYCOL_LOOP_HOST_LINK_H

#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HYCOL_HOST_JOINTS_PER_FRAME 6
#define HYCOL_HOST_ARM 0x01u
#define HYCOL_HOST_CLEAR_FAULTS 0x02u
#define HYCOL_HOST_NO_VALUE (-32768)
/* The state frame: an 8-byte header, then 8 bytes a joint (docs/can.md). */
#define HYCOL_HOST_STATE_HEADER_BYTES 8u
#define HYCOL_HOST_STATE_JOINT_BYTES 8u

/* LSBs: ±6.55 rad, ±65.5 rad/s, 0..655 N·m/rad, 0..6.55 N·m·s/rad, ±32.8 N·m. */
#define HYCOL_HOST_Q_LSB 2e-4f
#define HYCOL_HOST_V_LSB 2e-3f
#define HYCOL_HOST_KP_LSB 2e-2f
#define HYCOL_HOST_KD_LSB 2e-4f
#define HYCOL_HOST_TAU_LSB 1e-3f

typedef struct {
  float q, v, kp, kd, tau; /* joint side: rad, rad/s, N·m/rad, N·m·s/rad, N·m */
} hycol_host_joint_command;

typedef struct {
  uint8_t first, count, sequence, flags;
  hycol_host_joint_command joint[HYCOL_HOST_JOINTS_PER_FRAME];
} hycol_host_command;

typedef struct {
  float q, v, tau;
  uint32_t age_us;
} hycol_host_joint_state;

typedef struct {
  uint8_t first, count, state, sequence;
  uint32_t faults;
  hycol_host_joint_state joint[HYCOL_HOST_JOINTS_PER_FRAME];
} hycol_host_state;

/* HYCOL_CAN_OK, or HYCOL_CAN_ERR_LENGTH (not 64 bytes / not FD),
 * HYCOL_CAN_ERR_RANGE (count 0 or > 6, first + count > joint_count, a value
 * 0x8000, a negative gain). On error *out is untouched. */
int32_t hycol_host_decode_command(const hycol_can_frame* frame, uint8_t joint_count, hycol_host_command* out);
typedef struct {
  uint8_t first, count, sequence, flags;
} hycol_host_command_header;

/* The same checks, then the joints' counts copied as they are, five int16
 * per joint (q, v, kp, kd, τ, in the frame's order), to counts + 5·first
 * (the header into *header). On error nothing is written:
 * for a receiver that converts only the joint it uses next (the gateway,
 * one motor command per tick). */
#define HYCOL_HOST_COUNTS_PER_JOINT 5u
int32_t hycol_host_decode_command_counts(const hycol_can_frame* frame, uint8_t joint_count,
                                         hycol_host_command_header* header, int16_t* counts);
/* One joint's five counts into values (hycol_host_decode_command's).
 * Inline: the gateway converts one joint per motor command. */
static inline hycol_host_joint_command hycol_host_joint_from_counts(const int16_t* c) {
  hycol_host_joint_command j;
  j.q = (float)c[0] * HYCOL_HOST_Q_LSB;
  j.v = (float)c[1] * HYCOL_HOST_V_LSB;
  j.kp = (float)c[2] * HYCOL_HOST_KP_LSB;
  j.kd = (float)c[3] * HYCOL_HOST_KD_LSB;
  j.tau = (float)c[4] * HYCOL_HOST_TAU_LSB;
  return j;
}

/* For the controller side and the tests: values beyond the int16 range are
 * refused (HYCOL_CAN_ERR_RANGE), non-finite ones too (HYCOL_CAN_ERR_NOT_FINITE). */
int32_t hycol_host_encode_command(const hycol_host_command* command, uint32_t id, hycol_can_frame* out);
/* Values are saturated to the int16 range (NaN: 0x8000): a state report
 * never fails. */
void hycol_host_encode_state(const hycol_host_state* state, uint32_t id, hycol_can_frame* out);
/* The same frame written in place, joint by joint, for a sender that has
 * the values elsewhere (the gateway): the header (count capped at 6, the
 * bytes after the last joint cleared), then each joint k < count. */
void hycol_host_state_header(hycol_can_frame* out, uint32_t id, uint8_t first, uint8_t count, uint8_t state,
                             uint8_t sequence, uint32_t faults);
void hycol_host_state_joint(hycol_can_frame* out, uint32_t k, float q, float v, float tau, uint32_t age_us);
/* hycol_host_state_joint in two halves, for a sender that converts each
 * state once when it arrives rather than at every state frame (the
 * gateway): the joint's counts (saturated as above), then written into the
 * frame with its age. The two together are hycol_host_state_joint. */
typedef struct {
  uint32_t q_v;   /* position count | velocity count << 16 */
  uint16_t tau;   /* torque count */
} hycol_host_joint_counts;
/* Saturating count for reports: NaN becomes the "no value" count. A
 * multiplication by the counts per unit, not a division by the LSB: VDIV
 * costs 14 cycles on a Cortex-M4F and this runs for every joint of every
 * state frame. The nearest count is floor(c + 1/2), taken as a truncation
 * of a positive number (c + 32768.5 > 0 inside the range): one add and one
 * conversion, no branch on the sign. Halves round up (-2.5 counts: -2), and
 * the sum's step of 1/256 count makes values within 1/512 of a half round
 * up too: a report, off by at most one count there. */
static inline uint16_t hycol_host_count_saturated(float x, float per_unit) {
  const float c = x * per_unit;
  if (__builtin_expect(__builtin_fabsf(c) < 32767.0f, 1)) return (uint16_t)((int32_t)(c + 32768.5f) - 32768);
  if (x != x) return (uint16_t)HYCOL_HOST_NO_VALUE;
  return c > 0.0f ? 32767u : (uint16_t)-32767;
}

/* Inline: the gateway converts every driver reply. */
static inline hycol_host_joint_counts hycol_host_state_counts(float q, float v, float tau) {
  hycol_host_joint_counts n;
  n.q_v = (uint32_t)hycol_host_count_saturated(q, 1.0f / HYCOL_HOST_Q_LSB) |
          ((uint32_t)hycol_host_count_saturated(v, 1.0f / HYCOL_HOST_V_LSB) << 16);
  n.tau = hycol_host_count_saturated(tau, 1.0f / HYCOL_HOST_TAU_LSB);
  return n;
}
/* Inline: the gateway writes six joints per state frame. Age in 10 µs units,
 * saturated at 0xFFFF. */
static inline void hycol_host_state_joint_counts(hycol_can_frame* out, uint32_t k, hycol_host_joint_counts counts,
                                                 uint32_t age_us) {
  if (k >= HYCOL_HOST_JOINTS_PER_FRAME) return;
  uint8_t* p = out->data + HYCOL_HOST_STATE_HEADER_BYTES + HYCOL_HOST_STATE_JOINT_BYTES * k;
  const uint32_t age = age_us / 10u;
  const uint32_t w[2] = {counts.q_v, (uint32_t)counts.tau | ((age > 0xFFFFu ? 0xFFFFu : age) << 16)};
  for (uint32_t i = 0; i < 2u; ++i) { /* little-endian words: one store each on a little-endian core */
    p[4u * i] = (uint8_t)(w[i] & 0xFFu);
    p[4u * i + 1u] = (uint8_t)((w[i] >> 8) & 0xFFu);
    p[4u * i + 2u] = (uint8_t)((w[i] >> 16) & 0xFFu);
    p[4u * i + 3u] = (uint8_t)(w[i] >> 24);
  }
}
int32_t hycol_host_decode_state(const hycol_can_frame* frame, hycol_host_state* out);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_LOOP_HOST_LINK_H */
