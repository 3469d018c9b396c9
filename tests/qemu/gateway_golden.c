/* Golden run of the whole gateway loop on the fixed-point model, the loop
 * of a board without an FPU (HYCOL_GW_FIXED_POINT; the cortex-m3 preset):
 * a scripted world of drives and controller around hycol_gw_tick for TICKS
 * ticks, the CRC-32 of every frame the gateway sends (bus, id, flags, len,
 * data) and of its state after each tick.
 *
 * One source, two builds (tests/qemu/CMakeLists.txt), per robot with a
 * gateway configuration (HYCOL_GOLDEN_ROBOT, HYCOL_GOLDEN_HEADER):
 *   host   hycol-fw-gateway-golden-<robot> OUT.h: writes the expected CRC
 *          (boards/qemu-mps2/check.sh puts it beside the model's golden
 *          vectors);
 *   target hycol-gateway-golden-<robot>.elf under QEMU (mps2-an385): runs
 *          the same world, compares (HYCOL_GOLDEN_EXPECTED_HEADER), prints
 *          the instructions per tick, exits 1 on a mismatch.
 * The world is integer-timed and uses no libm: the fixed-point model is
 * exact integer arithmetic, the loop's and codecs' float operations are
 * IEEE-754 single precision on both (soft-float on the M3), so the frames
 * are the same bytes. The legs sweep from 0 to a pose that brings pairs
 * within d0 (the bundled robot's left legs crossed, Solo-12's front left
 * upper leg into the body) and back, so the model and τ_safety are in the
 * frames: the run fails if no tick has an active pair. */
#include <stdio.h>
#include <string.h>

#include "hycol/crc32.h"
#include "hycol/loop/gateway.h"
#include HYCOL_GOLDEN_HEADER

#if !defined(HYCOL_GW_FIXED_POINT) || !HYCOL_GW_FIXED_POINT
#error "gateway_golden.c checks the fixed-point loop (HYCOL_GW_FIXED_POINT=1)"
#endif
#if defined(__arm__)
#include "qemu_mps2/board.h"
#if defined(HYCOL_GOLDEN_EXPECTED_HEADER)
#include HYCOL_GOLDEN_EXPECTED_HEADER
#endif
#endif

#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)
#define STR_(x) #x
#define STR(x) STR_(x)
#define CONFIG CAT3(hycol_, HYCOL_GOLDEN_ROBOT, _gateway)
#define MODEL CAT3(hycol_, HYCOL_GOLDEN_ROBOT, _q)

#define TICKS 3000u
#define SWEEP_TICKS 1500u /* 0 -> pose -> 0 over 2 · SWEEP_TICKS */
#define QUEUE 16u
#define SENT_MAX 8u

typedef struct {
  hycol_can_frame frame[QUEUE];
  uint32_t head, count;
} queue;

typedef struct {
  uint64_t now;
  queue rx[HYCOL_GW_MAX_BUSES];
  hycol_can_frame sent[HYCOL_GW_MAX_BUSES][SENT_MAX];
  uint32_t sent_count[HYCOL_GW_MAX_BUSES];
  uint32_t overflow;
} golden_world;

static golden_world world;
static hycol_gateway gw;

static void push(uint8_t bus, const hycol_can_frame* f) {
  queue* q = &world.rx[bus];
  if (q->count == QUEUE) {
    ++world.overflow;
    return;
  }
  q->frame[(q->head + q->count) % QUEUE] = *f;
  ++q->count;
}

static int32_t board_send(void* context, uint8_t bus, const hycol_can_frame* frame) {
  (void)context;
  if (world.sent_count[bus] == SENT_MAX) return HYCOL_BOARD_BUSY;
  world.sent[bus][world.sent_count[bus]++] = *frame;
  return 0;
}
static int32_t board_receive(void* context, uint8_t bus, hycol_can_frame* frame) {
  (void)context;
  queue* q = &world.rx[bus];
  if (q->count == 0u) return 0;
  *frame = q->frame[q->head];
  q->head = (q->head + 1u) % QUEUE;
  --q->count;
  return 1;
}
static uint64_t board_now(void* context) {
  (void)context;
  return world.now;
}
static void board_kick(void* context) { (void)context; }
static void board_led(void* context, bool on) {
  (void)context;
  (void)on;
}
static const hycol_board board = {&world, board_send, board_receive, board_now, board_kick, board_led};

/* The pose the legs sweep to (HYCOL_GOLDEN_POSE, per robot from
 * tests/qemu/CMakeLists.txt): one that brings pairs within d0. */
static const float kPose[HYCOL_MAX_JOINTS] = {HYCOL_GOLDEN_POSE};
static float pose(uint32_t joint) { return joint < HYCOL_MAX_JOINTS ? kPose[joint] : 0.0f; }

static float joint_q(uint32_t joint, uint32_t tick) {
  const uint32_t phase = tick % (2u * SWEEP_TICKS);
  const uint32_t up = phase < SWEEP_TICKS ? phase : 2u * SWEEP_TICKS - phase;
  return pose(joint) * ((float)up / (float)SWEEP_TICKS);
}

static int32_t motor_of(uint8_t bus, uint32_t id) {
  for (uint32_t m = 0; m < CONFIG.motor_count; ++m)
    if (CONFIG.motors[m].bus == bus && CONFIG.motors[m].id == id) return (int32_t)m;
  return -1;
}

static bool reply_of(uint32_t m, uint32_t tick, hycol_can_frame* f) {
  const hycol_gw_motor* mo = &CONFIG.motors[m];
  const float theta = mo->direction * (joint_q(mo->joint, tick) - mo->zero_offset) * mo->gear_ratio;
  if (mo->protocol == HYCOL_GW_MIT) {
    hycol_mit_reply r;
    memset(&r, 0, sizeof r);
    r.motor_id = mo->id;
    r.position = theta;
    return hycol_mit_encode_reply(&mo->mit, &r, f) == HYCOL_CAN_OK;
  }
  hycol_moteus_reply r;
  memset(&r, 0, sizeof r);
  r.mode = HYCOL_MOTEUS_MODE_POSITION;
  r.position = theta * 0.15915494f;
  r.voltage = 24.0f;
  r.temperature = 30.0f;
  const hycol_moteus_address addr = {mo->id, CONFIG.moteus_source, 0u};
  return hycol_moteus_encode_reply(&addr, &r, f) == HYCOL_CAN_OK;
}

/* The drives answer every command of the last tick. */
static void drives_answer(uint32_t tick) {
  for (uint8_t bus = 0; bus < CONFIG.bus_count; ++bus) {
    if (bus == CONFIG.host_bus) continue;
    for (uint32_t k = 0; k < world.sent_count[bus]; ++k) {
      const hycol_can_frame* f = &world.sent[bus][k];
      const uint32_t id = (f->flags & HYCOL_CAN_FD) != 0u ? (f->id & 0x7Fu) : f->id;
      const int32_t m = motor_of(bus, id);
      hycol_can_frame r;
      if (m >= 0 && reply_of((uint32_t)m, tick, &r)) push(bus, &r);
    }
  }
}

/* The controller: every state period its command frames, one a tick, asking
 * to arm, holding the joints where they are (kp 2, kd 0.05, τ_ff 0.1). */
static void controller(uint32_t tick) {
  const uint32_t period = CONFIG.state_period_us / CONFIG.tick_us;
  const uint32_t first = (tick % period) * HYCOL_HOST_JOINTS_PER_FRAME;
  if (first >= CONFIG.motor_count) return;
  hycol_host_command cmd;
  memset(&cmd, 0, sizeof cmd);
  cmd.first = (uint8_t)first;
  const uint32_t left = CONFIG.motor_count - first;
  cmd.count = (uint8_t)(left < HYCOL_HOST_JOINTS_PER_FRAME ? left : HYCOL_HOST_JOINTS_PER_FRAME);
  cmd.flags = HYCOL_HOST_ARM;
  for (uint32_t k = 0; k < cmd.count; ++k) {
    cmd.joint[k].q = joint_q(first + k, tick);
    cmd.joint[k].kp = 2.0f;
    cmd.joint[k].kd = 0.05f;
    cmd.joint[k].tau = 0.1f;
  }
  hycol_can_frame f;
  if (hycol_host_encode_command(&cmd, CONFIG.host_command_id, &f) == HYCOL_CAN_OK) push(CONFIG.host_bus, &f);
}

#if !defined(__arm__)
/* On the host: what the fixed-point loop computed against the float model
 * at the same extrapolated state. Distances within 1e-4 (m or rad) and the
 * same active pairs in every evaluated tick; the safety torques within the
 * fixed/float bound of tests/host/test_fw_fixed_model.cpp (0.1 % of the
 * limit + 0.1 %) wherever the geometry is well conditioned: not when two
 * active capsules' axes cross (d within 1 mm of -(r_a + r_b)), where the
 * normal is undefined and each model picks its own. A conversion error in
 * the loop would show in every tick. */
#define FLOAT_MODEL CAT3(hycol_, HYCOL_GOLDEN_ROBOT, _f32)
static hycol_data_f32 reference;

typedef struct {
  uint32_t ticks, torque_ticks, mismatches;
  float worst_distance, worst_torque;
} float_check;

static float absf(float x) { return x < 0.0f ? -x : x; }

static bool axes_cross(const hycol_data_f32* d) {
  for (uint32_t k = 0; k < d->active_count; ++k) {
    const uint32_t p = d->active[k];
    if (p >= FLOAT_MODEL.capsule_pair_count) continue;
    const hycol_capsule_pair* cp = &FLOAT_MODEL.capsule_pairs[p];
    const float radii = FLOAT_MODEL.capsules[cp->capsule_a].radius + FLOAT_MODEL.capsules[cp->capsule_b].radius;
    if (d->distance[p] <= -radii + 1e-3f) return true;
  }
  return false;
}

static void check_against_float(float_check* c) {
  if (!gw.model_evaluated) return;
  ++c->ticks;
  if (hycol_evaluate_f32(&FLOAT_MODEL, &reference, gw.q_hat, gw.v_hat) != HYCOL_OK) {
    ++c->mismatches;
    return;
  }
  bool differs = reference.active_count != gw.data.active_count ||
                 memcmp(reference.active, gw.data.active, reference.active_count) != 0;
  const uint32_t pairs = (uint32_t)FLOAT_MODEL.capsule_pair_count + FLOAT_MODEL.joint_space_pair_count;
  for (uint32_t k = 0; k < pairs; ++k) {
    const float e = absf(gw.data.distance[k] - reference.distance[k]);
    if (e > c->worst_distance) c->worst_distance = e;
    differs = differs || e > 1e-4f;
  }
  if (!differs && !axes_cross(&reference)) {
    ++c->torque_ticks;
    for (uint32_t j = 0; j < FLOAT_MODEL.joint_count; ++j) {
      const float e = absf(gw.tau_safety[j] - reference.tau[j]);
      if (e > c->worst_torque) c->worst_torque = e;
      differs = differs || e > 1e-3f * FLOAT_MODEL.torque_limit[j] + 1e-3f * absf(reference.tau[j]);
    }
  }
  c->mismatches += differs;
}
#endif

static uint32_t crc_frames(uint32_t crc) {
  for (uint8_t bus = 0; bus < CONFIG.bus_count; ++bus)
    for (uint32_t k = 0; k < world.sent_count[bus]; ++k) {
      const hycol_can_frame* f = &world.sent[bus][k];
      const uint8_t header[7] = {bus,
                                 (uint8_t)f->id,
                                 (uint8_t)(f->id >> 8),
                                 (uint8_t)(f->id >> 16),
                                 (uint8_t)(f->id >> 24),
                                 f->flags,
                                 f->len};
      crc = hycol_crc32_update(crc, header, sizeof header);
      crc = hycol_crc32_update(crc, f->data, f->len <= HYCOL_CAN_MAX_LEN ? f->len : HYCOL_CAN_MAX_LEN);
    }
  return crc;
}

int main(int argc, char** argv) {
#if defined(__arm__)
  board_icount_init();
#endif
  if (hycol_gw_init(&gw, &CONFIG, &MODEL) != 0) {
    printf("GATEWAY-GOLDEN %s FAIL: the configuration is refused\n", STR(HYCOL_GOLDEN_ROBOT));
    return 1;
  }
  uint32_t crc = 0, frames = 0, active_ticks = 0, armed_ticks = 0;
#if !defined(__arm__)
  float_check against_float = {0u, 0u, 0u, 0.0f, 0.0f};
#endif
#if defined(__arm__)
  uint64_t instructions = 0;
  uint32_t instructions_max = 0;
#endif
  for (uint32_t tick = 0; tick < TICKS; ++tick) {
    world.now = (uint64_t)tick * CONFIG.tick_us;
    controller(tick);
    for (uint32_t bus = 0; bus < HYCOL_GW_MAX_BUSES; ++bus) world.sent_count[bus] = 0u;
#if defined(__arm__)
    const uint64_t t0 = board_icount();
#endif
    hycol_gw_tick(&gw, &board);
#if defined(__arm__)
    const uint32_t spent = (uint32_t)(board_icount() - t0);
    instructions += spent;
    if (spent > instructions_max) instructions_max = spent;
#endif
#if !defined(__arm__)
    check_against_float(&against_float);
#endif
    crc = crc_frames(crc);
    const uint8_t state[2] = {(uint8_t)gw.state, (uint8_t)(gw.model_evaluated ? gw.data.active_count : 0xFFu)};
    crc = hycol_crc32_update(crc, state, sizeof state);
    for (uint32_t bus = 0; bus < CONFIG.bus_count; ++bus) frames += world.sent_count[bus];
    active_ticks += gw.model_evaluated && gw.data.active_count > 0u;
    armed_ticks += gw.state == HYCOL_GW_ARMED;
    drives_answer(tick);
  }
  const bool exercised = active_ticks > 0u && armed_ticks > TICKS / 2u && world.overflow == 0u && gw.latched == 0u;
  printf("GATEWAY-GOLDEN %s ticks=%u frames=%u armed=%u active=%u latched=0x%03x crc=0x%08x\n", STR(HYCOL_GOLDEN_ROBOT),
         (unsigned)TICKS, (unsigned)frames, (unsigned)armed_ticks, (unsigned)active_ticks, (unsigned)gw.latched,
         (unsigned)crc);
  if (!exercised) {
    printf("GATEWAY-GOLDEN %s FAIL: the world did not exercise the loop (armed in more than half the ticks, a pair "
           "active, no overflow, no fault)\n",
           STR(HYCOL_GOLDEN_ROBOT));
    return 1;
  }
#if defined(__arm__)
  printf("SUMMARY gateway-q %s instructions per tick mean=%u max=%u (the whole loop on the fixed-point model, soft float)\n",
         STR(HYCOL_GOLDEN_ROBOT), (unsigned)(instructions / TICKS), (unsigned)instructions_max);
#if defined(HYCOL_GATEWAY_GOLDEN_CRC)
  const bool same = crc == HYCOL_GATEWAY_GOLDEN_CRC;
  printf("GATEWAY-GOLDEN %s %s: crc 0x%08x, the host's 0x%08x\n", STR(HYCOL_GOLDEN_ROBOT), same ? "PASS" : "FAIL",
         (unsigned)crc, (unsigned)HYCOL_GATEWAY_GOLDEN_CRC);
  (void)argc;
  (void)argv;
  return same ? 0 : 1;
#else
  printf("GATEWAY-GOLDEN %s FAIL: no expected CRC (run boards/qemu-mps2/check.sh)\n", STR(HYCOL_GOLDEN_ROBOT));
  return 1;
#endif
#else
  printf("GATEWAY-GOLDEN %s against the float model: %u evaluated ticks (torques compared in %u), %u differ; largest "
         "differences %.2e m or rad, %.2e N.m\n",
         STR(HYCOL_GOLDEN_ROBOT), (unsigned)against_float.ticks, (unsigned)against_float.torque_ticks,
         (unsigned)against_float.mismatches, (double)against_float.worst_distance, (double)against_float.worst_torque);
  if (against_float.mismatches != 0u || against_float.torque_ticks < against_float.ticks / 2u) {
    printf("GATEWAY-GOLDEN %s FAIL: the fixed-point loop strays from the float model\n", STR(HYCOL_GOLDEN_ROBOT));
    return 1;
  }
  if (argc != 2) {
    fprintf(stderr, "usage: %s OUT.h\n", argv[0]);
    return 2;
  }
  FILE* out = fopen(argv[1], "w");
  if (out == NULL) {
    fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[1]);
    return 1;
  }
  fprintf(out, "/* Written by hycol-fw-gateway-golden-%s (tests/qemu/gateway_golden.c): the host's run. */\n",
          STR(HYCOL_GOLDEN_ROBOT));
  fprintf(out, "#define HYCOL_GATEWAY_GOLDEN_CRC 0x%08xu\n", (unsigned)crc);
  return fclose(out) == 0 ? 0 : 1;
#endif
}
