// FCL scene on the Solo-12 meshes: collide and distance agree with each other
// and with brute-force bounds computed from the mesh vertices.
#include <gtest/gtest.h>

#include <random>

#include <fcl/geometry/collision_geometry.h>

#include "hycol/collision_scene.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

class Solo12Collision : public ::testing::Test {
 protected:
  void SetUp() override {
    HYCOL_REQUIRE_SHARED();
    robot_ = std::make_unique<hycol::Robot>(hycol::load_robot(hycol::test::solo12_config()));
    cmodel_ = std::make_unique<hycol::CollisionModel>(robot_->model);
    base_ = robot_->model.link_index("base_link");
    upper_ = robot_->model.link_index("FL_UPPER_LEG");
  }
  std::vector<Eigen::Vector3d> world_vertices(const hycol::Data& data, int link) const {
    std::vector<Eigen::Vector3d> out;
    for (int e : robot_->model.links[static_cast<std::size_t>(link)].collision) {
      const auto& element = robot_->model.collision[static_cast<std::size_t>(e)];
      const auto& mesh = std::get<hycol::Mesh>(element.shape);
      const Eigen::Isometry3d x = data.link_placement[static_cast<std::size_t>(link)] * element.origin;
      for (const auto& v : mesh.data->vertices) out.push_back(x * v);
    }
    return out;
  }
  std::unique_ptr<hycol::Robot> robot_;
  std::unique_ptr<hycol::CollisionModel> cmodel_;
  int base_ = -1, upper_ = -1;
};

TEST_F(Solo12Collision, StandingIsFreeAndLegSwungUnderTheBodyCollides) {
  hycol::Data data(robot_->model);
  hycol::CollisionData cdata(*cmodel_);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(12);
  hycol::forward_kinematics(robot_->model, data, q);
  cdata.update(data);
  EXPECT_FALSE(hycol::collide(*cmodel_, cdata, base_, upper_));
  EXPECT_GT(hycol::distance(*cmodel_, cdata, base_, upper_).distance, 0);
  // HAA = -pi/2 points the FL upper leg along -y, straight through the body.
  q[0] = -M_PI / 2;
  hycol::forward_kinematics(robot_->model, data, q);
  cdata.update(data);
  EXPECT_TRUE(hycol::collide(*cmodel_, cdata, base_, upper_));
  EXPECT_LE(hycol::distance(*cmodel_, cdata, base_, upper_).distance, 0);
}

TEST_F(Solo12Collision, DistanceIsConsistentWithCollideAndVertexBounds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  hycol::Data data(robot_->model);
  hycol::CollisionData cdata(*cmodel_);
  int free = 0, colliding = 0;
  for (int n = 0; n < 60; ++n) {
    Eigen::VectorXd q(12);
    for (int i = 0; i < 12; ++i) q[i] = u(rng);
    hycol::forward_kinematics(robot_->model, data, q);
    cdata.update(data);
    const bool hit = hycol::collide(*cmodel_, cdata, base_, upper_);
    const hycol::PairDistance d = hycol::distance(*cmodel_, cdata, base_, upper_);
    if (hit) {
      ++colliding;
      EXPECT_LE(d.distance, 1e-9) << "n=" << n;
      continue;
    }
    ++free;
    ASSERT_GT(d.distance, 0) << "n=" << n;
    if (free > 12) continue;  // the brute-force checks below are O(vertices^2)
    // Nearest points are in the world frame and realise the distance.
    EXPECT_NEAR((d.point_a - d.point_b).norm(), d.distance, 1e-9);
    // No pair of vertices is closer than the mesh distance, and the closest
    // vertex of each mesh to the other's nearest point is not farther than
    // the bounding box diagonal of a triangle (a loose but real check that
    // the points lie on the meshes).
    const auto va = world_vertices(data, base_), vb = world_vertices(data, upper_);
    double min_vertex_pair = 1e9;
    for (const auto& b : vb)
      for (const auto& a : va) min_vertex_pair = std::min(min_vertex_pair, (a - b).squaredNorm());
    EXPECT_LE(d.distance, std::sqrt(min_vertex_pair) + 1e-12);
    double near_a = 1e9, near_b = 1e9;
    for (const auto& a : va) near_a = std::min(near_a, (a - d.point_a).norm());
    for (const auto& b : vb) near_b = std::min(near_b, (b - d.point_b).norm());
    EXPECT_LT(near_a, 0.05);
    EXPECT_LT(near_b, 0.05);
  }
  EXPECT_GT(free, 12);
  EXPECT_GT(colliding, 5);
}

TEST_F(Solo12Collision, NewCollisionDataLeavesTheSharedGeometryAlone) {
  // FCL's CollisionObject constructor recomputes its geometry's local box; on a
  // shared geometry that is a write racing with other threads' update().
  auto& g = *cmodel_->geometries()[0];
  const double radius = g.aabb_radius;
  g.aabb_radius = 123.0;  // a marker the recomputation would overwrite
  hycol::CollisionData cdata(*cmodel_);
  EXPECT_EQ(g.aabb_radius, 123.0);
  g.aabb_radius = radius;
}

TEST_F(Solo12Collision, SharedMeshesShareOneBvh) {
  // FL and HL upper legs use the same file: one BVH, two objects.
  const auto& g = cmodel_->geometries();
  const int fl = robot_->model.links[static_cast<std::size_t>(upper_)].collision[0];
  const int hl = robot_->model.links[static_cast<std::size_t>(robot_->model.link_index("HL_UPPER_LEG"))].collision[0];
  EXPECT_EQ(g[static_cast<std::size_t>(fl)].get(), g[static_cast<std::size_t>(hl)].get());
}

}  // namespace
