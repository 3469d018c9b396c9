// Templated implementation of capsule_distance.hpp (included at its end).
//
// Written to be mirrored line by line in the C firmware: no heap, no
// recursion, no exceptions, a fixed sequence of branches. Every threshold is
// relative to the scalar's epsilon (eps = std::numeric_limits<S>::epsilon()):
//
//   point segment     |d|^2 <= eps^2 |d_other|^2, or |d|^2 <= sqrt(min)/eps
//                     (~7e-139 m^2 in double, ~9e-13 m^2 in float): the
//                     floor keeps every product below away from underflow.
//   parallel          |d1 x d2| <= 8 eps |d1| |d2| (sin angle <= 8 eps).
//   intersecting      ||s2 - s1|| <= 4 eps * scale (scale = largest endpoint
//                     coordinate) or <= sqrt(min): the direction s2 - s1 is
//                     rounding noise and the fallback normal is used.
//
// Segment closest points (Ericson, Real-Time Collision Detection, 5.1.9), with
// two changes for near-parallel segments:
//  - the unclamped line-line parameter is computed from cross products,
//    t1 = ((q0 - p0) x d2).(d1 x d2) / |d1 x d2|^2, whose rounding error grows
//    like eps / sin(angle) instead of eps / sin(angle)^2 for the textbook
//    (b f - c e) / (a e - b^2). The result then goes through Ericson's clamping
//    (clamp t1, t2 from t1; if t2 is clamped, t1 from t2, clamped).
//  - exactly (sin <= 8 eps) parallel segments take the deterministic middle of
//    their overlap: t1 is the midpoint of [0, 1] intersected with the
//    projection of segment 2 on segment 1 (clamped to the nearest end when
//    they do not overlap), t2 the projection of s1 on segment 2. Every pair
//    of the overlap is a closest pair, so the distance is exact; the midpoint
//    moves continuously while the segments slide along each other. On either
//    side of the 8 eps threshold the distances differ by O(eps * length), so
//    d is continuous across the branch switch; the witness points are not
//    (they cannot be: near-parallel closest points depend on the sign of the
//    tiny angle).
//
// Fallback normal when the segments intersect: the normalised d1 x d2 when
// sin(angle) > sqrt(eps); otherwise the unit vector u x e_k / |u x e_k|,
// u = d1 (or d2 if segment 1 is a point), e_k the coordinate axis of the
// smallest |u_k| (lowest k on ties); (1, 0, 0) if both segments are points.
#pragma once

#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <limits>

namespace hycol {
namespace capsule_detail {

template <class S>
inline S clamp01(S x) {
  return x < S(0) ? S(0) : (x > S(1) ? S(1) : x);
}

// Squared-length floor under which a segment is a point (see the header comment).
template <class S>
inline S tiny_squared_length() {
  return std::sqrt(std::numeric_limits<S>::min()) / std::numeric_limits<S>::epsilon();
}

// The unit vector u x e_k / |u x e_k| with e_k the axis of the smallest |u_k|.
template <class S>
Eigen::Matrix<S, 3, 1> perpendicular(const Eigen::Matrix<S, 3, 1>& u) {
  int k = 0;
  if (std::abs(u[1]) < std::abs(u[k])) k = 1;
  if (std::abs(u[2]) < std::abs(u[k])) k = 2;
  const Eigen::Matrix<S, 3, 1> v = u.cross(Eigen::Matrix<S, 3, 1>::Unit(k));
  return v / v.norm();
}

}  // namespace capsule_detail

template <class S>
SegmentClosestPoints<S> closest_points_segments(const Eigen::Matrix<S, 3, 1>& p0, const Eigen::Matrix<S, 3, 1>& p1,
                                                const Eigen::Matrix<S, 3, 1>& q0, const Eigen::Matrix<S, 3, 1>& q1) {
  using V = Eigen::Matrix<S, 3, 1>;
  using capsule_detail::clamp01;
  const S eps = std::numeric_limits<S>::epsilon();
  const S tiny = capsule_detail::tiny_squared_length<S>();
  const S parallel = S(8) * eps;

  const V d1 = p1 - p0;
  const V d2 = q1 - q0;
  const V r = p0 - q0;
  const S a = d1.dot(d1);
  const S e = d2.dot(d2);
  const bool point1 = a <= tiny || a <= eps * eps * e;
  const bool point2 = e <= tiny || e <= eps * eps * a;

  S t1 = 0;
  S t2 = 0;
  if (point1 && point2) {
    // Both points: t1 = t2 = 0.
  } else if (point1) {
    t2 = clamp01(d2.dot(r) / e);  // p0 projected on segment 2
  } else if (point2) {
    t1 = clamp01(-d1.dot(r) / a);  // q0 projected on segment 1
  } else {
    const S b = d1.dot(d2);
    const S c = d1.dot(r);
    const S f = d2.dot(r);
    const V n = d1.cross(d2);
    const S nn = n.dot(n);
    if (nn > parallel * parallel * a * e) {
      // Closest points of the lines, then Ericson's clamping.
      t1 = clamp01((-r).cross(d2).dot(n) / nn);
      t2 = (b * t1 + f) / e;
      if (t2 < S(0)) {
        t2 = 0;
        t1 = clamp01(-c / a);
      } else if (t2 > S(1)) {
        t2 = 1;
        t1 = clamp01((b - c) / a);
      }
    } else {
      // Parallel: middle of the overlap of [0, 1] with segment 2 projected on segment 1.
      const S u0 = -c / a;       // q0 projected on line 1
      const S u1 = (b - c) / a;  // q1 projected on line 1
      const S lo = u0 < u1 ? u0 : u1;
      const S hi = u0 < u1 ? u1 : u0;
      const S from = lo > S(0) ? lo : S(0);
      const S to = hi < S(1) ? hi : S(1);
      t1 = clamp01((from + to) / S(2));
      t2 = clamp01((b * t1 + f) / e);
    }
  }
  SegmentClosestPoints<S> out;
  out.s1 = p0 + t1 * d1;
  out.s2 = q0 + t2 * d2;
  out.t1 = t1;
  out.t2 = t2;
  return out;
}

template <class S>
CapsuleDistance<S> capsule_distance(const Capsule<S>& c1, const Capsule<S>& c2) {
  using V = Eigen::Matrix<S, 3, 1>;
  const S eps = std::numeric_limits<S>::epsilon();
  const SegmentClosestPoints<S> cp = closest_points_segments<S>(c1.a, c1.b, c2.a, c2.b);

  CapsuleDistance<S> out;
  out.s1 = cp.s1;
  out.s2 = cp.s2;
  out.t1 = cp.t1;
  out.t2 = cp.t2;
  const V diff = cp.s2 - cp.s1;
  const S dist = diff.norm();
  S scale = c1.a.cwiseAbs().maxCoeff();
  scale = std::fmax(scale, c1.b.cwiseAbs().maxCoeff());
  scale = std::fmax(scale, c2.a.cwiseAbs().maxCoeff());
  scale = std::fmax(scale, c2.b.cwiseAbs().maxCoeff());
  const S threshold = std::fmax(S(4) * eps * scale, std::sqrt(std::numeric_limits<S>::min()));
  if (dist > threshold) {
    out.normal = diff / dist;
    out.segments_intersect = false;
  } else {
    const V d1 = c1.b - c1.a;
    const V d2 = c2.b - c2.a;
    const S a = d1.dot(d1);
    const S e = d2.dot(d2);
    const S tiny = capsule_detail::tiny_squared_length<S>();
    const V x = d1.cross(d2);
    const S xx = x.dot(x);
    if (a > tiny && e > tiny && xx > eps * a * e) {
      out.normal = x / std::sqrt(xx);
    } else if (a > tiny) {
      out.normal = capsule_detail::perpendicular<S>(d1);
    } else if (e > tiny) {
      out.normal = capsule_detail::perpendicular<S>(d2);
    } else {
      out.normal = V::UnitX();
    }
    out.segments_intersect = true;
  }
  out.distance = dist - (c1.radius + c2.radius);
  out.p1 = out.s1 + c1.radius * out.normal;
  out.p2 = out.s2 - c2.radius * out.normal;
  return out;
}

// Instantiated once, in capsule_distance.cpp.
extern template SegmentClosestPoints<double> closest_points_segments<double>(const Eigen::Vector3d&,
                                                                             const Eigen::Vector3d&,
                                                                             const Eigen::Vector3d&,
                                                                             const Eigen::Vector3d&);
extern template SegmentClosestPoints<float> closest_points_segments<float>(const Eigen::Vector3f&,
                                                                           const Eigen::Vector3f&,
                                                                           const Eigen::Vector3f&,
                                                                           const Eigen::Vector3f&);
extern template CapsuleDistance<double> capsule_distance<double>(const Capsule<double>&, const Capsule<double>&);
extern template CapsuleDistance<float> capsule_distance<float>(const Capsule<float>&, const Capsule<float>&);

}  // namespace hycol
