// URDF reading: joint kinds, floating base, actuated order, defaults.
#include <gtest/gtest.h>

#include <cmath>

#include "hycol/kinematics.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

std::string urdf_file(const std::string& joints_and_links) {
  const std::string path = hycol::test::temp_dir("urdf") + "/robot.urdf";
  hycol::test::write_file(path, "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n" + joints_and_links + "</robot>\n");
  return path;
}

const char* const kLimit = R"(<limit lower="-1" upper="2" effort="3" velocity="4"/>)";

TEST(UrdfLoader, FloatingBaseIsIgnored) {
  const std::string path = urdf_file(std::string(R"(
  <link name="world"/><link name="base"/><link name="leg"/>
  <joint name="float" type="floating"><parent link="world"/><child link="base"/>
    <origin xyz="1 2 3" rpy="0.1 0.2 0.3"/></joint>
  <joint name="hip" type="revolute"><parent link="base"/><child link="leg"/>
    <origin xyz="0 0.1 0"/><axis xyz="0 1 0"/>)") + kLimit + "</joint>\n");
  const hycol::Robot robot = hycol::load_robot(path);
  ASSERT_EQ(robot.model.nq(), 1);
  EXPECT_EQ(robot.model.actuated_joint(0).name, "hip");
  hycol::Data data(robot.model);
  hycol::forward_kinematics(robot.model, data, Eigen::VectorXd::Zero(1));
  // The base coincides with the root: self-collision does not depend on where the robot is.
  EXPECT_TRUE(data.link_placement[static_cast<std::size_t>(robot.model.link_index("base"))].isApprox(
      Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(data.link_placement[static_cast<std::size_t>(robot.model.link_index("leg"))].translation().isApprox(
      Eigen::Vector3d(0, 0.1, 0)));
}

TEST(UrdfLoader, PlanarJointIsAnInputError) {
  const std::string path = urdf_file(R"(
  <link name="a"/><link name="b"/>
  <joint name="slide" type="planar"><parent link="a"/><child link="b"/></joint>
)");
  const std::string what = hycol::test::input_error([&] { hycol::load_robot(path); });
  EXPECT_NE(what.find(path + ":5: joint 'slide': planar joints are not supported"), std::string::npos) << what;
}

TEST(UrdfLoader, ActuatedOrderIsDocumentOrderAndLimitsAreKept) {
  // Document order z, a, m differs from both alphabetical and tree order.
  const std::string path = urdf_file(std::string(R"(
  <link name="root"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <joint name="z" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>)") + kLimit + R"(</joint>
  <joint name="a" type="continuous"><parent link="root"/><child link="l1"/><axis xyz="0 0 2"/></joint>
  <joint name="fixed" type="fixed"><parent link="root"/><child link="l3"/></joint>
  <joint name="m" type="prismatic"><parent link="l2"/><child link="l4"/><axis xyz="0 1 0"/>)" + kLimit + "</joint>\n");
  const hycol::Robot robot = hycol::load_robot(path);
  const hycol::Model& m = robot.model;
  ASSERT_EQ(m.nq(), 3);
  EXPECT_EQ(m.actuated_joint(0).name, "z");
  EXPECT_EQ(m.actuated_joint(1).name, "a");
  EXPECT_EQ(m.actuated_joint(2).name, "m");
  // Parents before children in the link list, whatever the document order.
  for (const hycol::Joint& j : m.joints) EXPECT_LT(j.parent_link, j.child_link) << j.name;
  EXPECT_EQ(m.actuated_joint(0).limits.lower, -1);
  EXPECT_EQ(m.actuated_joint(0).limits.upper, 2);
  EXPECT_EQ(m.actuated_joint(0).effort_limit, 3);
  EXPECT_EQ(m.actuated_joint(0).velocity_limit, 4);
  EXPECT_TRUE(std::isinf(m.actuated_joint(1).limits.upper));
  EXPECT_TRUE(m.actuated_joint(1).axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_DOUBLE_EQ(m.sampling_range[1].lower, -M_PI);  // continuous: [-pi, pi]
  EXPECT_DOUBLE_EQ(m.sampling_range[0].upper, 2);      // revolute: its limits
  EXPECT_DOUBLE_EQ(m.sampling_range[2].lower, -1);     // prismatic: its limits
  // Which joints move which link.
  const int l4 = m.link_index("l4");
  EXPECT_TRUE(m.moves[static_cast<std::size_t>(l4)][0]);
  EXPECT_TRUE(m.moves[static_cast<std::size_t>(l4)][1]);
  EXPECT_TRUE(m.moves[static_cast<std::size_t>(l4)][2]);
  EXPECT_FALSE(m.moves[static_cast<std::size_t>(m.link_index("l3"))][1]);
}

TEST(UrdfLoader, RevoluteWithoutLimitIsAnInputError) {
  const std::string path = urdf_file(R"(
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
)");
  const std::string what = hycol::test::input_error([&] { hycol::load_robot(path); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
}

}  // namespace
