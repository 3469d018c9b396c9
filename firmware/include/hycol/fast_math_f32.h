/* Float elementary functions of the float model path.
 *
 * newlib's sinf/cosf/tanhf cost a few hundred instructions each on a
 * Cortex-M4F, and one Solo-12 evaluation needs 12 sines/cosines (one per
 * joint, shared by FK and the networks) and 176 tanh: sine and cosine are the classic Cephes single-precision kernels with
 * a cheap range reduction, tanh a table of polynomial pieces.
 *
 * Error bounds (tests/host/test_fw_fast_math.cpp measures them against
 * double on dense sweeps and asserts them; measured 7.8e-8 and 8.1e-8, against
 * glibc's sinf 3.3e-8 and tanhf 1.0e-7):
 *   hycol_sincosf  |x| <= 128 rad: absolute error <= 1.5e-7 (Cody–Waite
 *                  reduction by pi/2 in three float parts, then minimax
 *                  polynomials on [-pi/4, pi/4]); beyond, reduced with libm.
 *   hycol_tanhf    any finite x: absolute error <= 1.5e-7; 144 cubic
 *                  pieces on [0, 9) (2,304 B of flash), ±1 beyond |x| = 9
 *                  (1 - tanh 9 = 3e-8); odd by construction.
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

/* tanh on [k/16, (k+1)/16], k = 0..143, as c0 + t (c1 + t (c2 + t c3)) in
 * t = 16|x| - k: the cubic through tanh at the four Chebyshev–Lobatto points
 * of the interval (both ends among them: the pieces meet, and tanh 0 = 0
 * exactly). Interpolation error < 4e-8; the rest is float rounding. Written
 * by HYCOL_PRINT_TANH_TABLE=1 build/host/tests/host/test_firmware
 * --gtest_filter='FastMathF32.TanhTable*' (long double arithmetic), which also
 * checks these values. */
extern const float hycol_tanh_pieces_f32[144][4]; /* src/fast_math_f32.c: one copy for every user */

/* A piece's index from a float in [0, 144) costs a conversion, a row of four
 * floats one shifted add: ~22 instructions instead of the ~44 of
 * 1 - 2 / (e^2x + 1). */
static inline float hycol_tanhf(float x) {
  const float a = fabsf(x);
  if (!(a < 9.0f)) return a == a ? (x < 0.0f ? -1.0f : 1.0f) : x; /* 1 - tanh 9 = 3e-8; NaN propagates */
  const float u = a * 16.0f;
  const uint32_t k = (uint32_t)u;
  const float t = u - (float)k;
  const float* c = hycol_tanh_pieces_f32[k];
  const float y = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  return x < 0.0f ? -y : y;
}

#endif /* HYCOL_FAST_MATH_F32_H */
