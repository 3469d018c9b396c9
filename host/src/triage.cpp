#include "hycol/triage.hpp"

#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <functional>
#include <random>
#include <thread>

#include "hycol/capsule_distance.hpp"
#include "hycol/capsule_jacobian.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/parallel.hpp"
#include "hycol/srdf.hpp"

namespace hycol {

const char* pair_class_name(PairClass c) {
  switch (c) {
    case PairClass::Never: return "never";
    case PairClass::Always: return "always";
    case PairClass::Capsule: return "capsule";
    case PairClass::JointSpace: return "joint_space";
  }
  return "?";
}

std::string pair_name(const std::string& a, const std::string& b) { return a < b ? a + "|" + b : b + "|" + a; }

namespace {

constexpr std::uint64_t kChunk = 1024;


struct PairTask {
  int a = -1, b = -1;  // body indices, name order
};

struct Accumulator {
  std::uint64_t collisions = 0, capsule_collisions = 0, false_positives = 0, false_negatives = 0;
  std::uint64_t distance_samples = 0;
  double lower_bound_sum = 0;  // over the distance samples
  double min_distance = std::numeric_limits<double>::infinity();
};

fcl::AABBd body_box(CollisionData& cdata, const Body& body) {
  fcl::AABBd box = cdata.object(static_cast<std::size_t>(body.elements[0])).getAABB();
  for (std::size_t i = 1; i < body.elements.size(); ++i) box += cdata.object(static_cast<std::size_t>(body.elements[i])).getAABB();
  return box;
}

double box_distance(const fcl::AABBd& a, const fcl::AABBd& b) {
  double sq = 0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, a.min_[i] - b.max_[i], b.min_[i] - a.max_[i]});
    sq += gap * gap;
  }
  return std::sqrt(sq);
}

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", metres * 1000);
  return buf;
}
std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", share * 100);
  return buf;
}

void classify(const Model& model, const TriageOptions& o, PairReport& p) {
  std::string joints;
  for (int q : p.joints) joints += (joints.empty() ? "" : ", ") + model.actuated_joint(q).name;
  const std::string lost = "capsules lose " + percent(p.capsule_false_positive_rate) + " of the free range";
  if (p.collision_rate >= o.always_rate) {
    p.cls = PairClass::Always;
    p.reason = "in collision in " + percent(p.collision_rate) + " of samples (touching at the joint): disabled";
  } else if (p.collisions == 0 && p.min_distance > o.never_margin) {
    p.cls = PairClass::Never;
    p.reason = "no collision in " + std::to_string(p.samples) + " samples, mesh distance >= " + mm(p.min_distance) +
               " throughout: dropped";
  } else if (p.mean_distance >= 0 && p.mean_distance < o.close_mean_distance &&
             p.joints.size() <= o.max_joint_space_joints &&
             p.capsule_false_positive_rate > o.capsule_cost_share) {
    p.cls = PairClass::JointSpace;
    p.reason = "within " + mm(p.mean_distance) + " on average across " + joints + "; " + lost;
  } else {
    p.cls = PairClass::Capsule;
    if (p.collisions == 0)
      p.reason = "no collision seen but within " + mm(p.min_distance) + " (margin " + mm(o.never_margin) + "); " + lost;
    else if (p.mean_distance >= 0 && p.mean_distance < o.close_mean_distance &&
             p.joints.size() > o.max_joint_space_joints)
      p.reason = "close on average but " + std::to_string(p.joints.size()) + " joints apart; " + lost;
    else
      p.reason = "collides in " + percent(p.collision_rate) + " of samples; " + lost;
  }
}

}  // namespace

TriageResult triage(const Robot& robot, const RobotCapsules& capsules, const TriageOptions& options,
                    const TriageProgress& progress) {
  const Model& model = robot.model;
  const std::vector<Body>& bodies = capsules.bodies;
  if (options.samples == 0) throw InputError("--samples: must be positive");
  auto body_name = [&](int b) { return model.links[static_cast<std::size_t>(bodies[static_cast<std::size_t>(b)].link)].name; };

  // Disabled pairs: SRDF, then the robot config.
  std::map<std::string, std::string> disabled;
  auto disable = [&](const std::string& la, const std::string& lb, const std::string& why, const std::string& at) {
    const int a = model.link_index(la), b = model.link_index(lb);
    if (a < 0 || b < 0) throw InputError(at + ": unknown link '" + (a < 0 ? la : lb) + "'");
    const int ba = body_of_link(bodies, a), bb = body_of_link(bodies, b);
    if (ba < 0 || bb < 0 || ba == bb) return;  // no geometry, or the same rigid body
    disabled.emplace(pair_name(body_name(ba), body_name(bb)), why);
  };
  if (!robot.srdf_path.empty())
    for (const DisabledCollision& d : read_srdf_disabled_collisions(robot.srdf_path))
      disable(d.link1, d.link2, "SRDF: " + (d.reason.empty() ? std::string("disabled") : d.reason),
              robot.srdf_path + ":" + std::to_string(d.line));
  for (const auto& [a, b] : robot.ignored_pairs)
    disable(model.links[static_cast<std::size_t>(a)].name, model.links[static_cast<std::size_t>(b)].name,
            "robot config: ignore_pairs", robot.config.path);

  TriageResult result;
  result.options = options;
  std::vector<PairTask> tasks;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      int a = static_cast<int>(i), b = static_cast<int>(j);
      if (body_name(b) < body_name(a)) std::swap(a, b);
      const std::string name = pair_name(body_name(a), body_name(b));
      auto it = disabled.find(name);
      if (it != disabled.end()) {
        result.disabled.push_back({name, it->second});
        continue;
      }
      tasks.push_back({a, b});
    }
  std::sort(tasks.begin(), tasks.end(), [&](const PairTask& x, const PairTask& y) {
    return pair_name(body_name(x.a), body_name(x.b)) < pair_name(body_name(y.a), body_name(y.b));
  });
  std::sort(result.disabled.begin(), result.disabled.end(),
            [](const DisabledPair& x, const DisabledPair& y) { return x.name < y.name; });

  const CollisionModel cmodel(model);
  const std::uint64_t chunks = (options.samples + kChunk - 1) / kChunk;
  std::vector<std::vector<Accumulator>> per_chunk(chunks, std::vector<Accumulator>(tasks.size()));
  // A pair seen colliding needs no more exact distances beyond the distance samples.
  std::vector<std::atomic<bool>> collided(tasks.size());
  for (auto& c : collided) c = false;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::vector<Eigen::VectorXd> distance_configurations(std::min(options.samples, options.distance_samples));
  std::mutex failure_mutex;
  std::string failure;

  const unsigned threads = thread_count(options.threads, chunks);
  // One CollisionData per thread, reused by the distance phase.
  std::vector<CollisionData> cdatas;
  for (unsigned i = 0; i < threads; ++i) cdatas.emplace_back(cmodel);

  auto worker = [&](CollisionData& cdata) {
    try {
      Data data(model);
      Eigen::VectorXd q(model.nq());
      std::vector<fcl::AABBd> boxes(bodies.size());
      std::vector<Capsule<double>> placed(bodies.size());
      for (std::uint64_t chunk = next++; chunk < chunks; chunk = next++) {
        std::mt19937_64 rng = chunk_generator(options.seed, chunk);
        std::vector<Accumulator>& acc = per_chunk[chunk];
        const std::uint64_t first = chunk * kChunk, last = std::min(options.samples, first + kChunk);
        for (std::uint64_t s = first; s < last; ++s) {
          for (int i = 0; i < model.nq(); ++i) {
            const Interval& r = model.sampling_range[static_cast<std::size_t>(i)];
            q[i] = r.lower + (r.upper - r.lower) * uniform01(rng);
          }
          if (s < distance_configurations.size()) distance_configurations[s] = q;
          forward_kinematics(model, data, q);
          cdata.update(data);
          for (std::size_t b = 0; b < bodies.size(); ++b) {
            boxes[b] = body_box(cdata, bodies[b]);
            placed[b] = place(capsules.fits[b].capsule, data.link_placement[static_cast<std::size_t>(bodies[b].link)]);
          }
          for (std::size_t t = 0; t < tasks.size(); ++t) {
            const Body& A = bodies[static_cast<std::size_t>(tasks[t].a)];
            const Body& B = bodies[static_cast<std::size_t>(tasks[t].b)];
            Accumulator& a = acc[t];
            const double gap = box_distance(boxes[static_cast<std::size_t>(tasks[t].a)], boxes[static_cast<std::size_t>(tasks[t].b)]);
            const double capsule_d =
                capsule_distance(placed[static_cast<std::size_t>(tasks[t].a)], placed[static_cast<std::size_t>(tasks[t].b)])
                    .distance;
            const bool capsule_hit = capsule_d <= 0;
            // The capsules contain the geometry, so their distance is a lower
            // bound of the mesh distance: apart capsules mean apart meshes.
            const bool maybe_hit = gap <= 0 && (capsule_hit || !options.trust_capsule_bounds);
            const bool hit = maybe_hit && collide_elements(cdata, A.elements, B.elements);
            a.collisions += hit;
            a.capsule_collisions += capsule_hit;
            a.false_positives += capsule_hit && !hit;
            a.false_negatives += hit && !capsule_hit;
            if (hit) collided[t] = true;
            const double lower_bound = std::max({0.0, gap, capsule_d});
            const bool distance_sample = s < options.distance_samples;
            if (distance_sample) {
              a.lower_bound_sum += hit ? 0.0 : lower_bound;
              ++a.distance_samples;
            }
            if (!hit && !collided[t] && lower_bound < options.never_margin) {
              // A pair that has not collided may still be dropped: its minimum must be exact near the margin.
              a.min_distance =
                  std::min(a.min_distance, std::max(0.0, distance_elements(cdata, A.elements, B.elements).distance));
            } else if (!hit) {
              a.min_distance = std::min(a.min_distance, lower_bound);
            }
          }
        }
        done += last - first;
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (failure.empty()) failure = e.what();
      next = chunks;
    }
  };
  run_parallel(
      threads, [&](unsigned i) { worker(cdatas[i]); },
      [&]() {
        if (progress) progress(done, options.samples);
      });
  if (!failure.empty()) throw RuntimeFailure("triage: " + failure);
  if (progress) progress(options.samples, options.samples);

  // Reduce in chunk order: the sums do not depend on which thread ran what.
  std::vector<PairReport> reports;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    PairReport p;
    p.body_a = tasks[t].a;
    p.body_b = tasks[t].b;
    p.name = pair_name(body_name(p.body_a), body_name(p.body_b));
    p.joints = joints_between(model, bodies[static_cast<std::size_t>(p.body_a)].link,
                              bodies[static_cast<std::size_t>(p.body_b)].link);
    p.samples = options.samples;
    Accumulator total;
    for (const auto& chunk : per_chunk) {
      const Accumulator& a = chunk[t];
      total.collisions += a.collisions;
      total.capsule_collisions += a.capsule_collisions;
      total.false_positives += a.false_positives;
      total.false_negatives += a.false_negatives;
      total.distance_samples += a.distance_samples;
      total.lower_bound_sum += a.lower_bound_sum;
      total.min_distance = std::min(total.min_distance, a.min_distance);
    }
    p.collisions = total.collisions;
    p.collision_rate = static_cast<double>(total.collisions) / static_cast<double>(p.samples);
    p.distance_samples = total.distance_samples;
    p.mean_distance_lower_bound =
        total.distance_samples ? total.lower_bound_sum / static_cast<double>(total.distance_samples) : 0;
    p.mean_distance = -1;
    p.min_distance = total.collisions ? 0.0 : total.min_distance;
    p.capsule_collisions = total.capsule_collisions;
    p.capsule_false_positives = total.false_positives;
    p.capsule_false_negatives = total.false_negatives;
    const std::uint64_t free = p.samples - p.collisions;
    p.capsule_false_positive_rate = free ? static_cast<double>(total.false_positives) / static_cast<double>(free) : 0;
    reports.push_back(std::move(p));
  }

  // Exact mean mesh distance where it can decide "close in every configuration":
  // a pair whose lower-bound mean is already above the threshold is not close.
  std::vector<std::size_t> candidates;
  for (std::size_t t = 0; t < reports.size(); ++t)
    if (reports[t].distance_samples > 0 && reports[t].mean_distance_lower_bound < options.close_mean_distance)
      candidates.push_back(t);
  const std::size_t k = distance_configurations.size();
  std::vector<double> exact(candidates.size() * k, 0.0);
  std::atomic<std::size_t> next_sample{0};
  auto distance_worker = [&](CollisionData& cdata) {
    try {
      Data data(model);
      for (std::size_t s = next_sample++; s < k; s = next_sample++) {
        forward_kinematics(model, data, distance_configurations[s]);
        cdata.update(data);
        for (std::size_t c = 0; c < candidates.size(); ++c) {
          const PairTask& task = tasks[candidates[c]];
          const Body& A = bodies[static_cast<std::size_t>(task.a)];
          const Body& B = bodies[static_cast<std::size_t>(task.b)];
          exact[c * k + s] = collide_elements(cdata, A.elements, B.elements)
                                 ? 0.0
                                 : std::max(0.0, distance_elements(cdata, A.elements, B.elements).distance);
        }
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (failure.empty()) failure = e.what();
      next_sample = k;
    }
  };
  if (!candidates.empty() && k > 0) {
    run_parallel(threads, [&](unsigned i) { distance_worker(cdatas[i]); }, {});
    if (!failure.empty()) throw RuntimeFailure("triage: " + failure);
  }
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    double sum = 0;
    for (std::size_t s = 0; s < k; ++s) sum += exact[c * k + s];
    reports[candidates[c]].mean_distance = sum / static_cast<double>(k);
  }
  for (PairReport& p : reports) {
    classify(model, options, p);
    result.pairs.push_back(std::move(p));
  }
  return result;
}

}  // namespace hycol
