/* Fixed-point arithmetic of the fixed-point model path (Cortex-M3: no FPU,
 * no libm). CMSIS-DSP conventions: a value in format Qn is the integer
 * x / 2^n; products are formed in int64 and brought back with an explicit
 * rounding shift; anything that can leave its range saturates instead of
 * wrapping.
 *
 * Rounding: every right shift here rounds half away from zero (so odd
 * functions stay odd), and no negative value is ever shifted: magnitudes are
 * shifted as uint64 and the sign put back, left shifts are multiplications
 * whose overflow is ruled out first. No floating point, no division by zero
 * (every divisor is tested), every loop bounded by a constant.
 *
 * Elementary functions, with their maximum absolute errors (asserted by
 * tests/host/test_fw_fixed_math.cpp against double libm on dense sweeps of
 * the whole int32 input range, the extremes and 2 M random inputs):
 *   hycol_sincos_q30  any Q27 angle (every int32): sine and cosine in Q30,
 *                     |error| <= 1e-9, measured 7.2e-10: a quarter-wave table
 *                     of 129 values, cubic Hermite interpolation (bound
 *                     (pi/256)^4 / 384 = 5.9e-11) plus the table's Q31 and
 *                     the result's Q30 rounding. The reduction modulo 2 pi is
 *                     exact to 2^-64 of a turn.
 *   hycol_tanh_q30    any Q27 input: tanh in Q30, |error| <= 1.5e-9,
 *                     measured 1.27e-9: a table of 769 values on [0, 12],
 *                     cubic Hermite (bound 2^-24 max|tanh''''| / 384 =
 *                     6.3e-10), +-1 beyond 12 (1 - tanh 12 = 7.6e-11).
 *   hycol_vec3_normalize_q30  unit vector within 3e-9 (measured 1.6e-9).
 *
 * Wide arithmetic: hycol_i128 (a two's-complement 128-bit integer in two
 * uint64 words) for the exact degree-4 products of the segment-segment
 * closest points.
 */
#ifndef HYCOL_FIXED_MATH_H
#define HYCOL_FIXED_MATH_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ formats */

typedef int32_t hycol_q31_t; /* x / 2^31, [-1, 1) */
typedef int32_t hycol_q30_t; /* x / 2^30, [-2, 2): rotations, unit vectors, sin, cos, tanh */
typedef int32_t hycol_q27_t; /* x / 2^27, [-16, 16): angles (rad), lengths (m), distances */

#define HYCOL_Q30_ONE INT32_C(1073741824) /* 2^30 */
#define HYCOL_Q27_ONE INT32_C(134217728)  /* 2^27 */

/* ------------------------------------------------- saturating integer ops */

static inline int32_t hycol_sat_s32(int64_t x) {
  return x > (int64_t)INT32_MAX ? INT32_MAX : (x < (int64_t)INT32_MIN ? INT32_MIN : (int32_t)x);
}

static inline int64_t hycol_clamp_s64(int64_t x, int64_t lo, int64_t hi) { return x < lo ? lo : (x > hi ? hi : x); }

static inline int32_t hycol_add_sat_s32(int32_t a, int32_t b) { return hycol_sat_s32((int64_t)a + b); }
static inline int32_t hycol_sub_sat_s32(int32_t a, int32_t b) { return hycol_sat_s32((int64_t)a - b); }
/* -INT32_MIN does not exist: it saturates to INT32_MAX. */
static inline int32_t hycol_neg_sat_s32(int32_t a) { return a == INT32_MIN ? INT32_MAX : -a; }

static inline int64_t hycol_add_sat_s64(int64_t a, int64_t b) {
  if (b > 0 && a > INT64_MAX - b) return INT64_MAX;
  if (b < 0 && a < INT64_MIN - b) return INT64_MIN;
  return a + b;
}

static inline int64_t hycol_sub_sat_s64(int64_t a, int64_t b) {
  if (b < 0 && a > INT64_MAX + b) return INT64_MAX;
  if (b > 0 && a < INT64_MIN + b) return INT64_MIN;
  return a - b;
}

/* |x| as uint64 (2^63 for INT64_MIN), without the overflow of -x. */
static inline uint64_t hycol_abs_u64(int64_t x) { return x < 0 ? 0u - (uint64_t)x : (uint64_t)x; }

/* x / 2^shift rounded half away from zero; shift >= 64 gives 0. */
static inline int64_t hycol_shift_round_s64(int64_t x, uint32_t shift) {
  if (shift == 0u) return x;
  if (shift >= 64u) return 0;
  const uint64_t magnitude = hycol_abs_u64(x);
  /* floor(m / 2^s) + the bit below: no m + 2^(s-1) that could overflow. */
  const uint64_t rounded = (magnitude >> shift) + ((magnitude >> (shift - 1u)) & 1u); /* <= 2^62 + 1 */
  return x < 0 ? -(int64_t)rounded : (int64_t)rounded;
}

/* x * 2^shift, saturated to int64. */
static inline int64_t hycol_shift_left_sat_s64(int64_t x, uint32_t shift) {
  if (x == 0) return 0;
  if (shift >= 63u) return x > 0 ? INT64_MAX : INT64_MIN;
  const int64_t limit = INT64_MAX >> shift; /* positive: a defined shift */
  if (x > limit) return INT64_MAX;
  if (x < -limit) return INT64_MIN;
  return x * ((int64_t)1 << shift);
}

/* x from Q(from_frac) to Q(to_frac): rounded when bits are dropped,
 * saturated when it grows. */
static inline int64_t hycol_rescale_s64(int64_t x, int32_t from_frac, int32_t to_frac) {
  return from_frac >= to_frac ? hycol_shift_round_s64(x, (uint32_t)(from_frac - to_frac))
                              : hycol_shift_left_sat_s64(x, (uint32_t)(to_frac - from_frac));
}

static inline int32_t hycol_rescale_sat_s32(int64_t x, int32_t from_frac, int32_t to_frac) {
  return hycol_sat_s32(hycol_rescale_s64(x, from_frac, to_frac));
}

/* (a b) / 2^shift rounded, saturated: the Q-format product (Qm x Qn with
 * shift n gives Qm). |a b| <= 2^62, no intermediate overflow. */
static inline int32_t hycol_mul_sat_s32(int32_t a, int32_t b, uint32_t shift) {
  return hycol_sat_s32(hycol_shift_round_s64((int64_t)a * b, shift));
}

/* ------------------------------------------------------------ division */

/* num / den rounded half away from zero, saturated to int64 (only
 * INT64_MIN / -1 overflows). den == 0 gives INT64_MAX, INT64_MIN or 0 by the
 * sign of num: never a trap. One 64-bit division. */
int64_t hycol_div_round_s64(int64_t num, int64_t den);

/* ------------------------------------------------------ 128-bit integers */

typedef struct {
  uint64_t hi, lo; /* value = hi 2^64 + lo, two's complement */
} hycol_i128;

hycol_i128 hycol_i128_from_s64(int64_t v);
hycol_i128 hycol_i128_mul_s64(int64_t a, int64_t b); /* exact */
hycol_i128 hycol_i128_add(hycol_i128 a, hycol_i128 b); /* modulo 2^128 (callers stay far below) */
hycol_i128 hycol_i128_sub(hycol_i128 a, hycol_i128 b);
int32_t hycol_i128_sign(hycol_i128 a);                     /* -1, 0, 1 */
int32_t hycol_i128_compare(hycol_i128 a, hycol_i128 b);    /* sign of a - b, for |a|, |b| < 2^126 */
/* floor(a / 2^shift) (an arithmetic shift, done on the unsigned words). */
hycol_i128 hycol_i128_shift_right(hycol_i128 a, uint32_t shift);
/* a / 2^shift rounded half away from zero, saturated to int64. */
int64_t hycol_i128_shift_round_sat_s64(hycol_i128 a, uint32_t shift);

/* clamp(num / den, 0, 1) in Q30; 0 when den <= 0. The quotient is rounded
 * to nearest after both are brought below 2^33 by one common shift (relative
 * error <= 2^-32 before the final rounding). One 64-bit division. */
hycol_q30_t hycol_ratio01_q30(hycol_i128 num, hycol_i128 den);

/* clamp(num / den, -1, 1) in Q30; 0 when den <= 0. One 64-bit division. */
hycol_q30_t hycol_ratio_q30(int64_t num, int64_t den);

/* ------------------------------------------------------ roots, vectors */

/* Number of significant bits of x: 0 for 0, 64 for 2^63 and above. */
uint32_t hycol_bit_length_u64(uint64_t x);

/* floor(sqrt(x)), exact, 32 iterations at most. */
uint32_t hycol_isqrt_u64(uint64_t x);

/* unit = v / |v| in Q30 (each component within ±2^30) and the return value
 * |v| in v's own units, rounded to nearest (saturated to UINT64_MAX). Any
 * int64 components. The zero vector gives 0 and a zero unit. Relative error
 * of both <= 3e-9 (v is first scaled exactly, or rounded at 2^-30 relative,
 * to a largest component in [2^29, 2^30]). One 64-bit division. */
uint64_t hycol_vec3_normalize_q30(const int64_t v[3], hycol_q30_t unit[3]);

/* ------------------------------------------------ elementary functions */

/* sin and cos of `angle` (Q27 rad, every int32 valid) in Q30. */
void hycol_sincos_q30(hycol_q27_t angle, hycol_q30_t* sine, hycol_q30_t* cosine);

/* tanh of x (Q27) in Q30, odd: tanh(-x) == -tanh(x) exactly. */
hycol_q30_t hycol_tanh_q30(hycol_q27_t x);

/* 1 - t^2 in Q30 for t in Q30 (tanh' from tanh), rounded, >= 0 for |t| <= 1. */
static inline hycol_q30_t hycol_tanh_derivative_q30(hycol_q30_t t) {
  const int64_t square = (int64_t)t * t; /* <= 2^62 */
  return hycol_sat_s32((int64_t)HYCOL_Q30_ONE - hycol_shift_round_s64(square, 30u));
}

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_FIXED_MATH_H */
