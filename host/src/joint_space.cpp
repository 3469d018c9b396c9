#include "hycol/joint_space.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/parallel.hpp"
#include "hycol/surface_sampling.hpp"
#include "hycol/triage.hpp"

namespace hycol {

JointSpaceProblem joint_space_problem(const Robot& robot, const std::string& pair) {
  const Model& model = robot.model;
  const std::size_t bar = pair.find('|');
  if (bar == std::string::npos || pair.find('|', bar + 1) != std::string::npos)
    throw InputError("--pair: '" + pair + "' is not of the form BODY_A|BODY_B");
  JointSpaceProblem p;
  p.robot = robot.config.name;
  p.bodies = collision_bodies(model);
  auto body = [&](const std::string& name) {
    const int link = model.link_index(name);
    const int b = link < 0 ? -1 : body_of_link(p.bodies, link);
    if (b < 0 || p.bodies[static_cast<std::size_t>(b)].link != link)
      throw InputError("--pair: '" + name + "' is not a collision body of " + robot.config.name +
                       " (bodies are named by their root link; see `hycol pairs`)");
    return b;
  };
  std::string a = pair.substr(0, bar), b = pair.substr(bar + 1);
  if (b < a) std::swap(a, b);
  p.pair = pair_name(a, b);
  p.body_a = body(a);
  p.body_b = body(b);
  if (p.body_a == p.body_b) throw InputError("--pair: '" + pair + "' names the same body twice");
  p.joints = joints_between(model, p.a().link, p.b().link);
  if (p.joints.empty() || p.joints.size() > 4)
    throw InputError("--pair: " + p.pair + " has " + std::to_string(p.joints.size()) +
                     " joints between its bodies; the joint-space model takes 1 to 4");
  const auto n = static_cast<Eigen::Index>(p.joints.size());
  p.lower.resize(n);
  p.upper.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int q = p.joints[static_cast<std::size_t>(i)];
    const Interval& r = model.sampling_range[static_cast<std::size_t>(q)];
    p.joint_names.push_back(model.actuated_joint(q).name);
    p.lower[i] = r.lower;
    p.upper[i] = r.upper;
    p.periodic.push_back(is_periodic(model, q));
  }
  p.reference = Eigen::VectorXd::Zero(model.nq());
  for (int q = 0; q < model.nq(); ++q) {
    const Interval& r = model.sampling_range[static_cast<std::size_t>(q)];
    p.reference[q] = std::clamp(0.0, r.lower, r.upper);
  }
  return p;
}

struct CollisionLabeler::State {
  const Robot& robot;
  const JointSpaceProblem& problem;
  unsigned threads;
  CollisionModel cmodel;
  std::vector<CollisionData> cdatas;
  std::vector<Data> datas;
  State(const Robot& r, const JointSpaceProblem& p, unsigned t)
      : robot(r), problem(p), threads(thread_count(t, ~0ull)), cmodel(r.model) {
    for (unsigned i = 0; i < threads; ++i) {
      cdatas.emplace_back(cmodel);
      datas.emplace_back(r.model);
    }
  }
};

CollisionLabeler::CollisionLabeler(const Robot& robot, const JointSpaceProblem& problem, unsigned threads)
    : state_(std::make_unique<State>(robot, problem, threads)) {}
CollisionLabeler::~CollisionLabeler() = default;

std::vector<std::uint8_t> CollisionLabeler::operator()(const Eigen::MatrixXd& q, const LabelProgress& progress) {
  State& s = *state_;
  const JointSpaceProblem& problem = s.problem;
  if (q.rows() != problem.dimension()) throw InputError("label: configurations have the wrong dimension");
  const Model& model = s.robot.model;
  const auto total = static_cast<std::size_t>(q.cols());
  std::vector<std::uint8_t> labels(total, 0);
  constexpr std::size_t kChunk = 64;
  const unsigned threads = std::min<unsigned>(s.threads, static_cast<unsigned>(std::max<std::size_t>(total / kChunk, 1)));
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  std::string failure;
  auto work = [&](unsigned t) {
    try {
      Eigen::VectorXd full = problem.reference;
      for (std::size_t begin = next.fetch_add(kChunk); begin < total; begin = next.fetch_add(kChunk)) {
        const std::size_t end = std::min(total, begin + kChunk);
        for (std::size_t k = begin; k < end; ++k) {
          for (std::size_t i = 0; i < problem.joints.size(); ++i)
            full[problem.joints[i]] = q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
          forward_kinematics(model, s.datas[t], full);
          s.cdatas[t].update(s.datas[t]);
          labels[k] = collide_elements(s.cdatas[t], problem.a().elements, problem.b().elements) ? 1 : 0;
        }
        done += end - begin;
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (failure.empty()) failure = e.what();
      next = total;
    }
  };
  if (threads <= 1) work(0);
  else
    run_parallel(threads, work, [&]() {
      if (progress) progress(done, total);
    });
  if (!failure.empty()) throw RuntimeFailure(failure);
  if (progress) progress(total, total);
  return labels;
}

}  // namespace hycol
