// Collision-surface sampling on the bundled robot's hook shoulder (2-D: HAA, HFE).
#include <gtest/gtest.h>

#include <random>

#include "hycol/collision_scene.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/surface_sampling.hpp"
#include "test_support.hpp"

namespace {

struct Shoulder {
  hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  std::vector<hycol::Body> bodies = hycol::collision_bodies(robot.model);
  const hycol::Body& base = bodies[static_cast<std::size_t>(hycol::body_of_link(bodies, robot.model.link_index("base_link")))];
  const hycol::Body& thigh =
      bodies[static_cast<std::size_t>(hycol::body_of_link(bodies, robot.model.link_index("FL_UPPER_LEG")))];
  std::vector<int> joints{0, 1};  // FL_HAA, FL_HFE
  Eigen::VectorXd reference = Eigen::VectorXd::Zero(12);
};

TEST(SurfaceSampling, PointsLieOnTheCollisionSurface) {
  Shoulder s;
  hycol::SurfaceSamplingOptions o;
  o.points = 300;
  const auto out = hycol::sample_surface(s.robot, s.base, s.thigh, s.joints, s.reference, o);
  ASSERT_EQ(out.points.cols(), 300);
  ASSERT_EQ(out.points.rows(), 2);
  EXPECT_GE(out.segments, 300u);
  EXPECT_GT(out.collision_checks, 300u * 10);  // bisection to 1e-6 from 0.5 rad takes ~20 halvings
  // Within 1e-4 rad of each point there are free and colliding configurations.
  const hycol::CollisionModel cmodel(s.robot.model);
  hycol::CollisionData cdata(cmodel);
  hycol::Data data(s.robot.model);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e-4, 1e-4);
  int straddling = 0;
  for (Eigen::Index k = 0; k < out.points.cols(); ++k) {
    const Eigen::Vector2d p = out.points.col(k);
    EXPECT_GE(p[0], -M_PI);
    EXPECT_LT(p[0], M_PI);
    bool free = false, hit = false;
    for (int t = 0; t < 32 && !(free && hit); ++t) {
      Eigen::VectorXd q = s.reference;
      q[0] = p[0] + u(rng);
      q[1] = p[1] + u(rng);
      hycol::forward_kinematics(s.robot.model, data, q);
      cdata.update(data);
      (hycol::collide_elements(cdata, s.base.elements, s.thigh.elements) ? hit : free) = true;
    }
    straddling += free && hit;
  }
  EXPECT_GE(straddling, 285) << "points within 1e-4 rad of both free and colliding configurations";
}

TEST(SurfaceSampling, DeterministicWhateverTheThreadCount) {
  Shoulder s;
  hycol::SurfaceSamplingOptions o;
  o.points = 400;
  o.threads = 1;
  const auto one = hycol::sample_surface(s.robot, s.base, s.thigh, s.joints, s.reference, o);
  o.threads = 3;
  const auto three = hycol::sample_surface(s.robot, s.base, s.thigh, s.joints, s.reference, o);
  EXPECT_EQ(one.points, three.points);
  EXPECT_EQ(one.images, three.images);
  EXPECT_EQ(one.collision_checks, three.collision_checks);
  o.seed = 9;
  const auto other = hycol::sample_surface(s.robot, s.base, s.thigh, s.joints, s.reference, o);
  EXPECT_NE(one.points, other.points);
}

TEST(SurfaceSampling, PeriodicImagesNearTheBorders) {
  Shoulder s;
  hycol::SurfaceSamplingOptions o;
  o.points = 2000;
  o.image_margin = 0.3;
  const auto out = hycol::sample_surface(s.robot, s.base, s.thigh, s.joints, s.reference, o);
  ASSERT_TRUE(hycol::is_periodic(s.robot.model, 0));
  ASSERT_GT(out.images.cols(), 0);
  // Every image is a point shifted by whole turns, and lies just outside the range.
  for (Eigen::Index k = 0; k < out.images.cols(); ++k) {
    const Eigen::Vector2d im = out.images.col(k);
    bool outside = false;
    for (int i = 0; i < 2; ++i) {
      EXPECT_GT(im[i], -M_PI - 0.3 - 1e-12);
      EXPECT_LT(im[i], M_PI + 0.3 + 1e-12);
      outside = outside || im[i] < -M_PI || im[i] >= M_PI;
    }
    EXPECT_TRUE(outside);
  }
}

TEST(SurfaceSampling, RejectsBadSubspaces) {
  Shoulder s;
  hycol::SurfaceSamplingOptions o;
  EXPECT_THROW(hycol::sample_surface(s.robot, s.base, s.thigh, {}, s.reference, o), hycol::InputError);
  EXPECT_THROW(hycol::sample_surface(s.robot, s.base, s.thigh, {0, 1, 2, 3, 4}, s.reference, o), hycol::InputError);
}

}  // namespace
