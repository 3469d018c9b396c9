/* Float elementary functions of the float model path, in one place so that
 * a board can trade libm for faster approximations with a stated error. */
#ifndef HYCOL_FAST_MATH_F32_H
#define HYCOL_FAST_MATH_F32_H

#include <math.h>

static inline void hycol_sincosf(float x, float* s, float* c) {
  *s = sinf(x);
  *c = cosf(x);
}

#endif /* HYCOL_FAST_MATH_F32_H */
