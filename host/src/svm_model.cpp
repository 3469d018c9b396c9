#include "hycol/det_math.hpp"
#include "hycol/svm_model.hpp"

#include <svm.h>

#include <climits>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "hycol/error.hpp"

// libsvm prints progress to stdout through a process-wide hook; a library must
// not write to the CLI's stdout, and the hook has C linkage.
extern "C" {
static void svm_print_nothing(const char*) {}
}

namespace hycol {
namespace {

std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

void silence_libsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&svm_print_nothing); });
}

// Writes x(q) (2n values: cos block, then sin block).
void features(const double* q, int n, double* x) {
  for (int j = 0; j < n; ++j) {
    det::sincos(q[j], &x[n + j], &x[j]);
  }
}

struct ModelDeleter {
  void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
};

void validate(const DistanceSet& train, const SvmOptions& options, Eigen::Index m) {
  if (!(std::isfinite(options.c) && options.c > 0))
    throw InputError("svm: options.c must be a positive finite number (got " + num(options.c) + ")");
  if (!(std::isfinite(options.epsilon) && options.epsilon >= 0))
    throw InputError("svm: options.epsilon must be a finite number >= 0 (got " + num(options.epsilon) + ")");
  if (!(std::isfinite(options.gamma) && options.gamma >= 0))
    throw InputError("svm: options.gamma must be a finite number >= 0 (got " + num(options.gamma) + ")");
  if (options.max_train == 0) throw InputError("svm: options.max_train must be > 0");
  if (!(std::isfinite(options.cache_mb) && options.cache_mb > 0))
    throw InputError("svm: options.cache_mb must be a positive finite number (got " + num(options.cache_mb) + ")");
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0))
    throw InputError("svm: options.tolerance must be a positive finite number (got " +
                     num(options.tolerance) + ")");

  if (train.size() == 0) throw InputError("svm: the training set is empty");
  if (train.q.rows() < 1) throw InputError("svm: train.q has no rows (no joints)");
  if (train.q.cols() != train.d.size())
    throw InputError("svm: train.q has " + std::to_string(train.q.cols()) + " columns but train.d has " +
                     std::to_string(train.d.size()) + " values");
  // libsvm indexes samples and features with int.
  if (m > INT_MAX || 2 * train.q.rows() >= INT_MAX)
    throw InputError("svm: the training set is too large for libsvm (use options.max_train)");
  for (Eigen::Index k = 0; k < m; ++k) {
    if (!std::isfinite(train.d[k]))
      throw InputError("svm: train.d[" + std::to_string(k) + "] is not finite (" + num(train.d[k]) + ")");
    for (Eigen::Index i = 0; i < train.q.rows(); ++i)
      if (!std::isfinite(train.q(i, k)))
        throw InputError("svm: train.q(" + std::to_string(i) + ", " + std::to_string(k) + ") is not finite (" +
                         num(train.q(i, k)) + ")");
  }
}

}  // namespace

SvmModel::SvmModel(int dimension, double gamma, Eigen::MatrixXd support, Eigen::VectorXd coefficients,
                   double rho)
    : dimension_(dimension),
      gamma_(gamma),
      support_(std::move(support)),
      coefficients_(std::move(coefficients)),
      rho_(rho),
      lipschitz_(0) {
  if (dimension_ < 1) throw InputError("svm: dimension must be >= 1 (got " + std::to_string(dimension_) + ")");
  if (!(std::isfinite(gamma_) && gamma_ > 0))
    throw InputError("svm: gamma must be a positive finite number (got " + num(gamma_) + ")");
  if (support_.rows() != 2 * static_cast<Eigen::Index>(dimension_))
    throw InputError("svm: support vectors have " + std::to_string(support_.rows()) + " features, expected " +
                     std::to_string(2 * dimension_));
  if (support_.cols() != coefficients_.size())
    throw InputError("svm: " + std::to_string(support_.cols()) + " support vectors but " +
                     std::to_string(coefficients_.size()) + " coefficients");
  if (!support_.allFinite()) throw InputError("svm: support vectors are not finite");
  if (!coefficients_.allFinite()) throw InputError("svm: coefficients are not finite");
  if (!std::isfinite(rho_)) throw InputError("svm: rho is not finite (" + num(rho_) + ")");
  lipschitz_ = coefficients_.cwiseAbs().sum() * std::sqrt(2 * gamma_) * det::exp(-0.5);
}

double SvmModel::evaluate(const double* q, double* gradient) const {
  const int n = dimension_;
  const Eigen::Index features_count = 2 * static_cast<Eigen::Index>(n);
  Eigen::VectorXd x(features_count);
  features(q, n, x.data());

  // ∂/∂x of Σ α_i k_i is −2γ Σ α_i k_i (x − x_i); the −2γ is applied once at the end.
  Eigen::VectorXd sum_x;
  if (gradient) sum_x.setZero(features_count);

  double value = 0;
  for (Eigen::Index i = 0; i < support_.cols(); ++i) {
    const double* s = support_.col(i).data();
    double r2 = 0;
    for (Eigen::Index j = 0; j < features_count; ++j) {
      const double t = x[j] - s[j];
      r2 += t * t;
    }
    const double term = coefficients_[i] * det::exp(-gamma_ * r2);
    value += term;
    if (gradient)
      for (Eigen::Index j = 0; j < features_count; ++j) sum_x[j] += term * (x[j] - s[j]);
  }

  if (gradient) {
    // Chain rule through x_j = cos q_j, x_{n+j} = sin q_j.
    for (int j = 0; j < n; ++j)
      gradient[j] = -2 * gamma_ * (-x[n + j] * sum_x[j] + x[j] * sum_x[n + j]);
  }
  return value - rho_;
}

double SvmModel::lipschitz_bound(const double* center, double half_width) const {
  // Over the box, x(q) stays within ρ = h√n of x(centre) (x is 1-Lipschitz),
  // so |x − x_i| lies in [r_i − ρ, r_i + ρ]. The kernel's slope 2γ r e^{−γr²}
  // rises up to r* = 1/√(2γ) and falls after: its largest value on that
  // interval bounds support vector i's share. Far vectors count for nothing,
  // which is what makes this useful where the global bound is not.
  const int n = dimension_;
  const Eigen::Index features_count = 2 * static_cast<Eigen::Index>(n);
  Eigen::VectorXd x(features_count);
  features(center, n, x.data());
  const double rho = half_width * std::sqrt(static_cast<double>(n));
  const double r_star = 1 / std::sqrt(2 * gamma_);
  auto slope = [&](double r) { return 2 * gamma_ * r * det::exp(-gamma_ * r * r); };
  double bound = 0;
  for (Eigen::Index i = 0; i < support_.cols(); ++i) {
    const double r = (x - support_.col(i)).norm();
    const double lo = std::max(0.0, r - rho), hi = r + rho;
    const double steepest = lo <= r_star && r_star <= hi ? slope(r_star) : hi < r_star ? slope(hi) : slope(lo);
    bound += std::abs(coefficients_[i]) * steepest;
  }
  return std::min(bound, lipschitz_);
}

SvmModel fit_svm(const DistanceSet& train, const SvmOptions& options) {
  const Eigen::Index m = options.max_train < static_cast<std::size_t>(train.size())
                             ? static_cast<Eigen::Index>(options.max_train)
                             : train.size();
  validate(train, options, m);
  silence_libsvm();

  const int n = train.dimension();
  const int features_count = 2 * n;
  const double gamma = options.gamma > 0 ? options.gamma : 1.0 / features_count;

  // Dense rows in libsvm's sparse format: 1-based indices, terminated by index −1.
  const std::size_t stride = static_cast<std::size_t>(features_count) + 1;
  std::vector<svm_node> nodes(static_cast<std::size_t>(m) * stride);
  std::vector<svm_node*> rows(static_cast<std::size_t>(m));
  std::vector<double> targets(static_cast<std::size_t>(m));
  std::vector<double> x(static_cast<std::size_t>(features_count));
  for (Eigen::Index k = 0; k < m; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    svm_node* row = nodes.data() + kk * stride;
    features(train.q.col(k).data(), n, x.data());
    for (int j = 0; j < features_count; ++j) row[j] = svm_node{j + 1, x[static_cast<std::size_t>(j)]};
    row[features_count] = svm_node{-1, 0};
    rows[kk] = row;
    targets[kk] = train.d[k];
  }

  svm_problem problem{};
  problem.l = static_cast<int>(m);
  problem.y = targets.data();
  problem.x = rows.data();

  svm_parameter param{};  // degree, coef0, nu and the class weights do not apply to RBF epsilon-SVR
  param.svm_type = EPSILON_SVR;
  param.kernel_type = RBF;
  param.gamma = gamma;
  param.cache_size = options.cache_mb;
  param.eps = options.tolerance;
  param.C = options.c;
  param.p = options.epsilon;
  param.shrinking = 1;
  param.probability = 0;  // probability estimates run a randomised cross-validation

  if (const char* problem_message = svm_check_parameter(&problem, &param))
    throw InputError(std::string("svm: ") + problem_message);

  const std::unique_ptr<svm_model, ModelDeleter> model(svm_train(&problem, &param));
  if (!model) throw RuntimeFailure("svm: libsvm returned no model");

  // The model's support vectors point into `nodes`: copy them before both go away.
  const Eigen::Index count = model->l;
  Eigen::MatrixXd support = Eigen::MatrixXd::Zero(features_count, count);
  Eigen::VectorXd coefficients(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    for (const svm_node* p = model->SV[i]; p->index != -1; ++p) {
      if (p->index < 1 || p->index > features_count)
        throw RuntimeFailure("svm: libsvm returned a support vector with feature index " +
                             std::to_string(p->index));
      support(p->index - 1, i) = p->value;
    }
    coefficients[i] = model->sv_coef[0][i];
  }
  const double rho = model->rho[0];
  if (!coefficients.allFinite() || !std::isfinite(rho))
    throw RuntimeFailure("svm: libsvm returned non-finite coefficients (C = " + num(options.c) +
                         ", gamma = " + num(gamma) + ")");
  return SvmModel(n, gamma, std::move(support), std::move(coefficients), rho);
}

}  // namespace hycol
