// The host reference of the firmware model (firmware/include/hycol/model.h)
// in double precision, computed independently of the generated tables: FK
// and Jacobians from hycol::Model (kinematics.hpp), capsule distances from
// capsule_distance.hpp, networks from hycol::Mlp, then the same safety torque
//   f_i = -ke (d_i - d0) - kv J_i v  for d_i < d0,  tau = sat(sum J_i^T f_i).
// The equivalence tests and the golden vectors compare the firmware with it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hycol/kinematics.hpp"
#include "hycol/mlp.hpp"
#include "hycol/safety_model.hpp"

namespace hycol {

struct SafetyEvaluation {
  std::vector<double> distance;                 // per pair (capsule pairs first), m or rad
  Eigen::MatrixXd jacobian;                     // pairs x nq, every pair
  std::vector<Eigen::Vector3d> witness_a, witness_b;  // capsule pairs, world
  Eigen::VectorXd tau;                          // saturated, N·m
  std::vector<int> active;                      // pairs with d < d0, ascending
  std::uint32_t saturated = 0;                  // bit j: tau_j was saturated
};

class SafetyReference {
 public:
  // `model` must outlive the reference (it is the robot's hycol::Model).
  SafetyReference(const Model& model, const SafetyModelDescription& description);

  int pair_count() const { return static_cast<int>(distance_pairs_); }
  // v may be empty (no damping). Not thread-safe: one reference per thread.
  SafetyEvaluation evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& v = Eigen::VectorXd());

 private:
  struct CapsulePair {
    int link_a, link_b;
    Capsule<double> a, b;  // in the body frames
  };
  struct JointSpacePair {
    int network;
    std::vector<int> joints, signs;
    double offset;
  };
  const Model& model_;
  Data data_;
  std::vector<CapsulePair> capsule_pairs_;
  std::vector<Mlp> networks_;
  std::vector<JointSpacePair> joint_space_pairs_;
  RobotConfig::SafetyGains capsule_gains_, joint_space_gains_;
  std::vector<double> torque_limit_;
  std::size_t distance_pairs_ = 0;
};

}  // namespace hycol
