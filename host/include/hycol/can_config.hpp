// The robot config's `can:` section (docs/can.md) and the bus plan of
// `hycol busplan`: frame bit counts, exchange times, bus loads and the refresh
// rate of every motor within its bus's load budget.
//
// `can:` is either a mapping in robot.yaml or the name of a YAML file next to
// it (`can: can.yaml`) that holds the same mapping. Every key is checked; an
// error is an InputError "FILE:LINE: can.KEY: what", FILE being the file that
// holds the section. What needs the robot model (the joints) is checked by
// check_can_joints, called by load_robot; what needs the bit arithmetic
// (rates, reply deadlines) by plan_can_buses.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hycol/can_bits.hpp"

namespace YAML {
class Node;
}

namespace hycol {

struct Model;

struct CanBus {
  std::string name;
  double bitrate = 0;       // bit/s: nominal (arbitration) rate, at most 1 Mbit/s
  double data_bitrate = 0;  // bit/s: FD data phase (bit-rate switch); == bitrate on a classic bus
  bool fd = false;
  double load_budget = 0.8;  // fraction of the bus time the plan may fill, (0, 1]
  int line = 0;
};

enum class CanProtocol { Mit, Moteus };
const char* can_protocol_name(CanProtocol p);  // "mit", "moteus"

// MIT-mode ranges (the driver's quantisation; firmware hycol_mit_ranges).
struct MitRanges {
  double p_min = 0, p_max = 0;  // rad
  double v_min = 0, v_max = 0;  // rad/s
  double kp_max = 0;            // N·m/rad, range 0..kp_max
  double kd_max = 0;            // N·m·s/rad, range 0..kd_max
  double t_min = 0, t_max = 0;  // N·m
  int reply_bytes = 0;          // 6 (mini-cheetah) or 8 (CubeMars AK)
};

// The ranges of a model name ("mini_cheetah", "ak80_9", "ak10_9"), from the
// firmware's tables (firmware/can/src/mit.c); nullopt for other names.
std::optional<MitRanges> mit_model_ranges(const std::string& model);

// One actuated joint's motor driver. Joint and driver are related as the
// gateway relates them (firmware/loop/src/gateway.c):
//   q = direction * theta / gear_ratio + zero_offset,  tau = direction * gear_ratio * tau_driver
// (theta, tau_driver: the driver's position in rad and torque in N·m).
struct CanMotor {
  std::string joint;
  std::string bus;
  std::uint32_t id = 0;  // MIT: 1..255, moteus: 1..127
  CanProtocol protocol = CanProtocol::Mit;
  // MIT mode
  std::string model;  // mini_cheetah | ak80_9 | ak10_9
  MitRanges ranges;   // the model's, with the config's overrides
  // moteus: the gains configured in the drive (servo.pid_position), driver
  // side, in N·m/rad and N·m·s/rad, so that absolute host gains can be sent as
  // kp_scale / kd_scale (the firmware's hycol_gw_motor.moteus_kp is in
  // N·m/rev: 2 pi times kp).
  double kp = 0, kd = 0;
  // The torque the gateway clamps every command to, N·m at the joint.
  // moteus: required; MIT: default (and at most) what the MIT range carries,
  // min(-t_min, t_max) * gear_ratio.
  double torque_limit = 0;
  int direction = 1;
  double zero_offset = 0;  // rad
  double gear_ratio = 1;
  std::optional<double> rate_hz;  // requested refresh rate; default: as fast as the budget allows
  int line = 0;                   // of the entry
  int rate_line = 0;              // of rate_hz
};

struct CanHost {
  std::string bus;  // an FD bus of its own
  std::uint32_t command_id = 0, state_id = 0, telemetry_id = 0;
  double rate_hz = 0;     // the host's command (and state) stream
  double timeout_ms = 0;  // the host's deadline for the gateway's state frames
  int line = 0;
  int rate_line = 0;
};

struct CanConfig {
  std::string file;  // the file holding the section: robot.yaml, or the `can:` file
  int line = 0;      // of the section (1 in its own file)
  std::vector<CanBus> buses;
  CanHost host;
  std::vector<CanMotor> motors;
  double driver_reply_us = 0;  // timeouts.driver_reply_us: a joint state older than this trips the gateway
  double host_stream_ms = 0;   // timeouts.host_stream_ms: the gateway's deadline for the host's commands
  double max_extrapolation_us = 0;  // timeouts.max_extrapolation_us (default driver_reply_us): q + v·age stops growing
  int driver_reply_line = 0;
  double telemetry_hz = 0;
  int telemetry_line = 0;
  std::optional<double> kd_safe;           // safe.kd_safe: MIT damping in the safe state, N·m·s/rad at the joint
  std::optional<double> damping_fraction;  // safe.damping_fraction: moteus kp and kd scales in the safe state
  int rearm_ticks = 0;                     // clean 100 µs ticks before the gateway leaves the safe state
  int moteus_source = 0;                   // moteus_source: the gateway's source id in moteus frames (0..127)

  int motors_line = 0;  // of `motors`

  const CanBus* find_bus(const std::string& name) const;  // nullptr if none
};

// Parses the value of `can:` at `node` of `config_path`: a mapping, or a file
// name relative to the config's folder. InputError on any schema error.
CanConfig parse_can_config(const YAML::Node& node, const std::string& config_path);

// A file holding the section's mapping on its own (`hycol busplan --can FILE`).
CanConfig load_can_config(const std::string& path);

// Every motor's joint an actuated joint of `model`, every actuated joint one motor.
void check_can_joints(const CanConfig& can, const Model& model);

// ---------------------------------------------------------------- bus plan

// One frame on a bus.
struct CanFrame {
  std::string what;  // "MIT command", ...
  bool fd = false, extended = false;
  int payload = 0;  // bytes carried
  int length = 0;   // on the wire (FD padding)
  CanFrameBits bits;
  double seconds = 0, seconds_stuffed = 0;
};
CanFrame can_frame(const std::string& what, const CanBus& bus, bool fd, bool extended, int payload);

struct CanMotorPlan {
  std::size_t motor = 0;  // index in CanConfig::motors
  std::size_t bus = 0;    // index in CanConfig::buses
  CanFrame command, reply;
  double exchange_s = 0, exchange_stuffed_s = 0;  // command + reply
  double rate_hz = 0;                             // within the load budget
  bool requested = false;
  std::uint32_t period_us = 0;   // 1 / rate_hz rounded up to whole gateway ticks (hycol_gw_motor.period_us)
  double scheduled_rate_hz = 0;  // 1 / period_us: what the gateway's tick-by-tick schedule gives
};

struct CanHostPlan {
  CanFrame command, state, telemetry;        // one frame of each stream
  int command_frames = 0, state_frames = 0;  // frames per host period (one state period)
  int joints_per_frame = 0;
  std::uint32_t state_period_us = 0, telemetry_period_us = 0;  // hycol_gw_config's
  double cycle_stuffed_s = 0;                                  // command + state frames of one host period
  double max_rate_hz = 0;  // the host rate that fills the budget (telemetry included)
};

struct CanBusPlan {
  std::size_t bus = 0;
  bool host = false;
  std::vector<std::size_t> motors;      // indices in CanPlan::motors
  double round_stuffed_s = 0;           // one exchange with every motor of the bus
  double equal_rate_full_hz = 0;        // 1 / round: every motor equal, 100 % of the bus
  double equal_rate_budget_hz = 0;      // load_budget / round
  double load = 0, load_unstuffed = 0;  // fraction of the bus time, worst-case and no stuffing
  double frames_per_second = 0;
};

struct CanPlan {
  std::vector<CanBusPlan> buses;     // in config order
  std::vector<CanMotorPlan> motors;  // in config order
  CanHostPlan host;
  // The gateway sends one motor command per tick, first come first served
  // (gateway.c's send_motor): the motors' scheduled rates in commands per
  // tick (at most 1), and the longest a due command can wait for the others
  // due before it (every other motor's, one tick each).
  double commands_per_tick = 0;
  std::uint32_t command_wait_us = 0;
  // The moteus command as the gateway builds it (hycol_moteus_encode_position
  // with the format of gateway.c's encode_moteus: mode; position, velocity
  // int32; feed-forward torque, kp and kd scales, watchdog int16; the query),
  // its bytes before padding, for a zero command.
  std::string moteus_command_hex;
};

// The gateway's tick (hycol_gw_config.tick_us): motor commands, host state
// and telemetry frames leave on tick boundaries.
constexpr std::uint32_t kGatewayTickUs = 100;
// The share of the ticks the motors' commands may take (hycol_gw_config_check
// refuses more): a slot in twenty stays free, so that a late or lost tick's
// command is caught up rather than pushing every later one back for good.
constexpr double kGatewayCommandShare = 0.95;
// moteus query reply: mode, position, velocity, torque as int16 (3 + 8
// bytes), voltage, temperature, fault as int8 (2 + 3): 16 bytes.
constexpr int kMoteusReplyBytes = 16;

// The plan: the motors with rate_hz keep it, the others of a bus share what
// is left of its budget equally. InputError "FILE:LINE: can.motors[i].rate_hz:
// ... would fit" when the requested rates do not fit, likewise for the host
// rate and for a reply deadline shorter than the reply frame.
CanPlan plan_can_buses(const CanConfig& can);

}  // namespace hycol
