#include "hycol/loop/gateway.h"

#include <stddef.h>
#include <string.h>

#include "finite.h"

#define TWO_PI 6.28318530717958647692f


static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

static void put_u32(uint8_t* p, uint32_t v) {
  for (uint32_t k = 0; k < 4u; ++k) p[k] = (uint8_t)((v >> (8u * k)) & 0xFFu);
}

static void put_i16(uint8_t* p, float x, float lsb) {
  const float c = x != x ? -32768.0f : clampf(x / lsb, -32767.0f, 32767.0f);
  const int16_t n = (int16_t)(c < 0.0f ? c - 0.5f : c + 0.5f);
  p[0] = (uint8_t)((uint16_t)n & 0xFFu);
  p[1] = (uint8_t)((uint16_t)n >> 8);
}

static uint32_t fault_index(uint32_t bit) {
  uint32_t i = 0;
  while (i + 1u < HYCOL_GW_FAULT_KINDS && (bit >> i) != 1u) ++i;
  return i;
}

/* Latches a fault and counts it; any latched fault leaves ARMED and
 * WAIT_DRIVERS for SAFE. */
static void fault(hycol_gateway* gw, uint32_t bit) {
  gw->latched |= bit;
  ++gw->fault_count[fault_index(bit)];
  if (gw->state == HYCOL_GW_ARMED || gw->state == HYCOL_GW_WAIT_DRIVERS) gw->state = HYCOL_GW_SAFE;
}

int32_t hycol_gw_init(hycol_gateway* gw, const hycol_gw_config* c, const hycol_model_f32* model) {
  if (gw == NULL || c == NULL || model == NULL) return HYCOL_GW_ERR_ARGUMENT;
  const int32_t checked = hycol_gw_config_check(c, model->joint_count);
  if (checked != 0) return checked;
  memset(gw, 0, sizeof *gw);
  gw->config = c;
  gw->model = model;
  gw->state = HYCOL_GW_BOOT;
  hycol_data_f32_init(&gw->data);
  for (uint32_t m = 0; m < c->motor_count; ++m) {
    const uint8_t bus = c->motors[m].bus;
    gw->bus_motor[bus][gw->bus_motor_count[bus]++] = (uint8_t)m;
  }
  return 0;
}

/* ------------------------------------------------------------- receiving */

static bool joint_in_range(float q, float v, float tau) {
  return is_finite(q) && is_finite(v) && is_finite(tau) && q <= HYCOL_MAX_ABS_Q && q >= -HYCOL_MAX_ABS_Q &&
         v <= HYCOL_MAX_ABS_V && v >= -HYCOL_MAX_ABS_V;
}

/* A driver's state, motor side, into the joint's. */
static void store_state(hycol_gateway* gw, const hycol_gw_motor* mo, float q_m, float v_m, float t_m, uint64_t now) {
  const float q = mo->direction * q_m / mo->gear_ratio + mo->zero_offset;
  const float v = mo->direction * v_m / mo->gear_ratio;
  const float tau = mo->direction * t_m * mo->gear_ratio;
  if (!joint_in_range(q, v, tau)) {
    fault(gw, HYCOL_GW_FAULT_REPLY_INVALID);
    return;
  }
  hycol_gw_joint_state* s = &gw->joint[mo->joint];
  s->q = q;
  s->v = v;
  s->tau = tau;
  s->time_us = now;
  s->seen = true;
}

static void receive_motor(hycol_gateway* gw, uint8_t bus, const hycol_can_frame* f, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  const bool fd = (f->flags & HYCOL_CAN_FD) != 0u;
  for (uint32_t k = 0; k < gw->bus_motor_count[bus]; ++k) {
    const hycol_gw_motor* mo = &c->motors[gw->bus_motor[bus][k]];
    if (mo->protocol == HYCOL_GW_MIT && !fd && f->len >= 1u && f->data[0] == mo->id) {
      hycol_mit_reply r;
      if (hycol_mit_decode_reply(&mo->mit, mo->id, f, &r) != HYCOL_CAN_OK) {
        fault(gw, HYCOL_GW_FAULT_REPLY_INVALID);
        return;
      }
      if (r.has_status && r.error != 0u) fault(gw, HYCOL_GW_FAULT_DRIVER);
      store_state(gw, mo, r.position, r.velocity, r.torque, now);
      return;
    }
    if (mo->protocol == HYCOL_GW_MOTEUS && fd && ((f->id >> 8) & 0x7Fu) == mo->id) {
      hycol_moteus_reply r;
      const uint32_t need = HYCOL_MOTEUS_HAS_POSITION | HYCOL_MOTEUS_HAS_VELOCITY | HYCOL_MOTEUS_HAS_TORQUE;
      if (hycol_moteus_decode_reply(f, &r) != HYCOL_CAN_OK || (r.present & need) != need ||
          r.destination != c->moteus_source) {
        fault(gw, HYCOL_GW_FAULT_REPLY_INVALID);
        return;
      }
      if (((r.present & HYCOL_MOTEUS_HAS_FAULT) != 0u && r.fault != 0) ||
          ((r.present & HYCOL_MOTEUS_HAS_MODE) != 0u && r.mode == HYCOL_MOTEUS_MODE_FAULT))
        fault(gw, HYCOL_GW_FAULT_DRIVER);
      store_state(gw, mo, r.position * TWO_PI, r.velocity * TWO_PI, r.torque, now);
      return;
    }
  }
  /* Another device's frame on a shared bus: not ours, not a fault. */
}

static void receive_host(hycol_gateway* gw, const hycol_can_frame* f, uint64_t now) {
  if (f->id != gw->config->host_command_id) return;
  hycol_host_command c;
  if (hycol_host_decode_command(f, gw->config->motor_count, &c) != HYCOL_CAN_OK) {
    fault(gw, HYCOL_GW_FAULT_HOST_INVALID);
    return;
  }
  for (uint32_t k = 0; k < c.count; ++k) {
    const uint32_t j = (uint32_t)c.first + k;
    const hycol_host_joint_command* in = &c.joint[k];
    if (in->q > HYCOL_MAX_ABS_Q || in->q < -HYCOL_MAX_ABS_Q) {
      fault(gw, HYCOL_GW_FAULT_HOST_INVALID);
      return;
    }
    gw->command[j] = *in;
    gw->command_time_us[j] = now;
    gw->command_seen[j] = true;
  }
  gw->command_sequence = c.sequence;
  gw->pending_flags |= c.flags;
}

static void receive_all(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  for (uint8_t bus = 0; bus < gw->config->bus_count; ++bus) {
    for (uint32_t k = 0; k < HYCOL_GW_RX_PER_TICK; ++k) {
      hycol_can_frame f;
      const int32_t r = b->receive(b->context, bus, &f);
      if (r == 0) break;
      if (r < 0 || f.len > HYCOL_CAN_MAX_LEN) {
        fault(gw, HYCOL_GW_FAULT_RECEIVE);
        break;
      }
      ++gw->frames_received;
      if (bus == gw->config->host_bus) receive_host(gw, &f, now);
      else receive_motor(gw, bus, &f, now);
    }
  }
}

/* ---------------------------------------------------- freshness and model */

/* Freshness and ages of every joint's state and command for this tick, and
 * the timeouts that trip an armed gateway. */
static void check_timeouts(hycol_gateway* gw, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  const uint32_t joints = c->motor_count, max_age = c->max_extrapolation_us;
  const uint64_t reply_timeout = c->reply_timeout_us, host_timeout = c->host_timeout_us;
  bool reply_lost = false, host_lost = false;
  for (uint32_t j = 0; j < joints; ++j) {
    hycol_gw_joint_state* s = &gw->joint[j];
    const uint64_t age = now - s->time_us;
    const bool ok = s->seen && age <= reply_timeout;
    gw->state_age_us[j] = age > max_age ? max_age : (uint32_t)age;
    gw->state_ok[j] = ok;
    if (ok) {
      if (s->fresh_ticks < 0xFFFFFFFFu) ++s->fresh_ticks;
    } else {
      s->fresh_ticks = 0;
      reply_lost = true;
    }
    const bool command = gw->command_seen[j] && now - gw->command_time_us[j] <= host_timeout;
    gw->command_ok[j] = command;
    host_lost = host_lost || !command;
  }
  if (gw->state == HYCOL_GW_ARMED && reply_lost) fault(gw, HYCOL_GW_FAULT_REPLY_TIMEOUT);
  if (gw->state == HYCOL_GW_ARMED && host_lost) fault(gw, HYCOL_GW_FAULT_HOST_TIMEOUT);
}

/* q + v·age on the latest states (age capped), then τ_safety. A joint never
 * heard from leaves the model unevaluated: τ_safety = 0. */
static void evaluate_model(hycol_gateway* gw) {
  const hycol_gw_config* c = gw->config;
  bool all_seen = true;
  for (uint32_t j = 0; j < c->motor_count; ++j) {
    const hycol_gw_joint_state* s = &gw->joint[j];
    const bool fresh = gw->state_ok[j];
    gw->q_hat[j] = fresh ? s->q + s->v * (float)gw->state_age_us[j] * 1e-6f : s->q;
    gw->v_hat[j] = fresh ? s->v : 0.0f;
    gw->tau_safety[j] = 0.0f;
    if (!s->seen) all_seen = false;
  }
  gw->model_evaluated = false;
  if (!all_seen) return;
  if (hycol_evaluate_f32(gw->model, &gw->data, gw->q_hat, gw->v_hat) != HYCOL_OK) {
    fault(gw, HYCOL_GW_FAULT_MODEL);
    return;
  }
  gw->model_evaluated = true;
  for (uint32_t j = 0; j < c->motor_count; ++j)
    gw->tau_safety[j] = is_finite(gw->data.tau[j]) ? gw->data.tau[j] : 0.0f;
}

/* ------------------------------------------------------------ state machine */

static bool ready_to_arm(const hycol_gateway* gw) {
  if (gw->latched != 0u) return false;
  for (uint32_t j = 0; j < gw->config->motor_count; ++j)
    if (gw->joint[j].fresh_ticks < gw->config->rearm_ticks || !gw->command_ok[j]) return false;
  return true;
}

static void step_state(hycol_gateway* gw) {
  const uint8_t flags = gw->pending_flags;
  gw->pending_flags = 0;
  switch (gw->state) {
    case HYCOL_GW_BOOT:
      if (hycol_model_f32_check(gw->model) == HYCOL_OK && hycol_gw_config_verify(gw->config, gw->model) == 0) {
        gw->state = HYCOL_GW_WAIT_DRIVERS;
      } else {
        gw->state = HYCOL_GW_SAFE;
        fault(gw, HYCOL_GW_FAULT_TABLES);
      }
      break;
    case HYCOL_GW_WAIT_DRIVERS:
      if ((flags & HYCOL_HOST_ARM) != 0u && ready_to_arm(gw)) gw->state = HYCOL_GW_ARMED;
      break;
    case HYCOL_GW_ARMED:
      break;
    case HYCOL_GW_SAFE:
      /* Bad tables are never cleared; the timeouts latch again next tick
       * while their cause lasts (they are checked only when armed, so the
       * re-arm condition below checks freshness itself). */
      if ((flags & HYCOL_HOST_CLEAR_FAULTS) != 0u) gw->latched &= HYCOL_GW_FAULT_TABLES;
      if ((flags & HYCOL_HOST_ARM) != 0u && ready_to_arm(gw)) gw->state = HYCOL_GW_ARMED;
      break;
    default:
      gw->state = HYCOL_GW_SAFE;
      break;
  }
}

/* ------------------------------------------------------------------ sending */

typedef struct {
  float q, v, kp, kd, tau; /* joint side */
  bool hold;               /* moteus: position NaN, "use the current one" */
  bool stop;               /* the protocol's stop */
} joint_command;

static joint_command command_for(const hycol_gateway* gw, uint32_t m) {
  const hycol_gw_config* c = gw->config;
  const hycol_gw_motor* mo = &c->motors[m];
  const uint32_t j = mo->joint;
  joint_command out = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, false, false};
  if (gw->state == HYCOL_GW_BOOT || !gw->state_ok[j]) {
    out.stop = true;
    return out;
  }
  float tau = gw->tau_safety[j];
  if (gw->state == HYCOL_GW_ARMED) {
    const hycol_host_joint_command* h = &gw->command[j];
    out.q = h->q;
    out.v = h->v;
    out.kp = h->kp;
    out.kd = h->kd;
    tau += h->tau;
  } else {
    out.q = gw->joint[j].q;
    out.hold = true;
    out.kd = c->kd_safe;
  }
  out.tau = is_finite(tau) ? clampf(tau, -mo->torque_limit, mo->torque_limit) : 0.0f;
  return out;
}

static int32_t encode_mit(hycol_gateway* gw, uint32_t m, const joint_command* jc, hycol_can_frame* f) {
  const hycol_gw_motor* mo = &gw->config->motors[m];
  if (jc->stop) {
    gw->motor_mode[m] = false;
    return hycol_mit_encode_special(mo->id, HYCOL_MIT_EXIT_MOTOR_MODE, f);
  }
  if (!gw->motor_mode[m]) {
    gw->motor_mode[m] = true;
    return hycol_mit_encode_special(mo->id, HYCOL_MIT_ENTER_MOTOR_MODE, f);
  }
  const float g = mo->gear_ratio, d = mo->direction;
  hycol_mit_command mc;
  /* SAFE has kp = 0, so the position (the last measured) only keeps the
   * frame in range. */
  mc.position = d * (jc->q - mo->zero_offset) * g;
  mc.velocity = d * jc->v * g;
  mc.kp = jc->kp / (g * g);
  mc.kd = jc->kd / (g * g);
  mc.torque = d * jc->tau / g;
  return hycol_mit_encode_command(&mo->mit, mo->id, &mc, f);
}

static int32_t encode_moteus(hycol_gateway* gw, uint32_t m, const joint_command* jc, hycol_can_frame* f) {
  const hycol_gw_config* c = gw->config;
  const hycol_gw_motor* mo = &c->motors[m];
  const hycol_moteus_address addr = {c->moteus_source, mo->id, 0u};
  if (jc->stop) return hycol_moteus_encode_stop(&addr, true, f);
  const float g = mo->gear_ratio, d = mo->direction;
  hycol_moteus_position_command mc;
  mc.position = jc->hold ? __builtin_nanf("") : d * (jc->q - mo->zero_offset) * g / TWO_PI;
  mc.velocity = d * jc->v * g / TWO_PI;
  mc.feedforward_torque = d * jc->tau / g;
  if (jc->hold) {
    /* moteus caps the kd scale at the kp scale: both at the damping fraction. */
    mc.kp_scale = c->damping_fraction;
    mc.kd_scale = c->damping_fraction;
  } else {
    /* Host gains per rad at the joint, the drive's per rev at the motor. */
    mc.kp_scale = clampf(jc->kp / (g * g) * TWO_PI / mo->moteus_kp, 0.0f, 1.0f);
    mc.kd_scale = clampf(jc->kd / (g * g) * TWO_PI / mo->moteus_kd, 0.0f, 1.0f);
  }
  mc.watchdog_timeout = (float)c->reply_timeout_us * 4e-6f;
  static const hycol_moteus_position_format kFormat = HYCOL_GW_MOTEUS_FORMAT;
  return hycol_moteus_encode_position(&addr, &mc, &kFormat, true, f);
}

static void send(hycol_gateway* gw, const hycol_board* b, uint8_t bus, const hycol_can_frame* f) {
  const int32_t r = b->send(b->context, bus, f);
  if (r == 0) {
    ++gw->frames_sent;
  } else {
    ++gw->frames_dropped;
    fault(gw, HYCOL_GW_FAULT_SEND);
  }
}

/* At most one motor frame per bus and tick: the motors of a bus take turns,
 * each when its period (the bus plan's) has elapsed. */
static void send_motors(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  for (uint8_t bus = 0; bus < c->bus_count; ++bus) {
    if (bus == c->host_bus) continue;
    const uint32_t count = gw->bus_motor_count[bus];
    uint32_t slot = gw->next_slot[bus];
    for (uint32_t k = 0; k < count; ++k, slot = slot + 1u < count ? slot + 1u : 0u) {
      const uint32_t m = gw->bus_motor[bus][slot];
      if (gw->next_send_us[m] > now) continue;
      const joint_command jc = command_for(gw, m);
      hycol_can_frame f;
      const int32_t r = c->motors[m].protocol == HYCOL_GW_MIT ? encode_mit(gw, m, &jc, &f) : encode_moteus(gw, m, &jc, &f);
      if (r != HYCOL_CAN_OK) {
        /* Every value was checked or clamped: an encoder error is a bug or
         * corrupt configuration, and the motor gets nothing rather than a guess. */
        fault(gw, HYCOL_GW_FAULT_MODEL);
      } else {
        gw->tau_sent[c->motors[m].joint] = jc.stop ? 0.0f : jc.tau;
        send(gw, b, bus, &f);
      }
      gw->next_send_us[m] = now + c->motors[m].period_us;
      gw->next_slot[bus] = (uint8_t)(slot + 1u < count ? slot + 1u : 0u);
      break;
    }
  }
}

/* True when it sent a frame. */
static bool send_host_state(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  if (now < gw->next_state_us) return false;
  const uint32_t frames = ((uint32_t)c->motor_count + HYCOL_HOST_JOINTS_PER_FRAME - 1u) / HYCOL_HOST_JOINTS_PER_FRAME;
  const uint32_t first = (uint32_t)gw->state_frame * HYCOL_HOST_JOINTS_PER_FRAME;
  hycol_host_state s;
  memset(&s, 0, sizeof s);
  s.first = (uint8_t)first;
  s.count = (uint8_t)((uint32_t)c->motor_count - first < HYCOL_HOST_JOINTS_PER_FRAME ? (uint32_t)c->motor_count - first
                                                                                     : HYCOL_HOST_JOINTS_PER_FRAME);
  s.state = (uint8_t)gw->state;
  s.sequence = gw->command_sequence;
  s.faults = gw->latched;
  for (uint32_t k = 0; k < s.count; ++k) {
    const hycol_gw_joint_state* js = &gw->joint[first + k];
    const float nan = __builtin_nanf("");
    s.joint[k].q = js->seen ? js->q : nan;
    s.joint[k].v = js->seen ? js->v : nan;
    s.joint[k].tau = js->seen ? js->tau : nan;
    const uint64_t age = js->seen ? now - js->time_us : 0xFFFFFFFFu;
    s.joint[k].age_us = age > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)age;
  }
  hycol_can_frame f;
  hycol_host_encode_state(&s, c->host_state_id, &f);
  send(gw, b, c->host_bus, &f);
  gw->state_frame = (uint8_t)((gw->state_frame + 1u) % frames);
  gw->next_state_us = now + c->state_period_us / frames;
  return true;
}

/* Telemetry (docs/can.md): state, faults, counters, and per class the
 * smallest distance and its pair. */
static void send_telemetry(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  if (now < gw->next_telemetry_us) return;
  hycol_can_frame f;
  memset(&f, 0, sizeof f);
  f.id = c->telemetry_id;
  f.len = HYCOL_CAN_MAX_LEN;
  f.flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (f.id > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  f.data[0] = (uint8_t)gw->state;
  f.data[1] = gw->model_evaluated ? gw->data.active_count : 0u;
  put_u32(f.data + 4, gw->latched);
  put_u32(f.data + 8, gw->ticks);
  put_u32(f.data + 12, gw->deadline_misses);
  const hycol_model_f32* model = gw->model;
  const uint32_t pairs[2][2] = {{0u, model->capsule_pair_count},
                                {model->capsule_pair_count,
                                 (uint32_t)model->capsule_pair_count + model->joint_space_pair_count}};
  for (uint32_t k = 0; k < 2u; ++k) {
    float best = 0.0f;
    uint8_t at = 0xFFu;
    for (uint32_t p = pairs[k][0]; p < pairs[k][1] && p < HYCOL_MAX_PAIRS; ++p)
      if (at == 0xFFu || gw->data.distance[p] < best) {
        best = gw->data.distance[p];
        at = (uint8_t)p;
      }
    if (!gw->model_evaluated) at = 0xFFu;
    put_i16(f.data + 16 + 4 * k, at == 0xFFu ? __builtin_nanf("") : best, 1e-4f);
    f.data[18 + 4 * k] = at;
  }
  for (uint32_t k = 0; k < HYCOL_GW_FAULT_KINDS; ++k) put_u32(f.data + 24 + 4 * k, gw->fault_count[k]);
  send(gw, b, c->host_bus, &f);
  gw->next_telemetry_us = now + c->telemetry_period_us;
}

void hycol_gw_tick(hycol_gateway* gw, const hycol_board* b) {
  const uint64_t now = b->now_us(b->context);
  if (gw->ticks > 0u && now - gw->last_tick_us > 2u * (uint64_t)gw->config->tick_us) ++gw->deadline_misses;
  gw->last_tick_us = now;
  ++gw->ticks;
  receive_all(gw, b, now);
  check_timeouts(gw, now);
  evaluate_model(gw);
  step_state(gw);
  send_motors(gw, b, now);
  /* One frame on the host bus per tick: a 64-byte FD frame takes longer
   * than a tick (about 140 µs at 1 / 5 Mbit/s), so a second would only queue.
   * Telemetry waits for a tick without a state frame. */
  if (!send_host_state(gw, b, now)) send_telemetry(gw, b, now);
  b->fault_output(b->context, gw->state != HYCOL_GW_ARMED);
  b->watchdog_kick(b->context);
}
