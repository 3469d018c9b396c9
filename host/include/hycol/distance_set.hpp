// Labelled configurations of a pair's joint subspace: q_R, the signed
// distance d_S(q_R) to the sampled collision surface and the witness q_w (the
// nearest surface point, possibly a ±2π image). The gradient of d_S is
// (q_R − q_w) / d_S, for free (d_S > 0) and colliding (d_S < 0) points alike.
#pragma once

#include <Eigen/Core>

namespace hycol {

struct DistanceSet {
  Eigen::MatrixXd q;        // n_R x M
  Eigen::VectorXd d;        // M, signed: > 0 free, < 0 colliding (FCL on the meshes)
  Eigen::MatrixXd witness;  // n_R x M

  Eigen::Index size() const { return d.size(); }
  int dimension() const { return static_cast<int>(q.rows()); }
  bool colliding(Eigen::Index k) const { return d[k] < 0; }
  Eigen::VectorXd gradient(Eigen::Index k) const { return (q.col(k) - witness.col(k)) / d[k]; }
};

// d_S sampled on a regular grid over the whole range (for the Fourier
// baseline and the pictures): resolution[i] nodes along joint i, node j at
// lower[i] + j * (upper[i] - lower[i]) / resolution[i] (periodic joints: the
// upper border is the lower one), values with joint 0 varying fastest.
struct DistanceGrid {
  Eigen::VectorXd lower, upper;
  Eigen::VectorXi resolution;
  Eigen::VectorXd values;
  Eigen::VectorXd node(Eigen::Index flat) const {
    Eigen::VectorXd q(lower.size());
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      const Eigen::Index j = flat % resolution[i];
      flat /= resolution[i];
      q[i] = lower[i] + static_cast<double>(j) * (upper[i] - lower[i]) / resolution[i];
    }
    return q;
  }
};

}  // namespace hycol
