// The joint-space MLP: layer specs, analytic gradients, Lipschitz bounds, training.
#include <gtest/gtest.h>

#include <random>

#include "hycol/mlp_training.hpp"
#include "test_support.hpp"

namespace {

hycol::Mlp random_mlp(const std::vector<int>& layers, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, scale);
  Eigen::VectorXd p(static_cast<Eigen::Index>(hycol::mlp_parameter_count(layers)));
  for (Eigen::Index k = 0; k < p.size(); ++k) p[k] = g(rng);
  return hycol::Mlp(layers, p);
}

TEST(MlpSpec, ParsesAndChecksLayers) {
  EXPECT_EQ(hycol::parse_mlp_layers("4,20,1", 2), (std::vector<int>{4, 20, 1}));
  EXPECT_EQ(hycol::parse_mlp_layers("6,48,18,1", 3), (std::vector<int>{6, 48, 18, 1}));
  EXPECT_EQ(hycol::mlp_parameter_count({4, 20, 1}), 4u * 20 + 20 + 20 + 1);
  for (const char* bad : {"6,20,1", "4,20,2", "4,x,1", "4,,1", "4", "4,0,1", "4,20,1,"}) {
    const std::string e = hycol::test::input_error([&] { hycol::parse_mlp_layers(bad, 2); });
    EXPECT_EQ(e.rfind("--model: '", 0), 0u) << bad << ": " << e;
  }
}

TEST(Mlp, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const auto& layers : std::vector<std::vector<int>>{{4, 8, 1}, {4, 20, 1}, {6, 18, 1}, {6, 12, 7, 1}, {8, 5, 1}}) {
    const hycol::Mlp net = random_mlp(layers, 7);
    const int n = net.dimension();
    double worst = 0;
    for (int t = 0; t < 200; ++t) {
      double q[4], g[4];
      for (int i = 0; i < n; ++i) q[i] = u(rng);
      const double y = net.evaluate(q, g);
      EXPECT_EQ(y, net.evaluate(q, nullptr));
      for (int i = 0; i < n; ++i) {
        double qp[4], qm[4];
        std::copy(q, q + n, qp);
        std::copy(q, q + n, qm);
        qp[i] += 1e-6;
        qm[i] -= 1e-6;
        worst = std::max(worst, std::abs((net.evaluate(qp, nullptr) - net.evaluate(qm, nullptr)) / 2e-6 - g[i]));
      }
    }
    EXPECT_LT(worst, 1e-6) << net.spec();
  }
}

TEST(Mlp, ParameterGradientMatchesFiniteDifferences) {
  const hycol::Mlp net = random_mlp({6, 9, 5, 1}, 3);
  const double q[3] = {0.3, -1.2, 2.5};
  Eigen::VectorXd g(static_cast<Eigen::Index>(net.size()));
  EXPECT_EQ(net.evaluate_parameter_gradient(q, g.data()), net.evaluate(q, nullptr));
  for (Eigen::Index k = 0; k < g.size(); ++k) {
    Eigen::VectorXd p = net.parameters();
    p[k] += 1e-6;
    const double up = hycol::Mlp(net.layers(), p).evaluate(q, nullptr);
    p[k] -= 2e-6;
    const double down = hycol::Mlp(net.layers(), p).evaluate(q, nullptr);
    EXPECT_NEAR((up - down) / 2e-6, g[k], 1e-6) << "parameter " << k;
  }
}

TEST(Mlp, LipschitzBoundsCoverTheGradient) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), v(-1, 1);
  for (const auto& layers : std::vector<std::vector<int>>{{4, 20, 1}, {6, 12, 7, 1}}) {
    const hycol::Mlp net = random_mlp(layers, 11);
    const int n = net.dimension();
    double global_seen = 0;
    for (double h : {0.5, 0.05, 0.001}) {
      for (int t = 0; t < 200; ++t) {
        double c[4], q[4], g[4];
        for (int i = 0; i < n; ++i) c[i] = u(rng);
        const double bound = net.lipschitz_bound(c, h);
        EXPECT_LE(bound, net.lipschitz_global() * (1 + 1e-12));
        for (int s = 0; s < 20; ++s) {
          for (int i = 0; i < n; ++i) q[i] = c[i] + h * v(rng);
          net.evaluate(q, g);
          const double norm = Eigen::Map<Eigen::VectorXd>(g, n).norm();
          EXPECT_LE(norm, bound * (1 + 1e-12)) << net.spec() << " h=" << h;
          global_seen = std::max(global_seen, norm);
        }
      }
    }
    EXPECT_GT(global_seen, 0.0);
    // Small boxes are tight: the bound approaches the gradient norm.
    double c[4] = {0.1, 0.2, 0.3, 0.4}, g[4];
    net.evaluate(c, g);
    EXPECT_NEAR(net.lipschitz_bound(c, 1e-7), Eigen::Map<Eigen::VectorXd>(g, n).norm(),
                1e-3 * net.lipschitz_global());
  }
}

// A smooth periodic target every network here can learn.
hycol::DistanceSet synthetic(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  hycol::DistanceSet s;
  s.q.resize(2, static_cast<Eigen::Index>(count));
  s.d.resize(static_cast<Eigen::Index>(count));
  s.witness = Eigen::MatrixXd::Zero(2, static_cast<Eigen::Index>(count));
  for (Eigen::Index k = 0; k < s.d.size(); ++k) {
    s.q(0, k) = u(rng);
    s.q(1, k) = u(rng);
    s.d[k] = 0.4 * std::sin(s.q(0, k)) + 0.3 * std::cos(s.q(1, k) - 0.5) + 0.1 * std::sin(s.q(0, k) + s.q(1, k));
  }
  return s;
}

TEST(MlpTraining, FitsASmoothTargetDeterministically) {
  const hycol::DistanceSet train = synthetic(3000, 1), validation = synthetic(1000, 2);
  hycol::MlpTrainingOptions o;
  o.max_iterations = 60;
  o.cutoff = 0;  // plain least squares
  o.threads = 1;
  hycol::MlpTrainingReport r1, r2;
  const hycol::Mlp a = hycol::train_mlp({4, 8, 1}, train, validation, o, &r1);
  o.threads = 2;
  const hycol::Mlp b = hycol::train_mlp({4, 8, 1}, train, validation, o, &r2);
  EXPECT_EQ(a.parameters(), b.parameters()) << "same seed, any thread count: same network";
  EXPECT_LT(r1.validation_rmse, 0.01);
  EXPECT_NEAR(hycol::rmse(a, validation), r1.validation_rmse, 1e-15);
  // Restart r of seed s starts as seed s + r: seeds whose windows of
  // restarts overlap may keep the same start, so the other seed is taken past
  // the first window.
  EXPECT_GE(r1.seed, o.seed);
  EXPECT_LT(r1.seed, o.seed + static_cast<std::uint64_t>(o.restarts));
  o.seed += static_cast<std::uint64_t>(o.restarts);
  hycol::MlpTrainingReport r3;
  const hycol::Mlp c = hycol::train_mlp({4, 8, 1}, train, validation, o, &r3);
  EXPECT_NE(a.parameters(), c.parameters());
  EXPECT_EQ(r3.restarts.size(), static_cast<std::size_t>(o.restarts));
  EXPECT_NE(r3.seed, r1.seed);
}

TEST(MlpTraining, CutoffOnlyAsksForTheSideFarFromTheSurface) {
  hycol::DistanceSet train = synthetic(3000, 1);
  hycol::MlpTrainingOptions o;
  o.max_iterations = 60;
  o.cutoff = 0.2;
  const hycol::Mlp net = hycol::train_mlp({4, 8, 1}, train, train, o);
  int wrong_side = 0;
  for (Eigen::Index k = 0; k < train.size(); ++k) {
    const double y = net.evaluate(train.q.col(k).data(), nullptr);
    if (train.d[k] > 0.25 && y < 0.15) ++wrong_side;
    if (train.d[k] < -0.25 && y > -0.15) ++wrong_side;
  }
  EXPECT_LT(wrong_side, 30);
}

}  // namespace
