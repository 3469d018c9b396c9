#include "hycol/loop/gateway_config.h"

#include <stddef.h>
#include <string.h>

#include "finite.h"

#include "hycol/crc_stream.h"


static bool bus_ok(const hycol_gw_bus* b) {
  return b->name != NULL && b->name[0] != '\0' && b->bitrate > 0u && b->data_bitrate >= b->bitrate && b->fd <= 1u &&
         (b->fd == 1u || b->data_bitrate == b->bitrate);
}

static bool motor_ok(const hycol_gw_config* c, const hycol_gw_motor* mo, uint32_t joint_count) {
  if (mo->joint >= joint_count || mo->bus >= c->bus_count || mo->bus == c->host_bus || mo->protocol > HYCOL_GW_MOTEUS ||
      (mo->direction != 1.0f && mo->direction != -1.0f) || !is_finite(mo->zero_offset) ||
      !is_finite(mo->gear_ratio) || !(mo->gear_ratio > 0.0f) || !is_finite(mo->torque_limit) ||
      !(mo->torque_limit > 0.0f) || mo->period_us < c->tick_us || mo->period_us > HYCOL_GW_MAX_PERIOD_US)
    return false;
  if (mo->protocol == HYCOL_GW_MOTEUS)
    return mo->id <= 0x7Fu && c->buses[mo->bus].fd == 1u && is_finite(mo->moteus_kp) && mo->moteus_kp > 0.0f &&
           is_finite(mo->moteus_kd) && mo->moteus_kd > 0.0f;
  /* The codec's own check: the gateway then skips it on every frame
   * (hycol_mit_*_prevalidated). */
  return mo->id != 0u && hycol_mit_ranges_valid(&mo->mit);
}

int32_t hycol_gw_config_check(const hycol_gw_config* c, uint32_t joint_count) {
  if (c == NULL) return HYCOL_GW_ERR_ARGUMENT;
  if (c->motor_count == 0u || c->motor_count > HYCOL_GW_MAX_MOTORS || c->motor_count != joint_count ||
      c->bus_count < 2u || c->bus_count > HYCOL_GW_MAX_BUSES || c->host_bus >= c->bus_count || c->tick_us == 0u ||
      c->host_timeout_us == 0u || c->reply_timeout_us == 0u || c->reply_timeout_us > HYCOL_GW_MAX_PERIOD_US ||
      c->max_extrapolation_us > c->reply_timeout_us || c->state_period_us < c->tick_us ||
      c->telemetry_period_us < c->tick_us || c->rearm_ticks == 0u || !is_finite(c->kd_safe) || c->kd_safe < 0.0f ||
      !(c->damping_fraction >= 0.0f && c->damping_fraction <= 1.0f) || c->moteus_source > 0x7Fu)
    return HYCOL_GW_ERR_CONFIG;
  for (uint32_t b = 0; b < c->bus_count; ++b)
    if (!bus_ok(&c->buses[b])) return HYCOL_GW_ERR_CONFIG;
  if (c->buses[c->host_bus].fd != 1u) return HYCOL_GW_ERR_CONFIG;
  uint32_t joints_seen = 0;
  /* Commands per tick in millionths, each rounded down: the most the
   * rounding can hide is a millionth per motor. */
  uint64_t commands_ppm = 0;
  for (uint32_t m = 0; m < c->motor_count; ++m) {
    const hycol_gw_motor* mo = &c->motors[m];
    if (!motor_ok(c, mo, joint_count) || (joints_seen & (1u << mo->joint)) != 0u) return HYCOL_GW_ERR_CONFIG;
    joints_seen |= 1u << mo->joint;
    for (uint32_t k = 0; k < m; ++k)
      if (c->motors[k].bus == mo->bus && c->motors[k].id == mo->id) return HYCOL_GW_ERR_CONFIG;
    /* The servo's watchdog, four reply timeouts, is an int16 of ms (±32.767 s). */
    if (mo->protocol == HYCOL_GW_MOTEUS && c->reply_timeout_us > 8191750u) return HYCOL_GW_ERR_CONFIG;
    commands_ppm += (uint64_t)c->tick_us * 1000000u / mo->period_us;
  }
  /* The gateway sends one motor command per tick (docs/gateway.md, "Work
   * per tick"): the motors' rates sum to at most 95 % of the tick rate, a
   * slot in twenty free for catching up after a late tick. */
  if (commands_ppm > 950000u) return HYCOL_GW_ERR_CONFIG;
  return 0;
}

uint32_t hycol_gw_config_crc32(const hycol_gw_config* c) {
  if (c == NULL) return 0u;
  const uint32_t buses = c->bus_count < HYCOL_GW_MAX_BUSES ? c->bus_count : HYCOL_GW_MAX_BUSES;
  const uint32_t motors = c->motor_count < HYCOL_GW_MAX_MOTORS ? c->motor_count : HYCOL_GW_MAX_MOTORS;
  uint32_t crc = 0u;
  crc = crc_u8(crc, c->motor_count);
  crc = crc_u8(crc, c->bus_count);
  crc = crc_u8(crc, c->host_bus);
  crc = crc_u8(crc, c->moteus_source);
  for (uint32_t b = 0; b < buses; ++b) {
    const hycol_gw_bus* bus = &c->buses[b];
    crc = crc_string(crc, bus->name);
    crc = crc_u32(crc, bus->bitrate);
    crc = crc_u32(crc, bus->data_bitrate);
    crc = crc_u8(crc, bus->fd);
  }
  for (uint32_t m = 0; m < motors; ++m) {
    const hycol_gw_motor* mo = &c->motors[m];
    crc = crc_u8(crc, mo->joint);
    crc = crc_u8(crc, mo->bus);
    crc = crc_u8(crc, mo->id);
    crc = crc_u8(crc, mo->protocol);
    const float mit[8] = {mo->mit.p_min,  mo->mit.p_max,  mo->mit.v_min, mo->mit.v_max,
                          mo->mit.kp_max, mo->mit.kd_max, mo->mit.t_min, mo->mit.t_max};
    for (uint32_t k = 0; k < 8u; ++k) crc = crc_f32(crc, mit[k]);
    crc = crc_u8(crc, (uint8_t)mo->mit.reply);
    const float rest[6] = {mo->moteus_kp, mo->moteus_kd, mo->direction, mo->zero_offset, mo->gear_ratio, mo->torque_limit};
    for (uint32_t k = 0; k < 6u; ++k) crc = crc_f32(crc, rest[k]);
    crc = crc_u32(crc, mo->period_us);
  }
  const uint32_t words[9] = {c->host_command_id,  c->host_state_id,        c->telemetry_id,
                             c->tick_us,          c->host_timeout_us,      c->reply_timeout_us,
                             c->max_extrapolation_us, c->state_period_us, c->telemetry_period_us};
  for (uint32_t k = 0; k < 9u; ++k) crc = crc_u32(crc, words[k]);
  crc = crc_f32(crc, c->kd_safe);
  crc = crc_f32(crc, c->damping_fraction);
  crc = crc_u32(crc, c->rearm_ticks);
  crc = crc_string(crc, c->content_hash);
  return crc;
}

int32_t hycol_gw_config_verify(const hycol_gw_config* c, const hycol_model_info* info) {
  if (c == NULL || info == NULL) return HYCOL_GW_ERR_ARGUMENT;
  if (hycol_gw_config_crc32(c) != c->crc32) return HYCOL_GW_ERR_CRC;
  const char* mine = c->content_hash;
  const char* theirs = info->content_hash;
  if (mine == NULL || theirs == NULL) return HYCOL_GW_ERR_HASH;
  uint32_t n = 0;
  while (n < HYCOL_MAX_NAME_LENGTH && mine[n] != '\0' && mine[n] == theirs[n]) ++n;
  if (n == HYCOL_MAX_NAME_LENGTH || mine[n] != theirs[n]) return HYCOL_GW_ERR_HASH;
  return 0;
}
