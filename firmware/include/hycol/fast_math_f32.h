/* Float elementary functions of the float model path.
 *
 * newlib's sinf/cosf/tanhf cost a few hundred instructions each on a
 * Cortex-M4F, and one Solo-12 evaluation needs 24 sines/cosines and 80
 * tanh: these are the classic Cephes single-precision kernels with a cheap
 * range reduction, for inputs within the model's range.
 *
 * Error bounds (tests/host/test_fw_fast_math.cpp measures them against
 * double on dense sweeps and asserts them; measured 7.8e-8 for both, against
 * glibc's sinf 3.3e-8 and tanhf 1.0e-7):
 *   hycol_sincosf  |x| <= 128 rad: absolute error <= 1.5e-7 (Cody–Waite
 *                  reduction by pi/2 in three float parts, then minimax
 *                  polynomials on [-pi/4, pi/4]); beyond, reduced with libm.
 *   hycol_tanhf    any finite x: absolute error <= 1.5e-7; odd polynomial
 *                  below |x| = 0.625, 1 - 2 / (e^2x + 1) above, ±1 beyond
 *                  |x| = 9 (1 - tanh 9 = 3e-8).
 * Not-a-number propagates (the callers check their inputs first). */
#ifndef HYCOL_FAST_MATH_F32_H
#define HYCOL_FAST_MATH_F32_H

#include <math.h>
#include <stdint.h>

static inline void hycol_sincosf(float x, float* s, float* c) {
  if (!(x >= -128.0f && x <= 128.0f)) {
    *s = sinf(x);
    *c = cosf(x);
    return;
  }
  /* x = k pi/2 + r, |r| <= pi/4 (plus rounding); k * kPio2Hi is exact. */
  const float k_float = x * 0.636619772f;
  const int32_t k = (int32_t)(k_float >= 0.0f ? k_float + 0.5f : k_float - 0.5f);
  const float kf = (float)k;
  const float r = ((x - kf * 1.5703125f) - kf * 4.83751296997e-4f) - kf * 7.54978995489e-8f;
  const float z = r * r;
  const float sin_r = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
  const float cos_r = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
                      0.5f * z + 1.0f;
  switch ((uint32_t)k & 3u) {
    case 0u: *s = sin_r; *c = cos_r; break;
    case 1u: *s = cos_r; *c = -sin_r; break;
    case 2u: *s = -sin_r; *c = -cos_r; break;
    default: *s = -cos_r; *c = sin_r; break;
  }
}

/* e^y for y in [0, 18.1]: y = n ln2 + r, |r| <= ln2 / 2, e^r by its degree-7
 * Taylor polynomial (relative error < 6e-9), 2^n by the exponent bits. */
static inline float hycol_exp_positive_f32(float y) {
  const int32_t n = (int32_t)(y * 1.44269504f + 0.5f);
  const float nf = (float)n;
  const float r = (y - nf * 0.693145751953125f) - nf * 1.428606765330187e-6f;
  const float p =
      ((((((1.98412698e-4f * r + 1.38888889e-3f) * r + 8.33333333e-3f) * r + 4.16666667e-2f) * r + 1.66666667e-1f) *
            r +
        0.5f) *
           r +
       1.0f) *
          r +
      1.0f;
  const uint32_t bits = (uint32_t)(n + 127) << 23;
  float scale;
  __builtin_memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

static inline float hycol_tanhf(float x) {
  const float a = fabsf(x);
  if (a < 0.625f) {
    const float z = x * x;
    return x + x * z *
                   ((((-5.70498872745e-3f * z + 2.06390887954e-2f) * z - 5.37397155531e-2f) * z + 1.33314422036e-1f) *
                        z -
                    3.33332819422e-1f);
  }
  float t;
  if (a > 9.0f) {
    t = 1.0f;
  } else {
    t = 1.0f - 2.0f / (hycol_exp_positive_f32(2.0f * a) + 1.0f);
  }
  if (!(a == a)) return x; /* NaN */
  return x < 0.0f ? -t : t;
}

#endif /* HYCOL_FAST_MATH_F32_H */
