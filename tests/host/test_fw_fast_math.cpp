// The float path's sine/cosine and tanh (firmware/include/hycol/fast_math_f32.h)
// against double-precision libm: the error bounds its header states.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
  for (const float x : {0.3f, 0.625f, 1.7f, 8.99f, 9.01f}) EXPECT_EQ(hycol_tanhf(-x), -hycol_tanhf(x));
}

TEST(FastMathF32, TanhPiecesMeetAtTheirJoints) {
  // The pieces share their end points, so tanh rises across a joint as it
  // does inside a piece: by float rounding at most one ulp of 1 (6e-8) down
  // where tanh itself rises by less than that.
  const float ulp = 1.0f - std::nextafter(1.0f, 0.0f);
  for (int k = 1; k <= 144; ++k) {
    const float joint = float(k) / 16;
    float before = hycol_tanhf(std::nextafter(joint, 0.0f));
    for (int step = 0; step < 64; ++step) {
      const float x = std::nextafter(joint, 0.0f) + float(step) * 1e-7f * joint;
      const float y = hycol_tanhf(x);
      EXPECT_LE(before, y + ulp) << "at " << x;
      before = y;
    }
  }
}

// The cubic interpolant of tanh through the Chebyshev–Lobatto points of
// [k/16, (k+1)/16], coefficients in t = 16x - k, in long double.
std::array<float, 4> tanh_piece(int k) {
  constexpr int n = 4;
  const long double pi = 3.141592653589793238462643383279502884L;
  long double a[n][n + 1];
  for (int i = 0; i < n; ++i) {
    const long double t = 0.5L - 0.5L * std::cos(i * pi / (n - 1));
    long double power = 1;
    for (int j = 0; j < n; ++j, power *= t) a[i][j] = power;
    a[i][n] = std::tanh((k + t) / 16);
  }
  for (int col = 0; col < n; ++col) {  // Gauss–Jordan, partial pivoting
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    for (int j = 0; j <= n; ++j) std::swap(a[col][j], a[pivot][j]);
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const long double f = a[r][col] / a[col][col];
      for (int j = 0; j <= n; ++j) a[r][j] -= f * a[col][j];
    }
  }
  std::array<float, 4> c{};
  for (int i = 0; i < n; ++i) c[static_cast<std::size_t>(i)] = float(a[i][n] / a[i][i]);
  return c;
}

TEST(FastMathF32, TanhTableIsTheInterpolantItsCommentNames) {
  const bool print = std::getenv("HYCOL_PRINT_TANH_TABLE") != nullptr;
  for (int k = 0; k < 144; ++k) {
    const auto c = tanh_piece(k);
    if (print) std::printf("    {%af, %af, %af, %af},\n", double(c[0]), double(c[1]), double(c[2]), double(c[3]));
    for (std::size_t j = 0; j < 4; ++j) {
      const float stored = hycol_tanh_pieces_f32[k][j];
      // another libm's long double tanh may round a last bit differently
      EXPECT_LE(std::fabs(stored - c[j]), std::fabs(std::nextafter(c[j], INFINITY) - c[j]))
          << "piece " << k << " coefficient " << j;
    }
  }
}

}  // namespace
