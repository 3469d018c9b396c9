// hycol-motorsim: the motor drivers and the robot they move, on SocketCAN
// (#8, docs/softboard.md). The drives (driver.hpp) answer the gateway's
// commands on its motor buses; the robot's rigid-body dynamics are MuJoCo's,
// base fixed, stepped every tick of simulated time. The simulator owns the
// clock: each tick it releases the soft-board (a line with the time in µs on
// --clock-out, then waits for its --ack line), then serves the frames the
// soft-board sent, then steps the physics. Several --clock-out/--ack-in
// pairs are released in the order given (the pilot, then the soft-board).
//
// Between the soft-board and the drives is the wire (wire.hpp): each motor
// bus carries one frame at a time for its bit time, lowest identifier
// first, so a command reaches its drive, and the reply the soft-board, at
// the end of their bit times; what the bus cannot carry within a tick waits.
// With --bridge, the host bus is a wire too, between two vcan interfaces:
// the controller's (the pilot's) and the gateway's; each frame sent on one
// reaches the other at the end of its bit time.
//
//   hycol-motorsim --model NAME --urdf FILE --bus BUS=IFACE... (--clock-out FD --ack-in FD)...
//                  [--ticks N] [--csv FILE] [--mute JOINT@T_US] [--package-path NAME=DIR]
//                  [--contacts on|off] [--no-contact BODY]... [--reply-latency-us US] [--plan FILE]
//                  [--bridge host=CONTROLLER_IFACE,GATEWAY_IFACE]
//
// --mute: from T on, that joint's drive still acts on the commands it gets
// but its replies are lost (the gateway's reply timeout is what is tested).
// --no-contact BODY: that body's geoms collide with nothing in MuJoCo (its
// convex hulls are not faithful: Solo-12's base overlaps its upper legs at
// rest), the other contacts stay (leg against leg).
// --reply-latency-us: a drive's reply is ready that long after its command
// has arrived (default 0). --plan: `hycol busplan --json` of the robot: the
// report at exit sets each bus's load and each motor's rate beside the plan's.
//
// Exit 0 after N ticks, 2 for bad arguments or input (one line naming it),
// 1 when the soft-board stops acknowledging.
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <cinttypes>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "driver.hpp"
#include "wire.hpp"

extern "C" {
#include "linux_vcan/socketcan.h"
#include "softboard_models.h"
}

namespace {

using hycol::motorsim::Side;
using hycol::motorsim::SimulatedBus;
using hycol::motorsim::SimulatedDriver;
using hycol::motorsim::WireDelivery;

int fail(const std::string& why) {
  std::fprintf(stderr, "hycol-motorsim: %s\n", why.c_str());
  return 2;
}

const char* mode_name(SimulatedDriver::Mode m) {
  switch (m) {
    case SimulatedDriver::Mode::Off: return "off";
    case SimulatedDriver::Mode::Active: return "active";
    case SimulatedDriver::Mode::Stopped: return "stopped";
    case SimulatedDriver::Mode::TimedOut: return "timed-out";
  }
  return "?";
}

// MuJoCo reads a URDF with its meshes in one folder, named without their
// folders, when the URDF carries <mujoco><compiler meshdir=.../></mujoco>
// (../shared/NOTES.md). A URDF with meshes is rewritten so: its meshes
// (package:// URLs resolved with --package-path NAME=DIR, other paths
// relative to the URDF) linked into a folder of their own, their file names
// reduced to the base names, the compiler element added. Returns the file to
// load (the URDF itself when it has no mesh); throws std::runtime_error.
std::string mujoco_urdf(const std::string& urdf, const std::map<std::string, std::string>& packages,
                        std::string* folder) {
  std::ifstream in(urdf);
  if (!in) throw std::runtime_error(urdf + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::regex mesh(R"re(<mesh\s+filename="([^"]+)")re");
  if (!std::regex_search(text, mesh)) return urdf;
  char templ[] = "/tmp/hycol-motorsim.XXXXXX";
  if (mkdtemp(templ) == nullptr) throw std::runtime_error("cannot create a folder for MuJoCo's meshes");
  *folder = templ;
  const std::filesystem::path base = std::filesystem::path(urdf).parent_path();
  std::map<std::string, std::string> linked;  // base name -> source
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), mesh);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::string url = (*it)[1].str();
    std::string file;
    if (url.rfind("package://", 0) == 0) {
      const std::string rest = url.substr(10);
      const std::string package = rest.substr(0, rest.find('/'));
      const auto p = packages.find(package);
      if (p == packages.end())
        throw std::runtime_error(urdf + ": mesh " + url + ": no --package-path " + package + "=DIR");
      file = p->second + rest.substr(package.size());
    } else {
      file = (base / url).string();
    }
    if (!std::filesystem::exists(file)) throw std::runtime_error(urdf + ": mesh " + url + ": no file " + file);
    const std::string name = std::filesystem::path(file).filename().string();
    const auto seen = linked.find(name);
    if (seen == linked.end()) {
      std::filesystem::create_symlink(std::filesystem::absolute(file), *folder + "/" + name);
      linked[name] = file;
    } else if (std::filesystem::canonical(seen->second) != std::filesystem::canonical(file)) {
      throw std::runtime_error(urdf + ": two meshes named " + name + " (MuJoCo drops their folders)");
    }
    out += text.substr(last, static_cast<std::size_t>(it->position(1)) - last) + name;
    last = static_cast<std::size_t>(it->position(1) + it->length(1));
  }
  out += text.substr(last);
  const std::smatch robot = [&] {
    std::smatch m;
    std::regex_search(out, m, std::regex(R"(<robot[^>]*>)"));
    return m;
  }();
  if (robot.empty()) throw std::runtime_error(urdf + ": no <robot> element");
  const std::size_t at = static_cast<std::size_t>(robot.position(0) + robot.length(0));
  out.insert(at, "\n<mujoco><compiler meshdir=\"" + *folder +
                     "\" balanceinertia=\"true\" discardvisual=\"true\"/></mujoco>\n");
  const std::string path = *folder + "/robot.urdf";
  std::ofstream(path) << out;
  return path;
}

// What `hycol busplan --json` plans: each bus's load and load budget, each
// motor's rate (by bus name and id). Throws std::runtime_error naming the file.
struct BusPlan {
  std::map<std::string, std::pair<double, double>> bus_load;  // name -> (load, budget)
  std::map<std::pair<std::string, unsigned>, double> motor_rate_hz;
};

BusPlan read_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  BusPlan plan;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& b : j.at("buses"))
      plan.bus_load[b.at("name").get<std::string>()] = {b.at("load").get<double>(), b.at("load_budget").get<double>()};
    for (const auto& m : j.at("motors"))
      plan.motor_rate_hz[{m.at("bus").get<std::string>(), m.at("id").get<unsigned>()}] = m.at("rate_hz").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a bus plan (hycol busplan --json): " + e.what());
  }
  return plan;
}

// The URDF's root link (no joint's child): MuJoCo merges it into its world
// body when the base is fixed, so it has no body of its own name.
std::string urdf_root_link(const std::string& urdf) {
  std::ifstream in(urdf);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::string> links;
  std::map<std::string, bool> child;
  const std::regex link(R"re(<link\s+name="([^"]+)")re"), joint_child(R"re(<child\s+link="([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it)
    links.push_back((*it)[1].str());
  for (auto it = std::sregex_iterator(text.begin(), text.end(), joint_child); it != std::sregex_iterator(); ++it)
    child[(*it)[1].str()] = true;
  for (const std::string& l : links)
    if (!child.count(l)) return l;
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_name, urdf, csv_path;
  std::vector<std::string> bus_args;
  std::vector<long> clock_fds, ack_fds;  // released in the order given: the pilot, then the soft-board
  unsigned long long max_ticks = 10000;
  long mute_joint = -1;
  std::map<std::string, std::string> packages;
  bool contacts = true;
  std::vector<std::string> no_contact;
  double reply_latency_us = 0;
  std::string plan_path, bridge_arg;
  unsigned long long mute_at_us = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (v == nullptr) return fail("'" + a + "' needs a value");
    if (a == "--model") model_name = v;
    else if (a == "--urdf") urdf = v;
    else if (a == "--bus") bus_args.push_back(v);
    else if (a == "--clock-out") clock_fds.push_back(std::strtol(v, nullptr, 10));
    else if (a == "--ack-in") ack_fds.push_back(std::strtol(v, nullptr, 10));
    else if (a == "--ticks") max_ticks = std::strtoull(v, nullptr, 10);
    else if (a == "--csv") csv_path = v;
    else if (a == "--package-path") {
      const std::string p = v;
      const std::size_t eq = p.find('=');
      if (eq == std::string::npos) return fail("--package-path: expected NAME=DIR, got '" + p + "'");
      packages[p.substr(0, eq)] = p.substr(eq + 1);
    } else if (a == "--contacts") {
      if (std::string(v) != "on" && std::string(v) != "off") return fail("--contacts: on or off");
      contacts = std::string(v) == "on";
    } else if (a == "--reply-latency-us") {
      char* end = nullptr;
      reply_latency_us = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(reply_latency_us >= 0 && reply_latency_us <= 1e6))
        return fail("--reply-latency-us: a number of µs in [0, 1e6], got '" + std::string(v) + "'");
    } else if (a == "--no-contact") {
      no_contact.push_back(v);
    } else if (a == "--bridge") {
      bridge_arg = v;
    } else if (a == "--plan") {
      plan_path = v;
    } else if (a == "--mute") {  // JOINT@T_US: that joint's drive stops answering at T
      const std::string m = v;
      const std::size_t at = m.find('@');
      if (at == std::string::npos) return fail("--mute: expected JOINT@T_US, got '" + m + "'");
      mute_joint = std::strtol(m.substr(0, at).c_str(), nullptr, 10);
      mute_at_us = std::strtoull(m.substr(at + 1).c_str(), nullptr, 10);
    }
    else return fail("unknown argument '" + a + "'");
    ++i;
  }
  const softboard_model* sm = softboard_find_model(model_name.c_str());
  if (sm == nullptr) return fail("--model: no generated gateway configuration '" + model_name + "'");
  if (urdf.empty() || clock_fds.empty() || clock_fds.size() != ack_fds.size() || max_ticks == 0)
    return fail("--urdf, --clock-out and --ack-in (in pairs) and a positive --ticks are required");
  const hycol_gw_config& config = *sm->config;
  const hycol_model_f32& fw = *sm->model;
  const bool bridged = !bridge_arg.empty();
  std::string controller_iface, gateway_iface;
  if (bridged) {
    const std::string host = config.buses[config.host_bus].name;
    const std::size_t eq = bridge_arg.find('='), comma = bridge_arg.find(',');
    if (eq == std::string::npos || comma == std::string::npos || comma < eq || bridge_arg.substr(0, eq) != host ||
        comma == eq + 1 || comma + 1 == bridge_arg.size())
      return fail("--bridge: expected " + host + "=CONTROLLER_IFACE,GATEWAY_IFACE (the host bus), got '" + bridge_arg +
                  "'");
    controller_iface = bridge_arg.substr(eq + 1, comma - eq - 1);
    gateway_iface = bridge_arg.substr(comma + 1);
  }
  BusPlan plan;
  if (!plan_path.empty()) {
    try {
      plan = read_plan(plan_path);
    } catch (const std::exception& e) {
      return fail(std::string("--plan: ") + e.what());
    }
  }

  // MuJoCo reads the URDF; the root stays fixed (no free joint), as in the
  // paper's experiments.
  std::string mesh_folder, load_path;
  try {
    load_path = mujoco_urdf(urdf, packages, &mesh_folder);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  char error[1000] = "";
  // Owned: every return below frees them (LeakSanitizer checks the error paths too).
  const std::unique_ptr<mjModel, void (*)(mjModel*)> model(mj_loadXML(load_path.c_str(), nullptr, error, sizeof error),
                                                           mj_deleteModel);
  mjModel* m = model.get();
  if (!mesh_folder.empty()) std::filesystem::remove_all(mesh_folder);
  if (m == nullptr) return fail(urdf + ": MuJoCo cannot load it: " + error);
  m->opt.timestep = config.tick_us * 1e-6;
  // Off: MuJoCo collides convex hulls, and Solo-12's base and upper-leg hulls
  // overlap at rest (../shared/NOTES.md): the collision truth is FCL on the
  // meshes along the run instead (hycol validate --trajectory).
  if (!contacts) m->opt.disableflags |= mjDSBL_CONTACT;
  for (const std::string& body : no_contact) {
    int id = mj_name2id(m, mjOBJ_BODY, body.c_str());
    if (id < 0 && body == urdf_root_link(urdf)) id = 0;  // the fixed base: MuJoCo's world body
    if (id < 0) return fail("--no-contact: " + urdf + " has no body '" + body + "'");
    int geoms = 0;
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] == id) {
        m->geom_contype[g] = m->geom_conaffinity[g] = 0;
        ++geoms;
      }
    if (geoms == 0) return fail("--no-contact: body '" + body + "' has no geometry in MuJoCo's model");
  }
  const std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m), mj_deleteData);
  mjData* d = data.get();
  std::vector<int> qpos(config.motor_count), dof(config.motor_count);
  for (std::uint32_t j = 0; j < config.motor_count; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, fw.joint_names[j]);
    if (id < 0) return fail(urdf + ": no joint '" + std::string(fw.joint_names[j]) + "' (the model's joint " +
                            std::to_string(j) + ")");
    qpos[j] = m->jnt_qposadr[id];
    dof[j] = m->jnt_dofadr[id];
  }

  std::vector<socketcan_bus> buses(config.bus_count);
  std::vector<SimulatedBus> wires;
  for (std::uint32_t b = 0; b < config.bus_count; ++b)
    wires.emplace_back(config.buses[b].bitrate, config.buses[b].data_bitrate);
  for (std::uint32_t b = 0; b < config.bus_count; ++b) {
    buses[b].fd = -1;
    if (b == config.host_bus) continue;
    const std::string name = config.buses[b].name;
    std::string iface;
    for (const std::string& arg : bus_args)
      if (arg.rfind(name + "=", 0) == 0) iface = arg.substr(name.size() + 1);
    if (iface.empty()) return fail("--bus: the motor bus '" + name + "' has no interface (give --bus " + name + "=IFACE)");
    if (socketcan_open(&buses[b], iface.c_str()) != 0) return fail("--bus " + name + "=" + iface + ": cannot open it");
  }
  socketcan_bus controller{};  // the host bus's controller side, with --bridge
  controller.fd = -1;
  if (bridged) {
    if (socketcan_open(&controller, controller_iface.c_str()) != 0)
      return fail("--bridge: cannot open the controller's interface '" + controller_iface + "'");
    if (socketcan_open(&buses[config.host_bus], gateway_iface.c_str()) != 0)
      return fail("--bridge: cannot open the gateway's interface '" + gateway_iface + "'");
    const bool fd = config.buses[config.host_bus].fd != 0;
    if (fd && !(controller.fd_frames && buses[config.host_bus].fd_frames))
      return fail("--bridge: the host bus is CAN FD: '" + controller_iface + "' and '" + gateway_iface +
                  "' both need MTU 72 (ip link set IFACE mtu 72)");
  }
  std::vector<SimulatedDriver> drivers;
  for (std::uint32_t k = 0; k < config.motor_count; ++k)
    drivers.emplace_back(config.motors[k], config.moteus_source, config.reply_timeout_us);

  std::vector<FILE*> clock_out, ack_in;
  for (std::size_t k = 0; k < clock_fds.size(); ++k) {
    clock_out.push_back(fdopen(static_cast<int>(clock_fds[k]), "w"));
    ack_in.push_back(fdopen(static_cast<int>(ack_fds[k]), "r"));
    if (clock_out.back() == nullptr || ack_in.back() == nullptr)
      return fail("--clock-out/--ack-in: not open file descriptors");
  }
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && csv == nullptr) return fail(csv_path + ": cannot write");
  if (csv != nullptr) {
    std::fprintf(csv, "t_us");
    for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",q_%s", fw.joint_names[j]);
    for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",tau_%s", fw.joint_names[j]);
    std::fprintf(csv, "\n");
  }

  std::uint64_t now = 0, replies = 0, commands = 0, bridge_lost = 0;
  std::vector<double> tau(config.motor_count, 0.0);
  char line[128];
  for (unsigned long long tick = 0; tick < max_ticks; ++tick, now += config.tick_us) {
    // 1. The soft-board's tick at `now`: it reads the replies of the last
    // tick and sends its commands.
    for (std::size_t k = 0; k < clock_out.size(); ++k) {
      std::fprintf(clock_out[k], "%" PRIu64 "\n", now);
      std::fflush(clock_out[k]);
      if (std::fgets(line, sizeof line, ack_in[k]) == nullptr) {
        std::fprintf(stderr, "hycol-motorsim: clock participant %zu stopped acknowledging at tick %llu\n", k + 1,
                     tick + 1);
        return 1;
      }
    }
    // The drives' torques for this tick's step, from the commands that
    // arrived before `now`.
    for (SimulatedDriver& drv : drivers) {
      const int j = drv.motor().joint;
      tau[j] = drv.joint_torque(now, d->qpos[qpos[j]], d->qvel[dof[j]]);
      d->qfrc_applied[dof[j]] = tau[j];
    }
    // 2. On the wire until the next tick: what the soft-board sent this tick
    // is queued at `now`; each command reaches its drive at the end of its
    // bit time, and the drive's reply, queued then, reaches the soft-board at
    // the end of its own (written to vcan for the soft-board's next tick).
    const double until = static_cast<double>(now + config.tick_us);
    if (bridged) {
      SimulatedBus& wire = wires[config.host_bus];
      socketcan_bus& gateway = buses[config.host_bus];
      hycol_can_frame f;
      while (socketcan_receive(&controller, &f) == 1) wire.queue(f, Side::Peer, static_cast<double>(now));
      while (socketcan_receive(&gateway, &f) == 1) wire.queue(f, Side::Gateway, static_cast<double>(now));
      WireDelivery w;
      while (wire.next(until, &w))
        if (socketcan_send(w.sender == Side::Peer ? &gateway : &controller, &w.frame) != 0) ++bridge_lost;
    }
    for (std::uint32_t b = 0; b < config.bus_count; ++b) {
      if (b == config.host_bus) continue;
      hycol_can_frame f;
      while (socketcan_receive(&buses[b], &f) == 1) wires[b].queue(f, Side::Gateway, static_cast<double>(now));
      WireDelivery w;
      while (wires[b].next(until, &w)) {
        if (w.sender == Side::Peer) {
          if (socketcan_send(&buses[b], &w.frame) == 0) ++replies;
          continue;
        }
        const auto at = static_cast<std::uint64_t>(w.end_us);
        for (SimulatedDriver& drv : drivers) {
          if (drv.motor().bus != b) continue;
          const int j = drv.motor().joint;
          hycol_can_frame reply;
          bool has = false;
          if (drv.receive(w.frame, at, d->qpos[qpos[j]], d->qvel[dof[j]], &reply, &has)) {
            ++commands;
            const bool muted = j == mute_joint && at >= mute_at_us;  // a drive that fell off the bus
            if (has && !muted) wires[b].queue(reply, Side::Peer, w.end_us + reply_latency_us);
          }
        }
      }
    }
    // 3. 100 µs of physics under the drives' torques, as their commands
    // stood at `now`: a command that arrives within the step acts from the
    // next one (at most a tick late, never early).
    mj_step(m, d);
    if (csv != nullptr && tick % 10 == 0) {
      std::fprintf(csv, "%" PRIu64, now);
      for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",%.6f", d->qpos[qpos[j]]);
      for (std::uint32_t j = 0; j < config.motor_count; ++j) std::fprintf(csv, ",%.6f", tau[j]);
      std::fprintf(csv, "\n");
    }
  }
  for (FILE* f : clock_out) std::fclose(f);  // the clock ends: the others stop
  std::size_t in_flight = 0;  // replies still waiting for the bus, or on it, when the run ends
  for (std::uint32_t b = 0; b < config.bus_count; ++b)
    if (b != config.host_bus) in_flight += wires[b].pending(Side::Peer);
  std::printf("motorsim %s: %llu ticks, %" PRIu64 " commands served, %" PRIu64 " replies, %zu on the wire at the end\n",
              sm->name, max_ticks, commands, replies, in_flight);
  // Loads and rates over the run, worst-case stuffing (as the plan counts).
  const double run_s = static_cast<double>(max_ticks) * config.tick_us * 1e-6;
  for (std::uint32_t b = 0; b < config.bus_count; ++b) {
    if (b == config.host_bus && !bridged) continue;
    const char* peer = b == config.host_bus ? "controller" : "drives";
    const SimulatedBus& w = wires[b];
    const auto& g = w.stats(Side::Gateway);
    const auto& p = w.stats(Side::Peer);
    const double load = (g.busy_us + p.busy_us) * 1e-6 / run_s;
    std::printf("bus %s: load %.1f%% (gateway %.1f%%, %s %.1f%%), %" PRIu64 " + %" PRIu64
                " frames, longest wait %.0f us, deepest queue %zu",
                config.buses[b].name, 100 * load, 100 * g.busy_us * 1e-6 / run_s, peer, 100 * p.busy_us * 1e-6 / run_s,
                g.frames, p.frames, w.longest_wait_us(), w.deepest_queue());
    const auto planned = plan.bus_load.find(config.buses[b].name);
    if (planned != plan.bus_load.end())
      std::printf("; plan %.1f%%, budget %.1f%%", 100 * planned->second.first, 100 * planned->second.second);
    if (b == config.host_bus) std::printf("; %" PRIu64 " frames not delivered", bridge_lost);
    std::printf("\n");
  }
  for (std::uint32_t k = 0; k < drivers.size(); ++k) {
    const int j = drivers[k].motor().joint;
    const char* bus = config.buses[drivers[k].motor().bus].name;
    const double rate = drivers[k].commands() / run_s;
    std::printf("motor %u (%s, bus %s id %u): %s, %u commands, %.1f Hz", k, fw.joint_names[j], bus,
                drivers[k].motor().id, mode_name(drivers[k].mode()), drivers[k].commands(), rate);
    const auto planned = plan.motor_rate_hz.find({bus, drivers[k].motor().id});
    if (planned != plan.motor_rate_hz.end())
      std::printf(" (plan %.1f Hz, %.1f%%)", planned->second, 100 * rate / planned->second);
    std::printf(", q %.4f rad, v %.4f rad/s\n", d->qpos[qpos[j]], d->qvel[dof[j]]);
  }
  if (csv != nullptr) std::fclose(csv);
  for (socketcan_bus& b : buses) socketcan_close(&b);
  socketcan_close(&controller);
  return 0;
}
