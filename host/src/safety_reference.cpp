#include "hycol/safety_reference.hpp"

#include <cmath>

#include "hycol/capsule_distance.hpp"
#include "hycol/capsule_jacobian.hpp"
#include "hycol/error.hpp"

namespace hycol {

SafetyReference::SafetyReference(const Model& model, const SafetyModelDescription& d)
    : model_(model), data_(model), capsule_gains_(d.capsule_gains), joint_space_gains_(d.joint_space_gains),
      torque_limit_(d.torque_limit) {
  for (const SafetyCapsulePair& pair : d.capsule_pairs) {
    const SafetyCapsule& a = d.capsules.at(static_cast<std::size_t>(pair.capsule_a));
    const SafetyCapsule& b = d.capsules.at(static_cast<std::size_t>(pair.capsule_b));
    const int link_a = model.link_index(a.body), link_b = model.link_index(b.body);
    if (link_a < 0 || link_b < 0) throw InputError("safety reference: pair " + pair.name + " names an unknown body");
    capsule_pairs_.push_back({link_a, link_b, a.capsule, b.capsule});
  }
  for (const SafetyNetwork& n : d.networks) networks_.emplace_back(n.layers, n.parameters);
  for (const SafetyJointSpacePair& p : d.joint_space_pairs)
    joint_space_pairs_.push_back({p.network, p.joints, p.signs, p.offset});
  distance_pairs_ = capsule_pairs_.size() + joint_space_pairs_.size();
}

SafetyEvaluation SafetyReference::evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const int nq = model_.nq();
  SafetyEvaluation out;
  out.distance.resize(distance_pairs_);
  out.jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(distance_pairs_), nq);
  forward_kinematics(model_, data_, q);
  Eigen::RowVectorXd row(nq);
  for (std::size_t i = 0; i < capsule_pairs_.size(); ++i) {
    const CapsulePair& p = capsule_pairs_[i];
    const auto la = static_cast<std::size_t>(p.link_a), lb = static_cast<std::size_t>(p.link_b);
    const CapsuleDistance<double> cd =
        capsule_distance(place(p.a, data_.link_placement[la]), place(p.b, data_.link_placement[lb]));
    out.distance[i] = cd.distance;
    out.witness_a.push_back(cd.p1);
    out.witness_b.push_back(cd.p2);
    capsule_distance_jacobian(model_, data_, p.link_a, p.link_b, cd, row);
    out.jacobian.row(static_cast<Eigen::Index>(i)) = row;
  }
  for (std::size_t i = 0; i < joint_space_pairs_.size(); ++i) {
    const JointSpacePair& p = joint_space_pairs_[i];
    double input[4], gradient[4];
    for (std::size_t k = 0; k < p.joints.size(); ++k) input[k] = p.signs[k] * q[p.joints[k]];
    const double value = networks_[static_cast<std::size_t>(p.network)].evaluate(input, gradient);
    const auto at = static_cast<Eigen::Index>(capsule_pairs_.size() + i);
    out.distance[static_cast<std::size_t>(at)] = value - p.offset;
    for (std::size_t k = 0; k < p.joints.size(); ++k) out.jacobian(at, p.joints[k]) += p.signs[k] * gradient[k];
  }
  out.tau = Eigen::VectorXd::Zero(nq);
  for (std::size_t i = 0; i < distance_pairs_; ++i) {
    const RobotConfig::SafetyGains& g = i < capsule_pairs_.size() ? capsule_gains_ : joint_space_gains_;
    if (!(out.distance[i] < g.d0)) continue;
    out.active.push_back(static_cast<int>(i));
    const Eigen::RowVectorXd j = out.jacobian.row(static_cast<Eigen::Index>(i));
    const double rate = v.size() == nq ? j.dot(v) : 0.0;
    const double force = -g.ke * (out.distance[i] - g.d0) - g.kv * rate;
    out.tau += j.transpose() * force;
  }
  for (int j = 0; j < nq; ++j) {
    const double limit = torque_limit_[static_cast<std::size_t>(j)];
    if (std::fabs(out.tau[j]) > limit) {
      out.tau[j] = std::copysign(limit, out.tau[j]);
      out.saturated |= 1u << j;
    }
  }
  return out;
}

}  // namespace hycol
