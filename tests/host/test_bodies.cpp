// Collision bodies (links merged over fixed joints) and SRDF reading.
#include <gtest/gtest.h>

#include "hycol/bodies.hpp"
#include "hycol/robot_config.hpp"
#include "hycol/srdf.hpp"
#include "test_support.hpp"

namespace {

TEST(Bodies, Solo12FeetJoinTheirLowerLegs) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const auto bodies = hycol::collision_bodies(robot.model);
  ASSERT_EQ(bodies.size(), 13u);  // base, 4 shoulders, 4 upper legs, 4 lower legs (+ feet)
  const int lower = hycol::body_of_link(bodies, robot.model.link_index("FL_LOWER_LEG"));
  ASSERT_GE(lower, 0);
  EXPECT_EQ(hycol::body_of_link(bodies, robot.model.link_index("FL_FOOT")), lower);
  const hycol::Body& b = bodies[static_cast<std::size_t>(lower)];
  EXPECT_EQ(robot.model.links[static_cast<std::size_t>(b.link)].name, "FL_LOWER_LEG");
  ASSERT_EQ(b.elements.size(), 2u);
  // The foot's mesh sits where the fixed FL_ANKLE joint puts it: (0, 0.008, -0.16).
  EXPECT_TRUE(b.element_placement[1].translation().isApprox(Eigen::Vector3d(0, 0.008, -0.16), 1e-15));
  EXPECT_TRUE(b.element_placement[0].isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Bodies, BundledRobotHasNoBodyForGeometryFreeLinks) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const auto bodies = hycol::collision_bodies(robot.model);
  // base (+ imu_link, no geometry), 4 upper legs, 4 lower legs (+ feet); shoulders are virtual.
  ASSERT_EQ(bodies.size(), 9u);
  EXPECT_EQ(hycol::body_of_link(bodies, robot.model.link_index("FL_SHOULDER")), -1);
  EXPECT_EQ(hycol::body_of_link(bodies, robot.model.link_index("imu_link")),
            hycol::body_of_link(bodies, robot.model.link_index("base_link")));
  for (const auto& b : bodies) EXPECT_EQ(b.elements.size(), b.element_placement.size());
}

TEST(Srdf, Solo12DisabledCollisions) {
  HYCOL_REQUIRE_SHARED();
  const auto d = hycol::read_srdf_disabled_collisions(hycol::test::example_robot_data_dir() +
                                                      "/robots/solo_description/srdf/solo.srdf");
  ASSERT_EQ(d.size(), 12u);
  EXPECT_EQ(d[0].link1, "FL_SHOULDER");
  EXPECT_EQ(d[0].link2, "base_link");
  EXPECT_EQ(d[0].reason, "Adjacent");
  EXPECT_GT(d[0].line, 0);
}

TEST(Srdf, ErrorsNameFileAndLine) {
  const std::string dir = hycol::test::temp_dir("srdf");
  hycol::test::write_file(dir + "/a.srdf", "<robot name=\"r\">\n  <disable_collisions link1=\"a\"/>\n</robot>\n");
  const std::string what = hycol::test::input_error([&] { hycol::read_srdf_disabled_collisions(dir + "/a.srdf"); });
  EXPECT_NE(what.find(dir + "/a.srdf:2: disable_collisions"), std::string::npos) << what;
  hycol::test::write_file(dir + "/b.srdf", "<robot name=\"r\">\n  <disable_collisions\n");
  EXPECT_NE(hycol::test::input_error([&] { hycol::read_srdf_disabled_collisions(dir + "/b.srdf"); })
                .find("malformed XML"),
            std::string::npos);
  EXPECT_NE(hycol::test::input_error([&] { hycol::read_srdf_disabled_collisions(dir + "/missing.srdf"); })
                .find("cannot open"),
            std::string::npos);
}

}  // namespace
