// hycol::distance / hycol::collide on URDF primitives against closed forms.
//
// Every robot here is a fixed root link "fixed" and a link "moving" carried by
// prismatic x, y, z joints and a revolute z joint, so q = (x, y, z, yaw) puts
// the moving link frame at (x, y, z) rotated by yaw about z.
//
// Tolerances, measured with FCL 0.7.0 (Debian 12) through hycol::distance,
// which uses FCL's unsigned distance and takes penetration depths from
// collide() contacts. FCL has closed-form solvers for sphere-sphere,
// sphere-box and sphere-cylinder (distance and intersection) and box-box
// (intersection): they agree with the formulas to ~2e-16. Separated box-box
// goes through libccd's GJK, which may stop anywhere within its 1e-6
// tolerance in general but lands on the exact face pair here (~1e-16 as
// well). kExact = 1e-12 and kGjk = 1e-9 keep a margin over rounding, far below
// any placement mistake (offsets here are >= 1e-2). FCL's own signed distance
// (libccd GJK/EPA for every primitive pair) was off by up to 7e-7 in distance
// and 5e-4 m in nearest points, and aborted on touching spheres.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

using Eigen::Vector3d;

namespace {

constexpr double kExact = 1e-12;
constexpr double kGjk = 1e-9;

// <collision> element XML. `origin` is the content of <origin .../> or "".
std::string element(const std::string& geometry, const std::string& origin = "") {
  return "<collision>" + (origin.empty() ? "" : "<origin " + origin + "/>") + "<geometry>" + geometry +
         "</geometry></collision>";
}
std::string sphere(double r) { return "<sphere radius=\"" + std::to_string(r) + "\"/>"; }
std::string box(double x, double y, double z) {
  return "<box size=\"" + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\"/>";
}
std::string cylinder(double r, double length) {
  return "<cylinder radius=\"" + std::to_string(r) + "\" length=\"" + std::to_string(length) + "\"/>";
}

std::string urdf(const std::string& fixed_elements, const std::string& moving_elements) {
  auto joint = [](const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& axis, double limit) {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
           child + "\"/><axis xyz=\"" + axis + "\"/><limit lower=\"" + std::to_string(-limit) + "\" upper=\"" +
           std::to_string(limit) + "\" effort=\"1\" velocity=\"1\"/></joint>\n";
  };
  return "<?xml version=\"1.0\"?>\n<robot name=\"pair\">\n"
         "<link name=\"fixed\">" + fixed_elements + "</link>\n"
         "<link name=\"sx\"/><link name=\"sy\"/><link name=\"sz\"/>\n"
         "<link name=\"moving\">" + moving_elements + "</link>\n" +
         joint("px", "prismatic", "fixed", "sx", "1 0 0", 10) + joint("py", "prismatic", "sx", "sy", "0 1 0", 10) +
         joint("pz", "prismatic", "sy", "sz", "0 0 1", 10) + joint("rz", "revolute", "sz", "moving", "0 0 1", 4) +
         "</robot>\n";
}

// A loaded two-body robot with its kinematics and FCL state.
class Scene {
 public:
  Scene(const std::string& fixed_elements, const std::string& moving_elements)
      : robot_(load(fixed_elements, moving_elements)),
        data_(robot_.model),
        cmodel_(robot_.model),
        cdata_(cmodel_),
        fixed_(robot_.model.link_index("fixed")),
        moving_(robot_.model.link_index("moving")) {}

  const hycol::Model& model() const { return robot_.model; }
  int fixed() const { return fixed_; }
  int moving() const { return moving_; }

  void place(const Vector3d& position, double yaw = 0) {
    Eigen::VectorXd q(4);
    q << position.x(), position.y(), position.z(), yaw;
    hycol::forward_kinematics(robot_.model, data_, q);
    cdata_.update(data_);
  }
  hycol::PairDistance distance() { return hycol::distance(cmodel_, cdata_, fixed_, moving_); }
  hycol::PairDistance distance(int a, int b) { return hycol::distance(cmodel_, cdata_, a, b); }
  bool collide() { return hycol::collide(cmodel_, cdata_, fixed_, moving_); }
  // The world placement of the moving link after place().
  const Eigen::Isometry3d& moving_placement() const {
    return data_.link_placement[static_cast<std::size_t>(moving_)];
  }

 private:
  static hycol::Robot load(const std::string& fixed_elements, const std::string& moving_elements) {
    const std::string path = hycol::test::temp_dir("fcl") + "/pair.urdf";
    hycol::test::write_file(path, urdf(fixed_elements, moving_elements));
    hycol::LoadOptions options;
    options.use_ros_package_path = false;
    return hycol::load_robot(path, options);
  }

  hycol::Robot robot_;
  hycol::Data data_;
  hycol::CollisionModel cmodel_;
  hycol::CollisionData cdata_;
  int fixed_;
  int moving_;
};

void expect_vec_near(const Vector3d& actual, const Vector3d& expected, double tol, const char* what) {
  EXPECT_LE((actual - expected).norm(), tol) << what << ": got " << actual.transpose() << ", expected "
                                             << expected.transpose();
}

// Point of the axis-aligned box [-half, half] nearest to p.
Vector3d clamp_to_box(const Vector3d& p, const Vector3d& half) { return p.cwiseMax(-half).cwiseMin(half); }

// ---------------------------------------------------------------- sphere-sphere

TEST(FclPrimitives, SphereSphereDistanceAndNearestPoints) {
  const double r1 = 0.3, r2 = 0.2;
  Scene s(element(sphere(r1)), element(sphere(r2)));
  for (const Vector3d& c : {Vector3d(1, 0, 0), Vector3d(0.3, -0.7, 0.4), Vector3d(-0.2, 0.1, -0.9),
                            Vector3d(0.501, 0, 0), Vector3d(0, 2.5, 0)}) {
    SCOPED_TRACE(c.transpose());
    s.place(c, 0.9);  // the yaw turns a sphere into itself
    const hycol::PairDistance d = s.distance();
    const Vector3d u = c.normalized();
    EXPECT_NEAR(d.distance, c.norm() - r1 - r2, kExact);
    expect_vec_near(d.point_a, r1 * u, kExact, "point on the fixed sphere");
    expect_vec_near(d.point_b, c - r2 * u, kExact, "point on the moving sphere");
    EXPECT_NEAR((d.point_b - d.point_a).norm(), d.distance, kExact);
    EXPECT_EQ(d.element_a, s.model().links[static_cast<std::size_t>(s.fixed())].collision[0]);
    EXPECT_EQ(d.element_b, s.model().links[static_cast<std::size_t>(s.moving())].collision[0]);

    // Swapping the links swaps the points.
    const hycol::PairDistance back = s.distance(s.moving(), s.fixed());
    EXPECT_NEAR(back.distance, d.distance, kExact);
    expect_vec_near(back.point_a, d.point_b, kExact, "swapped a");
    expect_vec_near(back.point_b, d.point_a, kExact, "swapped b");
    EXPECT_FALSE(s.collide());
  }
}

TEST(FclPrimitives, SphereSpherePenetrationIsNegative) {
  const double r1 = 0.3, r2 = 0.2;
  Scene s(element(sphere(r1)), element(sphere(r2)));
  for (const Vector3d& c : {Vector3d(0.24, 0.32, 0), Vector3d(0, 0, -0.1), Vector3d(0.1, -0.2, 0.3)}) {
    SCOPED_TRACE(c.transpose());
    s.place(c);
    EXPECT_TRUE(s.collide());
    const hycol::PairDistance d = s.distance();
    EXPECT_NEAR(d.distance, c.norm() - r1 - r2, kExact);
    // One contact point for both, on the segment between the centres.
    expect_vec_near(d.point_a, d.point_b, kExact, "contact");
    EXPECT_NEAR(d.point_a.cross(c).norm(), 0, kExact);
    EXPECT_GE(d.point_a.dot(c), 0);
    EXPECT_LE(d.point_a.dot(c), c.squaredNorm());
  }
}

TEST(FclPrimitives, SphereSphereCollideOnBothSidesOfContact) {
  const double r1 = 0.3, r2 = 0.2;
  Scene s(element(sphere(r1)), element(sphere(r2)));
  const Vector3d u = Vector3d(1, -2, 2).normalized();
  for (double gap : {1e-3, 1e-5, 1e-9}) {
    SCOPED_TRACE(gap);
    s.place((r1 + r2 + gap) * u);
    EXPECT_FALSE(s.collide());
    EXPECT_NEAR(s.distance().distance, gap, kExact);
    s.place((r1 + r2 - gap) * u);
    EXPECT_TRUE(s.collide());
    EXPECT_NEAR(s.distance().distance, -gap, kExact);
  }
}

TEST(FclPrimitives, TouchingShapesDoNotAbort) {
  // Exactly touching, where FCL's libccd signed distance asserts.
  const double r = 0.1;
  Scene spheres(element(sphere(r)), element(sphere(r)));
  spheres.place({0.2, 0, 0});
  hycol::PairDistance d = spheres.distance();
  EXPECT_NEAR(d.distance, 0, kExact);
  expect_vec_near(d.point_a, Vector3d(0.1, 0, 0), kExact, "touching point");
  Scene boxes(element(box(0.2, 0.2, 0.2)), element(box(0.2, 0.2, 0.2)));
  boxes.place({0.2, 0.05, 0});
  EXPECT_NEAR(boxes.distance().distance, 0, kGjk);
  Scene cyl(element(cylinder(0.1, 0.4)), element(sphere(r)));
  cyl.place({0, 0.2, 0.1});
  EXPECT_NEAR(cyl.distance().distance, 0, kExact);
  cyl.place({0, 0, 0.3});
  EXPECT_NEAR(cyl.distance().distance, 0, kExact);
}

// ---------------------------------------------------------------- sphere-box

TEST(FclPrimitives, SphereBoxFaceEdgeCorner) {
  const Vector3d size(0.4, 0.6, 0.8);
  const Vector3d half = size / 2;
  const double r = 0.1;
  Scene s(element(box(size.x(), size.y(), size.z())), element(sphere(r)));
  struct Case {
    const char* where;
    Vector3d centre;
  };
  for (const Case& c : {Case{"face +x", {0.5, 0.1, -0.2}}, Case{"face -z", {0.05, -0.1, -0.7}},
                        Case{"edge +x+y", {0.5, 0.5, 0.1}}, Case{"edge -y+z", {-0.1, -0.45, 0.6}},
                        Case{"corner -x+y+z", {-0.4, 0.6, 0.7}}, Case{"corner +x-y-z", {0.31, -0.42, -0.53}}}) {
    SCOPED_TRACE(c.where);
    s.place(c.centre, -0.4);
    const Vector3d on_box = clamp_to_box(c.centre, half);
    const Vector3d n = (c.centre - on_box).normalized();
    const hycol::PairDistance d = s.distance();
    EXPECT_NEAR(d.distance, (c.centre - on_box).norm() - r, kExact);
    expect_vec_near(d.point_a, on_box, kExact, "point on the box");
    expect_vec_near(d.point_b, c.centre - r * n, kExact, "point on the sphere");
    EXPECT_FALSE(s.collide());
  }
}

TEST(FclPrimitives, SphereBoxCollideOnBothSidesOfContact) {
  const Vector3d half(0.2, 0.3, 0.4);
  const double r = 0.1;
  Scene s(element(box(2 * half.x(), 2 * half.y(), 2 * half.z())), element(sphere(r)));
  const double gap = 1e-4;
  // Facing the +y face, then the +x+z edge.
  s.place({0.05, half.y() + r + gap, 0.1});
  EXPECT_FALSE(s.collide());
  s.place({0.05, half.y() + r - gap, 0.1});
  EXPECT_TRUE(s.collide());
  const Vector3d diagonal = Vector3d(1, 0, 1).normalized();
  s.place(Vector3d(half.x(), 0, half.z()) + (r + gap) * diagonal);
  EXPECT_FALSE(s.collide());
  s.place(Vector3d(half.x(), 0, half.z()) + (r - gap) * diagonal);
  EXPECT_TRUE(s.collide());
}

TEST(FclPrimitives, BoxTurnedByTheJoint) {
  // The box is on the moving link this time: its orientation comes from FK.
  const Vector3d half(0.3, 0.1, 0.2);
  const double r = 0.05;
  Scene s(element(sphere(r)), element(box(2 * half.x(), 2 * half.y(), 2 * half.z())));
  const Vector3d t(0.2, -0.35, 0.1);
  for (double yaw : {0.0, 0.6, M_PI / 2, 2.5}) {
    SCOPED_TRACE(yaw);
    s.place(t, yaw);
    const Eigen::Isometry3d& x = s.moving_placement();
    const Vector3d local = x.inverse() * Vector3d::Zero();  // the sphere centre in the box frame
    const Vector3d on_box = x * clamp_to_box(local, half);
    const hycol::PairDistance d = s.distance();
    EXPECT_NEAR(d.distance, on_box.norm() - r, kExact);
    expect_vec_near(d.point_b, on_box, kExact, "point on the box");
    expect_vec_near(d.point_a, r * on_box.normalized(), kExact, "point on the sphere");
  }
}

// ---------------------------------------------------------------- box-box

TEST(FclPrimitives, BoxBoxSeparatedAlongOneAxis) {
  const Vector3d ha(0.2, 0.3, 0.4), hb(0.1, 0.15, 0.05);
  Scene s(element(box(2 * ha.x(), 2 * ha.y(), 2 * ha.z())), element(box(2 * hb.x(), 2 * hb.y(), 2 * hb.z())));
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      for (double gap : {0.25, 0.01}) {
        SCOPED_TRACE("axis " + std::to_string(axis) + " sign " + std::to_string(sign) + " gap " + std::to_string(gap));
        // Offsets on the other axes keep the faces overlapping.
        Vector3d c(0.05, -0.1, 0.12);
        c[axis] = sign * (ha[axis] + hb[axis] + gap);
        s.place(c);
        const hycol::PairDistance d = s.distance();
        EXPECT_NEAR(d.distance, gap, kGjk);
        // Nearest points: on the facing faces, `gap` apart along the axis.
        EXPECT_NEAR(d.point_a[axis], sign * ha[axis], kGjk);
        EXPECT_NEAR(d.point_b[axis], sign * (ha[axis] + gap), kGjk);
        EXPECT_FALSE(s.collide());
      }
    }
  }
}

TEST(FclPrimitives, BoxBoxTurnedQuarter) {
  // A quarter turn swaps the moving box's x and y extents.
  const Vector3d ha(0.2, 0.3, 0.4), hb(0.05, 0.25, 0.1);
  Scene s(element(box(2 * ha.x(), 2 * ha.y(), 2 * ha.z())), element(box(2 * hb.x(), 2 * hb.y(), 2 * hb.z())));
  const double x = 0.7;
  s.place({x, 0, 0}, 0);
  EXPECT_NEAR(s.distance().distance, x - ha.x() - hb.x(), kGjk);
  s.place({x, 0, 0}, M_PI / 2);
  EXPECT_NEAR(s.distance().distance, x - ha.x() - hb.y(), kGjk);
}

TEST(FclPrimitives, BoxBoxCollideOnBothSidesOfContact) {
  const Vector3d ha(0.2, 0.3, 0.4), hb(0.1, 0.1, 0.1);
  Scene s(element(box(2 * ha.x(), 2 * ha.y(), 2 * ha.z())), element(box(2 * hb.x(), 2 * hb.y(), 2 * hb.z())));
  const double gap = 1e-4;
  s.place({0, 0, ha.z() + hb.z() + gap});
  EXPECT_FALSE(s.collide());
  EXPECT_NEAR(s.distance().distance, gap, kGjk);
  s.place({0, 0, ha.z() + hb.z() - gap});
  EXPECT_TRUE(s.collide());
  s.place({0.1, 0.1, 0.1});  // centre inside
  EXPECT_TRUE(s.collide());
  // Overlapping by 0.02 along z, deeply along x and y: the depth is 0.02.
  s.place({0.05, -0.1, ha.z() + hb.z() - 0.02});
  EXPECT_TRUE(s.collide());
  EXPECT_NEAR(s.distance().distance, -0.02, kGjk);
}

// ---------------------------------------------------------------- cylinder-sphere

TEST(FclPrimitives, CylinderSphereAxialAndRadial) {
  const double R = 0.1, L = 0.6, r = 0.05;
  Scene s(element(cylinder(R, L)), element(sphere(r)));
  struct Case {
    const char* where;
    Vector3d centre;
    double expected;
  };
  const double rim = std::hypot(0.3 - R, 0.5 - L / 2) - r;  // beyond the end cap and outside the radius
  for (const Case& c : {Case{"axis +z", {0, 0, 0.5}, 0.5 - L / 2 - r}, Case{"axis -z", {0, 0, -0.42}, 0.42 - L / 2 - r},
                        Case{"cap, off axis", {0.04, -0.05, 0.4}, 0.4 - L / 2 - r},
                        Case{"radial x", {0.4, 0, 0.1}, 0.4 - R - r},
                        Case{"radial oblique", {0.2, 0.3, -0.2}, std::hypot(0.2, 0.3) - R - r},
                        Case{"rim", {0.3, 0, 0.5}, rim}}) {
    SCOPED_TRACE(c.where);
    s.place(c.centre);
    const hycol::PairDistance d = s.distance();
    EXPECT_NEAR(d.distance, c.expected, kExact);
    EXPECT_NEAR((d.point_b - d.point_a).norm(), c.expected, kExact);
    // The sphere's nearest point is on its surface.
    EXPECT_NEAR((d.point_b - c.centre).norm(), r, kExact);
    EXPECT_FALSE(s.collide());
  }
}

TEST(FclPrimitives, CylinderSphereCollideOnBothSidesOfContact) {
  const double R = 0.1, L = 0.6, r = 0.05;
  Scene s(element(cylinder(R, L)), element(sphere(r)));
  const double gap = 1e-4;
  s.place({0, 0, L / 2 + r + gap});
  EXPECT_FALSE(s.collide());
  s.place({0, 0, L / 2 + r - gap});
  EXPECT_TRUE(s.collide());
  s.place({0, R + r + gap, 0.2});
  EXPECT_FALSE(s.collide());
  s.place({0, R + r - gap, 0.2});
  EXPECT_TRUE(s.collide());
  // Penetration depths.
  s.place({0, 0, L / 2 + r - 0.01});
  EXPECT_NEAR(s.distance().distance, -0.01, kExact);
  s.place({0, R + r - 0.02, 0.2});
  EXPECT_NEAR(s.distance().distance, -0.02, kExact);
}

// ---------------------------------------------------------------- element origin

TEST(FclPrimitives, ElementOriginTranslation) {
  const double r = 0.1;
  const Vector3d offset(0.5, 0, 0);
  Scene s(element(sphere(r)), element(sphere(r), "xyz=\"0.5 0 0\""));
  struct Case {
    Vector3d link;
    double yaw;
  };
  for (const Case& c : {Case{{0, 0, 0}, 0}, Case{{0, 0, 0}, M_PI / 2}, Case{{0.2, 0, 0}, M_PI}, Case{{0.1, 0.3, -0.2}, 1.0}}) {
    SCOPED_TRACE(c.yaw);
    s.place(c.link, c.yaw);
    const Vector3d centre = c.link + Eigen::AngleAxisd(c.yaw, Vector3d::UnitZ()) * offset;
    const hycol::PairDistance d = s.distance();
    EXPECT_NEAR(d.distance, centre.norm() - 2 * r, kExact);
    expect_vec_near(d.point_b, centre - r * centre.normalized(), kExact, "point on the offset sphere");
  }
}

TEST(FclPrimitives, ElementOriginRotationAndTranslation) {
  // A box 1.0 long along y, turned a quarter about z by its <origin>: it then
  // reaches 0.5 along x. Raised by 0.3 in z as well.
  const double r = 0.1;
  Scene s(element(box(0.2, 1.0, 0.2), "xyz=\"0 0 0.3\" rpy=\"0 0 1.5707963267948966\""), element(sphere(r)));
  s.place({0.8, 0, 0.3});
  EXPECT_NEAR(s.distance().distance, 0.8 - 0.5 - r, kExact);  // 0.8 - 0.1 - r without the rotation
  expect_vec_near(s.distance().point_a, Vector3d(0.5, 0, 0.3), kExact, "end of the turned box");
  s.place({0, 0.8, 0.3});
  EXPECT_NEAR(s.distance().distance, 0.8 - 0.1 - r, kExact);
  s.place({0.2, 0, 0.8});
  EXPECT_NEAR(s.distance().distance, 0.8 - 0.4 - r, kExact);  // above the raised box
  // Under the turned box (bottom face at z = 0.2), where the unturned one is not.
  s.place({0.4, 0, 0.15});
  EXPECT_TRUE(s.collide());
  s.place({0.4, 0, 0.05});
  EXPECT_FALSE(s.collide());
  EXPECT_NEAR(s.distance().distance, 0.2 - 0.05 - r, kExact);
}

// ---------------------------------------------------------------- several elements

TEST(FclPrimitives, MinimumOverElementsAndWhichOne) {
  const double r = 0.1;
  Scene s(element(sphere(r)), element(sphere(r), "xyz=\"0.5 0 0\"") + element(sphere(0.05), "xyz=\"-0.5 0 0\""));
  const auto& moving = s.model().links[static_cast<std::size_t>(s.moving())].collision;
  ASSERT_EQ(moving.size(), 2u);
  s.place({0.3, 0, 0});  // elements at x = 0.8 (r 0.1) and x = -0.2 (r 0.05)
  hycol::PairDistance d = s.distance();
  EXPECT_NEAR(d.distance, 0.2 - r - 0.05, kExact);
  EXPECT_EQ(d.element_b, moving[1]);
  s.place({-0.25, 0, 0});  // elements at x = 0.25 (r 0.1) and x = -0.75
  d = s.distance();
  EXPECT_NEAR(d.distance, 0.25 - 2 * r, kExact);
  EXPECT_EQ(d.element_b, moving[0]);
  EXPECT_FALSE(s.collide());
  s.place({-0.55, 0, 0});  // the first element overlaps by 0.05
  EXPECT_TRUE(s.collide());
  d = s.distance();
  EXPECT_NEAR(d.distance, 0.05 - 2 * r, kExact);
  EXPECT_EQ(d.element_b, moving[0]);
}

TEST(FclPrimitives, LinkWithoutGeometry) {
  Scene s(element(sphere(0.1)), element(sphere(0.1)));
  s.place({1, 0, 0});
  const int bare = s.model().link_index("sy");
  ASSERT_GE(bare, 0);
  try {
    s.distance(s.fixed(), bare);
    ADD_FAILURE() << "no exception";
  } catch (const hycol::RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("'sy'"), std::string::npos) << e.what();
  }
}

}  // namespace
