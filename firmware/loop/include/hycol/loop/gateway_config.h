/* The gateway's configuration: its buses, one motor driver per joint, the
 * host link, timeouts and the safe state. Constant (in flash): `hycol
 * generate` writes it from the robot config's `can:` section (docs/can.md)
 * as hycol_<robot>_gateway, beside the model tables and under their content
 * hash; the gateway checks it at init (hycol_gw_config_check) and its CRC-32
 * and hash at BOOT (hycol_gw_config_verify).
 *
 * Units: joint side unless a field says motor side; times in µs. */
#ifndef HYCOL_LOOP_GATEWAY_CONFIG_H
#define HYCOL_LOOP_GATEWAY_CONFIG_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/mit.h"
#include "hycol/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HYCOL_GW_MAX_MOTORS 12
#define HYCOL_GW_MAX_BUSES 4

typedef enum { HYCOL_GW_MIT = 0, HYCOL_GW_MOTEUS = 1 } hycol_gw_protocol;

typedef struct {
  const char* name;      /* the config's bus name ("can0", "host"): the board maps it to its controller */
  uint32_t bitrate;      /* nominal (arbitration) bit rate, bit/s */
  uint32_t data_bitrate; /* FD data phase, bit/s; == bitrate on a classic bus */
  uint8_t fd;            /* 1: CAN FD, with bit-rate switch when data_bitrate > bitrate */
} hycol_gw_bus;

typedef struct {
  uint8_t joint;    /* the model's q index */
  uint8_t bus;      /* 0..bus_count-1, not the host bus */
  uint8_t id;       /* MIT motor id / moteus servo id */
  uint8_t protocol; /* hycol_gw_protocol */
  hycol_mit_ranges mit; /* MIT: the motor model's ranges (motor side) */
  float moteus_kp, moteus_kd; /* moteus: the drive's configured servo.pid_position kp (N·m/rev) and kd
                                 (N·m·s/rev), motor side: the relayed scales are the host's gains over these */
  float direction;   /* +1 or -1: joint = direction · motor / gear_ratio + zero_offset */
  float zero_offset; /* rad */
  float gear_ratio;  /* motor turns per joint turn, > 0 */
  float torque_limit;   /* N·m at the joint, > 0 */
  uint32_t period_us;   /* command period (hycol busplan) */
} hycol_gw_motor;

typedef struct {
  uint8_t motor_count;
  uint8_t bus_count; /* motor buses plus the host bus */
  uint8_t host_bus;
  uint8_t moteus_source; /* this gateway's moteus source id */
  hycol_gw_bus buses[HYCOL_GW_MAX_BUSES];
  hycol_gw_motor motors[HYCOL_GW_MAX_MOTORS];
  uint32_t host_command_id, host_state_id, telemetry_id;
  uint32_t tick_us;            /* 100 */
  uint32_t host_timeout_us;    /* host command freshness */
  uint32_t reply_timeout_us;   /* driver state freshness */
  uint32_t max_extrapolation_us; /* the extrapolation q + v·age stops growing past it */
  uint32_t state_period_us;    /* host state frames */
  uint32_t telemetry_period_us;
  float kd_safe;          /* MIT SAFE damping, N·m·s/rad at the joint */
  float damping_fraction; /* moteus SAFE kp and kd scale, 0..1 */
  uint32_t rearm_ticks;
  const char* content_hash; /* the model tables' (hycol_model_info.content_hash): generated together */
  uint32_t crc32;           /* hycol_gw_config_crc32 of everything above */
} hycol_gw_config;

/* Errors (the configuration is refused; the gateway must not run). */
/* The longest motor period and reply timeout: the tick's due times and ages
 * are 32-bit µs differences, good within 2^31 µs; 10 s leaves them far
 * inside it. */
#define HYCOL_GW_MAX_PERIOD_US 10000000u

#define HYCOL_GW_ERR_ARGUMENT (-1)
#define HYCOL_GW_ERR_CONFIG (-2)
#define HYCOL_GW_ERR_CRC (-3)  /* crc32 is not the configuration's */
#define HYCOL_GW_ERR_HASH (-4) /* content_hash is not the model's: tables and configuration of different generations */

/* Counts, indices and ranges: a joint per motor of a model with joint_count
 * joints, ids unique per bus, the host bus FD, periods from a tick to
 * HYCOL_GW_MAX_PERIOD_US and the motors' rates summing to at most 95 % of
 * one command per tick, the reply timeout at most HYCOL_GW_MAX_PERIOD_US and
 * the extrapolation within it, every float finite. 0 or HYCOL_GW_ERR_ARGUMENT / HYCOL_GW_ERR_CONFIG. */
int32_t hycol_gw_config_check(const hycol_gw_config* config, uint32_t joint_count);

/* CRC-32 (the zlib crc32, as the model tables') of the configuration's
 * canonical serialisation, little-endian, floats as IEEE-754 bits:
 *   u8 motor_count, bus_count, host_bus, moteus_source
 *   buses[bus_count]: name's bytes and its terminating 0, u32 bitrate, u32 data_bitrate, u8 fd
 *   motors[motor_count]: u8 joint, bus, id, protocol;
 *     mit p_min, p_max, v_min, v_max, kp_max, kd_max, t_min, t_max, u8 mit.reply;
 *     moteus_kp, moteus_kd, direction, zero_offset, gear_ratio, torque_limit, u32 period_us
 *   u32 host_command_id, host_state_id, telemetry_id, tick_us, host_timeout_us,
 *       reply_timeout_us, max_extrapolation_us, state_period_us, telemetry_period_us
 *   kd_safe, damping_fraction, u32 rearm_ticks
 *   content_hash's bytes and its terminating 0
 * Counts beyond capacity are clamped, so a corrupt count cannot run away. */
uint32_t hycol_gw_config_crc32(const hycol_gw_config* config);

/* At BOOT: crc32 is the configuration's and content_hash the model's (its
 * info: float and fixed-point tables share it).
 * 0, HYCOL_GW_ERR_ARGUMENT, HYCOL_GW_ERR_CRC or HYCOL_GW_ERR_HASH. */
int32_t hycol_gw_config_verify(const hycol_gw_config* config, const hycol_model_info* info);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_LOOP_GATEWAY_CONFIG_H */
