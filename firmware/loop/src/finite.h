/* Private to the loop library: one finiteness test for gateway.c,
 * gateway_config.c and host_link.c. On the exponent bits (all ones: an
 * infinity or NaN): one move to a core register and an integer compare,
 * where float comparisons cost a compare, a flags transfer and a branch
 * each on a Cortex-M4F, and this runs on every value of every tick. The
 * copy is the defined way to read a float's bits; compilers make it a move. */
#ifndef HYCOL_LOOP_FINITE_H
#define HYCOL_LOOP_FINITE_H

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

static inline bool is_finite(float x) {
  uint32_t bits;
  memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7F800000u) != 0x7F800000u;
}

#endif /* HYCOL_LOOP_FINITE_H */
