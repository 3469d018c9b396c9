#include "bench_robots.hpp"

#include <memory>
#include <random>

namespace hycol::bench {
namespace {
const Robot* load_once(const std::string& relative, std::unique_ptr<Robot>& slot, std::string& saved_error,
                       std::string* error) {
  if (!slot && saved_error.empty()) {
    try {
      slot = std::make_unique<Robot>(load_robot(std::string(HYCOL_SOURCE_DIR) + "/" + relative));
    } catch (const std::exception& e) {
      saved_error = e.what();
    }
  }
  if (error) *error = saved_error;
  return slot.get();
}
}  // namespace

const Robot* solo12(std::string* error) {
  static std::unique_ptr<Robot> robot;
  static std::string saved;
  return load_once("host/robots/solo12/robot.yaml", robot, saved, error);
}

const Robot* hookquad(std::string* error) {
  static std::unique_ptr<Robot> robot;
  static std::string saved;
  return load_once("host/robots/hookquad/robot.yaml", robot, saved, error);
}

std::vector<Eigen::VectorXd> random_configurations(const Model& model, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int n = 0; n < count; ++n) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      const auto& r = model.sampling_range[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(r.lower, r.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

fcl::Transform3d capsule_frame(const Capsule<double>& c) {
  fcl::Transform3d x = fcl::Transform3d::Identity();
  x.translation() = 0.5 * (c.a + c.b);
  const Eigen::Vector3d axis = c.b - c.a;
  if (axis.norm() > 0) x.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return x;
}

}  // namespace hycol::bench
