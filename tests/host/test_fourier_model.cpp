// Fourier baseline: the fit recovers trigonometric polynomials exactly and
// truncates by amplitude, interpolates the grid when every term is kept (the
// Nyquist split included), has an exact gradient and a valid Lipschitz bound,
// rejects bad grids with a message naming the field, and is deterministic and
// thread-safe.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hycol/fourier_model.hpp"
#include "test_support.hpp"

namespace {

using hycol::DistanceGrid;
using hycol::FourierModel;
using hycol::FourierTerm;
using hycol::fit_fourier;

constexpr double kPi = 3.141592653589793238462643383279;
using Frequency = std::array<int, hycol::kFourierMaxJoints>;
using Function = std::function<double(const Eigen::VectorXd&)>;

DistanceGrid sample_grid(const Eigen::VectorXd& lower, const std::vector<int>& resolution, const Function& f) {
  DistanceGrid grid;
  grid.lower = lower;
  grid.upper = lower.array() + 2 * kPi;
  grid.resolution = Eigen::Map<const Eigen::VectorXi>(resolution.data(), static_cast<Eigen::Index>(resolution.size()));
  grid.values.resize(grid.resolution.prod());
  for (Eigen::Index j = 0; j < grid.values.size(); ++j) grid.values[j] = f(grid.node(j));
  return grid;
}

// Random points a turn wider than the grid's range: the series is periodic,
// so off-range points must match too.
std::vector<Eigen::VectorXd> random_points(const Eigen::VectorXd& lower, int count, unsigned seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(-kPi, 3 * kPi);
  std::vector<Eigen::VectorXd> points;
  for (int p = 0; p < count; ++p) {
    Eigen::VectorXd q(lower.size());
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = lower[i] + uniform(generator);
    points.push_back(q);
  }
  return points;
}

std::set<Frequency> frequencies(const FourierModel& model) {
  std::set<Frequency> result;
  for (const FourierTerm& term : model.terms()) result.insert(term.frequency);
  return result;
}

double value(const FourierModel& model, const Eigen::VectorXd& q) { return model.evaluate(q.data(), nullptr); }

// The 2-D test polynomial, deliberately with a mixed frequency (1, -3).
double polynomial_2d(const Eigen::VectorXd& q) {
  return 0.3 + 0.5 * std::cos(q[0]) - 0.2 * std::sin(2 * q[1]) + 0.1 * std::cos(q[0] - 3 * q[1]);
}

// Smooth but not band-limited, so every frequency (and the Nyquist split) is populated.
double bumpy(const Eigen::VectorXd& q) {
  double sum = 0;
  for (Eigen::Index i = 0; i < q.size(); ++i) sum += std::sin(q[i] + 0.3 * static_cast<double>(i));
  return std::exp(sum) - 0.4 * std::cos(q[0] - q[q.size() - 1]);
}

void expect_gradient_matches_differences(const FourierModel& model, unsigned seed) {
  const double step = 1e-5;
  for (const Eigen::VectorXd& q : random_points(model.lower(), 50, seed)) {
    Eigen::VectorXd gradient(q.size());
    model.evaluate(q.data(), gradient.data());
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += step;
      minus[i] -= step;
      const double difference = (value(model, plus) - value(model, minus)) / (2 * step);
      EXPECT_NEAR(gradient[i], difference, 1e-6) << "joint " << i << " at " << q.transpose();
    }
  }
}

TEST(FourierModel, RecoversTrigonometricPolynomialExactly) {
  const Eigen::Vector2d lower(-kPi, -1.0);  // not 0: the phase shift of lower must be handled
  const FourierModel model = fit_fourier(sample_grid(lower, {16, 12}, polynomial_2d), 4);
  ASSERT_EQ(model.size(), 4u);
  EXPECT_EQ(model.dimension(), 2);
  EXPECT_EQ(model.kind(), "fourier");
  EXPECT_EQ(model.spec(), "fourier:4");
  EXPECT_EQ(model.size_unit(), "coefficients");
  EXPECT_EQ(frequencies(model), (std::set<Frequency>{{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 2, 0, 0}, {1, -3, 0, 0}}));
  double worst = 0;
  for (const Eigen::VectorXd& q : random_points(lower, 300, 1))
    worst = std::max(worst, std::abs(value(model, q) - polynomial_2d(q)));
  EXPECT_LT(worst, 1e-10);
}

TEST(FourierModel, SmallerKeepDropsTheWeakestTerm) {
  const Eigen::Vector2d lower(-kPi, -1.0);
  const FourierModel model = fit_fourier(sample_grid(lower, {16, 12}, polynomial_2d), 3);
  ASSERT_EQ(model.size(), 3u);
  // Strongest first: 0.5 cos(q0), then the 0.3 constant, then 0.2 sin(2 q1).
  const std::vector<Frequency> order{{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 2, 0, 0}};
  for (std::size_t t = 0; t < order.size(); ++t) EXPECT_EQ(model.terms()[t].frequency, order[t]) << "term " << t;
  EXPECT_NEAR(model.terms()[0].amplitude(), 0.5, 1e-12);
  EXPECT_NEAR(model.terms()[1].amplitude(), 0.3, 1e-12);
  EXPECT_NEAR(model.terms()[2].amplitude(), 0.2, 1e-12);
  for (const Eigen::VectorXd& q : random_points(lower, 100, 2))
    EXPECT_NEAR(value(model, q) - polynomial_2d(q), -0.1 * std::cos(q[0] - 3 * q[1]), 1e-10);
}

TEST(FourierModel, AllTermsInterpolateTheGrid) {
  // Noise fills the whole spectrum; mixed even and odd resolutions exercise the Nyquist split.
  std::mt19937_64 generator(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const DistanceGrid grid = sample_grid(Eigen::Vector3d(0.2, -2.0, 1.0), {6, 5, 4},
                                        [&](const Eigen::VectorXd&) { return uniform(generator); });
  const FourierModel model = fit_fourier(grid, 1000000);
  // Continuous frequencies per joint: N for odd N, N + 1 for even (±N/2 both);
  // 7 * 5 * 5 = 175 of them, in 87 conjugate pairs plus DC.
  EXPECT_EQ(model.size(), 88u);
  for (Eigen::Index j = 0; j < grid.values.size(); ++j)
    EXPECT_NEAR(value(model, grid.node(j)), grid.values[j], 1e-12) << "node " << j;
}

TEST(FourierModel, NyquistIsARealCosineTerm) {
  // (-1)^j on 8 nodes is cos(4 θ): one term, real between the nodes (zero halfway).
  DistanceGrid grid = sample_grid(Eigen::VectorXd::Zero(1), {8}, [](const Eigen::VectorXd&) { return 0.0; });
  for (Eigen::Index j = 0; j < 8; ++j) grid.values[j] = j % 2 == 0 ? 1.0 : -1.0;
  const FourierModel model = fit_fourier(grid, 5);
  ASSERT_EQ(model.size(), 5u);  // frequencies 0..4
  EXPECT_EQ(model.terms()[0].frequency, (Frequency{4, 0, 0, 0}));
  EXPECT_NEAR(model.terms()[0].cos_amplitude, 1.0, 1e-14);
  EXPECT_NEAR(model.terms()[0].sin_amplitude, 0.0, 1e-14);
  for (const double q : {0.1, kPi / 8, 1.0, 2.5}) {
    const Eigen::VectorXd point = Eigen::VectorXd::Constant(1, q);
    double slope = 0;
    EXPECT_NEAR(model.evaluate(point.data(), &slope), std::cos(4 * q), 1e-13) << "q " << q;
    EXPECT_NEAR(slope, -4 * std::sin(4 * q), 1e-12) << "q " << q;
  }
}

TEST(FourierModel, EqualAmplitudesGoToTheSmallerFrequency) {
  // cos(q0) cos(q1) = ½ cos(q0 + q1) + ½ cos(q0 - q1). On 3 x 2 nodes both
  // halves come from the one DFT coefficient at the Nyquist index of joint 1,
  // so the tie is exact, not a rounding accident.
  auto product = [](const Eigen::VectorXd& q) { return std::cos(q[0]) * std::cos(q[1]); };
  const DistanceGrid grid = sample_grid(Eigen::Vector2d(0.0, 0.0), {3, 2}, product);
  const FourierModel one = fit_fourier(grid, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one.terms()[0].frequency, (Frequency{1, -1, 0, 0}));
  const FourierModel two = fit_fourier(grid, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two.terms()[1].frequency, (Frequency{1, 1, 0, 0}));
  EXPECT_EQ(two.terms()[0].amplitude(), two.terms()[1].amplitude());
  for (const Eigen::VectorXd& q : random_points(two.lower(), 50, 12)) EXPECT_NEAR(value(two, q), product(q), 1e-12);
}

TEST(FourierModel, GradientMatchesFiniteDifferences2D) {
  const FourierModel model = fit_fourier(sample_grid(Eigen::Vector2d(-kPi, 0.5), {16, 16}, bumpy), 40);
  ASSERT_EQ(model.size(), 40u);
  expect_gradient_matches_differences(model, 4);
}

TEST(FourierModel, GradientMatchesFiniteDifferences3D) {
  const FourierModel model = fit_fourier(sample_grid(Eigen::Vector3d(-kPi, 0.0, 2.0), {8, 10, 7}, bumpy), 200000);
  // All terms kept, so Nyquist terms (8 and 10 are even) are part of the checked gradient.
  EXPECT_GT(model.size(), 200u);
  expect_gradient_matches_differences(model, 5);
}

TEST(FourierModel, LipschitzBoundCoversObservedGradients) {
  for (const int joints : {2, 3}) {
    const FourierModel model =
        fit_fourier(sample_grid(Eigen::VectorXd::Constant(joints, -kPi), std::vector<int>(joints, 10), bumpy), 25);
    double expected_bound = 0;
    for (const FourierTerm& term : model.terms()) {
      double frequency_squared = 0;
      for (int i = 0; i < joints; ++i) frequency_squared += term.frequency[i] * term.frequency[i];
      expected_bound += term.amplitude() * std::sqrt(frequency_squared);
    }
    const Eigen::VectorXd center = Eigen::VectorXd::Zero(joints);
    const double bound = model.lipschitz_bound(center.data(), 0.1);
    EXPECT_NEAR(bound, expected_bound, 1e-12 * expected_bound) << joints << "-D";
    double steepest = 0;
    for (const Eigen::VectorXd& q : random_points(model.lower(), 20000, 6)) {
      Eigen::VectorXd gradient(joints);
      model.evaluate(q.data(), gradient.data());
      steepest = std::max(steepest, gradient.norm());
    }
    EXPECT_GT(steepest, 0.0);
    EXPECT_GE(bound, steepest) << joints << "-D";
  }
}

TEST(FourierModel, RejectsBadInput) {
  const DistanceGrid good = sample_grid(Eigen::Vector2d(0.0, 0.0), {4, 4}, polynomial_2d);
  auto message = [](DistanceGrid grid, std::size_t keep) {
    const std::string text = hycol::test::input_error([&] { fit_fourier(grid, keep); });
    EXPECT_EQ(text.rfind("fourier: ", 0), 0u) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << text;
    return text;
  };
  EXPECT_NE(message(good, 0).find("keep"), std::string::npos);

  DistanceGrid short_values = good;
  short_values.values.conservativeResize(15);
  EXPECT_NE(message(short_values, 3).find("grid.values has 15 entries, expected 16"), std::string::npos);

  DistanceGrid half_turn = good;
  half_turn.upper[1] = half_turn.lower[1] + kPi;
  EXPECT_NE(message(half_turn, 3).find("grid.upper[1] - grid.lower[1]"), std::string::npos);
  DistanceGrid almost_full = good;
  almost_full.upper[0] += 1e-8;  // beyond the 1e-9 tolerance
  EXPECT_NE(message(almost_full, 3).find("full turn"), std::string::npos);

  DistanceGrid empty = good;
  empty.resolution[0] = 0;
  empty.values.resize(0);
  EXPECT_NE(message(empty, 3).find("grid.resolution[0]"), std::string::npos);

  DistanceGrid mismatched = good;
  mismatched.upper.conservativeResize(3);
  EXPECT_NE(message(mismatched, 3).find("grid.upper"), std::string::npos);

  const DistanceGrid five_joints = sample_grid(Eigen::VectorXd::Zero(5), {2, 2, 2, 2, 2}, bumpy);
  EXPECT_NE(message(five_joints, 3).find("joints"), std::string::npos);

  DistanceGrid not_finite = good;
  not_finite.values[5] = std::nan("");
  EXPECT_NE(message(not_finite, 3).find("grid.values[5]"), std::string::npos);

  // A tolerance-sized slip is still a full turn.
  DistanceGrid within_tolerance = good;
  within_tolerance.upper[0] += 1e-10;
  EXPECT_NO_THROW(fit_fourier(within_tolerance, 3));
}

TEST(FourierModel, FitIsDeterministicAcrossRunsAndThreads) {
  const DistanceGrid grid = sample_grid(Eigen::Vector3d(-kPi, -kPi, 0), {12, 9, 8}, bumpy);
  const FourierModel reference = fit_fourier(grid, 60);
  // Concurrent fits exercise the planner lock as well as reproducibility.
  std::vector<std::unique_ptr<FourierModel>> concurrent(4);
  std::vector<std::thread> workers;
  for (auto& slot : concurrent)
    workers.emplace_back([&grid, &slot] { slot = std::make_unique<FourierModel>(fit_fourier(grid, 60)); });
  for (std::thread& worker : workers) worker.join();
  const std::vector<Eigen::VectorXd> points = random_points(grid.lower, 100, 7);
  for (const auto& model : concurrent) {
    ASSERT_EQ(model->size(), reference.size());
    for (std::size_t t = 0; t < reference.size(); ++t) {
      EXPECT_EQ(model->terms()[t].frequency, reference.terms()[t].frequency);
      EXPECT_EQ(model->terms()[t].cos_amplitude, reference.terms()[t].cos_amplitude);
      EXPECT_EQ(model->terms()[t].sin_amplitude, reference.terms()[t].sin_amplitude);
    }
    for (const Eigen::VectorXd& q : points) EXPECT_EQ(value(*model, q), value(reference, q));
  }
}

TEST(FourierModel, EvaluateIsThreadSafe) {
  const FourierModel model = fit_fourier(sample_grid(Eigen::Vector2d(0.0, 0.0), {14, 14}, bumpy), 50);
  const std::vector<Eigen::VectorXd> points = random_points(model.lower(), 2000, 8);
  std::vector<double> serial;
  for (const Eigen::VectorXd& q : points) serial.push_back(value(model, q));
  std::vector<std::vector<double>> parallel(4, std::vector<double>(points.size()));
  std::vector<std::thread> workers;
  for (auto& results : parallel)
    workers.emplace_back([&model, &points, &results] {
      for (std::size_t p = 0; p < points.size(); ++p) results[p] = model.evaluate(points[p].data(), nullptr);
    });
  for (std::thread& worker : workers) worker.join();
  for (const auto& results : parallel) EXPECT_EQ(results, serial);
}

TEST(FourierModel, OneAndFourJointGridsWork) {
  auto one_d = [](const Eigen::VectorXd& q) { return 1.0 + 0.25 * std::sin(3 * q[0]); };
  const FourierModel line = fit_fourier(sample_grid(Eigen::VectorXd::Constant(1, 0.7), {9}, one_d), 2);
  EXPECT_EQ(line.dimension(), 1);
  EXPECT_EQ(frequencies(line), (std::set<Frequency>{{0, 0, 0, 0}, {3, 0, 0, 0}}));
  for (const Eigen::VectorXd& q : random_points(line.lower(), 50, 9)) EXPECT_NEAR(value(line, q), one_d(q), 1e-12);

  auto four_d = [](const Eigen::VectorXd& q) {
    return 0.2 + 0.3 * std::cos(q[0] - q[3]) + 0.1 * std::sin(q[1] + 2 * q[2]);
  };
  const FourierModel box = fit_fourier(sample_grid(Eigen::Vector4d(-kPi, 0, 1, -2), {6, 5, 6, 4}, four_d), 3);
  EXPECT_EQ(box.dimension(), 4);
  EXPECT_EQ(frequencies(box), (std::set<Frequency>{{0, 0, 0, 0}, {1, 0, 0, -1}, {0, 1, 2, 0}}));
  for (const Eigen::VectorXd& q : random_points(box.lower(), 100, 10)) EXPECT_NEAR(value(box, q), four_d(q), 1e-12);
  expect_gradient_matches_differences(box, 11);
}

TEST(FourierModel, ConstructorRejectsInconsistentTerms) {
  FourierTerm stray;
  stray.frequency = {1, 0, 2, 0};  // entry 2 past a 2-D model
  stray.cos_amplitude = 1;
  const std::string text = hycol::test::input_error(
      [&] { static_cast<void>(FourierModel(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2 * kPi, 2 * kPi), {stray})); });
  EXPECT_NE(text.find("term 0"), std::string::npos) << text;
  EXPECT_NE(hycol::test::input_error([] {
              static_cast<void>(FourierModel(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2 * kPi, 0.0), {}));
            })
                .find("period[1]"),
            std::string::npos);
}

}  // namespace
