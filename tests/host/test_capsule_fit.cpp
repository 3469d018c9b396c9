// Capsule fitting: containment is exact (checked against the geometry itself,
// not only against body_points), volumes are optimal on shapes whose best
// capsule is known, the fit never loses to its principal-axis start, Solo-12's
// fits are near the published capsules, pinned capsules are checked, and the
// whole thing is deterministic.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "hycol/capsule_fit.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

using hycol::BodyPoint;
using hycol::Capsule;
using hycol::CapsuleFit;

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// Independent of the library: distance from p to the segment [a, b].
double seg_dist(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(d) / l2)) : 0.0;
  return (a + t * d - p).norm();
}

double max_dist(const Capsule<double>& c, const std::vector<Eigen::Vector3d>& samples) {
  double worst = -1;
  for (const auto& p : samples) worst = std::max(worst, seg_dist(p, c.a, c.b) - c.radius);
  return worst;
}

double volume(double r, double length) { return M_PI * r * r * length + 4.0 / 3.0 * M_PI * r * r * r; }

// Least volume over capsules whose segment is [-h, h] on the line through
// `centre` along `axis` (1-D search on h: dense scan, then golden section).
double best_coaxial_volume(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                           const Eigen::Vector3d& axis, double h_max) {
  auto v = [&](double h) {
    const Eigen::Vector3d a = centre - h * axis, b = centre + h * axis;
    double r = 0;
    for (const auto& p : points) r = std::max(r, seg_dist(p, a, b));
    return volume(r, 2 * h);
  };
  const int n = 4000;
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (v(h_max * i / n) < v(h_max * best / n)) best = i;
  double lo = h_max * std::max(0, best - 1) / n, hi = h_max * std::min(n, best + 1) / n;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (v(m1) < v(m2)) hi = m2;
    else lo = m1;
  }
  return v(0.5 * (lo + hi));
}

double axis_angle_deg(const Capsule<double>& c, const Eigen::Vector3d& axis) {
  const double cosine = std::abs((c.b - c.a).normalized().dot(axis.normalized()));
  return std::acos(std::min(1.0, cosine)) * 180 / M_PI;
}

std::vector<BodyPoint> as_points(const std::vector<Eigen::Vector3d>& v) {
  std::vector<BodyPoint> out;
  for (const auto& p : v) out.push_back({p, 0.0});
  return out;
}

Eigen::Isometry3d urdf_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = xyz;
  x.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return x;
}

// Dense samples of the geometry itself (not of body_points): mesh vertices,
// box corners, sphere surfaces, cylinder rims at 0.1 degree steps.
std::vector<Eigen::Vector3d> geometry_samples(const hycol::Model& model, const hycol::Body& body) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < body.elements.size(); ++i) {
    const auto& element = model.collision[static_cast<std::size_t>(body.elements[i])];
    const Eigen::Isometry3d& x = body.element_placement[i];
    if (const auto* mesh = std::get_if<hycol::Mesh>(&element.shape)) {
      for (const auto& v : mesh->data->vertices) out.push_back(x * v);
    } else if (const auto* box = std::get_if<hycol::Box>(&element.shape)) {
      for (int c = 0; c < 8; ++c)
        out.push_back(x * Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * box->size.x(), (c & 2 ? 0.5 : -0.5) * box->size.y(),
                                          (c & 4 ? 0.5 : -0.5) * box->size.z()));
    } else if (const auto* sphere = std::get_if<hycol::Sphere>(&element.shape)) {
      for (int i1 = 0; i1 <= 60; ++i1)
        for (int j = 0; j < 120; ++j) {
          const double th = M_PI * i1 / 60, ph = 2 * M_PI * j / 120;
          out.push_back(x * (sphere->radius * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                              std::sin(th) * std::sin(ph), std::cos(th))));
        }
    } else if (const auto* cyl = std::get_if<hycol::Cylinder>(&element.shape)) {
      for (int k = 0; k < 3600; ++k) {
        const double t = 2 * M_PI * k / 3600;
        for (double z : {-0.5 * cyl->length, 0.5 * cyl->length})
          out.push_back(x * Eigen::Vector3d(cyl->radius * std::cos(t), cyl->radius * std::sin(t), z));
      }
    }
  }
  return out;
}

// Fits every body; checks containment of the geometry itself and that the
// fit is no worse than its start. Returns the fits by body name.
std::map<std::string, CapsuleFit> check_robot(const hycol::Robot& robot) {
  const hycol::RobotCapsules rc = hycol::robot_capsules(robot);
  EXPECT_EQ(rc.bodies.size(), rc.fits.size());
  std::map<std::string, CapsuleFit> out;
  for (std::size_t i = 0; i < rc.bodies.size(); ++i) {
    const std::string name = robot.model.links[static_cast<std::size_t>(rc.bodies[i].link)].name;
    const CapsuleFit& fit = rc.fits[i];
    const auto points = hycol::body_points(robot.model, rc.bodies[i]);
    double worst = -1;
    for (const auto& q : points) worst = std::max(worst, seg_dist(q.p, fit.capsule.a, fit.capsule.b) + q.radius - fit.capsule.radius);
    EXPECT_LE(worst, 1e-9) << name << ": a ball of body_points sticks out";
    EXPECT_LE(max_dist(fit.capsule, geometry_samples(robot.model, rc.bodies[i])), 1e-9)
        << name << ": the geometry sticks out";
    EXPECT_LE(fit.excess, 1e-9) << name;
    EXPECT_GT(fit.capsule.radius, 0) << name;
    EXPECT_NEAR(fit.volume, volume(fit.capsule.radius, (fit.capsule.b - fit.capsule.a).norm()), 1e-15) << name;
    // The capsule contains the hull, so it cannot be smaller.
    EXPECT_GT(fit.hull_volume, 0) << name;
    EXPECT_GE(fit.volume, fit.hull_volume) << name;
    const Capsule<double> start = hycol::principal_axis_capsule(points);
    EXPECT_LE(hycol::containment_excess(start, points), 1e-12) << name << ": the start must contain the geometry";
    EXPECT_LE(fit.volume, hycol::capsule_volume(start) * (1 + 1e-12)) << name << ": worse than the start";
    out[name] = fit;
  }
  return out;
}

// Left and right parts are mirror images in y (or, for some Solo-12 meshes,
// turned half a turn about z): the fits must be the same image of each other.
void expect_mirrored(const CapsuleFit& left, const CapsuleFit& right, const std::string& what) {
  EXPECT_NEAR(left.capsule.radius, right.capsule.radius, 1e-6) << what;
  EXPECT_NEAR(left.volume, right.volume, 1e-6 * left.volume) << what;
  double best = 1;
  for (const Eigen::Vector3d& image : {Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(-1, -1, 1)}) {
    const Eigen::Vector3d a = left.capsule.a.cwiseProduct(image), b = left.capsule.b.cwiseProduct(image);
    best = std::min({best, (a - right.capsule.a).norm() + (b - right.capsule.b).norm(),
                     (a - right.capsule.b).norm() + (b - right.capsule.a).norm()});
  }
  EXPECT_LT(best, 2e-5) << what;
}

TEST(CapsuleFit, SingleSphereGivesZeroLengthCapsuleOfThatRadius) {
  const Eigen::Vector3d c(0.1, -0.2, 0.05);
  const CapsuleFit fit = hycol::fit_capsule({{c, 0.03}});
  EXPECT_LT((fit.capsule.b - fit.capsule.a).norm(), 1e-6);
  EXPECT_LT((fit.capsule.a - c).norm(), 1e-6);
  EXPECT_NEAR(fit.capsule.radius, 0.03, 1e-9);
  EXPECT_LE(fit.excess, 0);
  EXPECT_NEAR(fit.volume, 4.0 / 3.0 * M_PI * 0.027e-3, 1e-6 * fit.volume);
  // hull_volume: sampled inner approximation of the ball (0.56% low).
  EXPECT_LE(fit.hull_volume, fit.volume);
  EXPECT_GT(fit.hull_volume, 0.99 * fit.volume);
}

TEST(CapsuleFit, ElongatedBoxMatchesTheBestCoaxialCapsule) {
  const Eigen::Vector3d size(0.3, 0.06, 0.04);
  const Eigen::Isometry3d x = urdf_pose({0.05, -0.02, 0.3}, {0.4, -0.7, 1.1});
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c)
    corners.push_back(x * Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * size.x(), (c & 2 ? 0.5 : -0.5) * size.y(),
                                          (c & 4 ? 0.5 : -0.5) * size.z()));
  const Eigen::Vector3d axis = x.linear().col(0);
  const double best = best_coaxial_volume(corners, x.translation(), axis, 0.5 * size.x());
  const CapsuleFit fit = hycol::fit_capsule(as_points(corners));
  RecordProperty("box_fit_over_best", num(fit.volume / best));
  EXPECT_NEAR(fit.volume / best, 1.0, 1e-6);
  EXPECT_LT(axis_angle_deg(fit.capsule, axis), 0.01);
  EXPECT_LE(max_dist(fit.capsule, corners), 1e-12);
  EXPECT_NEAR(fit.hull_volume, size.prod(), 1e-12);  // a box's hull is exact
  // The start already has the right axis here; the fit must not be worse.
  EXPECT_LE(fit.volume, hycol::capsule_volume(hycol::principal_axis_capsule(as_points(corners))) * (1 + 1e-12));
}

TEST(CapsuleFit, CylinderPointCloudMatchesTheBestCoaxialCapsule) {
  const double radius = 0.02, length = 0.15;
  const Eigen::Isometry3d x = urdf_pose({-0.1, 0.2, 0.0}, {0.9, 0.3, -0.5});
  std::vector<Eigen::Vector3d> rims;
  for (int k = 0; k < 720; ++k) {
    const double t = 2 * M_PI * k / 720;
    for (double z : {-0.5 * length, 0.5 * length})
      rims.push_back(x * Eigen::Vector3d(radius * std::cos(t), radius * std::sin(t), z));
  }
  const Eigen::Vector3d axis = x.linear().col(2);
  const double best = best_coaxial_volume(rims, x.translation(), axis, 0.5 * length);
  const CapsuleFit fit = hycol::fit_capsule(as_points(rims));
  RecordProperty("cylinder_fit_over_best", num(fit.volume / best));
  EXPECT_NEAR(fit.volume / best, 1.0, 1e-6);
  EXPECT_LT(axis_angle_deg(fit.capsule, axis), 0.01);
  // Inscribed 720-gon prism: just below pi r^2 l.
  EXPECT_LT(fit.hull_volume, M_PI * radius * radius * length);
  EXPECT_GT(fit.hull_volume, 0.9999 * M_PI * radius * radius * length);
}

TEST(CapsuleFit, ContainmentExcessAndVolume) {
  const Capsule<double> c{{0, 0, 0}, {0, 0, 1}, 0.5};
  EXPECT_NEAR(hycol::capsule_volume(c), M_PI * 0.25 + 4.0 / 3.0 * M_PI * 0.125, 1e-15);
  EXPECT_NEAR(hycol::containment_excess(c, {{{0.2, 0, 0.5}, 0.1}}), -0.2, 1e-15);
  EXPECT_NEAR(hycol::containment_excess(c, {{{0, 0, 1.6}, 0}, {{0.2, 0, 0.5}, 0.1}}), 0.1, 1e-15);
  EXPECT_NEAR(hycol::containment_excess(c, {{{0, 0.3, -0.5}, 0.25}}), std::sqrt(0.34) + 0.25 - 0.5, 1e-15);
}

TEST(CapsuleFit, AViolationBeyondTheToleranceIsARuntimeFailure) {
  // A negative tolerance demands slack no capsule of least radius has.
  hycol::CapsuleFitOptions options;
  options.tolerance = -1e-3;
  EXPECT_THROW(hycol::fit_capsule({{{0, 0, 0}, 0}, {{0.1, 0, 0}, 0}, {{0, 0.05, 0}, 0}}, options),
               hycol::RuntimeFailure);
  EXPECT_THROW(hycol::fit_capsule({}), hycol::RuntimeFailure);
}

TEST(CapsuleFit, DeterministicToTheBit) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const hycol::RobotCapsules first = hycol::robot_capsules(robot);
  const hycol::RobotCapsules second = hycol::robot_capsules(robot);
  ASSERT_EQ(first.fits.size(), second.fits.size());
  for (std::size_t i = 0; i < first.fits.size(); ++i) {
    const auto& x = first.fits[i];
    const auto& y = second.fits[i];
    EXPECT_EQ(std::memcmp(x.capsule.a.data(), y.capsule.a.data(), sizeof(double) * 3), 0);
    EXPECT_EQ(std::memcmp(x.capsule.b.data(), y.capsule.b.data(), sizeof(double) * 3), 0);
    EXPECT_EQ(std::memcmp(&x.capsule.radius, &y.capsule.radius, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&x.hull_volume, &y.hull_volume, sizeof(double)), 0);
  }
  const auto cli1 = hycol::test::run_cli({"capsules", hycol::test::bundled_config(), "--json"});
  const auto cli2 = hycol::test::run_cli({"capsules", hycol::test::bundled_config(), "--json"});
  EXPECT_EQ(cli1.exit_code, 0) << cli1.err;
  EXPECT_EQ(cli1.out, cli2.out);
}

TEST(CapsuleFit, HookquadEveryBodyContainedAndMirrored) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const auto fits = check_robot(robot);
  EXPECT_EQ(fits.size(), 9u);
  for (const char* part : {"UPPER_LEG", "LOWER_LEG"}) {
    expect_mirrored(fits.at(std::string("FL_") + part), fits.at(std::string("FR_") + part), part);
    expect_mirrored(fits.at(std::string("HL_") + part), fits.at(std::string("HR_") + part), part);
  }
  // The principal axis is not the best one for the thigh + hip ball + tooth:
  // the optimiser must do real work there.
  const std::vector<hycol::Body> bodies = hycol::collision_bodies(robot.model);
  const hycol::Body& body = bodies[1];
  ASSERT_EQ(robot.model.links[static_cast<std::size_t>(body.link)].name, "FL_UPPER_LEG");
  const auto points = hycol::body_points(robot.model, body);
  EXPECT_LT(fits.at("FL_UPPER_LEG").volume, 0.95 * hycol::capsule_volume(hycol::principal_axis_capsule(points)));
  for (const auto& [name, fit] : fits) RecordProperty(name + "_capsule_over_hull", num(fit.volume / fit.hull_volume));
}

// A URDF with a rotated cylinder, a box, a sphere on a fixed child link and a
// link without geometry: body_points against placements computed here.
class CapsuleFitSynthetic : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hycol::test::temp_dir("synthetic");
    hycol::test::write_file(dir_ + "/r.urdf", R"(<robot name="caps">
  <link name="base">
    <collision><origin xyz="0.1 0.02 -0.03" rpy="0.3 -0.4 0.5"/>
      <geometry><cylinder radius="0.02" length="0.12"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0.2"/><geometry><box size="0.03 0.02 0.1"/></geometry></collision>
  </link>
  <joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.01 0 0.1" rpy="0.6 0.5 0"/></joint>
  <link name="tip">
    <collision><origin xyz="0 0.01 0.005"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="empty"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="empty"/>
</robot>
)");
  }
  std::string config(const std::string& extra) {
    const std::string path = dir_ + "/robot.yaml";
    hycol::test::write_file(path, "name: caps\nurdf: r.urdf\n" + extra);
    return path;
  }
  std::string dir_;
};

TEST_F(CapsuleFitSynthetic, PrimitivesAreCoveredInTheBodyFrame) {
  const hycol::Robot robot = hycol::load_robot(config(""));
  const hycol::RobotCapsules rc = hycol::robot_capsules(robot);
  ASSERT_EQ(rc.bodies.size(), 2u);  // base, arm (+ tip); `empty` has no geometry

  // base: the cylinder. Its rims, sampled finely, must be inside; the volume
  // is within the rim-sampling slack of the best coaxial capsule.
  const Eigen::Isometry3d cyl = urdf_pose({0.1, 0.02, -0.03}, {0.3, -0.4, 0.5});
  std::vector<Eigen::Vector3d> rims;
  for (int k = 0; k < 3600; ++k) {
    const double t = 2 * M_PI * k / 3600;
    for (double z : {-0.06, 0.06}) rims.push_back(cyl * Eigen::Vector3d(0.02 * std::cos(t), 0.02 * std::sin(t), z));
  }
  const CapsuleFit& base = rc.fits[0];
  EXPECT_LE(max_dist(base.capsule, rims), 0);
  const double best = best_coaxial_volume(rims, cyl.translation(), cyl.linear().col(2), 0.06);
  EXPECT_GE(base.volume, best * (1 - 1e-9));
  EXPECT_LE(base.volume, best * 1.005);  // ball radius on the 64 rim samples: R (1 - cos(pi/64))
  EXPECT_LT(axis_angle_deg(base.capsule, cyl.linear().col(2)), 0.1);

  // arm: box in the arm frame, sphere on the fixed child link.
  const Eigen::Isometry3d box = urdf_pose({0, 0, 0.05}, {0, 0, 0.2});
  const Eigen::Isometry3d sphere = urdf_pose({0.01, 0, 0.1}, {0.6, 0.5, 0}) * urdf_pose({0, 0.01, 0.005}, {0, 0, 0});
  std::vector<Eigen::Vector3d> arm;
  for (int c = 0; c < 8; ++c)
    arm.push_back(box * Eigen::Vector3d(c & 1 ? 0.015 : -0.015, c & 2 ? 0.01 : -0.01, c & 4 ? 0.05 : -0.05));
  const std::size_t corners = arm.size();
  for (int i = 0; i <= 90; ++i)
    for (int j = 0; j < 180; ++j) {
      const double th = M_PI * i / 90, ph = 2 * M_PI * j / 180;
      arm.push_back(sphere * (0.015 * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                                      std::cos(th))));
    }
  const CapsuleFit& fit = rc.fits[1];
  EXPECT_LE(max_dist(fit.capsule, arm), 1e-12);
  // Tight: the farthest corner or sphere point touches the capsule.
  EXPECT_GT(max_dist(fit.capsule, arm), -1e-4);
  const auto points = hycol::body_points(robot.model, rc.bodies[1]);
  ASSERT_EQ(points.size(), corners + 1);
  EXPECT_LT((points.back().p - sphere.translation()).norm(), 1e-12);
  EXPECT_EQ(points.back().radius, 0.015);
}

TEST_F(CapsuleFitSynthetic, PinnedCapsulesAreCheckedAgainstTheGeometry) {
  // Contains: used as is, reported pinned with its (negative) excess.
  {
    const hycol::Robot robot =
        hycol::load_robot(config("capsules:\n  arm: {a: [0, 0, -0.01], b: [0, 0, 0.13], radius: 0.05}\n"));
    const hycol::RobotCapsules rc = hycol::robot_capsules(robot);
    EXPECT_TRUE(rc.fits[1].pinned);
    EXPECT_FALSE(rc.fits[0].pinned);
    EXPECT_EQ(rc.fits[1].capsule.radius, 0.05);
    EXPECT_LT(rc.fits[1].excess, -1e-3);
    EXPECT_NEAR(rc.fits[1].volume, volume(0.05, 0.14), 1e-15);
  }
  // Does not contain: InputError naming the file, the line and the link.
  {
    const std::string path =
        config("# pinned\ncapsules:\n  base: {a: [0.1, 0.02, -0.03], b: [0.1, 0.02, -0.03], radius: 0.07}\n"
               "  arm: {a: [0, 0, 0], b: [0, 0, 0.1], radius: 0.01}\n");
    const hycol::Robot robot = hycol::load_robot(path);
    const std::string message = hycol::test::input_error([&] { hycol::robot_capsules(robot); });
    EXPECT_EQ(message.rfind(path + ":6: capsules.arm: does not contain the geometry (excess ", 0), 0u) << message;
    const auto cli = hycol::test::run_cli({"capsules", path});
    EXPECT_EQ(cli.exit_code, 2);
    EXPECT_NE(cli.err.find(":6: capsules.arm: does not contain the geometry"), std::string::npos) << cli.err;
  }
  // A pinned capsule for a link without geometry is not silently dropped.
  {
    const std::string path = config("capsules:\n  empty: {a: [0, 0, 0], b: [0, 0, 0.1], radius: 0.01}\n");
    const hycol::Robot robot = hycol::load_robot(path);
    const std::string message = hycol::test::input_error([&] { hycol::robot_capsules(robot); });
    EXPECT_EQ(message, path + ":4: capsules.empty: the link has no collision geometry");
  }
}

TEST(CapsuleFitSolo12, ContainedMirroredAndNearThePublishedCapsules) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const auto t0 = std::chrono::steady_clock::now();
  const auto fits = check_robot(robot);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("fit_ms_per_body", num(ms / static_cast<double>(fits.size())));
  EXPECT_EQ(fits.size(), 13u);
  for (const char* part : {"SHOULDER", "UPPER_LEG", "LOWER_LEG"}) {
    expect_mirrored(fits.at(std::string("FL_") + part), fits.at(std::string("FR_") + part), part);
    expect_mirrored(fits.at(std::string("HL_") + part), fits.at(std::string("HR_") + part), part);
  }
  for (const auto& [name, fit] : fits) RecordProperty(name + "_capsule_over_hull", num(fit.volume / fit.hull_volume));

  // Published: upper leg r 0.025, a (0, ±0.0165, 0), b (0, ±0.0165, -0.158);
  // lower leg r 0.015, a (0, ±0.008, 0), b (0, ±0.008, -0.16). Measured: upper
  // r 0.02519, axis 5.2 deg off, ends 8.6 and 8.8 mm away; lower (with the
  // foot) r 0.01612, axis 2.0 deg off, ends 6.1 and 0.0 mm away.
  ASSERT_EQ(robot.config.reference_capsules.size(), 8u);
  for (const auto& [name, reference] : robot.config.reference_capsules) {
    const CapsuleFit& fit = fits.at(name);
    const Capsule<double>& ref = reference.capsule;
    EXPECT_NEAR(fit.capsule.radius, ref.radius, 5e-3) << name;
    EXPECT_LT(axis_angle_deg(fit.capsule, ref.b - ref.a), 6.0) << name;
    const double direct = std::max((fit.capsule.a - ref.a).norm(), (fit.capsule.b - ref.b).norm());
    const double swapped = std::max((fit.capsule.a - ref.b).norm(), (fit.capsule.b - ref.a).norm());
    EXPECT_LT(std::min(direct, swapped), 0.012) << name;
    EXPECT_GT(fit.volume / hycol::capsule_volume(ref), 0.9) << name;
    EXPECT_LT(fit.volume / hycol::capsule_volume(ref), 1.25) << name;
    RecordProperty(name + "_radius_minus_published_mm", num(1e3 * (fit.capsule.radius - ref.radius)));
    RecordProperty(name + "_axis_angle_deg", num(axis_angle_deg(fit.capsule, ref.b - ref.a)));
  }
}

void check_cli_json(const std::string& config, const std::set<std::string>& with_reference) {
  const auto cli = hycol::test::run_cli({"capsules", config, "--json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const nlohmann::json j = nlohmann::json::parse(cli.out);
  const hycol::Robot robot = hycol::load_robot(config);
  const auto bodies = hycol::collision_bodies(robot.model);
  ASSERT_TRUE(j.contains("links"));
  EXPECT_EQ(j["links"].size(), bodies.size());
  for (const auto& body : bodies) {
    const std::string name = robot.model.links[static_cast<std::size_t>(body.link)].name;
    ASSERT_TRUE(j["links"].contains(name)) << name;
    const auto& link = j["links"][name];
    for (const char* end : {"a", "b"}) {
      ASSERT_TRUE(link[end].is_array()) << name;
      ASSERT_EQ(link[end].size(), 3u) << name;
      for (const auto& v : link[end]) EXPECT_TRUE(v.is_number()) << name;
    }
    ASSERT_TRUE(link["radius"].is_number()) << name;
    EXPECT_GT(link["radius"].get<double>(), 0) << name;
    // The JSON capsule contains the geometry too (full precision).
    auto v3 = [](const nlohmann::json& v) {
      return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    };
    const Capsule<double> c{v3(link["a"]), v3(link["b"]), link["radius"].get<double>()};
    EXPECT_LE(hycol::containment_excess(c, hycol::body_points(robot.model, body)), 1e-12) << name;
  }
  if (with_reference.empty()) {
    EXPECT_FALSE(j.contains("reference"));
    return;
  }
  ASSERT_TRUE(j.contains("reference"));
  EXPECT_EQ(j["reference"].size(), with_reference.size());
  for (const auto& name : with_reference) {
    ASSERT_TRUE(j["reference"].contains(name)) << name;
    const auto& r = j["reference"][name];
    for (const char* key : {"radius", "excess", "radius_difference", "a_distance", "b_distance", "volume_ratio"})
      EXPECT_TRUE(r[key].is_number()) << name << " " << key;
    EXPECT_TRUE(r["contains"].is_boolean()) << name;
    EXPECT_EQ(r["contains"].get<bool>(), r["excess"].get<double>() <= 1e-9) << name;
  }
}

TEST(CapsuleFitCli, JsonOnBothRobots) {
  check_cli_json(hycol::test::bundled_config(), {});
  HYCOL_REQUIRE_SHARED();
  check_cli_json(hycol::test::solo12_config(),
                 {"FL_UPPER_LEG", "FR_UPPER_LEG", "HL_UPPER_LEG", "HR_UPPER_LEG", "FL_LOWER_LEG", "FR_LOWER_LEG",
                  "HL_LOWER_LEG", "HR_LOWER_LEG"});
  const auto text = hycol::test::run_cli({"capsules", hycol::test::solo12_config()});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("FL_LOWER_LEG"), std::string::npos);
  EXPECT_NE(text.out.find("reference capsules"), std::string::npos);
}

}  // namespace
