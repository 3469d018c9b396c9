#include "hycol/kinematics_c_writer.hpp"

#include <array>
#include <sstream>
#include <vector>

#include "hycol/c_table_writer.hpp"
#include "hycol/error.hpp"

namespace hycol {
namespace {

struct Term {
  float constant;
  std::string factor;  // empty: the constant alone
};

// The sum of the terms whose constant is not zero, in order; "0.0f" when none
// is left. A constant factor of 1 is written too: the compiler folds it.
std::string sum(const std::vector<Term>& terms) {
  std::string s;
  for (const auto& t : terms) {
    if (t.constant == 0.0f) continue;
    const std::string term = t.factor.empty() ? c_float_literal(t.constant) : t.factor + " * " + c_float_literal(t.constant);
    s += (s.empty() ? "" : " + ") + term;
  }
  return s.empty() ? "0.0f" : s;
}

std::string at(const std::string& array, std::size_t i, std::size_t k) {
  return array + "[" + std::to_string(i) + "][" + std::to_string(k) + "]";
}

}  // namespace

std::string forward_kinematics_f32_c(const std::string& prefix, const FloatTables& t) {
  std::ostringstream o;
  o << "/* The frames' placements (hycol_forward_kinematics_f32): R = R_parent (a + sin q b + (1 - cos q) c),\n"
    << " * p = p_parent + R_parent origin, the joint axis z = R axis and o x z, for the frames above. Entries\n"
    << " * of R that are zero for every q are not multiplied. */\n"
    << "static void " << prefix << "forward_kinematics(const float* joint_sin, const float* joint_cos,\n"
    << "    float (*restrict r)[9], float (*restrict p)[3], float (*restrict z)[3], float (*restrict moment)[3]) {\n";
  // zero[i][k]: frame i's R entry k is 0 whatever q (the generic loop's
  // products with it are ±0 and leave its sums unchanged).
  std::vector<std::array<bool, 9>> zero(t.frames.size());
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    const auto& f = t.frames[i];
    // A parent's placement (and which of its entries are zero) must be
    // written before its children's: the firmware's tables are in that order.
    if (f.parent != 255 && f.parent >= i)
      throw RuntimeFailure("forward_kinematics_f32_c: frame " + std::to_string(i) + "'s parent " +
                           std::to_string(f.parent) + " is not an earlier frame");
    const std::string j = std::to_string(f.joint);
    bool uses_sin = false, uses_cos = false;
    std::array<bool, 9> local_zero{};
    for (std::size_t k = 0; k < 9; ++k) {
      uses_sin = uses_sin || f.b[k] != 0.0f;
      uses_cos = uses_cos || f.c[k] != 0.0f;
      local_zero[k] = f.a[k] == 0.0f && f.b[k] == 0.0f && f.c[k] == 0.0f;
    }
    o << "  {/* frame " << i << " */\n";
    if (uses_sin) o << "    const float s = joint_sin[" << j << "];\n";
    if (uses_cos) o << "    const float one_minus_c = 1.0f - joint_cos[" << j << "];\n";
    for (std::size_t k = 0; k < 9; ++k)
      if (!local_zero[k])
        o << "    const float l" << k << " = " << sum({{f.a[k], ""}, {f.b[k], "s"}, {f.c[k], "one_minus_c"}}) << ";\n";
    if (f.parent == 255) {
      zero[i] = local_zero;
      for (std::size_t k = 0; k < 9; ++k) o << "    " << at("r", i, k) << " = " << (local_zero[k] ? "0.0f" : "l" + std::to_string(k)) << ";\n";
      for (std::size_t k = 0; k < 3; ++k) o << "    " << at("p", i, k) << " = " << c_float_literal(f.origin[k]) << ";\n";
    } else {
      const std::size_t parent = f.parent;
      for (std::size_t row = 0; row < 3; ++row) {
        for (std::size_t col = 0; col < 3; ++col) {
          std::string s;
          for (std::size_t m = 0; m < 3; ++m) {
            if (local_zero[3 * m + col] || zero[parent][3 * row + m]) continue;
            s += (s.empty() ? "" : " + ") + at("r", parent, 3 * row + m) + " * l" + std::to_string(3 * m + col);
          }
          zero[i][3 * row + col] = s.empty();
          o << "    " << at("r", i, 3 * row + col) << " = " << (s.empty() ? "0.0f" : s) << ";\n";
        }
        std::string s;
        for (std::size_t m = 0; m < 3; ++m)
          if (f.origin[m] != 0.0f && !zero[parent][3 * row + m])
            s += at("r", parent, 3 * row + m) + " * " + c_float_literal(f.origin[m]) + " + ";
        o << "    " << at("p", i, row) << " = " << s << at("p", parent, row) << ";\n";
      }
    }
    for (std::size_t row = 0; row < 3; ++row) {
      std::string s;
      for (std::size_t m = 0; m < 3; ++m)
        if (f.axis[m] != 0.0f && !zero[i][3 * row + m])
          s += (s.empty() ? "" : " + ") + at("r", i, 3 * row + m) + " * " + c_float_literal(f.axis[m]);
      o << "    " << at("z", i, row) << " = " << (s.empty() ? "0.0f" : s) << ";\n";
    }
    const std::string pi = "p[" + std::to_string(i) + "]", zi = "z[" + std::to_string(i) + "]";
    o << "    " << at("moment", i, 0) << " = " << pi << "[1] * " << zi << "[2] - " << pi << "[2] * " << zi << "[1];\n"
      << "    " << at("moment", i, 1) << " = " << pi << "[2] * " << zi << "[0] - " << pi << "[0] * " << zi << "[2];\n"
      << "    " << at("moment", i, 2) << " = " << pi << "[0] * " << zi << "[1] - " << pi << "[1] * " << zi << "[0];\n"
      << "  }\n";
  }
  o << "}\n\n";
  return o.str();
}

}  // namespace hycol
