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
  // A loose body's cover (CapsuleFit::covers) is taken only where it cuts the
  // free range its capsule pairs lose by more than this share of the one
  // capsule's loss; among covers within that share of the best, the smallest.
  double cover_gain_share = 0.05;
  // The firmware's capacities (HYCOL_MAX_CAPSULES, HYCOL_MAX_CAPSULE_PAIRS):
  // covers that would exceed them are not taken.
  std::size_t max_capsules = 16, max_capsule_pairs = 48;
};

// One way of modelling a pair: alternative `cover_a` of body A's fit and
// `cover_b` of B's (fit_alternative: 0 is the one capsule).
struct CoverAlternative {
  std::size_t cover_a = 0, cover_b = 0;
  std::size_t capsules_a = 1, capsules_b = 1;
  std::uint64_t false_positives = 0;
  std::uint64_t false_negatives = 0;          // meshes collide, these capsules do not (must be 0)
  double false_positive_rate = 0;             // over the samples where the meshes are free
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
  // Every combination of the two bodies' alternatives (one entry when neither
  // is loose); the capsule_* figures above are those of the chosen one.
  std::vector<CoverAlternative> alternatives;
  std::size_t chosen = 0;                     // index into alternatives
  std::string reason;
};

// The triage's choice for a body: alternative `cover` of its fit (0: one capsule).
struct BodyCover {
  std::size_t cover = 0;
  std::size_t capsules = 1;
  // Per alternative of the body: free-range samples its capsule pairs lose,
  // summed over those pairs (the other bodies as one capsule each).
  std::vector<std::uint64_t> false_positives;
};

struct DisabledPair {
  std::string name;
  std::string reason;                   // "SRDF: Adjacent", "robot config: ignore_pairs"
};

struct TriageResult {
  TriageOptions options;
  std::vector<PairReport> pairs;        // name order
  std::vector<DisabledPair> disabled;   // name order
  std::vector<BodyCover> covers;        // per body of RobotCapsules::bodies
};

using TriageProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

TriageResult triage(const Robot& robot, const RobotCapsules& capsules, const TriageOptions& options,
                    const TriageProgress& progress = {});

// "A|B" with the two names in byte order.
std::string pair_name(const std::string& a, const std::string& b);

}  // namespace hycol
