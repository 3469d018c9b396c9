#include "hycol/capsule_jacobian.hpp"

#include <cassert>

namespace hycol {

Capsule<double> place(const Capsule<double>& in_body, const Eigen::Isometry3d& body_placement) {
  return {body_placement * in_body.a, body_placement * in_body.b, in_body.radius};
}

namespace {

// Adds sign * n^T J_p for the point p fixed to `link`. With the frame Jacobian,
// J_p = J_lin - [p - o]x J_ang (paper eq. 3); column by column that is the
// velocity of p due to joint q: z_q x (p - c_q) for a revolute joint with axis
// z_q through c_q, z_q for a prismatic one. Working per column avoids building
// the 6 x n frame Jacobian (and its allocation) for a single row.
void add_normal_velocity(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n, double sign, Eigen::Ref<Eigen::RowVectorXd> row) {
  const std::vector<bool>& moves = model.moves[static_cast<std::size_t>(link)];
  for (int q = 0; q < model.nq(); ++q) {
    if (!moves[static_cast<std::size_t>(q)]) continue;
    const auto j = static_cast<std::size_t>(model.actuated[static_cast<std::size_t>(q)]);
    const Eigen::Vector3d& z = data.joint_axis[j];
    const double v = model.joints[j].type == JointType::Prismatic ? n.dot(z)
                                                                  : z.dot((p - data.joint_position[j]).cross(n));
    row[q] += sign * v;
  }
}

}  // namespace

void capsule_distance_jacobian(const Model& model, const Data& data, int link1, int link2,
                               const CapsuleDistance<double>& cd, Eigen::Ref<Eigen::RowVectorXd> row) {
  assert(row.size() == model.nq());
  row.setZero();
  add_normal_velocity(model, data, link2, cd.p2, cd.normal, 1.0, row);
  add_normal_velocity(model, data, link1, cd.p1, cd.normal, -1.0, row);
}

}  // namespace hycol
