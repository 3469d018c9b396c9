// Covers of several capsules (#9): the pieces are the geometry (same area,
// same volume, no edge beyond the bound), a cover contains every point of the
// geometry (checked on points sampled inside the triangles, not only on the
// pieces' vertices), more capsules cover tighter, the fit is deterministic,
// and the triage takes a cover for Solo-12's base where it pays, without a
// false negative on the meshes.
#include <gtest/gtest.h>

#include <random>

#include "hycol/capsule_cover.hpp"
#include "hycol/triage.hpp"
#include "test_support.hpp"

namespace {

using hycol::BodyPiece;
using hycol::Capsule;

// Independent of the library: distance from p to the segment [a, b].
double seg_dist(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(d) / l2)) : 0.0;
  return (a + t * d - p).norm();
}

// How far p lies outside the cover (<= 0: inside some capsule).
double outside(const std::vector<Capsule<double>>& cover, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : cover) best = std::min(best, seg_dist(p, c.a, c.b) - c.radius);
  return best;
}

double independent_volume(const Capsule<double>& c) {
  const double l = (c.b - c.a).norm();
  return M_PI * c.radius * c.radius * l + 4.0 / 3.0 * M_PI * std::pow(c.radius, 3);
}

double cover_volume(const std::vector<Capsule<double>>& cover) {
  double v = 0;
  for (const auto& c : cover) v += independent_volume(c);
  return v;
}

const hycol::Body& body_named(const hycol::Robot& robot, const std::vector<hycol::Body>& bodies, const std::string& n) {
  for (const auto& b : bodies)
    if (robot.model.links[static_cast<std::size_t>(b.link)].name == n) return b;
  throw std::runtime_error("no body " + n);
}

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

class Solo12Base : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (hycol::test::example_robot_data_dir().empty()) return;
    robot_ = new hycol::Robot(hycol::load_robot(hycol::test::solo12_config()));
    bodies_ = new std::vector<hycol::Body>(hycol::collision_bodies(robot_->model));
    const hycol::Body& base = body_named(*robot_, *bodies_, "base_link");
    pieces_ = new std::vector<BodyPiece>(hycol::body_pieces(robot_->model, base, 0.01));
    for (std::size_t count = 1; count <= 4; ++count)
      covers_[count] = hycol::fit_capsule_cover(*pieces_, count).capsules;
  }
  static void TearDownTestSuite() {
    delete pieces_;
    delete bodies_;
    delete robot_;
  }
  void SetUp() override { HYCOL_REQUIRE_SHARED(); }
  static hycol::Robot* robot_;
  static std::vector<hycol::Body>* bodies_;
  static std::vector<BodyPiece>* pieces_;
  static std::vector<Capsule<double>> covers_[5];
};
hycol::Robot* Solo12Base::robot_ = nullptr;
std::vector<hycol::Body>* Solo12Base::bodies_ = nullptr;
std::vector<BodyPiece>* Solo12Base::pieces_ = nullptr;
std::vector<Capsule<double>> Solo12Base::covers_[5];

TEST_F(Solo12Base, PiecesAreTheMeshSplitWithinTheEdgeBound) {
  const hycol::Body& base = body_named(*robot_, *bodies_, "base_link");
  double mesh_area = 0;
  for (std::size_t e = 0; e < base.elements.size(); ++e) {
    const auto& mesh = std::get<hycol::Mesh>(robot_->model.collision[static_cast<std::size_t>(base.elements[e])].shape);
    for (const auto& t : mesh.data->triangles)
      mesh_area += triangle_area(mesh.data->vertices[t[0]], mesh.data->vertices[t[1]], mesh.data->vertices[t[2]]);
  }
  double piece_area = 0, longest = 0;
  for (const BodyPiece& p : *pieces_) {
    ASSERT_EQ(p.balls.size(), 3u);
    piece_area += triangle_area(p.balls[0].p, p.balls[1].p, p.balls[2].p);
    for (int e = 0; e < 3; ++e)
      longest = std::max(longest, (p.balls[static_cast<std::size_t>(e)].p - p.balls[static_cast<std::size_t>((e + 1) % 3)].p).norm());
  }
  EXPECT_NEAR(piece_area, mesh_area, 1e-9 * mesh_area);
  EXPECT_LE(longest, 0.01);
  EXPECT_GT(pieces_->size(), base.elements.size());
}

// Every point of the base's surface is inside the cover: 200,000 points drawn
// uniformly inside the mesh's own triangles (not the pieces').
TEST_F(Solo12Base, EveryCoverContainsPointsInsideTheTriangles) {
  const hycol::Body& base = body_named(*robot_, *bodies_, "base_link");
  const auto& mesh = std::get<hycol::Mesh>(robot_->model.collision[static_cast<std::size_t>(base.elements[0])].shape);
  const Eigen::Isometry3d& placement = base.element_placement[0];
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < 200000; ++i) {
    const auto& t = mesh.data->triangles[static_cast<std::size_t>(i) % mesh.data->triangles.size()];
    double s = u(rng), r = u(rng);
    if (s + r > 1) {
      s = 1 - s;
      r = 1 - r;
    }
    const Eigen::Vector3d& a = mesh.data->vertices[t[0]];
    samples.push_back(placement * Eigen::Vector3d(a + s * (mesh.data->vertices[t[1]] - a) + r * (mesh.data->vertices[t[2]] - a)));
  }
  for (std::size_t count = 1; count <= 4; ++count) {
    ASSERT_EQ(covers_[count].size(), count);
    double worst = -1;
    for (const auto& p : samples) worst = std::max(worst, outside(covers_[count], p));
    EXPECT_LE(worst, 1e-9) << count << " capsules";
    EXPECT_LE(hycol::cover_excess(covers_[count], *pieces_), 1e-9) << count << " capsules";
  }
}

// Measured: 0.0193 m^3 for one capsule, 0.0104 / 0.0078 / 0.0073 for 2 / 3 / 4.
TEST_F(Solo12Base, MoreCapsulesCoverTighter) {
  const hycol::Body& base = body_named(*robot_, *bodies_, "base_link");
  const double one = hycol::fit_capsule(hycol::body_points(robot_->model, base)).volume;
  EXPECT_NEAR(cover_volume(covers_[1]), one, 1e-6 * one);
  for (std::size_t count = 2; count <= 4; ++count)
    EXPECT_LT(cover_volume(covers_[count]), cover_volume(covers_[count - 1])) << count << " capsules";
  EXPECT_LT(cover_volume(covers_[4]), 0.5 * one);
}

TEST_F(Solo12Base, TheFitIsDeterministic) {
  const auto again = hycol::fit_capsule_cover(*pieces_, 3).capsules;
  ASSERT_EQ(again.size(), covers_[3].size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].a, covers_[3][i].a);
    EXPECT_EQ(again[i].b, covers_[3][i].b);
    EXPECT_EQ(again[i].radius, covers_[3][i].radius);
  }
}

// A cover missing a piece says so.
TEST_F(Solo12Base, CoverExcessSeesAMissingPiece) {
  std::vector<Capsule<double>> shrunk = covers_[2];
  shrunk[0].radius -= 0.005;
  EXPECT_GT(hycol::cover_excess(shrunk, *pieces_), 0.004);
}

// The triage on Solo-12 (20,000 samples, every mesh pair tested whatever the
// capsules say): the base is loose (capsule 4.8 x its hull) and takes a
// cover; every alternative of every pair has no false negative; the chosen
// cover loses less than half of the one capsule's range on every lower leg.
TEST_F(Solo12Base, TheTriageTakesACoverForTheBaseWithoutFalseNegatives) {
  const hycol::RobotCapsules capsules = hycol::robot_capsules(*robot_);
  hycol::TriageOptions o;
  o.samples = 20000;
  o.distance_samples = 200;
  o.trust_capsule_bounds = false;
  const hycol::TriageResult r = hycol::triage(*robot_, capsules, o);
  std::size_t base = 0;
  while (robot_->model.links[static_cast<std::size_t>(capsules.bodies[base].link)].name != "base_link") ++base;
  EXPECT_EQ(capsules.fits[base].covers.size(), 3u);
  EXPECT_GT(r.covers[base].capsules, 1u);
  std::size_t lower_legs = 0;
  for (const hycol::PairReport& p : r.pairs) {
    for (const hycol::CoverAlternative& a : p.alternatives)
      EXPECT_EQ(a.false_negatives, 0u) << p.name << " with " << a.capsules_a << " x " << a.capsules_b << " capsules";
    if (p.cls != hycol::PairClass::Capsule) continue;
    EXPECT_EQ(p.capsule_false_negatives, 0u) << p.name;
    if (p.name.find("LOWER_LEG|base_link") == std::string::npos) continue;
    ++lower_legs;
    ASSERT_EQ(p.alternatives.size(), 4u) << p.name;
    EXPECT_LT(p.capsule_false_positive_rate, 0.5 * p.alternatives[0].false_positive_rate) << p.name << ": " << p.reason;
    EXPECT_NE(p.reason.find("base_link as"), std::string::npos) << p.reason;
  }
  EXPECT_EQ(lower_legs, 4u);
}

}  // namespace
