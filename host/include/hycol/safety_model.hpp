// The robot's hybrid collision model as the firmware needs it (#5), in double
// precision: kinematic frames, capsules, capsule pairs, joint-space networks
// and pairs, safety gains and torque limits. `hycol generate` turns it into C
// tables (c_table_writer.hpp); the host reference of the firmware and the
// tests read the same description.
//
// Built from the robot config, pairs.json beside it (classes, joints and
// capsules of `hycol pairs`) and the trained networks of the joint-space pairs
// (MODELS/<PAIR with '|' replaced by '+'>.json, the <tag>.json of `hycol
// train`). See docs/generate.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hycol/capsule.hpp"
#include "hycol/robot_config.hpp"

namespace hycol {

// A moving frame: the child link frame of one actuated joint (links merged
// over fixed joints). R = R_parent (a + sin q b + (1 - cos q) c),
// p = p_parent + R_parent origin, as in firmware/include/hycol/model.h.
struct SafetyFrame {
  std::string link;                  // the joint's child link (a body's root link)
  std::string joint;                 // the actuated joint
  int parent = -1;                   // frame index (< own index), -1: the root body
  int q = -1;                        // q index of the joint
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();    // joint frame origin in the parent frame, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // joint frame rotation in the parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();     // unit, in the joint frame
  Eigen::Matrix3d a, b, c;           // rotation, rotation K, rotation K², K = [axis]x
};

struct SafetyCapsule {
  std::string body;                  // the body's root link
  int frame = -1;                    // frame index, -1: the root body
  Capsule<double> capsule;           // in the body frame, m
};

struct SafetyCapsulePair {
  std::string name;                  // "A|B" as in pairs.json; capsule_a is A's
  int capsule_a = -1, capsule_b = -1;
};

struct SafetyNetwork {
  std::string pair;                  // the pair it was trained for
  std::string file;                  // the model file
  std::vector<int> layers;           // sizes, input (2 n) and output (1) included
  Eigen::VectorXd parameters;        // hycol::Mlp's flat order
};

struct SafetyJointSpacePair {
  std::string name;                  // "A|B"
  int network = -1;                  // index into networks
  std::vector<int> joints;           // q indices of the network's inputs
  std::vector<int> signs;            // ±1: the network sees signs[i] * q[joints[i]]
  double offset = 0;                 // d_off, rad (the source's, for a mirror)
  std::string offset_kind;           // "certified" or "empirical" (the config's joint_space.PAIR.offset, else safety's)
  std::string mirror_of;             // "" or the source pair
  std::string mirror_check;          // a mirror's own `hycol mirror` file in the models folder, or ""
};

// A pair the triage gave to capsules that the config names under
// joint_space: the generator takes whichever model loses less of the free
// range (capsules: pairs.json's figure on the triage's samples; network: its
// model file's, on its held-out test set, at the pair's offset).
struct SafetyModelChoice {
  std::string pair;                  // "A|B"
  std::string network_pair;          // the trained pair (itself, or its mirror source)
  std::string offset_kind;           // of the network's figure
  double capsule_lost_pct = 0, network_lost_pct = 0;
  bool joint_space = false;          // taken: the network
};

struct SafetyInput {
  std::string name;                  // relative to the config (a package file: its package:// URL)
  std::string path;                  // on this machine
  // When not empty, hashed instead of the file's bytes: for a model file, the
  // parts the tables are made of (pair, joints, network, offsets), so that
  // retraining to the same weights gives the same hash (its timings differ).
  std::string content;
};

struct SafetyModelDescription {
  std::string name;                  // robot name, a C identifier
  std::string generator_version;     // "hycol 0.1.0"
  std::string config_path, pairs_path, urdf_path;  // as given / resolved, for messages
  std::vector<std::string> joint_names;            // actuated order
  std::vector<SafetyFrame> frames;                 // parents before children
  std::vector<SafetyCapsule> capsules;
  std::vector<SafetyCapsulePair> capsule_pairs;    // pairs.json order
  std::vector<SafetyNetwork> networks;
  std::vector<SafetyJointSpacePair> joint_space_pairs;  // pairs.json order
  RobotConfig::SafetyGains capsule_gains, joint_space_gains;
  std::string offset_kind;                         // "certified" or "empirical": safety.joint_space.offset
  std::vector<SafetyModelChoice> model_choices;    // pairs.json order
  std::vector<double> torque_limit;                // per joint, N·m
  std::vector<std::string> torque_limit_source;    // per joint: "safety.torque_limit...", "URDF effort"
  std::vector<SafetyInput> inputs;                 // what content_hash covers, in hash order
  std::string content_hash;                        // 16 hex digits
  // The robot config's `can:` section and its bus plan, when it has one: the
  // gateway's configuration (hycol_<name>_gateway), under the same hash.
  std::optional<CanConfig> can;
  CanPlan can_plan;

  // Capsule pairs, then joint-space pairs.
  std::vector<std::string> pair_names() const;
};

// The folder of the model files: `models_dir` when not empty, else the
// config's `models` key, else "models", both relative to the config.
std::string safety_models_dir(const Robot& robot, const std::string& models_dir = "");

// Throws InputError (one line naming the file and field) for a bare URDF, a
// robot name that is not a C identifier, a missing or stale pairs.json, a
// missing or unusable model file, a prismatic joint in the model, a missing
// torque limit, or a count beyond the firmware's capacities (model.h).
// `pairs_path`: the triage's pairs file (default: pairs.json beside the config).
SafetyModelDescription describe_safety_model(const Robot& robot, const std::string& models_dir = "",
                                             const std::string& pairs_path = "");

// FNV-1a 64 of the generator version and every input (name, size, bytes), as hex.
std::string safety_content_hash(const std::string& generator_version, const std::vector<SafetyInput>& inputs);

}  // namespace hycol
