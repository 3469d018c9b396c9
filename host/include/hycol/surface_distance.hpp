// Exact distance from a configuration to the sampled collision surface S:
// nearest neighbour over the surface points and their ±2π images in a k-d
// tree (nanoflann). Built once, then queried from any number of threads.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace hycol {

class SurfaceDistance {
 public:
  // points: n_R x N (points on S and, for periodic joints, their images).
  explicit SurfaceDistance(Eigen::MatrixXd points);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  int dimension() const { return static_cast<int>(points_.rows()); }
  Eigen::Index size() const { return points_.cols(); }
  const Eigen::MatrixXd& points() const { return points_; }

  // Unsigned distance ||q − q_w|| to the nearest point; its index in `witness`.
  double nearest(const double* q, Eigen::Index* witness) const;
  // Distance from point k to the nearest other point (sampling density).
  double spacing(Eigen::Index k) const;

 private:
  struct Tree;
  Eigen::MatrixXd points_;
  std::unique_ptr<Tree> tree_;
};

// The same by exhaustive search (tests and tiny sets).
double nearest_brute_force(const Eigen::MatrixXd& points, const double* q, Eigen::Index* witness);

}  // namespace hycol
