#include "driver.hpp"

#include <algorithm>
#include <cmath>

namespace hycol::motorsim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

}  // namespace

SimulatedDriver::SimulatedDriver(const hycol_gw_motor& motor, std::uint8_t host_source, std::uint32_t mit_timeout_us)
    : motor_(motor), host_source_(host_source), mit_timeout_us_(mit_timeout_us) {}

double SimulatedDriver::motor_position(double q) const {
  const double rad = motor_.direction * (q - motor_.zero_offset) * motor_.gear_ratio;
  return motor_.protocol == HYCOL_GW_MOTEUS ? rad / kTwoPi : rad;
}

double SimulatedDriver::motor_velocity(double v) const {
  const double rad = motor_.direction * v * motor_.gear_ratio;
  return motor_.protocol == HYCOL_GW_MOTEUS ? rad / kTwoPi : rad;
}

double SimulatedDriver::motor_torque(double q, double v) const {
  const double p = motor_position(q), w = motor_velocity(v);
  switch (mode_) {
    case Mode::Active: return kp_ * (hold_ ? 0.0 : position_ref_ - p) + kd_ * (velocity_ref_ - w) + feedforward_;
    case Mode::TimedOut: return -static_cast<double>(motor_.moteus_kd) * w;  // moteus: zero velocity
    case Mode::Off:
    case Mode::Stopped: return 0.0;
  }
  return 0.0;
}

// MIT: the driver's torque range; moteus: the joint limit at the motor (the
// drive's own maximum is not in the gateway's configuration).
double SimulatedDriver::saturate(double tau) const {
  if (motor_.protocol == HYCOL_GW_MIT) return std::clamp(tau, double(motor_.mit.t_min), double(motor_.mit.t_max));
  const double limit = motor_.torque_limit / motor_.gear_ratio;
  return std::clamp(tau, -limit, limit);
}

double SimulatedDriver::joint_torque(std::uint64_t now_us, double q, double v) {
  // A command stamped later than now_us (a caller asking for an earlier
  // time than its last delivery) is fresh, not a wrapped age.
  const std::uint64_t since = now_us > last_command_us_ ? now_us - last_command_us_ : 0;
  if (mode_ == Mode::Active) {
    if (motor_.protocol == HYCOL_GW_MIT && since > mit_timeout_us_) mode_ = Mode::Off;
    if (motor_.protocol == HYCOL_GW_MOTEUS && watchdog_us_ != 0 && since > watchdog_us_) mode_ = Mode::TimedOut;
  }
  return motor_.direction * saturate(motor_torque(q, v)) * motor_.gear_ratio;
}

bool SimulatedDriver::receive(const hycol_can_frame& f, std::uint64_t now_us, double q, double v,
                              hycol_can_frame* reply, bool* has_reply) {
  *has_reply = false;
  if (motor_.protocol == HYCOL_GW_MIT) {
    if ((f.flags & HYCOL_CAN_FD) != 0 || f.id != motor_.id) return false;
    hycol_mit_special which;
    if (hycol_mit_decode_special(&f, &which) == HYCOL_CAN_OK) {
      if (which == HYCOL_MIT_ENTER_MOTOR_MODE) {
        mode_ = Mode::Active;
        kp_ = kd_ = feedforward_ = velocity_ref_ = 0;
        position_ref_ = motor_position(q);
      } else if (which == HYCOL_MIT_EXIT_MOTOR_MODE) {
        mode_ = Mode::Off;
      }
    } else {
      hycol_mit_command c;
      if (hycol_mit_decode_command(&motor_.mit, &f, &c) != HYCOL_CAN_OK) {
        ++ignored_;
        return false;
      }
      if (mode_ == Mode::Off) {
        ++ignored_;  // the firmware ignores commands outside motor mode, but answers
      } else {
        position_ref_ = c.position;
        velocity_ref_ = c.velocity;
        kp_ = c.kp;
        kd_ = c.kd;
        feedforward_ = c.torque;
      }
    }
    last_command_us_ = now_us;
    ++commands_;
    hycol_mit_reply r{};
    r.motor_id = motor_.id;
    r.position = static_cast<float>(motor_position(q));
    r.velocity = static_cast<float>(motor_velocity(v));
    r.torque = static_cast<float>(saturate(motor_torque(q, v)));
    *has_reply = hycol_mit_encode_reply(&motor_.mit, &r, reply) == HYCOL_CAN_OK;
    return true;
  }
  // moteus: CAN FD, 29-bit, destination in the low byte.
  if ((f.flags & HYCOL_CAN_FD) == 0 || (f.id & 0x7Fu) != motor_.id) return false;
  hycol_moteus_command c;
  if (hycol_moteus_decode_command(&f, &c) != HYCOL_CAN_OK) {
    ++ignored_;
    return false;
  }
  if ((c.present & HYCOL_MOTEUS_CMD_HAS_MODE) != 0) {
    if (c.mode == HYCOL_MOTEUS_MODE_POSITION) {
      mode_ = Mode::Active;
      const hycol_moteus_position_command& p = c.position;
      hold_ = std::isnan(p.position);
      position_ref_ = hold_ ? 0.0 : p.position;
      velocity_ref_ = (c.present & HYCOL_MOTEUS_CMD_HAS_VELOCITY) ? p.velocity : 0.0;
      feedforward_ = (c.present & HYCOL_MOTEUS_CMD_HAS_FEEDFORWARD) ? p.feedforward_torque : 0.0;
      kp_ = motor_.moteus_kp * ((c.present & HYCOL_MOTEUS_CMD_HAS_KP_SCALE) ? p.kp_scale : 1.0);
      // moteus limits the kd scale to the kp scale.
      const double kd_scale = (c.present & HYCOL_MOTEUS_CMD_HAS_KD_SCALE) ? p.kd_scale : 1.0;
      const double kp_scale = (c.present & HYCOL_MOTEUS_CMD_HAS_KP_SCALE) ? p.kp_scale : 1.0;
      kd_ = motor_.moteus_kd * std::min(kd_scale, kp_scale);
      watchdog_us_ = (c.present & HYCOL_MOTEUS_CMD_HAS_WATCHDOG) && p.watchdog_timeout > 0
                         ? static_cast<std::uint64_t>(p.watchdog_timeout * 1e6)
                         : 0;
    } else if (c.mode == HYCOL_MOTEUS_MODE_STOPPED || c.mode == HYCOL_MOTEUS_MODE_BRAKE) {
      mode_ = Mode::Stopped;
    }
  }
  last_command_us_ = now_us;
  ++commands_;
  if (c.reply_requested && c.query) {
    hycol_moteus_reply r{};
    r.mode = mode_ == Mode::Active     ? HYCOL_MOTEUS_MODE_POSITION
             : mode_ == Mode::TimedOut ? HYCOL_MOTEUS_MODE_TIMEOUT
                                       : HYCOL_MOTEUS_MODE_STOPPED;
    // The reply's int16 registers saturate, as the drive's do (1e-4 rev,
    // 2.5e-4 rev/s, 0.01 N·m per count; the most negative count is NaN).
    r.position = static_cast<float>(std::clamp(motor_position(q), -3.2767, 3.2767));
    r.velocity = static_cast<float>(std::clamp(motor_velocity(v), -8.19175, 8.19175));
    r.torque = static_cast<float>(std::clamp(saturate(motor_torque(q, v)), -327.67, 327.67));
    r.voltage = 24.0f;
    r.temperature = 30.0f;
    const hycol_moteus_address addr = {motor_.id, host_source_, 0};
    *has_reply = hycol_moteus_encode_reply(&addr, &r, reply) == HYCOL_CAN_OK;
  }
  return true;
}

}  // namespace hycol::motorsim
