// A capsule: the points within `radius` of the segment [a, b].
#pragma once

#include <Eigen/Core>

namespace hycol {

template <class S>
struct Capsule {
  Eigen::Matrix<S, 3, 1> a;
  Eigen::Matrix<S, 3, 1> b;
  S radius;
};

}  // namespace hycol
