// Solo-12 forward kinematics against placements worked out by hand from the
// URDF (solo12.urdf): each leg is HAA about x at (±0.1946, ±0.0875, 0), HFE
// about y at (0, ±0.014, 0), KFE about y at (0, ±0.03745, -0.16), and a fixed
// foot at (0, ±0.008, -0.16); + for the left legs, no rpy anywhere.
#include <gtest/gtest.h>

#include <cmath>

#include "hycol/kinematics.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

using hycol::Data;
using hycol::Robot;

struct LegGeometry {
  const char* prefix;
  double x, side;  // HAA x position, +1 left / -1 right
};
const LegGeometry kLegs[4] = {{"FL", 0.1946, 1}, {"FR", 0.1946, -1}, {"HL", -0.1946, 1}, {"HR", -0.1946, -1}};

struct Expected {
  double p[3];
  double r[3][3];
};

// Rx(a) * Ry(t), element by element.
void rot_xy(double a, double t, double r[3][3]) {
  const double ca = std::cos(a), sa = std::sin(a), ct = std::cos(t), st = std::sin(t);
  const double m[3][3] = {{ct, 0, st}, {sa * st, ca, -sa * ct}, {-ca * st, sa, ca * ct}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m[i][j];
}

// p + Rx(a) Ry(t) (0, y, z), written out.
void advance(double p[3], double a, double t, double y, double z) {
  const double ca = std::cos(a), sa = std::sin(a);
  const double vx = std::sin(t) * z, vy = y, vz = std::cos(t) * z;  // Ry(t) (0, y, z)
  p[0] += vx;
  p[1] += ca * vy - sa * vz;
  p[2] += sa * vy + ca * vz;
}

// Hand-derived placements of the four links of one leg for (haa, hfe, kfe).
void leg_by_hand(const LegGeometry& g, double a, double b, double c, Expected out[4]) {
  double p[3] = {g.x, g.side * 0.0875, 0};
  for (int i = 0; i < 3; ++i) out[0].p[i] = p[i];
  rot_xy(a, 0, out[0].r);  // shoulder
  advance(p, a, 0, g.side * 0.014, 0);
  for (int i = 0; i < 3; ++i) out[1].p[i] = p[i];
  rot_xy(a, b, out[1].r);  // upper leg
  advance(p, a, b, g.side * 0.03745, -0.16);
  for (int i = 0; i < 3; ++i) out[2].p[i] = p[i];
  rot_xy(a, b + c, out[2].r);  // lower leg (knee)
  advance(p, a, b + c, g.side * 0.008, -0.16);
  for (int i = 0; i < 3; ++i) out[3].p[i] = p[i];
  rot_xy(a, b + c, out[3].r);  // foot
}

void expect_placement(const Robot& robot, const Data& data, const std::string& link, const Expected& e) {
  const int l = robot.model.link_index(link);
  ASSERT_GE(l, 0) << link;
  const Eigen::Isometry3d& x = data.link_placement[static_cast<std::size_t>(l)];
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x.translation()[i], e.p[i], 1e-12) << link << " translation " << i;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(x.linear()(i, j), e.r[i][j], 1e-12) << link << " R" << i << j;
}

class Solo12Fk : public ::testing::Test {
 protected:
  void SetUp() override {
    HYCOL_REQUIRE_SHARED();
    robot_ = std::make_unique<Robot>(hycol::load_robot(hycol::test::solo12_config()));
  }
  std::unique_ptr<Robot> robot_;
};

TEST_F(Solo12Fk, ActuatedOrderIsTheUrdfLegOrder) {
  const char* const names[12] = {"FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE",
                                 "HL_HAA", "HL_HFE", "HL_KFE", "HR_HAA", "HR_HFE", "HR_KFE"};
  ASSERT_EQ(robot_->model.nq(), 12);
  for (int q = 0; q < 12; ++q) EXPECT_EQ(robot_->model.actuated_joint(q).name, names[q]);
  for (int q = 0; q < 12; ++q) {
    EXPECT_DOUBLE_EQ(robot_->model.sampling_range[static_cast<std::size_t>(q)].lower, -M_PI);
    EXPECT_DOUBLE_EQ(robot_->model.sampling_range[static_cast<std::size_t>(q)].upper, M_PI);
    EXPECT_DOUBLE_EQ(robot_->model.actuated_joint(q).limits.upper, 10.0);
  }
}

TEST_F(Solo12Fk, ZeroConfigurationLiterals) {
  Data data(robot_->model);
  hycol::forward_kinematics(robot_->model, data, Eigen::VectorXd::Zero(12));
  auto translation = [&](const char* link) {
    return data.link_placement[static_cast<std::size_t>(robot_->model.link_index(link))].translation();
  };
  // Sums of the URDF offsets, done on paper.
  EXPECT_TRUE(translation("FL_FOOT").isApprox(Eigen::Vector3d(0.1946, 0.14695, -0.32), 1e-12));
  EXPECT_TRUE(translation("FL_LOWER_LEG").isApprox(Eigen::Vector3d(0.1946, 0.13895, -0.16), 1e-12));
  EXPECT_TRUE(translation("FL_UPPER_LEG").isApprox(Eigen::Vector3d(0.1946, 0.1015, 0), 1e-12));
  EXPECT_TRUE(translation("HR_FOOT").isApprox(Eigen::Vector3d(-0.1946, -0.14695, -0.32), 1e-12));
  EXPECT_TRUE(translation("HL_SHOULDER").isApprox(Eigen::Vector3d(-0.1946, 0.0875, 0), 1e-12));
}

TEST_F(Solo12Fk, ZeroAndNonTrivialConfigurationsMatchHandDerivation) {
  const double configs[2][12] = {
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {0.3, -0.7, 1.4, -0.2, 0.9, -1.6, 0.5, 1.1, -2.0, -0.4, -1.2, 2.2}};
  const char* const suffix[4] = {"_SHOULDER", "_UPPER_LEG", "_LOWER_LEG", "_FOOT"};
  for (const auto& config : configs) {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(config, 12);
    Data data(robot_->model);
    hycol::forward_kinematics(robot_->model, data, q);
    for (int leg = 0; leg < 4; ++leg) {
      Expected e[4];
      leg_by_hand(kLegs[leg], q[3 * leg], q[3 * leg + 1], q[3 * leg + 2], e);
      for (int k = 0; k < 4; ++k) expect_placement(*robot_, data, std::string(kLegs[leg].prefix) + suffix[k], e[k]);
    }
    // The base never moves.
    EXPECT_TRUE(data.link_placement[0].isApprox(Eigen::Isometry3d::Identity()));
  }
}

TEST_F(Solo12Fk, FootJacobianColumnsMatchHandDerivationAtZero) {
  // At q = 0 the FL foot is at (0.1946, 0.14695, -0.32): HAA (x axis through
  // (·, 0.0875, 0)) moves it by x × (0, 0.05945, -0.32) = (0, 0.32, 0.05945);
  // HFE (y axis through z = 0) by y × (·, ·, -0.32) = (-0.32, 0, 0); KFE by (-0.16, 0, 0).
  Data data(robot_->model);
  hycol::forward_kinematics(robot_->model, data, Eigen::VectorXd::Zero(12));
  hycol::Matrix6Xd j(6, 12);
  hycol::frame_jacobian(robot_->model, data, robot_->model.link_index("FL_FOOT"), j);
  EXPECT_TRUE(j.col(0).isApprox((Eigen::Matrix<double, 6, 1>() << 0, 0.32, 0.05945, 1, 0, 0).finished(), 1e-12));
  EXPECT_TRUE(j.col(1).isApprox((Eigen::Matrix<double, 6, 1>() << -0.32, 0, 0, 0, 1, 0).finished(), 1e-12));
  EXPECT_TRUE(j.col(2).isApprox((Eigen::Matrix<double, 6, 1>() << -0.16, 0, 0, 0, 1, 0).finished(), 1e-12));
  EXPECT_TRUE(j.rightCols(9).isZero(0));
}

}  // namespace
