// The firmware model (C, generated Solo-12 tables) on the host, side by side
// with what it replaces: (a) FK + FCL fcl::Capsule distance for the same
// capsule pairs, (b) FK + FCL mesh distance for the same pairs (capsule and
// joint-space). Components: FK alone, FK + capsule pairs, the joint-space
// networks, one network, every pair active (worst case), fixed point.
#include <benchmark/benchmark.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <memory>
#include <random>

#include "bench_robots.hpp"
#include "fw_models.hpp"
#include "hycol/bodies.hpp"
#include "hycol/capsule_jacobian.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/safety_model.hpp"
#include "hycol/safety_reference.hpp"

namespace {

constexpr int kConfigurations = 1024;

struct Scene {
  const hycol::Robot* robot = nullptr;
  const hycol::fw::GeneratedModel* tables = nullptr;
  hycol::SafetyModelDescription description;
  std::vector<std::vector<float>> q, v;            // firmware inputs
  std::vector<std::vector<int32_t>> q_fixed, v_fixed;
  std::vector<Eigen::VectorXd> q_double;
  std::unique_ptr<hycol::CollisionModel> collision;
};

const Scene* solo12(benchmark::State& state) {
  static Scene scene;
  static std::string error;
  static bool built = false;
  if (!built) {
    built = true;
    scene.robot = hycol::bench::solo12(&error);
    scene.tables = hycol::fw::find_generated_model("solo12");
    if (scene.robot && scene.tables) {
      scene.description = hycol::describe_safety_model(*scene.robot);
      const int n = scene.robot->model.nq();
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-10, 10);
      for (int s = 0; s < kConfigurations; ++s) {
        std::vector<float> q(static_cast<std::size_t>(n)), v(static_cast<std::size_t>(n));
        std::vector<int32_t> qf(static_cast<std::size_t>(n)), vf(static_cast<std::size_t>(n));
        Eigen::VectorXd qd(n);
        for (std::size_t j = 0; j < q.size(); ++j) {
          q[j] = float(angle(rng));
          v[j] = float(speed(rng));
          qd[static_cast<Eigen::Index>(j)] = q[j];
          qf[j] = int32_t(std::lround(std::ldexp(double(q[j]), HYCOL_Q_ANGLE_FRAC)));
          vf[j] = int32_t(std::lround(std::ldexp(double(v[j]), HYCOL_Q_VELOCITY_FRAC)));
        }
        scene.q.push_back(q);
        scene.v.push_back(v);
        scene.q_fixed.push_back(qf);
        scene.v_fixed.push_back(vf);
        scene.q_double.push_back(qd);
      }
      scene.collision = std::make_unique<hycol::CollisionModel>(scene.robot->model);
    } else if (error.empty()) {
      error = "generated/solo12 is not linked in";
    }
  }
  if (!scene.robot || !scene.tables) {
    state.SkipWithError(error.c_str());
    return nullptr;
  }
  return &scene;
}

// Sub-models of the generated tables (struct copies pointing at the same
// arrays): FK only, FK + capsule pairs, networks only, every pair active.
enum class Part { Full, FkOnly, FkCapsules, Networks, EveryPairActive };

hycol_model_f32 part_of(const hycol_model_f32& full, Part part) {
  hycol_model_f32 m = full;
  switch (part) {
    case Part::Full: break;
    case Part::FkOnly: m.capsule_count = m.capsule_pair_count = m.joint_space_pair_count = 0; break;
    case Part::FkCapsules:
      m.joint_space_pair_count = 0;
      m.capsule_gains.d0 = -1.0f;  // distances only, no torque
      break;
    case Part::Networks:
      m.frame_count = m.capsule_count = m.capsule_pair_count = 0;
      m.joint_space_gains.d0 = -100.0f;
      break;
    case Part::EveryPairActive:
      m.capsule_gains.d0 = 10.0f;
      m.joint_space_gains.d0 = 100.0f;
      break;
  }
  return m;
}

void fw_float(benchmark::State& state, Part part) {
  const Scene* s = solo12(state);
  if (!s) return;
  const hycol_model_f32 m = part_of(*s->tables->float_tables, part);
  auto data = std::make_unique<hycol_data_f32>();
  hycol_data_f32_init(data.get());
  std::size_t i = 0, active = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kConfigurations - 1);
    benchmark::DoNotOptimize(hycol_evaluate_f32(&m, data.get(), s->q[k].data(), s->v[k].data()));
    benchmark::DoNotOptimize(data->tau);
    active += data->active_count;
  }
  state.counters["active_pairs"] = double(active) / double(i);
  state.counters["pairs"] = double(m.capsule_pair_count + m.joint_space_pair_count);
}

void fw_fixed(benchmark::State& state, bool every_pair_active) {
  const Scene* s = solo12(state);
  if (!s) return;
  hycol_model_q m = *s->tables->fixed_tables;
  if (every_pair_active) {
    m.capsule_gains.d0 = m.capsule_gains.d0_frac >= 27 ? INT32_MAX : (10 << m.capsule_gains.d0_frac);
    m.joint_space_gains.d0 = INT32_MAX;
  }
  auto data = std::make_unique<hycol_data_q>();
  hycol_data_q_init(data.get());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kConfigurations - 1);
    benchmark::DoNotOptimize(hycol_evaluate_q(&m, data.get(), s->q_fixed[k].data(), s->v_fixed[k].data()));
    benchmark::DoNotOptimize(data->tau);
  }
}

void one_network(benchmark::State& state) {
  const Scene* s = solo12(state);
  if (!s) return;
  const hycol_mlp_f32& net = s->tables->float_tables->networks[0];
  float d, g[HYCOL_MLP_MAX_JOINTS];
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hycol_mlp_f32_evaluate(&net, s->q[i++ & (kConfigurations - 1)].data(), &d, g));
    benchmark::DoNotOptimize(d);
  }
}

// The double-precision host reference (hycol::SafetyReference) for scale.
void host_reference(benchmark::State& state) {
  const Scene* s = solo12(state);
  if (!s) return;
  hycol::SafetyReference reference(s->robot->model, s->description);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(reference.evaluate(s->q_double[i++ & (kConfigurations - 1)]).tau);
}


// (a) FK + FCL fcl::Capsule distance with nearest points, for the same
// capsule pairs with the same capsules; no Jacobian, no network, no torque.
void fcl_capsules(benchmark::State& state) {
  const Scene* s = solo12(state);
  if (!s) return;
  const hycol::Model& model = s->robot->model;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<fcl::Transform3d> local;
  std::vector<std::size_t> link;
  for (const hycol::SafetyCapsule& c : s->description.capsules) {
    const double length = (c.capsule.b - c.capsule.a).norm();
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Capsuled>(c.capsule.radius, length)));
    local.push_back(hycol::bench::capsule_frame(c.capsule));
    link.push_back(static_cast<std::size_t>(model.link_index(c.body)));
  }
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  hycol::Data data(model);
  std::size_t i = 0;
  for (auto _ : state) {
    hycol::forward_kinematics(model, data, s->q_double[i++ & (kConfigurations - 1)]);
    for (std::size_t b = 0; b < objects.size(); ++b) {
      objects[b]->setTransform(data.link_placement[link[b]] * local[b]);
      objects[b]->computeAABB();
    }
    for (const hycol::SafetyCapsulePair& p : s->description.capsule_pairs) {
      fcl::DistanceResultd result;
      fcl::distance(objects[static_cast<std::size_t>(p.capsule_a)].get(),
                    objects[static_cast<std::size_t>(p.capsule_b)].get(), request, result);
      benchmark::DoNotOptimize(result.min_distance);
    }
  }
  state.counters["pairs"] = double(s->description.capsule_pairs.size());
}

// (b) FK + FCL mesh distance (OBBRSS, nearest points) for the same pairs:
// the capsule pairs and the joint-space pairs, on the bodies' meshes.
void fcl_meshes(benchmark::State& state) {
  const Scene* s = solo12(state);
  if (!s) return;
  const hycol::Model& model = s->robot->model;
  const std::vector<hycol::Body> bodies = hycol::collision_bodies(model);
  std::vector<std::pair<const hycol::Body*, const hycol::Body*>> pairs;
  for (const std::string& name : s->description.pair_names()) {
    const auto bar = name.find('|');
    const int a = hycol::body_of_link(bodies, model.link_index(name.substr(0, bar)));
    const int b = hycol::body_of_link(bodies, model.link_index(name.substr(bar + 1)));
    pairs.emplace_back(&bodies[static_cast<std::size_t>(a)], &bodies[static_cast<std::size_t>(b)]);
  }
  hycol::Data data(model);
  hycol::CollisionData cdata(*s->collision);
  std::size_t i = 0;
  for (auto _ : state) {
    hycol::forward_kinematics(model, data, s->q_double[i++ & (kConfigurations - 1)]);
    cdata.update(data);
    for (const auto& [a, b] : pairs)
      benchmark::DoNotOptimize(hycol::distance_elements(cdata, a->elements, b->elements).distance);
  }
  state.counters["pairs"] = double(pairs.size());
}

BENCHMARK_CAPTURE(fw_float, full, Part::Full);
BENCHMARK_CAPTURE(fw_float, every_pair_active, Part::EveryPairActive);
BENCHMARK_CAPTURE(fw_float, fk_only, Part::FkOnly);
BENCHMARK_CAPTURE(fw_float, fk_capsule_pairs, Part::FkCapsules);
BENCHMARK_CAPTURE(fw_float, networks, Part::Networks);
BENCHMARK(one_network);
BENCHMARK_CAPTURE(fw_fixed, full, false);
BENCHMARK_CAPTURE(fw_fixed, every_pair_active, true);
BENCHMARK(host_reference);
BENCHMARK(fcl_capsules);
BENCHMARK(fcl_meshes)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
