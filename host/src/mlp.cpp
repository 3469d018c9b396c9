#include "hycol/det_math.hpp"
#include "hycol/mlp.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "hycol/error.hpp"

namespace hycol {

namespace {

// Range of cos (phase 0) or sin (phase π/2) over [lo, hi].
void trig_interval(double lo, double hi, double phase, double* out_lo, double* out_hi) {
  const double a = det::cos(lo - phase), b = det::cos(hi - phase);
  double mn = std::min(a, b), mx = std::max(a, b);
  // cos(t - phase) peaks at t = phase + 2kπ and dips at phase + (2k+1)π.
  const double first_peak = std::ceil((lo - phase) / (2 * M_PI)) * 2 * M_PI + phase;
  if (first_peak <= hi) mx = 1;
  const double first_dip = std::ceil((lo - phase - M_PI) / (2 * M_PI)) * 2 * M_PI + phase + M_PI;
  if (first_dip <= hi) mn = -1;
  *out_lo = mn;
  *out_hi = mx;
}

double tanh_slope(double z) {
  const double t = det::tanh(z);
  return 1 - t * t;
}
}  // namespace

std::vector<int> parse_mlp_layers(const std::string& text, int dimension) {
  std::vector<int> layers;
  if (!text.empty() && text.back() == ',')
    throw InputError("--model: '" + text + "': layer sizes are integers from 1 to " + std::to_string(kMlpMaxWidth));
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || v < 1 || v > kMlpMaxWidth)
      throw InputError("--model: '" + text + "': layer sizes are integers from 1 to " + std::to_string(kMlpMaxWidth));
    layers.push_back(v);
  }
  if (layers.size() < 2 || layers.size() > kMlpMaxLayers)
    throw InputError("--model: '" + text + "': 2 to " + std::to_string(kMlpMaxLayers) + " layer sizes");
  if (layers.front() != 2 * dimension)
    throw InputError("--model: '" + text + "': the input layer is [cos q, sin q], " + std::to_string(2 * dimension) +
                     " values for " + std::to_string(dimension) + " joints");
  if (layers.back() != 1) throw InputError("--model: '" + text + "': the output layer is one distance");
  return layers;
}

std::size_t mlp_parameter_count(const std::vector<int>& layers) {
  std::size_t n = 0;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l)
    n += static_cast<std::size_t>(layers[l] * layers[l + 1] + layers[l + 1]);
  return n;
}

Mlp::Mlp(std::vector<int> layers, Eigen::VectorXd parameters) : layers_(std::move(layers)) {
  if (layers_.size() < 2 || layers_.front() % 2 != 0 || layers_.back() != 1)
    throw InputError("mlp: layers must be [2 n, ..., 1]");
  std::size_t at = 0;
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l) {
    offsets_.push_back(at);
    at += static_cast<std::size_t>(layers_[l] * layers_[l + 1] + layers_[l + 1]);
  }
  for (int w : layers_) widest_ = std::max(widest_, w);
  set_parameters(parameters);
}

void Mlp::set_parameters(const Eigen::VectorXd& parameters) {
  if (static_cast<std::size_t>(parameters.size()) != mlp_parameter_count(layers_))
    throw InputError("mlp: " + std::to_string(parameters.size()) + " parameters for layers " + spec() + ", expected " +
                     std::to_string(mlp_parameter_count(layers_)));
  if (!parameters.allFinite()) throw InputError("mlp: non-finite parameters");
  parameters_ = parameters;
  lipschitz_global_ = spectral_bound();
}

std::string Mlp::spec() const {
  std::string s;
  for (int w : layers_) s += (s.empty() ? "" : ",") + std::to_string(w);
  return s;
}

void Mlp::forward(const double* q, Activations& act) const {
  const int n = dimension();
  const std::size_t L = layers_.size() - 1;
  for (int i = 0; i < n; ++i) {
    det::sincos(q[i], &act[0][n + i], &act[0][i]);
  }
  const double* p = parameters_.data();
  for (std::size_t l = 0; l < L; ++l) {
    const int in = layers_[l], out = layers_[l + 1];
    const double* W = p + offsets_[l];
    const double* b = W + in * out;
    for (int o = 0; o < out; ++o) {
      double z = b[o];
      for (int i = 0; i < in; ++i) z += W[o * in + i] * act[l][i];
      act[l + 1][o] = l + 1 < L ? det::tanh(z) : z;
    }
  }
}

double Mlp::evaluate(const double* q, double* gradient) const {
  const int n = dimension();
  const std::size_t L = layers_.size() - 1;  // weight layers
  // Activations of every layer are kept for the backward pass.
  Activations act;
  forward(q, act);
  const double* p = parameters_.data();
  if (gradient) {
    double delta[kMlpMaxWidth], next[kMlpMaxWidth];
    delta[0] = 1;
    for (std::size_t l = L; l-- > 0;) {
      const int in = layers_[l], out = layers_[l + 1];
      const double* W = p + offsets_[l];
      for (int i = 0; i < in; ++i) {
        double s = 0;
        for (int o = 0; o < out; ++o) s += W[o * in + i] * delta[o];
        next[i] = l > 0 ? s * (1 - act[l][i] * act[l][i]) : s;
      }
      std::copy(next, next + in, delta);
    }
    for (int i = 0; i < n; ++i) gradient[i] = -act[0][n + i] * delta[i] + act[0][i] * delta[n + i];
  }
  return act[L][0];
}

double Mlp::evaluate_parameter_gradient(const double* q, double* dp) const {
  const std::size_t L = layers_.size() - 1;  // weight layers
  // Activations of every layer are kept for the backward pass.
  Activations act;
  forward(q, act);
  const double* p = parameters_.data();
  double delta[kMlpMaxWidth], next[kMlpMaxWidth];
  delta[0] = 1;  // ∂y/∂z of the output layer
  for (std::size_t l = L; l-- > 0;) {
    const int in = layers_[l], out = layers_[l + 1];
    const double* W = p + offsets_[l];
    double* dW = dp + offsets_[l];
    double* db = dW + in * out;
    for (int o = 0; o < out; ++o) {
      for (int i = 0; i < in; ++i) dW[o * in + i] = delta[o] * act[l][i];
      db[o] = delta[o];
    }
    if (l == 0) break;
    for (int i = 0; i < in; ++i) {
      double s = 0;
      for (int o = 0; o < out; ++o) s += W[o * in + i] * delta[o];
      next[i] = s * (1 - act[l][i] * act[l][i]);
    }
    std::copy(next, next + in, delta);
  }
  return act[L][0];
}

double Mlp::lipschitz_bound(const double* center, double h) const {
  // Interval bounds through the network over the box, then interval bounds on
  // the backward pass: |∂d̂/∂x| per feature, hence per joint.
  const int n = dimension();
  const std::size_t L = layers_.size() - 1;
  double lo[kMlpMaxLayers][kMlpMaxWidth], hi[kMlpMaxLayers][kMlpMaxWidth];      // activations
  double slo[kMlpMaxLayers][kMlpMaxWidth], shi[kMlpMaxLayers][kMlpMaxWidth];    // tanh slopes
  for (int i = 0; i < n; ++i) {
    trig_interval(center[i] - h, center[i] + h, 0.0, &lo[0][i], &hi[0][i]);
    trig_interval(center[i] - h, center[i] + h, M_PI / 2, &lo[0][n + i], &hi[0][n + i]);
  }
  const double* p = parameters_.data();
  for (std::size_t l = 0; l + 1 < L; ++l) {
    const int in = layers_[l], out = layers_[l + 1];
    const double* W = p + offsets_[l];
    const double* b = W + in * out;
    for (int o = 0; o < out; ++o) {
      double zl = b[o], zh = b[o];
      for (int i = 0; i < in; ++i) {
        const double w = W[o * in + i];
        zl += w > 0 ? w * lo[l][i] : w * hi[l][i];
        zh += w > 0 ? w * hi[l][i] : w * lo[l][i];
      }
      lo[l + 1][o] = det::tanh(zl);
      hi[l + 1][o] = det::tanh(zh);
      // tanh' falls with |z|: largest where z is nearest 0, smallest at the far end.
      shi[l + 1][o] = (zl <= 0 && zh >= 0) ? 1.0 : std::max(tanh_slope(zl), tanh_slope(zh));
      slo[l + 1][o] = std::min(tanh_slope(zl), tanh_slope(zh));
    }
  }
  // Backward: interval of ∂y/∂a_l.
  double glo[kMlpMaxWidth], ghi[kMlpMaxWidth], nlo[kMlpMaxWidth], nhi[kMlpMaxWidth];
  glo[0] = ghi[0] = 1;
  for (std::size_t l = L; l-- > 0;) {
    const int in = layers_[l], out = layers_[l + 1];
    const double* W = p + offsets_[l];
    for (int i = 0; i < in; ++i) {
      double a = 0, b = 0;
      for (int o = 0; o < out; ++o) {
        const double w = W[o * in + i];
        a += w > 0 ? w * glo[o] : w * ghi[o];
        b += w > 0 ? w * ghi[o] : w * glo[o];
      }
      if (l > 0) {  // times the slope interval [slo, shi] (slopes are positive)
        const double s0 = slo[l][i], s1 = shi[l][i];
        nlo[i] = std::min({a * s0, a * s1});
        nhi[i] = std::max({b * s0, b * s1});
      } else {
        nlo[i] = a;
        nhi[i] = b;
      }
    }
    std::copy(nlo, nlo + in, glo);
    std::copy(nhi, nhi + in, ghi);
  }
  // ∂d̂/∂q_i = −sin q_i · g_cos + cos q_i · g_sin, by interval products (exact
  // for a point box).
  auto product = [](double a0, double a1, double b0, double b1, double* lo_out, double* hi_out) {
    const double c[4] = {a0 * b0, a0 * b1, a1 * b0, a1 * b1};
    *lo_out = std::min({c[0], c[1], c[2], c[3]});
    *hi_out = std::max({c[0], c[1], c[2], c[3]});
  };
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    double p0, p1, r0, r1;
    product(-hi[0][n + i], -lo[0][n + i], glo[i], ghi[i], &p0, &p1);   // −sin q · g_cos
    product(lo[0][i], hi[0][i], glo[n + i], ghi[n + i], &r0, &r1);     // cos q · g_sin
    const double m = std::max(std::abs(p0 + r0), std::abs(p1 + r1));
    sum += m * m;
  }
  // Both are bounds; intervals can be the looser one on large boxes.
  return std::min(std::sqrt(sum), lipschitz_global_);
}

double Mlp::spectral_bound() const {
  double bound = 1;
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l) {
    const int in = layers_[l], out = layers_[l + 1];
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> W(
        parameters_.data() + offsets_[l], out, in);
    bound *= Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues()[0];
  }
  return bound;
}

}  // namespace hycol
