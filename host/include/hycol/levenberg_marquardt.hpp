// Levenberg-Marquardt for dense least squares, min ½‖r(x)‖², with the same
// bits on every machine and for every thread count.
//
// Why not Ceres (which trained the networks before): Ceres forms JᵀJ with
// Eigen's GEMM, whose blocking of the summation over the rows follows the
// CPU's cache sizes as read at run time, and factorises it with a blocked
// Cholesky: the same binary sums in a different order on another CPU, and
// training (sensitive to the last bit) lands elsewhere. Here every entry of
// JᵀJ and Jᵀr is a sum over fixed row blocks in a fixed order, whichever
// thread computes it, and the Cholesky factorisation is unblocked.
//
// The trust-region strategy follows Ceres' Levenberg-Marquardt: the damped
// normal equations (JᵀJ + diag(JᵀJ)/μ) δ = −Jᵀr, μ grown by
// 1/max(1/3, 1 − (2ρ − 1)³) after a step of quality ρ > 1e-3 and shrunk by a
// doubling factor after a rejected one.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

namespace hycol {

struct LeastSquaresProblem {
  Eigen::Index residuals = 0;   // m
  Eigen::Index parameters = 0;  // p
  // Fills r (m values) and, when `jacobian` is not null, J column by column
  // (column j at jacobian + j·m). Returns false when a value is not finite.
  std::function<bool(const double* x, double* r, double* jacobian)> evaluate;
};

struct LevenbergMarquardtOptions {
  int max_iterations = 200;           // accepted and rejected steps
  double function_tolerance = 1e-9;   // stop when |Δcost| <= tol · cost
  double gradient_tolerance = 1e-14;  // stop when max |Jᵀr| <= tol
  double parameter_tolerance = 1e-12; // stop when ‖δ‖ <= tol · (‖x‖ + tol)
  double initial_radius = 1e4;        // μ
  unsigned threads = 1;               // for JᵀJ; the result does not depend on it
};

struct LevenbergMarquardtSummary {
  int iterations = 0;  // steps tried
  int accepted = 0;
  double initial_cost = 0, final_cost = 0;  // ½‖r‖²
  std::string termination;
  bool usable = false;  // x holds a finite iterate at least as good as the start
};

using IterationCallback = std::function<void(int iteration, double cost)>;

LevenbergMarquardtSummary levenberg_marquardt(const LeastSquaresProblem& problem, Eigen::VectorXd& x,
                                              const LevenbergMarquardtOptions& options,
                                              const IterationCallback& callback = {});

// H = JᵀJ (p×p, both triangles) and g = Jᵀr for a column-major m×p J. Every
// entry is a sum over blocks of 256 rows, each a sequential dot product,
// added in block order: the same bits for any `threads`.
void normal_equations(const double* jacobian, const double* r, Eigen::Index m, Eigen::Index p, unsigned threads,
                      Eigen::MatrixXd* h, Eigen::VectorXd* g);

// Solves A x = b for symmetric positive definite A (upper triangle read) by
// an unblocked Cholesky factorisation; false when A is not positive definite.
bool cholesky_solve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, Eigen::VectorXd* x);

}  // namespace hycol
