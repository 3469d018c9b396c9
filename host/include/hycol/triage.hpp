// Pair triage: which body pairs get capsules, which need the joint-space model,
// which can be dropped, and which are always in contact.
//
// N configurations uniform in the sampling ranges (seeded; split in fixed
// chunks with their own generators, so results do not depend on the thread
// count), FCL on the collision geometry of every body pair not disabled by the
// SRDF or the robot config, and the capsules on the same configurations.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hycol/capsule_fit.hpp"
#include "hycol/robot_config.hpp"

namespace hycol {

enum class PairClass { Never, Always, Capsule, JointSpace };
const char* pair_class_name(PairClass c);

struct TriageOptions {
  std::uint64_t samples = 100000;
  std::uint64_t seed = 1;
  unsigned threads = 0;                 // 0: every core
  // Exact mean mesh distance on the first `distance_samples` configurations
  // (for the pairs it can matter to); exact minimum wherever a
  // never-colliding pair comes within never_margin.
  std::uint64_t distance_samples = 2000;
  double never_margin = 0.005;          // m: no collision and never closer than this -> never
  double always_rate = 0.99;            // collision rate at or above this -> always
  double close_mean_distance = 0.01;    // m: mean mesh distance below this -> "close in every configuration"
  std::size_t max_joint_space_joints = 4;
  double capsule_cost_share = 0.05;     // capsules losing more of the free range than this -> joint_space
  // Skip the mesh test where the (containing) capsules are apart. Off, every
  // sample whose bounding boxes meet is tested on the meshes, which makes the
  // capsule false-negative count an independent check of conservativeness.
  bool trust_capsule_bounds = true;
};

struct PairReport {
  std::string name;                     // "LINK_A|LINK_B", byte order
  int body_a = -1, body_b = -1;         // indices into RobotCapsules::bodies, name order
  PairClass cls = PairClass::Capsule;
  std::vector<int> joints;              // actuated joints (q indices) between the two bodies, ascending
  std::uint64_t samples = 0;
  std::uint64_t collisions = 0;         // mesh (FCL) collisions
  double collision_rate = 0;
  std::uint64_t distance_samples = 0;
  // Over the distance samples (0 where colliding). The exact mean is computed
  // only where the lower bound (capsule / bounding-box distance) cannot rule
  // out "close": -1 elsewhere.
  double mean_distance = -1;
  double mean_distance_lower_bound = 0;
  double min_distance = 0;              // 0 if the pair ever collides; else a lower bound over all samples
  std::uint64_t capsule_collisions = 0;
  std::uint64_t capsule_false_positives = 0;  // capsules collide, meshes do not
  std::uint64_t capsule_false_negatives = 0;  // meshes collide, capsules do not (must be 0)
  double capsule_false_positive_rate = 0;     // over the samples where the meshes are free
  std::string reason;
};

struct DisabledPair {
  std::string name;
  std::string reason;                   // "SRDF: Adjacent", "robot config: ignore_pairs"
};

struct TriageResult {
  TriageOptions options;
  std::vector<PairReport> pairs;        // name order
  std::vector<DisabledPair> disabled;   // name order
};

using TriageProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

TriageResult triage(const Robot& robot, const RobotCapsules& capsules, const TriageOptions& options,
                    const TriageProgress& progress = {});

// "A|B" with the two names in byte order.
std::string pair_name(const std::string& a, const std::string& b);

}  // namespace hycol
