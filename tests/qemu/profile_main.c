/* Profiling program for tests/qemu/profile.py: evaluates every golden
 * vector once as it is (phase "typical") and once with every pair active
 * (phase "worst", thresholds above every distance as in golden_runner.c),
 * each phase between calls of profile_mark(phase) and profile_mark(0), so
 * that the instruction trace of QEMU (-d in_asm,exec,nochain) can be cut
 * into phases and summed per function. Same build definitions as the
 * runner (HYCOL_GOLDEN_MODEL, HYCOL_GOLDEN_MODEL_HEADER, HYCOL_GOLDEN_F32,
 * HYCOL_GOLDEN_Q). */
#include <float.h>
#include <stdint.h>

#include "golden.h"
#include "hycol/model.h"
#include "qemu_mps2/board.h"
#include HYCOL_GOLDEN_MODEL_HEADER

#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)
#define GOLDEN CAT3(hycol_golden_, HYCOL_GOLDEN_MODEL, )
#define MODEL_F32 CAT3(hycol_, HYCOL_GOLDEN_MODEL, _f32)
#define MODEL_Q CAT3(hycol_, HYCOL_GOLDEN_MODEL, _q)

extern const hycol_golden_set GOLDEN;

volatile uint32_t profile_phase;
/* 1: f32 typical, 2: f32 worst, 3: q typical, 4: q worst, 0: end of phase */
__attribute__((noinline)) void profile_mark(uint32_t phase);
__attribute__((noinline)) void profile_mark(uint32_t phase) { profile_phase = phase; }

int main(void) {
  const hycol_golden_set* g = &GOLDEN;
  int32_t rc = 0;
#if HYCOL_GOLDEN_F32
  {
    static hycol_data_f32 d;
    static hycol_model_f32 worst;
    worst = MODEL_F32;
    float max_cap = -FLT_MAX, max_js = -FLT_MAX;
    for (uint32_t i = 0; i < g->count * g->pair_count; ++i) {
      const float x = g->distance_f32[i];
      if (i % g->pair_count < worst.capsule_pair_count) {
        if (x > max_cap) max_cap = x;
      } else if (x > max_js) {
        max_js = x;
      }
    }
    worst.capsule_gains.d0 = max_cap + 0.01f;
    worst.joint_space_gains.d0 = max_js + 0.01f;
    profile_mark(1u);
    for (uint32_t i = 0; i < g->count; ++i)
      rc |= hycol_evaluate_f32(&MODEL_F32, &d, &g->q_f32[i * g->joint_count], &g->v_f32[i * g->joint_count]);
    profile_mark(0u);
    profile_mark(2u);
    for (uint32_t i = 0; i < g->count; ++i)
      rc |= hycol_evaluate_f32(&worst, &d, &g->q_f32[i * g->joint_count], &g->v_f32[i * g->joint_count]);
    profile_mark(0u);
  }
#endif
#if HYCOL_GOLDEN_Q
  {
    static hycol_data_q d;
    static hycol_model_q worst;
    worst = MODEL_Q;
    int64_t max_cap = INT64_MIN, max_js = INT64_MIN;
    for (uint32_t i = 0; i < g->count * g->pair_count; ++i) {
      const int64_t x = g->distance_q[i];
      if (i % g->pair_count < worst.capsule_pair_count) {
        if (x > max_cap) max_cap = x;
      } else if (x > max_js) {
        max_js = x;
      }
    }
    const int64_t margin = (int64_t)1 << (HYCOL_Q_DISTANCE_FRAC - 7);
    const int64_t caps = max_cap + margin, js = max_js + margin;
    /* in Q27 (see golden_runner.c: the tables' d0 format may not reach) */
    worst.capsule_gains.d0 = caps > INT32_MAX ? INT32_MAX : (int32_t)caps;
    worst.joint_space_gains.d0 = js > INT32_MAX ? INT32_MAX : (int32_t)js;
    worst.capsule_gains.d0_frac = HYCOL_Q_DISTANCE_FRAC;
    worst.joint_space_gains.d0_frac = HYCOL_Q_DISTANCE_FRAC;
    profile_mark(3u);
    for (uint32_t i = 0; i < g->count; ++i)
      rc |= hycol_evaluate_q(&MODEL_Q, &d, &g->q_q[i * g->joint_count], &g->v_q[i * g->joint_count]);
    profile_mark(0u);
    profile_mark(4u);
    for (uint32_t i = 0; i < g->count; ++i)
      rc |= hycol_evaluate_q(&worst, &d, &g->q_q[i * g->joint_count], &g->v_q[i * g->joint_count]);
    profile_mark(0u);
  }
#endif
  return rc == HYCOL_OK ? 0 : 1;
}
