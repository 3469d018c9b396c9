// Capsule distance Jacobian on Solo-12 against central finite differences.
//
// Capsules: Solo-12's published leg capsules in the link frames (upper leg
// r = 0.025 from (0, ±0.0165, 0) to (0, ±0.0165, -0.158); lower leg r = 0.015
// from (0, ±0.008, 0) to (0, ±0.008, -0.16); + for FL, HL, - for FR, HR), every
// pair of upper/lower legs of different legs (24 pairs), on random
// configurations in the sampling ranges. The finite difference of d is
// (d(q + h e_i) - d(q - h e_i)) / 2h through forward_kinematics + place +
// capsule_distance, h = 1e-6: truncation ~h^2 d''' and rounding ~1e-16 / h,
// both far below the 1e-5 bound away from the non-smooth set.
//
// The non-smooth set, detected explicitly per (configuration, pair) sample:
//  - intersecting: segments_intersect, or ||s2 - s1|| < 1e-4: d is the norm
//    of s2 - s1, a cone at zero, and its curvature ~1/||s2 - s1|| spoils the
//    finite difference near it;
//  - near parallel: |sin angle| < 1e-3: the closest points are
//    ill-conditioned and the distance is C1 only up to the parallel set;
//  - regime switch: for some joint i, t1 or t2 is within 1e-4 of 0 or 1 and
//    its regime (clamped at 0, interior, clamped at 1) differs between
//    q - h e_i, q and q + h e_i. d is C1 across such a switch but its second
//    derivative jumps, so the central difference is only O(h) accurate there.
// Skipped samples are counted; they must stay below 5% of the total (random
// configurations almost never land on the set: 0 of 4800 here). The detector
// itself is exercised by Solo12NonSmoothSetIsDetected on constructed samples:
// q = 0 (all legs parallel), switches and crossings found by bisection.
//
// ZeroDistanceMatchesWitnessPointVelocity checks J_d = n^T (J_p2 - J_p1)
// independently with hycol::point_jacobian at the witness point, on capsules
// whose radii are set so that they just touch (d = 0, p1 = p2).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hycol/capsule_jacobian.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace {

using hycol::test::sci;

using Eigen::Vector3d;
using hycol::Capsule;
using hycol::Data;
using hycol::Model;

struct LinkCapsule {
  int link;
  int leg;
  Capsule<double> capsule;  // in the link frame
};

std::vector<LinkCapsule> solo12_leg_capsules(const Model& model) {
  std::vector<LinkCapsule> out;
  const std::array<std::string, 4> legs = {"FL", "FR", "HL", "HR"};
  for (std::size_t leg = 0; leg < legs.size(); ++leg) {
    const double side = legs[leg][1] == 'L' ? 1.0 : -1.0;
    const int upper = model.link_index(legs[leg] + "_UPPER_LEG");
    const int lower = model.link_index(legs[leg] + "_LOWER_LEG");
    EXPECT_GE(upper, 0);
    EXPECT_GE(lower, 0);
    out.push_back({upper, static_cast<int>(leg), {{0, side * 0.0165, 0}, {0, side * 0.0165, -0.158}, 0.025}});
    out.push_back({lower, static_cast<int>(leg), {{0, side * 0.008, 0}, {0, side * 0.008, -0.16}, 0.015}});
  }
  return out;
}

hycol::CapsuleDistance<double> pair_distance(const Data& data, const LinkCapsule& c1, const LinkCapsule& c2) {
  return hycol::capsule_distance(hycol::place(c1.capsule, data.link_placement[static_cast<std::size_t>(c1.link)]),
                                 hycol::place(c2.capsule, data.link_placement[static_cast<std::size_t>(c2.link)]));
}

int regime(double t) { return t <= 0 ? 0 : (t >= 1 ? 2 : 1); }
bool near_end(double t, double margin) { return t < margin || t > 1 - margin; }

Eigen::VectorXd random_q(const Model& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const auto& r = model.sampling_range[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(r.lower, r.upper)(rng);
  }
  return q;
}

std::vector<std::pair<std::size_t, std::size_t>> leg_pairs(const std::vector<LinkCapsule>& capsules) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < capsules.size(); ++i)
    for (std::size_t j = i + 1; j < capsules.size(); ++j)
      if (capsules[i].leg != capsules[j].leg) pairs.emplace_back(i, j);
  return pairs;
}

enum class Status { Smooth, Intersect, Parallel, Switch };

struct Sample {
  Status status;
  hycol::CapsuleDistance<double> cd;
  Eigen::RowVectorXd jacobian, fd;
};

// Kinematics at q and q ± h e_i, and the detector of the non-smooth set
// described in the header.
class FiniteDifferences {
 public:
  static constexpr double h = 1e-6;
  static constexpr double margin = 1e-4;

  explicit FiniteDifferences(const Model& model)
      : model_(model),
        data_(model),
        plus_(static_cast<std::size_t>(model.nq()), Data(model)),
        minus_(static_cast<std::size_t>(model.nq()), Data(model)) {}

  void set(const Eigen::VectorXd& q) {
    hycol::forward_kinematics(model_, data_, q);
    for (int i = 0; i < model_.nq(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      hycol::forward_kinematics(model_, plus_[static_cast<std::size_t>(i)], qp);
      hycol::forward_kinematics(model_, minus_[static_cast<std::size_t>(i)], qm);
    }
  }
  const Data& data() const { return data_; }

  Sample sample(const LinkCapsule& c1, const LinkCapsule& c2) const {
    const int nq = model_.nq();
    Sample s{Status::Smooth, pair_distance(data_, c1, c2), Eigen::RowVectorXd(nq), Eigen::RowVectorXd(nq)};
    hycol::capsule_distance_jacobian(model_, data_, c1.link, c2.link, s.cd, s.jacobian);
    bool at_switch = false;
    for (int i = 0; i < nq; ++i) {
      const auto dp = pair_distance(plus_[static_cast<std::size_t>(i)], c1, c2);
      const auto dm = pair_distance(minus_[static_cast<std::size_t>(i)], c1, c2);
      s.fd[i] = (dp.distance - dm.distance) / (2 * h);
      const std::array<std::array<double, 3>, 2> ts = {{{s.cd.t1, dp.t1, dm.t1}, {s.cd.t2, dp.t2, dm.t2}}};
      for (const auto& [t, tp, tm] : ts)
        if (near_end(t, margin) && (regime(tp) != regime(tm) || regime(t) != regime(tp))) at_switch = true;
    }
    const Capsule<double> w1 = hycol::place(c1.capsule, data_.link_placement[static_cast<std::size_t>(c1.link)]);
    const Capsule<double> w2 = hycol::place(c2.capsule, data_.link_placement[static_cast<std::size_t>(c2.link)]);
    const Vector3d d1 = w1.b - w1.a, d2 = w2.b - w2.a;
    if (s.cd.segments_intersect || (s.cd.s2 - s.cd.s1).norm() < margin) {
      s.status = Status::Intersect;
    } else if (d1.cross(d2).norm() < 1e-3 * d1.norm() * d2.norm()) {
      s.status = Status::Parallel;
    } else if (at_switch) {
      s.status = Status::Switch;
    }
    return s;
  }

 private:
  const Model& model_;
  Data data_;
  std::vector<Data> plus_, minus_;
};

TEST(CapsuleJacobian, Solo12MatchesFiniteDifferences) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const Model& model = robot.model;
  const int nq = model.nq();
  const std::vector<LinkCapsule> capsules = solo12_leg_capsules(model);
  const auto pairs = leg_pairs(capsules);
  ASSERT_EQ(pairs.size(), 24u);

  std::mt19937_64 rng(3);
  FiniteDifferences fd(model);
  Eigen::RowVectorXd independent(nq);
  hycol::Matrix6Xd j1(6, nq), j2(6, nq);
  int total = 0, compared = 0, skip_intersect = 0, skip_parallel = 0, skip_switch = 0, clamped = 0, large = 0;
  double worst = 0, worst_independent = 0;
  for (int n = 0; n < 200; ++n) {
    fd.set(random_q(model, rng));
    for (const auto& [a, b] : pairs) {
      const LinkCapsule& c1 = capsules[a];
      const LinkCapsule& c2 = capsules[b];
      ++total;
      const Sample s = fd.sample(c1, c2);

      // Independent: n^T (v_p2 - v_p1) from point_jacobian of the witness points.
      hycol::point_jacobian(model, fd.data(), c1.link, s.cd.p1, j1);
      hycol::point_jacobian(model, fd.data(), c2.link, s.cd.p2, j2);
      independent = s.cd.normal.transpose() * (j2.topRows<3>() - j1.topRows<3>());
      worst_independent = std::max(worst_independent, (s.jacobian - independent).cwiseAbs().maxCoeff());
      ASSERT_LE((s.jacobian - independent).cwiseAbs().maxCoeff(), 1e-12);

      switch (s.status) {
        case Status::Intersect: ++skip_intersect; continue;
        case Status::Parallel: ++skip_parallel; continue;
        case Status::Switch: ++skip_switch; continue;
        case Status::Smooth: break;
      }
      ++compared;
      if (regime(s.cd.t1) != 1 || regime(s.cd.t2) != 1) ++clamped;
      if (s.jacobian.cwiseAbs().maxCoeff() > 0.05) ++large;
      const double err = (s.jacobian - s.fd).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      ASSERT_LE(err, 1e-5) << "sample " << n << " pair " << a << "," << b << " J " << s.jacobian << " fd " << s.fd;
    }
  }
  const int skipped = skip_intersect + skip_parallel + skip_switch;
  RecordProperty("samples", total);
  RecordProperty("compared", compared);
  RecordProperty("interior_witnesses", compared - clamped);
  RecordProperty("skipped_intersect", skip_intersect);
  RecordProperty("skipped_parallel", skip_parallel);
  RecordProperty("skipped_switch", skip_switch);
  RecordProperty("max_error", sci(worst));
  RecordProperty("max_error_point_jacobian", sci(worst_independent));
  EXPECT_GE(compared, 1000);
  EXPECT_LT(skipped, total / 20) << skip_intersect << " intersect, " << skip_parallel << " parallel, "
                                 << skip_switch << " switch of " << total;
  // Both regimes (end point and interior witness) and non-trivial rows are covered.
  EXPECT_GT(clamped, compared / 2);
  EXPECT_GT(compared - clamped, 100);
  EXPECT_GT(large, compared / 2);
}

// Bisection on q_i in [lo, hi] for the boundary of `inside` (true at lo, false at hi).
template <class F>
double bisect(Eigen::VectorXd& q, int i, double lo, double hi, F inside) {
  for (int k = 0; k < 60; ++k) {
    const double m = (lo + hi) / 2;
    q[i] = m;
    (inside(q) ? lo : hi) = m;
  }
  q[i] = lo;
  return lo;
}

TEST(CapsuleJacobian, Solo12NonSmoothSetIsDetected) {
  // Random sampling almost never lands on the non-smooth set, so it is
  // constructed here: the detector must flag it, and J_d behaves there as
  // docs/capsules.md says (C1 across a switch; one-sided at an intersection).
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const Model& model = robot.model;
  const int nq = model.nq();
  const std::vector<LinkCapsule> capsules = solo12_leg_capsules(model);
  const auto pairs = leg_pairs(capsules);
  FiniteDifferences fd(model);

  // q = 0: every leg hangs straight down, every segment pair is parallel.
  fd.set(Eigen::VectorXd::Zero(nq));
  for (const auto& [a, b] : pairs) EXPECT_EQ(fd.sample(capsules[a], capsules[b]).status, Status::Parallel);

  std::mt19937_64 rng(5);
  Data data(model);
  int switches = 0, intersections = 0;
  double worst_ratio = 0, worst_fd_at_switch = 0, worst_one_sided = 0;
  for (int n = 0; n < 10000 && (switches < 50 || intersections < 20); ++n) {
    Eigen::VectorXd q = random_q(model, rng);
    const auto& [a, b] = pairs[static_cast<std::size_t>(n) % pairs.size()];
    const LinkCapsule& c1 = capsules[a];
    const LinkCapsule& c2 = capsules[b];
    auto at = [&](const Eigen::VectorXd& x) {
      hycol::forward_kinematics(model, data, x);
      return pair_distance(data, c1, c2);
    };
    auto state = [&](const Eigen::VectorXd& x) {
      const auto cd = at(x);
      return std::array<int, 2>{regime(cd.t1), regime(cd.t2)};
    };
    // Which side of segment 1 (along d1 x d2) the closest point of segment 2 is on.
    auto side = [&](const Eigen::VectorXd& x) {
      const auto cd = at(x);
      const Capsule<double> w1 = hycol::place(c1.capsule, data.link_placement[static_cast<std::size_t>(c1.link)]);
      const Capsule<double> w2 = hycol::place(c2.capsule, data.link_placement[static_cast<std::size_t>(c2.link)]);
      return (cd.s2 - cd.s1).dot((w1.b - w1.a).cross(w2.b - w2.a)) > 0;
    };
    // Scan one joint of leg 1 over 1 rad in 0.02 rad steps for the segments
    // passing through each other (interior closest points, side flips), or
    // for a regime change of t1 or t2.
    const int i = 3 * c1.leg + static_cast<int>(rng() % 3);
    const double start = q[i];
    for (double x = start; x < start + 1; x += 0.02) {
      Eigen::VectorXd qa = q, qb = q;
      qa[i] = x;
      qb[i] = x + 0.02;
      const auto ca = at(qa), cb = at(qb);
      const bool interior = regime(ca.t1) == 1 && regime(ca.t2) == 1 && regime(cb.t1) == 1 && regime(cb.t2) == 1;
      if (interior && ca.distance < 0 && side(qa) != side(qb)) {
        const bool s0 = side(qa);
        Eigen::VectorXd qs = qa;
        bisect(qs, i, x, x + 0.02, [&](const Eigen::VectorXd& y) { return side(y) == s0; });
        fd.set(qs);
        const Sample s = fd.sample(c1, c2);
        if (s.status == Status::Parallel) break;
        EXPECT_EQ(s.status, Status::Intersect);
        // J_d uses the fallback normal d1 x d2: it is the derivative of d on
        // the side where s2 - s1 points along that normal.
        Eigen::VectorXd qp = qs, qm = qs;
        qp[i] += 1e-6;
        qm[i] -= 1e-6;
        const double d0 = at(qs).distance, dp = at(qp).distance, dm = at(qm).distance;
        const double one_sided = side(qp) ? (dp - d0) / 1e-6 : (d0 - dm) / 1e-6;
        worst_one_sided = std::max(worst_one_sided, std::abs(s.jacobian[i] - one_sided));
        EXPECT_GT(std::abs(s.jacobian[i]), 1e-3);
        ++intersections;
        break;
      }
      if (switches < 50 && state(qa) != state(qb) && !ca.segments_intersect && !cb.segments_intersect) {
        const auto s0 = state(qa);
        Eigen::VectorXd qs = qa;
        bisect(qs, i, x, x + 0.02, [&](const Eigen::VectorXd& y) { return state(y) == s0; });
        fd.set(qs);
        const Sample s = fd.sample(c1, c2);
        if (s.status == Status::Parallel || s.status == Status::Intersect) break;
        EXPECT_EQ(s.status, Status::Switch);
        worst_fd_at_switch = std::max(worst_fd_at_switch, (s.jacobian - s.fd).cwiseAbs().maxCoeff());
        // C1: the jump of J_d between q* - delta and q* + delta shrinks
        // linearly with delta (a discontinuous J_d would not shrink).
        double jump[2];
        for (int k = 0; k < 2; ++k) {
          const double delta = k == 0 ? 1e-7 : 1e-9;
          Eigen::VectorXd qm = qs, qp = qs;
          qm[i] -= delta;
          qp[i] += delta;
          EXPECT_NE(state(qm), state(qp));
          Eigen::RowVectorXd jm(nq), jp(nq);
          hycol::forward_kinematics(model, data, qm);
          hycol::capsule_distance_jacobian(model, data, c1.link, c2.link, pair_distance(data, c1, c2), jm);
          hycol::forward_kinematics(model, data, qp);
          hycol::capsule_distance_jacobian(model, data, c1.link, c2.link, pair_distance(data, c1, c2), jp);
          jump[k] = (jp - jm).cwiseAbs().maxCoeff();
        }
        EXPECT_LE(jump[1], 0.02 * jump[0] + 1e-13) << jump[0] << " " << jump[1];
        worst_ratio = std::max(worst_ratio, jump[1] / std::max(jump[0], 1e-300));
        ++switches;
        break;
      }
    }
  }
  RecordProperty("switches", switches);
  RecordProperty("intersections", intersections);
  RecordProperty("max_jump_ratio_1e-9_over_1e-7", sci(worst_ratio));
  RecordProperty("max_fd_error_at_switch", sci(worst_fd_at_switch));
  RecordProperty("max_one_sided_error", sci(worst_one_sided));
  EXPECT_GE(switches, 50);
  EXPECT_GE(intersections, 10);
  EXPECT_LE(worst_one_sided, 1e-5);
}

TEST(CapsuleJacobian, ZeroDistanceMatchesWitnessPointVelocity) {
  // Radii changed so that the capsules just touch (d = 0, p1 = p2): the
  // closest points and normal, hence J_d, do not depend on the radii, and J_d
  // is the normal velocity of the common witness point seen from each link.
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const Model& model = robot.model;
  const int nq = model.nq();
  const std::vector<LinkCapsule> capsules = solo12_leg_capsules(model);
  std::mt19937_64 rng(4);
  Data data(model);
  Eigen::RowVectorXd row(nq), touching_row(nq);
  hycol::Matrix6Xd j1(6, nq), j2(6, nq);
  int checked = 0;
  for (int n = 0; n < 100; ++n) {
    hycol::forward_kinematics(model, data, random_q(model, rng));
    for (std::size_t a = 0; a < capsules.size(); ++a) {
      for (std::size_t b = 0; b < capsules.size(); ++b) {
        if (capsules[a].leg == capsules[b].leg) continue;
        const LinkCapsule& c1 = capsules[a];
        const LinkCapsule& c2 = capsules[b];
        Capsule<double> w1 = hycol::place(c1.capsule, data.link_placement[static_cast<std::size_t>(c1.link)]);
        Capsule<double> w2 = hycol::place(c2.capsule, data.link_placement[static_cast<std::size_t>(c2.link)]);
        const auto cd = hycol::capsule_distance(w1, w2);
        if (cd.segments_intersect) continue;
        hycol::capsule_distance_jacobian(model, data, c1.link, c2.link, cd, row);
        const double gap = (cd.s2 - cd.s1).norm();
        w1.radius = w2.radius = gap / 2;
        const auto touching = hycol::capsule_distance(w1, w2);
        ASSERT_FALSE(touching.segments_intersect);
        ASSERT_LE(std::abs(touching.distance), 1e-15);
        ASSERT_LE((touching.p1 - touching.p2).norm(), 1e-15);
        ASSERT_EQ(touching.normal, cd.normal);
        hycol::capsule_distance_jacobian(model, data, c1.link, c2.link, touching, touching_row);
        ASSERT_LE((touching_row - row).cwiseAbs().maxCoeff(), 1e-12);
        hycol::point_jacobian(model, data, c1.link, touching.p1, j1);
        hycol::point_jacobian(model, data, c2.link, touching.p1, j2);
        const Eigen::RowVectorXd velocity = touching.normal.transpose() * (j2.topRows<3>() - j1.topRows<3>());
        ASSERT_LE((touching_row - velocity).cwiseAbs().maxCoeff(), 1e-12);
        // Only the two legs' joints can appear in the row.
        for (int i = 0; i < nq; ++i) {
          const bool moves = model.moves[static_cast<std::size_t>(c1.link)][static_cast<std::size_t>(i)] ||
                             model.moves[static_cast<std::size_t>(c2.link)][static_cast<std::size_t>(i)];
          if (!moves) {
            ASSERT_EQ(touching_row[i], 0.0);
          }
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 4000);
}

TEST(CapsuleJacobian, PlaceTransformsBothEnds) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  x.translation() = Vector3d(0.1, -0.2, 0.3);
  const Capsule<double> c{{0, 0.0165, 0}, {0, 0.0165, -0.158}, 0.025};
  const Capsule<double> w = hycol::place(c, x);
  EXPECT_LT((w.a - (x.linear() * c.a + x.translation())).norm(), 1e-15);
  EXPECT_LT((w.b - (x.linear() * c.b + x.translation())).norm(), 1e-15);
  EXPECT_EQ(w.radius, 0.025);
  EXPECT_NEAR((w.b - w.a).norm(), 0.158, 1e-15);
}

}  // namespace
