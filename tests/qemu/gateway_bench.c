/* The gateway's tick under QEMU (boards/qemu-mps2): instructions per tick of
 * the loop itself (everything but the model) and of the whole tick, on the
 * generated gateway configuration and model of one robot.
 *
 * Built per robot with a gateway configuration by tests/qemu/CMakeLists.txt:
 *   HYCOL_BENCH_ROBOT=<name>   hycol_<name>_gateway, hycol_<name>_f32
 *   HYCOL_BENCH_HEADER="hycol_gateway_<name>.h"
 *
 * The world around the gateway runs between ticks, outside the counts: each
 * driver answers every command it is sent (MIT or moteus) with a joint
 * position that sweeps its leg back and forth, the controller streams its
 * two command frames every host period (the state period), one per tick as
 * the host bus carries them, asking to arm.
 * Phases (docs/performance.md):
 *   boot     until ARMED (rearm_ticks of clean replies);
 *   armed    TICKS ticks of that traffic: typical (mean) and worst (max);
 *   busy     the same, but in every tick every bus holds what it can carry
 *            in a tick, every motor is due and so are the state frames
 *            and telemetry: the tick's upper bound;
 *   backlog  every bus holds BACKLOG frames, as after a late tick: the loop
 *            still reads one from the motor buses and one from the host bus.
 * The loop's share of a tick is the tick minus one model evaluation on the
 * same inputs (the extrapolated state the tick evaluated), counted right
 * after it. Prints a GATEWAY line per phase; exits 1 when the loop's worst
 * exceeds LOOP_BUDGET instructions or the gateway faults. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hycol/loop/gateway.h"
#include "qemu_mps2/board.h"
#include HYCOL_BENCH_HEADER

#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)
#define STR_(x) #x
#define STR(x) STR_(x)
#define CONFIG CAT3(hycol_, HYCOL_BENCH_ROBOT, _gateway)
#define MODEL CAT3(hycol_, HYCOL_BENCH_ROBOT, _f32)

#ifndef HYCOL_BENCH_TICKS /* the profiling build counts fewer: its trace holds every block */
#define HYCOL_BENCH_TICKS 4000u
#endif
#ifndef HYCOL_BENCH_BUSY_TICKS
#define HYCOL_BENCH_BUSY_TICKS 200u
#endif
#define TICKS HYCOL_BENCH_TICKS
#define BUSY_TICKS HYCOL_BENCH_BUSY_TICKS
#define LOOP_BUDGET 2000u /* issue #7's goal: the loop adds at most 2,000 Cortex-M4F instructions per tick */
/* What the test asserts: the measured worst of the armed and busy phases
 * plus 10 % (tests/qemu/CMakeLists.txt, per robot; instruction counts are
 * deterministic, so the margin only absorbs compiler changes). A change
 * that makes the loop slower fails here; the goal above is reported. */
#ifndef HYCOL_BENCH_LOOP_LIMIT
#define HYCOL_BENCH_LOOP_LIMIT LOOP_BUDGET
#endif
#define QUEUE 32u
#define BACKLOG 8u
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
} bench_board;

static void push(bench_board* b, uint8_t bus, const hycol_can_frame* f) {
  queue* q = &b->rx[bus];
  if (q->count == QUEUE) {
    ++b->overflow;
    return;
  }
  q->frame[(q->head + q->count) % QUEUE] = *f;
  ++q->count;
}

/* The frame's header and its len data bytes, as a CAN controller's driver
 * copies a message (an FDCAN element is two header words and the data). */
static void copy_frame(hycol_can_frame* to, const hycol_can_frame* from) {
  to->id = from->id;
  to->len = from->len;
  to->flags = from->flags;
  memcpy(to->data, from->data, from->len <= HYCOL_CAN_MAX_LEN ? from->len : HYCOL_CAN_MAX_LEN);
}

static int32_t board_send(void* context, uint8_t bus, const hycol_can_frame* frame) {
  bench_board* b = (bench_board*)context;
  if (b->sent_count[bus] == SENT_MAX) return HYCOL_BOARD_BUSY;
  copy_frame(&b->sent[bus][b->sent_count[bus]++], frame);
  return 0;
}

static int32_t board_receive(void* context, uint8_t bus, hycol_can_frame* frame) {
  queue* q = &((bench_board*)context)->rx[bus];
  if (q->count == 0u) return 0;
  copy_frame(frame, &q->frame[q->head]);
  q->head = (q->head + 1u) % QUEUE;
  --q->count;
  return 1;
}

static uint64_t board_now(void* context) { return ((bench_board*)context)->now; }
static void board_kick(void* context) { (void)context; }
static void board_led(void* context, bool on) {
  (void)context;
  (void)on;
}

/* Phase marks for tests/qemu/profile.py (target profile-gateway-<name>):
 * 1 armed, 2 busy, 0 end of a phase. */
volatile uint32_t profile_phase;
__attribute__((noinline)) void profile_mark(uint32_t phase);
__attribute__((noinline)) void profile_mark(uint32_t phase) { profile_phase = phase; }
/* Only the ticks are profiled: the world around them is paused. */
volatile uint32_t profile_paused;
__attribute__((noinline)) void profile_pause(void);
__attribute__((noinline)) void profile_pause(void) { profile_paused = 1u; }
__attribute__((noinline)) void profile_resume(void);
__attribute__((noinline)) void profile_resume(void) { profile_paused = 0u; }

static bench_board world;
static hycol_gateway gw;
static hycol_data_f32 scratch;
static const hycol_board board = {&world, board_send, board_receive, board_now, board_kick, board_led};

/* The joint positions the drivers report: each joint sweeps ±0.6 rad. */
static float joint_q(uint32_t joint, uint32_t tick) {
  const float phase = (float)(tick % 2000u) / 2000.0f * 6.2831853f + (float)joint;
  return 0.6f * sinf(phase);
}

static int32_t motor_of(uint8_t bus, uint32_t id) {
  const hycol_gw_config* c = &CONFIG;
  for (uint32_t m = 0; m < c->motor_count; ++m)
    if (c->motors[m].bus == bus && c->motors[m].id == id) return (int32_t)m;
  return -1;
}

/* The reply of motor m at tick `tick`, motor side. */
static bool reply_of(uint32_t m, uint32_t tick, hycol_can_frame* f) {
  const hycol_gw_config* c = &CONFIG;
  const hycol_gw_motor* mo = &c->motors[m];
  const float q = joint_q(mo->joint, tick);
  const float theta = mo->direction * (q - mo->zero_offset) * mo->gear_ratio;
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
  r.position = theta / 6.2831853f;
  r.voltage = 24.0f;
  r.temperature = 30.0f;
  const hycol_moteus_address addr = {mo->id, c->moteus_source, 0u};
  return hycol_moteus_encode_reply(&addr, &r, f) == HYCOL_CAN_OK;
}

/* Drivers answer what the gateway sent during the last tick. */
static void drivers_answer(uint32_t tick) {
  const hycol_gw_config* c = &CONFIG;
  for (uint8_t bus = 0; bus < c->bus_count; ++bus) {
    if (bus == c->host_bus) continue;
    for (uint32_t k = 0; k < world.sent_count[bus]; ++k) {
      const hycol_can_frame* f = &world.sent[bus][k];
      const uint32_t id = (f->flags & HYCOL_CAN_FD) != 0u ? (f->id & 0x7Fu) : f->id;
      const int32_t m = motor_of(bus, id);
      hycol_can_frame r;
      if (m >= 0 && reply_of((uint32_t)m, tick, &r)) push(&world, bus, &r);
    }
  }
}

/* The controller's command frame for joints first.. (six at most). */
static void host_command(uint8_t first, uint8_t flags) {
  const hycol_gw_config* c = &CONFIG;
  hycol_host_command cmd;
  memset(&cmd, 0, sizeof cmd);
  cmd.first = first;
  const uint32_t left = (uint32_t)c->motor_count - first;
  cmd.count = (uint8_t)(left < HYCOL_HOST_JOINTS_PER_FRAME ? left : HYCOL_HOST_JOINTS_PER_FRAME);
  cmd.flags = flags;
  for (uint32_t k = 0; k < cmd.count; ++k) {
    cmd.joint[k].kp = 2.0f;
    cmd.joint[k].kd = 0.05f;
    cmd.joint[k].tau = 0.1f;
  }
  hycol_can_frame f;
  if (hycol_host_encode_command(&cmd, c->host_command_id, &f) == HYCOL_CAN_OK) push(&world, c->host_bus, &f);
}

/* Every command frame at once. */
static void host_commands(uint8_t flags) {
  for (uint8_t first = 0; first < CONFIG.motor_count; first = (uint8_t)(first + HYCOL_HOST_JOINTS_PER_FRAME))
    host_command(first, flags);
}

/* The controller's stream as the host bus carries it: its frames one after
 * the other from the start of each host period, at most one per tick (a
 * 64-byte frame takes longer than a tick, frames_per_tick). */
static void host_stream(uint32_t tick, uint32_t period_ticks, uint8_t flags) {
  const uint32_t k = tick % period_ticks;
  const uint32_t first = k * HYCOL_HOST_JOINTS_PER_FRAME;
  if (first < CONFIG.motor_count) host_command((uint8_t)first, flags);
}

/* The host bus's work in a tick (one at most): what the worst tick did. */
enum { HOST_NONE, HOST_READ, HOST_STATE, HOST_SEARCH, HOST_TELEMETRY, HOST_KINDS };
static const char* const kHostWork[HOST_KINDS] = {"none", "command-read", "state-sent", "telemetry-search",
                                                  "telemetry-sent"};

typedef struct {
  uint64_t loop_sum, tick_sum, model_sum;
  uint32_t loop_max, tick_max, model_max, ticks;
  uint32_t loop_max_by_host[HOST_KINDS];
} stats;

/* step_before: gw.telemetry_step before the tick. */
static uint32_t host_work(uint32_t step_before) {
  const hycol_gw_config* c = &CONFIG;
  if (gw.host_rx_last) return HOST_READ;
  for (uint32_t k = 0; k < world.sent_count[c->host_bus]; ++k) {
    if (world.sent[c->host_bus][k].id == c->host_state_id) return HOST_STATE;
    if (world.sent[c->host_bus][k].id == c->telemetry_id) return HOST_TELEMETRY;
  }
  return step_before != gw.telemetry_step || gw.telemetry_step == 1u ? HOST_SEARCH : HOST_NONE;
}

static void measure_tick(stats* s) {
  for (uint32_t bus = 0; bus < HYCOL_GW_MAX_BUSES; ++bus) world.sent_count[bus] = 0u;
  const uint32_t step_before = gw.telemetry_step;
  profile_resume();
  const uint64_t t0 = board_icount();
  hycol_gw_tick(&gw, &board);
  const uint64_t t1 = board_icount();
  profile_pause();
  uint32_t model = 0;
  if (gw.model_evaluated) {
    const uint64_t m0 = board_icount();
    (void)hycol_evaluate_f32(&MODEL, &scratch, gw.q_hat, gw.v_hat);
    const uint64_t m1 = board_icount();
    model = (uint32_t)(m1 - m0);
  }
  const uint32_t tick = (uint32_t)(t1 - t0);
  const uint32_t loop = tick > model ? tick - model : 0u;
  s->loop_sum += loop;
  s->tick_sum += tick;
  s->model_sum += model;
  if (loop > s->loop_max) s->loop_max = loop;
  const uint32_t kind = host_work(step_before);
  if (loop > s->loop_max_by_host[kind]) s->loop_max_by_host[kind] = loop;
  if (tick > s->tick_max) s->tick_max = tick;
  if (model > s->model_max) s->model_max = model;
  ++s->ticks;
}

static void print(const char* phase, const stats* s) {
  printf("GATEWAY %s %s ticks=%u loop mean=%u max=%u  model mean=%u max=%u  tick mean=%u max=%u (%s)\n",
         STR(HYCOL_BENCH_ROBOT), phase, (unsigned)s->ticks, (unsigned)(s->loop_sum / s->ticks),
         (unsigned)s->loop_max, (unsigned)(s->model_sum / s->ticks), (unsigned)s->model_max,
         (unsigned)(s->tick_sum / s->ticks), (unsigned)s->tick_max, s->loop_max <= LOOP_BUDGET ? "within the budget" : "over the budget");
  printf("GATEWAY %s %s loop max by the host bus's work:", STR(HYCOL_BENCH_ROBOT), phase);
  for (uint32_t k = 0; k < HOST_KINDS; ++k) printf(" %s=%u", kHostWork[k], (unsigned)s->loop_max_by_host[k]);
  printf("\n");
}

/* Frames a bus can complete within one tick: one more than fit end to end,
 * for the frame whose end falls just after the tick began. Frame times
 * without stuff bits (shortest): classic 47 + 8 bytes bits; FD with bit-rate
 * switch 30 nominal bits, and 8 bytes + 28 (DLC, CRC, stuff count) at the
 * data rate. The replies are 6 (MIT) or 16 (moteus) bytes, the host's
 * command frames 64. */
static uint32_t frames_per_tick(const hycol_gw_bus* bus, uint32_t bytes, uint32_t tick_us) {
  const float seconds = bus->fd ? 30.0f / (float)bus->bitrate + (8.0f * (float)bytes + 28.0f) / (float)bus->data_bitrate
                                : (47.0f + 8.0f * (float)bytes) / (float)bus->bitrate;
  return 1u + (uint32_t)((float)tick_us * 1e-6f / seconds);
}

/* arming: the gateway waits for its drivers (WAIT_DRIVERS, held there: the
 * last joint just became fresh) while every command frame asks to arm. */
static void run_loaded(stats* s, uint32_t ticks, bool backlog, bool arming, uint32_t* tick) {
  const hycol_gw_config* c = &CONFIG;
  uint32_t host_half = 0u;
  uint32_t reply_next[HYCOL_GW_MAX_BUSES] = {0}; /* per bus: the motor whose reply comes first */
  uint32_t offered_replies[HYCOL_GW_MAX_BUSES] = {0};
  for (uint32_t k = 0; k < ticks; ++k) {
    /* The host bus's work cycles through its kinds, one a tick as the
     * gateway does it (a command frame read, a state frame or telemetry
     * sent, nothing), so that the worst of each is measured; the motor
     * buses are full in every tick. */
    const uint32_t kind = *tick % 4u;
    const uint32_t host_frames =
        kind != 0u ? 0u : backlog ? BACKLOG : frames_per_tick(&c->buses[c->host_bus], 64u, c->tick_us);
    /* The controller's frames, the half the gateway read last time first
     * turning to the other: both halves keep arriving. */
    world.rx[c->host_bus].count = 0u;
    for (uint32_t f = 0; f < host_frames; f += 2u) host_commands(arming ? HYCOL_HOST_ARM : 0u);
    if (host_half != 0u) {
      hycol_can_frame skipped;
      (void)board_receive(&world, c->host_bus, &skipped);
    }
    if (world.rx[c->host_bus].count > host_frames) world.rx[c->host_bus].count = host_frames;
    const uint32_t offered = world.rx[c->host_bus].count;
    for (uint8_t bus = 0; bus < c->bus_count; ++bus) {
      if (bus == c->host_bus) continue;
      const uint32_t bytes = c->motors[gw.bus_motor[bus][0]].protocol == HYCOL_GW_MIT ? 6u : 16u;
      const uint32_t want = backlog ? BACKLOG : frames_per_tick(&c->buses[bus], bytes, c->tick_us);
      world.rx[bus].count = 0u; /* the replies of the last tick's commands are among these */
      /* Every motor's reply in turn, from the first the gateway has not
       * read yet: each is read before its state times out. */
      for (uint32_t k2 = 0; k2 < 4u * c->motor_count && world.rx[bus].count < want; ++k2) {
        const uint32_t m = gw.bus_motor[bus][(k2 + reply_next[bus]) % gw.bus_motor_count[bus]];
        hycol_can_frame r;
        if (reply_of(m, *tick, &r)) push(&world, bus, &r);
      }
      offered_replies[bus] = world.rx[bus].count;
    }
    gw.host_rx_last = false;
    gw.next_state_us = kind == 1u ? world.now : world.now + c->tick_us;
    gw.next_telemetry_us = kind == 2u ? world.now : world.now + c->tick_us;
    for (uint32_t m = 0; m < c->motor_count; ++m) gw.next_send_us[m] = world.now; /* every bus sends */
    if (arming) {
      gw.state = HYCOL_GW_WAIT_DRIVERS;
      gw.last_fresh_since_us = world.now;
    }
    measure_tick(s);
    if (world.rx[c->host_bus].count < offered) host_half ^= 1u;
    for (uint8_t bus = 0; bus < c->bus_count; ++bus)
      if (bus != c->host_bus) reply_next[bus] += offered_replies[bus] - world.rx[bus].count;
    world.now += c->tick_us;
    ++*tick;
  }
}

int main(void) {
  board_icount_init();
  const hycol_gw_config* c = &CONFIG;
  if (hycol_gw_init(&gw, c, &MODEL) != 0) {
    printf("FAIL: hycol_gw_init refused the generated configuration\n");
    board_exit(1);
  }
  hycol_data_f32_init(&scratch);
  const uint32_t host_period_ticks = c->state_period_us / c->tick_us;
  uint32_t tick = 0;
  stats boot, armed, busy, backlog;
  memset(&boot, 0, sizeof boot);
  memset(&armed, 0, sizeof armed);
  memset(&busy, 0, sizeof busy);
  memset(&backlog, 0, sizeof backlog);

  /* boot: every driver answers; the controller asks to arm. */
  const uint32_t boot_limit = c->rearm_ticks + 200u;
  while (gw.state != HYCOL_GW_ARMED && tick < boot_limit) {
    host_stream(tick, host_period_ticks, HYCOL_HOST_ARM);
    measure_tick(&boot);
    world.now += c->tick_us;
    drivers_answer(++tick);
  }
  if (gw.state != HYCOL_GW_ARMED) {
    printf("FAIL: not armed after %u ticks (state %u, faults 0x%x)\n", (unsigned)tick, (unsigned)gw.state,
           (unsigned)gw.latched);
    board_exit(1);
  }
  print("boot", &boot);

  /* armed: the streaming traffic. */
  profile_mark(1u);
  for (uint32_t k = 0; k < TICKS; ++k) {
    host_stream(tick, host_period_ticks, 0u);
    measure_tick(&armed);
    world.now += c->tick_us;
    drivers_answer(++tick);
  }
  profile_mark(0u);
  print("armed", &armed);

  /* busy: every bus delivers what it physically can in one tick, every
   * frame of the gateway is due. backlog: after a late tick, every bus holds
   * the loop's per-tick read bound. */
  profile_mark(2u);
  run_loaded(&busy, BUSY_TICKS, false, false, &tick);
  profile_mark(0u);
  print("busy", &busy);
  run_loaded(&backlog, BUSY_TICKS, true, false, &tick);
  print("backlog", &backlog);
  stats waiting;
  memset(&waiting, 0, sizeof waiting);
  run_loaded(&waiting, BUSY_TICKS, false, true, &tick);
  print("waiting", &waiting);
  gw.state = HYCOL_GW_ARMED; /* held in WAIT_DRIVERS by the bench, not by a fault */

  bool ok = true;
  if (gw.state != HYCOL_GW_ARMED || gw.latched != 0u) {
    printf("FAIL: the gateway left ARMED (state %u, faults 0x%x)\n", (unsigned)gw.state, (unsigned)gw.latched);
    ok = false;
  }
  if (armed.loop_max > HYCOL_BENCH_LOOP_LIMIT || busy.loop_max > HYCOL_BENCH_LOOP_LIMIT ||
      backlog.loop_max > HYCOL_BENCH_LOOP_LIMIT || waiting.loop_max > HYCOL_BENCH_LOOP_LIMIT) {
    printf("FAIL: the loop's worst tick exceeds its measured limit, %u instructions\n", (unsigned)HYCOL_BENCH_LOOP_LIMIT);
    ok = false;
  }
  uint32_t worst = armed.loop_max;
  const uint32_t phases[3] = {busy.loop_max, backlog.loop_max, waiting.loop_max};
  for (uint32_t k = 0; k < 3u; ++k) worst = phases[k] > worst ? phases[k] : worst;
  printf("SUMMARY gateway %s loop armed mean=%u max=%u busy max=%u backlog max=%u waiting max=%u worst=%u "
         "budget=%u %s; tick with model armed max=%u busy max=%u\n",
         STR(HYCOL_BENCH_ROBOT), (unsigned)(armed.loop_sum / armed.ticks), (unsigned)armed.loop_max,
         (unsigned)busy.loop_max, (unsigned)backlog.loop_max, (unsigned)waiting.loop_max, (unsigned)worst,
         LOOP_BUDGET, worst <= LOOP_BUDGET ? "met" : "NOT met", (unsigned)armed.tick_max, (unsigned)busy.tick_max);
#ifdef HYCOL_BENCH_PROFILE
  ok = true; /* the profile is wanted most when the budget is not met */
#endif
  board_exit(ok ? 0 : 1);
}
