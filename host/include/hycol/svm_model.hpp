// Gaussian-kernel SVM regression baseline for the learned joint-space
// distance: epsilon-SVR (libsvm) on the periodic features
// x(q) = [cos q_0 .. cos q_{n-1}, sin q_0 .. sin q_{n-1}], so that the kernel
// sees q and q + 2π e_i as the same configuration.
//
//   d̂(q) = Σ_i α_i exp(−γ |x(q) − x_i|²) − ρ
//
// libsvm is only used to train; the support vectors, α and ρ are copied into
// this model, so it is self-contained (libsvm stays a private dependency) and
// evaluating it is const, allocation-light and thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "hycol/distance_model.hpp"
#include "hycol/distance_set.hpp"

namespace hycol {

struct SvmOptions {
  double c = 10;                  // libsvm C
  double gamma = 0;               // RBF gamma on the features; 0 -> 1 / (number of features)
  double epsilon = 0.005;         // epsilon-SVR tube width
  std::size_t max_train = 20000;  // use the first max_train rows of the set (libsvm is O(N^2))
  double cache_mb = 200;          // libsvm kernel cache
  double tolerance = 1e-3;        // libsvm stopping criterion
};

class SvmModel final : public DistanceModel {
 public:
  // support: 2 n_R x N feature vectors (cos block, then sin block);
  // coefficients: N values α_i. Throws InputError on inconsistent or
  // non-finite arguments.
  SvmModel(int dimension, double gamma, Eigen::MatrixXd support, Eigen::VectorXd coefficients,
           double rho);

  int dimension() const override { return dimension_; }
  double evaluate(const double* q, double* gradient) const override;
  // Over the box: Σ|α_i| times the steepest slope of exp(−γ r²) over the
  // distances the box allows to x_i, never above the global bound
  // Σ|α_i| · √(2γ) · e^{−1/2} (x(q) is 1-Lipschitz).
  double lipschitz_bound(const double* center, double half_width) const override;

  std::string kind() const override { return "svm"; }
  std::string spec() const override { return "svm"; }
  std::size_t size() const override { return static_cast<std::size_t>(coefficients_.size()); }
  std::string size_unit() const override { return "support vectors"; }

  double gamma() const { return gamma_; }
  double rho() const { return rho_; }
  const Eigen::MatrixXd& support_vectors() const { return support_; }
  const Eigen::VectorXd& coefficients() const { return coefficients_; }

 private:
  int dimension_;
  double gamma_;
  Eigen::MatrixXd support_;
  Eigen::VectorXd coefficients_;
  double rho_;
  double lipschitz_;
};

// Trains on the first min(options.max_train, train.size()) configurations of
// `train` (q and d; the witnesses are not used). Throws InputError on invalid
// options or data, RuntimeFailure when libsvm returns a non-finite model.
// Deterministic: the same input gives the same model.
SvmModel fit_svm(const DistanceSet& train, const SvmOptions& options = {});

}  // namespace hycol
