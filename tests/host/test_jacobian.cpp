// Frame Jacobians against central finite differences of forward kinematics.
//
// Linear rows: (p(q + h e_i) - p(q - h e_i)) / 2h. Angular rows: the rotation
// vector of R(q + h e_i) R(q - h e_i)^T, divided by 2h (world frame, like J).
// With h = 1e-6 the truncation error is ~h^2 and the rounding ~1e-16/h, both far
// below the 1e-6 bound.
#include <gtest/gtest.h>

#include <random>

#include "hycol/kinematics.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

using hycol::Data;
using hycol::Model;

// Largest |J - J_fd| over every link frame, for `count` random configurations
// drawn uniformly in the sampling ranges.
double max_jacobian_error(const Model& model, int count, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  const double h = 1e-6;
  Data data(model), plus(model), minus(model);
  double worst = 0;
  for (int n = 0; n < count; ++n) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      const auto& r = model.sampling_range[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(r.lower, r.upper)(rng);
    }
    hycol::forward_kinematics(model, data, q);
    std::vector<hycol::Matrix6Xd> jacobians(model.links.size(), hycol::Matrix6Xd(6, model.nq()));
    for (std::size_t l = 0; l < model.links.size(); ++l) hycol::frame_jacobian(model, data, static_cast<int>(l), jacobians[l]);
    for (int i = 0; i < model.nq(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      hycol::forward_kinematics(model, plus, qp);
      hycol::forward_kinematics(model, minus, qm);
      for (std::size_t l = 0; l < model.links.size(); ++l) {
        const Eigen::Isometry3d& xp = plus.link_placement[l];
        const Eigen::Isometry3d& xm = minus.link_placement[l];
        const Eigen::Vector3d v = (xp.translation() - xm.translation()) / (2 * h);
        const Eigen::AngleAxisd w(xp.linear() * xm.linear().transpose());
        const Eigen::Vector3d omega = w.axis() * w.angle() / (2 * h);
        worst = std::max(worst, (jacobians[l].col(i).head<3>() - v).cwiseAbs().maxCoeff());
        worst = std::max(worst, (jacobians[l].col(i).tail<3>() - omega).cwiseAbs().maxCoeff());
      }
    }
  }
  return worst;
}

TEST(Jacobian, Solo12MatchesFiniteDifferencesOn1000Configurations) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const double err = max_jacobian_error(robot.model, 1000, 1);
  RecordProperty("max_error", hycol::test::sci(err));
  EXPECT_LE(err, 1e-6);
}

TEST(Jacobian, BundledRobotMatchesFiniteDifferencesOn1000Configurations) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  ASSERT_EQ(robot.model.nq(), 12);
  const double err = max_jacobian_error(robot.model, 1000, 2);
  EXPECT_LE(err, 1e-6);
}

// Every joint type, non-trivial rpy origins and oblique axes in one chain.
TEST(Jacobian, MixedJointTypesWithRpyOrigins) {
  const std::string dir = hycol::test::temp_dir("mixed");
  hycol::test::write_file(dir + "/mixed.urdf", R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="root"/>
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
  <joint name="j1" type="revolute"><parent link="root"/><child link="a"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.4 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0.2 0" rpy="1.0 0 -0.7"/><axis xyz="1 1 0"/>
    <limit lower="-0.3" upper="0.4" effort="1" velocity="1"/></joint>
  <joint name="j3" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="0.05 0 -0.1" rpy="0 1.2 0"/></joint>
  <joint name="j4" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.25" rpy="-0.2 0.1 2.0"/><axis xyz="0.2 -1 0.5"/></joint>
  <joint name="j5" type="revolute"><parent link="a"/><child link="e"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  const hycol::Robot robot = hycol::load_robot(dir + "/mixed.urdf");
  ASSERT_EQ(robot.model.nq(), 4);
  EXPECT_LE(max_jacobian_error(robot.model, 1000, 3), 1e-6);
  // The branch e does not depend on j2 or j4.
  Data data(robot.model);
  hycol::forward_kinematics(robot.model, data, Eigen::VectorXd::Constant(4, 0.3));
  hycol::Matrix6Xd jac(6, 4);
  hycol::frame_jacobian(robot.model, data, robot.model.link_index("e"), jac);
  EXPECT_TRUE(jac.col(1).isZero(0));
  EXPECT_TRUE(jac.col(2).isZero(0));
  EXPECT_FALSE(jac.col(3).isZero(0));
}

}  // namespace
