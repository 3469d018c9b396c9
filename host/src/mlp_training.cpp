#include "hycol/mlp_training.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "hycol/conservative_offset.hpp"
#include "hycol/error.hpp"
#include "hycol/levenberg_marquardt.hpp"
#include "hycol/parallel.hpp"

namespace hycol {

namespace {

// Rows [begin_t, end_t) go to thread t: a fixed partition, so every residual
// and Jacobian entry is computed the same way whatever the thread count.
template <class F>
void parallel_rows(unsigned threads, Eigen::Index rows, const F& f) {
  if (threads <= 1 || rows < 1024) {
    f(Eigen::Index{0}, rows);
    return;
  }
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    const Eigen::Index begin = rows * t / threads, end = rows * (t + 1) / threads;
    pool.emplace_back([&f, begin, end] { f(begin, end); });
  }
  for (std::thread& th : pool) th.join();
}

// r_k = d̂(q_k) − d_S(q_k) for the first `rows` rows of the set, and the
// Jacobian column by column; rows are split over the threads, each computed
// the same way whichever thread computes it.
class DistanceResiduals {
 public:
  DistanceResiduals(const Mlp& shape, const DistanceSet& set, Eigen::Index rows, unsigned threads, double cutoff)
      : shape_(shape), set_(set), rows_(rows), threads_(threads), cutoff_(cutoff) {}

  bool operator()(const double* parameters, double* residuals, double* jacobian) const {
    const auto P = static_cast<Eigen::Index>(shape_.size());
    const Mlp net(shape_.layers(), Eigen::Map<const Eigen::VectorXd>(parameters, P));
    std::atomic<bool> finite{true};
    parallel_rows(threads_, rows_, [&](Eigen::Index begin, Eigen::Index end) {
      std::vector<double> row(static_cast<std::size_t>(P));
      for (Eigen::Index k = begin; k < end; ++k) {
        const double y = jacobian ? net.evaluate_parameter_gradient(set_.q.col(k).data(), row.data())
                                  : net.evaluate(set_.q.col(k).data(), nullptr);
        const double d = set_.d[k];
        double r = y - d;
        // Beyond the cutoff only the side matters: d̂ must stay beyond it too.
        if (cutoff_ > 0 && d > cutoff_) r = std::min(y - cutoff_, 0.0);
        else if (cutoff_ > 0 && d < -cutoff_) r = std::max(y + cutoff_, 0.0);
        residuals[k] = r;
        if (jacobian) {
          const bool flat = r == 0 && cutoff_ > 0 && std::abs(d) > cutoff_;
          for (Eigen::Index i = 0; i < P; ++i) jacobian[i * rows_ + k] = flat ? 0.0 : row[static_cast<std::size_t>(i)];
        }
        if (!std::isfinite(r)) finite = false;
      }
    });
    return finite;
  }

 private:
  const Mlp& shape_;
  const DistanceSet& set_;
  Eigen::Index rows_;
  unsigned threads_;
  double cutoff_;
};

// Glorot-uniform weights, zero biases, output bias at the mean target.
// Restart r starts where a single run with seed + r starts, so the best of
// --restarts K from seed s is the best of the single runs s ... s + K − 1
// (which is how docs/joint-space.md measures the spread over seeds).
Eigen::VectorXd initial_parameters(const std::vector<int>& layers, const DistanceSet& train, std::uint64_t seed,
                                   int restart) {
  std::mt19937_64 rng = chunk_generator(seed + static_cast<std::uint64_t>(restart), 1000);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mlp_parameter_count(layers)));
  Eigen::Index at = 0;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
    const int in = layers[l], out = layers[l + 1];
    const double limit = std::sqrt(6.0 / (in + out));
    for (int k = 0; k < in * out; ++k) p[at++] = limit * (2 * uniform01(rng) - 1);
    if (l + 2 == layers.size()) p[at] = train.d.mean();
    at += out;
  }
  return p;
}

}  // namespace

double rmse(const DistanceModel& model, const DistanceSet& set, unsigned threads) {
  if (set.size() == 0) return 0;
  // Sums over fixed blocks of rows, added in order: the same bits for any
  // thread count.
  constexpr Eigen::Index kBlock = 4096;
  const Eigen::Index blocks = (set.size() + kBlock - 1) / kBlock;
  std::vector<double> partial(static_cast<std::size_t>(blocks), 0.0);
  const unsigned t = thread_count(threads, static_cast<std::uint64_t>(blocks));
  parallel_rows(t, blocks, [&](Eigen::Index first, Eigen::Index last) {
    for (Eigen::Index b = first; b < last; ++b) {
      double s = 0;
      for (Eigen::Index k = b * kBlock; k < std::min(set.size(), (b + 1) * kBlock); ++k) {
        const double e = model.evaluate(set.q.col(k).data(), nullptr) - set.d[k];
        s += e * e;
      }
      partial[static_cast<std::size_t>(b)] = s;
    }
  });
  double s = 0;
  for (double v : partial) s += v;
  return std::sqrt(s / static_cast<double>(set.size()));
}

double lost_at_zero_false_negatives_pct(const DistanceModel& model, const DistanceSet& set, unsigned threads) {
  return classify(model, set, empirical_offset(model, set, threads), threads).lost_range_pct();
}

Mlp train_mlp(const std::vector<int>& layers, const DistanceSet& train, const DistanceSet& validation,
              const MlpTrainingOptions& o, MlpTrainingReport* report, const TrainingProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (train.size() == 0) throw InputError("train: the training set is empty");
  if (layers.front() != 2 * train.dimension()) throw InputError("train: --model input size does not match the pair");
  if (o.max_iterations < 1 || o.restarts < 1) throw InputError("train: iterations and restarts must be positive");
  const Eigen::Index rows =
      o.max_train > 0 ? std::min<Eigen::Index>(train.size(), static_cast<Eigen::Index>(o.max_train)) : train.size();
  const unsigned threads = thread_count(o.threads, ~0ull);

  Mlp best(layers, initial_parameters(layers, train, o.seed, 0));
  MlpTrainingReport r;
  bool have_best = false;
  for (int restart = 0; restart < o.restarts; ++restart) {
    const Mlp shape(layers, initial_parameters(layers, train, o.seed, restart));
    Eigen::VectorXd theta = shape.parameters();
    const DistanceResiduals residuals(shape, train, rows, threads, o.cutoff);
    LeastSquaresProblem problem;
    problem.residuals = rows;
    problem.parameters = static_cast<Eigen::Index>(shape.size());
    problem.evaluate = std::cref(residuals);
    LevenbergMarquardtOptions lm;
    lm.max_iterations = o.max_iterations;
    lm.function_tolerance = o.function_tolerance;
    lm.threads = threads;
    auto tick = [&](int iteration, double cost) {
      if (progress) progress(iteration, std::sqrt(2 * cost / static_cast<double>(rows)));
    };
    const LevenbergMarquardtSummary summary = levenberg_marquardt(problem, theta, lm, tick);
    if (!summary.usable) throw RuntimeFailure("train: the optimiser failed: " + summary.termination);

    const Mlp net(layers, theta);
    MlpRestartReport rr;
    rr.seed = o.seed + static_cast<std::uint64_t>(restart);
    rr.iterations = summary.iterations;
    rr.train_rmse = std::sqrt(2 * summary.final_cost / static_cast<double>(rows));
    const DistanceSet& judge = validation.size() > 0 ? validation : train;
    rr.validation_rmse = rmse(net, judge, threads);
    rr.validation_lost_pct = lost_at_zero_false_negatives_pct(net, judge, threads);
    // Each loss is judged by what it is for: the cutoff loss (the safety
    // use) by the range it loses, plain least squares by its RMSE.
    const bool by_lost = o.cutoff > 0;
    const double key = by_lost ? rr.validation_lost_pct : rr.validation_rmse;
    const double best_key = by_lost ? r.validation_lost_pct : r.validation_rmse;
    const double tie = by_lost ? rr.validation_rmse : rr.validation_lost_pct;
    const double best_tie = by_lost ? r.validation_rmse : r.validation_lost_pct;
    const bool better = !have_best || key < best_key || (key == best_key && tie < best_tie);
    if (better) {
      have_best = true;
      best = net;
      r.iterations = rr.iterations;
      r.train_rmse = rr.train_rmse;
      r.validation_rmse = rr.validation_rmse;
      r.validation_lost_pct = rr.validation_lost_pct;
      r.seed = rr.seed;
      r.termination = summary.termination;
    }
    r.restarts.push_back(rr);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = r;
  return best;
}

}  // namespace hycol
