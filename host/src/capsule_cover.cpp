// Several capsules for one body (see capsule_cover.hpp for what is contained).
//
// Why a local search from slab starts and not a global optimiser over the
// 7·count variables: the containment of a piece is "inside one of the
// capsules", a disjunction, so the problem is a clustering one; with the
// clusters fixed, each capsule is fit_capsule's convex-ish least-volume
// problem, which is solved well. Flat bodies are covered best by capsules
// lying side by side along their length, which k-means-like starts from the
// centres do not find (they cut the body across); slabs along every principal
// axis and their products include those.
#include "hycol/capsule_cover.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <variant>

#include "hycol/error.hpp"

namespace hycol {
namespace {

BodyPiece make_piece(std::vector<BodyPoint> balls) {
  BodyPiece p;
  p.balls = std::move(balls);
  for (const BodyPoint& b : p.balls) p.centre += b.p;
  p.centre /= static_cast<double>(p.balls.size());
  return p;
}

void add_triangle_pieces(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double max_edge,
                         std::vector<BodyPiece>& out) {
  std::vector<std::array<Eigen::Vector3d, 3>> stack{{a, b, c}};
  while (!stack.empty()) {
    const std::array<Eigen::Vector3d, 3> t = stack.back();
    stack.pop_back();
    int longest = 0;
    double length = 0;
    for (int e = 0; e < 3; ++e) {
      const double l = (t[static_cast<std::size_t>((e + 1) % 3)] - t[static_cast<std::size_t>(e)]).norm();
      if (l > length) {
        length = l;
        longest = e;
      }
    }
    if (length <= max_edge) {
      out.push_back(make_piece({{t[0], 0.0}, {t[1], 0.0}, {t[2], 0.0}}));
      continue;
    }
    // Split the longest edge at its midpoint: the two halves are the triangle.
    const auto i = static_cast<std::size_t>(longest), j = static_cast<std::size_t>((longest + 1) % 3),
               k = static_cast<std::size_t>((longest + 2) % 3);
    const Eigen::Vector3d m = 0.5 * (t[i] + t[j]);
    stack.push_back({t[i], m, t[k]});
    stack.push_back({m, t[j], t[k]});
  }
}

int cells(double size, double max_edge) { return std::max(1, static_cast<int>(std::ceil(size / max_edge - 1e-9))); }

// Principal axes of the pieces' centres (columns, largest spread first).
Eigen::Matrix3d principal_axes(const std::vector<BodyPiece>& pieces, Eigen::Vector3d* mean) {
  *mean = Eigen::Vector3d::Zero();
  for (const BodyPiece& p : pieces) *mean += p.centre;
  *mean /= static_cast<double>(pieces.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const BodyPiece& p : pieces) cov += (p.centre - *mean) * (p.centre - *mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k) axes.col(k) = eig.eigenvectors().col(2 - k);
  return axes;
}

// Every (n0, n1, n2) with n0 n1 n2 = count.
std::vector<std::array<std::size_t, 3>> slab_counts(std::size_t count) {
  std::vector<std::array<std::size_t, 3>> out;
  for (std::size_t n0 = 1; n0 <= count; ++n0)
    for (std::size_t n1 = 1; n0 * n1 <= count; ++n1)
      if (count % (n0 * n1) == 0) out.push_back({n0, n1, count / (n0 * n1)});
  return out;
}

std::vector<std::size_t> slab_assignment(const std::vector<BodyPiece>& pieces, const Eigen::Matrix3d& axes,
                                         const Eigen::Vector3d& mean, const std::array<std::size_t, 3>& n) {
  std::array<double, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (const BodyPiece& p : pieces)
    for (int k = 0; k < 3; ++k) {
      const double s = (p.centre - mean).dot(axes.col(k));
      lo[static_cast<std::size_t>(k)] = std::min(lo[static_cast<std::size_t>(k)], s);
      hi[static_cast<std::size_t>(k)] = std::max(hi[static_cast<std::size_t>(k)], s);
    }
  std::vector<std::size_t> cluster(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    std::size_t index = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double s = (pieces[i].centre - mean).dot(axes.col(static_cast<int>(k)));
      const double width = hi[k] - lo[k];
      std::size_t slab = width > 0 ? static_cast<std::size_t>((s - lo[k]) / width * static_cast<double>(n[k])) : 0;
      slab = std::min(slab, n[k] - 1);
      index = index * n[k] + slab;
    }
    cluster[i] = index;
  }
  return cluster;
}

// The least-volume capsule of each non-empty cluster; clusters that end up
// empty are dropped (the cover then has fewer capsules).
CapsuleCover fit_clusters(const std::vector<BodyPiece>& pieces, const std::vector<std::size_t>& cluster,
                          std::size_t count, const CapsuleFitOptions& options) {
  CapsuleCover cover;
  for (std::size_t c = 0; c < count; ++c) {
    std::vector<BodyPoint> balls;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (cluster[i] == c) balls.insert(balls.end(), pieces[i].balls.begin(), pieces[i].balls.end());
    if (balls.empty()) continue;
    const CapsuleFit fit = fit_capsule(balls, options);
    cover.capsules.push_back(fit.capsule);
    cover.volume += fit.volume;
  }
  return cover;
}

}  // namespace

std::vector<BodyPiece> body_pieces(const Model& model, const Body& body, double max_edge) {
  if (!(max_edge > 0)) throw RuntimeFailure("capsule cover: max_edge must be positive");
  std::vector<BodyPiece> out;
  for (std::size_t e = 0; e < body.elements.size(); ++e) {
    const CollisionElement& element = model.collision[static_cast<std::size_t>(body.elements[e])];
    const Eigen::Isometry3d& placement = body.element_placement[e];
    if (const auto* mesh = std::get_if<Mesh>(&element.shape)) {
      if (!mesh->data) continue;
      const TriangleMesh& m = *mesh->data;
      for (const auto& t : m.triangles)
        add_triangle_pieces(placement * m.vertices[t[0]], placement * m.vertices[t[1]], placement * m.vertices[t[2]],
                            max_edge, out);
    } else if (const auto* box = std::get_if<Box>(&element.shape)) {
      const int n[3] = {cells(box->size.x(), max_edge), cells(box->size.y(), max_edge), cells(box->size.z(), max_edge)};
      for (int i = 0; i < n[0]; ++i)
        for (int j = 0; j < n[1]; ++j)
          for (int k = 0; k < n[2]; ++k) {
            std::vector<BodyPoint> corners;
            for (int c = 0; c < 8; ++c) {
              const Eigen::Vector3d f((i + (c & 1 ? 1 : 0)) / static_cast<double>(n[0]) - 0.5,
                                      (j + (c & 2 ? 1 : 0)) / static_cast<double>(n[1]) - 0.5,
                                      (k + (c & 4 ? 1 : 0)) / static_cast<double>(n[2]) - 0.5);
              corners.push_back({placement * Eigen::Vector3d(f.cwiseProduct(box->size)), 0.0});
            }
            out.push_back(make_piece(std::move(corners)));
          }
    } else if (const auto* sphere = std::get_if<Sphere>(&element.shape)) {
      out.push_back(make_piece({{placement.translation(), sphere->radius}}));
    } else if (const auto* cylinder = std::get_if<Cylinder>(&element.shape)) {
      // Slices along the axis, each the hull of its two rims.
      const int slices = cells(cylinder->length, max_edge);
      for (int s = 0; s < slices; ++s) {
        std::vector<BodyPoint> rims;
        for (int end = 0; end < 2; ++end)
          add_cylinder_rim(*cylinder, placement, cylinder->length * ((s + end) / static_cast<double>(slices) - 0.5), rims);
        out.push_back(make_piece(std::move(rims)));
      }
    }
  }
  return out;
}

double cover_excess(const std::vector<Capsule<double>>& cover, const std::vector<BodyPiece>& pieces) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const BodyPiece& p : pieces) {
    double best = std::numeric_limits<double>::infinity();
    for (const Capsule<double>& c : cover) best = std::min(best, containment_excess(c, p.balls));
    worst = std::max(worst, best);
  }
  return worst;
}

CapsuleCover fit_capsule_cover(const std::vector<BodyPiece>& pieces, std::size_t count,
                               const CapsuleCoverOptions& options) {
  if (pieces.empty()) throw RuntimeFailure("capsule cover: no geometry");
  if (count == 0) throw RuntimeFailure("capsule cover: needs at least one capsule");
  Eigen::Vector3d mean;
  const Eigen::Matrix3d axes = principal_axes(pieces, &mean);
  CapsuleCover best;
  best.volume = std::numeric_limits<double>::infinity();
  for (const auto& n : slab_counts(count)) {
    std::vector<std::size_t> cluster = slab_assignment(pieces, axes, mean, n);
    for (unsigned round = 0; round <= options.iterations; ++round) {
      const CapsuleCover cover = fit_clusters(pieces, cluster, count, options.fit);
      if (cover.volume < best.volume) best = cover;
      // Each piece to the capsule that needs to grow least for it (ties: the first).
      std::vector<std::size_t> next(pieces.size());
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        double least = std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < cover.capsules.size(); ++c) {
          const double e = containment_excess(cover.capsules[c], pieces[i].balls);
          if (e < least) {
            least = e;
            next[i] = c;
          }
        }
      }
      if (next == cluster) break;
      cluster = std::move(next);
    }
  }
  const double excess = cover_excess(best.capsules, pieces);
  if (excess > options.fit.tolerance) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, "capsule cover: the cover misses the geometry by %.3g m", excess);
    throw RuntimeFailure(buffer);
  }
  return best;
}

}  // namespace hycol
