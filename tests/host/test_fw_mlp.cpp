// The firmware's float network (firmware/src/mlp_f32.c) against the host
// reference (hycol::Mlp, double) on 100,000 random configurations per shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hycol/mlp.h"

// A C header: its casts are C casts.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#include "hycol/fast_math_f32.h"
#pragma GCC diagnostic pop
#include "hycol/mlp.hpp"
#include "test_support.hpp"

namespace {

struct Pair {
  hycol::Mlp host;
  std::vector<float> parameters;
  hycol_mlp_f32 fw{};
};

Pair random_pair(const std::vector<int>& layers, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 0.6);
  Eigen::VectorXd p(static_cast<Eigen::Index>(hycol::mlp_parameter_count(layers)));
  for (Eigen::Index k = 0; k < p.size(); ++k) p[k] = static_cast<double>(static_cast<float>(g(rng)));
  Pair pair{hycol::Mlp(layers, p), {}, {}};
  for (Eigen::Index k = 0; k < p.size(); ++k) pair.parameters.push_back(static_cast<float>(p[k]));
  pair.fw.layer_count = static_cast<std::uint8_t>(layers.size());
  for (std::size_t l = 0; l < layers.size(); ++l) pair.fw.sizes[l] = static_cast<std::uint16_t>(layers[l]);
  return pair;
}

TEST(FirmwareMlp, MatchesTheHostReference) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const auto& layers : std::vector<std::vector<int>>{{4, 8, 1}, {4, 20, 1}, {4, 10, 10, 1}, {6, 18, 1}, {6, 48, 18, 1}}) {
    Pair pair = random_pair(layers, 4);
    pair.fw.parameters = pair.parameters.data();
    ASSERT_EQ(hycol_mlp_parameter_count(&pair.fw), pair.host.size());
    const int n = pair.host.dimension();
    double worst_d = 0, worst_g = 0;
    for (int t = 0; t < 100000; ++t) {
      double q[4], g[4];
      float qf[4], gf[4], df = 0;
      for (int i = 0; i < n; ++i) {
        qf[i] = static_cast<float>(u(rng));
        q[i] = qf[i];
      }
      const double d = pair.host.evaluate(q, g);
      ASSERT_EQ(hycol_mlp_f32_evaluate(&pair.fw, qf, &df, gf), HYCOL_MLP_OK);
      worst_d = std::max(worst_d, std::abs(static_cast<double>(df) - d));
      for (int i = 0; i < n; ++i) worst_g = std::max(worst_g, std::abs(static_cast<double>(gf[i]) - g[i]));
    }
    RecordProperty("max_distance_error_" + pair.host.spec(), hycol::test::sci(worst_d));
    EXPECT_LT(worst_d, 1e-5) << pair.host.spec();
    EXPECT_LT(worst_g, 1e-4) << pair.host.spec();
  }
}

TEST(FirmwareMlp, RejectsBadInputWithoutWritingOutputs) {
  Pair pair = random_pair({4, 8, 1}, 1);
  pair.fw.parameters = pair.parameters.data();
  float q[2] = {0.1f, 0.2f}, d = 7.0f, g[2] = {7.0f, 7.0f};
  EXPECT_EQ(hycol_mlp_f32_evaluate(nullptr, q, &d, g), HYCOL_MLP_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_mlp_f32_evaluate(&pair.fw, nullptr, &d, g), HYCOL_MLP_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_mlp_f32_evaluate(&pair.fw, q, nullptr, g), HYCOL_MLP_ERROR_ARGUMENT);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e6f}) {
    q[1] = bad;
    EXPECT_EQ(hycol_mlp_f32_evaluate(&pair.fw, q, &d, g), HYCOL_MLP_ERROR_INPUT) << bad;
  }
  q[1] = 0.2f;
  hycol_mlp_f32 odd = pair.fw;
  odd.sizes[0] = 5;
  EXPECT_EQ(hycol_mlp_f32_evaluate(&odd, q, &d, g), HYCOL_MLP_ERROR_SHAPE);
  EXPECT_EQ(hycol_mlp_parameter_count(&odd), 0u);
  hycol_mlp_f32 wide = pair.fw;
  wide.sizes[1] = HYCOL_MLP_MAX_WIDTH + 1;
  EXPECT_EQ(hycol_mlp_f32_evaluate(&wide, q, &d, g), HYCOL_MLP_ERROR_SHAPE);
  hycol_mlp_f32 two_out = pair.fw;
  two_out.sizes[2] = 2;
  EXPECT_EQ(hycol_mlp_f32_evaluate(&two_out, q, &d, g), HYCOL_MLP_ERROR_SHAPE);
  std::vector<float> corrupt = pair.parameters;
  corrupt.back() = std::numeric_limits<float>::quiet_NaN();  // the output bias
  hycol_mlp_f32 broken = pair.fw;
  broken.parameters = corrupt.data();
  EXPECT_EQ(hycol_mlp_f32_evaluate(&broken, q, &d, g), HYCOL_MLP_ERROR_NUMERIC);
  EXPECT_EQ(d, 7.0f) << "outputs untouched on error";
  EXPECT_EQ(g[0], 7.0f);
  EXPECT_EQ(hycol_mlp_f32_evaluate(&pair.fw, q, &d, nullptr), HYCOL_MLP_OK) << "the gradient is optional";
  EXPECT_NE(d, 7.0f);
}

// From features: the value and gradient of the angles' own forward pass, bit
// for bit, when the features are the library's own sines and cosines (a
// mirror's sign applied to the sine); bad features refused.
TEST(FirmwareMlp, ForwardFromFeaturesIsTheForwardPass) {
  Pair pair = random_pair({6, 16, 8, 1}, 3);
  pair.fw.parameters = pair.parameters.data();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-7.0f, 7.0f);
  for (int t = 0; t < 20000; ++t) {
    float q[3], features[6], d_angles = 0, d_features = 0, g_angles[3], g_features[3];
    for (int i = 0; i < 3; ++i) {
      const float angle = u(rng), sign = i == 1 ? -1.0f : 1.0f;
      float s, c;
      hycol_sincosf(angle, &s, &c);
      q[i] = sign * angle;
      features[i] = c;
      features[3 + i] = sign * s;
    }
    hycol_mlp_f32_scratch a, b;
    ASSERT_EQ(hycol_mlp_f32_forward(&pair.fw, q, &a, &d_angles), HYCOL_MLP_OK);
    std::copy(features, features + 6, b.activation[0]);
    ASSERT_EQ(hycol_mlp_f32_forward_features(&pair.fw, &b, &d_features), HYCOL_MLP_OK);
    ASSERT_EQ(d_angles, d_features) << t;
    ASSERT_EQ(hycol_mlp_f32_gradient(&pair.fw, &a, g_angles), HYCOL_MLP_OK);
    ASSERT_EQ(hycol_mlp_f32_gradient(&pair.fw, &b, g_features), HYCOL_MLP_OK);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(g_angles[i], g_features[i]) << t;
  }
  float d = 7.0f;
  hycol_mlp_f32_scratch scratch;
  const float features[6] = {1, 0, 0, 0, 1, 1};
  std::copy(features, features + 6, scratch.activation[0]);
  EXPECT_EQ(hycol_mlp_f32_forward_features(nullptr, &scratch, &d), HYCOL_MLP_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_mlp_f32_forward_features(&pair.fw, nullptr, &d), HYCOL_MLP_ERROR_ARGUMENT);
  EXPECT_EQ(hycol_mlp_f32_forward_features(&pair.fw, &scratch, nullptr), HYCOL_MLP_ERROR_ARGUMENT);
  hycol_mlp_f32 odd = pair.fw;
  odd.sizes[0] = 5;
  EXPECT_EQ(hycol_mlp_f32_forward_features(&odd, &scratch, &d), HYCOL_MLP_ERROR_SHAPE);
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1.01f, -2.0f}) {
    scratch.activation[0][2] = bad;
    EXPECT_EQ(hycol_mlp_f32_forward_features(&pair.fw, &scratch, &d), HYCOL_MLP_ERROR_INPUT) << bad;
  }
  EXPECT_EQ(d, 7.0f) << "output untouched on error";
  scratch.activation[0][2] = 0.0f;
  EXPECT_EQ(hycol_mlp_f32_forward_features(&pair.fw, &scratch, &d), HYCOL_MLP_OK);
  EXPECT_NE(d, 7.0f);
}

}  // namespace
