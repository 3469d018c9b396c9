// The per-robot configuration file, host/robots/<name>/robot.yaml.
//
// Schema (docs/robot-config.md): every key is checked; an unknown key or a
// value of the wrong type is an InputError naming the file, line and key.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hycol/can_config.hpp"
#include "hycol/capsule.hpp"
#include "hycol/model.hpp"
#include "hycol/resource_resolver.hpp"

namespace hycol {

struct RobotConfig {
  std::string path;   // the YAML file itself
  std::string name;
  std::string urdf;   // path relative to the config, absolute, or package:// URL
  std::string srdf;   // optional, same forms
  // package name -> folder (relative to the config file's folder); in file order.
  std::vector<std::pair<std::string, std::string>> package_paths;
  std::vector<std::string> joint_order;  // empty: URDF order
  int joint_order_line = 0;
  std::optional<Interval> default_sampling_range;
  std::map<std::string, Interval> sampling_range;  // per joint name
  std::map<std::string, int> sampling_range_line;
  std::vector<std::pair<std::string, std::string>> ignore_pairs;
  std::vector<int> ignore_pairs_line;
  // Body name (root link) -> capsule in that link's frame.
  struct PinnedCapsule {
    Capsule<double> capsule;
    int line = 0;
  };
  // `capsules`: used instead of fitting. `reference_capsules`: only compared
  // with the fitted ones in reports (e.g. Solo-12's published capsules).
  std::map<std::string, PinnedCapsule> capsules;
  std::map<std::string, PinnedCapsule> reference_capsules;
  enum class Offset { Certified, Empirical };
  // `joint_space`: PAIR: {[mirror_of: PAIR, signs: [±1, ...]], [offset:
  // certified|empirical]}. With mirror_of, the pair's model is the other's
  // with q_R(this) = signs ⊙ q_R(other), joint by joint. A pair named here
  // that the triage gave to capsules is a candidate for its trained network:
  // `hycol generate` takes whichever loses less of the free range. `offset`
  // overrides safety.joint_space.offset for a trained (not mirrored) pair and
  // its mirrors (a certificate that does not converge leaves the empirical
  // one; the reports say which pairs use it).
  struct JointSpaceEntry {
    std::string source;                 // mirror_of; empty: not a mirror
    std::vector<double> signs;
    std::optional<Offset> offset;
    int line = 0;
    bool is_mirror() const { return !source.empty(); }
  };
  std::map<std::string, JointSpaceEntry> joint_space;
  // `models`: folder of the trained joint-space networks (`hycol generate`),
  // relative to this file. Empty: not given (default "models").
  std::string models;
  int models_line = 0;
  // `safety`: the firmware's safety gains and torque limits (`hycol generate`).
  struct SafetyGains {
    double d0 = 0, ke = 0, kv = 0;
  };
  struct Safety {
    SafetyGains capsule{0.02, 100.0, 1.0};      // m, N/m, N·s/m
    SafetyGains joint_space{0.2, 2.0, 0.05};    // rad, N·m/rad, N·m·s/rad
    Offset offset = Offset::Certified;          // which offset of the model files
    std::optional<double> torque_limit_default; // N·m; absent: the URDF effort limits
    std::map<std::string, double> torque_limit; // per joint name, N·m
    std::map<std::string, int> torque_limit_line;
    int line = 0;                               // of `safety` (0: absent)
  };
  Safety safety;
  // `can:` (docs/can.md): the gateway's buses and motor drivers, inline or in
  // the file it names (relative to this file). Absent: no CAN section.
  std::optional<CanConfig> can;
};

RobotConfig load_robot_config(const std::string& path);

// A number of the config: a decimal, or a multiple of pi written as "pi",
// "-pi", "2*pi", "pi/2", "-3*pi/4"; nullopt for anything else or a
// non-finite value.
std::optional<double> parse_config_number(const std::string& text);

// A robot ready for the tools: its config (synthesised for a bare URDF) and model.
struct Robot {
  RobotConfig config;
  std::string urdf_path;  // resolved
  std::string srdf_path;  // resolved, "" if none
  Model model;
  std::vector<std::pair<int, int>> ignored_pairs;  // link indices, a < b
};

struct LoadOptions {
  // "NAME=DIR" mappings from the command line; they take precedence over the
  // config's package_paths, which take precedence over ROS_PACKAGE_PATH.
  std::vector<std::string> package_paths;
  bool use_ros_package_path = true;
};

// `path` is a robot config (.yaml/.yml) or a URDF file (anything else).
Robot load_robot(const std::string& path, const LoadOptions& options = {});

}  // namespace hycol
