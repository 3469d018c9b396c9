// hycol-pilot: the robot's high-level controller on the gateway's host link
// (#8, docs/softboard.md). It follows a scenario's joint waypoints (linear
// between them) with the scenario's PD gains, sending the host command
// frames at its rate with the arm request, and logs the gateway's state
// frames. On the simulated clock of hycol-motorsim: one line per tick on
// --clock (time in µs), an ack line on --ack after it.
//
//   hycol-pilot --model NAME --scenario FILE --bus host=IFACE --clock FD --ack FD
//               [--csv FILE]       (per command: t_us, state, faults, q_ref_<joint>, q_<joint> as reported)
//               [--stop-at T_US]   (no command from T on: the host stream is lost)
//               [--telemetry FILE] (the gateway's telemetry decoded, a CSV row per frame)
//
// Scenario (YAML): rate_hz (default 1000), kp (N·m/rad), kd (N·m·s/rad), and
// waypoints: [{t: seconds, q: [rad, actuated order]}...] in time order.
// Exit 0 at the end of the clock, 2 for bad arguments or a bad scenario (one
// line naming the file and field).
#include <yaml-cpp/yaml.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern "C" {
#include "hycol/loop/host_link.h"
#include "linux_vcan/socketcan.h"
#include "softboard_models.h"
}

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "hycol-pilot: %s\n", why.c_str());
  return 2;
}

struct Waypoint {
  double t;
  std::vector<double> q;
};

struct Scenario {
  double rate_hz = 1000, kp = 0, kd = 0;
  std::vector<Waypoint> waypoints;
};

// Throws std::runtime_error "FILE:LINE: FIELD: why".
Scenario load_scenario(const std::string& path, std::size_t joints) {
  const YAML::Node root = YAML::LoadFile(path);
  auto where = [&](const YAML::Node& n, const std::string& field) {
    return path + ":" + std::to_string(n.Mark().line + 1) + ": " + field;
  };
  Scenario s;
  if (root["rate_hz"]) s.rate_hz = root["rate_hz"].as<double>();
  if (!(s.rate_hz > 0 && s.rate_hz <= 10000)) throw std::runtime_error(where(root, "rate_hz") + ": expected (0, 10000]");
  if (!root["kp"] || !root["kd"]) throw std::runtime_error(where(root, "kp, kd") + ": required");
  s.kp = root["kp"].as<double>();
  s.kd = root["kd"].as<double>();
  if (!(s.kp >= 0 && s.kd >= 0)) throw std::runtime_error(where(root, "kp, kd") + ": must not be negative");
  const YAML::Node w = root["waypoints"];
  if (!w || !w.IsSequence() || w.size() == 0) throw std::runtime_error(where(root, "waypoints") + ": a non-empty list");
  for (std::size_t i = 0; i < w.size(); ++i) {
    Waypoint p{w[i]["t"].as<double>(), w[i]["q"].as<std::vector<double>>()};
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (p.q.size() != joints)
      throw std::runtime_error(where(w[i], field + ".q") + ": " + std::to_string(p.q.size()) + " values for " +
                               std::to_string(joints) + " joints");
    if (!s.waypoints.empty() && !(p.t > s.waypoints.back().t))
      throw std::runtime_error(where(w[i], field + ".t") + ": times must increase");
    s.waypoints.push_back(p);
  }
  return s;
}

std::vector<double> reference(const Scenario& s, double t) {
  const auto& w = s.waypoints;
  if (t <= w.front().t) return w.front().q;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (t <= w[i].t) {
      const double a = (t - w[i - 1].t) / (w[i].t - w[i - 1].t);
      std::vector<double> q(w[i].q.size());
      for (std::size_t j = 0; j < q.size(); ++j) q[j] = w[i - 1].q[j] + a * (w[i].q[j] - w[i - 1].q[j]);
      return q;
    }
  return w.back().q;
}

const char* state_name(int s) {
  static const char* const names[] = {"BOOT", "WAIT_DRIVERS", "ARMED", "SAFE"};
  return s >= 0 && s < 4 ? names[s] : "?";
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_name, scenario_path, bus_arg, csv_path, telemetry_path;
  long clock_fd = -1, ack_fd = -1;
  unsigned long long stop_at_us = ~0ull;  // --stop-at: the controller falls silent
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (v == nullptr) return fail("'" + a + "' needs a value");
    if (a == "--model") model_name = v;
    else if (a == "--scenario") scenario_path = v;
    else if (a == "--bus") bus_arg = v;
    else if (a == "--clock") clock_fd = std::strtol(v, nullptr, 10);
    else if (a == "--ack") ack_fd = std::strtol(v, nullptr, 10);
    else if (a == "--csv") csv_path = v;
    else if (a == "--stop-at") stop_at_us = std::strtoull(v, nullptr, 10);
    else if (a == "--telemetry") telemetry_path = v;
    else return fail("unknown argument '" + a + "'");
    ++i;
  }
  const softboard_model* sm = softboard_find_model(model_name.c_str());
  if (sm == nullptr) return fail("--model: no generated gateway configuration '" + model_name + "'");
  const hycol_gw_config& config = *sm->config;
  if (scenario_path.empty() || clock_fd < 0 || ack_fd < 0) return fail("--scenario, --clock and --ack are required");
  if (bus_arg.rfind("host=", 0) != 0) return fail("--bus host=IFACE is required");
  Scenario scenario;
  try {
    scenario = load_scenario(scenario_path, config.motor_count);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  socketcan_bus bus;
  if (socketcan_open(&bus, bus_arg.substr(5).c_str()) != 0) return fail("--bus " + bus_arg + ": cannot open it");
  FILE* clock_in = fdopen(static_cast<int>(clock_fd), "r");
  FILE* ack_out = fdopen(static_cast<int>(ack_fd), "w");
  if (clock_in == nullptr || ack_out == nullptr) return fail("--clock/--ack: not open file descriptors");
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && csv == nullptr) return fail("--csv " + csv_path + ": cannot write");
  if (csv != nullptr) {
    std::fprintf(csv, "t_us,state,faults");
    // Joint j of the host link is the model's q index j (hycol_gw_config_check).
    const char* const* names = sm->model->joint_names;
    for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",q_ref_%s,q_%s", names[j], names[j]);
    std::fprintf(csv, "\n");
  }

  // The gateway's telemetry (docs/gateway.md, "Telemetry"): which pair is
  // closest per class, at what distance, and the fault counters.
  FILE* telemetry = telemetry_path.empty() ? nullptr : std::fopen(telemetry_path.c_str(), "w");
  if (!telemetry_path.empty() && telemetry == nullptr) return fail(telemetry_path + ": cannot write");
  if (telemetry != nullptr) {
    std::fprintf(telemetry, "t_us,state,active_pairs,faults,ticks,deadline_misses,capsule_min_m,capsule_pair,"
                            "joint_space_min_rad,joint_space_pair");
    static const char* const kinds[] = {"tables", "host_timeout", "host_invalid", "reply_timeout", "reply_invalid",
                                        "driver", "model", "send", "receive"};
    for (const char* k : kinds) std::fprintf(telemetry, ",count_%s", k);
    std::fprintf(telemetry, "\n");
  }
  const hycol_model_f32& fw = *sm->model;
  auto u32 = [](const std::uint8_t* p) {
    return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
  };
  auto pair_name = [&](std::uint8_t at) -> std::string {
    return at < fw.capsule_pair_count + fw.joint_space_pair_count ? fw.pair_names[at] : "";
  };
  const std::uint64_t period_us = static_cast<std::uint64_t>(std::llround(1e6 / scenario.rate_hz));
  std::uint64_t next_us = 0, frames_sent = 0, states = 0;
  std::uint8_t sequence = 0;
  int state = -1, last_state = -1;
  std::uint32_t faults = 0;
  std::vector<double> measured(config.motor_count, std::nan(""));
  char line[64];
  while (std::fgets(line, sizeof line, clock_in) != nullptr) {
    const std::uint64_t now = std::strtoull(line, nullptr, 10);
    hycol_can_frame f;
    while (socketcan_receive(&bus, &f) == 1) {
      if (f.id == config.telemetry_id && f.len == 64 && telemetry != nullptr) {
        const std::uint8_t* d = f.data;
        const auto distance = [&](int at) {
          const std::int16_t n = static_cast<std::int16_t>(d[at] | (d[at + 1] << 8));
          return n == -32768 ? std::string("") : std::to_string(n * 1e-4);
        };
        std::fprintf(telemetry, "%" PRIu64 ",%u,%u,0x%03x,%u,%u,%s,%s,%s,%s", now, d[0], d[1], u32(d + 4), u32(d + 8),
                     u32(d + 12), distance(16).c_str(), pair_name(d[18]).c_str(), distance(20).c_str(),
                     pair_name(d[22]).c_str());
        for (int k = 0; k < 9; ++k) std::fprintf(telemetry, ",%u", u32(d + 24 + 4 * k));
        std::fprintf(telemetry, "\n");
        continue;
      }
      hycol_host_state s;
      if (f.id != config.host_state_id || hycol_host_decode_state(&f, &s) != HYCOL_CAN_OK) continue;
      ++states;
      state = s.state;
      faults = s.faults;
      for (std::uint32_t k = 0; k < s.count && s.first + k < config.motor_count; ++k) measured[s.first + k] = s.joint[k].q;
    }
    if (state != last_state) {
      std::fprintf(stderr, "t=%" PRIu64 " us: gateway %s, faults 0x%03x\n", now, state_name(state), faults);
      last_state = state;
    }
    const std::vector<double> q_ref = reference(scenario, static_cast<double>(now) * 1e-6);
    if (now >= next_us && now < stop_at_us) {
      next_us = now + period_us;
      ++sequence;
      for (std::uint8_t first = 0; first < config.motor_count; first = static_cast<std::uint8_t>(first + 6)) {
        hycol_host_command c{};
        c.first = first;
        c.count = static_cast<std::uint8_t>(std::min<std::uint32_t>(6u, config.motor_count - first));
        c.sequence = sequence;
        c.flags = HYCOL_HOST_ARM;
        for (std::uint32_t k = 0; k < c.count; ++k)
          c.joint[k] = {static_cast<float>(q_ref[first + k]), 0.0f, static_cast<float>(scenario.kp),
                        static_cast<float>(scenario.kd), 0.0f};
        if (hycol_host_encode_command(&c, config.host_command_id, &f) == HYCOL_CAN_OK && socketcan_send(&bus, &f) == 0)
          ++frames_sent;
      }
      if (csv != nullptr) {
        std::fprintf(csv, "%" PRIu64 ",%d,%u", now, state, faults);
        for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",%.5f,%.5f", q_ref[j], measured[j]);
        std::fprintf(csv, "\n");
      }
    }
    std::fprintf(ack_out, "%" PRIu64 "\n", now);
    std::fflush(ack_out);
  }
  std::printf("pilot %s: %" PRIu64 " command frames sent, %" PRIu64 " state frames, gateway %s, faults 0x%03x\n",
              sm->name, frames_sent, states, state_name(state), faults);
  if (csv != nullptr) std::fclose(csv);
  if (telemetry != nullptr) std::fclose(telemetry);
  socketcan_close(&bus);
  return 0;
}
