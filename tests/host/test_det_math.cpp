// hycol::det (host/include/hycol/det_math.hpp): accuracy against the x87
// long double functions, special values, and bit patterns that must never
// change (the same bits on every machine is the point of these functions).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "hycol/det_math.hpp"

namespace {

std::int64_t ordered(double x) {
  std::int64_t i = 0;
  std::memcpy(&i, &x, sizeof i);
  return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
}

std::int64_t ulps(double a, double b) {
  if (a == b) return 0;
  return std::llabs(ordered(a) - ordered(b));
}

std::uint64_t bits(double x) {
  std::uint64_t i = 0;
  std::memcpy(&i, &x, sizeof i);
  return i;
}

// Largest ulp distance to the long double reference over `count` points,
// uniform in [lo, hi] or log-uniform when `log_scale`.
std::int64_t worst_ulps(const std::function<double(double)>& f, const std::function<long double(long double)>& ref,
                        double lo, double hi, bool log_scale, int count = 400000) {
  std::mt19937_64 rng(7);
  std::int64_t worst = 0;
  for (int i = 0; i < count; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    const double x = log_scale ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
    worst = std::max(worst, ulps(f(x), static_cast<double>(ref(static_cast<long double>(x)))));
  }
  return worst;
}

// Measured: at most 1 ulp on 4 million points per function (and glibc's tanh
// at 2); the bound leaves one ulp of margin.
constexpr std::int64_t kMaxUlps = 2;

TEST(DetMath, SinCosWithinTwoUlps) {
  using hycol::det::cos;
  using hycol::det::sin;
  auto sinl_ = [](long double x) { return sinl(x); };
  auto cosl_ = [](long double x) { return cosl(x); };
  EXPECT_LE(worst_ulps([](double x) { return sin(x); }, sinl_, -10, 10, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return cos(x); }, cosl_, -10, 10, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return sin(x); }, sinl_, 1e-12, 1, true), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return cos(x); }, cosl_, 1e-12, 1, true), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return sin(x); }, sinl_, -1e5, 1e5, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return cos(x); }, cosl_, -1e5, 1e5, false), kMaxUlps);
}

TEST(DetMath, SinCosNearMultiplesOfHalfPi) {
  // The reduction's hard cases: the doubles next to k·π/2.
  std::int64_t worst = 0;
  for (int k = -20000; k <= 20000; ++k) {
    const double x = k * 1.5707963267948966;
    for (double y : {std::nextafter(x, -1e300), x, std::nextafter(x, 1e300)}) {
      worst = std::max(worst, ulps(hycol::det::sin(y), static_cast<double>(sinl(static_cast<long double>(y)))));
      worst = std::max(worst, ulps(hycol::det::cos(y), static_cast<double>(cosl(static_cast<long double>(y)))));
    }
  }
  EXPECT_LE(worst, kMaxUlps);
}

TEST(DetMath, ExpLogTanhWithinTwoUlps) {
  using namespace hycol;
  auto expl_ = [](long double x) { return expl(x); };
  auto expm1l_ = [](long double x) { return expm1l(x); };
  auto logl_ = [](long double x) { return logl(x); };
  auto tanhl_ = [](long double x) { return tanhl(x); };
  EXPECT_LE(worst_ulps([](double x) { return det::exp(x); }, expl_, -700, 700, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::exp(x); }, expl_, -2, 2, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::expm1(x); }, expm1l_, -50, 50, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::expm1(x); }, expm1l_, 1e-15, 1, true), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::expm1(-x); }, [](long double x) { return expm1l(-x); }, 1e-15, 1,
                       true),
            kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::log(x); }, logl_, 1e-300, 1e300, true), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::log(x); }, logl_, 0.5, 2, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::log(x); }, logl_, 1e-320, 1e-300, true), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::tanh(x); }, tanhl_, -25, 25, false), kMaxUlps);
  EXPECT_LE(worst_ulps([](double x) { return det::tanh(x); }, tanhl_, 1e-12, 3, true), kMaxUlps);
}

TEST(DetMath, SpecialValues) {
  using namespace hycol;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(bits(det::sin(-0.0)), bits(-0.0));
  EXPECT_EQ(det::cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(det::sin(inf)));
  EXPECT_TRUE(std::isnan(det::cos(nan)));
  EXPECT_EQ(det::exp(0.0), 1.0);
  EXPECT_EQ(det::exp(-inf), 0.0);
  EXPECT_EQ(det::exp(710.0), inf);
  EXPECT_GT(det::exp(-745.0), 0.0);  // subnormal, not flushed
  EXPECT_EQ(det::expm1(-inf), -1.0);
  EXPECT_EQ(det::log(1.0), 0.0);
  EXPECT_EQ(det::log(0.0), -inf);
  EXPECT_TRUE(std::isnan(det::log(-1.0)));
  EXPECT_EQ(det::log(inf), inf);
  EXPECT_EQ(det::tanh(30.0), 1.0);
  EXPECT_EQ(det::tanh(-30.0), -1.0);
  EXPECT_EQ(bits(det::tanh(-0.0)), bits(-0.0));
  EXPECT_TRUE(std::isnan(det::tanh(nan)));
}

// Bit patterns of this implementation, the same on every machine and build
// (a change here changes every dataset and network: it must be deliberate).
TEST(DetMath, FixedBitPatterns) {
  using namespace hycol;
  EXPECT_EQ(bits(det::sin(1.0)), 0x3feaed548f090ceeull);
  EXPECT_EQ(bits(det::cos(2.5)), 0xbfe9a2f7ef858b7dull);
  EXPECT_EQ(bits(det::exp(-3.25)), 0x3fa3da368521902dull);
  EXPECT_EQ(bits(det::log(0.3)), 0xbff34378fcbda721ull);
  EXPECT_EQ(bits(det::tanh(0.7)), 0x3fe356fb17af2e91ull);
}

}  // namespace
