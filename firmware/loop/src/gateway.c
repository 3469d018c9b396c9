#include "hycol/loop/gateway.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "bytes.h"
#include "finite.h"

#define TWO_PI 6.28318530717958647692f


static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* The pair with the smallest distance among pairs [from, to), or 0xFF when
 * the range is empty. */
static uint8_t closest_pair(const float* distance, uint32_t from, uint32_t to, float* best) {
  if (to > HYCOL_MAX_PAIRS) to = HYCOL_MAX_PAIRS;
  if (from >= to) return 0xFFu;
  uint32_t at = from;
  float d = distance[from];
  for (uint32_t p = from + 1u; p < to; ++p)
    if (distance[p] < d) {
      d = distance[p];
      at = p;
    }
  *best = d;
  return (uint8_t)at;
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

/* The servo's own command timeout: four reply timeouts. */
static float moteus_watchdog_s(const hycol_gw_config* c) { return (float)c->reply_timeout_us * 4e-6f; }

/* A moteus motor's position command laid out and filled with the SAFE
 * values (position NaN: hold; the damping scales), its watchdog written
 * once and kept (hycol_moteus_keep_watchdog). False when the encoder refuses
 * the configuration. */
static bool prepare_moteus(const hycol_gw_config* c, const hycol_gw_motor* mo, hycol_moteus_position_layout* out) {
  static const hycol_moteus_position_format kFormat = HYCOL_GW_MOTEUS_FORMAT;
  const hycol_moteus_address addr = {c->moteus_source, mo->id, 0u};
  const hycol_moteus_position_command hold = {__builtin_nanf(""), 0.0f, 0.0f, c->damping_fraction,
                                              c->damping_fraction, moteus_watchdog_s(c)};
  if (hycol_moteus_prepare_position(&addr, &kFormat, true, out) != HYCOL_CAN_OK ||
      hycol_moteus_fill_position(out, &hold) != HYCOL_CAN_OK)
    return false;
  hycol_moteus_keep_watchdog(out);
  return true;
}

int32_t hycol_gw_init(hycol_gateway* gw, const hycol_gw_config* c, const hycol_gw_model* model) {
  if (gw == NULL || c == NULL || model == NULL) return HYCOL_GW_ERR_ARGUMENT;
  const int32_t checked = hycol_gw_config_check(c, model->joint_count);
  if (checked != 0) return checked;
  /* Every moteus motor's command laid out and filled once with the SAFE
   * values before anything is written: a configuration its encoder refuses
   * (a watchdog beyond the int16 register's ±32 s, say) is refused here, not
   * at the first command. */
  for (uint32_t m = 0; m < c->motor_count; ++m) {
    hycol_moteus_position_layout trial;
    if (c->motors[m].protocol == HYCOL_GW_MOTEUS && !prepare_moteus(c, &c->motors[m], &trial))
      return HYCOL_GW_ERR_CONFIG;
  }
  memset(gw, 0, sizeof *gw);
  gw->config = c;
  gw->model = model;
  gw->state = HYCOL_GW_BOOT;
  hycol_data_f32_init(&gw->data);
#if defined(HYCOL_GW_FIXED_POINT) && HYCOL_GW_FIXED_POINT
  hycol_data_q_init(&gw->data_q);
#endif
  memset(gw->motor_by_id, 0xFF, sizeof gw->motor_by_id);
  const float nan = __builtin_nanf("");
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    gw->joint[j].stale = true; /* until its first reply */
    gw->joint[j].host = hycol_host_state_counts(nan, nan, nan);
  }
  for (uint32_t m = 0; m < c->motor_count; ++m) {
    const hycol_gw_motor* mo = &c->motors[m];
    if (gw->bus_motor_count[mo->bus] == 0u) gw->motor_bus[gw->motor_bus_count++] = mo->bus; /* in order of first motor */
    gw->bus_motor[mo->bus][gw->bus_motor_count[mo->bus]++] = (uint8_t)m;
    gw->motor_by_id[mo->bus][mo->id] = (uint8_t)m; /* ids are unique per bus (hycol_gw_config_check) */
    /* The joint <-> motor conversions as one factor each (direction, gear
     * ratio, and for moteus revolutions and the drive's gains), worked out
     * once: no division per frame (VDIV is 14 cycles on a Cortex-M4F). */
    hycol_gw_motor_factors* k = &gw->factors[m];
    const float g = mo->gear_ratio, d = mo->direction;
    const float turn = mo->protocol == HYCOL_GW_MOTEUS ? TWO_PI : 1.0f; /* rad per motor unit */
    k->q_to_motor = d * g / turn;
    k->q_from_motor = d * turn / g;
    k->tau_to_motor = d / g;
    k->tau_from_motor = d * g;
    k->kp_to_motor = mo->protocol == HYCOL_GW_MOTEUS ? TWO_PI / (g * g * mo->moteus_kp) : 1.0f / (g * g);
    k->kd_to_motor = mo->protocol == HYCOL_GW_MOTEUS ? TWO_PI / (g * g * mo->moteus_kd) : 1.0f / (g * g);
    k->kp_max = (mo->protocol == HYCOL_GW_MOTEUS ? 1.0f : mo->mit.kp_max) / k->kp_to_motor;
    if (mo->protocol == HYCOL_GW_MOTEUS) (void)prepare_moteus(c, mo, &gw->moteus_command[m]); /* as the trial above */
  }
  gw->moteus_watchdog_s = moteus_watchdog_s(c);
  return 0;
}

/* ------------------------------------------------------------- receiving */

/* |q|, |v| within the model's input range (NaN fails), τ finite. */
static bool joint_in_range(float q, float v, float tau) {
  return fabsf(q) <= HYCOL_MAX_ABS_Q && fabsf(v) <= HYCOL_MAX_ABS_V && is_finite(tau);
}

/* A driver's state, motor side (rad or rev by protocol: the motor's
 * factors say), into the joint's. */
static void store_state(hycol_gateway* gw, uint32_t m, float q_m, float v_m, float t_m, uint64_t now) {
  const hycol_gw_motor_factors* k = &gw->factors[m];
  const float q = q_m * k->q_from_motor + gw->config->motors[m].zero_offset;
  const float v = v_m * k->q_from_motor;
  const float tau = t_m * k->tau_from_motor;
  if (!joint_in_range(q, v, tau)) {
    fault(gw, HYCOL_GW_FAULT_REPLY_INVALID);
    return;
  }
  hycol_gw_joint_state* s = &gw->joint[gw->config->motors[m].joint];
  s->q = q;
  s->v = v;
  s->tau = tau;
  if (s->stale) gw->last_fresh_since_us = now; /* fresh again: the latest such time of all joints */
  s->host = hycol_host_state_counts(q, v, tau);
  s->time_us = now;
  s->seen = true;
  s->stale = false;
}

static void receive_motor(hycol_gateway* gw, uint8_t bus, const hycol_can_frame* f, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  /* MIT replies name the motor in data byte 0 (all come from ID 0), moteus
   * in the arbitration id's source byte. */
  const bool fd = (f->flags & HYCOL_CAN_FD) != 0u;
  const uint32_t id = fd ? (f->id >> 8) & 0x7Fu : (f->len >= 1u ? f->data[0] : 0u);
  const uint32_t m = gw->motor_by_id[bus][id];
  if (m >= c->motor_count) return; /* another device's frame on a shared bus: not ours, not a fault */
  const hycol_gw_motor* mo = &c->motors[m];
  if (mo->protocol == HYCOL_GW_MIT && !fd) {
    hycol_mit_reply r;
    if (hycol_mit_decode_reply_prevalidated(&mo->mit, mo->id, f, &r) != HYCOL_CAN_OK) {
      fault(gw, HYCOL_GW_FAULT_REPLY_INVALID);
      return;
    }
    if (r.has_status && r.error != 0u) fault(gw, HYCOL_GW_FAULT_DRIVER);
    store_state(gw, m, r.position, r.velocity, r.torque, now);
  } else if (mo->protocol == HYCOL_GW_MOTEUS && fd) {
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
    store_state(gw, m, r.position, r.velocity, r.torque, now);
  }
  /* A frame of the other protocol's kind with that id: another device's. */
}

/* True when f was a command frame (decoded or refused): the tick's host-bus
 * work. */
static bool receive_host(hycol_gateway* gw, const hycol_can_frame* f, uint64_t now) {
  if (f->id != gw->config->host_command_id) return false;
  hycol_host_command_header h;
  /* No range check beyond the decoder's: a host frame's int16 positions
   * (±6.55 rad) are all inside the model's ±HYCOL_MAX_ABS_Q (test_gateway). */
  if (hycol_host_decode_command_counts(f, gw->config->motor_count, &h, gw->command) != HYCOL_CAN_OK) {
    fault(gw, HYCOL_GW_FAULT_HOST_INVALID);
    return true;
  }
  for (uint32_t k = 0; k < h.count; ++k) {
    gw->command_time_us[h.first + k] = now;
    gw->command_seen[h.first + k] = true;
  }
  /* The host stream is as old as its oldest joint command: worked out
   * here, once per host frame, rather than every tick. */
  const uint32_t joints = gw->config->motor_count;
  uint64_t oldest = now;
  for (uint32_t j = 0; j < joints; ++j) oldest = gw->command_time_us[j] < oldest ? gw->command_time_us[j] : oldest;
  gw->command_oldest_us = oldest;
  if (!gw->commands_seen) { /* until every joint has been commanded once */
    bool all = true;
    for (uint32_t j = 0; j < joints; ++j) all = all && gw->command_seen[j];
    gw->commands_seen = all;
  }
  gw->command_sequence = h.sequence;
  gw->pending_flags |= h.flags;
  return true;
}

/* The next frame of a bus into f: false when there is none or the bus
 * reported an error (counted). */
static bool receive_frame(hycol_gateway* gw, const hycol_board* b, uint8_t bus, hycol_can_frame* f) {
  const int32_t r = b->receive(b->context, bus, f);
  if (r == 0) return false;
  if (r < 0 || f->len > HYCOL_CAN_MAX_LEN) {
    fault(gw, HYCOL_GW_FAULT_RECEIVE);
    return false;
  }
  ++gw->frames_received;
  return true;
}

/* One frame from the motor buses a tick, the buses taking
 * turns to be asked first: the replies are at most one per tick in all (one
 * command per tick), and with the phases of start_schedule two buses'
 * replies rarely fall in the same tick; when they do, one waits a tick in
 * its controller (its state's age then counts from the tick it is read). */
static void receive_motors(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const uint32_t count = gw->motor_bus_count;
  uint32_t k = gw->next_rx_bus;
  for (uint32_t tried = 0; tried < count; ++tried) {
    const uint8_t bus = gw->motor_bus[k];
    k = k + 1u < count ? k + 1u : 0u;
    hycol_can_frame f;
    if (receive_frame(gw, b, bus, &f)) {
      receive_motor(gw, bus, &f, now);
      break;
    }
  }
  gw->next_rx_bus = (uint8_t)k;
}

/* The host bus's work is one frame per tick, read or sent: a command frame
 * read leaves the state frame due for the next tick, and after a tick that
 * read one, a due state or telemetry frame goes before the next read. True
 * when this tick read a command frame. */
static bool receive_host_bus(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const bool send_due = now >= gw->next_state_us || gw->telemetry_step != 0u || now >= gw->next_telemetry_us;
  hycol_can_frame f;
  const bool read = !(send_due && gw->host_rx_last) && receive_frame(gw, b, gw->config->host_bus, &f) &&
                    receive_host(gw, &f, now);
  gw->host_rx_last = read;
  return read;
}

/* ---------------------------------------------------- freshness and model */

/* One pass over the joints: the freshness of each state and command for
 * this tick, the timeouts that trip an armed gateway, and the extrapolated
 * state q + v·age (age capped) the model runs on. */
static void update_joints(hycol_gateway* gw, uint64_t now64) {
  const hycol_gw_config* c = gw->config;
  const uint32_t joints = c->motor_count, max_age = c->max_extrapolation_us, reply_timeout = c->reply_timeout_us;
  const uint32_t now = (uint32_t)now64;
  bool reply_lost = false, all_seen = true;
  for (uint32_t j = 0; j < joints; ++j) {
    hycol_gw_joint_state* s = &gw->joint[j];
    /* The low 32 bits (71 minutes): stale latches long before an age could wrap. */
    const uint32_t age = now - (uint32_t)s->time_us;
    if (__builtin_expect(!s->stale && age <= reply_timeout, 1)) {
      const uint32_t a = age < max_age ? age : max_age;
      gw->state_ok[j] = true;
      const float v = s->v;
      gw->q_hat[j] = fmaf(v, (float)a * 1e-6f, s->q); /* one VFMA on a Cortex-M4F */
      gw->v_hat[j] = v;
    } else {
      s->stale = true;
      gw->state_ok[j] = false;
      gw->q_hat[j] = s->q;
      gw->v_hat[j] = 0.0f;
      reply_lost = true;
      all_seen = all_seen && s->seen;
    }
  }
  gw->all_seen = all_seen;
  gw->all_fresh = !reply_lost;
  gw->host_fresh = gw->commands_seen && now64 - gw->command_oldest_us <= (uint64_t)c->host_timeout_us;
  if (gw->state == HYCOL_GW_ARMED && reply_lost) fault(gw, HYCOL_GW_FAULT_REPLY_TIMEOUT);
  if (gw->state == HYCOL_GW_ARMED && !gw->host_fresh) fault(gw, HYCOL_GW_FAULT_HOST_TIMEOUT);
}

#if defined(HYCOL_GW_FIXED_POINT) && HYCOL_GW_FIXED_POINT
/* x · scale (a power of two) rounded to the nearest integer; the caller has
 * bounded x. */
static int32_t to_fixed(float x, float scale) {
  const float y = x * scale;
  return (int32_t)(y >= 0.0f ? y + 0.5f : y - 0.5f);
}

/* The fixed-point model on the extrapolated state: positions wrapped into
 * [-π, π] (the model is 2π-periodic; Q27 holds ±16 rad), then its results
 * into the float view the loop reads. Inputs beyond the float model's
 * ranges fail as they would there. */
static bool evaluate(hycol_gateway* gw) {
  const hycol_gw_model* m = gw->model;
  int32_t q[HYCOL_MAX_JOINTS], v[HYCOL_MAX_JOINTS];
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    const float qj = gw->q_hat[j], vj = gw->v_hat[j];
    if (!(qj >= -HYCOL_MAX_ABS_Q && qj <= HYCOL_MAX_ABS_Q) || !(vj >= -HYCOL_MAX_ABS_V && vj <= HYCOL_MAX_ABS_V))
      return false;
    const float turns = qj * 0.15915494f; /* 1 / 2π */
    const float wrapped = qj - 6.2831853f * (float)(int32_t)(turns >= 0.0f ? turns + 0.5f : turns - 0.5f);
    q[j] = to_fixed(wrapped, (float)(1 << HYCOL_Q_ANGLE_FRAC));
    v[j] = to_fixed(vj, (float)(1 << HYCOL_Q_VELOCITY_FRAC));
  }
  hycol_data_q* dq = &gw->data_q;
  if (hycol_evaluate_q(m, dq, q, v) != HYCOL_OK) return false;
  hycol_data_f32* d = &gw->data;
  const uint32_t pairs = (uint32_t)m->capsule_pair_count + m->joint_space_pair_count;
  for (uint32_t k = 0; k < pairs; ++k) d->distance[k] = (float)dq->distance[k] * (1.0f / (float)(1 << HYCOL_Q_DISTANCE_FRAC));
  for (uint32_t k = 0; k < dq->active_count; ++k) d->active[k] = dq->active[k];
  d->active_count = dq->active_count;
  d->saturated = dq->saturated;
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    d->tau[j] = (float)dq->tau[j] * (1.0f / (float)(1 << HYCOL_Q_TORQUE_FRAC));
    d->clearance[j] = (float)dq->clearance[j] * (1.0f / (float)(1 << 30));
    d->away[j] = (float)dq->away[j];
    d->q[j] = gw->q_hat[j];
  }
  return true;
}
#define model_check hycol_model_q_check
#else
static bool evaluate(hycol_gateway* gw) {
  return hycol_evaluate_f32(gw->model, &gw->data, gw->q_hat, gw->v_hat) == HYCOL_OK;
}
#define model_check hycol_model_f32_check
#endif

/* τ_safety on the extrapolated state. A joint never heard from leaves the
 * model unevaluated: τ_safety = 0. */
static void evaluate_model(hycol_gateway* gw) {
  const uint32_t joints = gw->config->motor_count;
  gw->model_evaluated = gw->all_seen && evaluate(gw);
  if (gw->all_seen && !gw->model_evaluated) fault(gw, HYCOL_GW_FAULT_MODEL);
  /* The model saturates its torques (finite, within HYCOL_TAU_MAX), and
   * command_for clamps the sum again: a copy, not a check per joint. */
  if (gw->model_evaluated && !gw->safety_off)
    memcpy(gw->tau_safety, gw->data.tau, joints * sizeof gw->tau_safety[0]);
  else
    memset(gw->tau_safety, 0, joints * sizeof gw->tau_safety[0]);
}

/* ------------------------------------------------------------ state machine */

/* No fault latched, the host stream fresh, and every joint's state fresh
 * without a gap for rearm_ticks ticks: all fresh now, and the last to
 * become fresh did so that long ago (no loop over the joints). */
static bool ready_to_arm(const hycol_gateway* gw, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  return gw->latched == 0u && gw->host_fresh && gw->all_fresh &&
         now - gw->last_fresh_since_us >= (uint64_t)c->rearm_ticks * c->tick_us;
}

static void step_state(hycol_gateway* gw, uint64_t now) {
  const uint8_t flags = gw->pending_flags;
  gw->pending_flags = 0;
  switch (gw->state) {
    case HYCOL_GW_BOOT:
      if (model_check(gw->model) == HYCOL_OK && hycol_gw_config_verify(gw->config, gw->model->info) == 0) {
        gw->state = HYCOL_GW_WAIT_DRIVERS;
      } else {
        gw->state = HYCOL_GW_SAFE;
        fault(gw, HYCOL_GW_FAULT_TABLES);
      }
      break;
    case HYCOL_GW_WAIT_DRIVERS:
      if ((flags & HYCOL_HOST_ARM) != 0u && ready_to_arm(gw, now)) gw->state = HYCOL_GW_ARMED;
      break;
    case HYCOL_GW_ARMED:
      break;
    case HYCOL_GW_SAFE:
      /* Bad tables are never cleared; the timeouts latch again next tick
       * while their cause lasts (they are checked only when armed, so the
       * re-arm condition below checks freshness itself). */
      if ((flags & HYCOL_HOST_CLEAR_FAULTS) != 0u) gw->latched &= HYCOL_GW_FAULT_TABLES;
      if ((flags & HYCOL_HOST_ARM) != 0u && ready_to_arm(gw, now)) gw->state = HYCOL_GW_ARMED;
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
  if (gw->state == HYCOL_GW_BOOT || !gw->joint[j].seen) {
    out.stop = true;
    return out;
  }
  const bool fresh = gw->state_ok[j];
  float tau;
  if (gw->state == HYCOL_GW_ARMED && fresh) {
    const hycol_host_joint_command h = hycol_host_joint_from_counts(&gw->command[HYCOL_HOST_COUNTS_PER_JOINT * j]);
    out.q = h.q;
    out.v = h.v;
    /* An additive safety torque cannot stop a PD pull stronger than what
     * the torque limit leaves it: a pull into the joint's closest active
     * pair has its stiffness (first limited to what the drive carries)
     * scaled by the joint's clearance, d / d0, to none at contact
     * (docs/gateway.md, "Stiffness near a collision"). */
    float kp = h.kp;
    if (gw->model_evaluated && !gw->safety_off && (h.q - gw->q_hat[j]) * gw->data.away[j] < 0.0f) {
      const float kp_max = gw->factors[m].kp_max;
      kp = (kp < kp_max ? kp : kp_max) * gw->data.clearance[j];
    }
    out.kp = kp;
    out.kd = h.kd;
    tau = gw->tau_safety[j] + h.tau;
  } else {
    /* SAFE's damping, on the drive's own measurement (MIT kp 0; moteus
     * "hold the current position"). Also for a joint whose replies are
     * lost, not necessarily its commands: damping needs no state from the
     * gateway and slows a joint that a stop would let coast; but no safety
     * torque, the model's view of that joint being stale. */
    out.q = gw->joint[j].q;
    out.hold = true;
    out.kd = c->kd_safe;
    tau = fresh ? gw->tau_safety[j] : 0.0f;
  }
  out.tau = is_finite(tau) ? clampf(tau, -mo->torque_limit, mo->torque_limit) : 0.0f;
  return out;
}

/* The frame for motor m, or NULL when its encoder refused the command. */
static const hycol_can_frame* encode_mit(hycol_gateway* gw, uint32_t m, const joint_command* jc, hycol_can_frame* f) {
  const hycol_gw_motor* mo = &gw->config->motors[m];
  int32_t r;
  if (jc->stop) {
    gw->motor_mode[m] = false;
    r = hycol_mit_encode_special(mo->id, HYCOL_MIT_EXIT_MOTOR_MODE, f);
  } else if (!gw->motor_mode[m]) {
    gw->motor_mode[m] = true;
    r = hycol_mit_encode_special(mo->id, HYCOL_MIT_ENTER_MOTOR_MODE, f);
  } else {
    const hycol_gw_motor_factors* k = &gw->factors[m];
    hycol_mit_command mc;
    /* SAFE has kp = 0, so the position (the last measured) only keeps the
     * frame in range. */
    mc.position = (jc->q - mo->zero_offset) * k->q_to_motor;
    mc.velocity = jc->v * k->q_to_motor;
    mc.kp = jc->kp * k->kp_to_motor;
    mc.kd = jc->kd * k->kd_to_motor;
    mc.torque = jc->tau * k->tau_to_motor;
    r = hycol_mit_encode_command_prevalidated(&mo->mit, mo->id, &mc, f);
  }
  return r == HYCOL_CAN_OK ? f : NULL;
}

/* A position command fills the motor's prepared frame in place (its layout
 * never changes); a stop is encoded into f. */
static const hycol_can_frame* encode_moteus(hycol_gateway* gw, uint32_t m, const joint_command* jc, hycol_can_frame* f) {
  const hycol_gw_config* c = gw->config;
  const hycol_gw_motor* mo = &c->motors[m];
  if (jc->stop) {
    const hycol_moteus_address addr = {c->moteus_source, mo->id, 0u};
    return hycol_moteus_encode_stop(&addr, true, f) == HYCOL_CAN_OK ? f : NULL;
  }
  const hycol_gw_motor_factors* k = &gw->factors[m];
  hycol_moteus_position_command mc;
  mc.position = jc->hold ? __builtin_nanf("") : (jc->q - mo->zero_offset) * k->q_to_motor;
  mc.velocity = jc->v * k->q_to_motor;
  mc.feedforward_torque = jc->tau * k->tau_to_motor;
  if (jc->hold) {
    /* moteus caps the kd scale at the kp scale: both at the damping fraction. */
    mc.kp_scale = c->damping_fraction;
    mc.kd_scale = c->damping_fraction;
  } else {
    /* Host gains per rad at the joint over the drive's per rev at the motor. */
    mc.kp_scale = clampf(jc->kp * k->kp_to_motor, 0.0f, 1.0f);
    mc.kd_scale = clampf(jc->kd * k->kd_to_motor, 0.0f, 1.0f);
  }
  mc.watchdog_timeout = gw->moteus_watchdog_s;
  hycol_moteus_position_layout* layout = &gw->moteus_command[m];
  return hycol_moteus_fill_position(layout, &mc) == HYCOL_CAN_OK ? &layout->frame : NULL;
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

/* Each motor's first command is due at its phase: the motors of a bus
 * spread evenly over their period (a bus never gets two exchanges at once
 * while it has time for them apart), the buses one tick apart. Periods and
 * phases are whole ticks (hycol busplan). */
static void start_schedule(hycol_gateway* gw, uint32_t now) {
  const hycol_gw_config* c = gw->config;
  uint32_t bus_rank = 0;
  for (uint8_t bus = 0; bus < c->bus_count; ++bus) {
    const uint32_t count = gw->bus_motor_count[bus];
    if (bus == c->host_bus || count == 0u) continue;
    for (uint32_t k = 0; k < count; ++k) {
      const uint32_t m = gw->bus_motor[bus][k];
      const uint32_t period_ticks = c->motors[m].period_us / c->tick_us; /* >= 1 (hycol_gw_config_check) */
      gw->next_send_us[m] = now + ((k * period_ticks) / count + bus_rank) % period_ticks * c->tick_us;
    }
    ++bus_rank;
  }
  /* The due order: an insertion sort of at most HYCOL_GW_MAX_MOTORS, once. */
  const uint32_t motors = c->motor_count;
  for (uint32_t m = 0; m < motors; ++m) {
    uint32_t k = m;
    for (; k > 0u && (int32_t)(gw->next_send_us[gw->due_order[k - 1u]] - gw->next_send_us[m]) > 0; --k)
      gw->due_order[k] = gw->due_order[k - 1u];
    gw->due_order[k] = (uint8_t)m;
  }
  gw->due_head = 0u;
  gw->schedule_started = true;
}

/* Motor m's next due time moved on: it leaves the front of the due order
 * and goes back in after every motor due no later (first come, first
 * served), walking from the back: no step at all when the periods are
 * equal, at most one per other motor. */
static void reschedule(hycol_gateway* gw, uint32_t m) {
  const uint32_t n = gw->config->motor_count;
  uint8_t* order = gw->due_order;
  uint32_t at = gw->due_head; /* the slot m leaves; it becomes the ring's last */
  gw->due_head = (uint8_t)(at + 1u < n ? at + 1u : 0u);
  for (uint32_t steps = 1u; steps < n; ++steps) {
    const uint32_t before = at > 0u ? at - 1u : n - 1u;
    if ((int32_t)(gw->next_send_us[order[before]] - gw->next_send_us[m]) <= 0) break;
    order[at] = order[before];
    at = before;
  }
  order[at] = (uint8_t)m;
}

/* One motor command per tick, on its bus: of the motors due, the one due
 * longest (first come, first served: the front of the due order). The motors' rates sum to at most one
 * command per tick (hycol_gw_config_check), so no motor waits for more than
 * the others' commands that were due before it, and each keeps its phase. */
static void send_motor(hycol_gateway* gw, const hycol_board* b, uint32_t now) {
  const hycol_gw_config* c = gw->config;
  const uint32_t m = gw->due_order[gw->due_head];
  /* Modulo 2^32 (times within 2^31 µs of now: the periods are capped,
   * hycol_gw_config_check, and a long gap restarts the schedule,
   * hycol_gw_tick): negative, not yet due. Half a tick early counts as due: a
   * tick whose clock reads a little early still sends on its phase. */
  if ((int32_t)(now + gw->config->tick_us / 2u - gw->next_send_us[m]) < 0) return;
  const hycol_gw_motor* mo = &c->motors[m];
  const joint_command jc = command_for(gw, m);
  hycol_can_frame f;
  const hycol_can_frame* out = mo->protocol == HYCOL_GW_MIT ? encode_mit(gw, m, &jc, &f) : encode_moteus(gw, m, &jc, &f);
  if (out == NULL) {
    /* Every value was checked or clamped: an encoder error is a bug or
     * corrupt configuration, and the motor gets nothing rather than a guess. */
    fault(gw, HYCOL_GW_FAULT_MODEL);
  } else {
    gw->tau_sent[mo->joint] = jc.stop ? 0.0f : jc.tau;
    send(gw, b, mo->bus, out);
  }
  gw->next_send_us[m] += mo->period_us;
  /* A period or more behind (ticks were lost): start again from now rather
   * than send back to back. */
  if ((int32_t)(now - gw->next_send_us[m]) >= 0) gw->next_send_us[m] = now + mo->period_us;
  reschedule(gw, m);
}

/* True when it sent a frame. Written straight into the frame: no state
 * struct in between. */
static bool send_host_state(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  if (now < gw->next_state_us) return false;
  const uint32_t joints = c->motor_count;
  const uint32_t frames = (joints + HYCOL_HOST_JOINTS_PER_FRAME - 1u) / HYCOL_HOST_JOINTS_PER_FRAME;
  const uint32_t first = (uint32_t)gw->state_frame * HYCOL_HOST_JOINTS_PER_FRAME;
  const uint32_t count = joints - first < HYCOL_HOST_JOINTS_PER_FRAME ? joints - first : HYCOL_HOST_JOINTS_PER_FRAME;
  hycol_can_frame f;
  hycol_host_state_header(&f, c->host_state_id, (uint8_t)first, (uint8_t)count, (uint8_t)gw->state,
                          gw->command_sequence, gw->latched);
  for (uint32_t k = 0; k < count; ++k) {
    const hycol_gw_joint_state* js = &gw->joint[first + k];
    const uint64_t age = now - js->time_us;
    /* A joint never heard from: "no value" counts (init) and the largest age. */
    hycol_host_state_joint_counts(&f, k, js->host,
                                  !js->seen || age > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)age);
  }
  send(gw, b, c->host_bus, &f);
  gw->state_frame = (uint8_t)(gw->state_frame + 1u < frames ? gw->state_frame + 1u : 0u);
  /* Keep the phase (a frame sent a tick late does not delay the next), and
   * start again from now when a whole period behind. */
  const uint64_t step = c->state_period_us / frames;
  gw->next_state_us += step;
  if (gw->next_state_us + step <= now) gw->next_state_us = now + step;
  return true;
}

/* Telemetry (docs/can.md): state, faults, counters, and per class the
 * smallest distance and its pair. Spread over ticks, one step a tick: the
 * search over the pairs, HYCOL_GW_TELEMETRY_PAIRS_PER_TICK at a time (the
 * distances of a few consecutive ticks, a few hundred µs apart), then the
 * frame filled, then sent. True when this tick did a step. */
static bool send_telemetry(hycol_gateway* gw, const hycol_board* b, uint64_t now) {
  const hycol_gw_config* c = gw->config;
  hycol_can_frame* f = &gw->telemetry;
  if (gw->telemetry_step == 2u) {
    send(gw, b, c->host_bus, f);
    gw->telemetry_step = 0u;
    return true;
  }
  if (gw->telemetry_step == 0u) {
    if (now < gw->next_telemetry_us) return false;
    gw->next_telemetry_us += c->telemetry_period_us; /* the phase kept, as for the state frames */
    if (gw->next_telemetry_us + c->telemetry_period_us <= now) gw->next_telemetry_us = now + c->telemetry_period_us;
    gw->telemetry_step = 1u;
    gw->telemetry_pair = 0u;
    gw->telemetry_valid = true;
    gw->telemetry_at[0] = gw->telemetry_at[1] = 0xFFu;
  }
  const hycol_gw_model* model = gw->model;
  const uint32_t capsules = model->capsule_pair_count, pairs = capsules + model->joint_space_pair_count;
  const uint32_t from = gw->telemetry_pair;
  const uint32_t to = pairs - from > HYCOL_GW_TELEMETRY_PAIRS_PER_TICK ? from + HYCOL_GW_TELEMETRY_PAIRS_PER_TICK : pairs;
  gw->telemetry_valid = gw->telemetry_valid && gw->model_evaluated;
  const uint32_t bounds[3] = {0u, capsules, pairs};
  for (uint32_t k = 0; k < 2u; ++k) {
    const uint32_t lo = from > bounds[k] ? from : bounds[k], hi = to < bounds[k + 1u] ? to : bounds[k + 1u];
    float best = 0.0f;
    const uint8_t at = lo < hi ? closest_pair(gw->data.distance, lo, hi, &best) : 0xFFu;
    if (at != 0xFFu && (gw->telemetry_at[k] == 0xFFu || best < gw->telemetry_best[k])) {
      gw->telemetry_at[k] = at;
      gw->telemetry_best[k] = best;
    }
  }
  gw->telemetry_pair = (uint8_t)to;
  if (to < pairs) return true;
  memset(f, 0, sizeof *f);
  f->id = c->telemetry_id;
  f->len = HYCOL_CAN_MAX_LEN;
  f->flags = (uint8_t)(HYCOL_CAN_FD | HYCOL_CAN_BRS | (f->id > 0x7FFu ? HYCOL_CAN_EXTENDED : 0u));
  f->data[0] = (uint8_t)gw->state;
  f->data[1] = gw->model_evaluated ? gw->data.active_count : 0u;
  put_u32(f->data + 4, gw->latched);
  put_u32(f->data + 8, gw->ticks);
  put_u32(f->data + 12, gw->deadline_misses);
  for (uint32_t k = 0; k < 2u; ++k) {
    const uint8_t at = gw->telemetry_valid ? gw->telemetry_at[k] : 0xFFu;
    put_i16(f->data + 16 + 4 * k, at == 0xFFu ? __builtin_nanf("") : gw->telemetry_best[k], 1e-4f);
    f->data[18 + 4 * k] = at;
  }
  for (uint32_t k = 0; k < HYCOL_GW_FAULT_KINDS; ++k) put_u32(f->data + 24 + 4 * k, gw->fault_count[k]);
  gw->telemetry_step = 2u;
  return true;
}

void hycol_gw_tick(hycol_gateway* gw, const hycol_board* b) {
  const uint64_t now = b->now_us(b->context);
  const uint64_t gap = now - gw->last_tick_us;
  if (gw->ticks > 0u && gap > 2u * (uint64_t)gw->config->tick_us) ++gw->deadline_misses;
  if (gw->ticks > 0u && gap > (uint64_t)gw->config->reply_timeout_us) {
    /* A gap longer than any state may age (a stopped clock, a debugger):
     * every state is stale, whatever its 32-bit age says, and the motors'
     * phases start again from now. */
    for (uint32_t j = 0; j < gw->config->motor_count; ++j) gw->joint[j].stale = true;
    gw->schedule_started = false;
  }
  gw->last_tick_us = now;
  ++gw->ticks;
  if (!gw->schedule_started) start_schedule(gw, (uint32_t)now);
  receive_motors(gw, b, now);
  const bool host_read = receive_host_bus(gw, b, now);
  update_joints(gw, now);
  evaluate_model(gw);
  step_state(gw, now);
  send_motor(gw, b, (uint32_t)now);
  /* One frame on the host bus per tick (receive_host_bus): a 64-byte FD
   * frame takes longer than a tick (about 140 µs at 1 / 5 Mbit/s), so a
   * second would only queue. Telemetry's steps wait for ticks without a
   * state frame. */
  if (!host_read && !send_host_state(gw, b, now)) (void)send_telemetry(gw, b, now);
  b->fault_output(b->context, gw->state != HYCOL_GW_ARMED);
  b->watchdog_kick(b->context);
}

void hycol_gw_set_safety_torque(hycol_gateway* gw, bool enabled) {
  if (gw != NULL) gw->safety_off = !enabled;
}
