#include "hycol/kinematics.hpp"

#include <cassert>

namespace hycol {

Data::Data(const Model& model)
    : link_placement(model.links.size(), Eigen::Isometry3d::Identity()),
      joint_axis(model.joints.size(), Eigen::Vector3d::Zero()),
      joint_position(model.joints.size(), Eigen::Vector3d::Zero()) {}

void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  assert(q.size() == model.nq());
  data.link_placement[0].setIdentity();
  // Joints are stored parents first, so one pass suffices.
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    const auto parent = static_cast<std::size_t>(joint.parent_link);
    const auto child = static_cast<std::size_t>(joint.child_link);
    const Eigen::Isometry3d frame = data.link_placement[parent] * joint.origin;
    data.joint_position[j] = frame.translation();
    data.joint_axis[j] = frame.linear() * joint.axis;
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        motion.linear() = Eigen::AngleAxisd(q[joint.q_index], joint.axis).toRotationMatrix();
        data.link_placement[child] = frame * motion;
        break;
      }
      case JointType::Prismatic: {
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        motion.translation() = q[joint.q_index] * joint.axis;
        data.link_placement[child] = frame * motion;
        break;
      }
      case JointType::Fixed: data.link_placement[child] = frame; break;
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
