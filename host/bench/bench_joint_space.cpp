// Joint-space distance models on the host (double): one evaluation of d̂ with
// its gradient, per model shape; the k-d tree query that labels d_S; the
// baselines. Networks have random weights of the trained magnitude: the cost
// does not depend on the values.
#include <benchmark/benchmark.h>

#include <random>

#include "hycol/fourier_model.hpp"
#include "hycol/mlp.hpp"
#include "hycol/surface_distance.hpp"

namespace {

std::vector<Eigen::VectorXd> configurations(int n, std::size_t count) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<Eigen::VectorXd> qs(count, Eigen::VectorXd(n));
  for (auto& q : qs)
    for (int i = 0; i < n; ++i) q[i] = u(rng);
  return qs;
}

void BM_MlpWithGradient(benchmark::State& state, std::vector<int> layers) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0, 0.5);
  Eigen::VectorXd p(static_cast<Eigen::Index>(hycol::mlp_parameter_count(layers)));
  for (Eigen::Index k = 0; k < p.size(); ++k) p[k] = g(rng);
  const hycol::Mlp net(layers, p);
  const auto qs = configurations(net.dimension(), 1024);
  double grad[4];
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.evaluate(qs[k++ & 1023].data(), grad));
    benchmark::DoNotOptimize(grad[0]);
  }
  state.counters["parameters"] = static_cast<double>(net.size());
}
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_4_8_1, std::vector<int>{4, 8, 1});
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_4_20_1, std::vector<int>{4, 20, 1});
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_4_10_10_1, std::vector<int>{4, 10, 10, 1});
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_6_18_1, std::vector<int>{6, 18, 1});
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_6_24_12_1, std::vector<int>{6, 24, 12, 1});
BENCHMARK_CAPTURE(BM_MlpWithGradient, mlp_6_48_18_1, std::vector<int>{6, 48, 18, 1});

void BM_MlpLipschitzBox(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0, 0.5);
  const std::vector<int> layers{4, 10, 10, 1};
  Eigen::VectorXd p(static_cast<Eigen::Index>(hycol::mlp_parameter_count(layers)));
  for (Eigen::Index k = 0; k < p.size(); ++k) p[k] = g(rng);
  const hycol::Mlp net(layers, p);
  const auto qs = configurations(2, 1024);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(net.lipschitz_bound(qs[k++ & 1023].data(), 0.01));
}
BENCHMARK(BM_MlpLipschitzBox);

void BM_FourierWithGradient(benchmark::State& state) {
  const auto keep = static_cast<std::size_t>(state.range(0));
  hycol::DistanceGrid grid;
  grid.lower = Eigen::Vector2d(-M_PI, -M_PI);
  grid.upper = Eigen::Vector2d(M_PI, M_PI);
  grid.resolution = Eigen::VectorXi::Constant(2, 64);
  grid.values.resize(64 * 64);
  for (Eigen::Index k = 0; k < grid.values.size(); ++k) {
    const Eigen::VectorXd q = grid.node(k);
    grid.values[k] = std::abs(q[0]) - 1.5 + 0.1 * std::sin(3 * q[1]);  // a band, like a shoulder
  }
  const hycol::FourierModel model = hycol::fit_fourier(grid, keep);
  const auto qs = configurations(2, 1024);
  double grad[2];
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model.evaluate(qs[k++ & 1023].data(), grad));
}
BENCHMARK(BM_FourierWithGradient)->Arg(112);

// Nearest surface point among N (2-D, plus no images): the cost of one d_S label.
void BM_KdTreeNearest(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const auto qs = configurations(2, static_cast<std::size_t>(n) + 1024);
  Eigen::MatrixXd points(2, n);
  for (Eigen::Index k = 0; k < n; ++k) points.col(k) = qs[static_cast<std::size_t>(k)];
  const hycol::SurfaceDistance tree(points);
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(tree.nearest(qs[static_cast<std::size_t>(n) + (k++ & 1023)].data(), nullptr));
}
BENCHMARK(BM_KdTreeNearest)->Arg(12000)->Arg(95000);

}  // namespace

BENCHMARK_MAIN();
