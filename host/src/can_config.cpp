#include "hycol/can_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "hycol/can/mit.h"
#include "hycol/can/moteus.h"
#include "hycol/error.hpp"
#include "hycol/loop/gateway.h"
#include "hycol/loop/host_link.h"
#include "hycol/model.hpp"
#include "hycol/robot_config.hpp"

namespace fs = std::filesystem;

namespace hycol {

const char* can_protocol_name(CanProtocol p) { return p == CanProtocol::Mit ? "mit" : "moteus"; }

namespace {

MitRanges from_firmware(const hycol_mit_ranges& r) {
  return {r.p_min, r.p_max, r.v_min, r.v_max, r.kp_max, r.kd_max, r.t_min, r.t_max, static_cast<int>(r.reply)};
}

const std::map<std::string, const hycol_mit_ranges*>& mit_models() {
  static const std::map<std::string, const hycol_mit_ranges*> models{{"mini_cheetah", &hycol_mit_ranges_mini_cheetah},
                                                                     {"ak80_9", &hycol_mit_ranges_ak80_9},
                                                                     {"ak10_9", &hycol_mit_ranges_ak10_9}};
  return models;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// "%g" without the exponent for the magnitudes of this file.
std::string num(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g%%", 100.0 * fraction);
  return buffer;
}

// A rate that fits, rounded down so that it still fits.
std::string fitting_rate(double hz) {
  char buffer[64];
  if (hz >= 10)
    std::snprintf(buffer, sizeof buffer, "%.0f Hz", std::floor(hz));
  else
    std::snprintf(buffer, sizeof buffer, "%.3g Hz", std::floor(hz * 100.0) / 100.0);
  return buffer;
}

std::string motor_key(std::size_t i) { return "can.motors[" + std::to_string(i) + "]"; }

// YAML helpers of the section: errors "FILE:LINE: KEY: message" in the file
// that holds the section.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    fail_at(line(node), key, message);
  }
  [[noreturn]] void fail_at(int line, const std::string& key, const std::string& message) const {
    throw InputError(file_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + ": " + message);
  }

  int line(const YAML::Node& node) const { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

  void expect_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }

  // Unique scalar keys with values, all in `allowed`.
  void check_keys(const YAML::Node& node, const std::string& where, const std::vector<std::string>& allowed) const {
    expect_map(node, where);
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(kv.first, where, "expected a name as key");
      const std::string name = kv.first.Scalar(), at = where + "." + name;
      if (kv.second.IsNull()) fail(kv.first, at, "missing value");
      if (!seen.insert(name).second) fail(kv.first, at, "key given twice");
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::vector<std::string> sorted = allowed;
        std::sort(sorted.begin(), sorted.end());
        fail(kv.first, at, "unknown key (expected one of: " + join(sorted) + ")");
      }
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& where, const std::string& key,
                      const std::string& what = "") const {
    const YAML::Node v = map[key];
    if (!v) fail(map, where + "." + key, "required key is missing" + (what.empty() ? "" : " (" + what + ")"));
    return v;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string");
    const std::string s = node.Scalar();
    if (s.empty()) fail(node, key, "expected a non-empty string");
    return s;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    const std::optional<double> v = parse_config_number(node.Scalar());
    if (!v) fail(node, key, "expected a number, got '" + node.Scalar() + "'");
    return *v;
  }

  double positive(const YAML::Node& node, const std::string& key, const std::string& unit = "") const {
    const double v = number(node, key);
    if (!(v > 0)) fail(node, key, "must be positive" + (unit.empty() ? "" : " (" + unit + ")") + ", got " + num(v));
    return v;
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar()) {
      const std::string s = node.Scalar();
      if (s == "true") return true;
      if (s == "false") return false;
    }
    fail(node, key, "expected true or false");
  }

  // A non-negative integer, decimal or 0x hexadecimal, at most `max`.
  std::uint64_t integer(const YAML::Node& node, const std::string& key, std::uint64_t max) const {
    if (!node.IsScalar()) fail(node, key, "expected an integer");
    const std::string s = node.Scalar();
    const bool hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    const std::string digits = hex ? s.substr(2) : s;
    const std::string allowed = hex ? "0123456789abcdefABCDEF" : "0123456789";
    if (digits.empty() || digits.size() > 12 || digits.find_first_not_of(allowed) != std::string::npos)
      fail(node, key, "expected a non-negative integer (decimal or 0x hex), got '" + s + "'");
    const std::uint64_t v = std::stoull(digits, nullptr, hex ? 16 : 10);
    if (v > max) fail(node, key, s + " exceeds " + std::to_string(max));
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

constexpr std::uint64_t kMaxExtendedId = 0x1FFFFFFFu;
constexpr std::uint32_t kMaxStandardId = 0x7FFu;

// Host link frames per direction for n joints (hycol/loop/host_link.h).
int host_frames(std::size_t joints) {
  const std::size_t n = std::max<std::size_t>(1, joints);
  return static_cast<int>((n + HYCOL_HOST_JOINTS_PER_FRAME - 1) / HYCOL_HOST_JOINTS_PER_FRAME);
}

// What an MIT range carries at the joint.
double mit_torque_reach(const CanMotor& m) { return std::min(-m.ranges.t_min, m.ranges.t_max) * m.gear_ratio; }

CanBus parse_bus(const Reader& r, const YAML::Node& node, const std::string& at) {
  r.check_keys(node, at, {"name", "bitrate", "data_bitrate", "fd", "load_budget"});
  CanBus b;
  b.line = r.line(node);
  b.name = r.string(r.required(node, at, "name"), at + ".name");
  const YAML::Node rate = r.required(node, at, "bitrate", "bit/s");
  b.bitrate = r.positive(rate, at + ".bitrate", "bit/s");
  if (b.bitrate > 1e6)
    r.fail(rate, at + ".bitrate", num(b.bitrate) + " bit/s exceeds 1 Mbit/s, the highest nominal rate of ISO 11898");
  if (node["fd"]) b.fd = r.boolean(node["fd"], at + ".fd");
  if (const YAML::Node d = node["data_bitrate"]) {
    if (!b.fd) r.fail(d, at + ".data_bitrate", "only for an FD bus (fd: true)");
    b.data_bitrate = r.positive(d, at + ".data_bitrate", "bit/s");
    if (b.data_bitrate < b.bitrate)
      r.fail(d, at + ".data_bitrate", num(b.data_bitrate) + " bit/s is below the nominal bitrate " + num(b.bitrate));
  } else if (b.fd) {
    r.fail(node, at + ".data_bitrate", "required key is missing (the data-phase rate of an FD bus, bit/s)");
  } else {
    b.data_bitrate = b.bitrate;
  }
  if (const YAML::Node l = node["load_budget"]) {
    b.load_budget = r.number(l, at + ".load_budget");
    if (!(b.load_budget > 0 && b.load_budget <= 1))
      r.fail(l, at + ".load_budget", "expected a fraction of the bus time in (0, 1], got " + num(b.load_budget));
  }
  return b;
}

std::pair<double, double> range(const Reader& r, const YAML::Node& node, const std::string& key, bool gain) {
  if (!node.IsSequence() || node.size() != 2) r.fail(node, key, gain ? "expected [0, max]" : "expected [min, max]");
  const double lo = r.number(node[0], key), hi = r.number(node[1], key);
  if (gain && lo != 0) r.fail(node, key, "expected [0, max]: MIT-mode gains range from 0");
  if (!(lo < hi)) r.fail(node, key, "min must be below max");
  return {lo, hi};
}

const std::vector<std::string> kMitKeys{"model", "ranges"};
const std::vector<std::string> kMoteusKeys{"kp", "kd"};

CanMotor parse_motor(const Reader& r, const YAML::Node& node, const std::string& at) {
  std::vector<std::string> keys{"joint",       "bus",        "id",      "protocol",    "direction",
                                "zero_offset", "gear_ratio", "rate_hz", "torque_limit"};
  keys.insert(keys.end(), kMitKeys.begin(), kMitKeys.end());
  keys.insert(keys.end(), kMoteusKeys.begin(), kMoteusKeys.end());
  r.check_keys(node, at, keys);
  CanMotor m;
  m.line = r.line(node);
  m.joint = r.string(r.required(node, at, "joint"), at + ".joint");
  m.bus = r.string(r.required(node, at, "bus"), at + ".bus");
  const YAML::Node protocol = r.required(node, at, "protocol", "mit or moteus");
  const std::string p = r.string(protocol, at + ".protocol");
  if (p == "mit")
    m.protocol = CanProtocol::Mit;
  else if (p == "moteus")
    m.protocol = CanProtocol::Moteus;
  else
    r.fail(protocol, at + ".protocol", "expected mit or moteus, got '" + p + "'");
  const bool mit = m.protocol == CanProtocol::Mit;
  for (const std::string& k : mit ? kMoteusKeys : kMitKeys)
    if (node[k]) r.fail(node[k], at + "." + k, std::string("only for protocol ") + (mit ? "moteus" : "mit"));

  const YAML::Node id = r.required(node, at, "id");
  const std::uint64_t max_id = mit ? 255 : 127;  // MIT: byte 0 of the reply; moteus: 7-bit destination
  m.id = static_cast<std::uint32_t>(r.integer(id, at + ".id", max_id));
  if (m.id == 0) r.fail(id, at + ".id", "0 is the host's id (motor ids are 1.." + std::to_string(max_id) + ")");

  if (const YAML::Node d = node["direction"]) {
    const double v = r.number(d, at + ".direction");
    if (v != 1 && v != -1) r.fail(d, at + ".direction", "expected 1 or -1");
    m.direction = static_cast<int>(v);
  }
  if (node["zero_offset"]) m.zero_offset = r.number(node["zero_offset"], at + ".zero_offset");
  if (node["gear_ratio"]) m.gear_ratio = r.positive(node["gear_ratio"], at + ".gear_ratio");
  if (const YAML::Node rate = node["rate_hz"]) {
    m.rate_hz = r.positive(rate, at + ".rate_hz", "Hz");
    m.rate_line = r.line(rate);
    // The gateway's periods are at most 10 s (hycol_gw_config_check: its due
    // times are 32-bit µs differences).
    if (*m.rate_hz < 0.1) r.fail(rate, at + ".rate_hz", num(*m.rate_hz) + " Hz: at least 0.1 Hz (a period of 10 s)");
  }

  if (mit) {
    const YAML::Node model = r.required(node, at, "model", "mini_cheetah, ak80_9 or ak10_9");
    m.model = r.string(model, at + ".model");
    const std::optional<MitRanges> ranges = mit_model_ranges(m.model);
    if (!ranges)
      r.fail(model, at + ".model",
             "unknown MIT-mode motor '" + m.model + "' (expected one of: ak10_9, ak80_9, mini_cheetah)");
    m.ranges = *ranges;
    if (const YAML::Node o = node["ranges"]) {
      const std::string where = at + ".ranges";
      r.check_keys(o, where, {"p", "v", "kp", "kd", "t"});
      if (o["p"]) std::tie(m.ranges.p_min, m.ranges.p_max) = range(r, o["p"], where + ".p", false);
      if (o["v"]) std::tie(m.ranges.v_min, m.ranges.v_max) = range(r, o["v"], where + ".v", false);
      if (o["t"]) std::tie(m.ranges.t_min, m.ranges.t_max) = range(r, o["t"], where + ".t", false);
      if (o["kp"]) m.ranges.kp_max = range(r, o["kp"], where + ".kp", true).second;
      if (o["kd"]) m.ranges.kd_max = range(r, o["kd"], where + ".kd", true).second;
    }
    if (!(m.ranges.t_min < 0 && m.ranges.t_max > 0))
      r.fail(node["ranges"], at + ".ranges.t", "the torque range must contain 0");
    const double reach = mit_torque_reach(m);
    if (const YAML::Node t = node["torque_limit"]) {
      m.torque_limit = r.positive(t, at + ".torque_limit", "N m at the joint");
      if (m.torque_limit > reach)
        r.fail(t, at + ".torque_limit",
               num(m.torque_limit) + " N m exceeds what the MIT range carries at the joint (" + num(reach) +
                   " N m: t range times gear_ratio)");
    } else {
      m.torque_limit = reach;
    }
  } else {
    m.kp = r.positive(r.required(node, at, "kp", "the drive's configured kp, N m/rad"), at + ".kp", "N m/rad");
    m.kd = r.positive(r.required(node, at, "kd", "the drive's configured kd, N m s/rad"), at + ".kd", "N m s/rad");
    m.torque_limit =
        r.positive(r.required(node, at, "torque_limit", "N m at the joint"), at + ".torque_limit", "N m at the joint");
  }
  return m;
}

}  // namespace

std::optional<MitRanges> mit_model_ranges(const std::string& model) {
  const auto it = mit_models().find(model);
  if (it == mit_models().end()) return std::nullopt;
  return from_firmware(*it->second);
}

const CanBus* CanConfig::find_bus(const std::string& name) const {
  for (const CanBus& b : buses)
    if (b.name == name) return &b;
  return nullptr;
}

CanFrame can_frame(const std::string& what, const CanBus& bus, bool fd, bool extended, int payload) {
  CanFrame f;
  f.what = what;
  f.fd = fd;
  f.extended = extended;
  f.payload = payload;
  f.length = fd ? can_fd_length(payload) : payload;
  f.bits = can_frame_bits(fd, extended, payload);
  const double data_rate = fd ? bus.data_bitrate : bus.bitrate;
  f.seconds = f.bits.nominal / bus.bitrate + f.bits.data / data_rate;
  f.seconds_stuffed = f.bits.nominal_stuffed / bus.bitrate + f.bits.data_stuffed / data_rate;
  return f;
}

// ---------------------------------------------------------------- parsing

namespace {

YAML::Node load_can_file(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(file + ": can: expected a mapping at the top level (the can: section)");
  return root;
}

CanConfig parse_can_root(const YAML::Node& root, const std::string& file, int line);

}  // namespace

CanConfig parse_can_config(const YAML::Node& node, const std::string& config_path) {
  const int line = node.Mark().line + 1;
  if (node.IsMap()) return parse_can_root(node, config_path, line);
  if (!node.IsScalar())
    throw InputError(config_path + ":" + std::to_string(line) +
                     ": can: expected a mapping or the name of a YAML file holding it");
  const std::string name = node.Scalar();
  const fs::path p(name);
  const std::string file = (p.is_absolute() ? p : fs::path(config_path).parent_path() / p).lexically_normal().string();
  std::error_code ec;
  if (name.empty() || !fs::is_regular_file(file, ec))
    throw InputError(config_path + ":" + std::to_string(line) + ": can: " + file + ": file not found");
  return parse_can_root(load_can_file(file), file, 1);
}

CanConfig load_can_config(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": can file not found");
  return parse_can_root(load_can_file(path), path, 1);
}

namespace {

CanConfig parse_can_root(const YAML::Node& root, const std::string& file, int line) {
  CanConfig c;
  c.file = file;
  c.line = line;
  const Reader r(c.file);
  try {
    r.check_keys(root, "can",
                 {"buses", "host", "motors", "timeouts", "telemetry_hz", "safe", "rearm_ticks", "moteus_source"});

    // buses
    const YAML::Node buses = r.required(root, "can", "buses");
    if (!buses.IsSequence() || buses.size() == 0) r.fail(buses, "can.buses", "expected a non-empty list of buses");
    for (std::size_t i = 0; i < buses.size(); ++i) {
      const std::string at = "can.buses[" + std::to_string(i) + "]";
      CanBus b = parse_bus(r, buses[i], at);
      for (std::size_t j = 0; j < c.buses.size(); ++j)
        if (c.buses[j].name == b.name)
          r.fail(buses[i]["name"], at + ".name",
                 "'" + b.name + "' is given twice (also can.buses[" + std::to_string(j) + "])");
      c.buses.push_back(b);
    }
    std::vector<std::string> bus_names;
    for (const CanBus& b : c.buses) bus_names.push_back(b.name);

    // host (its bus checked once the motors are known)
    const YAML::Node host = r.required(root, "can", "host");
    r.check_keys(host, "can.host", {"bus", "command_id", "state_id", "telemetry_id", "rate_hz", "timeout_ms"});
    c.host.line = r.line(host);
    const YAML::Node host_bus = r.required(host, "can.host", "bus");
    c.host.bus = r.string(host_bus, "can.host.bus");
    const YAML::Node host_rate = r.required(host, "can.host", "rate_hz");
    c.host.rate_hz = r.positive(host_rate, "can.host.rate_hz", "Hz");
    c.host.rate_line = r.line(host_rate);
    const YAML::Node host_timeout = r.required(host, "can.host", "timeout_ms");
    c.host.timeout_ms = r.positive(host_timeout, "can.host.timeout_ms", "ms");

    // motors
    const YAML::Node motors = r.required(root, "can", "motors", "one per actuated joint");
    if (!motors.IsSequence() || motors.size() == 0)
      r.fail(motors, "can.motors", "expected a list of motors, one per actuated joint");
    c.motors_line = r.line(motors);
    std::map<std::string, std::size_t> joint_owner;
    std::map<std::pair<std::string, std::uint32_t>, std::size_t> id_owner;
    std::map<std::string, std::size_t> first_on_bus;
    for (std::size_t i = 0; i < motors.size(); ++i) {
      const std::string at = motor_key(i);
      const YAML::Node n = motors[i];
      CanMotor m = parse_motor(r, n, at);
      const CanBus* bus = c.find_bus(m.bus);
      if (!bus) r.fail(n["bus"], at + ".bus", "'" + m.bus + "' is not a bus (buses: " + join(bus_names) + ")");
      if (m.bus == c.host.bus)
        r.fail(n["bus"], at + ".bus",
               "'" + m.bus + "' is the host bus (can.host.bus): the host link has a bus of its own");
      if (m.protocol == CanProtocol::Moteus && !bus->fd)
        r.fail(n["bus"], at + ".bus", "'" + m.bus + "' is a classic bus: moteus speaks CAN FD only (fd: true)");
      // A classic CAN controller answers FD frames with error frames: an FD
      // bus carries either MIT drivers (classic frames only) or moteus drives.
      const auto first = first_on_bus.emplace(m.bus, i);
      if (!first.second && c.motors[first.first->second].protocol != m.protocol)
        r.fail(n["protocol"], at + ".protocol",
               std::string(can_protocol_name(m.protocol)) + " on bus '" + m.bus + "', which carries " +
                   can_protocol_name(c.motors[first.first->second].protocol) + " (" + motor_key(first.first->second) +
                   "): MIT drivers' classic CAN controllers destroy FD frames, so the two cannot share a bus");
      if (const auto j = joint_owner.emplace(m.joint, i); !j.second)
        r.fail(n["joint"], at + ".joint", "'" + m.joint + "' listed twice (also " + motor_key(j.first->second) + ")");
      if (const auto k = id_owner.emplace(std::make_pair(m.bus, m.id), i); !k.second)
        r.fail(
            n["id"], at + ".id",
            "id " + std::to_string(m.id) + " on bus '" + m.bus + "' is already " + motor_key(k.first->second) + "'s");
      c.motors.push_back(m);
    }

    // The host bus: FD, of its own.
    const CanBus* hb = c.find_bus(c.host.bus);
    if (!hb) r.fail(host_bus, "can.host.bus", "'" + c.host.bus + "' is not a bus (buses: " + join(bus_names) + ")");
    if (!hb->fd) r.fail(host_bus, "can.host.bus", "'" + c.host.bus + "' is not an FD bus: the host link needs CAN FD");
    for (std::size_t i = 0; i < c.buses.size(); ++i)
      if (c.buses[i].name != c.host.bus && !first_on_bus.count(c.buses[i].name))
        r.fail(buses[i]["name"], "can.buses[" + std::to_string(i) + "].name",
               "bus '" + c.buses[i].name + "' carries no motor and is not the host bus");

    // Host ids: one per stream (every frame of a stream carries its first joint).
    const char* const id_keys[3] = {"command_id", "state_id", "telemetry_id"};
    std::uint32_t* const ids[3] = {&c.host.command_id, &c.host.state_id, &c.host.telemetry_id};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string key = std::string("can.host.") + id_keys[k];
      const YAML::Node n = r.required(host, "can.host", id_keys[k]);
      *ids[k] = static_cast<std::uint32_t>(r.integer(n, key, kMaxExtendedId));
      for (std::size_t j = 0; j < k; ++j)
        if (*ids[j] == *ids[k])
          r.fail(n, key, "id " + std::to_string(*ids[k]) + " is already can.host." + id_keys[j] + "'s");
    }
    const double max_rate = 1e6 / kGatewayTickUs;
    if (c.host.rate_hz > max_rate)
      r.fail(host_rate, "can.host.rate_hz",
             num(c.host.rate_hz) + " Hz exceeds the gateway's tick rate, " + num(max_rate) + " Hz");
    if (c.motors.size() > HYCOL_GW_MAX_MOTORS)
      r.fail(motors, "can.motors",
             std::to_string(c.motors.size()) + " motors: the gateway drives at most " +
                 std::to_string(HYCOL_GW_MAX_MOTORS));
    if (c.buses.size() > HYCOL_GW_MAX_BUSES)
      r.fail(buses, "can.buses",
             std::to_string(c.buses.size()) + " buses: the gateway drives at most " +
                 std::to_string(HYCOL_GW_MAX_BUSES) + ", the host bus included");
    const double host_period_ms = 1000.0 / c.host.rate_hz;
    if (c.host.timeout_ms < host_period_ms)
      r.fail(host_timeout, "can.host.timeout_ms",
             num(c.host.timeout_ms) + " ms is shorter than one host period (" + num(host_period_ms) +
                 " ms at rate_hz " + num(c.host.rate_hz) + ")");

    // timeouts
    const YAML::Node timeouts = r.required(root, "can", "timeouts");
    r.check_keys(timeouts, "can.timeouts", {"driver_reply_us", "host_stream_ms", "max_extrapolation_us"});
    const YAML::Node reply = r.required(timeouts, "can.timeouts", "driver_reply_us");
    c.driver_reply_us = r.positive(reply, "can.timeouts.driver_reply_us", "µs");
    c.driver_reply_line = r.line(reply);
    if (c.driver_reply_us > 1e7)
      r.fail(reply, "can.timeouts.driver_reply_us",
             num(c.driver_reply_us) + " µs: at most 10000000 (10 s; the gateway's ages are 32-bit µs differences)");
    c.max_extrapolation_us = c.driver_reply_us;
    if (const YAML::Node e = timeouts["max_extrapolation_us"]) {
      c.max_extrapolation_us = r.positive(e, "can.timeouts.max_extrapolation_us", "µs");
      // A state older than driver_reply_us is lost: extrapolating further is never used.
      if (c.max_extrapolation_us > c.driver_reply_us)
        r.fail(e, "can.timeouts.max_extrapolation_us",
               num(c.max_extrapolation_us) + " µs exceeds can.timeouts.driver_reply_us (" + num(c.driver_reply_us) +
                   " µs), past which a joint's state is lost anyway");
    }
    const YAML::Node stream = r.required(timeouts, "can.timeouts", "host_stream_ms");
    c.host_stream_ms = r.positive(stream, "can.timeouts.host_stream_ms", "ms");
    if (c.host_stream_ms < host_period_ms)
      r.fail(stream, "can.timeouts.host_stream_ms",
             num(c.host_stream_ms) + " ms is shorter than one host period (" + num(host_period_ms) +
                 " ms at can.host.rate_hz " + num(c.host.rate_hz) + ")");

    const YAML::Node telemetry = r.required(root, "can", "telemetry_hz");
    c.telemetry_hz = r.positive(telemetry, "can.telemetry_hz", "Hz");
    if (c.telemetry_hz > max_rate)
      r.fail(telemetry, "can.telemetry_hz",
             num(c.telemetry_hz) + " Hz exceeds the gateway's tick rate, " + num(max_rate) + " Hz");
    c.telemetry_line = r.line(telemetry);

    // safe: the values of the protocols in use.
    const YAML::Node safe = r.required(root, "can", "safe");
    r.check_keys(safe, "can.safe", {"kd_safe", "damping_fraction"});
    std::optional<std::size_t> any_mit, any_moteus;
    for (std::size_t i = 0; i < c.motors.size(); ++i) {
      auto& slot = c.motors[i].protocol == CanProtocol::Mit ? any_mit : any_moteus;
      if (!slot) slot = i;
    }
    if (safe["kd_safe"] && !any_mit) r.fail(safe["kd_safe"], "can.safe.kd_safe", "no motor speaks MIT mode");
    if (safe["damping_fraction"] && !any_moteus)
      r.fail(safe["damping_fraction"], "can.safe.damping_fraction", "no motor speaks moteus");
    if (const YAML::Node kd = safe["kd_safe"]) {
      c.kd_safe = r.positive(kd, "can.safe.kd_safe", "N m s/rad");
      for (std::size_t i = 0; i < c.motors.size(); ++i) {
        const CanMotor& m = c.motors[i];
        // The gateway sends kd_safe / gear_ratio^2 to the driver.
        if (m.protocol == CanProtocol::Mit && *c.kd_safe / (m.gear_ratio * m.gear_ratio) > m.ranges.kd_max)
          r.fail(kd, "can.safe.kd_safe",
                 num(*c.kd_safe) + " N m s/rad exceeds " + motor_key(i) + "'s kd range 0.." + num(m.ranges.kd_max) +
                     (m.gear_ratio != 1 ? " (times gear_ratio^2 " + num(m.gear_ratio * m.gear_ratio) + ")" : ""));
      }
    } else if (any_mit) {
      r.fail(safe, "can.safe.kd_safe",
             "required key is missing (the MIT motors' damping in the safe state, N m s/rad)");
    }
    if (const YAML::Node f = safe["damping_fraction"]) {
      c.damping_fraction = r.number(f, "can.safe.damping_fraction");
      if (!(*c.damping_fraction > 0 && *c.damping_fraction <= 1))
        r.fail(f, "can.safe.damping_fraction", "expected a kd_scale in (0, 1], got " + num(*c.damping_fraction));
    } else if (any_moteus) {
      r.fail(safe, "can.safe.damping_fraction",
             "required key is missing (the moteus drives' kd_scale in the safe state, (0, 1])");
    }

    // The gateway sets each moteus servo's watchdog to four reply timeouts,
    // an int16 register of milliseconds (HYCOL_GW_MOTEUS_FORMAT): ±32.767 s.
    if (any_moteus && c.driver_reply_us * 4 > 32767000.0)
      r.fail(reply, "can.timeouts.driver_reply_us",
             num(c.driver_reply_us) + " µs: with moteus motors at most 8191750 µs (the servos' watchdog, four reply "
             "timeouts, is an int16 of ms)");

    if (const YAML::Node source = root["moteus_source"]) {
      if (!any_moteus) r.fail(source, "can.moteus_source", "no motor speaks moteus");
      c.moteus_source = static_cast<int>(r.integer(source, "can.moteus_source", 0x7F));
    }

    const YAML::Node rearm = r.required(root, "can", "rearm_ticks");
    c.rearm_ticks = static_cast<int>(r.integer(rearm, "can.rearm_ticks", 100000000));
    if (c.rearm_ticks == 0) r.fail(rearm, "can.rearm_ticks", "must be positive");
  } catch (const YAML::Exception& e) {
    throw InputError(c.file + ":" + std::to_string(e.mark.line + 1) + ": can: " + e.msg);
  }
  return c;
}

}  // namespace

void check_can_joints(const CanConfig& can, const Model& model) {
  std::set<std::string> covered;
  for (std::size_t i = 0; i < can.motors.size(); ++i) {
    const CanMotor& m = can.motors[i];
    const int j = model.joint_index(m.joint);
    if (j < 0 || !model.joints[static_cast<std::size_t>(j)].actuated())
      throw InputError(can.file + ":" + std::to_string(m.line) + ": " + motor_key(i) + ".joint: '" + m.joint +
                       "' is not an actuated joint");
    covered.insert(m.joint);
  }
  std::vector<std::string> missing;
  for (int q = 0; q < model.nq(); ++q)
    if (!covered.count(model.actuated_joint(q).name)) missing.push_back(model.actuated_joint(q).name);
  if (!missing.empty())
    throw InputError(can.file + ":" + std::to_string(can.motors_line) + ": can.motors: no motor for actuated joint" +
                     (missing.size() > 1 ? "s " : " ") + join(missing));
}

// ---------------------------------------------------------------- plan

namespace {

// The moteus command of the gateway, as the firmware codec builds it with the
// gateway's format (HYCOL_GW_MOTEUS_FORMAT) and the query.
hycol_can_frame moteus_command_frame() {
  const hycol_moteus_address address{0, 1, 0};
  const hycol_moteus_position_command command{0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  const hycol_moteus_position_format format = HYCOL_GW_MOTEUS_FORMAT;
  hycol_can_frame f{};
  if (hycol_moteus_encode_position(&address, &command, &format, true, &f) != HYCOL_CAN_OK)
    throw std::logic_error("moteus position command does not encode");
  return f;
}

// Bytes before the NOP padding (the command ends with the query, never a NOP).
int unpadded(const hycol_can_frame& f) {
  int n = f.len;
  while (n > 0 && f.data[n - 1] == 0x50u) --n;
  return n;
}

}  // namespace

CanPlan plan_can_buses(const CanConfig& can) {
  CanPlan plan;
  const hycol_can_frame moteus = moteus_command_frame();
  const int moteus_payload = unpadded(moteus);
  for (int i = 0; i < moteus_payload; ++i) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02x", moteus.data[i]);
    plan.moteus_command_hex += hex;
  }
  const bool moteus_extended = (moteus.flags & HYCOL_CAN_EXTENDED) != 0;
  const Reader r(can.file);

  for (std::size_t i = 0; i < can.motors.size(); ++i) {
    const CanMotor& m = can.motors[i];
    CanMotorPlan p;
    p.motor = i;
    p.bus = static_cast<std::size_t>(can.find_bus(m.bus) - can.buses.data());
    const CanBus& bus = can.buses[p.bus];
    if (m.protocol == CanProtocol::Mit) {
      // Classic frames, 11-bit ids, whatever the bus (an FD controller sends them at the nominal rate).
      const hycol_mit_ranges ranges{static_cast<float>(m.ranges.p_min),
                                    static_cast<float>(m.ranges.p_max),
                                    static_cast<float>(m.ranges.v_min),
                                    static_cast<float>(m.ranges.v_max),
                                    static_cast<float>(m.ranges.kp_max),
                                    static_cast<float>(m.ranges.kd_max),
                                    static_cast<float>(m.ranges.t_min),
                                    static_cast<float>(m.ranges.t_max),
                                    m.ranges.reply_bytes == 8 ? HYCOL_MIT_REPLY_8 : HYCOL_MIT_REPLY_6};
      const hycol_mit_command zero{0, 0, 0, 0, 0};
      hycol_can_frame f{};
      if (hycol_mit_encode_command(&ranges, static_cast<std::uint8_t>(m.id), &zero, &f) != HYCOL_CAN_OK)
        r.fail_at(m.line, motor_key(i) + ".ranges", "the firmware's MIT codec refuses these ranges");
      p.command = can_frame("MIT command", bus, false, (f.flags & HYCOL_CAN_EXTENDED) != 0, f.len);
      p.reply = can_frame("MIT reply", bus, false, false, m.ranges.reply_bytes);
    } else {
      p.command = can_frame("moteus command + query", bus, true, moteus_extended, moteus_payload);
      // The servo answers to source 0 with id servo << 8: 11 bits would do for
      // ids up to 7, but the protocol leaves the choice open: budget 29 bits.
      p.reply = can_frame("moteus query reply", bus, true, true, kMoteusReplyBytes);
    }
    p.exchange_s = p.command.seconds + p.reply.seconds;
    p.exchange_stuffed_s = p.command.seconds_stuffed + p.reply.seconds_stuffed;
    plan.motors.push_back(p);
  }

  for (std::size_t b = 0; b < can.buses.size(); ++b) {
    const CanBus& bus = can.buses[b];
    CanBusPlan bp;
    bp.bus = b;
    bp.host = bus.name == can.host.bus;
    const double budget = bus.load_budget;
    if (bp.host) {
      CanHostPlan& h = plan.host;
      const std::size_t joints = can.motors.size();
      const int frames = host_frames(joints);
      h.command_frames = h.state_frames = frames;
      h.joints_per_frame = HYCOL_HOST_JOINTS_PER_FRAME;
      // Every host link frame is a 64-byte FD frame (hycol/loop/host_link.h).
      const auto extended = [](std::uint32_t id) { return id > kMaxStandardId; };
      h.command = can_frame("host command", bus, true, extended(can.host.command_id), HYCOL_CAN_MAX_LEN);
      h.state = can_frame("host state", bus, true, extended(can.host.state_id), HYCOL_CAN_MAX_LEN);
      h.telemetry = can_frame("telemetry", bus, true, extended(can.host.telemetry_id), HYCOL_CAN_MAX_LEN);
      h.state_period_us = static_cast<std::uint32_t>(std::lround(1e6 / can.host.rate_hz));
      h.telemetry_period_us = static_cast<std::uint32_t>(std::lround(1e6 / can.telemetry_hz));
      h.cycle_stuffed_s = frames * (h.command.seconds_stuffed + h.state.seconds_stuffed);
      const double telemetry_load = can.telemetry_hz * h.telemetry.seconds_stuffed;
      h.max_rate_hz = (budget - telemetry_load) / h.cycle_stuffed_s;
      const double need = can.host.rate_hz * h.cycle_stuffed_s + telemetry_load;
      if (need > budget) {
        const std::string fits = "does not fit bus " + bus.name + "'s " + percent(budget) +
                                 " load budget (the host link and telemetry need " + percent(need) + ")";
        if (h.max_rate_hz > 0)
          r.fail_at(can.host.rate_line, "can.host.rate_hz",
                    num(can.host.rate_hz) + " Hz " + fits + "; " + fitting_rate(h.max_rate_hz) + " would fit");
        const double telemetry_fit = (budget - can.host.rate_hz * h.cycle_stuffed_s) / h.telemetry.seconds_stuffed;
        r.fail_at(can.telemetry_line, "can.telemetry_hz",
                  num(can.telemetry_hz) + " Hz " + fits + "; " +
                      (telemetry_fit > 0 ? fitting_rate(telemetry_fit) + " would fit"
                                         : "telemetry alone fills it: at most " +
                                               fitting_rate(budget / h.telemetry.seconds_stuffed)));
      }
      bp.round_stuffed_s = h.cycle_stuffed_s;
      bp.equal_rate_full_hz = 1.0 / h.cycle_stuffed_s;
      bp.equal_rate_budget_hz = budget / h.cycle_stuffed_s;
      bp.load = need;
      bp.load_unstuffed =
          can.host.rate_hz * frames * (h.command.seconds + h.state.seconds) + can.telemetry_hz * h.telemetry.seconds;
      bp.frames_per_second = can.host.rate_hz * 2 * frames + can.telemetry_hz;
      plan.buses.push_back(bp);
      continue;
    }
    double requested_load = 0, free_time = 0;
    for (std::size_t i = 0; i < plan.motors.size(); ++i) {
      if (plan.motors[i].bus != b) continue;
      bp.motors.push_back(i);
      const CanMotor& m = can.motors[i];
      bp.round_stuffed_s += plan.motors[i].exchange_stuffed_s;
      if (m.rate_hz)
        requested_load += *m.rate_hz * plan.motors[i].exchange_stuffed_s;
      else
        free_time += plan.motors[i].exchange_stuffed_s;
    }
    bp.equal_rate_full_hz = 1.0 / bp.round_stuffed_s;
    bp.equal_rate_budget_hz = budget / bp.round_stuffed_s;
    if (requested_load > budget || (free_time > 0 && requested_load >= budget)) {
      // The level R at which capping every requested rate above R to R (and
      // running the motors without rate_hz at R) fills the budget exactly.
      std::vector<std::size_t> requested;
      for (std::size_t i : bp.motors)
        if (can.motors[i].rate_hz) requested.push_back(i);
      std::sort(requested.begin(), requested.end(),
                [&](std::size_t a, std::size_t c) { return *can.motors[a].rate_hz < *can.motors[c].rate_hz; });
      double below = 0, open = bp.round_stuffed_s, level = 0;
      for (std::size_t i : requested) {
        level = (budget - below) / open;
        if (level <= *can.motors[i].rate_hz) break;
        below += *can.motors[i].rate_hz * plan.motors[i].exchange_stuffed_s;
        open -= plan.motors[i].exchange_stuffed_s;
      }
      for (std::size_t i : bp.motors) {
        const CanMotor& m = can.motors[i];
        if (!m.rate_hz || *m.rate_hz <= level) continue;
        const std::string need = free_time > 0 ? "the requested rates alone need " + percent(requested_load) +
                                                     ", leaving nothing for the motors without rate_hz"
                                               : "the requested rates need " + percent(requested_load);
        r.fail_at(m.rate_line, motor_key(i) + ".rate_hz",
                  num(*m.rate_hz) + " Hz does not fit bus " + bus.name + "'s " + percent(budget) + " load budget (" +
                      need + "); " + fitting_rate(level) + " would fit");
      }
      throw std::logic_error("busplan: no requested rate above the fitting level");
    }
    const double free_rate = free_time > 0 ? (budget - requested_load) / free_time : 0;
    for (std::size_t i : bp.motors) {
      CanMotorPlan& p = plan.motors[i];
      p.requested = can.motors[i].rate_hz.has_value();
      p.rate_hz = p.requested ? *can.motors[i].rate_hz : free_rate;
      // The gateway sends on ticks, each command period_us after the last:
      // round up to whole ticks, so that the load stays within the budget.
      const double ticks = std::ceil(1e6 / p.rate_hz / kGatewayTickUs * (1 - 1e-12));
      p.period_us = static_cast<std::uint32_t>(std::clamp(ticks, 1.0, 1e5)) * kGatewayTickUs;  // 10 s at most
      p.scheduled_rate_hz = 1e6 / p.period_us;
      bp.load += p.rate_hz * p.exchange_stuffed_s;
      bp.load_unstuffed += p.rate_hz * p.exchange_s;
      bp.frames_per_second += 2 * p.rate_hz;
    }
    // A joint state ages up to a period, plus the wait for the gateway's
    // command slot (the others due before it), the wait for the bus (at
    // worst a round of the others' exchanges, its own included) and a tick:
    // a shorter freshness timeout would trip between two replies.
    const std::uint32_t wait_us = static_cast<std::uint32_t>(can.motors.size() - 1) * kGatewayTickUs;
    for (std::size_t i : bp.motors) {
      const CanMotorPlan& p = plan.motors[i];
      const double age_us = p.period_us + wait_us + bp.round_stuffed_s * 1e6 + kGatewayTickUs;
      if (can.driver_reply_us < age_us)
        r.fail_at(can.driver_reply_line, "can.timeouts.driver_reply_us",
                  num(can.driver_reply_us) + " µs is shorter than " + motor_key(i) +
                      "'s state can age between two replies (" + "period " + std::to_string(p.period_us) +
                      " µs + wait for the command slot " + std::to_string(wait_us) + " µs + round of bus " +
                      bus.name + " " + num(bp.round_stuffed_s * 1e6) + " µs + tick " +
                      std::to_string(kGatewayTickUs) + " µs = " + num(age_us) + " µs)");
    }
    plan.buses.push_back(bp);
  }
  // One motor command per tick across the buses (gateway.c's send_motor);
  // the firmware refuses a configuration beyond it (hycol_gw_config_check).
  plan.command_wait_us = static_cast<std::uint32_t>(can.motors.size() - 1) * kGatewayTickUs;
  for (const CanMotorPlan& p : plan.motors) plan.commands_per_tick += double(kGatewayTickUs) / p.period_us;
  if (plan.commands_per_tick > kGatewayCommandShare + 1e-9)
    r.fail_at(can.motors_line, "can.motors",
              "the motors' rates need " + num(plan.commands_per_tick * 1e6 / kGatewayTickUs) +
                  " commands per second in all; the gateway sends one motor command per " +
                  std::to_string(kGatewayTickUs) + " µs tick, at most " +
                  num(kGatewayCommandShare * 1e6 / kGatewayTickUs) +
                  " per second with a slot in twenty left for late ticks: lower the buses' load_budget or set rate_hz");
  return plan;
}

}  // namespace hycol
