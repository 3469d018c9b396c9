// Capsule distance, witness points and distance Jacobian: the double-precision
// reference that the firmware (float and fixed point) is checked against.
//
// Templated on the scalar so that a float instantiation reproduces what the
// MCU computes.
//
// Conventions (see docs/capsules.md):
//   s1, s2   closest points of the two segments (s1 on capsule 1's segment)
//   n        unit vector from s1 to s2
//   d        ||s2 - s1|| - (r1 + r2); negative when the capsules overlap
//   p1, p2   witness points: p1 = s1 + r1 n on capsule 1, p2 = s2 - r2 n on capsule 2
//   J_d      1 x nq row, d(d)/dq = n^T (J_p2 - J_p1), J_p = J_lin - [p - o]x J_ang
//            for a point p fixed to a frame with origin o (paper eq. 2-3).
// When the segments intersect (||s2 - s1|| = 0, d = -(r1 + r2)) n is not
// defined by the points; a fixed fallback is used (documented with the code)
// so that d, the witness points and J_d stay finite.
#pragma once

#include <Eigen/Core>

#include "hycol/capsule.hpp"

namespace hycol {

template <class S>
struct SegmentClosestPoints {
  Eigen::Matrix<S, 3, 1> s1, s2;  // closest points
  S t1, t2;                       // s1 = p0 + t1 (p1 - p0), t in [0, 1]
};

// Closest points of segments [p0, p1] and [q0, q1]; robust for parallel,
// intersecting and degenerate (zero-length) segments.
template <class S>
SegmentClosestPoints<S> closest_points_segments(const Eigen::Matrix<S, 3, 1>& p0, const Eigen::Matrix<S, 3, 1>& p1,
                                                const Eigen::Matrix<S, 3, 1>& q0, const Eigen::Matrix<S, 3, 1>& q1);

template <class S>
struct CapsuleDistance {
  S distance;
  Eigen::Matrix<S, 3, 1> s1, s2;  // closest points of the segments
  Eigen::Matrix<S, 3, 1> normal;  // unit, from s1 to s2 (fallback when they coincide)
  Eigen::Matrix<S, 3, 1> p1, p2;  // witness points on the two surfaces
  S t1, t2;                       // segment parameters of s1, s2
  bool segments_intersect;        // the fallback normal was used
};

// Both capsules in the same frame (world).
template <class S>
CapsuleDistance<S> capsule_distance(const Capsule<S>& c1, const Capsule<S>& c2);

}  // namespace hycol

#include "hycol/capsule_distance_impl.hpp"
