// FCL on the Solo-12 meshes: base (5,472 triangles) vs FL upper leg (3,114),
// OBBRSS BVHs, over a fixed set of random configurations (the mix of free and
// colliding ones that sampling and triage will see).
#include <benchmark/benchmark.h>

#include "bench_robots.hpp"
#include "hycol/collision_scene.hpp"

namespace {

struct Scene {
  const hycol::Robot* robot = nullptr;
  std::unique_ptr<hycol::CollisionModel> cmodel;
  std::vector<hycol::CollisionData> placed;  // one per configuration, already updated
  std::vector<bool> colliding;
  int a = -1, b = -1;
};

// Configurations are placed beforehand so that only FCL is timed.
const Scene* solo12_shoulder(std::string* error) {
  static Scene scene;
  static bool built = false;
  if (!built) {
    built = true;
    scene.robot = hycol::bench::solo12(error);
    if (!scene.robot) return nullptr;
    const hycol::Model& m = scene.robot->model;
    scene.cmodel = std::make_unique<hycol::CollisionModel>(m);
    scene.a = m.link_index("base_link");
    scene.b = m.link_index("FL_UPPER_LEG");
    hycol::Data data(m);
    // Configuration 0 is the standing pose q = 0; the others are random.
    auto configurations = hycol::bench::random_configurations(m, 256, 3);
    configurations.insert(configurations.begin(), Eigen::VectorXd::Zero(m.nq()));
    for (const auto& q : configurations) {
      hycol::forward_kinematics(m, data, q);
      hycol::CollisionData c(*scene.cmodel);
      c.update(data);
      scene.colliding.push_back(hycol::collide(*scene.cmodel, c, scene.a, scene.b));
      scene.placed.push_back(std::move(c));
    }
  }
  if (!scene.robot) return nullptr;
  return &scene;
}

// which: 0 all random configurations, 1 free only, 2 colliding only, 3 standing (q = 0).
std::vector<std::size_t> pick(const Scene& s, int which) {
  if (which == 3) return {0};
  std::vector<std::size_t> idx;
  for (std::size_t i = 1; i < s.placed.size(); ++i)
    if (which == 0 || (which == 1) == !s.colliding[i]) idx.push_back(i);
  return idx;
}

// Runs `query` over the chosen configurations, one per iteration.
template <class Query>
void run_over_configurations(benchmark::State& state, int which, Query query) {
  std::string error;
  const Scene* s = solo12_shoulder(&error);
  if (!s) return state.SkipWithError(error.c_str());
  auto& scene = const_cast<Scene&>(*s);
  const auto idx = pick(scene, which);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(query(scene, scene.placed[idx[i++ % idx.size()]]));
  state.counters["configs"] = static_cast<double>(idx.size());
}

void fcl_collide(benchmark::State& state, int which) {
  run_over_configurations(state, which, [](Scene& scene, hycol::CollisionData& placed) {
    return hycol::collide(*scene.cmodel, placed, scene.a, scene.b);
  });
}

void fcl_distance(benchmark::State& state, int which) {
  run_over_configurations(state, which, [](Scene& scene, hycol::CollisionData& placed) {
    return hycol::distance(*scene.cmodel, placed, scene.a, scene.b).distance;
  });
}

BENCHMARK_CAPTURE(fcl_collide, all, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_collide, free, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_collide, colliding, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_collide, standing, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_distance, all, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_distance, free, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_distance, colliding, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fcl_distance, standing, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

