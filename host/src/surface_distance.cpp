#include "hycol/surface_distance.hpp"

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "hycol/error.hpp"

namespace hycol {

namespace {

// nanoflann's dataset concept over an n x N column-major matrix.
struct ColumnCloud {
  const Eigen::MatrixXd* points;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points->cols()); }
  double kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return (*points)(static_cast<Eigen::Index>(dim), static_cast<Eigen::Index>(index));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, ColumnCloud>, ColumnCloud, -1,
                                                   std::size_t>;

}  // namespace

struct SurfaceDistance::Tree {
  ColumnCloud cloud;
  KdTree index;
  Tree(const Eigen::MatrixXd* points, int dim)
      : cloud{points}, index(dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

SurfaceDistance::SurfaceDistance(Eigen::MatrixXd points) : points_(std::move(points)) {
  if (points_.cols() == 0 || points_.rows() == 0) throw InputError("surface: no surface points");
  if (!points_.allFinite()) throw InputError("surface: surface points are not finite");
  tree_ = std::make_unique<Tree>(&points_, static_cast<int>(points_.rows()));
}

SurfaceDistance::~SurfaceDistance() = default;
// The tree refers to points_ through the cloud: a move must re-point it.
SurfaceDistance::SurfaceDistance(SurfaceDistance&& other) noexcept
    : points_(std::move(other.points_)), tree_(std::move(other.tree_)) {
  if (tree_) tree_->cloud.points = &points_;
}
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&& other) noexcept {
  points_ = std::move(other.points_);
  tree_ = std::move(other.tree_);
  if (tree_) tree_->cloud.points = &points_;
  return *this;
}

double SurfaceDistance::nearest(const double* q, Eigen::Index* witness) const {
  std::size_t index = 0;
  double squared = 0;
  tree_->index.knnSearch(q, 1, &index, &squared);
  if (witness) *witness = static_cast<Eigen::Index>(index);
  return std::sqrt(squared);
}

double SurfaceDistance::spacing(Eigen::Index k) const {
  std::size_t index[2] = {0, 0};
  double squared[2] = {0, 0};
  const std::size_t found = tree_->index.knnSearch(points_.col(k).data(), 2, index, squared);
  return found < 2 ? 0.0 : std::sqrt(squared[1]);
}

double nearest_brute_force(const Eigen::MatrixXd& points, const double* q, Eigen::Index* witness) {
  const Eigen::Map<const Eigen::VectorXd> x(q, points.rows());
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const double s = (points.col(k) - x).squaredNorm();
    if (s < best) {
      best = s;
      if (witness) *witness = k;
    }
  }
  return std::sqrt(best);
}

}  // namespace hycol
