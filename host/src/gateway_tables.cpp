#include "hycol/gateway_tables.hpp"

#include <algorithm>
#include <cmath>

#include "hycol/error.hpp"

namespace hycol {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// A whole number of µs or bit/s.
std::uint32_t whole(double v) { return static_cast<std::uint32_t>(std::lround(v)); }

}  // namespace

hycol_gw_config GatewayTables::bound() const {
  hycol_gw_config c = config;
  for (std::size_t b = 0; b < bus_names.size(); ++b) c.buses[b].name = bus_names[b].c_str();
  c.content_hash = content_hash.c_str();
  c.crc32 = hycol_gw_config_crc32(&c);
  return c;
}

GatewayTables gateway_tables(const CanConfig& can, const CanPlan& plan, const std::vector<std::string>& joint_names,
                             const std::string& content_hash) {
  GatewayTables t;
  t.content_hash = content_hash;
  hycol_gw_config& c = t.config;
  c.motor_count = static_cast<std::uint8_t>(can.motors.size());
  c.bus_count = static_cast<std::uint8_t>(can.buses.size());
  for (std::size_t b = 0; b < can.buses.size(); ++b) {
    const CanBus& bus = can.buses[b];
    if (bus.name == can.host.bus) c.host_bus = static_cast<std::uint8_t>(b);
    t.bus_names.push_back(bus.name);
    c.buses[b].bitrate = whole(bus.bitrate);
    c.buses[b].data_bitrate = whole(bus.data_bitrate);
    c.buses[b].fd = bus.fd ? 1u : 0u;
  }
  c.moteus_source = static_cast<std::uint8_t>(can.moteus_source);
  for (std::size_t i = 0; i < can.motors.size(); ++i) {
    const CanMotor& m = can.motors[i];
    hycol_gw_motor& mo = c.motors[i];
    const auto joint = std::find(joint_names.begin(), joint_names.end(), m.joint);
    mo.joint = static_cast<std::uint8_t>(joint - joint_names.begin());
    mo.bus = static_cast<std::uint8_t>(can.find_bus(m.bus) - can.buses.data());  // parse_can_config checked it
    mo.id = static_cast<std::uint8_t>(m.id);
    if (m.protocol == CanProtocol::Mit) {
      mo.protocol = HYCOL_GW_MIT;
      mo.mit = {static_cast<float>(m.ranges.p_min),  static_cast<float>(m.ranges.p_max),
                static_cast<float>(m.ranges.v_min),  static_cast<float>(m.ranges.v_max),
                static_cast<float>(m.ranges.kp_max), static_cast<float>(m.ranges.kd_max),
                static_cast<float>(m.ranges.t_min),  static_cast<float>(m.ranges.t_max),
                m.ranges.reply_bytes == 8 ? HYCOL_MIT_REPLY_8 : HYCOL_MIT_REPLY_6};
    } else {
      mo.protocol = HYCOL_GW_MOTEUS;
      mo.mit.reply = HYCOL_MIT_REPLY_6;  // unused; a defined value for the CRC
      mo.moteus_kp = static_cast<float>(kTwoPi * m.kp);
      mo.moteus_kd = static_cast<float>(kTwoPi * m.kd);
    }
    mo.direction = static_cast<float>(m.direction);
    mo.zero_offset = static_cast<float>(m.zero_offset);
    mo.gear_ratio = static_cast<float>(m.gear_ratio);
    mo.torque_limit = static_cast<float>(m.torque_limit);
    mo.period_us = plan.motors[i].period_us;
  }
  c.host_command_id = can.host.command_id;
  c.host_state_id = can.host.state_id;
  c.telemetry_id = can.host.telemetry_id;
  c.tick_us = kGatewayTickUs;
  c.host_timeout_us = whole(can.host_stream_ms * 1e3);
  c.reply_timeout_us = whole(can.driver_reply_us);
  c.max_extrapolation_us = whole(can.max_extrapolation_us);
  c.state_period_us = plan.host.state_period_us;
  c.telemetry_period_us = plan.host.telemetry_period_us;
  c.kd_safe = static_cast<float>(can.kd_safe.value_or(0.0));
  c.damping_fraction = static_cast<float>(can.damping_fraction.value_or(0.0));
  c.rearm_ticks = static_cast<std::uint32_t>(can.rearm_ticks);

  const hycol_gw_config bound = t.bound();
  if (hycol_gw_config_check(&bound, static_cast<std::uint32_t>(joint_names.size())) != 0)
    throw InputError(can.file + ": can: the firmware refuses this configuration (hycol_gw_config_check) although " +
                     "the host's checks passed: please report it");
  return t;
}

}  // namespace hycol
