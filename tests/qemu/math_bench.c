/* Elementary functions of the float path: the errors of libm (newlib on the
 * boards, glibc on the host) sinf/cosf/tanhf and of the library's inline
 * approximations (hycol/fast_math_f32.h: hycol_sincosf, hycol_tanhf)
 * against double precision, and (on the Cortex-M boards) their cost in
 * instructions per call next to other libm calls of the float path.
 *
 * Host: hycol-fw-mathbench (dense sweeps). QEMU: hycol-qemu-mathbench
 * (coarser sweeps + instruction counts). Exits 1 when an approximation is
 * beyond the bound stated in hycol/fast_math_f32.h:
 *   hycol_sincosf  |error| <= 1.5e-7 on [-pi, pi] and [-100, 100]
 *   hycol_tanhf    |error| <= 1.5e-7 on [-10, 10] */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "hycol/fast_math_f32.h"

#if defined(__arm__)
#include "qemu_mps2/board.h"
#define SWEEP_POINTS 20000u
#else
#define SWEEP_POINTS 4000000u
#endif

static int failed;

typedef struct {
  double max_abs, max_rel, at_abs, max_ulp;
} err;

static double ulp_of(double ref) {
  const float f = (float)ref;
  const float next = nextafterf(fabsf(f), INFINITY);
  return (double)next - (double)fabsf(f);
}

static void track(err* e, double x, double got, double ref) {
  const double a = fabs(got - ref);
  if (a > e->max_abs) {
    e->max_abs = a;
    e->at_abs = x;
  }
  if (fabs(ref) > 1e-30 && a / fabs(ref) > e->max_rel) e->max_rel = a / fabs(ref);
  const double u = a / ulp_of(ref);
  if (u > e->max_ulp) e->max_ulp = u;
}

static void report(const char* name, const char* range, const err* e, double bound) {
  printf("  %-18s %-12s max |err| %.3g (at %.6g, %.2f ulp max)%s", name, range, e->max_abs, e->at_abs, e->max_ulp,
         bound > 0.0 ? "" : "\n");
  if (bound > 0.0) {
    const int ok = e->max_abs <= bound;
    printf("  bound %.2g: %s\n", bound, ok ? "ok" : "EXCEEDED");
    if (!ok) failed = 1;
  }
}

static void sweep_sincos(double lo, double hi, const char* range, double bound) {
  err ls = {0, 0, 0, 0}, lc = {0, 0, 0, 0}, hs = {0, 0, 0, 0}, hc = {0, 0, 0, 0};
  for (uint32_t i = 0; i <= SWEEP_POINTS; ++i) {
    const float x = (float)(lo + (hi - lo) * (double)i / SWEEP_POINTS);
    float s, c;
    const double rs = sin((double)x), rc = cos((double)x);
    track(&ls, (double)x, (double)sinf(x), rs);
    track(&lc, (double)x, (double)cosf(x), rc);
    hycol_sincosf(x, &s, &c);
    track(&hs, (double)x, (double)s, rs);
    track(&hc, (double)x, (double)c, rc);
  }
  report("libm sinf", range, &ls, 0.0);
  report("libm cosf", range, &lc, 0.0);
  report("hycol_sincosf sin", range, &hs, bound);
  report("hycol_sincosf cos", range, &hc, bound);
}

static void sweep_tanh(double lo, double hi, const char* range, double bound) {
  err l = {0, 0, 0, 0}, h = {0, 0, 0, 0};
  for (uint32_t i = 0; i <= SWEEP_POINTS; ++i) {
    const float x = (float)(lo + (hi - lo) * (double)i / SWEEP_POINTS);
    const double r = tanh((double)x);
    track(&l, (double)x, (double)tanhf(x), r);
    track(&h, (double)x, (double)hycol_tanhf(x), r);
  }
  /* small arguments, where tanh x ~ x: relative error matters */
  for (uint32_t i = 1; i <= SWEEP_POINTS / 10u; ++i) {
    const float x = (float)(1e-3 * (double)i / (SWEEP_POINTS / 10u));
    const double r = tanh((double)x);
    track(&l, (double)x, (double)tanhf(x), r);
    track(&h, (double)x, (double)hycol_tanhf(x), r);
  }
  report("libm tanhf", range, &l, 0.0);
  report("hycol_tanhf", range, &h, bound);
}

#if defined(__arm__)
/* ------------------------------------------------- instruction counts */
#define CALLS 64u
static float xs[CALLS];
static volatile float sink;

#define COUNT(name, expr)                                                                        \
  do {                                                                                           \
    const uint64_t t0 = board_icount();                                                          \
    for (uint32_t i = 0; i < CALLS; ++i) {                                                        \
      const float x = xs[i];                                                                     \
      sink = (expr);                                                                             \
    }                                                                                            \
    const uint64_t t1 = board_icount();                                                          \
    const double per = (double)(t1 - t0) / CALLS - loop;                                         \
    if (loop == 0.0) loop = per; /* the first line measures the loop itself */                  \
    else                                                                                         \
      printf("  %-34s %7.1f instructions per call\n", name, per);                                \
  } while (0)

static float header_sin_plus_cos(float x) {
  float s, c;
  hycol_sincosf(x, &s, &c);
  return s + c;
}

static void counts(void) {
  double loop = 0.0;
  board_icount_init();
  for (uint32_t i = 0; i < CALLS; ++i) xs[i] = -3.1f + 6.2f * (float)i / (float)CALLS;
  printf("instructions per call on %s (x spread over [-3.1, 3.1], loop overhead subtracted):\n",
         board_cpu() == 3u ? "Cortex-M3" : (board_has_fpu() ? "Cortex-M4F" : "Cortex-M4"));
  COUNT("(loop)", x);
  COUNT("sinf (newlib)", sinf(x));
  COUNT("cosf (newlib)", cosf(x));
  COUNT("sinf + cosf (newlib)", sinf(x) + cosf(x));
  COUNT("hycol_sincosf (both, inline)", header_sin_plus_cos(x));
  COUNT("tanhf (newlib)", tanhf(x));
  COUNT("hycol_tanhf (inline)", hycol_tanhf(x));
  COUNT("expf (newlib)", expf(x));
  COUNT("sqrtf (newlib, -fmath-errno)", sqrtf(x + 3.2f));
  COUNT("fmaxf (newlib)", fmaxf(x, 0.5f));
  COUNT("x > m ? x : m", x > 0.5f ? x : 0.5f);
  COUNT("fabsf", fabsf(x));
  COUNT("division", 1.0f / x);
}
#endif

int main(void) {
#if defined(__arm__)
  counts();
#endif
  printf("errors against double precision (%u points per sweep):\n", (unsigned)SWEEP_POINTS);
  sweep_sincos(-3.14159265358979, 3.14159265358979, "[-pi, pi]", 1.5e-7);
  sweep_sincos(-100.0, 100.0, "[-100, 100]", 1.5e-7);
  sweep_tanh(-10.0, 10.0, "[-10, 10]", 1.5e-7);
  printf("%s\n", failed ? "FAIL" : "PASS");
  return failed;
}
