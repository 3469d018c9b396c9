// Capsules attached to bodies: placement in the world and the distance Jacobian.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hycol/capsule.hpp"
#include "hycol/capsule_distance.hpp"
#include "hycol/kinematics.hpp"

namespace hycol {

// The capsule given in a body frame, placed by that frame's placement.
Capsule<double> place(const Capsule<double>& in_body, const Eigen::Isometry3d& body_placement);

// J_d = n^T (J_p2 - J_p1) for capsule 1 fixed to link1 and capsule 2 fixed to
// link2, from `cd` computed on the placed capsules after forward_kinematics.
// J_p = J_lin - [p - o]x J_ang with the link's frame Jacobian (origin o).
void capsule_distance_jacobian(const Model& model, const Data& data, int link1, int link2,
                               const CapsuleDistance<double>& cd, Eigen::Ref<Eigen::RowVectorXd> row);

}  // namespace hycol
