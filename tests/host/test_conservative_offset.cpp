// Conservative offsets: empirical (validation), certified (branch and bound), metrics.
#include <gtest/gtest.h>

#include "hycol/conservative_offset.hpp"
#include "hycol/distance_dataset.hpp"
#include "hycol/mlp_training.hpp"
#include "test_support.hpp"

namespace {

// d̂ = d_true + bias: a model whose errors are known exactly.
class Shifted final : public hycol::DistanceModel {
 public:
  explicit Shifted(double bias) : bias_(bias) {}
  int dimension() const override { return 1; }
  double evaluate(const double* q, double* g) const override {
    if (g) g[0] = 1;
    return q[0] + bias_;
  }
  double lipschitz_bound(const double*, double) const override { return 1; }
  std::string kind() const override { return "test"; }
  std::string spec() const override { return "shifted"; }
  std::size_t size() const override { return 1; }
  std::string size_unit() const override { return "parameters"; }

 private:
  double bias_;
};

hycol::DistanceSet line(int count) {
  hycol::DistanceSet s;
  s.q.resize(1, count);
  s.d.resize(count);
  s.witness = Eigen::MatrixXd::Zero(1, count);
  for (int k = 0; k < count; ++k) s.q(0, k) = s.d[k] = -1.0 + 2.0 * (k + 0.5) / count;  // d = q
  return s;
}

TEST(ConservativeOffset, EmpiricalIsTheLargestPredictionOnCollidingConfigurations) {
  const hycol::DistanceSet s = line(1000);  // colliding where q < 0
  EXPECT_NEAR(hycol::empirical_offset(Shifted(0.05), s), 0.05 - 0.001, 1e-12);
  EXPECT_EQ(hycol::empirical_offset(Shifted(-0.2), s), 0.0) << "never negative";
  const hycol::Classification c = hycol::classify(Shifted(0.05), s, 0.0);
  EXPECT_EQ(c.colliding, 500u);
  EXPECT_EQ(c.false_negatives, 25u);  // q in (-0.05, 0)
  const hycol::Classification safe = hycol::classify(Shifted(0.05), s, hycol::empirical_offset(Shifted(0.05), s));
  EXPECT_EQ(safe.false_negatives, 0u);
  EXPECT_EQ(safe.false_positives, 0u);
  const hycol::Classification lost = hycol::classify(Shifted(-0.1), s, 0.0);
  EXPECT_EQ(lost.false_positives, 50u);
  EXPECT_NEAR(lost.lost_range_pct(), 10.0, 1e-12);
}

TEST(ConservativeOffset, MetricsSplitValidationAndTest) {
  const hycol::DistanceSet validation = line(100), test = line(10000);
  const hycol::OffsetMetrics m = hycol::offset_metrics(Shifted(0.05), validation, test);
  EXPECT_NEAR(m.offset_empirical, 0.04, 1e-12);  // validation's last colliding q is -0.01
  EXPECT_NEAR(m.offset_test_min, 0.0499, 1e-12);
  EXPECT_EQ(m.false_negatives, 50u) << "the test set finds what validation missed: q in (-0.01, 0)";
  EXPECT_NEAR(m.rmse, 0.05, 1e-12);
  EXPECT_EQ(m.test_size, 10000u);
}

// A trained network on the bundled robot's shoulder: the certificate covers
// every colliding test configuration, so it is at least the empirical offset
// and leaves no false negative on the held-out test set.
TEST(ConservativeOffset, CertifiedCoversTheHeldOutTestSet) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const hycol::JointSpaceProblem problem = hycol::joint_space_problem(robot, "base_link|FL_UPPER_LEG");
  hycol::DatasetOptions o;
  o.surface_points = 1500;
  o.train = 4000;
  o.validation = 4000;
  o.test = 20000;
  o.grid_resolution = 64;
  const hycol::JointSpaceDataset ds = hycol::build_dataset(robot, problem, o);
  hycol::MlpTrainingOptions t;
  t.max_iterations = 40;
  const hycol::Mlp net = hycol::train_mlp({4, 8, 1}, ds.train, ds.validation, t);
  Eigen::MatrixXd all(2, ds.surface.cols() + ds.images.cols());
  all << ds.surface, ds.images;
  const hycol::SurfaceDistance surface(all);
  hycol::CollisionLabeler labeler(robot, ds.problem);
  hycol::CertificateOptions co;
  co.coverage_margin = ds.surface_spacing_max / 2;
  const hycol::Certificate cert = hycol::certify_offset(net, labeler, ds.problem, surface, ds.grid,
                                                        net.lipschitz_global(), co);
  const hycol::OffsetMetrics m = hycol::offset_metrics(net, ds.validation, ds.test);
  RecordProperty("certified", hycol::test::sci(cert.offset));
  RecordProperty("empirical", hycol::test::sci(m.offset_empirical));
  EXPECT_TRUE(cert.converged);
  EXPECT_GE(cert.offset, m.offset_empirical);
  EXPECT_GE(cert.offset, m.offset_test_min);
  EXPECT_GE(cert.offset, cert.lower_bound);
  EXPECT_LE(cert.offset, cert.lower_bound + co.tolerance + 1e-12);
  EXPECT_EQ(hycol::classify(net, ds.test, cert.offset).false_negatives, 0u);
  // The one-shot Lipschitz form is valid too, but far looser.
  EXPECT_GT(cert.lipschitz_formula, cert.offset);
}

}  // namespace
