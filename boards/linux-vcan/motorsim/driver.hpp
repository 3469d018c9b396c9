// One simulated motor driver of hycol-motorsim (#8): it speaks its configured
// protocol on its bus (MIT mode or moteus, the codecs of firmware/can), runs
// PD + feed-forward as the real drive does, saturates, quantises as the wire
// format does (its replies are the codecs' frames), answers each command
// once, and when commands stop behaves as that drive does: the MIT firmware
// goes to zero torque, moteus's watchdog puts the servo in its timeout mode
// (zero velocity: damping only). Physics-free: the joint state comes from the
// caller (the rigid-body simulation) and the joint torque goes back to it.
#pragma once

#include <cstdint>

extern "C" {
#include "hycol/can/mit.h"
#include "hycol/can/moteus.h"
#include "hycol/loop/gateway_config.h"
}

namespace hycol::motorsim {

class SimulatedDriver {
 public:
  enum class Mode { Off, Active, Stopped, TimedOut };

  // `motor` as the gateway's configuration gives it (protocol, id, ranges,
  // drive gains, direction, zero offset, gear ratio); `host_source` the
  // moteus id replies go to; `mit_timeout_us` the MIT firmware's command
  // timeout (moteus uses the watchdog each command carries).
  SimulatedDriver(const hycol_gw_motor& motor, std::uint8_t host_source, std::uint32_t mit_timeout_us);

  // A frame on the driver's bus at joint state (q, v). True when it was a
  // command to this driver; then *reply is its answer when it gives one
  // (always for MIT, when the id asks for it for moteus). Malformed or
  // foreign frames are ignored (counted in ignored()).
  bool receive(const hycol_can_frame& frame, std::uint64_t now_us, double q, double v, hycol_can_frame* reply,
               bool* has_reply);

  // The torque the drive applies at the joint (N·m) at joint state (q, v),
  // after the timeouts due at now_us.
  double joint_torque(std::uint64_t now_us, double q, double v);

  Mode mode() const { return mode_; }
  std::uint32_t commands() const { return commands_; }
  std::uint32_t ignored() const { return ignored_; }
  const hycol_gw_motor& motor() const { return motor_; }

 private:
  double motor_position(double q) const;  // MIT: rad, moteus: rev
  double motor_velocity(double v) const;
  double motor_torque(double q, double v) const;  // before saturation
  double saturate(double tau_motor) const;

  hycol_gw_motor motor_;
  std::uint8_t host_source_;
  std::uint32_t mit_timeout_us_;
  Mode mode_ = Mode::Off;
  std::uint64_t last_command_us_ = 0;
  std::uint64_t watchdog_us_ = 0;  // moteus: 0 = none
  double position_ref_ = 0, velocity_ref_ = 0, kp_ = 0, kd_ = 0, feedforward_ = 0;  // motor side
  bool hold_ = false;  // moteus: position NaN, no position error
  std::uint32_t commands_ = 0, ignored_ = 0;
};

}  // namespace hycol::motorsim
