// hycol busplan ROBOT [--can FILE] [--json]: the CAN bus plan of the robot config's `can:`
// section (docs/can.md): every frame's bit count (ISO 11898-1 as Linux's
// include/linux/can/length.h counts it), every motor's exchange time, the
// load of every bus and the refresh rate of every motor within its bus's load
// budget. Requested rates that do not fit are refused (exit 2, with the rate
// that would fit).
//
// JSON: {"buses": [{"name", "bitrate", "data_bitrate" (null on a classic bus),
//         "fd", "load" (0..1, worst-case stuffing), "frames_per_second",
//         "load_budget", "load_unstuffed", "host", "motors" (count),
//         "round_us", "equal_rate_hz", "equal_rate_full_hz", "frames": [...],
//         "host_link" (host bus only)}],
//        "motors": [{"joint", "bus", "id", "protocol" ("mit" | "moteus"),
//         "rate_hz", "requested", "period_us" (hycol_gw_motor.period_us: whole
//         100 µs ticks), "scheduled_rate_hz" (1 / period_us), "torque_limit",
//         "model" (mit), "command", "reply", "exchange_us", "exchange_us_stuffed"}]}
// A frame: {"what", "fd", "extended", "payload", "length", "bits",
//           "bits_stuffed", "nominal_bits", "data_bits", "us", "us_stuffed"}.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "hycol/error.hpp"

namespace hycol::cli {
namespace {

using nlohmann::json;

std::string rate_text(double bit_per_s) {
  char buffer[32];
  if (bit_per_s >= 1e6)
    std::snprintf(buffer, sizeof buffer, "%g Mbit/s", bit_per_s / 1e6);
  else
    std::snprintf(buffer, sizeof buffer, "%g kbit/s", bit_per_s / 1e3);
  return buffer;
}

std::string us(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", seconds * 1e6);
  return buffer;
}

std::string pct(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100 * fraction);
  return buffer;
}

std::string hz(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

// Integral values (bit rates) as JSON integers.
json whole(double v) { return std::floor(v) == v && std::abs(v) < 9e15 ? json(static_cast<std::int64_t>(v)) : json(v); }

json frame_json(const CanFrame& f) {
  return {{"what", f.what},
          {"fd", f.fd},
          {"extended", f.extended},
          {"payload", f.payload},
          {"length", f.length},
          {"bits", f.bits.total()},
          {"bits_stuffed", f.bits.total_stuffed()},
          {"nominal_bits", f.bits.nominal},
          {"data_bits", f.bits.data},
          {"nominal_bits_stuffed", f.bits.nominal_stuffed},
          {"data_bits_stuffed", f.bits.data_stuffed},
          {"us", f.seconds * 1e6},
          {"us_stuffed", f.seconds_stuffed * 1e6}};
}

// The distinct frames of a motor bus, in first-use order.
std::vector<const CanFrame*> bus_frames(const CanPlan& plan, const CanBusPlan& bp) {
  std::vector<const CanFrame*> out;
  auto add = [&](const CanFrame& f) {
    for (const CanFrame* g : out)
      if (g->what == f.what && g->extended == f.extended && g->payload == f.payload) return;
    out.push_back(&f);
  };
  if (bp.host) {
    add(plan.host.command);
    add(plan.host.state);
    add(plan.host.telemetry);
  }
  for (std::size_t i : bp.motors) {
    add(plan.motors[i].command);
    add(plan.motors[i].reply);
  }
  return out;
}

json to_json(const CanConfig& can, const CanPlan& plan) {
  json buses = json::array();
  for (const CanBusPlan& bp : plan.buses) {
    const CanBus& b = can.buses[bp.bus];
    json frames = json::array();
    for (const CanFrame* f : bus_frames(plan, bp)) frames.push_back(frame_json(*f));
    json item{{"name", b.name},
              {"bitrate", whole(b.bitrate)},
              {"data_bitrate", b.fd ? whole(b.data_bitrate) : json(nullptr)},
              {"fd", b.fd},
              {"load", bp.load},
              {"frames_per_second", bp.frames_per_second},
              {"load_budget", b.load_budget},
              {"load_unstuffed", bp.load_unstuffed},
              {"host", bp.host},
              {"motors", bp.motors.size()},
              {"round_us", bp.round_stuffed_s * 1e6},
              {"equal_rate_hz", bp.equal_rate_budget_hz},
              {"equal_rate_full_hz", bp.equal_rate_full_hz},
              {"frames", frames}};
    if (bp.host)
      item["host_link"] = {{"rate_hz", can.host.rate_hz},
                           {"max_rate_hz", plan.host.max_rate_hz},
                           {"telemetry_hz", can.telemetry_hz},
                           {"state_period_us", plan.host.state_period_us},
                           {"telemetry_period_us", plan.host.telemetry_period_us},
                           {"command_frames", plan.host.command_frames},
                           {"state_frames", plan.host.state_frames},
                           {"joints_per_frame", plan.host.joints_per_frame},
                           {"command_id", can.host.command_id},
                           {"state_id", can.host.state_id},
                           {"telemetry_id", can.host.telemetry_id}};
    buses.push_back(item);
  }
  json motors = json::array();
  for (const CanMotorPlan& p : plan.motors) {
    const CanMotor& m = can.motors[p.motor];
    json item{{"joint", m.joint},
              {"bus", m.bus},
              {"id", m.id},
              {"protocol", can_protocol_name(m.protocol)},
              {"rate_hz", p.rate_hz},
              {"requested", p.requested},
              {"period_us", p.period_us},
              {"scheduled_rate_hz", p.scheduled_rate_hz},
              {"torque_limit", m.torque_limit},
              {"command", frame_json(p.command)},
              {"reply", frame_json(p.reply)},
              {"exchange_us", p.exchange_s * 1e6},
              {"exchange_us_stuffed", p.exchange_stuffed_s * 1e6}};
    if (m.protocol == CanProtocol::Mit) item["model"] = m.model;
    motors.push_back(item);
  }
  return {{"buses", buses}, {"motors", motors}};
}

void print_frames(const CanPlan& plan, const CanBusPlan& bp) {
  std::printf("  %-34s %-7s %5s %6s %15s %17s\n", "frame", "id", "bytes", "on bus", "bits (stuffed)",
              "time µs (stuffed)");
  for (const CanFrame* f : bus_frames(plan, bp)) {
    const std::string bits = std::to_string(f->bits.total()) + " (" + std::to_string(f->bits.total_stuffed()) + ")";
    const std::string time = us(f->seconds) + " (" + us(f->seconds_stuffed) + ")";
    std::printf("  %-34s %-7s %5d %6d %15s %16s\n", (f->what + (f->fd ? ", FD" : ", classic")).c_str(),
                f->extended ? "29-bit" : "11-bit", f->payload, f->length, bits.c_str(), time.c_str());
  }
}

void print_text(const Robot& robot, const CanConfig& can, const CanPlan& plan) {
  std::printf("robot %s: CAN bus plan (%s)\n\n", robot.config.name.c_str(), can.file.c_str());
  std::printf(
      "frame bits, ISO 11898-1 as Linux's include/linux/can/length.h counts them; worst-case stuffing adds\n"
      "floor((n - 1) / 4) stuff bits to the n dynamically stuffed bits (one after every 4, but the first):\n"
      "  classic: n = 19 (11-bit id) | 39 (29-bit id) + 8 len + 16 (CRC 15, delimiter);\n"
      "           bits = n + 9 (ACK slot, ACK delimiter, EOF 7) + 3 (intermission)\n"
      "  FD:      nominal rate: 17 | 36 (SOF to BRS) + 13 (CRC delimiter, ACK, EOF, intermission);\n"
      "           data rate: 5 (ESI, DLC) + 8 len + 27 (len <= 16: stuff count 4, CRC 17, 6 fixed stuff bits)\n"
      "                                              | 32 (len > 16: stuff count 4, CRC 21, 7 fixed stuff bits);\n"
      "           n = 22 | 41 + 8 len, of whose stuff bits floor(16 / 4) = 4 | floor(35 / 4) = 8 are nominal\n"
      "  time = nominal bits / bitrate + data bits / data_bitrate; exchange = command + reply\n"
      "rates (worst-case stuffing): motors without rate_hz share what the requested ones leave of the budget,\n"
      "  rate = (load_budget - sum of rate_i * exchange_i) / sum of exchange_j;\n"
      "  period_us = 1 / rate rounded up to whole 100 µs gateway ticks (the gateway sends on ticks)\n"
      "  (all-equal rates: load_budget / round, the round being the sum of the bus's exchanges)\n");
  bool moteus = false;
  for (const CanMotor& m : can.motors) moteus = moteus || m.protocol == CanProtocol::Moteus;
  if (moteus)
    std::printf(
        "moteus command (hycol_moteus_encode_position with the gateway's format: mode; int32 position,\n"
        "  velocity; int16 torque, kp and kd scales, watchdog; then the query), %zu bytes:\n  %s\n",
        plan.moteus_command_hex.size() / 2, plan.moteus_command_hex.c_str());

  for (const CanBusPlan& bp : plan.buses) {
    const CanBus& b = can.buses[bp.bus];
    const std::string kind = b.fd ? "CAN FD " + rate_text(b.bitrate) + " / " + rate_text(b.data_bitrate)
                                  : "classic CAN " + rate_text(b.bitrate);
    std::printf("\nbus %s: %s, load budget %s", b.name.c_str(), kind.c_str(), pct(b.load_budget).c_str());
    if (bp.host) {
      const CanHostPlan& h = plan.host;
      std::printf(", host link at %s Hz (%zu joints, %d frames of %d joints each way), telemetry at %s Hz\n",
                  hz(can.host.rate_hz).c_str(), can.motors.size(), h.command_frames, h.joints_per_frame,
                  hz(can.telemetry_hz).c_str());
      print_frames(plan, bp);
      std::printf(
          "  one host period: %d command + %d state frames (state period %u µs), %s µs; the host link fits\n"
          "  up to %s Hz\n",
          h.command_frames, h.state_frames, h.state_period_us, us(h.cycle_stuffed_s).c_str(),
          hz(h.max_rate_hz).c_str());
    } else {
      std::printf(", %zu motors\n", bp.motors.size());
      if (b.fd && can.motors[bp.motors.front()].protocol == CanProtocol::Mit)
        std::printf("  (MIT drivers only: classic frames at the nominal rate, data_bitrate unused)\n");
      print_frames(plan, bp);
      std::vector<double> shown;
      for (std::size_t i : bp.motors) {
        const CanMotorPlan& p = plan.motors[i];
        if (std::find(shown.begin(), shown.end(), p.exchange_stuffed_s) != shown.end()) continue;
        shown.push_back(p.exchange_stuffed_s);
        std::printf("  exchange (%s %d B + %s %d B): %s µs, %s µs with worst-case stuffing\n", p.command.what.c_str(),
                    p.command.length, p.reply.what.c_str(), p.reply.length, us(p.exchange_s).c_str(),
                    us(p.exchange_stuffed_s).c_str());
      }
      std::printf(
          "  round of %zu exchanges: %s µs, at most %s Hz each at 100%%, %s Hz within %s; 10 kHz each would need %s\n",
          bp.motors.size(), us(bp.round_stuffed_s).c_str(), hz(bp.equal_rate_full_hz).c_str(),
          hz(bp.equal_rate_budget_hz).c_str(), pct(b.load_budget).c_str(), pct(bp.round_stuffed_s * 1e4).c_str());
    }
    std::printf("  load %s (%s without stuffing), %.0f frames/s\n", pct(bp.load).c_str(),
                pct(bp.load_unstuffed).c_str(), bp.frames_per_second);
  }

  std::printf("\ngateway: one motor command per %u µs tick, first come first served: the motors' rates are "
              "%.0f commands/s, %s of its %.0f; a due command waits at most %u µs for the others\n",
              kGatewayTickUs, plan.commands_per_tick * 1e6 / kGatewayTickUs, pct(plan.commands_per_tick).c_str(),
              1e6 / kGatewayTickUs, plan.command_wait_us);
  std::printf("\nmotors\n  %-10s %-6s %4s %-8s %-13s %7s %6s %22s %9s %10s\n", "joint", "bus", "id", "protocol",
              "model", "command", "reply", "exchange µs (stuffed)", "rate Hz", "period µs");
  for (const CanMotorPlan& p : plan.motors) {
    const CanMotor& m = can.motors[p.motor];
    const std::string exchange = us(p.exchange_s) + " (" + us(p.exchange_stuffed_s) + ")";
    std::printf("  %-10s %-6s %4u %-8s %-13s %7d %6d %21s %9s %9u%s\n", m.joint.c_str(), m.bus.c_str(), m.id,
                can_protocol_name(m.protocol), m.protocol == CanProtocol::Mit ? m.model.c_str() : "-", p.command.length,
                p.reply.length, exchange.c_str(), hz(p.rate_hz).c_str(), p.period_us,
                p.requested ? " (requested)" : "");
  }
}

}  // namespace

Command register_busplan(CLI::App& app) {
  auto* cmd = app.add_subcommand("busplan",
                                 "Plan the CAN buses of the robot config's can: section: frame bits, exchange times, "
                                 "bus loads and refresh rates");
  auto args = std::make_shared<RobotArgs>();
  auto json_out = std::make_shared<bool>(false);
  auto can_file = std::make_shared<std::string>();
  add_robot_args(*cmd, *args);
  cmd->add_flag("--json", *json_out, "Write JSON to stdout instead of the tables");
  cmd->add_option("--can", *can_file,
                  "Read the can: section from FILE instead of the robot config (e.g. host/robots/NAME/can.yaml)")
      ->type_name("FILE");
  return [args, json_out, can_file]() {
    const Robot robot = load(*args);
    std::optional<CanConfig> from_file;
    if (!can_file->empty()) {
      from_file = load_can_config(*can_file);
      check_can_joints(*from_file, robot.model);
    }
    if (!from_file && !robot.config.can)
      throw InputError((robot.config.path.empty() ? args->robot : robot.config.path) +
                       ": can: no CAN section (add `can: can.yaml` or an inline can: mapping, or pass --can FILE; "
                       "docs/can.md)");
    const CanConfig& can = from_file ? *from_file : *robot.config.can;
    const CanPlan plan = plan_can_buses(can);
    if (*json_out)
      std::cout << to_json(can, plan).dump(2) << "\n";
    else
      print_text(robot, can, plan);
    return 0;
  };
}

}  // namespace hycol::cli
