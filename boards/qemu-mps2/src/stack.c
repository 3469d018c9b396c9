/* Stack painting: fill the free stack with a pattern, run something, find
 * the deepest word that changed. */
#include "qemu_mps2/board.h"

#define PAINT 0xC5ACCE55u
#define MARGIN 64u /* bytes left unpainted below this function's own frame */

extern uint32_t __stack_limit__[], __stack_top__[];

static uint32_t* painted_top; /* first word above the painted area */
static uintptr_t reference_sp;

__attribute__((noinline)) void board_stack_paint_below(uintptr_t caller_sp) {
  reference_sp = caller_sp;
  painted_top = (uint32_t*)((board_sp() - MARGIN) & ~(uintptr_t)3u);
  for (volatile uint32_t* p = __stack_limit__; p < painted_top; ++p) *p = PAINT;
}

__attribute__((noinline)) uint32_t board_stack_used(void) {
  const uint32_t* p = __stack_limit__;
  while (p < painted_top && *p == PAINT) ++p;
  if (p == __stack_limit__) return 0xFFFFFFFFu; /* reached the limit: overflow (or never painted) */
  return (uint32_t)(reference_sp - (uintptr_t)p);
}

uint32_t board_stack_size(void) { return (uint32_t)((uintptr_t)__stack_top__ - (uintptr_t)__stack_limit__); }
