#include "hycol/conservative_offset.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <queue>
#include <thread>

#include "hycol/error.hpp"
#include "hycol/parallel.hpp"

namespace hycol {

namespace {

// Rows in fixed blocks, whichever thread takes a block, combined in block
// order: the same result (sums included) for any thread count.
template <class T, class F, class Combine>
T reduce_rows(unsigned threads, Eigen::Index rows, T init, const F& f, const Combine& combine) {
  constexpr Eigen::Index kBlock = 8192;
  const Eigen::Index blocks = std::max<Eigen::Index>(1, (rows + kBlock - 1) / kBlock);
  std::vector<T> part(static_cast<std::size_t>(blocks), init);
  const unsigned t = thread_count(threads, static_cast<std::uint64_t>(blocks));
  std::atomic<Eigen::Index> next{0};
  auto work = [&] {
    for (Eigen::Index b; (b = next++) < blocks;)
      part[static_cast<std::size_t>(b)] = f(b * kBlock, std::min(rows, (b + 1) * kBlock));
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  T r = init;
  for (const T& p : part) r = combine(r, p);
  return r;
}

struct CertBox {
  Eigen::VectorXd center;
  double half_width = 0;       // per coordinate
  double bound = 0;            // upper bound of d̂ on the box
  std::uint64_t id = 0;        // creation order: ties in the queue break on it
};
struct CertBoxOrder {
  bool operator()(const CertBox& a, const CertBox& b) const { return a.bound != b.bound ? a.bound < b.bound : a.id > b.id; }
};

}  // namespace

double empirical_offset(const DistanceModel& model, const DistanceSet& set, unsigned threads) {
  const double worst = reduce_rows(
      threads, set.size(), -std::numeric_limits<double>::infinity(),
      [&](Eigen::Index begin, Eigen::Index end) {
        double m = -std::numeric_limits<double>::infinity();
        for (Eigen::Index k = begin; k < end; ++k)
          if (set.colliding(k)) m = std::max(m, model.evaluate(set.q.col(k).data(), nullptr));
        return m;
      },
      [](double a, double b) { return std::max(a, b); });
  return std::max(0.0, worst);
}

Classification classify(const DistanceModel& model, const DistanceSet& set, double offset, unsigned threads) {
  return reduce_rows(
      threads, set.size(), Classification{},
      [&](Eigen::Index begin, Eigen::Index end) {
        Classification c;
        for (Eigen::Index k = begin; k < end; ++k) {
          const bool predicted_free = model.evaluate(set.q.col(k).data(), nullptr) - offset > 0;
          if (set.colliding(k)) {
            ++c.colliding;
            c.false_negatives += predicted_free;
          } else {
            ++c.free;
            c.false_positives += !predicted_free;
          }
        }
        return c;
      },
      [](Classification a, const Classification& b) {
        a.false_negatives += b.false_negatives;
        a.false_positives += b.false_positives;
        a.free += b.free;
        a.colliding += b.colliding;
        return a;
      });
}

OffsetMetrics offset_metrics(const DistanceModel& model, const DistanceSet& validation, const DistanceSet& test,
                             unsigned threads) {
  OffsetMetrics m;
  struct Errors {
    double squared = 0, max = 0, max_near = 0;
  };
  const Errors e = reduce_rows(
      threads, test.size(), Errors{},
      [&](Eigen::Index begin, Eigen::Index end) {
        Errors r;
        for (Eigen::Index k = begin; k < end; ++k) {
          const double err = std::abs(model.evaluate(test.q.col(k).data(), nullptr) - test.d[k]);
          r.squared += err * err;
          r.max = std::max(r.max, err);
          if (std::abs(test.d[k]) < 0.1) r.max_near = std::max(r.max_near, err);
        }
        return r;
      },
      [](Errors a, const Errors& b) {
        a.squared += b.squared;
        a.max = std::max(a.max, b.max);
        a.max_near = std::max(a.max_near, b.max_near);
        return a;
      });
  m.rmse = test.size() ? std::sqrt(e.squared / static_cast<double>(test.size())) : 0;
  m.max_abs_error = e.max;
  m.max_abs_error_near = e.max_near;
  m.offset_empirical = empirical_offset(model, validation, threads);
  m.offset_test_min = empirical_offset(model, test, threads);
  const Classification c = classify(model, test, m.offset_empirical, threads);
  m.false_negatives = c.false_negatives;
  m.lost_range_pct = c.lost_range_pct();
  m.test_size = static_cast<std::uint64_t>(test.size());
  m.test_free = c.free;
  m.test_colliding = c.colliding;
  return m;
}

Certificate certify_offset(const DistanceModel& model, CollisionLabeler& labeler, const JointSpaceProblem& problem,
                           const SurfaceDistance& surface, const DistanceGrid& grid, double lipschitz_global,
                           const CertificateOptions& o) {
  const Eigen::Index n = problem.dimension();
  if (model.dimension() != n || grid.lower.size() != n) throw InputError("certify: model, grid and pair dimensions differ");
  for (Eigen::Index i = 0; i < n; ++i)
    if (grid.resolution[i] != grid.resolution[0] ||
        std::abs((grid.upper[i] - grid.lower[i]) - (grid.upper[0] - grid.lower[0])) > 1e-12)
      throw InputError("certify: the starting grid must have the same spacing along every joint");
  const double h0 = (grid.upper[0] - grid.lower[0]) / grid.resolution[0];
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  Certificate cert;
  cert.lipschitz_global = lipschitz_global;
  cert.lower_bound = -std::numeric_limits<double>::infinity();
  std::uint64_t next_id = 0;

  // A box may hold a collision unless its centre is free and clear of the
  // sampled surface by more than its radius plus the coverage margin.
  auto may_collide = [&](bool colliding, double distance, double half_width) {
    return colliding || distance <= half_width * sqrt_n + o.coverage_margin;
  };
  // A point the certificate must cover: colliding, or within the coverage
  // margin of the sampled surface. Its d̂ is a lower bound of the offset.
  auto must_cover = [&](bool colliding, double distance) { return colliding || distance <= o.coverage_margin; };
  std::priority_queue<CertBox, std::vector<CertBox>, CertBoxOrder> open;

  // Level 0: the dataset's grid, already labelled.
  {
    const Eigen::Index nodes = grid.values.size();
    std::vector<CertBox> roots(static_cast<std::size_t>(nodes));
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(nodes), 0);
    struct Level0 {
      double epsilon = 0, lower = -std::numeric_limits<double>::infinity();
    };
    const Level0 l0 = reduce_rows(
        o.threads, nodes, Level0{},
        [&](Eigen::Index begin, Eigen::Index end) {
          Level0 r;
          for (Eigen::Index k = begin; k < end; ++k) {
            const Eigen::VectorXd c = grid.node(k);
            const double d = grid.values[k];
            const bool colliding = std::signbit(d);
            const double y = model.evaluate(c.data(), nullptr);
            r.epsilon = std::max(r.epsilon, std::abs(y - d));
            if (must_cover(colliding, std::abs(d))) r.lower = std::max(r.lower, y);
            if (!may_collide(colliding, std::abs(d), h0 / 2)) continue;
            CertBox& b = roots[static_cast<std::size_t>(k)];
            b.center = c;
            b.half_width = h0 / 2;
            b.bound = y + model.lipschitz_bound(c.data(), h0 / 2) * (h0 / 2) * sqrt_n;
            keep[static_cast<std::size_t>(k)] = 1;
          }
          return r;
        },
        [](Level0 a, const Level0& b) {
          a.epsilon = std::max(a.epsilon, b.epsilon);
          a.lower = std::max(a.lower, b.lower);
          return a;
        });
    cert.grid_epsilon = l0.epsilon;
    cert.lower_bound = l0.lower;
    if (lipschitz_global > 0) cert.lipschitz_formula = l0.epsilon + (lipschitz_global + 1) * h0 * sqrt_n / 2;
    for (std::size_t k = 0; k < roots.size(); ++k)
      if (keep[k]) {
        roots[k].id = next_id++;
        open.push(std::move(roots[k]));
      }
    cert.boxes = static_cast<std::uint64_t>(nodes);
    cert.smallest_box = h0 / 2;
  }

  // Best first, in batches: the boxes with the highest bound are split into
  // 2^n children, labelled by FCL in parallel.
  const std::size_t children_per_box = std::size_t{1} << n;
  double final_bound = -std::numeric_limits<double>::infinity();
  constexpr std::size_t kBatch = 512;
  while (!open.empty()) {
    const double top = open.top().bound;
    if (top <= cert.lower_bound + o.tolerance) {
      cert.converged = true;
      break;
    }
    if (cert.collision_checks >= o.max_collision_checks) break;
    std::vector<CertBox> parents;
    while (!open.empty() && parents.size() < kBatch && open.top().bound > cert.lower_bound + o.tolerance) {
      // Too small to split: its bound stays in the result.
      if (open.top().half_width < o.min_half_width) {
        final_bound = std::max(final_bound, open.top().bound);
        open.pop();
        continue;
      }
      parents.push_back(open.top());
      open.pop();
    }
    if (parents.empty()) continue;
    Eigen::MatrixXd centers(n, static_cast<Eigen::Index>(parents.size() * children_per_box));
    std::vector<double> halves(parents.size() * children_per_box);
    for (std::size_t p = 0; p < parents.size(); ++p)
      for (std::size_t c = 0; c < children_per_box; ++c) {
        const double hw = parents[p].half_width / 2;
        const auto col = static_cast<Eigen::Index>(p * children_per_box + c);
        for (Eigen::Index i = 0; i < n; ++i)
          centers(i, col) = parents[p].center[i] + ((c >> i) & 1 ? hw : -hw);
        halves[static_cast<std::size_t>(col)] = hw;
      }
    // Centres outside a periodic range are folded in for FCL and d_S; the
    // model is periodic in them too.
    Eigen::MatrixXd folded = centers;
    for (Eigen::Index i = 0; i < n; ++i)
      if (problem.periodic[static_cast<std::size_t>(i)]) {
        const double w = problem.upper[i] - problem.lower[i];
        for (Eigen::Index k = 0; k < folded.cols(); ++k)
          folded(i, k) = problem.lower[i] + std::fmod(std::fmod(folded(i, k) - problem.lower[i], w) + w, w);
      }
    const std::vector<std::uint8_t> colliding = labeler(folded);
    cert.collision_checks += static_cast<std::uint64_t>(folded.cols());
    cert.boxes += static_cast<std::uint64_t>(folded.cols());
    std::vector<double> value(halves.size()), bound(halves.size());
    std::vector<std::uint8_t> keep(halves.size(), 0), cover(halves.size(), 0);
    reduce_rows(
        o.threads, folded.cols(), 0,
        [&](Eigen::Index begin, Eigen::Index end) {
          for (Eigen::Index k = begin; k < end; ++k) {
            const auto u = static_cast<std::size_t>(k);
            const double y = model.evaluate(folded.col(k).data(), nullptr);
            value[u] = y;
            const double d = surface.nearest(folded.col(k).data(), nullptr);
            cover[u] = must_cover(colliding[u], d);
            if (!may_collide(colliding[u], d, halves[u])) continue;
            bound[u] = y + model.lipschitz_bound(folded.col(k).data(), halves[u]) * halves[u] * sqrt_n;
            keep[u] = 1;
          }
          return 0;
        },
        [](int a, int) { return a; });
    for (std::size_t u = 0; u < halves.size(); ++u) {
      if (cover[u]) cert.lower_bound = std::max(cert.lower_bound, value[u]);
      cert.smallest_box = std::min(cert.smallest_box, halves[u]);
      if (keep[u]) open.push(CertBox{folded.col(static_cast<Eigen::Index>(u)), halves[u], bound[u], next_id++});
    }
  }
  const double top = open.empty() ? -std::numeric_limits<double>::infinity() : open.top().bound;
  cert.offset = std::max({0.0, cert.lower_bound, top, final_bound});
  if (open.empty() && final_bound <= cert.lower_bound + o.tolerance) cert.converged = true;
  return cert;
}

}  // namespace hycol
