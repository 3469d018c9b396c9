#include "hycol/det_math.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

// Every function is argument reduction + a truncated Taylor series evaluated
// by Horner's rule, with the series' coefficients 1/k! folded by the compiler
// (correctly rounded) and enough terms that truncation stays far below half
// an ulp on the reduced interval. Only +, −, ×, ÷ and exact operations
// (ldexp, frexp, nearbyint) are used, so every result is fixed by IEEE-754.
// This file must not be built with -ffast-math or FMA contraction
// (host/CMakeLists.txt sets -ffp-contract=off on it).

namespace hycol::det {
namespace {

// π/2 in three 33-bit parts and a tail: n·kPio2[0..2] are exact for |n| < 2^20.
constexpr double kPio2Hi = 0x1.921fb544p+0;
constexpr double kPio2Mid = 0x1.0b4611a6p-34;
constexpr double kPio2Lo = 0x1.3198a2ep-69;
constexpr double kPio2Tail = 0x1.b839a252049c1p-104;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// ln 2 as a 32-bit head (k·kLn2Hi exact for |k| < 2^21) and a tail.
constexpr double kLn2Hi = 0x1.62e42feep-1;
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
constexpr double kInvLn2 = 0x1.71547652b82fep+0;

constexpr double fact(int k) { return k <= 1 ? 1.0 : k * fact(k - 1); }

// c[0] + z·(c[1] + z·(c[2] + ...)), innermost first.
template <std::size_t N>
double horner(const double (&c)[N], double z) {
  double p = c[N - 1];
  for (std::size_t k = N - 1; k-- > 0;) p = c[k] + z * p;
  return p;
}

// sin r = r + r³·P(r²), P: the Taylor coefficients to r^17 (the next term is < 1e-19 for |r| <= π/4).
constexpr double kSin[] = {-1 / fact(3),  1 / fact(5),  -1 / fact(7),  1 / fact(9),
                           -1 / fact(11), 1 / fact(13), -1 / fact(15), 1 / fact(17)};
// cos r = 1 − r²/2 + r⁴·Q(r²), to r^18.
constexpr double kCos[] = {1 / fact(4),  -1 / fact(6),  1 / fact(8),  -1 / fact(10),
                           1 / fact(12), -1 / fact(14), 1 / fact(16), -1 / fact(18)};
// exp r − 1 − r = r²·E(r), to r^14 (the next term is < 1e-19 for |r| <= ln2/2).
constexpr double kExpm1[] = {1 / fact(2),  1 / fact(3),  1 / fact(4),  1 / fact(5),  1 / fact(6),
                             1 / fact(7),  1 / fact(8),  1 / fact(9),  1 / fact(10), 1 / fact(11),
                             1 / fact(12), 1 / fact(13), 1 / fact(14)};
// 2·atanh s = 2s + 2s·s²·A(s²), to s^21 (the next term is < 1e-18 relative for |s| <= 0.1716).
constexpr double kAtanh[] = {1.0 / 3,  1.0 / 5,  1.0 / 7,  1.0 / 9,  1.0 / 11,
                             1.0 / 13, 1.0 / 15, 1.0 / 17, 1.0 / 19, 1.0 / 21};

// sin(r + e) for |r| <= π/4 and a tiny correction e (|e| < ulp(r)).
double kernel_sin(double r, double e) {
  const double z = r * r;
  return r + (r * z * horner(kSin, z) + e * (1 - 0.5 * z));
}

// cos(r + e); the 1 − r²/2 head is summed with its rounding error carried
// (w + ((1 − w) − r²/2)).
double kernel_cos(double r, double e) {
  const double z = r * r;
  const double hz = 0.5 * z, w = 1 - hz;
  return w + (((1 - w) - hz) + (z * z * horner(kCos, z) - r * e));
}

// a + b = s + *err exactly (Knuth's TwoSum, any magnitudes).
double two_sum(double a, double b, double* err) {
  const double s = a + b, bb = s - a;
  *err = (a - (s - bb)) + (b - bb);
  return s;
}

// a·b = p + *err exactly (Dekker's product with Veltkamp's split; no FMA).
double two_product(double a, double b, double* err) {
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double p = a * b;
  const double ca = kSplit * a, a_hi = ca - (ca - a), a_lo = a - a_hi;
  const double cb = kSplit * b, b_hi = cb - (cb - b), b_lo = b - b_hi;
  *err = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo;
  return p;
}

// x = n·π/2 + (r + e), |r| <= π/4 (slightly more at rounding ties).
std::int64_t reduce(double x, double* r, double* e) {
  const double n = std::nearbyint(x * kTwoOverPi);
  const double t = x - n * kPio2Hi;  // exact: n·kPio2Hi is exact, and Sterbenz
  double lo = 0;
  const double hi = two_sum(t, -(n * kPio2Mid), &lo);  // n·kPio2Mid and n·kPio2Lo are exact
  double lo2 = 0;
  const double hi2 = two_sum(hi, -(n * kPio2Lo), &lo2);
  lo += lo2 - n * kPio2Tail;
  // Renormalise so that |lo| < ulp(hi).
  const double s = hi2 + lo;
  *e = lo - (s - hi2);
  *r = s;
  return static_cast<std::int64_t>(n);
}

// exp(r + c) − 1 for |r| <= ln2/2 and a tiny c.
double expm1_kernel(double r, double c) { return r + (r * r * horner(kExpm1, r) + c * (1 + r)); }

// x = k·ln2 + (r + c), |r| <= ln2/2 (slightly more at ties).
int reduce_ln2(double x, double* r, double* c) {
  const double k = std::nearbyint(x * kInvLn2);
  const double hi = x - k * kLn2Hi;  // exact
  const double lo = k * kLn2Lo;
  *r = hi - lo;
  *c = (hi - *r) - lo;
  return static_cast<int>(k);
}

}  // namespace

void sincos(double x, double* s, double* c) {
  if (!std::isfinite(x)) {
    *s = *c = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (std::abs(x) >= kDetTrigMaxArgument) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  if (std::abs(x) < 0x1p-27) {  // sin x = x and cos x = 1 to the last bit
    *s = x;
    *c = 1;
    return;
  }
  double r = 0, e = 0;
  const std::int64_t n = reduce(x, &r, &e);
  const double sr = kernel_sin(r, e), cr = kernel_cos(r, e);
  switch (n & 3) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
  }
}

double sin(double x) {
  double s = 0, c = 0;
  sincos(x, &s, &c);
  return s;
}

double cos(double x) {
  double s = 0, c = 0;
  sincos(x, &s, &c);
  return c;
}

double exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.1332191019412) return 0;
  if (std::abs(x) < 0x1p-54) return 1 + x;
  double r = 0, c = 0;
  const int k = reduce_ln2(x, &r, &c);
  // Two steps of scaling keep 2^k representable down to the subnormals.
  const double y = 1 + expm1_kernel(r, c);
  return k < -1000 ? std::ldexp(std::ldexp(y, k + 60), -60) : std::ldexp(y, k);
}

double expm1(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -40) return -1;  // exp(x) < 2^-57: −1 to the last bit
  if (std::abs(x) < 0x1p-54) return x;
  double r = 0, c = 0;
  const int k = reduce_ln2(x, &r, &c);
  const double m = expm1_kernel(r, c);
  if (k == 0) return m;
  // exp(x) − 1 = 2^k·m + (2^k − 1); 2^k − 1 is exact for |k| <= 53.
  if (k > 56) return std::ldexp(1 + m, k) - 1;
  return std::ldexp(m, k) + (std::ldexp(1.0, k) - 1);
}

double log(double x) {
  if (std::isnan(x) || x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m·2^e, m in [1/2, 1), exact (subnormals too)
  if (m < 0x1.6a09e667f3bcdp-1) {  // m < √½: move m into [√½, √2)
    m *= 2;
    --e;
  }
  // log m = 2·atanh(s), s = f / (2 + f). 2s = f − s·f in real arithmetic,
  // and f − s·f keeps f's exact head (s·f is the small part).
  const double f = m - 1;  // exact (Sterbenz)
  const double s = f / (2 + f), z = s * s;
  const double log_m = f + (-(s * f) + 2 * s * z * horner(kAtanh, z));
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (log_m + de * kLn2Lo);
}

double tanh(double x) {
  if (std::isnan(x)) return x;
  const double a = std::abs(x);
  if (a > 22) return std::copysign(1.0, x);  // 1 − tanh(22) < 2^-63
  if (a < 0x1p-28) return x;                  // tanh x = x − x³/3: x to the last bit
  // tanh a = t / (t + 2), t = expm1(2a); the quotient is corrected by its
  // exact residual t − q·(t + 2) so that only t's own error remains.
  const double t = expm1(2 * a);
  double d_lo = 0;
  const double d = two_sum(t, 2, &d_lo);
  const double q = t / d;
  double p_lo = 0;
  const double p = two_product(q, d, &p_lo);
  const double residual = ((t - p) - p_lo) - q * d_lo;
  return std::copysign(q + residual / d, x);
}

}  // namespace hycol::det
