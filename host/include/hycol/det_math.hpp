// Elementary functions with the same bits on every machine.
//
// glibc picks its libm variants (FMA, AVX2, ...) by CPU feature at run time,
// so std::sin, std::exp, std::tanh ... can differ in the last bit from one
// x86-64 machine to the next, and a dataset, a trained network and the
// generated tables with them. Everything on the path from the URDF to the
// generated tables (kinematics, sampling, labelling, training, offsets) calls
// these instead: plain IEEE-754 double additions, multiplications, divisions
// and square roots in a fixed order (no FMA contraction, no run-time
// dispatch), so the same binary gives the same bits on every CPU.
//
// Accuracy (tests/host/test_det_math.cpp, against the x87 long double
// functions): within 1 ulp measured on 4 million points per function, tested
// at 2 ulp; glibc's own tanh is 2 ulp there. sin and cos are deterministic for
// |x| < kDetTrigMaxArgument; beyond it they fall back to libm (no joint angle
// comes near it).
#pragma once

namespace hycol::det {

// sin and cos are reduced by a three-part π/2 (Cody-Waite) exact for
// |n| < 2^20 quadrants.
inline constexpr double kDetTrigMaxArgument = 1.0e6;

double sin(double x);
double cos(double x);
void sincos(double x, double* s, double* c);
double exp(double x);
double expm1(double x);  // exp(x) − 1, accurate near 0
double log(double x);
double tanh(double x);

}  // namespace hycol::det
