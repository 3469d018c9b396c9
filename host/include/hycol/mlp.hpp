// The joint-space distance network of the paper: a multilayer perceptron with
// tanh hidden layers on the features x = [cos q_R, sin q_R] (cosines first),
// a linear scalar output, and the analytic gradient with respect to q_R.
//
// Layer sizes include the input and output: "4,20,1" is 2 joints, 20 hidden
// units, one output. Parameters are one flat vector, layer by layer: the
// weights W_l (out x in, row-major), then the biases b_l; the firmware tables
// use the same order.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hycol/distance_model.hpp"

namespace hycol {

constexpr int kMlpMaxLayers = 8;
constexpr int kMlpMaxWidth = 256;

// "4,20,1" for a pair with `dimension` joints: sizes >= 1, first 2 * dimension,
// last 1, at most 8 layers of at most 256 units. InputError naming --model.
std::vector<int> parse_mlp_layers(const std::string& text, int dimension);
std::size_t mlp_parameter_count(const std::vector<int>& layers);

class Mlp final : public DistanceModel {
 public:
  Mlp(std::vector<int> layers, Eigen::VectorXd parameters);

  int dimension() const override { return layers_.front() / 2; }
  double evaluate(const double* q, double* gradient) const override;
  double lipschitz_bound(const double* center, double half_width) const override;
  std::string kind() const override { return "mlp"; }
  std::string spec() const override;
  std::size_t size() const override { return static_cast<std::size_t>(parameters_.size()); }
  std::string size_unit() const override { return "parameters"; }

  // Product of the layers' spectral norms (tanh is 1-Lipschitz, the feature
  // map too): the global Lipschitz bound of the certificate.
  double lipschitz_global() const { return lipschitz_global_; }

  // d̂(q) and ∂d̂/∂θ (size() values) for training.
  double evaluate_parameter_gradient(const double* q, double* dparameters) const;

  const std::vector<int>& layers() const { return layers_; }
  const Eigen::VectorXd& parameters() const { return parameters_; }
  void set_parameters(const Eigen::VectorXd& parameters);
  // Offsets of W_l and b_l (l = 0 for the first weight layer) in parameters().
  std::size_t weight_offset(std::size_t l) const { return offsets_[l]; }
  std::size_t bias_offset(std::size_t l) const {
    return offsets_[l] + static_cast<std::size_t>(layers_[l] * layers_[l + 1]);
  }

 private:
  std::vector<int> layers_;
  Eigen::VectorXd parameters_;
  std::vector<std::size_t> offsets_;
  int widest_ = 0;
  double lipschitz_global_ = 0;
  double spectral_bound() const;
  using Activations = double[kMlpMaxLayers][kMlpMaxWidth];
  void forward(const double* q, Activations& act) const;  // every layer's output
};

}  // namespace hycol
