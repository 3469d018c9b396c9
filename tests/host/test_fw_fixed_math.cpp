// The fixed-point arithmetic of the firmware (firmware/include/hycol/fixed_math.h)
// against double-precision libm and __int128: dense sweeps over the whole
// int32 range, random inputs and the extremes, with the error bounds the
// header states asserted (and recorded as test properties).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

// A C header: its casts are C casts.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#include "hycol/fixed_math.h"
#pragma GCC diagnostic pop

#include "test_support.hpp"

namespace {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

constexpr double kQ27 = 1.0 / (1 << 27);
constexpr double kQ30 = 1.0 / (1 << 30);

double angle_of(std::int32_t q27) { return static_cast<double>(q27) * kQ27; }

struct SinCosError {
  double sin = 0, cos = 0;
  void add(std::int32_t angle) {
    hycol_q30_t s = 0, c = 0;
    hycol_sincos_q30(angle, &s, &c);
    const double x = angle_of(angle);
    sin = std::fmax(sin, std::fabs(s * kQ30 - std::sin(x)));
    cos = std::fmax(cos, std::fabs(c * kQ30 - std::cos(x)));
  }
};

// Q27 angles closest to k pi / 2 for |k| up to the int32 range (±16 rad).
std::vector<std::int32_t> quarter_turn_angles() {
  std::vector<std::int32_t> out;
  for (int k = -10; k <= 10; ++k) {
    const double a = std::round(k * M_PI / 2 * (1 << 27));
    if (std::fabs(a) < 2147483647.0) out.push_back(static_cast<std::int32_t>(a));
  }
  return out;
}

constexpr double kSinCosBound = 1e-9;
constexpr double kTanhBound = 1.5e-9;

TEST(FwFixedMath, SinCosOverTheWholeInt32Range) {
  SinCosError e;
  // Every 251st Q27 angle of [-16, 16) rad (17 M points, every phase of every segment).
  for (std::int64_t a = INT32_MIN; a <= INT32_MAX; a += 251) e.add(static_cast<std::int32_t>(a));
  for (std::int32_t a : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX}) e.add(a);
  // Around every multiple of pi/2 (quadrant and table ends).
  for (std::int32_t centre : quarter_turn_angles())
    for (std::int64_t d = -4096; d <= 4096; ++d) {
      const std::int64_t a = centre + d;
      if (a >= INT32_MIN && a <= INT32_MAX) e.add(static_cast<std::int32_t>(a));
    }
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int32_t> any(INT32_MIN, INT32_MAX);
  for (int i = 0; i < 2'000'000; ++i) e.add(any(rng));
  RecordProperty("max_sin_error", hycol::test::sci(e.sin));
  RecordProperty("max_cos_error", hycol::test::sci(e.cos));
  std::printf("sin/cos Q30: max error sin %.3g cos %.3g\n", e.sin, e.cos);
  EXPECT_LE(e.sin, kSinCosBound);
  EXPECT_LE(e.cos, kSinCosBound);
}

TEST(FwFixedMath, SinCosExactValuesAndSymmetries) {
  hycol_q30_t s = 7, c = 7;
  hycol_sincos_q30(0, &s, &c);
  EXPECT_EQ(s, 0);
  EXPECT_EQ(c, HYCOL_Q30_ONE);
  // One output may be omitted.
  hycol_sincos_q30(123456789, &s, nullptr);
  hycol_q30_t c2 = 0;
  hycol_sincos_q30(123456789, nullptr, &c2);
  EXPECT_NEAR(s * kQ30, std::sin(angle_of(123456789)), kSinCosBound);
  EXPECT_NEAR(c2 * kQ30, std::cos(angle_of(123456789)), kSinCosBound);
  // Never beyond ±1, s^2 + c^2 = 1 to a few LSB.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int32_t> any(INT32_MIN, INT32_MAX);
  for (int i = 0; i < 200'000; ++i) {
    hycol_sincos_q30(any(rng), &s, &c);
    ASSERT_LE(std::abs(s), HYCOL_Q30_ONE);
    ASSERT_LE(std::abs(c), HYCOL_Q30_ONE);
    const double norm = std::hypot(s * kQ30, c * kQ30);
    ASSERT_NEAR(norm, 1.0, 3e-9);
  }
}

TEST(FwFixedMath, TanhOverTheWholeInt32Range) {
  double worst = 0;
  auto add = [&](std::int32_t x) {
    const double t = hycol_tanh_q30(x) * kQ30;
    worst = std::fmax(worst, std::fabs(t - std::tanh(angle_of(x))));
  };
  for (std::int64_t x = INT32_MIN; x <= INT32_MAX; x += 251) add(static_cast<std::int32_t>(x));
  // Densely on [-12.5, 12.5] where the table is, every 7th LSB near 0 and around the table end.
  for (std::int64_t x = -(12LL << 27) - (1 << 26); x <= (12LL << 27) + (1 << 26); x += 53)
    add(static_cast<std::int32_t>(x));
  for (std::int32_t x = -(1 << 22); x <= (1 << 22); x += 7) add(x);
  for (std::int32_t x : {INT32_MIN, -(12 << 27) - 1, -(12 << 27), -(12 << 27) + 1, -1, 0, 1, (12 << 27) - 1,
                         12 << 27, INT32_MAX})
    add(x);
  RecordProperty("max_tanh_error", hycol::test::sci(worst));
  std::printf("tanh Q30: max error %.3g\n", worst);
  EXPECT_LE(worst, kTanhBound);
}

TEST(FwFixedMath, TanhIsOddMonotoneAndSaturates) {
  EXPECT_EQ(hycol_tanh_q30(0), 0);
  EXPECT_EQ(hycol_tanh_q30(INT32_MAX), HYCOL_Q30_ONE);
  EXPECT_EQ(hycol_tanh_q30(INT32_MIN), -HYCOL_Q30_ONE);
  hycol_q30_t previous = hycol_tanh_q30(-(13 << 27));
  for (std::int32_t x = -(13 << 27); x <= (13 << 27) - 997; x += 997) {
    const hycol_q30_t t = hycol_tanh_q30(x + 997);
    ASSERT_GE(t, previous - 1) << x;  // monotone to the last Q30 bit of interpolation rounding
    ASSERT_EQ(hycol_tanh_q30(-x), -hycol_tanh_q30(x)) << x;
    previous = t;
  }
  // 1 - t^2.
  for (double x : {0.0, 0.3, -1.7, 5.0}) {
    const hycol_q30_t t = hycol_tanh_q30(static_cast<std::int32_t>(std::lround(x * (1 << 27))));
    const double tt = t * kQ30;
    EXPECT_NEAR(hycol_tanh_derivative_q30(t) * kQ30, 1 - tt * tt, 1e-9) << x;
  }
  EXPECT_EQ(hycol_tanh_derivative_q30(HYCOL_Q30_ONE), 0);
  EXPECT_EQ(hycol_tanh_derivative_q30(0), HYCOL_Q30_ONE);
}

TEST(FwFixedMath, IsqrtIsTheExactFloor) {
  auto check = [](std::uint64_t x) {
    const std::uint64_t r = hycol_isqrt_u64(x);
    ASSERT_LE(static_cast<u128>(r) * r, x) << x;
    ASSERT_GT(static_cast<u128>(r + 1) * (r + 1), x) << x;
  };
  for (std::uint64_t x = 0; x < 100000; ++x) check(x);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 1'000'000; ++i) {
    const std::uint64_t x = rng() >> (rng() % 64);
    check(x);
    const std::uint64_t k = rng() >> 32;  // squares and their neighbours
    check(k * k);
    if (k > 0) {
      check(k * k - 1);
    }
    if (k * k < UINT64_MAX) {
      check(k * k + 1);
    }
  }
  check(UINT64_MAX);
  EXPECT_EQ(hycol_isqrt_u64(UINT64_MAX), 0xFFFFFFFFu);
  EXPECT_EQ(hycol_isqrt_u64(0), 0u);
}

i128 round_div(i128 n, i128 d) {  // half away from zero
  const bool negative = (n < 0) != (d < 0);
  const i128 an = n < 0 ? -n : n, ad = d < 0 ? -d : d;
  const i128 q = (an + ad / 2) / ad;
  return negative ? -q : q;
}

TEST(FwFixedMath, DivisionRoundsAndSaturates) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1'000'000; ++i) {
    const auto n = static_cast<std::int64_t>(rng() >> (1 + rng() % 63)) * ((rng() & 1) ? 1 : -1);
    auto d = static_cast<std::int64_t>(rng() >> (1 + rng() % 63)) * ((rng() & 1) ? 1 : -1);
    if (d == 0) d = 3;
    ASSERT_EQ(static_cast<i128>(hycol_div_round_s64(n, d)), round_div(n, d)) << n << " / " << d;
  }
  EXPECT_EQ(hycol_div_round_s64(7, 2), 4);
  EXPECT_EQ(hycol_div_round_s64(-7, 2), -4);
  EXPECT_EQ(hycol_div_round_s64(INT64_MIN, -1), INT64_MAX);
  EXPECT_EQ(hycol_div_round_s64(INT64_MIN, 1), INT64_MIN);
  EXPECT_EQ(hycol_div_round_s64(5, 0), INT64_MAX);
  EXPECT_EQ(hycol_div_round_s64(-5, 0), INT64_MIN);
  EXPECT_EQ(hycol_div_round_s64(0, 0), 0);
}

hycol_i128 to_fw(i128 v) {
  hycol_i128 r;
  r.lo = static_cast<std::uint64_t>(v);
  r.hi = static_cast<std::uint64_t>(static_cast<u128>(v) >> 64);
  return r;
}
i128 from_fw(hycol_i128 v) {
  return static_cast<i128>((static_cast<u128>(v.hi) << 64) | v.lo);
}

// |x| < 2^63 with a log-uniform magnitude.
std::int64_t random_s64(std::mt19937_64& rng) {
  const auto magnitude = static_cast<std::int64_t>(rng() >> (1 + rng() % 63));
  return (rng() & 1) ? magnitude : -magnitude;
}

TEST(FwFixedMath, Int128MatchesTheCompiler) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 1'000'000; ++i) {
    const std::int64_t a = random_s64(rng), b = random_s64(rng), c = random_s64(rng), d = random_s64(rng);
    const i128 p = static_cast<i128>(a) * b, q = static_cast<i128>(c) * d;
    ASSERT_EQ(from_fw(hycol_i128_mul_s64(a, b)), p);
    ASSERT_EQ(from_fw(hycol_i128_from_s64(a)), static_cast<i128>(a));
    ASSERT_EQ(from_fw(hycol_i128_add(to_fw(p), to_fw(q))), p + q);
    ASSERT_EQ(from_fw(hycol_i128_sub(to_fw(p), to_fw(q))), p - q);
    ASSERT_EQ(hycol_i128_compare(to_fw(p), to_fw(q)), p < q ? -1 : (p > q ? 1 : 0));
    ASSERT_EQ(hycol_i128_sign(to_fw(p)), p < 0 ? -1 : (p > 0 ? 1 : 0));
    const auto shift = static_cast<std::uint32_t>(rng() % 130);
    i128 expected;
    if (shift >= 127) {
      expected = 0;
    } else if (shift == 0) {
      expected = p;
    } else {
      const i128 m = p < 0 ? -p : p;
      const i128 r = (m >> shift) + ((m >> (shift - 1)) & 1);
      expected = p < 0 ? -r : r;
    }
    // floor(p / 2^shift): GCC's >> of a signed __int128 is arithmetic.
    ASSERT_EQ(from_fw(hycol_i128_shift_right(to_fw(p), shift)), shift > 127 ? (p < 0 ? -1 : 0) : (p >> shift))
        << a << " " << b << " >> " << shift;
    if (expected > INT64_MAX) expected = INT64_MAX;
    if (expected < INT64_MIN) expected = INT64_MIN;
    ASSERT_EQ(static_cast<i128>(hycol_i128_shift_round_sat_s64(hycol_i128_mul_s64(a, b), shift)), expected)
        << a << " " << b << " >> " << shift;
  }
  for (std::uint32_t bits = 0; bits <= 64; ++bits) {
    const std::uint64_t low = bits == 0 ? 0 : (static_cast<std::uint64_t>(1) << (bits - 1));
    const std::uint64_t high = bits == 0 ? 0 : (bits == 64 ? UINT64_MAX : (static_cast<std::uint64_t>(1) << bits) - 1);
    EXPECT_EQ(hycol_bit_length_u64(low), bits);
    EXPECT_EQ(hycol_bit_length_u64(high), bits);
  }
  const hycol_i128 most = hycol_i128_mul_s64(INT64_MIN, INT64_MIN);  // 2^126
  EXPECT_EQ(from_fw(most), static_cast<i128>(1) << 126);
  EXPECT_EQ(hycol_i128_shift_round_sat_s64(most, 0), INT64_MAX);
  EXPECT_EQ(hycol_i128_shift_round_sat_s64(hycol_i128_mul_s64(INT64_MIN, INT64_MAX), 10), INT64_MIN);
}

TEST(FwFixedMath, RatiosAreClampedAndRoundedToNearest) {
  std::mt19937_64 rng(17);
  double worst = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const i128 den = static_cast<i128>(rng() >> (1 + rng() % 63)) * static_cast<i128>(rng() >> (2 + rng() % 62)) + 1;
    const i128 num = (rng() % 8 == 0) ? -static_cast<i128>(rng()) : static_cast<i128>(
        static_cast<long double>(den) * (static_cast<long double>(rng() >> 11) / 9007199254740992.0L) * 1.1L);
    const hycol_q30_t q = hycol_ratio01_q30(to_fw(num), to_fw(den));
    long double ref = static_cast<long double>(num) / static_cast<long double>(den);
    ref = ref < 0 ? 0 : (ref > 1 ? 1 : ref);
    worst = std::fmax(worst, static_cast<double>(std::fabs(q * static_cast<long double>(kQ30) - ref)));
  }
  RecordProperty("max_ratio01_error", hycol::test::sci(worst));
  std::printf("ratio01 (128-bit operands): max error %.3g (Q30 LSB %.3g)\n", worst, kQ30);
  EXPECT_LE(worst, 1.0 * kQ30);  // half an LSB of rounding plus the 2^-32 of the shifted operands
  EXPECT_EQ(hycol_ratio01_q30(to_fw(5), to_fw(0)), 0);
  EXPECT_EQ(hycol_ratio01_q30(to_fw(5), to_fw(-3)), 0);
  EXPECT_EQ(hycol_ratio01_q30(to_fw(0), to_fw(3)), 0);
  EXPECT_EQ(hycol_ratio01_q30(to_fw(3), to_fw(3)), HYCOL_Q30_ONE);
  EXPECT_EQ(hycol_ratio01_q30(to_fw(1), to_fw(2)), HYCOL_Q30_ONE / 2);

  worst = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const std::int64_t den = (random_s64(rng) & (INT64_MAX >> 1)) + 1;
    const auto num = static_cast<std::int64_t>(static_cast<long double>(den) *
                                               (static_cast<long double>(random_s64(rng)) / 9.3e18L));
    long double ref = static_cast<long double>(num) / static_cast<long double>(den);
    ref = ref < -1 ? -1 : (ref > 1 ? 1 : ref);
    worst = std::fmax(worst, static_cast<double>(std::fabs(hycol_ratio_q30(num, den) * static_cast<long double>(kQ30) - ref)));
  }
  EXPECT_LE(worst, 1.0 * kQ30);
  EXPECT_EQ(hycol_ratio_q30(INT64_MIN, 1), -HYCOL_Q30_ONE);
  EXPECT_EQ(hycol_ratio_q30(INT64_MAX, INT64_MAX), HYCOL_Q30_ONE);
  EXPECT_EQ(hycol_ratio_q30(-1, 2), -HYCOL_Q30_ONE / 2);
  EXPECT_EQ(hycol_ratio_q30(1, 0), 0);
}

TEST(FwFixedMath, NormalizeAnyInt64Vector) {
  std::mt19937_64 rng(19);
  double worst_unit = 0, worst_norm = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    std::int64_t v[3];
    const int scale = static_cast<int>(rng() % 64);
    for (auto& x : v) x = random_s64(rng) >> (scale / 2) >> (scale - scale / 2);
    if (i % 10 == 0) v[rng() % 3] = 0;
    hycol_q30_t unit[3];
    const std::uint64_t norm = hycol_vec3_normalize_q30(v, unit);
    const long double n = std::sqrt(static_cast<long double>(v[0]) * v[0] + static_cast<long double>(v[1]) * v[1] +
                                    static_cast<long double>(v[2]) * v[2]);
    if (n == 0) {
      EXPECT_EQ(norm, 0u);
      continue;
    }
    // Rounded to an integer: relative error beyond the half unit.
    worst_norm = std::fmax(worst_norm, static_cast<double>((std::fabs(norm - n) - 0.5L) / n));
    ASSERT_GE(norm, 1u);
    for (int k = 0; k < 3; ++k) {
      ASSERT_LE(std::abs(unit[k]), HYCOL_Q30_ONE);
      worst_unit = std::fmax(worst_unit, static_cast<double>(std::fabs(unit[k] * static_cast<long double>(kQ30) - v[k] / n)));
    }
    if (n < 1e4L) {
      ASSERT_LE(std::fabs(static_cast<long double>(norm) - n), 0.5L + 1e-9L);  // to nearest
    }
  }
  RecordProperty("max_unit_error", hycol::test::sci(worst_unit));
  RecordProperty("max_norm_relative_error", hycol::test::sci(worst_norm));
  std::printf("normalize: max unit error %.3g, norm relative error %.3g\n", worst_unit, worst_norm);
  EXPECT_LE(worst_unit, 3e-9);
  EXPECT_LE(worst_norm, 3e-9);
  const std::int64_t zero[3] = {0, 0, 0};
  hycol_q30_t unit[3] = {7, 7, 7};
  EXPECT_EQ(hycol_vec3_normalize_q30(zero, unit), 0u);
  EXPECT_EQ(unit[0] | unit[1] | unit[2], 0);
  const std::int64_t big[3] = {INT64_MIN, INT64_MIN, INT64_MIN};  // the largest |v|, 2^63 sqrt 3 < 2^64
  EXPECT_NEAR(static_cast<double>(hycol_vec3_normalize_q30(big, unit)), std::ldexp(std::sqrt(3.0), 63), 1e-9 * 1.6e19);
  EXPECT_NEAR(unit[0] * kQ30, -1 / std::sqrt(3.0), 3e-9);
  const std::int64_t axis[3] = {0, -3, 0};
  EXPECT_EQ(hycol_vec3_normalize_q30(axis, unit), 3u);
  EXPECT_EQ(unit[1], -HYCOL_Q30_ONE);
}

TEST(FwFixedMath, ShiftsRescalesAndSaturation) {
  EXPECT_EQ(hycol_shift_round_s64(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(hycol_shift_round_s64(-5, 1), -3);  // half away from zero
  EXPECT_EQ(hycol_shift_round_s64(-4, 1), -2);
  EXPECT_EQ(hycol_shift_round_s64(INT64_MIN, 63), -1);
  EXPECT_EQ(hycol_shift_round_s64(INT64_MIN, 64), 0);
  EXPECT_EQ(hycol_shift_round_s64(INT64_MAX, 1), static_cast<std::int64_t>(1) << 62);
  EXPECT_EQ(hycol_shift_left_sat_s64(3, 61), 3 * (static_cast<std::int64_t>(1) << 61));
  EXPECT_EQ(hycol_shift_left_sat_s64(3, 62), INT64_MAX);
  EXPECT_EQ(hycol_shift_left_sat_s64(-3, 62), INT64_MIN);
  EXPECT_EQ(hycol_shift_left_sat_s64(-1, 63), INT64_MIN);
  EXPECT_EQ(hycol_shift_left_sat_s64(-3, 4), -48);
  EXPECT_EQ(hycol_shift_left_sat_s64(0, 200), 0);
  EXPECT_EQ(hycol_rescale_s64(3, 20, 27), 3 << 7);
  EXPECT_EQ(hycol_rescale_s64(-(3 << 7) - 64, 27, 20), -4);
  EXPECT_EQ(hycol_rescale_sat_s32(INT64_MAX, 0, 0), INT32_MAX);
  EXPECT_EQ(hycol_sat_s32(INT64_MIN), INT32_MIN);
  EXPECT_EQ(hycol_add_sat_s32(INT32_MAX, 1), INT32_MAX);
  EXPECT_EQ(hycol_sub_sat_s32(INT32_MIN, 1), INT32_MIN);
  EXPECT_EQ(hycol_neg_sat_s32(INT32_MIN), INT32_MAX);
  EXPECT_EQ(hycol_add_sat_s64(INT64_MAX, 1), INT64_MAX);
  EXPECT_EQ(hycol_add_sat_s64(INT64_MIN, -1), INT64_MIN);
  EXPECT_EQ(hycol_sub_sat_s64(INT64_MIN, 1), INT64_MIN);
  EXPECT_EQ(hycol_sub_sat_s64(INT64_MAX, -1), INT64_MAX);
  EXPECT_EQ(hycol_sub_sat_s64(-5, 7), -12);
  EXPECT_EQ(hycol_mul_sat_s32(HYCOL_Q30_ONE, HYCOL_Q30_ONE, 30), HYCOL_Q30_ONE);
  EXPECT_EQ(hycol_mul_sat_s32(INT32_MIN, INT32_MIN, 0), INT32_MAX);
  EXPECT_EQ(hycol_mul_sat_s32(-3, 1, 1), -2);
  // Random shifts against __int128.
  std::mt19937_64 rng(23);
  for (int i = 0; i < 200'000; ++i) {
    const std::int64_t x = random_s64(rng);
    const auto s = static_cast<std::uint32_t>(rng() % 66);
    const i128 m = x < 0 ? -static_cast<i128>(x) : x;
    const i128 r = s == 0 ? m : (s >= 64 ? 0 : (m >> s) + ((m >> (s - 1)) & 1));
    ASSERT_EQ(static_cast<i128>(hycol_shift_round_s64(x, s)), x < 0 ? -r : r) << x << " >> " << s;
  }
}

}  // namespace
