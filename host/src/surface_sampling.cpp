#include "hycol/surface_sampling.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/parallel.hpp"

namespace hycol {

bool is_periodic(const Model& model, int q) {
  const Joint& j = model.actuated_joint(q);
  const Interval& r = model.sampling_range[static_cast<std::size_t>(q)];
  return j.type != JointType::Prismatic && r.upper - r.lower >= 2 * M_PI - 1e-9;
}

namespace {

constexpr std::size_t kDrawsPerChunk = 256;


struct Checker {
  const Model& model;
  const Body& a;
  const Body& b;
  const std::vector<int>& joints;
  Data data;
  CollisionData& cdata;
  Eigen::VectorXd q;
  std::uint64_t checks = 0;

  bool colliding(const Eigen::VectorXd& qr) {
    for (std::size_t i = 0; i < joints.size(); ++i) q[joints[i]] = qr[static_cast<Eigen::Index>(i)];
    forward_kinematics(model, data, q);
    cdata.update(data);
    ++checks;
    return collide_elements(cdata, a.elements, b.elements);
  }
};

}  // namespace

SurfaceSamples sample_surface(const Robot& robot, const Body& a, const Body& b, const std::vector<int>& joints,
                              const Eigen::VectorXd& reference, const SurfaceSamplingOptions& options,
                              const SamplingProgress& progress) {
  const Model& model = robot.model;
  if (joints.empty() || joints.size() > 4)
    throw InputError("sample: a joint-space pair needs 1 to 4 joints, got " + std::to_string(joints.size()));
  if (reference.size() != model.nq()) throw InputError("sample: reference configuration has the wrong size");
  if (!(options.tolerance > 0)) throw InputError("sample: tolerance must be positive");
  const auto n = static_cast<Eigen::Index>(joints.size());
  Eigen::VectorXd lower(n), upper(n);
  std::vector<bool> periodic(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Interval& r = model.sampling_range[static_cast<std::size_t>(joints[i])];
    lower[static_cast<Eigen::Index>(i)] = r.lower;
    upper[static_cast<Eigen::Index>(i)] = r.upper;
    periodic[i] = is_periodic(model, joints[i]);
  }

  const CollisionModel cmodel(model);
  const unsigned threads = thread_count(options.threads, ~0ull);
  std::vector<CollisionData> cdatas;  // one per thread
  for (unsigned i = 0; i < threads; ++i) cdatas.emplace_back(cmodel);

  struct ChunkResult {
    std::vector<Eigen::VectorXd> points;  // surface points, in draw order
    std::uint64_t checks = 0;             // collision checks spent
  };
  std::mutex mutex;
  std::map<std::uint64_t, ChunkResult> finished;
  // Chunks 0 .. prefix_end - 1 are all finished and hold prefix_points points:
  // only that prefix is used, so the result does not depend on scheduling.
  std::uint64_t prefix_end = 0;
  std::atomic<std::size_t> prefix_points{0};
  std::atomic<std::uint64_t> next_chunk{0};
  std::atomic<bool> enough{false};
  std::string failure;

  auto worker = [&](CollisionData& cdata) {
    try {
      Checker check{model, a, b, joints, Data(model), cdata, reference, 0};
      Eigen::VectorXd x0(n), x1(n), lo(n), hi(n);
      while (!enough) {
        const std::uint64_t chunk = next_chunk++;
        std::mt19937_64 rng = chunk_generator(options.seed, chunk);
        std::vector<Eigen::VectorXd> found;
        const std::uint64_t checks_before = check.checks;
        for (std::size_t d = 0; d < kDrawsPerChunk; ++d) {
          bool inside = true;
          for (Eigen::Index i = 0; i < n; ++i) {
            x0[i] = lower[i] + (upper[i] - lower[i]) * uniform01(rng);
            x1[i] = x0[i] + options.step * (2 * uniform01(rng) - 1);
            // A periodic joint's segment may leave the range: its surface point
            // is folded back below. Other joints must stay inside.
            if (!periodic[static_cast<std::size_t>(i)] && (x1[i] < lower[i] || x1[i] > upper[i])) inside = false;
          }
          if (!inside) continue;
          const bool c0 = check.colliding(x0), c1 = check.colliding(x1);
          if (c0 == c1) continue;
          lo = c0 ? x1 : x0;  // free end
          hi = c0 ? x0 : x1;  // colliding end
          // Bounded: each halving shrinks the bracket; 64 steps reach any
          // tolerance above 2^-64 of the step.
          for (int it = 0; it < 64 && (hi - lo).norm() > options.tolerance; ++it) {
            const Eigen::VectorXd mid = 0.5 * (lo + hi);
            if (check.colliding(mid)) hi = mid;
            else lo = mid;
          }
          Eigen::VectorXd p = 0.5 * (lo + hi);
          for (Eigen::Index i = 0; i < n; ++i)
            if (periodic[static_cast<std::size_t>(i)]) {
              const double w = upper[i] - lower[i];
              p[i] = lower[i] + std::fmod(std::fmod(p[i] - lower[i], w) + w, w);
            }
          found.push_back(p);
        }
        std::lock_guard<std::mutex> lock(mutex);
        finished[chunk] = {std::move(found), check.checks - checks_before};
        for (auto it = finished.find(prefix_end); it != finished.end(); it = finished.find(++prefix_end))
          prefix_points += it->second.points.size();
        if (prefix_points >= options.points) enough = true;
        if (chunk > 4096 && prefix_points == 0)
          throw RuntimeFailure("sample: no free/colliding segment in 1,000,000 draws");
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (failure.empty()) failure = e.what();
      enough = true;
    }
  };
  run_parallel(
      threads, [&](unsigned i) { worker(cdatas[i]); },
      [&]() {
        if (progress) progress(std::min<std::size_t>(prefix_points, options.points), options.points);
      });
  if (!failure.empty()) throw RuntimeFailure(failure);
  if (progress) progress(options.points, options.points);

  SurfaceSamples out;
  out.joints = joints;
  out.reference = reference;
  out.points.resize(n, static_cast<Eigen::Index>(options.points));
  std::vector<Eigen::VectorXd> images;
  std::size_t k = 0;
  for (std::uint64_t c = 0; k < options.points; ++c) {
    const ChunkResult& chunk = finished.at(c);
    out.collision_checks += chunk.checks;
    for (const Eigen::VectorXd& p : chunk.points) {
      if (k == options.points) break;
      out.points.col(static_cast<Eigen::Index>(k++)) = p;
      ++out.segments;
      // Every combination of ±one turn on the periodic joints whose border the
      // point is near (corners included): up to 3^n_R - 1 images.
      std::size_t combos = 1;
      for (Eigen::Index i = 0; i < n; ++i) combos *= 3;
      for (std::size_t code = 0; code < combos; ++code) {
        Eigen::VectorXd image = p;
        bool keep = true, shifted = false;
        std::size_t digits = code;
        for (Eigen::Index i = 0; i < n && keep; ++i, digits /= 3) {
          const int shift = static_cast<int>(digits % 3) - 1;  // -1, 0, +1 turn
          if (shift == 0) continue;
          const double w = upper[i] - lower[i];
          const bool near = shift > 0 ? p[i] - lower[i] < options.image_margin : upper[i] - p[i] < options.image_margin;
          keep = periodic[static_cast<std::size_t>(i)] && near;
          shifted = true;
          image[i] += shift * w;
        }
        if (keep && shifted) images.push_back(image);
      }
    }
  }
  out.images.resize(n, static_cast<Eigen::Index>(images.size()));
  for (std::size_t i = 0; i < images.size(); ++i) out.images.col(static_cast<Eigen::Index>(i)) = images[i];
  return out;
}

}  // namespace hycol
