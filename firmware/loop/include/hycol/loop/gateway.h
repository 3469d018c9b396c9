/* The torque-safety gateway: one tick of the loop between the high-level
 * controller (host link, hycol/loop/host_link.h) and the motor drivers on
 * CAN (MIT mode or moteus, hycol/can/), with the hybrid collision model
 * (hycol/model.h) adding τ_safety to every relayed command.
 *
 * Each tick (100 µs): read one motor-bus and one host-bus frame, update joint states and the
 * host command, check every timeout, extrapolate the state (q + v·age),
 * evaluate the model, run the state machine, send the most overdue motor
 * command (one per tick, on its bus), a host state or telemetry frame when
 * due and no host frame was read, kick the watchdog. The work per tick is
 * bounded by design, not by what arrives (docs/gateway.md, "Work per tick"). Configuration (hycol_gw_config) is constant; everything that
 * changes is in hycol_gateway (model and data kept apart, as in the model
 * library). No heap, no recursion, every loop bounded by a capacity.
 *
 * States (docs/can.md, "State machine"):
 *   BOOT          model tables checked (structure, CRC-32), the configuration
 *                 verified (its CRC-32, the tables' content hash): WAIT_DRIVERS,
 *                 else SAFE with HYCOL_GW_FAULT_TABLES latched (never re-armed).
 *   WAIT_DRIVERS  every motor is commanded as in SAFE until each has answered
 *                 within its reply timeout for rearm_ticks ticks; then ARMED
 *                 on a host command with HYCOL_HOST_ARM and no latched fault.
 *   ARMED         every motor command is the host's with τ_ff + τ_safety,
 *                 clamped to the motor's torque limit. Any fault: SAFE.
 *   SAFE          damping with the safety torque while a joint's state is
 *                 valid (MIT kp 0, kd kd_safe; moteus position NaN, velocity
 *                 0, kp and kd scales damping_fraction); a joint whose state
 *                 is lost gets its protocol's stop (MIT exit motor mode,
 *                 moteus stop). HYCOL_HOST_CLEAR_FAULTS clears the latched
 *                 faults whose cause is gone; HYCOL_HOST_ARM re-arms once
 *                 none is latched and every driver has answered for
 *                 rearm_ticks ticks. */
#ifndef HYCOL_LOOP_GATEWAY_H
#define HYCOL_LOOP_GATEWAY_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"
#include "hycol/can/mit.h"
#include "hycol/can/moteus.h"
#include "hycol/loop/board.h"
#include "hycol/loop/gateway_config.h"
#include "hycol/loop/host_link.h"
#include "hycol/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Telemetry's closest pairs are found over a few ticks, this many pairs a
 * tick, so that no tick does the whole search (docs/gateway.md). */
#define HYCOL_GW_TELEMETRY_PAIRS_PER_TICK 16u
/* The resolutions of the gateway's moteus position command (hycol busplan
 * counts its frame from the same initialiser): int32 position and velocity
 * (±21,474 rev, ±21,474 rev/s), int16 feed-forward (±327 N·m), kp and kd
 * scales and watchdog (±32 s). */
#define HYCOL_GW_MOTEUS_FORMAT                                                                  \
  {HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT32, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, HYCOL_MOTEUS_INT16, \
   HYCOL_MOTEUS_INT16}

/* The model the gateway evaluates: the float tables, or, in a build with
 * HYCOL_GW_FIXED_POINT=1 (boards without an FPU: the cortex-m3 preset,
 * library hycol_fw_loop_q on the host), the fixed-point ones. The loop reads
 * the results through the float view `data` either way. */
#if defined(HYCOL_GW_FIXED_POINT) && HYCOL_GW_FIXED_POINT
typedef hycol_model_q hycol_gw_model;
#else
typedef hycol_model_f32 hycol_gw_model;
#endif

typedef enum { HYCOL_GW_BOOT = 0, HYCOL_GW_WAIT_DRIVERS = 1, HYCOL_GW_ARMED = 2, HYCOL_GW_SAFE = 3 } hycol_gw_state;

/* Latched fault bits; counters per bit in hycol_gateway.fault_count. */
enum {
  HYCOL_GW_FAULT_TABLES = 1u << 0,        /* tables or configuration failed their check at BOOT */
  HYCOL_GW_FAULT_HOST_TIMEOUT = 1u << 1,  /* host command older than host_timeout_us */
  HYCOL_GW_FAULT_HOST_INVALID = 1u << 2,  /* host frame malformed or out of range */
  HYCOL_GW_FAULT_REPLY_TIMEOUT = 1u << 3, /* a driver's state older than reply_timeout_us */
  HYCOL_GW_FAULT_REPLY_INVALID = 1u << 4, /* a driver reply malformed, non-finite or out of range */
  HYCOL_GW_FAULT_DRIVER = 1u << 5,        /* a driver reports a fault */
  HYCOL_GW_FAULT_MODEL = 1u << 6,         /* the model evaluation failed */
  HYCOL_GW_FAULT_SEND = 1u << 7,          /* a bus refused a frame (queue full, bus error) */
  HYCOL_GW_FAULT_RECEIVE = 1u << 8        /* a bus reported a receive error */
};
#define HYCOL_GW_FAULT_KINDS 9

typedef struct {
  float q, v, tau;       /* joint side, last reply */
  uint64_t time_us;      /* when it arrived */
  bool seen;             /* at least one reply since boot */
  bool stale;            /* no reply yet, or none within reply_timeout_us (the tick's ages are 32-bit
                            differences: a wrapped one never looks fresh) */
  hycol_host_joint_counts host; /* q, v, tau as the host state frame carries them (converted on arrival) */
} hycol_gw_joint_state;

/* Per motor, from its configuration (init): joint-side values times
 * *_to_motor are the motor's (rad for MIT, rev for moteus; the moteus gains
 * as fractions of the drive's), motor-side times *_from_motor the joint's. */
typedef struct {
  float q_to_motor, q_from_motor;     /* positions and velocities */
  float tau_to_motor, tau_from_motor; /* torques */
  float kp_to_motor, kd_to_motor;     /* gains */
  float kp_max;                       /* the largest joint-side kp the drive carries (MIT kp_max, moteus kp scale 1) */
} hycol_gw_motor_factors;

typedef struct {
  hycol_gw_state state;
  uint32_t latched;                          /* HYCOL_GW_FAULT_* */
  uint32_t fault_count[HYCOL_GW_FAULT_KINDS]; /* by bit index */
  uint32_t ticks;
  uint32_t deadline_misses; /* ticks that started more than two periods after the previous: counted, not a
                               fault (stale data trips the timeouts instead) */
  uint32_t frames_sent, frames_received, frames_dropped;
  uint64_t last_tick_us;
  const hycol_gw_config* config;
  const hycol_gw_model* model;
  hycol_data_f32 data; /* the model's results (the fixed-point build converts them into it) */
#if defined(HYCOL_GW_FIXED_POINT) && HYCOL_GW_FIXED_POINT
  hycol_data_q data_q;
#endif
  hycol_gw_joint_state joint[HYCOL_MAX_JOINTS];
  /* The host's commands as the frames carry them (5 counts a joint,
   * hycol_host_decode_command_counts): converted when relayed, one joint a
   * tick, not all six of a frame when it arrives. */
  int16_t command[HYCOL_MAX_JOINTS * HYCOL_HOST_COUNTS_PER_JOINT];
  uint64_t command_time_us[HYCOL_MAX_JOINTS];
  bool command_seen[HYCOL_MAX_JOINTS];
  bool commands_seen;          /* every joint's (receive_host) */
  uint64_t command_oldest_us;  /* the oldest joint command's time (receive_host) */
  uint8_t command_sequence;
  uint8_t pending_flags; /* host flags not yet acted on */
  float q_hat[HYCOL_MAX_JOINTS], v_hat[HYCOL_MAX_JOINTS];
  float tau_safety[HYCOL_MAX_JOINTS];
  bool model_evaluated; /* this tick: every joint had been heard from and the model ran */
  bool safety_off;      /* hycol_gw_set_safety_torque(gw, false): τ_safety not added */
  float tau_sent[HYCOL_MAX_JOINTS];   /* joint side, last command sent */
  uint32_t next_send_us[HYCOL_GW_MAX_MOTORS]; /* when the motor's next command is due (low 32 bits) */
  bool schedule_started; /* the motors' phases set (first tick) */
  /* The motors in the order they fall due (next_send_us, earliest first,
   * equal times in the order they became so), a ring from due_head. */
  uint8_t due_order[HYCOL_GW_MAX_MOTORS];
  uint8_t due_head;
  bool host_rx_last;     /* the last tick's host-bus work was a command frame read */
  /* Per tick, from the clock read at its start (update_joints): */
  bool state_ok[HYCOL_MAX_JOINTS];     /* seen, and no older than reply_timeout_us */
  bool host_fresh; /* every joint commanded, the oldest command no older than host_timeout_us */
  bool all_seen;                       /* every joint has been heard from since boot */
  bool all_fresh;                      /* every joint's state fresh (state_ok) */
  uint64_t last_fresh_since_us; /* the latest first reply after a joint was stale: if all_fresh, every joint
                                   has been fresh without a gap since */
  /* Per bus, from the configuration (init): its motors in configuration
   * order. */
  uint8_t bus_motor[HYCOL_GW_MAX_BUSES][HYCOL_GW_MAX_MOTORS];
  uint8_t bus_motor_count[HYCOL_GW_MAX_BUSES];
  uint8_t motor_bus[HYCOL_GW_MAX_BUSES]; /* the buses with motors, in order of their first motor */
  uint8_t motor_bus_count;
  uint8_t next_rx_bus; /* index in motor_bus of the bus read first next tick */
  uint8_t motor_by_id[HYCOL_GW_MAX_BUSES][256]; /* the motor with that id on that bus; 0xFF: none */
  hycol_gw_motor_factors factors[HYCOL_GW_MAX_MOTORS];
  bool motor_mode[HYCOL_GW_MAX_MOTORS];  /* MIT: motor mode entered */
  /* moteus: each motor's position command, laid out at init and refilled
   * with every command (hycol_moteus_prepare_position). */
  hycol_moteus_position_layout moteus_command[HYCOL_GW_MAX_MOTORS];
  float moteus_watchdog_s; /* the servo's own timeout: four reply timeouts */
  uint64_t next_state_us, next_telemetry_us;
  uint8_t state_frame; /* which host state frame goes next */
  /* Telemetry under way (send_telemetry): 0 none, 1 searching the pairs, 2
   * the frame ready to send; the search's progress and findings per class
   * (capsule, joint-space). */
  uint8_t telemetry_step;
  uint8_t telemetry_pair;
  bool telemetry_valid; /* the model ran in every tick of the search */
  uint8_t telemetry_at[2];
  float telemetry_best[2];
  hycol_can_frame telemetry;
} hycol_gateway;

/* Checks the configuration (hycol_gw_config_check against the model's joint
 * count) and resets `gw` to BOOT: 0, HYCOL_GW_ERR_ARGUMENT or
 * HYCOL_GW_ERR_CONFIG. */
int32_t hycol_gw_init(hycol_gateway* gw, const hycol_gw_config* config, const hycol_gw_model* model);

/* One tick at board->now_us(). */
void hycol_gw_tick(hycol_gateway* gw, const hycol_board* board);

/* The comparison runs of the soft-board only (hycol-softboard --safety off,
 * docs/softboard.md): relays the host's torques without τ_safety (the model
 * still runs, for telemetry). Init enables it; no MCU board calls this. */
void hycol_gw_set_safety_torque(hycol_gateway* gw, bool enabled);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_LOOP_GATEWAY_H */
