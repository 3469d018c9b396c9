#include "hycol/mlp_c_writer.hpp"

#include <algorithm>
#include <sstream>

namespace hycol {
namespace {

std::string u(std::size_t v) { return std::to_string(v) + "u"; }

// The sum "b + w[0] * x0 + w[1] * x1 ..." in the generic loop's order:
// z = b, then z += w[i] x[i] for i = 0, 1, ...
std::string dot(std::size_t in, const std::string& first) {
  std::string s = first;
  for (std::size_t i = 0; i < in; ++i)
    s += std::string(i % 6 == 5 ? "\n                  " : "") + " + w[" + std::to_string(i) + "] * x" + std::to_string(i);
  return s;
}

void load_inputs(std::ostringstream& o, std::size_t in, std::size_t layer) {
  o << "    const float";
  for (std::size_t i = 0; i < in; ++i)
    o << (i ? "," : "") << ((i % 8 == 0 && i) ? "\n               " : " ") << "x" << i << " = a[" << layer << "][" << i
      << "]";
  o << ";\n";
}

}  // namespace

std::string mlp_f32_layers_name(const std::string& prefix, const std::vector<std::uint16_t>& sizes) {
  std::string s = prefix + "layers";
  for (const auto v : sizes) s += "_" + std::to_string(v);
  return s;
}

std::string mlp_f32_layers_c(const std::string& prefix, const std::vector<std::uint16_t>& sizes) {
  const std::string name = mlp_f32_layers_name(prefix, sizes);
  const std::size_t weight_layers = sizes.size() - 1;
  std::ostringstream o;
  o << "/* The layers of every [";
  for (std::size_t l = 0; l < sizes.size(); ++l) o << (l ? "," : "") << sizes[l];
  o << "] network (hycol_mlp_f32_forward_layers). */\n"
    << "static void " << name << "(const float* p, float (*a)[HYCOL_MLP_MAX_WIDTH]) {\n";
  for (std::size_t l = 0; l < weight_layers; ++l) {
    const std::size_t in = sizes[l], out = sizes[l + 1];
    const bool hidden = l + 1 < weight_layers;
    o << "  {\n";
    load_inputs(o, in, l);
    o << "    const float* w = p;\n"
      << "    const float* b = p + " << u(in * out) << ";\n"
      << "    for (uint32_t o = 0; o < " << u(out) << "; ++o, w += " << u(in) << ")\n"
      << "      a[" << l + 1 << "][o] = " << (hidden ? "hycol_tanhf(" : "") << dot(in, "b[o]") << (hidden ? ")" : "")
      << ";\n"
      << "    p = b + " << u(out) << ";\n"
      << "  }\n";
  }
  o << "}\n\n";

  // delta_l = W_l^T delta_{l+1} accumulated row by row, times 1 - a² below
  // the output: the generic loop's order (next[i] = 0, then += w[o][i] delta[o]).
  std::size_t parameters = 0;
  std::vector<std::size_t> weights_at;
  for (std::size_t l = 0; l < weight_layers; ++l) {
    weights_at.push_back(parameters);
    parameters += std::size_t(sizes[l]) * sizes[l + 1] + sizes[l + 1];
  }
  o << "/* Its backward pass (hycol_mlp_f32_backward_layers). */\n"
    << "static void " << name << "_backward(const float* p, const float (*a)[HYCOL_MLP_MAX_WIDTH], float* feature_gradient) {\n"
    << "  float delta[" << u(std::max<std::size_t>(1, *std::max_element(sizes.begin(), sizes.end() - 1))) << "];\n"
    << "  delta[0] = 1.0f;\n";
  for (std::size_t l = weight_layers; l-- > 0;) {
    const std::size_t in = sizes[l], out = sizes[l + 1];
    o << "  {\n"
      << "    const float* w = p + " << u(weights_at[l]) << ";\n"
      << "    float";
    for (std::size_t i = 0; i < in; ++i)
      o << (i ? "," : "") << ((i % 8 == 0 && i) ? "\n          " : " ") << "n" << i << " = 0.0f";
    o << ";\n"
      << "    for (uint32_t o = 0; o < " << u(out) << "; ++o, w += " << u(in) << ") {\n"
      << "      const float g = delta[o];\n";
    for (std::size_t i = 0; i < in; ++i) o << "      n" << i << " += w[" << i << "] * g;\n";
    o << "    }\n";
    for (std::size_t i = 0; i < in; ++i) {
      if (l > 0)
        o << "    delta[" << i << "] = n" << i << " * (1.0f - a[" << l << "][" << i << "] * a[" << l << "][" << i << "]);\n";
      else
        o << "    feature_gradient[" << i << "] = n" << i << ";\n";
    }
    o << "  }\n";
  }
  o << "}\n\n";
  return o.str();
}

}  // namespace hycol
