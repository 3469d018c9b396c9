// A learned joint-space distance d̂(q_R) ≈ d_S(q_R): the common face of the
// MLP and the two baselines (Fourier series, Gaussian-kernel SVM), so that
// metrics, offsets, pictures and the generated tables treat them alike.
//
// Coordinates are the pair's joint subspace q_R (n_R = 1..4 values, in the
// order of JointSpaceProblem::joints). Models are constant after training and
// safe to evaluate from several threads.
#pragma once

#include <cstddef>
#include <string>

namespace hycol {

class DistanceModel {
 public:
  virtual ~DistanceModel() = default;

  virtual int dimension() const = 0;  // n_R
  // d̂(q); when gradient is not null it receives ∂d̂/∂q (n_R values).
  virtual double evaluate(const double* q, double* gradient) const = 0;
  // An upper bound of |∇d̂|₂ over the box q ∈ center ± half_width (every
  // coordinate). A global Lipschitz bound is a valid (loose) answer; the
  // certified offset gets tighter the tighter this is.
  virtual double lipschitz_bound(const double* center, double half_width) const = 0;

  virtual std::string kind() const = 0;        // "mlp", "fourier", "svm"
  virtual std::string spec() const = 0;        // "4,20,1", "fourier:112", "svm"
  virtual std::size_t size() const = 0;        // parameters / coefficients / support vectors
  virtual std::string size_unit() const = 0;   // "parameters", "coefficients", "support vectors"
};

}  // namespace hycol
