// Gaussian-kernel SVM baseline: accuracy on a smooth periodic function, the
// analytic gradient, the Lipschitz bound, periodicity, input errors and
// determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hycol/det_math.hpp"
#include "hycol/svm_model.hpp"
#include "test_support.hpp"

namespace hycol {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Target = std::function<double(const Eigen::VectorXd&)>;

// Smooth and 2π-periodic; the sin(q0 + q1) term makes it non-linear in the
// (cos, sin) features, so the kernel has to do more than fit a plane.
double two_joint_target(const Eigen::VectorXd& q) {
  return 0.3 * std::sin(q[0]) + 0.2 * std::cos(q[1]) + 0.1 * std::sin(q[0] + q[1]);
}

double three_joint_target(const Eigen::VectorXd& q) {
  return 0.3 * std::sin(q[0]) * std::cos(q[2]) + 0.2 * std::cos(q[1] - q[2]) - 0.05;
}

Eigen::MatrixXd random_configurations(int n, Eigen::Index count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-kPi, kPi);
  Eigen::MatrixXd q(n, count);
  for (Eigen::Index k = 0; k < count; ++k)
    for (int i = 0; i < n; ++i) q(i, k) = uniform(rng);
  return q;
}

DistanceSet random_set(int n, Eigen::Index count, unsigned seed, const Target& target) {
  DistanceSet set;
  set.q = random_configurations(n, count, seed);
  set.d.resize(count);
  for (Eigen::Index k = 0; k < count; ++k) set.d[k] = target(set.q.col(k));
  set.witness = set.q;  // not used by the SVM
  return set;
}

const DistanceSet& two_joint_set() {
  static const DistanceSet set = random_set(2, 3000, 1, two_joint_target);
  return set;
}

const SvmModel& two_joint_model() {
  static const SvmModel model = fit_svm(two_joint_set(), SvmOptions{});
  return model;
}

const SvmModel& three_joint_model() {
  static const SvmModel model = fit_svm(random_set(3, 1500, 2, three_joint_target), SvmOptions{});
  return model;
}

double evaluate(const SvmModel& model, Eigen::VectorXd q, Eigen::VectorXd* gradient = nullptr) {
  if (gradient) gradient->resize(q.size());
  return model.evaluate(q.data(), gradient ? gradient->data() : nullptr);
}

TEST(SvmModel, FitsSmoothPeriodicFunction) {
  const SvmModel& model = two_joint_model();
  EXPECT_EQ(model.dimension(), 2);
  EXPECT_EQ(model.kind(), "svm");
  EXPECT_EQ(model.spec(), "svm");
  EXPECT_EQ(model.size_unit(), "support vectors");
  EXPECT_DOUBLE_EQ(model.gamma(), 0.25);  // default: 1 / (2 n_R)
  EXPECT_GT(model.size(), 0u);
  EXPECT_LE(model.size(), static_cast<std::size_t>(two_joint_set().size()));

  const Eigen::MatrixXd fresh = random_configurations(2, 2000, 101);
  double squared = 0;
  double worst = 0;
  for (Eigen::Index k = 0; k < fresh.cols(); ++k) {
    const double error = evaluate(model, fresh.col(k)) - two_joint_target(fresh.col(k));
    squared += error * error;
    worst = std::max(worst, std::abs(error));
  }
  const double rmse = std::sqrt(squared / static_cast<double>(fresh.cols()));
  RecordProperty("rmse", test::sci(rmse));
  RecordProperty("max_error", test::sci(worst));
  RecordProperty("support_vectors", static_cast<int>(model.size()));
  EXPECT_LT(rmse, 0.01);
}

TEST(SvmModel, GradientMatchesCentralFiniteDifferences) {
  for (const SvmModel* model : {&two_joint_model(), &three_joint_model()}) {
    const int n = model->dimension();
    const Eigen::MatrixXd points = random_configurations(n, 50, 7);
    const double h = 1e-5;
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      Eigen::VectorXd gradient;
      const double value = evaluate(*model, points.col(k), &gradient);
      EXPECT_EQ(value, evaluate(*model, points.col(k)));  // asking for the gradient does not change d̂
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd plus = points.col(k), minus = points.col(k);
        plus[i] += h;
        minus[i] -= h;
        const double numeric = (evaluate(*model, plus) - evaluate(*model, minus)) / (2 * h);
        EXPECT_NEAR(gradient[i], numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
            << "n_R " << n << ", point " << k << ", joint " << i;
      }
    }
  }
}

TEST(SvmModel, LipschitzBoundCoversObservedGradients) {
  for (const SvmModel* model : {&two_joint_model(), &three_joint_model()}) {
    const int n = model->dimension();
    const Eigen::MatrixXd points = random_configurations(n, 20000, 11);
    double steepest = 0;
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      Eigen::VectorXd gradient;
      evaluate(*model, points.col(k), &gradient);
      steepest = std::max(steepest, gradient.norm());
    }
    const Eigen::VectorXd center = Eigen::VectorXd::Zero(n);
    const double bound = model->lipschitz_bound(center.data(), kPi);
    RecordProperty("bound_over_observed_" + std::to_string(n), test::sci(bound / steepest));
    EXPECT_GT(steepest, 0);
    EXPECT_GE(bound, steepest) << "n_R " << n;
    EXPECT_TRUE(std::isfinite(bound));
  }
}

// On small boxes the bound only counts the support vectors near the box: it
// still covers every gradient in the box and is far below the global bound.
TEST(SvmModel, BoxBoundCoversTheBoxAndIsTighter) {
  // A narrow kernel, as the CLI uses on distance fields (gamma 10).
  SvmOptions narrow;
  narrow.gamma = 10;
  const SvmModel sharp = fit_svm(random_set(2, 1500, 8, two_joint_target), narrow);
  for (const SvmModel* model : {&sharp}) {
    const int n = model->dimension();
    const Eigen::MatrixXd centers = random_configurations(n, 200, 21);
    const Eigen::VectorXd global_center = Eigen::VectorXd::Zero(n);
    const double global = model->lipschitz_bound(global_center.data(), kPi);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    double tightest = global;
    for (double h : {0.3, 0.03}) {
      for (Eigen::Index k = 0; k < centers.cols(); ++k) {
        const double bound = model->lipschitz_bound(centers.col(k).data(), h);
        EXPECT_LE(bound, global);
        tightest = std::min(tightest, bound);
        for (int t = 0; t < 20; ++t) {
          Eigen::VectorXd q = centers.col(k);
          for (int i = 0; i < n; ++i) q[i] += h * u(rng);
          Eigen::VectorXd gradient;
          evaluate(*model, q, &gradient);
          EXPECT_LE(gradient.norm(), bound * (1 + 1e-12)) << "n_R " << n << " h " << h;
        }
      }
    }
    EXPECT_LT(tightest, 0.8 * global) << "n_R " << n;
  }
}

TEST(SvmModel, PeriodicInEveryJoint) {
  for (const SvmModel* model : {&two_joint_model(), &three_joint_model()}) {
    const int n = model->dimension();
    const Eigen::MatrixXd points = random_configurations(n, 100, 13);
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      Eigen::VectorXd gradient;
      const double value = evaluate(*model, points.col(k), &gradient);
      for (int i = 0; i < n; ++i) {
        for (const double shift : {2 * kPi, -2 * kPi}) {
          Eigen::VectorXd shifted = points.col(k);
          shifted[i] += shift;
          Eigen::VectorXd shifted_gradient;
          EXPECT_NEAR(evaluate(*model, shifted, &shifted_gradient), value, 1e-12);
          EXPECT_LT((shifted_gradient - gradient).norm(), 1e-12);
        }
      }
    }
  }
}

TEST(SvmModel, RejectsInvalidInput) {
  const DistanceSet set = random_set(2, 50, 3, two_joint_target);
  auto message = [](const DistanceSet& s, const SvmOptions& o) {
    return test::input_error([&] { fit_svm(s, o); });
  };
  auto expect_message = [](const std::string& got, const std::string& field) {
    EXPECT_EQ(got.rfind("svm: ", 0), 0u) << got;
    EXPECT_NE(got.find(field), std::string::npos) << got;
    EXPECT_EQ(got.find('\n'), std::string::npos) << got;
  };

  DistanceSet empty;
  empty.q.resize(2, 0);
  empty.d.resize(0);
  empty.witness.resize(2, 0);
  expect_message(message(empty, {}), "empty");

  for (const double c : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    SvmOptions options;
    options.c = c;
    expect_message(message(set, options), "options.c");
  }
  {
    SvmOptions options;
    options.epsilon = -0.1;
    expect_message(message(set, options), "options.epsilon");
  }
  {
    SvmOptions options;
    options.gamma = -1;
    expect_message(message(set, options), "options.gamma");
  }
  {
    SvmOptions options;
    options.max_train = 0;
    expect_message(message(set, options), "options.max_train");
  }

  DistanceSet bad_d = set;
  bad_d.d[17] = std::numeric_limits<double>::quiet_NaN();
  expect_message(message(bad_d, {}), "train.d[17]");

  DistanceSet bad_q = set;
  bad_q.q(1, 4) = std::numeric_limits<double>::infinity();
  expect_message(message(bad_q, {}), "train.q(1, 4)");

  DistanceSet mismatched = set;
  mismatched.d.conservativeResize(set.size() - 1);
  expect_message(message(mismatched, {}), "train.d");

  // Rows beyond max_train are not used, so they are not checked either.
  SvmOptions first_ten;
  first_ten.max_train = 10;
  EXPECT_NO_THROW(fit_svm(bad_d, first_ten));
}

TEST(SvmModel, ConstructorRejectsInconsistentArguments) {
  const Eigen::MatrixXd support = Eigen::MatrixXd::Zero(4, 3);
  const Eigen::VectorXd coefficients = Eigen::VectorXd::Ones(3);
  EXPECT_NO_THROW(SvmModel(2, 0.5, support, coefficients, 0.1));
  EXPECT_NE(test::input_error([&] { SvmModel(3, 0.5, support, coefficients, 0.1); }).find("features"),
            std::string::npos);
  EXPECT_NE(test::input_error([&] { SvmModel(2, 0.5, support, Eigen::VectorXd::Ones(2), 0.1); })
                .find("coefficients"),
            std::string::npos);
  EXPECT_NE(test::input_error([&] { SvmModel(2, 0, support, coefficients, 0.1); }).find("gamma"),
            std::string::npos);
  EXPECT_NE(test::input_error([&] {
              SvmModel(2, 0.5, support, coefficients, std::numeric_limits<double>::quiet_NaN());
            }).find("rho"),
            std::string::npos);
}

TEST(SvmModel, UsesOnlyTheFirstMaxTrainRows) {
  const DistanceSet& set = two_joint_set();
  SvmOptions options;
  options.max_train = 200;
  const SvmModel model = fit_svm(set, options);
  EXPECT_GT(model.size(), 0u);
  EXPECT_LE(model.size(), 200u);

  // Every support vector is the feature vector of one of the first 200 rows.
  for (Eigen::Index i = 0; i < model.support_vectors().cols(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < 200; ++k) {
      Eigen::VectorXd x(4);
      // The model's features come from the deterministic sincos (hycol/det_math.hpp).
      x << hycol::det::cos(set.q(0, k)), hycol::det::cos(set.q(1, k)), hycol::det::sin(set.q(0, k)),
          hycol::det::sin(set.q(1, k));
      nearest = std::min(nearest, (x - model.support_vectors().col(i)).norm());
    }
    EXPECT_EQ(nearest, 0) << "support vector " << i;
  }
}

TEST(SvmModel, DeterministicFit) {
  const DistanceSet set = random_set(2, 800, 5, two_joint_target);
  const SvmModel first = fit_svm(set, {});
  const SvmModel second = fit_svm(set, {});
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(first.rho(), second.rho());
  const Eigen::MatrixXd points = random_configurations(2, 200, 17);
  for (Eigen::Index k = 0; k < points.cols(); ++k)
    EXPECT_EQ(evaluate(first, points.col(k)), evaluate(second, points.col(k))) << "point " << k;
}

TEST(SvmModel, ConcurrentEvaluationMatchesSerial) {
  const SvmModel& model = two_joint_model();
  const Eigen::MatrixXd points = random_configurations(2, 4000, 19);
  std::vector<double> serial(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index k = 0; k < points.cols(); ++k) serial[static_cast<std::size_t>(k)] = evaluate(model, points.col(k));

  constexpr int kThreads = 4;
  std::vector<double> parallel(serial.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (Eigen::Index k = t; k < points.cols(); k += kThreads) {
        Eigen::Vector2d gradient;
        parallel[static_cast<std::size_t>(k)] = model.evaluate(points.col(k).data(), gradient.data());
      }
    });
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(parallel, serial);
}

}  // namespace
}  // namespace hycol
