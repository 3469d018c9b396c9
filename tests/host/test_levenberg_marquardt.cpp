// hycol::levenberg_marquardt and its deterministic normal equations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>

#include "hycol/levenberg_marquardt.hpp"

namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd a(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) a(i, j) = static_cast<double>(rng() >> 11) * 0x1p-53 - 0.5;
  return a;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(NormalEquations, MatchEigenAndAreTheSameBitsForAnyThreadCount) {
  // Sizes that exercise a partial row block (1000 = 3·256 + 232) and a
  // partial tile (p = 13 = 3·4 + 1).
  const Eigen::Index m = 1000, p = 13;
  const Eigen::MatrixXd j = random_matrix(m, p, 1);
  const Eigen::VectorXd r = random_matrix(m, 1, 2);
  Eigen::MatrixXd h1, h2, h3;
  Eigen::VectorXd g1, g2, g3;
  hycol::normal_equations(j.data(), r.data(), m, p, 1, &h1, &g1);
  hycol::normal_equations(j.data(), r.data(), m, p, 2, &h2, &g2);
  hycol::normal_equations(j.data(), r.data(), m, p, 3, &h3, &g3);
  EXPECT_TRUE(same_bits(h1, h2));
  EXPECT_TRUE(same_bits(h1, h3));
  EXPECT_TRUE(same_bits(g1, g2));
  EXPECT_TRUE(same_bits(g1, g3));
  const Eigen::MatrixXd h_ref = j.transpose() * j;
  const Eigen::VectorXd g_ref = j.transpose() * r;
  // Sums of 1000 products of values below 0.25: rounding stays below 1e-12.
  EXPECT_LT((h1 - h_ref).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g1 - g_ref).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(h1.isApprox(h1.transpose(), 0));
}

TEST(CholeskySolve, SolvesPositiveDefiniteAndRefusesIndefinite) {
  const Eigen::MatrixXd b = random_matrix(40, 9, 3);
  const Eigen::MatrixXd a = b.transpose() * b + Eigen::MatrixXd::Identity(9, 9);
  const Eigen::VectorXd rhs = random_matrix(9, 1, 4);
  Eigen::VectorXd x;
  ASSERT_TRUE(hycol::cholesky_solve(a, rhs, &x));
  EXPECT_LT((a * x - rhs).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::MatrixXd indefinite = a;
  indefinite(4, 4) = -1;
  EXPECT_FALSE(hycol::cholesky_solve(indefinite, rhs, &x));
}

// Rosenbrock as least squares: r = (10 (x1 − x0²), 1 − x0), minimum at (1, 1).
TEST(LevenbergMarquardt, SolvesRosenbrock) {
  hycol::LeastSquaresProblem problem;
  problem.residuals = 2;
  problem.parameters = 2;
  problem.evaluate = [](const double* x, double* r, double* jac) {
    r[0] = 10 * (x[1] - x[0] * x[0]);
    r[1] = 1 - x[0];
    if (jac) {  // column-major 2x2
      jac[0] = -20 * x[0];
      jac[1] = -1;
      jac[2] = 10;
      jac[3] = 0;
    }
    return true;
  };
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  hycol::LevenbergMarquardtOptions o;
  o.function_tolerance = 1e-15;
  const auto s = hycol::levenberg_marquardt(problem, x, o);
  EXPECT_TRUE(s.usable);
  EXPECT_NEAR(x[0], 1, 1e-6) << s.termination;
  EXPECT_NEAR(x[1], 1, 1e-6);
  EXPECT_LT(s.final_cost, 1e-12);
  EXPECT_GT(s.accepted, 0);
}

// A sum of exponentials fitted to noiseless data: the parameters come back,
// and the iterates are the same bits for 1 and 3 threads.
TEST(LevenbergMarquardt, FitsExponentialsTheSameForAnyThreadCount) {
  const Eigen::Index m = 3000;
  Eigen::VectorXd t(m), y(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    t[k] = 3.0 * static_cast<double>(k) / static_cast<double>(m);
    y[k] = 2.0 * std::exp(-1.3 * t[k]) + 0.5 * std::exp(-0.2 * t[k]);
  }
  auto make = [&](unsigned threads, Eigen::VectorXd* x) {
    hycol::LeastSquaresProblem problem;
    problem.residuals = m;
    problem.parameters = 4;
    problem.evaluate = [&](const double* p, double* r, double* jac) {
      for (Eigen::Index k = 0; k < m; ++k) {
        const double e0 = std::exp(p[1] * t[k]), e1 = std::exp(p[3] * t[k]);
        r[k] = p[0] * e0 + p[2] * e1 - y[k];
        if (jac) {
          jac[k] = e0;
          jac[m + k] = p[0] * t[k] * e0;
          jac[2 * m + k] = e1;
          jac[3 * m + k] = p[2] * t[k] * e1;
        }
      }
      return true;
    };
    *x = Eigen::Vector4d(1.0, -1.0, 1.0, -0.1);
    hycol::LevenbergMarquardtOptions o;
    o.threads = threads;
    o.function_tolerance = 1e-14;
    return hycol::levenberg_marquardt(problem, *x, o);
  };
  Eigen::VectorXd x1, x3;
  const auto s1 = make(1, &x1);
  const auto s3 = make(3, &x3);
  EXPECT_TRUE(same_bits(x1, x3));
  EXPECT_EQ(s1.iterations, s3.iterations);
  EXPECT_NEAR(x1[0], 2.0, 1e-5) << s1.termination;
  EXPECT_NEAR(x1[1], -1.3, 1e-5);
  EXPECT_NEAR(x1[2], 0.5, 1e-5);
  EXPECT_NEAR(x1[3], -0.2, 1e-5);
}

TEST(LevenbergMarquardt, NonFiniteStartIsNotUsable) {
  hycol::LeastSquaresProblem problem;
  problem.residuals = 1;
  problem.parameters = 1;
  problem.evaluate = [](const double*, double* r, double*) {
    r[0] = NAN;
    return false;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const auto s = hycol::levenberg_marquardt(problem, x, {});
  EXPECT_FALSE(s.usable);
  EXPECT_FALSE(s.termination.empty());
}

}  // namespace
