// The constant kinematic and geometric model of a robot.
//
// As in Pinocchio, the model holds what never changes with the configuration;
// everything that does lives in hycol::Data (kinematics.hpp). One Model can be
// shared read-only by any number of threads, each with its own Data.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "hycol/geometry.hpp"

namespace hycol {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

const char* joint_type_name(JointType type);

struct Interval {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // joint frame in parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the joint frame
  int q_index = -1;                                          // -1 for fixed joints
  Interval limits;                                           // position limits (±inf if none)
  double velocity_limit = std::numeric_limits<double>::infinity();
  double effort_limit = std::numeric_limits<double>::infinity();
  bool actuated() const { return q_index >= 0; }
};

struct Link {
  std::string name;
  int parent_joint = -1;            // -1 for the root link
  std::vector<int> collision;       // indices into Model::collision
};

struct Model {
  std::string name;                 // robot name from the URDF
  std::vector<Link> links;          // root first, every parent before its children
  std::vector<Joint> joints;        // parent joints before child joints
  std::vector<int> actuated;        // q index -> joint index (the actuated order)
  std::vector<Interval> sampling_range;  // per q index
  std::vector<CollisionElement> collision;
  // moves[link][q] is true when q index q moves link `link` relative to the root.
  std::vector<std::vector<bool>> moves;

  int nq() const { return static_cast<int>(actuated.size()); }
  // -1 when absent.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  const Joint& actuated_joint(int q) const { return joints[static_cast<std::size_t>(actuated[static_cast<std::size_t>(q)])]; }
};

// Actuated joints (q indices, ascending) on the tree path between two links:
// the only joints that move one relative to the other.
std::vector<int> joints_between(const Model& model, int link_a, int link_b);

}  // namespace hycol
