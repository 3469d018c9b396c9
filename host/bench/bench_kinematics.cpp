// Forward kinematics and frame Jacobians (host reference, double).
#include <benchmark/benchmark.h>

#include "bench_robots.hpp"
#include "hycol/kinematics.hpp"

namespace {

using RobotGetter = const hycol::Robot* (*)(std::string*);

void fk(benchmark::State& state, RobotGetter get) {
  std::string error;
  const hycol::Robot* robot = get(&error);
  if (!robot) return state.SkipWithError(error.c_str());
  const auto qs = hycol::bench::random_configurations(robot->model, 1024, 1);
  hycol::Data data(robot->model);
  std::size_t i = 0;
  for (auto _ : state) {
    hycol::forward_kinematics(robot->model, data, qs[i++ & 1023]);
    benchmark::DoNotOptimize(data.link_placement.data());
  }
}

void fk_all_jacobians(benchmark::State& state, RobotGetter get) {
  std::string error;
  const hycol::Robot* robot = get(&error);
  if (!robot) return state.SkipWithError(error.c_str());
  const hycol::Model& model = robot->model;
  const auto qs = hycol::bench::random_configurations(model, 1024, 1);
  hycol::Data data(model);
  std::vector<hycol::Matrix6Xd> jac(model.links.size(), hycol::Matrix6Xd(6, model.nq()));
  std::size_t i = 0;
  for (auto _ : state) {
    hycol::forward_kinematics(model, data, qs[i++ & 1023]);
    for (std::size_t l = 0; l < model.links.size(); ++l) hycol::frame_jacobian(model, data, static_cast<int>(l), jac[l]);
    benchmark::DoNotOptimize(jac.data());
  }
  state.counters["frames"] = static_cast<double>(model.links.size());
}

BENCHMARK_CAPTURE(fk, solo12, &hycol::bench::solo12);
BENCHMARK_CAPTURE(fk_all_jacobians, solo12, &hycol::bench::solo12);
BENCHMARK_CAPTURE(fk, hookquad, &hycol::bench::hookquad);
BENCHMARK_CAPTURE(fk_all_jacobians, hookquad, &hycol::bench::hookquad);

}  // namespace

BENCHMARK_MAIN();
