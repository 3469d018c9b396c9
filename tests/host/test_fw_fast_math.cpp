// The float path's sine/cosine and tanh (firmware/include/hycol/fast_math_f32.h)
// against double-precision libm: the error bounds its header states.
#include <gtest/gtest.h>

#include <cmath>

// A C header: its casts are C casts.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#include "hycol/fast_math_f32.h"
#pragma GCC diagnostic pop

namespace {

TEST(FastMathF32, SinCosWithinBoundOverTheReducedRange) {
  double worst_sin = 0, worst_cos = 0;
  for (long i = -40'000'000; i <= 40'000'000; i += 1) {
    const float x = float(double(i) * 3.2e-6);  // [-128, 128], 80 M points
    float s, c;
    hycol_sincosf(x, &s, &c);
    worst_sin = std::fmax(worst_sin, std::fabs(s - std::sin(double(x))));
    worst_cos = std::fmax(worst_cos, std::fabs(c - std::cos(double(x))));
  }
  EXPECT_LE(worst_sin, 1.5e-7);
  EXPECT_LE(worst_cos, 1.5e-7);
}

TEST(FastMathF32, SinCosAtQuadrantBoundariesAndBeyondTheRange) {
  for (int k = -80; k <= 80; ++k) {
    for (const double delta : {-1e-6, 0.0, 1e-6}) {
      const float x = float(k * M_PI / 2 + delta);
      float s, c;
      hycol_sincosf(x, &s, &c);
      EXPECT_NEAR(s, std::sin(double(x)), 1.5e-7) << x;
      EXPECT_NEAR(c, std::cos(double(x)), 1.5e-7) << x;
    }
  }
  for (const float x : {200.0f, -999.5f, 1e4f}) {  // libm fallback
    float s, c;
    hycol_sincosf(x, &s, &c);
    EXPECT_NEAR(s, std::sin(double(x)), 1e-6) << x;
    EXPECT_NEAR(c, std::cos(double(x)), 1e-6) << x;
  }
}

TEST(FastMathF32, TanhWithinBoundEverywhere) {
  double worst = 0;
  for (long i = -20'000'000; i <= 20'000'000; ++i) {
    const float x = float(double(i) * 6e-7);  // [-12, 12]
    worst = std::fmax(worst, std::fabs(hycol_tanhf(x) - std::tanh(double(x))));
  }
  EXPECT_LE(worst, 1.5e-7);
  EXPECT_EQ(hycol_tanhf(0.0f), 0.0f);
  EXPECT_EQ(hycol_tanhf(50.0f), 1.0f);
  EXPECT_EQ(hycol_tanhf(-1e30f), -1.0f);
  EXPECT_TRUE(std::isnan(hycol_tanhf(NAN)));
  // Odd, and monotone across the branch points.
  for (const float x : {0.3f, 0.625f, 1.7f, 8.99f, 9.01f}) EXPECT_EQ(hycol_tanhf(-x), -hycol_tanhf(x));
  EXPECT_LE(hycol_tanhf(std::nextafter(0.625f, 0.0f)), hycol_tanhf(0.625f));
}

}  // namespace
