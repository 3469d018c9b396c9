// The robot config's can: section and `hycol busplan` (label loop, #7):
// frame bit counts worked out by hand, the reference figures of the issue,
// both robots' plans, the CLI, refused rates and config errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hycol/can_config.hpp"
#include "hycol/error.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

using hycol::can_frame_bits;
using hycol::CanFrameBits;
using hycol::test::input_error;
using hycol::test::read_file;
using hycol::test::run_cli;
using hycol::test::source_path;
using hycol::test::temp_dir;
using hycol::test::write_file;

namespace {

std::string hookquad_can_path() { return source_path("host/robots/hookquad/can.yaml"); }
std::string solo12_can_path() { return source_path("host/robots/solo12/can.yaml"); }
std::string hookquad_can() { return read_file(hookquad_can_path()); }

// `text` with its one occurrence of `from` replaced by `to`.
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' twice in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string write_can(const std::string& text) {
  const std::string path = temp_dir("can") + "/can.yaml";
  write_file(path, text);
  return path;
}

hycol::CanPlan plan_of(const std::string& text) {
  return hycol::plan_can_buses(hycol::load_can_config(write_can(text)));
}

void expect_bits(const CanFrameBits& b, int nominal, int data, int nominal_stuffed, int data_stuffed) {
  EXPECT_EQ(b.nominal, nominal);
  EXPECT_EQ(b.data, data);
  EXPECT_EQ(b.nominal_stuffed, nominal_stuffed);
  EXPECT_EQ(b.data_stuffed, data_stuffed);
}

// One line, "FILE:LINE: KEY: ...fragment..." (any line when `line` is 0).
void expect_error(const std::string& what, const std::string& file, int line, const std::string& key,
                  const std::string& fragment) {
  const std::string start = file + ":" + (line > 0 ? std::to_string(line) + ": " + key + ":" : "");
  EXPECT_EQ(what.rfind(start, 0), 0u) << "expected to start with '" << start << "': " << what;
  EXPECT_NE(what.find(": " + key + ": "), std::string::npos) << "expected key '" << key << "' in: " << what;
  EXPECT_NE(what.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
}

// Exit 2, one line on stderr, nothing on stdout.
void expect_cli_error(const hycol::test::CliResult& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hycol: error: ", 0), 0u) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  for (const std::string& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' not in: " << r.err;
  EXPECT_EQ(r.out, "");
}

// ---------------------------------------------------------------- frame bits

TEST(CanFrameBits, ClassicByHand) {
  // 11-bit id, 8 bytes. Stuffed part: SOF 1 + id 11 + RTR 1 + IDE 1 + r0 1 +
  // DLC 4 = 19, data 64, CRC 15 + delimiter 1 = 16: 99 bits; then ACK slot,
  // ACK delimiter, EOF 7 = 9 and intermission 3: 111. Worst-case stuffing
  // adds (99 - 1) / 4 = 24: 135.
  expect_bits(can_frame_bits(false, false, 8), 111, 0, 135, 0);
  // 6 bytes: 19 + 48 + 16 = 83, + 12 = 95; (83 - 1) / 4 = 20: 115.
  expect_bits(can_frame_bits(false, false, 6), 95, 0, 115, 0);
  // 0 bytes: 19 + 16 = 35, + 12 = 47 (length.h's "47 bits" overhead); 34 / 4 = 8: 55.
  expect_bits(can_frame_bits(false, false, 0), 47, 0, 55, 0);
  // 29-bit id: SOF 1 + base id 11 + SRR 1 + IDE 1 + id ext 18 + RTR 1 + r1 1 +
  // r0 1 + DLC 4 = 39. 8 bytes: 39 + 64 + 16 = 119, + 12 = 131; 118 / 4 = 29: 160.
  expect_bits(can_frame_bits(false, true, 8), 131, 0, 160, 0);
  // 0 bytes: 39 + 16 = 55, + 12 = 67; 54 / 4 = 13: 80.
  expect_bits(can_frame_bits(false, true, 0), 67, 0, 80, 0);
  EXPECT_THROW(can_frame_bits(false, false, 9), std::invalid_argument);
}

TEST(CanFrameBits, FdByHand) {
  // FD, 11-bit id. Nominal rate: SOF 1 + id 11 + RRS 1 + IDE 1 + FDF 1 + res 1
  // + BRS 1 = 17, then CRC delimiter 1 + ACK 2 + EOF 7 + intermission 3 = 13:
  // 30. Data rate: ESI 1 + DLC 4 = 5, the data, then (length <= 16) stuff
  // count 4 + CRC 17 + 6 fixed stuff bits = 27, or (> 16) 4 + CRC 21 + 7 = 32.
  // Dynamic stuffing runs over SOF..data, n = 22 + 8 len bits: (n - 1) / 4
  // stuff bits, (17 - 1) / 4 = 4 of them in the nominal phase.
  //   8 bytes: data 5 + 64 + 27 = 96; n = 86: 21 stuff bits, 17 in the data phase.
  expect_bits(can_frame_bits(true, false, 8), 30, 96, 34, 113);
  //   16 bytes: data 5 + 128 + 27 = 160; n = 150: 37, 33 in the data phase.
  expect_bits(can_frame_bits(true, false, 16), 30, 160, 34, 193);
  //   48 bytes: data 5 + 384 + 32 = 421; n = 406: 101, 97 in the data phase.
  expect_bits(can_frame_bits(true, false, 48), 30, 421, 34, 518);
  //   64 bytes: data 5 + 512 + 32 = 549; n = 534: 133, 129 in the data phase.
  expect_bits(can_frame_bits(true, false, 64), 30, 549, 34, 678);
  //   21 bytes travel as 24: data 5 + 192 + 32 = 229; n = 214: 53, 49 in the data phase.
  expect_bits(can_frame_bits(true, false, 21), 30, 229, 34, 278);
  //   0 bytes: data 5 + 27 = 32; n = 22: 5, 1 in the data phase.
  expect_bits(can_frame_bits(true, false, 0), 30, 32, 34, 33);

  // FD, 29-bit id: SOF 1 + base id 11 + SRR 1 + IDE 1 + id ext 18 + RRS 1 +
  // FDF 1 + res 1 + BRS 1 = 36 nominal bits before the switch, + 13 = 49;
  // (36 - 1) / 4 = 8 stuff bits in the nominal phase; n = 41 + 8 len.
  //   16 bytes: data 160; n = 169: 42, 34 in the data phase.
  expect_bits(can_frame_bits(true, true, 16), 49, 160, 57, 194);
  //   24 bytes: data 5 + 192 + 32 = 229; n = 233: 58, 50 in the data phase.
  expect_bits(can_frame_bits(true, true, 24), 49, 229, 57, 279);
  //   32 bytes: data 5 + 256 + 32 = 293; n = 297: 74, 66 in the data phase.
  expect_bits(can_frame_bits(true, true, 32), 49, 293, 57, 359);
  //   64 bytes: data 549; n = 553: 138, 130 in the data phase.
  expect_bits(can_frame_bits(true, true, 64), 49, 549, 57, 679);
  EXPECT_THROW(can_frame_bits(true, false, 65), std::invalid_argument);
}

TEST(CanFrameBits, TotalsAreLinuxLengthH) {
  // include/linux/can/length.h: __can_cc_frame_bits and __can_fd_frame_bits
  // with intermission, written out in its own terms.
  auto stuffed = [](int n) { return n + (n - 1) / 4; };
  for (bool extended : {false, true}) {
    for (int len = 0; len <= 8; ++len) {
      const int body = (extended ? 39 : 19) + 8 * len + 16;
      const CanFrameBits b = can_frame_bits(false, extended, len);
      EXPECT_EQ(b.total(), body + 9 + 3) << len;
      EXPECT_EQ(b.total_stuffed(), stuffed(body) + 9 + 3) << len;
    }
    for (int len : {0, 1, 8, 12, 16, 20, 24, 32, 48, 64}) {
      const int body = (extended ? 41 : 22) + 8 * len, crc = len <= 16 ? 28 : 33;
      const CanFrameBits b = can_frame_bits(true, extended, len);
      EXPECT_EQ(b.total(), body + crc + 9 + 3) << len;
      EXPECT_EQ(b.total_stuffed(), stuffed(body) + crc + 9 + 3) << len;
    }
  }
  EXPECT_EQ(hycol::can_fd_length(9), 12);
  EXPECT_EQ(hycol::can_fd_length(17), 20);
  EXPECT_EQ(hycol::can_fd_length(33), 48);
  EXPECT_EQ(hycol::can_fd_length(65), 0);
}

// ---------------------------------------------------------------- reference figures

// A can section with `n` motors of `protocol` on one bus (plus the host bus).
std::string one_bus(int n, const std::string& protocol, const std::string& extra = "") {
  const bool mit = protocol == "mit";
  std::string text =
      std::string("buses:\n") +
      (mit ? "  - {name: m, bitrate: 1000000}\n"
           : "  - {name: m, bitrate: 1000000, data_bitrate: 5000000, fd: true}\n") +
      "  - {name: host, bitrate: 1000000, data_bitrate: 5000000, fd: true}\n"
      "host: {bus: host, command_id: 0x10, state_id: 0x20, telemetry_id: 0x30, rate_hz: 1000, timeout_ms: 5}\n"
      "motors:\n";
  for (int i = 1; i <= n; ++i)
    text += "  - {joint: j" + std::to_string(i) + ", bus: m, id: " + std::to_string(i) + ", protocol: " + protocol +
            (mit ? ", model: mini_cheetah" : ", kp: 1, kd: 0.1, torque_limit: 1") + (i == 1 ? extra : "") + "}\n";
  text += "timeouts: {driver_reply_us: 50000, host_stream_ms: 5}\ntelemetry_hz: 100\n";
  text += mit ? "safe: {kd_safe: 0.5}\n" : "safe: {damping_fraction: 0.5}\n";
  text += "rearm_ticks: 1000\n";
  return text;
}

TEST(BusPlan, MitReferenceFigures) {
  // One MIT exchange at 1 Mbit/s: 111 + 95 = 206 bits, 135 + 115 = 250 stuffed.
  const hycol::CanPlan six = plan_of(one_bus(6, "mit"));
  ASSERT_EQ(six.motors.size(), 6u);
  const hycol::CanMotorPlan& m = six.motors[0];
  EXPECT_EQ(m.command.length, 8);
  EXPECT_FALSE(m.command.extended);
  EXPECT_EQ(m.reply.length, 6);
  EXPECT_NEAR(m.exchange_s * 1e6, 206.0, 1e-9);
  EXPECT_NEAR(m.exchange_stuffed_s * 1e6, 250.0, 1e-9);
  // 6 motors: 1500 us a round, 666.7 Hz at 100 %, 533.3 Hz within 80 %.
  const hycol::CanBusPlan& bus = six.buses[0];
  EXPECT_NEAR(bus.round_stuffed_s * 1e6, 1500.0, 1e-9);
  EXPECT_NEAR(bus.equal_rate_full_hz, 2000.0 / 3, 1e-9);
  EXPECT_NEAR(bus.equal_rate_budget_hz, 1600.0 / 3, 1e-9);
  for (const auto& p : six.motors) {
    EXPECT_NEAR(p.rate_hz, 1600.0 / 3, 1e-9);
    // 1875 us, rounded up to whole 100 us ticks: 1900 us, 526.3 Hz as scheduled.
    EXPECT_EQ(p.period_us, 1900u);
    EXPECT_NEAR(p.scheduled_rate_hz, 1e6 / 1900, 1e-9);
  }
  EXPECT_NEAR(bus.load, 0.8, 1e-12);
  EXPECT_NEAR(bus.load_unstuffed, 0.8 * 206.0 / 250.0, 1e-12);
  EXPECT_NEAR(bus.frames_per_second, 12 * 1600.0 / 3, 1e-9);
  // 3 motors: 1.33 kHz, 1.07 kHz within 80 %.
  const hycol::CanPlan three = plan_of(one_bus(3, "mit"));
  EXPECT_NEAR(three.buses[0].equal_rate_full_hz, 4000.0 / 3, 1e-9);
  EXPECT_NEAR(three.motors[2].rate_hz, 3200.0 / 3, 1e-9);
  // A CubeMars AK80-9 answers with 8 bytes: 111 + 111 = 222 (270 stuffed).
  std::string ak = one_bus(1, "mit");
  ak = replace(ak, "model: mini_cheetah", "model: ak80_9");
  EXPECT_NEAR(plan_of(ak).motors[0].exchange_stuffed_s * 1e6, 270.0, 1e-9);
}

TEST(BusPlan, MoteusReferenceFigures) {
  // A 16-byte FD frame with a 29-bit id at 1 / 5 Mbit/s (the documented
  // command 01000a07206000200150ff140400130d, and its reply): 49 nominal bits
  // + 160 data bits = 49 + 32 = 81 us; stuffed 57 + 194 / 5 = 95.8 us. Both
  // ways: 162 to 191.6 us.
  hycol::CanBus fd;
  fd.bitrate = 1e6;
  fd.data_bitrate = 5e6;
  fd.fd = true;
  const hycol::CanFrame f = hycol::can_frame("16 bytes", fd, true, true, 16);
  EXPECT_NEAR(f.seconds * 1e6, 81.0, 1e-9);
  EXPECT_NEAR(f.seconds_stuffed * 1e6, 95.8, 1e-9);
  EXPECT_NEAR(2 * f.seconds * 1e6, 162.0, 1e-9);
  EXPECT_NEAR(2 * f.seconds_stuffed * 1e6, 191.6, 1e-9);

  // The gateway's command (firmware/loop/src/gateway.c, encode_moteus):
  // mode (01 00 0a); position and velocity int32 (0a 20 + 8 bytes); torque,
  // kp and kd scales int16 (07 22 + 6 bytes); watchdog int16 (05 27 + 2
  // bytes); the query (14 04 00 13 0d): 30 bytes, padded to 32, 29-bit id
  // (the reply bit, 0x8001).
  // 32 bytes: 49 + 293 / 5 = 107.6 us, stuffed 57 + 359 / 5 = 128.8 us; with
  // the 16-byte reply 188.6 (224.6) us; 6 on a bus: 1347.6 us a round,
  // 742.1 Hz at 100 %, 593.6 Hz within 80 %, 1700 us periods.
  const hycol::CanPlan six = plan_of(one_bus(6, "moteus"));
  // 01000a | 0a20 00000000 00000000 | 0722 0000 ff7f ff7f | 0527 0000 | 140400130d
  EXPECT_EQ(six.moteus_command_hex, "01000a0a20000000000000000007220000ff7fff7f05270000140400130d");
  const hycol::CanMotorPlan& m = six.motors[0];
  EXPECT_EQ(m.command.payload, 30);
  EXPECT_EQ(m.command.length, 32);
  EXPECT_TRUE(m.command.extended);
  EXPECT_TRUE(m.command.fd);
  EXPECT_EQ(m.reply.length, 16);
  EXPECT_TRUE(m.reply.extended);
  EXPECT_NEAR(m.command.seconds * 1e6, 107.6, 1e-9);
  EXPECT_NEAR(m.command.seconds_stuffed * 1e6, 128.8, 1e-9);
  EXPECT_NEAR(m.exchange_s * 1e6, 188.6, 1e-9);
  EXPECT_NEAR(m.exchange_stuffed_s * 1e6, 224.6, 1e-9);
  EXPECT_NEAR(six.buses[0].equal_rate_full_hz, 1e6 / 1347.6, 1e-9);
  EXPECT_NEAR(six.motors[5].rate_hz, 0.8e6 / 1347.6, 1e-9);
  EXPECT_EQ(six.motors[5].period_us, 1700u);
}

TEST(BusPlan, RequestedRatesKeepTheirsOthersShareTheRest) {
  // Motor 1 at 1000 Hz takes 1000 * 250 us = 25 % of can0; the 5 others share
  // 80 - 25 = 55 %: 0.55 / (5 * 250 us) = 440 Hz.
  const hycol::CanPlan p = plan_of(one_bus(6, "mit", ", rate_hz: 1000"));
  EXPECT_TRUE(p.motors[0].requested);
  EXPECT_DOUBLE_EQ(p.motors[0].rate_hz, 1000);
  for (std::size_t i = 1; i < 6; ++i) {
    EXPECT_FALSE(p.motors[i].requested);
    EXPECT_NEAR(p.motors[i].rate_hz, 440.0, 1e-9);
  }
  EXPECT_NEAR(p.buses[0].load, 0.8, 1e-12);
  // Below the budget when every motor asks for less.
  std::string slow = one_bus(2, "mit", ", rate_hz: 100");
  slow = replace(slow, "id: 2, protocol: mit, model: mini_cheetah",
                 "id: 2, protocol: mit, model: mini_cheetah, rate_hz: 300");
  const hycol::CanPlan q = plan_of(slow);
  EXPECT_NEAR(q.buses[0].load, (100 + 300) * 250e-6, 1e-12);
}

// ---------------------------------------------------------------- the robots

TEST(BusPlan, Hookquad) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const hycol::CanConfig can = hycol::load_can_config(hookquad_can_path());
  hycol::check_can_joints(can, robot.model);
  const hycol::CanPlan plan = hycol::plan_can_buses(can);
  ASSERT_EQ(plan.buses.size(), 3u);
  ASSERT_EQ(plan.motors.size(), 12u);
  for (std::size_t b = 0; b < 2; ++b) {
    EXPECT_EQ(plan.buses[b].motors.size(), 6u);
    EXPECT_NEAR(plan.buses[b].load, 0.8, 1e-12);
    EXPECT_NEAR(plan.buses[b].frames_per_second, 6400, 1e-9);
  }
  for (const auto& m : plan.motors) EXPECT_NEAR(m.rate_hz, 1600.0 / 3, 1e-9);
  // Host bus: 64-byte FD frames (hycol/loop/host_link.h), 6 joints each: two
  // command and two state frames a host period, 11-bit ids: 34 + 678 / 5 =
  // 169.6 us each (stuffed), 678.4 us a 1 ms period; telemetry (64 bytes too)
  // at 100 Hz adds 1.696 %.
  const hycol::CanBusPlan& host = plan.buses[2];
  EXPECT_TRUE(host.host);
  EXPECT_EQ(plan.host.command_frames, 2);
  EXPECT_EQ(plan.host.joints_per_frame, 6);
  EXPECT_EQ(plan.host.command.length, 64);
  EXPECT_EQ(plan.host.state_period_us, 1000u);
  EXPECT_EQ(plan.host.telemetry_period_us, 10000u);
  EXPECT_NEAR(plan.host.command.seconds_stuffed * 1e6, 169.6, 1e-9);
  EXPECT_NEAR(plan.host.telemetry.seconds_stuffed * 1e6, 169.6, 1e-9);
  EXPECT_NEAR(host.load, 0.6784 + 0.01696, 1e-12);
  EXPECT_NEAR(host.frames_per_second, 4100, 1e-9);
  EXPECT_NEAR(plan.host.max_rate_hz, (0.8 - 0.01696) / 678.4e-6, 1e-6);
  // Every motor clamps to the robot's 2.7 N m.
  for (const auto& m : can.motors) EXPECT_DOUBLE_EQ(m.torque_limit, 2.7);
}

TEST(BusPlan, Solo12) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const hycol::CanConfig can = hycol::load_can_config(solo12_can_path());
  hycol::check_can_joints(can, robot.model);
  const hycol::CanPlan plan = hycol::plan_can_buses(can);
  ASSERT_EQ(plan.motors.size(), 12u);
  for (const auto& m : plan.motors) {
    EXPECT_EQ(can.motors[m.motor].protocol, hycol::CanProtocol::Moteus);
    EXPECT_NEAR(m.exchange_stuffed_s * 1e6, 224.6, 1e-9);
    EXPECT_NEAR(m.rate_hz, 0.8e6 / 1347.6, 1e-9);  // 593.6 Hz
  }
  EXPECT_NEAR(plan.buses[0].load, 0.8, 1e-12);
  EXPECT_NEAR(plan.buses[1].load_unstuffed, 0.8 * 188.6 / 224.6, 1e-12);
}

TEST(BusPlan, CanSectionInlineOrInItsOwnFile) {
  // A robot.yaml naming can.yaml, and the same section inline.
  const std::string dir = temp_dir("robot");
  const std::string urdf = source_path("host/robots/hookquad/hookquad.urdf");
  write_file(dir + "/can.yaml", hookquad_can());
  write_file(dir + "/robot.yaml", "urdf: " + urdf + "\ncan: can.yaml\n");
  const hycol::Robot robot = hycol::load_robot(dir + "/robot.yaml");
  ASSERT_TRUE(robot.config.can.has_value());
  EXPECT_EQ(robot.config.can->file, dir + "/can.yaml");
  EXPECT_EQ(robot.config.can->motors.size(), 12u);

  std::string inline_text = "urdf: " + urdf + "\ncan:\n";
  std::string line;
  for (char c : hookquad_can()) {
    if (c != '\n') {
      line += c;
      continue;
    }
    inline_text += "  " + line + "\n";
    line.clear();
  }
  write_file(dir + "/inline.yaml", inline_text);
  const hycol::Robot inlined = hycol::load_robot(dir + "/inline.yaml");
  ASSERT_TRUE(inlined.config.can.has_value());
  EXPECT_EQ(inlined.config.can->file, dir + "/inline.yaml");
  EXPECT_EQ(inlined.config.can->line, 2 + line_of(hookquad_can(), "\nbuses:") + 1);
  const hycol::CanPlan a = hycol::plan_can_buses(*robot.config.can), b = hycol::plan_can_buses(*inlined.config.can);
  ASSERT_EQ(a.motors.size(), b.motors.size());
  for (std::size_t i = 0; i < a.motors.size(); ++i) EXPECT_DOUBLE_EQ(a.motors[i].rate_hz, b.motors[i].rate_hz);

  // Errors name the file that holds the section.
  write_file(dir + "/bad.yaml", replace(hookquad_can(), "{joint: FL_HFE, bus: can0", "{joint: FL_HFE, bus: can9"));
  write_file(dir + "/robot2.yaml", "urdf: " + urdf + "\ncan: bad.yaml\n");
  expect_error(input_error([&] { hycol::load_robot_config(dir + "/robot2.yaml"); }), dir + "/bad.yaml",
               line_of(hookquad_can(), "joint: FL_HFE"), "can.motors[1].bus", "'can9' is not a bus");
  write_file(dir + "/robot3.yaml", "urdf: " + urdf + "\ncan: nothere.yaml\n");
  expect_error(input_error([&] { hycol::load_robot_config(dir + "/robot3.yaml"); }), dir + "/robot3.yaml", 2, "can",
               "nothere.yaml: file not found");
  write_file(dir + "/robot4.yaml", "urdf: " + urdf + "\ncan: [a]\n");
  expect_error(input_error([&] { hycol::load_robot_config(dir + "/robot4.yaml"); }), dir + "/robot4.yaml", 2, "can",
               "expected a mapping or the name of a YAML file");
}

// ---------------------------------------------------------------- CLI

TEST(BusPlanCli, TextShowsTheFiguresAndTheFormula) {
  const auto r = run_cli({"busplan", hycol::test::bundled_config(), "--can", hookquad_can_path()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* fragment : {"robot hookquad: CAN bus plan", "floor((n - 1) / 4)",
                               "time = nominal bits / bitrate + data bits / data_bitrate",
                               "rate = (load_budget - sum of rate_i * exchange_i) / sum of exchange_j",
                               "bus can0: classic CAN 1 Mbit/s", "111 (135)", "95 (115)", "111.0 (135.0)",
                               "95.0 (115.0)", "1500.0 µs, at most 666.7 Hz each at 100%, 533.3 Hz within 80.0%",
                               "10 kHz each would need 1500.0%", "load 80.0% (65.9% without stuffing), 6400 frames/s",
                               "bus host: CAN FD 1 Mbit/s / 5 Mbit/s", "FL_HAA", "206.0 (250.0)", "533.3"}) {
    EXPECT_NE(r.out.find(fragment), std::string::npos) << "'" << fragment << "' not in:\n" << r.out;
  }
  EXPECT_EQ(r.err, "");
}

TEST(BusPlanCli, JsonKeys) {
  const auto r = run_cli({"busplan", hycol::test::bundled_config(), "--can", hookquad_can_path(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 2u) << "exactly buses and motors at the top level";
  ASSERT_TRUE(j.contains("buses"));
  ASSERT_TRUE(j.contains("motors"));
  ASSERT_EQ(j["buses"].size(), 3u);
  for (const auto& b : j["buses"])
    for (const char* key : {"name", "bitrate", "data_bitrate", "fd", "load", "frames_per_second"})
      EXPECT_TRUE(b.contains(key)) << key << " in " << b.dump();
  EXPECT_EQ(j["buses"][0]["name"], "can0");
  EXPECT_EQ(j["buses"][0]["bitrate"], 1e6);
  EXPECT_TRUE(j["buses"][0]["data_bitrate"].is_null());
  EXPECT_EQ(j["buses"][0]["fd"], false);
  EXPECT_NEAR(j["buses"][0]["load"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR(j["buses"][0]["frames_per_second"].get<double>(), 6400, 1e-9);
  EXPECT_EQ(j["buses"][2]["fd"], true);
  EXPECT_EQ(j["buses"][2]["data_bitrate"], 5e6);
  ASSERT_EQ(j["motors"].size(), 12u);
  for (const auto& m : j["motors"]) {
    for (const char* key : {"joint", "bus", "id", "protocol", "rate_hz"})
      EXPECT_TRUE(m.contains(key)) << key << " in " << m.dump();
    EXPECT_EQ(m["protocol"], "mit");
    EXPECT_NEAR(m["rate_hz"].get<double>(), 1600.0 / 3, 1e-9);
  }
  EXPECT_EQ(j["motors"][0]["joint"], "FL_HAA");
  EXPECT_EQ(j["motors"][0]["bus"], "can0");
  EXPECT_EQ(j["motors"][0]["id"], 1);
}

TEST(BusPlanCli, Solo12Json) {
  HYCOL_REQUIRE_SHARED();
  const auto r = run_cli({"busplan", hycol::test::solo12_config(), "--can", solo12_can_path(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& m : j["motors"]) {
    EXPECT_EQ(m["protocol"], "moteus");
    EXPECT_NEAR(m["rate_hz"].get<double>(), 0.8e6 / 1347.6, 1e-9);
    EXPECT_EQ(m["period_us"], 1700);
  }
  EXPECT_EQ(j["buses"][0]["data_bitrate"], 5e6);
}

TEST(BusPlanCli, NoCanSection) {
  const std::string dir = hycol::test::temp_dir("busplan_no_can");
  hycol::test::write_file(dir + "/robot.yaml",
                          "urdf: " + hycol::test::source_path("host/robots/hookquad/hookquad.urdf") + "\n");
  const auto r = run_cli({"busplan", dir + "/robot.yaml"});
  expect_cli_error(r, {"robot.yaml: can: no CAN section", "--can FILE"});
}

TEST(BusPlanCli, RefusesARateThatDoesNotFit) {
  const std::string text = hookquad_can();
  const std::string fl_haa = "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, torque_limit: 2.7";
  struct Case {
    std::string yaml;
    std::string key;
    std::vector<std::string> fragments;
  };
  std::string all = text;
  for (const char* j : {"FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE"}) {
    const std::string at = std::string("{joint: ") + j + ", bus: can0";
    all = replace(all, at, at + ", rate_hz: 1000");
  }
  const Case cases[] = {
      // 4000 Hz * 250 us = 100 % > 80 %: the 6 motors at 533 Hz would fit.
      {replace(text, fl_haa, fl_haa + ", rate_hz: 4000"),
       "can.motors[0].rate_hz",
       {"4000 Hz does not fit bus can0's 80% load budget", "the requested rates alone need 100%", "533 Hz would fit"}},
      // All six at 1000 Hz need 150 %: 533 Hz each would fit.
      {all, "can.motors[0].rate_hz", {"1000 Hz does not fit bus can0's 80%", "need 150%", "533 Hz would fit"}},
      // 3000 Hz and five at 100 Hz need 87.5 %: capped at 2700 Hz it fits
      // (2700 * 250 us + 5 * 100 * 250 us = 80 %).
      {[&] {
         std::string y = replace(text, fl_haa, fl_haa + ", rate_hz: 3000");
         for (const char* j : {"FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE"}) {
           const std::string at = std::string("{joint: ") + j + ", bus: can0";
           y = replace(y, at, at + ", rate_hz: 100");
         }
         return y;
       }(),
       "can.motors[0].rate_hz",
       {"3000 Hz", "need 87.5%", "2700 Hz would fit"}},
      // The host link: 5000 Hz * 678.4 us; (80 - 1.696) % / 678.4 us = 1154.2 Hz.
      {replace(text, "rate_hz: 1000, timeout_ms: 5", "rate_hz: 5000, timeout_ms: 5"),
       "can.host.rate_hz",
       {"5000 Hz does not fit bus host's 80% load budget", "1154 Hz would fit"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string path = write_can(c.yaml);
    const auto r = run_cli({"busplan", hycol::test::bundled_config(), "--can", path});
    std::vector<std::string> fragments = c.fragments;
    fragments.push_back(path + ":");
    fragments.push_back(": " + c.key + ": ");
    expect_cli_error(r, fragments);
  }
}

// ---------------------------------------------------------------- config errors

TEST(CanConfigErrors, EachOneLineNamingTheField) {
  const std::string text = hookquad_can();
  struct Case {
    std::string yaml;
    std::string line_of;  // text on the reported line ("" : not checked)
    std::string key;
    std::string fragment;
  };
  const std::string fl_haa = "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, torque_limit: 2.7}";
  const std::string fl_hfe = "{joint: FL_HFE, bus: can0, id: 2, protocol: mit, model: mini_cheetah, torque_limit: 2.7}";
  const std::string fd_can0 = "{name: can0, bitrate: 1000000, data_bitrate: 5000000, fd: true}";
  const std::string host_bus = "{name: host, bitrate: 1000000, data_bitrate: 5000000, fd: true}";
  const std::string host = "host: {bus: host, command_id: 0x010, state_id: 0x020";
  const Case cases[] = {
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, colour: red}"),
       "joint: FL_HAA", "can.motors[0].colour", "unknown key (expected one of:"},
      {replace(text, "{joint: FL_HFE, bus: can0", "{joint: FL_HFE, bus: can9"), "joint: FL_HFE", "can.motors[1].bus",
       "'can9' is not a bus (buses: can0, can1, host)"},
      {replace(text, fl_hfe, "{joint: FL_HFE, bus: can0, id: 1, protocol: mit, model: mini_cheetah}"), "joint: FL_HFE",
       "can.motors[1].id", "id 1 on bus 'can0' is already can.motors[0]'s"},
      {replace(text, fl_hfe, "{joint: FL_HAA, bus: can0, id: 2, protocol: mit, model: mini_cheetah}"), "id: 2,",
       "can.motors[1].joint", "'FL_HAA' listed twice (also can.motors[0])"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: moteus, kp: 1, kd: 0.1, torque_limit: 1}"),
       "joint: FL_HAA", "can.motors[0].bus", "'can0' is a classic bus: moteus speaks CAN FD only"},
      {replace(replace(text, "{name: can0, bitrate: 1000000, load_budget: 0.8}", fd_can0), fl_hfe,
               "{joint: FL_HFE, bus: can0, id: 2, protocol: moteus, kp: 1, kd: 0.1, torque_limit: 1}"),
       "joint: FL_HFE", "can.motors[1].protocol", "moteus on bus 'can0', which carries mit (can.motors[0])"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, kp: 1}"),
       "joint: FL_HAA", "can.motors[0].kp", "only for protocol moteus"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: ak70_10}"), "joint: FL_HAA",
       "can.motors[0].model", "unknown MIT-mode motor 'ak70_10'"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: can, model: mini_cheetah}"), "joint: FL_HAA",
       "can.motors[0].protocol", "expected mit or moteus"},
      {replace(text, fl_haa,
               "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, ranges: {kp: [1, 500]}}"),
       "joint: FL_HAA", "can.motors[0].ranges.kp", "expected [0, max]"},
      {replace(text, fl_haa,
               "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, ranges: {t: [5, -5]}}"),
       "joint: FL_HAA", "can.motors[0].ranges.t", "min must be below max"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 0, protocol: mit, model: mini_cheetah}"), "joint: FL_HAA",
       "can.motors[0].id", "0 is the host's id"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 300, protocol: mit, model: mini_cheetah}"),
       "joint: FL_HAA", "can.motors[0].id", "300 exceeds 255"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, direction: 2}"),
       "joint: FL_HAA", "can.motors[0].direction", "expected 1 or -1"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, rate_hz: 0}"),
       "joint: FL_HAA", "can.motors[0].rate_hz", "must be positive (Hz), got 0"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, gear_ratio: -9}"),
       "joint: FL_HAA", "can.motors[0].gear_ratio", "must be positive"},
      {replace(text, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit,",
               "{joint: FL_HAA, bus: host, id: 1, protocol: mit,"),
       "joint: FL_HAA", "can.motors[0].bus", "'host' is the host bus (can.host.bus)"},
      {replace(text, host_bus, "{name: host, bitrate: 1000000}"), "host: {bus", "can.host.bus",
       "'host' is not an FD bus"},
      {replace(text, host_bus, "{name: host, bitrate: 1000000, data_bitrate: 5000000}"), "{name: host",
       "can.buses[2].data_bitrate", "only for an FD bus (fd: true)"},
      {replace(text, host_bus, "{name: host, bitrate: 1000000, fd: true}"), "{name: host", "can.buses[2].data_bitrate",
       "required key is missing"},
      {replace(text, host_bus, "{name: host, bitrate: 1000000, data_bitrate: 500000, fd: true}"), "{name: host",
       "can.buses[2].data_bitrate", "below the nominal bitrate"},
      {replace(text, host_bus, "{name: host, bitrate: 2000000, data_bitrate: 5000000, fd: true}"), "{name: host",
       "can.buses[2].bitrate", "exceeds 1 Mbit/s"},
      {replace(text, host_bus, "{name: host, bitrate: 1000000, data_bitrate: 5000000, fd: yes}"), "{name: host",
       "can.buses[2].fd", "expected true or false"},
      {replace(text, "{name: can1, bitrate: 1000000, load_budget: 0.8}",
               "{name: can1, bitrate: 1000000, load_budget: 1.5}"),
       "{name: can1", "can.buses[1].load_budget", "(0, 1]"},
      {replace(text, "{name: can1, bitrate: 1000000, load_budget: 0.8}", "{name: can0, bitrate: 1000000}"),
       "{name: can0, bitrate: 1000000}", "can.buses[1].name", "'can0' is given twice"},
      {replace(text, "  - {name: can1,", "  - {name: can2, bitrate: 1000000}\n  - {name: can1,"), "{name: can2",
       "can.buses[1].name", "bus 'can2' carries no motor and is not the host bus"},
      {replace(text, host, "host: {bus: host, command_id: 0x010, state_id: 16"), "host: {bus", "can.host.state_id",
       "id 16 is already can.host.command_id's"},
      {replace(text, fl_haa, "{joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, torque_limit: 20}"),
       "joint: FL_HAA", "can.motors[0].torque_limit", "20 N m exceeds what the MIT range carries at the joint (18 N m"},
      {replace(text, "rate_hz: 1000, timeout_ms: 5", "rate_hz: 20000, timeout_ms: 5"), "host: {bus", "can.host.rate_hz",
       "20000 Hz exceeds the gateway's tick rate, 10000 Hz"},
      {replace(text, "rate_hz: 1000, timeout_ms: 5", "rate_hz: 0, timeout_ms: 5"), "host: {bus", "can.host.rate_hz",
       "must be positive"},
      {replace(text, "rate_hz: 1000, timeout_ms: 5", "rate_hz: 1000, timeout_ms: 0.5"), "host: {bus",
       "can.host.timeout_ms", "shorter than one host period (1 ms"},
      {replace(text, "host_stream_ms: 5 ", "host_stream_ms: 0.5 "), "host_stream_ms", "can.timeouts.host_stream_ms",
       "0.5 ms is shorter than one host period"},
      {replace(text, "telemetry_hz: 100", "telemetry_hz: -1"), "telemetry_hz", "can.telemetry_hz", "must be positive"},
      {replace(text, "kd_safe: 0.5 ", "kd_safe: 10 "), "kd_safe", "can.safe.kd_safe",
       "10 N m s/rad exceeds can.motors[0]'s kd range 0..5"},
      {replace(text, "  kd_safe: 0.5 ", "  damping_fraction: 0.5 "), "damping_fraction", "can.safe.damping_fraction",
       "no motor speaks moteus"},
      {replace(text, "rearm_ticks: 1000", "rearm_ticks: 0"), "rearm_ticks", "can.rearm_ticks", "must be positive"},
      {replace(text, "rearm_ticks: 1000", "rearm_ticks: 1.5"), "rearm_ticks", "can.rearm_ticks",
       "expected a non-negative integer"},
      {text + "colour: red\n", "colour", "can.colour", "unknown key"},
      {text + "moteus_source: 3\n", "moteus_source", "can.moteus_source", "no motor speaks moteus"},
      {replace(text, "  host_stream_ms: 5 ", "  max_extrapolation_us: 6000\n  host_stream_ms: 5 "), "max_extrapolation_us",
       "can.timeouts.max_extrapolation_us", "6000 µs exceeds can.timeouts.driver_reply_us (5000 µs)"},
      {replace(text, "telemetry_hz: 100\n", ""), "", "can.telemetry_hz", "required key is missing"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key + ": " + c.fragment);
    const std::string path = write_can(c.yaml);
    const int line = c.line_of.empty() ? 0 : line_of(c.yaml, c.line_of);
    expect_error(input_error([&] { hycol::load_can_config(path); }), path, line, c.key, c.fragment);
  }
}

// The moteus servos' watchdog (four reply timeouts) is an int16 register of
// ms: a reply timeout beyond 8.19 s cannot be sent, so it is refused here
// rather than by the gateway at boot.
TEST(CanConfigErrors, MoteusWatchdogMustFitItsRegister) {
  const std::string ok = replace(one_bus(6, "moteus"), "driver_reply_us: 50000", "driver_reply_us: 8191750");
  EXPECT_NO_THROW(hycol::load_can_config(write_can(ok)));
  const std::string text = replace(one_bus(6, "moteus"), "driver_reply_us: 50000", "driver_reply_us: 8200000");
  const std::string path = write_can(text);
  expect_error(input_error([&] { hycol::load_can_config(path); }), path, line_of(text, "timeouts"),
               "can.timeouts.driver_reply_us", "at most 8191750 µs");
  // MIT has no such register.
  EXPECT_NO_THROW(hycol::load_can_config(
      write_can(replace(one_bus(6, "mit"), "driver_reply_us: 50000", "driver_reply_us: 8200000"))));
}

TEST(CanConfigErrors, JointsAgainstTheModelExitTwo) {
  const std::string text = hookquad_can();
  struct Case {
    std::string yaml;
    std::vector<std::string> fragments;
  };
  const std::string hr_kfe =
      "  - {joint: HR_KFE, bus: can1, id: 6, protocol: mit, model: mini_cheetah, torque_limit: 2.7}\n";
  const Case cases[] = {
      {replace(text, "{joint: FL_HAA,", "{joint: imu_mount,"),
       {"can.motors[0].joint: 'imu_mount' is not an actuated joint"}},
      {replace(text, "{joint: FL_HAA,", "{joint: nope,"), {"can.motors[0].joint: 'nope' is not an actuated joint"}},
      {replace(text, hr_kfe, ""), {"can.motors: no motor for actuated joint HR_KFE"}},
      {replace(text, "{joint: FL_HFE, bus: can0", "{joint: FL_HFE, bus: can9"),
       {"can.motors[1].bus: 'can9' is not a bus"}},
      // A state ages up to its period (1900 us), the wait for the gateway's
      // command slot (11 other motors, 1100 us), a round of the bus (1500 us)
      // and a tick (100 us) between replies: 4600 us.
      {replace(text, "driver_reply_us: 5000", "driver_reply_us: 4000"),
       {"can.timeouts.driver_reply_us: 4000 µs is shorter than can.motors[0]'s state can age between two replies",
        "period 1900 µs + wait for the command slot 1100 µs + round of bus can0 1500 µs + tick 100 µs = 4600 µs"}},
      // Three buses of four motors at 100 %: a round of 1000 us, every motor
      // at 1 kHz, 12,000 commands per second: more than one per tick.
      {[&] {
         std::string t = replace(text, "{name: can0, bitrate: 1000000, load_budget: 0.8}",
                                 "{name: can0, bitrate: 1000000, load_budget: 1.0}");
         t = replace(t, "{name: can1, bitrate: 1000000, load_budget: 0.8}",
                     "{name: can1, bitrate: 1000000, load_budget: 1.0}\n  - {name: can2, bitrate: 1000000, load_budget: 1.0}");
         t = replace(t, "{joint: FR_HFE, bus: can0", "{joint: FR_HFE, bus: can2");
         t = replace(t, "{joint: FR_KFE, bus: can0", "{joint: FR_KFE, bus: can2");
         t = replace(t, "{joint: HR_HFE, bus: can1, id: 5", "{joint: HR_HFE, bus: can2, id: 7");
         return replace(t, "{joint: HR_KFE, bus: can1, id: 6", "{joint: HR_KFE, bus: can2, id: 8");
       }(),
       {"can.motors: the motors' rates need 12000 commands per second in all; the gateway sends one motor command "
        "per 100 µs tick, at most 9500 per second"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fragments[0]);
    const std::string path = write_can(c.yaml);
    std::vector<std::string> fragments = c.fragments;
    fragments.push_back(path + ":");
    expect_cli_error(run_cli({"busplan", hycol::test::bundled_config(), "--can", path}), fragments);
  }
  // A missing --can file.
  expect_cli_error(run_cli({"busplan", hycol::test::bundled_config(), "--can", "/nonexistent/can.yaml"}),
                   {"/nonexistent/can.yaml: can file not found"});
}

}  // namespace
