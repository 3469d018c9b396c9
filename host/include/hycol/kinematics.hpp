// Forward kinematics and frame Jacobians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "hycol/model.hpp"

namespace hycol {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Scratch state for one Model: what depends on the configuration.
struct Data {
  explicit Data(const Model& model);
  std::vector<Eigen::Isometry3d> link_placement;  // link frame -> world, per link
  std::vector<Eigen::Vector3d> joint_axis;        // joint axis in world, per joint
  std::vector<Eigen::Vector3d> joint_position;    // joint frame origin in world, per joint
};

// Placements of every link for the joint vector q (actuated order). The root
// link is the world frame: a floating base is ignored.
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// 6 x nq Jacobian of link `link`'s frame after forward_kinematics: rows 0..2
// are the velocity of the frame origin, rows 3..5 the angular velocity, both
// expressed in the world frame.
void frame_jacobian(const Model& model, const Data& data, int link, Eigen::Ref<Matrix6Xd> jacobian);

// Same for a point fixed to `link`, given in world coordinates.
void point_jacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& point_world,
                    Eigen::Ref<Matrix6Xd> jacobian);

}  // namespace hycol
