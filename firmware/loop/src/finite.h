/* Private to the loop library: one finiteness test for gateway.c,
 * gateway_config.c and host_link.c. NaN fails x == x; an infinity gives
 * x - x = NaN. */
#ifndef HYCOL_LOOP_FINITE_H
#define HYCOL_LOOP_FINITE_H

#include <stdbool.h>

static inline bool is_finite(float x) { return x == x && x - x == 0.0f; }

#endif /* HYCOL_LOOP_FINITE_H */
