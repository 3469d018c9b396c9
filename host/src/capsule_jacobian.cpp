#include "hycol/capsule_jacobian.hpp"

#include <cassert>

namespace hycol {

Capsule<double> place(const Capsule<double>& in_body, const Eigen::Isometry3d& body_placement) {
  return {body_placement * in_body.a, body_placement * in_body.b, in_body.radius};
}

namespace {

// n^T J_p for the point p fixed to `link`: J_p = J_lin - [p - o]x J_ang, so
// column i is n.(v_i - (p - o) x w_i) = n.v_i - (n x (p - o)).w_i.
void add_normal_velocity(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n, double sign, Eigen::Ref<Eigen::RowVectorXd> row) {
  Matrix6Xd jacobian(6, model.nq());
  frame_jacobian(model, data, link, jacobian);
  const Eigen::Vector3d o = data.link_placement[static_cast<std::size_t>(link)].translation();
  const Eigen::Vector3d m = n.cross(p - o);
  row += sign * (n.transpose() * jacobian.topRows<3>() - m.transpose() * jacobian.bottomRows<3>());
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
