// Capsule model (host reference, double) side by side with FCL on the same
// Solo-12 pairs: FCL fcl::Capsule distance, and FCL mesh distance.
#include <benchmark/benchmark.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "bench_robots.hpp"
#include "hycol/capsule_distance.hpp"
#include "hycol/capsule_fit.hpp"
#include "hycol/capsule_jacobian.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/triage.hpp"

namespace {

struct CapsuleScene {
  const hycol::Robot* robot = nullptr;
  hycol::RobotCapsules capsules;
  std::vector<std::pair<int, int>> pairs;       // body indices: every capsule-class pair
  std::vector<std::pair<int, int>> leg_pairs;   // those between upper/lower legs of different legs (the paper's 20)
  std::vector<Eigen::VectorXd> configurations;
  std::unique_ptr<hycol::CollisionModel> cmodel;
};

// The capsule pairs of Solo-12: from its pairs file when present, else the 24
// upper/lower leg pairs of different legs.
const CapsuleScene* solo12(std::string* error) {
  static CapsuleScene scene;
  static bool built = false;
  if (!built) {
    built = true;
    scene.robot = hycol::bench::solo12(error);
    if (!scene.robot) return nullptr;
    const hycol::Model& m = scene.robot->model;
    scene.capsules = hycol::robot_capsules(*scene.robot);
    std::vector<std::string> names;
    std::ifstream in(std::string(HYCOL_SOURCE_DIR) + "/host/robots/solo12/pairs.json");
    if (in) {
      const auto doc = nlohmann::json::parse(in);
      for (const auto& p : doc["pairs"])
        if (p["class"] == "capsule") names.push_back(p["name"]);
    } else {
      const char* legs[4] = {"FL", "FR", "HL", "HR"};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          for (const char* si : {"_UPPER_LEG", "_LOWER_LEG"})
            for (const char* sj : {"_UPPER_LEG", "_LOWER_LEG"})
              if (i < j) names.push_back(hycol::pair_name(std::string(legs[i]) + si, std::string(legs[j]) + sj));
    }
    for (const std::string& name : names) {
      const auto bar = name.find('|');
      const int a = hycol::body_of_link(scene.capsules.bodies, m.link_index(name.substr(0, bar)));
      const int b = hycol::body_of_link(scene.capsules.bodies, m.link_index(name.substr(bar + 1)));
      if (a < 0 || b < 0) continue;
      scene.pairs.emplace_back(a, b);
      const bool legs = name.find("SHOULDER") == std::string::npos && name.find("base_link") == std::string::npos;
      if (legs) scene.leg_pairs.emplace_back(a, b);
    }
    scene.configurations = hycol::bench::random_configurations(m, 256, 5);
    scene.cmodel = std::make_unique<hycol::CollisionModel>(m);
  }
  if (!scene.robot) return nullptr;
  return &scene;
}

// The scene, or nullptr after marking the benchmark skipped.
const CapsuleScene* scene_or_skip(benchmark::State& state) {
  std::string error;
  const CapsuleScene* s = solo12(&error);
  if (!s || s->pairs.empty()) {
    state.SkipWithError(error.empty() ? "no capsule pairs" : error.c_str());
    return nullptr;
  }
  return s;
}

void place_all(const CapsuleScene& s, const hycol::Data& data, std::vector<hycol::Capsule<double>>& placed) {
  for (std::size_t b = 0; b < placed.size(); ++b)
    placed[b] = hycol::place(s.capsules.fits[b].capsule,
                             data.link_placement[static_cast<std::size_t>(s.capsules.bodies[b].link)]);
}


void one_pair_distance_and_jacobian(benchmark::State& state) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  const hycol::Model& m = s->robot->model;
  hycol::Data data(m);
  hycol::forward_kinematics(m, data, s->configurations[0]);
  const auto [a, b] = s->pairs[0];
  const int la = s->capsules.bodies[static_cast<std::size_t>(a)].link, lb = s->capsules.bodies[static_cast<std::size_t>(b)].link;
  Eigen::RowVectorXd row(m.nq());
  for (auto _ : state) {
    const auto ca = hycol::place(s->capsules.fits[static_cast<std::size_t>(a)].capsule, data.link_placement[static_cast<std::size_t>(la)]);
    const auto cb = hycol::place(s->capsules.fits[static_cast<std::size_t>(b)].capsule, data.link_placement[static_cast<std::size_t>(lb)]);
    const auto d = hycol::capsule_distance(ca, cb);
    hycol::capsule_distance_jacobian(m, data, la, lb, d, row);
    benchmark::DoNotOptimize(row.data());
  }
}

void one_pair_distance_only(benchmark::State& state) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  const hycol::Model& m = s->robot->model;
  hycol::Data data(m);
  hycol::forward_kinematics(m, data, s->configurations[0]);
  const auto [a, b] = s->pairs[0];
  const auto ca = hycol::place(s->capsules.fits[static_cast<std::size_t>(a)].capsule,
                               data.link_placement[static_cast<std::size_t>(s->capsules.bodies[static_cast<std::size_t>(a)].link)]);
  const auto cb = hycol::place(s->capsules.fits[static_cast<std::size_t>(b)].capsule,
                               data.link_placement[static_cast<std::size_t>(s->capsules.bodies[static_cast<std::size_t>(b)].link)]);
  for (auto _ : state) benchmark::DoNotOptimize(hycol::capsule_distance(ca, cb).distance);
}

// One configuration per iteration: FK, then place(data) once, then
// query(data, a, b) for every pair of the chosen set.
template <class Place, class Query>
void over_configurations(benchmark::State& state, const CapsuleScene& s, bool legs_only, Place place, Query query) {
  const hycol::Model& m = s.robot->model;
  const auto& pairs = legs_only ? s.leg_pairs : s.pairs;
  hycol::Data data(m);
  std::size_t i = 0;
  for (auto _ : state) {
    hycol::forward_kinematics(m, data, s.configurations[i++ & 255]);
    place(data);
    for (const auto& [a, b] : pairs) query(data, static_cast<std::size_t>(a), static_cast<std::size_t>(b));
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
}

// FK + every capsule pair: distance, witness points and Jacobian row.
void all_pairs_with_fk(benchmark::State& state, bool legs_only) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  std::vector<hycol::Capsule<double>> placed(s->capsules.bodies.size());
  Eigen::RowVectorXd row(s->robot->model.nq());
  over_configurations(
      state, *s, legs_only, [&](const hycol::Data& data) { place_all(*s, data, placed); },
      [&](const hycol::Data& data, std::size_t a, std::size_t b) {
        const auto d = hycol::capsule_distance(placed[a], placed[b]);
        hycol::capsule_distance_jacobian(s->robot->model, data, s->capsules.bodies[a].link, s->capsules.bodies[b].link,
                                         d, row);
        benchmark::DoNotOptimize(row.data());
      });
}

// FK + every capsule pair: distance and witness points only (what FCL computes).
void all_pairs_distance_only_with_fk(benchmark::State& state, bool legs_only) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  std::vector<hycol::Capsule<double>> placed(s->capsules.bodies.size());
  over_configurations(
      state, *s, legs_only, [&](const hycol::Data& data) { place_all(*s, data, placed); },
      [&](const hycol::Data&, std::size_t a, std::size_t b) {
        benchmark::DoNotOptimize(hycol::capsule_distance(placed[a], placed[b]).distance);
      });
}

// FK + FCL fcl::Capsule distance (with nearest points) for the same pairs.
void all_pairs_fcl_capsule(benchmark::State& state, bool legs_only) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<fcl::Transform3d> local;
  for (const auto& fit : s->capsules.fits) {
    const double length = (fit.capsule.b - fit.capsule.a).norm();
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Capsuled>(fit.capsule.radius, length)));
    local.push_back(hycol::bench::capsule_frame(fit.capsule));
  }
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  over_configurations(
      state, *s, legs_only,
      [&](const hycol::Data& data) {
        for (std::size_t b = 0; b < objects.size(); ++b) {
          objects[b]->setTransform(data.link_placement[static_cast<std::size_t>(s->capsules.bodies[b].link)] * local[b]);
          objects[b]->computeAABB();
        }
      },
      [&](const hycol::Data&, std::size_t a, std::size_t b) {
        fcl::DistanceResultd result;
        fcl::distance(objects[a].get(), objects[b].get(), request, result);
        benchmark::DoNotOptimize(result.min_distance);
      });
}

// FK + FCL mesh distance (OBBRSS, nearest points) for the same pairs.
void all_pairs_fcl_mesh(benchmark::State& state, bool legs_only) {
  const CapsuleScene* s = scene_or_skip(state);
  if (!s) return;
  hycol::CollisionData cdata(*s->cmodel);
  over_configurations(
      state, *s, legs_only, [&](const hycol::Data& data) { cdata.update(data); },
      [&](const hycol::Data&, std::size_t a, std::size_t b) {
        benchmark::DoNotOptimize(
            hycol::distance_elements(cdata, s->capsules.bodies[a].elements, s->capsules.bodies[b].elements).distance);
      });
}

BENCHMARK(one_pair_distance_only);
BENCHMARK(one_pair_distance_and_jacobian);
// "legs": the 20 leg-to-leg capsule pairs (the paper's set); "all": every
// capsule-class pair of Solo-12's triage (also shoulder-leg and base-lower leg).
BENCHMARK_CAPTURE(all_pairs_with_fk, legs, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_distance_only_with_fk, legs, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_fcl_capsule, legs, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_fcl_mesh, legs, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_with_fk, all, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_distance_only_with_fk, all, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_fcl_capsule, all, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(all_pairs_fcl_mesh, all, false)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
