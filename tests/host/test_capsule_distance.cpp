// Capsule distance and witness points: closed forms, an independent long
// double reference, FCL, and the float instantiation.
//
// FCL 0.7.0 (Debian 12) has a dedicated capsule-capsule distance
// (detail::capsuleCapsuleDistance, Ericson's segment closest points) and both
// narrow-phase solvers dispatch to it: fcl::distance never runs GJK for a
// capsule pair, with GST_LIBCCD (the default) or GST_INDEP. The test checks
// that both solver types give the same numbers, then compares with ours.
//
// FCL is not accurate to 1e-9 for near-parallel segments. Its parallel test
// is an absolute a e - b^2 > (eps^(7/8))^2 ~ 4e-28 m^4 and its line parameter
// the textbook (b f - c e) / (a e - b^2), whose relative rounding error is
// ~eps / sin(angle)^2: below sin ~ 1e-7 the parameter is noise, and Ericson's
// clamping only repairs an arbitrary parameter for exactly parallel segments.
// For near-parallel segments FCL then often takes the wrong end of the
// overlap, where the distance is larger by up to L sin(angle) (it changes
// linearly along the overlap when the tilt is towards the other segment).
// Measured on 0.2 m segments: error / (L sin) up to 0.999 for sin < 1e-8,
// 0.98 around 1e-8..1e-7, 0.03 around 1e-7..1e-6, ~1e-16 above; so FCL is
// off by more than 1e-9 for sin in about [5e-9, 1e-7] (up to 3.8e-9 seen),
// at any separation. FCL's result is still a feasible pair, hence never below
// the true distance. The comparison therefore asserts |ours - FCL| <= 1e-9
// on every pair except those, where it checks the explanation instead (sin <
// 1e-7, 0 <= FCL - truth <= min(L1, L2) sin) and compares ours with the
// independent long double reference (<= 1e-15, asserted on every pair).
// Ours takes the line parameter from cross products (rounding ~eps / sin) and
// is exact at rounding level in every regime.
// Witness points are compared where they are unique and well conditioned
// (sin(angle) > 1e-2): near-parallel closest points are ill-conditioned.
//
// The reference: the segment distance g(t1) = min over t2 is convex in t1, so
// a ternary search over t1 with t2 the clamped projection, in long double,
// finds min g to ~1e-19 without any of the algebra under test.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <memory>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hycol/capsule_distance.hpp"
#include "test_support.hpp"

namespace {

using hycol::test::sci;

using Eigen::Vector3d;
using hycol::Capsule;
using hycol::CapsuleDistance;
using Capsuled = Capsule<double>;

// ---------------------------------------------------------------- reference

using Vld = Eigen::Matrix<long double, 3, 1>;

Vld to_ld(const Vector3d& v) { return v.cast<long double>(); }

long double point_segment_distance(const Vld& p, const Vld& a, const Vld& b) {
  const Vld d = b - a;
  const long double dd = d.dot(d);
  long double t = dd > 0 ? (p - a).dot(d) / dd : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return (a + t * d - p).norm();
}

// min over t1, t2 of |P(t1) - Q(t2)| by ternary search over t1 (convex).
long double reference_segment_distance(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                                       const Vector3d& q1) {
  const Vld a = to_ld(p0), d = to_ld(p1) - to_ld(p0), qa = to_ld(q0), qb = to_ld(q1);
  auto g = [&](long double t) { return point_segment_distance(a + t * d, qa, qb); };
  long double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const long double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (g(m1) < g(m2)) hi = m2;
    else lo = m1;
  }
  long double best = g((lo + hi) / 2);
  for (long double t : {0.0L, 1.0L}) best = std::min(best, g(t));
  return best;
}

double reference_distance(const Capsuled& c1, const Capsuled& c2) {
  return static_cast<double>(reference_segment_distance(c1.a, c1.b, c2.a, c2.b) -
                             static_cast<long double>(c1.radius) - static_cast<long double>(c2.radius));
}

// ---------------------------------------------------------------- FCL

struct FclDistance {
  double distance;
  Vector3d p1, p2;
};

// FCL capsules lie along their local z axis, centred, with length lz.
fcl::CollisionObjectd fcl_capsule(const Capsuled& c) {
  const Vector3d axis = c.b - c.a;
  const double lz = axis.norm();
  Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
  tf.translation() = (c.a + c.b) / 2;
  if (lz > 0) tf.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
  return fcl::CollisionObjectd(std::make_shared<fcl::Capsuled>(c.radius, lz), tf);
}

FclDistance fcl_distance(const Capsuled& c1, const Capsuled& c2, fcl::GJKSolverType solver) {
  const fcl::CollisionObjectd o1 = fcl_capsule(c1), o2 = fcl_capsule(c2);
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = solver;
  fcl::DistanceResultd result;
  fcl::distance(&o1, &o2, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

// ---------------------------------------------------------------- random pairs

struct Pair {
  Capsuled c1, c2;
  double sin_angle;  // |sin| of the angle between the segment directions
  enum Kind { General, NearParallel, Parallel } kind;
};

class PairGenerator {
 public:
  explicit PairGenerator(std::uint32_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Vector3d unit() {
    Vector3d v;
    do {
      v = Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
    } while (v.norm() < 1e-3);
    return v.normalized();
  }
  Vector3d box(double half) { return Vector3d(uniform(-half, half), uniform(-half, half), uniform(-half, half)); }

  // Two unrelated capsules of robot-link size (some overlap, some do not).
  Pair general() {
    Pair p;
    p.c1 = capsule(box(0.2), unit());
    p.c2 = capsule(box(0.2), unit());
    p.kind = Pair::General;
    p.sin_angle = sin_angle(p);
    return p;
  }

  // Directions `angle` apart; segment 2 offset sideways so that their
  // projections overlap (interior closest points: the hard case).
  Pair near_parallel(double angle) {
    const Vector3d u = unit();
    const Vector3d axis = u.cross(unit()).normalized();
    const Vector3d v = Eigen::AngleAxisd(angle, axis) * (uniform(0, 1) < 0.5 ? u : Vector3d(-u));
    return sideways(u, v, Pair::NearParallel);
  }

  Pair parallel() {
    const Vector3d u = unit();
    return sideways(u, uniform(0, 1) < 0.5 ? u : Vector3d(-u), Pair::Parallel);
  }

 private:
  Capsuled capsule(const Vector3d& centre, const Vector3d& dir) {
    const double half = uniform(0, 0.12);
    return {centre - half * dir, centre + half * dir, uniform(0.005, 0.04)};
  }

  Pair sideways(const Vector3d& u, const Vector3d& v, Pair::Kind kind) {
    Pair p;
    const Vector3d c = box(0.2);
    p.c1 = capsule(c, u);
    Vector3d side = u.cross(unit()).normalized();
    const double offset = uniform(0, 1) < 0.8 ? uniform(0.09, 0.2) : uniform(0.0, 0.09);
    p.c2 = capsule(c + offset * side + uniform(-0.15, 0.15) * u, v);
    p.kind = kind;
    p.sin_angle = sin_angle(p);
    return p;
  }

  static double sin_angle(const Pair& p) {
    const Vector3d d1 = p.c1.b - p.c1.a, d2 = p.c2.b - p.c2.a;
    const double l = d1.norm() * d2.norm();
    return l > 0 ? d1.cross(d2).norm() / l : 0;
  }

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

std::vector<Pair> random_pairs(std::uint32_t seed) {
  PairGenerator gen(seed);
  std::vector<Pair> pairs;
  for (int i = 0; i < 7000; ++i) pairs.push_back(gen.general());
  for (int i = 0; i < 2500; ++i) pairs.push_back(gen.near_parallel(std::pow(10.0, gen.uniform(-9, -3))));
  for (int i = 0; i < 500; ++i) pairs.push_back(gen.parallel());
  return pairs;
}

bool finite(const CapsuleDistance<double>& cd) {
  return std::isfinite(cd.distance) && cd.s1.allFinite() && cd.s2.allFinite() && cd.normal.allFinite() &&
         cd.p1.allFinite() && cd.p2.allFinite() && std::isfinite(cd.t1) && std::isfinite(cd.t2);
}

// Invariants every result satisfies, whatever the inputs.
void expect_consistent(const Capsuled& c1, const Capsuled& c2, const CapsuleDistance<double>& cd) {
  ASSERT_TRUE(finite(cd));
  EXPECT_NEAR(cd.normal.norm(), 1.0, 1e-12);
  EXPECT_GE(cd.t1, 0.0);
  EXPECT_LE(cd.t1, 1.0);
  EXPECT_GE(cd.t2, 0.0);
  EXPECT_LE(cd.t2, 1.0);
  EXPECT_LT((cd.s1 - (c1.a + cd.t1 * (c1.b - c1.a))).norm(), 1e-15);
  EXPECT_LT((cd.s2 - (c2.a + cd.t2 * (c2.b - c2.a))).norm(), 1e-15);
  EXPECT_LT((cd.p1 - (cd.s1 + c1.radius * cd.normal)).norm(), 1e-15);
  EXPECT_LT((cd.p2 - (cd.s2 - c2.radius * cd.normal)).norm(), 1e-15);
  EXPECT_NEAR(cd.distance, (cd.s2 - cd.s1).norm() - c1.radius - c2.radius, 1e-15);
  if (!cd.segments_intersect) {
    EXPECT_LT((cd.normal * (cd.s2 - cd.s1).norm() - (cd.s2 - cd.s1)).norm(), 1e-15);
  }
}

// ---------------------------------------------------------------- random tests

TEST(CapsuleDistance, MatchesLongDoubleReferenceOnRandomPairs) {
  const std::vector<Pair> pairs = random_pairs(11);
  double worst[3] = {0, 0, 0};
  for (const Pair& p : pairs) {
    const auto cd = hycol::capsule_distance(p.c1, p.c2);
    expect_consistent(p.c1, p.c2, cd);
    const double delta = std::abs(cd.distance - reference_distance(p.c1, p.c2));
    worst[p.kind] = std::max(worst[p.kind], delta);
    ASSERT_LE(delta, 1e-15) << "kind " << p.kind << " sin " << p.sin_angle;
  }
  RecordProperty("max_delta_general", sci(worst[0]));
  RecordProperty("max_delta_near_parallel", sci(worst[1]));
  RecordProperty("max_delta_parallel", sci(worst[2]));
}

TEST(CapsuleDistance, FclSolverTypesAgree) {
  // Both dispatch to FCL's dedicated capsule-capsule distance: bit-identical.
  for (const Pair& p : random_pairs(12)) {
    const FclDistance l = fcl_distance(p.c1, p.c2, fcl::GST_LIBCCD);
    const FclDistance i = fcl_distance(p.c1, p.c2, fcl::GST_INDEP);
    ASSERT_EQ(l.distance, i.distance);
    ASSERT_EQ(l.p1, i.p1);
    ASSERT_EQ(l.p2, i.p2);
  }
}

// FCL's result is a feasible pair, hence never below the true distance; when
// it picks the wrong end of a near-parallel overlap it is above by at most the
// change of the distance along the overlap: min(L1, L2) sin(angle).
void expect_fcl_wrong_end(const Capsuled& c1, const Capsuled& c2, double sin_angle, double fcl, double reference) {
  const double overlap = std::min((c1.b - c1.a).norm(), (c2.b - c2.a).norm());
  EXPECT_LT(sin_angle, 1e-7);
  EXPECT_GE(fcl - reference, -1e-15);
  EXPECT_LE(fcl - reference, 1.01 * overlap * sin_angle + 1e-15);
}

TEST(CapsuleDistance, MatchesFclOn10000RandomPairs) {
  const std::vector<Pair> pairs = random_pairs(13);
  int separated[3] = {0, 0, 0}, witnesses = 0, fcl_off = 0;
  double worst_separated = 0, worst_overlapping = 0, worst_witness = 0, fcl_worst = 0;
  for (const Pair& p : pairs) {
    const auto cd = hycol::capsule_distance(p.c1, p.c2);
    const FclDistance f = fcl_distance(p.c1, p.c2, fcl::GST_INDEP);
    const double reference = reference_distance(p.c1, p.c2);
    ASSERT_LE(std::abs(cd.distance - reference), 1e-15);
    fcl_worst = std::max(fcl_worst, std::abs(f.distance - reference));
    const double delta = std::abs(cd.distance - f.distance);
    if (delta > 1e-9) {
      // FCL's own error (header comment): checked against its explanation,
      // and ours against the reference above.
      ++fcl_off;
      expect_fcl_wrong_end(p.c1, p.c2, p.sin_angle, f.distance, reference);
      ASSERT_EQ(p.kind, Pair::NearParallel);
    } else if (cd.distance > 0) {
      ++separated[p.kind];
      worst_separated = std::max(worst_separated, delta);
    } else {
      worst_overlapping = std::max(worst_overlapping, delta);
    }
    const bool unique = p.sin_angle > 1e-2 && !cd.segments_intersect;
    if (unique) {
      ++witnesses;
      const double w = std::max((cd.p1 - f.p1).norm(), (cd.p2 - f.p2).norm());
      worst_witness = std::max(worst_witness, w);
      ASSERT_LE(w, 1e-9) << "sin " << p.sin_angle << " distance " << cd.distance;
    }
  }
  EXPECT_GE(separated[0] + separated[1] + separated[2], 5000);
  EXPECT_GE(separated[1], 1500);  // near-parallel separated pairs within 1e-9 of FCL
  EXPECT_GE(separated[2], 300);   // exactly parallel separated pairs
  EXPECT_GE(witnesses, 5000);
  EXPECT_LE(fcl_off, 250);        // ~1 in 10 near-parallel pairs: sin in ~[5e-9, 1e-7]
  RecordProperty("max_delta_separated", sci(worst_separated));
  RecordProperty("max_delta_overlapping", sci(worst_overlapping));
  RecordProperty("max_witness_delta", sci(worst_witness));
  RecordProperty("fcl_off_by_more_than_1e-9", fcl_off);
  RecordProperty("fcl_max_error", sci(fcl_worst));
}

TEST(CapsuleDistance, FclPicksTheWrongEndOfNearParallelOverlaps) {
  // Segment 2 0.03 m (or 1e-12 m) to the side of segment 1 and tilted by
  // 1e-9..1e-6 rad towards it: the distance changes linearly along the
  // overlap, so the wrong end costs up to L sin(angle). Ours stays at rounding
  // level; FCL's error is measured and checked against that explanation.
  PairGenerator gen(14);
  double ours = 0, fcl_error = 0;
  int fcl_off = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vector3d u = gen.unit(), side = u.cross(gen.unit()).normalized();
    const double angle = std::pow(10.0, gen.uniform(-9, -6));
    const Vector3d v = Eigen::AngleAxisd(angle, u.cross(side).normalized()) * u;
    const Vector3d c = gen.box(0.2);
    const double gap = i % 2 == 0 ? 0.03 : 1e-12;
    const Capsuled c1{c - 0.1 * u, c + 0.1 * u, 0.01};
    const Vector3d m = c + gap * side + gen.uniform(-0.05, 0.05) * u;
    const Capsuled c2{m - 0.1 * v, m + 0.1 * v, 0.01};
    const double reference = reference_distance(c1, c2);
    ours = std::max(ours, std::abs(hycol::capsule_distance(c1, c2).distance - reference));
    const double fcl = fcl_distance(c1, c2, fcl::GST_INDEP).distance;
    fcl_error = std::max(fcl_error, std::abs(fcl - reference));
    if (std::abs(fcl - reference) > 1e-9) {
      ++fcl_off;
      expect_fcl_wrong_end(c1, c2, std::sin(angle), fcl, reference);
    }
  }
  EXPECT_LE(ours, 1e-15);
  RecordProperty("max_delta_ours", sci(ours));
  RecordProperty("max_delta_fcl", sci(fcl_error));
  RecordProperty("fcl_off_by_more_than_1e-9", fcl_off);
}

TEST(CapsuleDistance, SymmetricUnderSwap) {
  for (const Pair& p : random_pairs(15)) {
    const auto a = hycol::capsule_distance(p.c1, p.c2);
    const auto b = hycol::capsule_distance(p.c2, p.c1);
    ASSERT_NEAR(a.distance, b.distance, 1e-15);
    if (!a.segments_intersect && p.sin_angle > 1e-2) {
      ASSERT_LT((a.normal + b.normal).norm(), 1e-12);
      ASSERT_LT((a.p1 - b.p2).norm(), 1e-12);
    }
  }
}

TEST(CapsuleDistance, FloatAgreesWithDouble) {
  double worst = 0, worst_witness = 0;
  for (const Pair& p : random_pairs(16)) {
    const auto d = hycol::capsule_distance(p.c1, p.c2);
    const Capsule<float> f1{p.c1.a.cast<float>(), p.c1.b.cast<float>(), static_cast<float>(p.c1.radius)};
    const Capsule<float> f2{p.c2.a.cast<float>(), p.c2.b.cast<float>(), static_cast<float>(p.c2.radius)};
    const auto f = hycol::capsule_distance(f1, f2);
    ASSERT_TRUE(std::isfinite(f.distance) && f.normal.allFinite() && f.p1.allFinite() && f.p2.allFinite());
    const double delta = std::abs(static_cast<double>(f.distance) - d.distance);
    worst = std::max(worst, delta);
    ASSERT_LE(delta, 1e-6) << "kind " << p.kind << " sin " << p.sin_angle;
    if (p.sin_angle > 1e-2 && std::abs(d.distance + p.c1.radius + p.c2.radius) > 1e-3) {
      const double w = std::max((f.p1.cast<double>() - d.p1).norm(), (f.p2.cast<double>() - d.p2).norm());
      worst_witness = std::max(worst_witness, w);
      ASSERT_LE(w, 1e-4) << "sin " << p.sin_angle;
    }
  }
  RecordProperty("max_delta", sci(worst));
  RecordProperty("max_witness_delta", sci(worst_witness));
}

// ---------------------------------------------------------------- closed forms

TEST(CapsuleDistance, ParallelOverlappingTakesTheMiddleOfTheOverlap) {
  const Capsuled c1{{0, 0, 0}, {1, 0, 0}, 0.1};
  const Capsuled c2{{0.5, 0.3, 0}, {1.5, 0.3, 0}, 0.05};
  const auto cd = hycol::capsule_distance(c1, c2);
  expect_consistent(c1, c2, cd);
  EXPECT_NEAR(cd.distance, 0.15, 1e-15);
  EXPECT_FALSE(cd.segments_intersect);
  EXPECT_NEAR(cd.t1, 0.75, 1e-15);  // overlap x in [0.5, 1]
  EXPECT_NEAR(cd.t2, 0.25, 1e-15);
  EXPECT_LT((cd.normal - Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((cd.p1 - Vector3d(0.75, 0.1, 0)).norm(), 1e-15);
  EXPECT_LT((cd.p2 - Vector3d(0.75, 0.25, 0)).norm(), 1e-15);

  // Anti-parallel and contained: [0.2, 0.4] reversed inside [0, 1].
  const Capsuled c3{{0.4, 0, 0.5}, {0.2, 0, 0.5}, 0.05};
  const auto cd3 = hycol::capsule_distance(c1, c3);
  EXPECT_NEAR(cd3.distance, 0.35, 1e-15);
  EXPECT_NEAR(cd3.t1, 0.3, 1e-15);
  EXPECT_NEAR(cd3.t2, 0.5, 1e-15);

  // Sliding along: the midpoint, hence the witness point, moves continuously.
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const double x = -0.9 + 1.8 * i / 100.0;
    const Capsuled c4{{x, 0.3, 0}, {x + 1, 0.3, 0}, 0.05};
    const auto cd4 = hycol::capsule_distance(c1, c4);
    EXPECT_NEAR(cd4.distance, 0.15, 1e-15);
    const double expected = (std::max(0.0, x) + std::min(1.0, x + 1)) / 2;
    EXPECT_NEAR(cd4.s1.x(), expected, 1e-15);
    if (last >= 0) {
      EXPECT_LT(std::abs(cd4.s1.x() - last), 0.01);
    }
    last = cd4.s1.x();
  }

  // Deterministic: the same inputs give the same bits.
  const auto again = hycol::capsule_distance(c1, c2);
  EXPECT_EQ(std::memcmp(&again.s1, &cd.s1, sizeof cd.s1), 0);
  EXPECT_EQ(std::memcmp(&again.p2, &cd.p2, sizeof cd.p2), 0);
}

TEST(CapsuleDistance, ParallelDisjointUsesTheNearEnds) {
  const Capsuled c1{{0, 0, 0}, {1, 0, 0}, 0.1};
  const Capsuled c2{{3, 1, 0}, {2, 1, 0}, 0.2};
  const auto cd = hycol::capsule_distance(c1, c2);
  expect_consistent(c1, c2, cd);
  EXPECT_NEAR(cd.distance, std::sqrt(2.0) - 0.3, 1e-15);
  EXPECT_EQ(cd.t1, 1.0);
  EXPECT_EQ(cd.t2, 1.0);
  EXPECT_LT((cd.normal - Vector3d(1, 1, 0) / std::sqrt(2.0)).norm(), 1e-15);
}

TEST(CapsuleDistance, CrossingSegmentsUseTheCrossProductNormal) {
  const Capsuled c1{{-1, 0, 0}, {1, 0, 0}, 0.1};
  const Capsuled c2{{0, -0.5, 0}, {0, 1.5, 0}, 0.2};
  const auto cd = hycol::capsule_distance(c1, c2);
  expect_consistent(c1, c2, cd);
  EXPECT_TRUE(cd.segments_intersect);
  EXPECT_NEAR(cd.distance, -0.3, 1e-15);
  EXPECT_NEAR(cd.t1, 0.5, 1e-15);
  EXPECT_NEAR(cd.t2, 0.25, 1e-15);
  EXPECT_LT((cd.normal - Vector3d(0, 0, 1)).norm(), 1e-15);  // d1 x d2 normalised
  EXPECT_LT((cd.p1 - Vector3d(0, 0, 0.1)).norm(), 1e-15);
  EXPECT_LT((cd.p2 - Vector3d(0, 0, -0.2)).norm(), 1e-15);

  // Random crossings: the segments meet at a point by construction.
  PairGenerator gen(21);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d x = gen.box(0.2), u = gen.unit(), v = gen.unit();
    const Capsuled r1{x - gen.uniform(0.01, 0.1) * u, x + gen.uniform(0.01, 0.1) * u, 0.02};
    const Capsuled r2{x - gen.uniform(0.01, 0.1) * v, x + gen.uniform(0.01, 0.1) * v, 0.03};
    const auto rc = hycol::capsule_distance(r1, r2);
    ASSERT_TRUE(finite(rc));
    ASSERT_NEAR(rc.distance, -0.05, 1e-15);
    ASSERT_NEAR(rc.normal.norm(), 1.0, 1e-15);
    if (rc.segments_intersect && u.cross(v).norm() > 1e-3) {
      ASSERT_NEAR(std::abs(rc.normal.dot(u.cross(v).normalized())), 1.0, 1e-12);
    }
  }
}

TEST(CapsuleDistance, CollinearOverlappingSegmentsUseAPerpendicularNormal) {
  const Capsuled c1{{0, 0, 0}, {0, 0, 1}, 0.1};
  const Capsuled c2{{0, 0, 0.5}, {0, 0, 2}, 0.1};
  const auto cd = hycol::capsule_distance(c1, c2);
  expect_consistent(c1, c2, cd);
  EXPECT_TRUE(cd.segments_intersect);
  EXPECT_NEAR(cd.distance, -0.2, 1e-15);
  EXPECT_NEAR(cd.t1, 0.75, 1e-15);  // middle of the overlap z in [0.5, 1]
  EXPECT_NEAR(std::abs(cd.normal.dot(Vector3d::UnitZ())), 0.0, 1e-15);
  EXPECT_LT((cd.normal - Vector3d(0, 1, 0)).norm(), 1e-15);  // z x e_x
}

TEST(CapsuleDistance, PointPointAndPointSegment) {
  // Spheres.
  const Capsuled s1{{1, 2, 3}, {1, 2, 3}, 0.5};
  const Capsuled s2{{4, 6, 3}, {4, 6, 3}, 1.0};
  const auto ss = hycol::capsule_distance(s1, s2);
  expect_consistent(s1, s2, ss);
  EXPECT_NEAR(ss.distance, 3.5, 1e-15);
  EXPECT_LT((ss.normal - Vector3d(0.6, 0.8, 0)).norm(), 1e-15);
  EXPECT_LT((ss.p1 - Vector3d(1.3, 2.4, 3)).norm(), 1e-15);
  EXPECT_LT((ss.p2 - Vector3d(3.4, 5.2, 3)).norm(), 1e-15);

  // Coincident spheres: fallback normal, finite.
  const auto same = hycol::capsule_distance(s1, s1);
  expect_consistent(s1, s1, same);
  EXPECT_TRUE(same.segments_intersect);
  EXPECT_EQ(same.distance, -1.0);
  EXPECT_EQ(same.normal, Vector3d::UnitX());

  // Point against a segment, both ways, interior and beyond an end.
  const Capsuled seg{{0, 0, 0}, {2, 0, 0}, 0.1};
  const Capsuled mid{{0.5, 1, 0}, {0.5, 1, 0}, 0.2};
  const auto pm = hycol::capsule_distance(seg, mid);
  EXPECT_NEAR(pm.distance, 0.7, 1e-15);
  EXPECT_NEAR(pm.t1, 0.25, 1e-15);
  const auto mp = hycol::capsule_distance(mid, seg);
  EXPECT_NEAR(mp.distance, 0.7, 1e-15);
  EXPECT_NEAR(mp.t2, 0.25, 1e-15);
  EXPECT_LT((mp.normal - Vector3d(0, -1, 0)).norm(), 1e-15);
  const Capsuled beyond{{3, 0, 1}, {3, 0, 1}, 0.2};
  const auto pb = hycol::capsule_distance(seg, beyond);
  EXPECT_NEAR(pb.distance, std::sqrt(2.0) - 0.3, 1e-15);
  EXPECT_EQ(pb.t1, 1.0);

  // A 1e-20 m segment is a point; a point on a segment intersects it.
  const Capsuled tiny{{0.5, 1, 0}, {0.5, 1 + 1e-20, 0}, 0.2};
  EXPECT_NEAR(hycol::capsule_distance(seg, tiny).distance, 0.7, 1e-15);
  const Capsuled on{{0.5, 0, 0}, {0.5, 0, 0}, 0.2};
  const auto po = hycol::capsule_distance(seg, on);
  EXPECT_TRUE(po.segments_intersect);
  EXPECT_NEAR(po.distance, -0.3, 1e-15);
  EXPECT_NEAR(std::abs(po.normal.x()), 0.0, 1e-15);  // perpendicular to the segment
}

// Segment 2 sweeps past the end of segment 1 with parameter x (and away from
// it, so that d changes at first order): the closest point on segment 1
// switches from interior to the end point b.
CapsuleDistance<double> sweep(double x) {
  const Capsuled c1{{0, 0, 0}, {1, 0, 0}, 0.05};
  const Vector3d m(x, 0.3, 0.4 + 0.5 * x);
  const Vector3d dir = Vector3d(0.3, 1, 0.2).normalized();
  const Capsuled c2{m - 0.5 * dir, m + 0.5 * dir, 0.05};
  return hycol::capsule_distance(c1, c2);
}

TEST(CapsuleDistance, EndpointInteriorSwitchIsContinuousAndC1) {
  // Perpendicular case in closed form: d = 0.5 - r for x <= 1, then sqrt(0.25 + (x - 1)^2) - r.
  const Capsuled c1{{0, 0, 0}, {1, 0, 0}, 0.05};
  for (double x : {0.5, 0.999, 1.0, 1.001, 1.5}) {
    const Capsuled c2{{x, -1, 0.5}, {x, 1, 0.5}, 0.05};
    const auto cd = hycol::capsule_distance(c1, c2);
    const double expected = x <= 1 ? 0.4 : std::sqrt(0.25 + (x - 1) * (x - 1)) - 0.1;
    EXPECT_NEAR(cd.distance, expected, 1e-15) << x;
    EXPECT_NEAR(cd.t1, std::min(x, 1.0), 1e-15) << x;
  }

  // Skewed case: find the switch x* by bisection on the regime of t1.
  double lo = 0.5, hi = 2.0;
  ASSERT_LT(sweep(lo).t1, 1.0);
  ASSERT_EQ(sweep(hi).t1, 1.0);
  for (int i = 0; i < 100; ++i) {
    const double m = (lo + hi) / 2;
    (sweep(m).t1 < 1.0 ? lo : hi) = m;
  }
  const auto at = sweep(hi);
  for (double delta : {1e-4, 1e-6, 1e-8}) {
    const auto before = sweep(hi - delta), after = sweep(hi + delta);
    EXPECT_LT(before.t1, 1.0);
    EXPECT_EQ(after.t1, 1.0);
    // Continuous: distance and witness points move by O(delta).
    EXPECT_LT(std::abs(after.distance - before.distance), 4 * delta);
    EXPECT_LT((after.p1 - before.p1).norm(), 10 * delta);
    EXPECT_LT((after.p2 - before.p2).norm(), 10 * delta);
    // C1: the one-sided slopes agree to O(delta).
    const double left = (at.distance - before.distance) / delta;
    const double right = (after.distance - at.distance) / delta;
    EXPECT_NEAR(left, right, 10 * delta + 1e-7) << delta;
  }
  // The slope is not trivially zero here (d/dx of the distance).
  const double slope = (sweep(hi + 1e-6).distance - sweep(hi - 1e-6).distance) / 2e-6;
  EXPECT_GT(std::abs(slope), 1e-2);
}

TEST(CapsuleDistance, NearParallelBranchSwitchIsContinuousInDistance) {
  // Rotate segment 2 through exact parallelism (angles down to 0, both
  // signs): the distance stays within rounding of the closed form.
  const Capsuled c1{{0, 0, 0}, {1, 0, 0}, 0.05};
  for (double angle : {1e-3, 1e-6, 1e-9, 1e-12, 1e-14, 1e-15, 1e-16, 0.0, -1e-16, -1e-15, -1e-12, -1e-6}) {
    const Vector3d dir(std::cos(angle), std::sin(angle), 0);
    const Capsuled c2{Vector3d(0.2, 0, 0.3), Vector3d(0.2, 0, 0.3) + 0.5 * dir, 0.05};
    const auto cd = hycol::capsule_distance(c1, c2);
    expect_consistent(c1, c2, cd);
    EXPECT_NEAR(cd.distance, reference_distance(c1, c2), 1e-15) << angle;
    EXPECT_NEAR(cd.distance, 0.2, 0.5 * std::abs(angle) + 1e-15) << angle;
  }
}

}  // namespace
