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
  std::uint64_t collisions = 0;
  // Per combination of the two bodies' alternatives (CoverAlternative order).
  std::vector<std::uint64_t> capsule_collisions, false_positives, false_negatives;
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

struct AlternativeCounts {
  std::vector<std::uint64_t> capsule_collisions, false_negatives;  // per alternative
};

std::size_t best_alternative(const PairReport& p) {
  std::size_t best = 0;
  for (std::size_t c = 1; c < p.alternatives.size(); ++c)
    if (p.alternatives[c].false_positives < p.alternatives[best].false_positives) best = c;
  return best;
}

void choose_alternative(PairReport& p, std::size_t c, const AlternativeCounts& counts) {
  p.chosen = c;
  p.capsule_collisions = counts.capsule_collisions[c];
  p.capsule_false_negatives = counts.false_negatives[c];
  p.capsule_false_positives = p.alternatives[c].false_positives;
  p.capsule_false_positive_rate = p.alternatives[c].false_positive_rate;
}

// Per loose body: the fewest capsules within cover_gain_share of the one
// capsule's loss from the best, over its capsule pairs (the other body as one
// capsule); then, while the firmware's capacities are exceeded, the body whose
// step down to fewer capsules costs least steps down.
std::vector<BodyCover> choose_covers(const RobotCapsules& capsules, const TriageOptions& o,
                                     const std::vector<PairReport>& reports) {
  const std::size_t n = capsules.bodies.size();
  std::vector<BodyCover> covers(n);
  std::vector<bool> used(n, false);
  for (std::size_t b = 0; b < n; ++b) covers[b].false_positives.assign(1 + capsules.fits[b].covers.size(), 0);
  for (const PairReport& p : reports) {
    if (p.cls != PairClass::Capsule) continue;
    const auto a = static_cast<std::size_t>(p.body_a), b = static_cast<std::size_t>(p.body_b);
    used[a] = used[b] = true;
    const std::size_t nb = covers[b].false_positives.size();
    for (std::size_t k = 0; k < covers[a].false_positives.size(); ++k)
      covers[a].false_positives[k] += p.alternatives[k * nb].false_positives;
    for (std::size_t k = 0; k < nb; ++k) covers[b].false_positives[k] += p.alternatives[k].false_positives;
  }
  for (BodyCover& c : covers) {
    const auto& fp = c.false_positives;
    const std::uint64_t best = *std::min_element(fp.begin(), fp.end());
    const double tolerance = o.cover_gain_share * static_cast<double>(fp[0]);
    while (static_cast<double>(fp[c.cover]) > static_cast<double>(best) + tolerance) ++c.cover;
  }
  auto count_of = [&](std::size_t b, std::size_t k) { return fit_alternative(capsules.fits[b], k).size(); };
  for (std::size_t step = 0; step < 4 * n; ++step) {
    std::size_t total_capsules = 0, total_pairs = 0;
    for (std::size_t b = 0; b < n; ++b) total_capsules += used[b] ? count_of(b, covers[b].cover) : 0;
    for (const PairReport& p : reports)
      if (p.cls == PairClass::Capsule)
        total_pairs += count_of(static_cast<std::size_t>(p.body_a), covers[static_cast<std::size_t>(p.body_a)].cover) *
                       count_of(static_cast<std::size_t>(p.body_b), covers[static_cast<std::size_t>(p.body_b)].cover);
    if (total_capsules <= o.max_capsules && total_pairs <= o.max_capsule_pairs) break;
    std::size_t pick = n;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b) {
      if (covers[b].cover == 0) continue;
      const double cost = static_cast<double>(covers[b].false_positives[covers[b].cover - 1]) -
                          static_cast<double>(covers[b].false_positives[covers[b].cover]);
      if (cost < least) {
        least = cost;
        pick = b;
      }
    }
    if (pick == n) break;  // every body at one capsule: the model's own check reports the capacity
    --covers[pick].cover;
  }
  for (std::size_t b = 0; b < n; ++b) covers[b].capsules = count_of(b, covers[b].cover);
  return covers;
}

// "base_link as 3 capsules (1: 29.78%, 2: 10.1%, 3: 4.2%, 4: 4.0%)", for the
// pair's loose bodies, the other body as chosen.
template <class Name>
std::string alternatives_text(const PairReport& p, const Name& body_name) {
  std::string out;
  const std::size_t nb = [&] {
    std::size_t m = 0;
    for (const CoverAlternative& a : p.alternatives) m = std::max(m, a.cover_b + 1);
    return m;
  }();
  const std::size_t na = p.alternatives.size() / nb;
  const CoverAlternative& chosen = p.alternatives[p.chosen];
  auto side = [&](int body, std::size_t count, bool is_a) {
    std::string s = body_name(body) + " as " + std::to_string(is_a ? chosen.capsules_a : chosen.capsules_b) +
                    " capsule" + ((is_a ? chosen.capsules_a : chosen.capsules_b) > 1 ? "s" : "") + " (";
    for (std::size_t k = 0; k < count; ++k) {
      const CoverAlternative& alt = p.alternatives[is_a ? k * nb + chosen.cover_b : chosen.cover_a * nb + k];
      s += (k ? ", " : "") + std::to_string(is_a ? alt.capsules_a : alt.capsules_b) + ": " +
           percent(alt.false_positive_rate);
    }
    return s + ")";
  };
  if (na > 1) out = side(p.body_a, na, true);
  if (nb > 1) out += (out.empty() ? "" : "; ") + side(p.body_b, nb, false);
  return out;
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

  // Per body, per alternative (fit_alternative's order): its capsules in the link frame.
  std::vector<std::vector<std::vector<Capsule<double>>>> local(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (std::size_t k = 0; k <= capsules.fits[b].covers.size(); ++k)
      local[b].push_back(fit_alternative(capsules.fits[b], k));

  const unsigned threads = thread_count(options.threads, chunks);
  // One CollisionData per thread, reused by the distance phase.
  std::vector<CollisionData> cdatas;
  for (unsigned i = 0; i < threads; ++i) cdatas.emplace_back(cmodel);

  auto worker = [&](CollisionData& cdata) {
    try {
      Data data(model);
      Eigen::VectorXd q(model.nq());
      std::vector<fcl::AABBd> boxes(bodies.size());
      // Per body, per alternative: its capsules in the world.
      std::vector<std::vector<std::vector<Capsule<double>>>> placed(bodies.size());
      std::vector<double> combo_distance;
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
            const Eigen::Isometry3d& frame = data.link_placement[static_cast<std::size_t>(bodies[b].link)];
            placed[b].resize(local[b].size());
            for (std::size_t k = 0; k < local[b].size(); ++k) {
              placed[b][k].clear();
              for (const Capsule<double>& c : local[b][k]) placed[b][k].push_back(place(c, frame));
            }
          }
          for (std::size_t t = 0; t < tasks.size(); ++t) {
            const Body& A = bodies[static_cast<std::size_t>(tasks[t].a)];
            const Body& B = bodies[static_cast<std::size_t>(tasks[t].b)];
            Accumulator& a = acc[t];
            const double gap = box_distance(boxes[static_cast<std::size_t>(tasks[t].a)], boxes[static_cast<std::size_t>(tasks[t].b)]);
            const auto& alt_a = placed[static_cast<std::size_t>(tasks[t].a)];
            const auto& alt_b = placed[static_cast<std::size_t>(tasks[t].b)];
            const std::size_t combos = alt_a.size() * alt_b.size();
            if (a.false_positives.empty()) {
              a.capsule_collisions.assign(combos, 0);
              a.false_positives.assign(combos, 0);
              a.false_negatives.assign(combos, 0);
            }
            // Every alternative contains the geometry, so each one's distance
            // is a lower bound of the mesh distance; the largest is the best.
            combo_distance.assign(combos, 0.0);
            double capsule_d = -std::numeric_limits<double>::infinity();
            for (std::size_t ka = 0; ka < alt_a.size(); ++ka)
              for (std::size_t kb = 0; kb < alt_b.size(); ++kb) {
                double d = std::numeric_limits<double>::infinity();
                for (const Capsule<double>& ca : alt_a[ka])
                  for (const Capsule<double>& cb : alt_b[kb]) d = std::min(d, capsule_distance(ca, cb).distance);
                combo_distance[ka * alt_b.size() + kb] = d;
                capsule_d = std::max(capsule_d, d);
              }
            // Apart capsules mean apart meshes.
            const bool maybe_hit = gap <= 0 && (capsule_d <= 0 || !options.trust_capsule_bounds);
            const bool hit = maybe_hit && collide_elements(cdata, A.elements, B.elements);
            a.collisions += hit;
            for (std::size_t c = 0; c < combos; ++c) {
              const bool capsule_hit = combo_distance[c] <= 0;
              a.capsule_collisions[c] += capsule_hit;
              a.false_positives[c] += capsule_hit && !hit;
              a.false_negatives[c] += hit && !capsule_hit;
            }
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
  std::vector<AlternativeCounts> alt_counts;  // per report
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    PairReport p;
    p.body_a = tasks[t].a;
    p.body_b = tasks[t].b;
    p.name = pair_name(body_name(p.body_a), body_name(p.body_b));
    p.joints = joints_between(model, bodies[static_cast<std::size_t>(p.body_a)].link,
                              bodies[static_cast<std::size_t>(p.body_b)].link);
    p.samples = options.samples;
    Accumulator total;
    const auto& local_a = local[static_cast<std::size_t>(p.body_a)];
    const auto& local_b = local[static_cast<std::size_t>(p.body_b)];
    const std::size_t nb = local_b.size();
    const std::size_t combos = local_a.size() * nb;
    total.capsule_collisions.assign(combos, 0);
    total.false_positives.assign(combos, 0);
    total.false_negatives.assign(combos, 0);
    for (const auto& chunk : per_chunk) {
      const Accumulator& a = chunk[t];
      total.collisions += a.collisions;
      for (std::size_t c = 0; c < combos && c < a.false_positives.size(); ++c) {
        total.capsule_collisions[c] += a.capsule_collisions[c];
        total.false_positives[c] += a.false_positives[c];
        total.false_negatives[c] += a.false_negatives[c];
      }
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
    const std::uint64_t free = p.samples - p.collisions;
    for (std::size_t c = 0; c < combos; ++c) {
      CoverAlternative alt;
      alt.cover_a = c / nb;
      alt.cover_b = c % nb;
      alt.capsules_a = local_a[alt.cover_a].size();
      alt.capsules_b = local_b[alt.cover_b].size();
      alt.false_positives = total.false_positives[c];
      alt.false_negatives = total.false_negatives[c];
      alt.false_positive_rate = free ? static_cast<double>(alt.false_positives) / static_cast<double>(free) : 0;
      p.alternatives.push_back(alt);
    }
    alt_counts.push_back({total.capsule_collisions, total.false_negatives});
    // Classified on the alternative that loses least; set to the chosen one below.
    choose_alternative(p, best_alternative(p), alt_counts.back());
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
  for (PairReport& p : reports) classify(model, options, p);
  result.covers = choose_covers(capsules, options, reports);
  for (std::size_t t = 0; t < reports.size(); ++t) {
    PairReport& p = reports[t];
    const std::size_t nb = local[static_cast<std::size_t>(p.body_b)].size();
    choose_alternative(p,
                       result.covers[static_cast<std::size_t>(p.body_a)].cover * nb +
                           result.covers[static_cast<std::size_t>(p.body_b)].cover,
                       alt_counts[t]);
    if (p.cls == PairClass::Capsule || p.cls == PairClass::JointSpace) classify(model, options, p);
    if (p.cls == PairClass::Capsule && p.alternatives.size() > 1) p.reason += "; " + alternatives_text(p, body_name);
    result.pairs.push_back(std::move(p));
  }
  return result;
}

}  // namespace hycol
