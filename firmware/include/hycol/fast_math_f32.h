/* Float elementary functions of the float model path.
 *
 * newlib's sinf/cosf/tanhf cost a few hundred instructions each on a
 * Cortex-M4F, and one Solo-12 evaluation needs 26 sines/cosines and 176
 * tanh: sine and cosine are the classic Cephes single-precision kernels with
 * a cheap range reduction, tanh a table of polynomial pieces.
 *
 * Error bounds (tests/host/test_fw_fast_math.cpp measures them against
 * double on dense sweeps and asserts them; measured 7.8e-8 and 5.9e-8, against
 * glibc's sinf 3.3e-8 and tanhf 1.0e-7):
 *   hycol_sincosf  |x| <= 128 rad: absolute error <= 1.5e-7 (Cody–Waite
 *                  reduction by pi/2 in three float parts, then minimax
 *                  polynomials on [-pi/4, pi/4]); beyond, reduced with libm.
 *   hycol_tanhf    any finite x: absolute error <= 1.5e-7; 36 degree-5
 *                  pieces on [0, 9) (864 B of flash), ±1 beyond |x| = 9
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

/* tanh on [k/4, (k+1)/4], k = 0..35, as c0 + t (c1 + ... + t c5) in
 * t = 4|x| - k: the degree-5 polynomial through tanh at the six
 * Chebyshev–Lobatto points of the interval (both ends among them: the pieces
 * meet, and tanh 0 = 0 exactly). Interpolation error < 1e-9; what remains is
 * float rounding. Written by HYCOL_PRINT_TANH_TABLE=1
 * build/host/tests/host/hycol_tests --gtest_filter='FastMathF32.TanhTable*'
 * (long double arithmetic), which also checks these values. */
static const float hycol_tanh_pieces_f32[36][6] = {
    {0x0p+0f, 0x1.ffffe8p-3f, 0x1.91c5bp-19f, -0x1.563fc4p-8f, 0x1.af872cp-16f, 0x1.d794f4p-14f},
    {0x1.f597eap-3f, 0x1.e14974p-3f, -0x1.d75186p-7f, -0x1.08f3d2p-8f, 0x1.3c192ep-11f, 0x1.375a7ep-16f},
    {0x1.d9353ep-2f, 0x1.92a936p-3f, -0x1.741da8p-6f, -0x1.84e674p-10f, 0x1.5e9cf2p-11f, -0x1.bd1dep-15f},
    {0x1.45323ep-1f, 0x1.3173bap-3f, -0x1.8407a6p-6f, 0x1.58bc62p-11f, 0x1.905a26p-12f, -0x1.df9ec6p-15f},
    {0x1.85efacp-1f, 0x1.ae0dd8p-4f, -0x1.478d24p-6f, 0x1.aa524ep-10f, 0x1.85e2dep-14f, -0x1.06758ep-15f},
    {0x1.b2523cp-1f, 0x1.1f2522p-4f, -0x1.e73102p-7f, 0x1.bcdeacp-10f, -0x1.eefedcp-15f, -0x1.37c102p-17f},
    {0x1.cf6f98p-1f, 0x1.72165ep-5f, -0x1.4efefp-7f, 0x1.682df6p-10f, -0x1.a99b74p-14f, 0x1.6db008p-20f},
    {0x1.e1fbfap-1f, 0x1.d22ca6p-6f, -0x1.b6d97ap-8f, 0x1.01d15cp-10f, -0x1.84a936p-14f, 0x1.2d87d2p-18f},
    {0x1.ed9506p-1f, 0x1.2162cp-6f, -0x1.16f92p-8f, 0x1.58da7ep-11f, -0x1.238a28p-14f, 0x1.25ab9cp-18f},
    {0x1.f4bfd6p-1f, 0x1.641082p-7f, -0x1.5c3b7cp-9f, 0x1.bb7b68p-12f, -0x1.8e9822p-15f, 0x1.c00914p-19f},
    {0x1.f92582p-1f, 0x1.b3afd4p-8f, -0x1.add75ap-10f, 0x1.169982p-12f, -0x1.0337ap-15f, 0x1.33ffbep-19f},
    {0x1.fbd50ap-1f, 0x1.09a79cp-8f, -0x1.077b7ep-10f, 0x1.5932ccp-13f, -0x1.47b8a4p-16f, 0x1.9174aep-20f},
    {0x1.fd77d2p-1f, 0x1.434a44p-9f, -0x1.41ada2p-11f, 0x1.a8264p-14f, -0x1.978284p-17f, 0x1.fc00d4p-21f},
    {0x1.fe767ap-1f, 0x1.88ef56p-10f, -0x1.87bd08p-12f, 0x1.0343a4p-14f, -0x1.f5c12ap-18f, 0x1.3bf888p-21f},
    {0x1.ff112cp-1f, 0x1.dd37bep-11f, -0x1.dc53c2p-13f, 0x1.3bfc68p-15f, -0x1.33144ep-18f, 0x1.851f92p-22f},
    {0x1.ff6f18p-1f, 0x1.21a7a2p-11f, -0x1.215254p-13f, 0x1.806794p-16f, -0x1.7689c8p-19f, 0x1.dc586cp-23f},
    {0x1.ffa818p-1f, 0x1.5f859ep-12f, -0x1.5f452ep-14f, 0x1.d31cfp-17f, -0x1.c7d64ap-20f, 0x1.2282dp-23f},
    {0x1.ffcaacp-1f, 0x1.aa87bcp-13f, -0x1.aa5652p-15f, 0x1.1b9d9p-17f, -0x1.150816p-20f, 0x1.619504p-24f},
    {0x1.ffdfa8p-1f, 0x1.02bebep-13f, -0x1.02ab5ap-15f, 0x1.5842fep-18f, -0x1.507692p-21f, 0x1.adc82ep-25f},
    {0x1.ffec62p-1f, 0x1.39e774p-14f, -0x1.39d7bcp-16f, 0x1.a1c584p-19f, -0x1.987332p-22f, 0x1.04fe96p-25f},
    {0x1.fff41ap-1f, 0x1.7ccebp-15f, -0x1.7cc158p-17f, 0x1.fae6aap-20f, -0x1.efb202p-23f, 0x1.3cd636p-26f},
    {0x1.fff8c8p-1f, 0x1.cdf58ep-16f, -0x1.cde998p-18f, 0x1.337e9ep-20f, -0x1.2cbc4ep-23f, 0x1.8083d6p-27f},
    {0x1.fffbap-1f, 0x1.1832dp-16f, -0x1.182d1cp-18f, 0x1.750abap-21f, -0x1.6cdedp-24f, 0x1.d29138p-28f},
    {0x1.fffd58p-1f, 0x1.53e704p-17f, -0x1.53e13ep-19f, 0x1.c48bdap-22f, -0x1.baa77p-25f, 0x1.1b08b8p-28f},
    {0x1.fffe64p-1f, 0x1.9c5366p-18f, -0x1.9c4d3ap-20f, 0x1.127decp-22f, -0x1.0c7fdap-25f, 0x1.575f3ep-29f},
    {0x1.ffff06p-1f, 0x1.f42dcap-19f, -0x1.f426ecp-21f, 0x1.4cfb5cp-23f, -0x1.45b7d8p-26f, 0x1.a08e8p-30f},
    {0x1.ffff68p-1f, 0x1.2f5fecp-19f, -0x1.2f5bfcp-21f, 0x1.93eea2p-24f, -0x1.8b1ff4p-27f, 0x1.f953cep-31f},
    {0x1.ffffa4p-1f, 0x1.700344p-20f, -0x1.6ffeaap-22f, 0x1.e9ff78p-25f, -0x1.df512cp-28f, 0x1.3280dep-31f},
    {0x1.ffffc8p-1f, 0x1.be6c2cp-21f, -0x1.be66b4p-23f, 0x1.293336p-25f, -0x1.22b90ep-28f, 0x1.73cffcp-32f},
    {0x1.ffffdep-1f, 0x1.0ec4e6p-21f, -0x1.0ec1ap-23f, 0x1.6885d6p-26f, -0x1.60aa9ap-29f, 0x1.c308f6p-33f},
    {0x1.ffffecp-1f, 0x1.4875aep-22f, -0x1.4871cp-24f, 0x1.b55642p-27f, -0x1.abcea8p-30f, 0x1.119164p-33f},
    {0x1.fffff4p-1f, 0x1.8e711cp-23f, -0x1.8e6c5ep-25f, 0x1.09422ep-27f, -0x1.037a8cp-30f, 0x1.4bdb0cp-34f},
    {0x1.fffff8p-1f, 0x1.e3559ep-24f, -0x1.e34fe2p-26f, 0x1.41c66ap-28f, -0x1.3ac39p-31f, 0x1.928fe2p-35f},
    {0x1.fffffcp-1f, 0x1.25283ep-24f, -0x1.2524c4p-26f, 0x1.86554p-29f, -0x1.7dd404p-32f, 0x1.e8553cp-36f},
    {0x1.fffffep-1f, 0x1.639e2p-25f, -0x1.6399eap-27f, 0x1.d97f7ap-30f, -0x1.cf2e64p-33f, 0x1.28306cp-36f},
    {0x1.fffffep-1f, 0x1.af62d4p-26f, -0x1.af5dbap-28f, 0x1.1f30eap-30f, -0x1.18ef06p-33f, 0x1.674bbap-37f},
};

/* A table piece's index from a float in [0, 36) costs a conversion, and
 * ~20 instructions replace the ~44 of 1 - 2 / (e^2x + 1). */
static inline float hycol_tanhf(float x) {
  const float a = fabsf(x);
  if (!(a < 9.0f)) return a == a ? (x < 0.0f ? -1.0f : 1.0f) : x; /* 1 - tanh 9 = 3e-8; NaN propagates */
  const float u = a * 4.0f;
  const uint32_t k = (uint32_t)u;
  const float t = u - (float)k;
  const float* c = hycol_tanh_pieces_f32[k];
  const float y = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  return x < 0.0f ? -y : y;
}

#endif /* HYCOL_FAST_MATH_F32_H */
