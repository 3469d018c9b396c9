#include "hycol/kinematics.hpp"

#include <cassert>
#include <cmath>

#include "hycol/det_math.hpp"

namespace hycol {

Data::Data(const Model& model)
    : link_placement(model.links.size(), Eigen::Isometry3d::Identity()),
      joint_axis(model.joints.size(), Eigen::Vector3d::Zero()),
      joint_position(model.joints.size(), Eigen::Vector3d::Zero()) {}

namespace {

// Rotation by angle q about a unit axis; the axis-aligned cases (nearly every
// robot joint) skip the general Rodrigues formula.
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double q) {
  double s = 0, c = 0;
  det::sincos(q, &s, &c);
  Eigen::Matrix3d r;
  if (axis.x() == 1.0) {
    r << 1, 0, 0, 0, c, -s, 0, s, c;
  } else if (axis.y() == 1.0) {
    r << c, 0, s, 0, 1, 0, -s, 0, c;
  } else if (axis.z() == 1.0) {
    r << c, -s, 0, s, c, 0, 0, 0, 1;
  } else {
    const double v = 1 - c, x = axis.x(), y = axis.y(), z = axis.z();
    r << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
        y * x * v + z * s, c + y * y * v, y * z * v - x * s,   //
        z * x * v - y * s, z * y * v + x * s, c + z * z * v;
  }
  return r;
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assert(q.size() == model.nq());
  data.link_placement[0].setIdentity();
  // Joints are stored parents first, so one pass suffices.
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    const Eigen::Isometry3d& parent = data.link_placement[static_cast<std::size_t>(joint.parent_link)];
    Eigen::Isometry3d& child = data.link_placement[static_cast<std::size_t>(joint.child_link)];
    const Eigen::Vector3d position = parent.translation() + parent.linear() * joint.origin.translation();
    const Eigen::Matrix3d frame = parent.linear() * joint.origin.linear();
    data.joint_position[j] = position;
    data.joint_axis[j] = frame * joint.axis;
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Continuous:
        child.linear() = frame * axis_rotation(joint.axis, q[joint.q_index]);
        child.translation() = position;
        break;
      case JointType::Prismatic:
        child.linear() = frame;
        child.translation() = position + q[joint.q_index] * data.joint_axis[j];
        break;
      case JointType::Fixed:
        child.linear() = frame;
        child.translation() = position;
        break;
    }
  }
}

void point_jacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& point_world,
                    Eigen::Ref<Matrix6Xd> jacobian) {
  assert(jacobian.cols() == model.nq());
  jacobian.setZero();
  const auto& moves = model.moves[static_cast<std::size_t>(link)];
  for (int q = 0; q < model.nq(); ++q) {
    if (!moves[static_cast<std::size_t>(q)]) continue;
    const auto j = static_cast<std::size_t>(model.actuated[static_cast<std::size_t>(q)]);
    const Eigen::Vector3d& axis = data.joint_axis[j];
    if (model.joints[j].type == JointType::Prismatic) {
      jacobian.col(q).head<3>() = axis;
    } else {
      jacobian.col(q).head<3>() = axis.cross(point_world - data.joint_position[j]);
      jacobian.col(q).tail<3>() = axis;
    }
  }
}

void frame_jacobian(const Model& model, const Data& data, int link, Eigen::Ref<Matrix6Xd> jacobian) {
  point_jacobian(model, data, link, data.link_placement[static_cast<std::size_t>(link)].translation(), jacobian);
}

}  // namespace hycol
