/* Size probe: what one generated model + the firmware library cost in flash
 * and static RAM. Built twice per core: HYCOL_PROBE_BASE (the board alone)
 * and per model (the board + hycol_model_*_check + hycol_evaluate_* with a
 * static hycol_data_*); size_report.cmake prints the difference. Both run
 * under QEMU too (they exit 0), but the tests only size them. */
#include <stdint.h>

#include "qemu_mps2/board.h"

#if defined(HYCOL_PROBE_BASE)

int main(void) { return 0; }

#else

#include "hycol/model.h"
#include HYCOL_PROBE_MODEL_HEADER

#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)

/* Inputs the compiler cannot see through. */
volatile float probe_q_f32[HYCOL_MAX_JOINTS], probe_v_f32[HYCOL_MAX_JOINTS];
volatile int32_t probe_q_q[HYCOL_MAX_JOINTS], probe_v_q[HYCOL_MAX_JOINTS];

int main(void) {
  int32_t rc = 0;
#if HYCOL_PROBE_F32
  static hycol_data_f32 data_f32;
  const hycol_model_f32* mf = &CAT3(hycol_, HYCOL_PROBE_MODEL, _f32);
  float qf[HYCOL_MAX_JOINTS], vf[HYCOL_MAX_JOINTS];
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    qf[j] = probe_q_f32[j];
    vf[j] = probe_v_f32[j];
  }
  rc |= hycol_model_f32_check(mf);
  hycol_data_f32_init(&data_f32);
  rc |= hycol_evaluate_f32(mf, &data_f32, qf, vf);
  rc |= (int32_t)data_f32.active_count;
#endif
#if HYCOL_PROBE_Q
  static hycol_data_q data_q;
  const hycol_model_q* mq = &CAT3(hycol_, HYCOL_PROBE_MODEL, _q);
  int32_t qq[HYCOL_MAX_JOINTS], vq[HYCOL_MAX_JOINTS];
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    qq[j] = probe_q_q[j];
    vq[j] = probe_v_q[j];
  }
  rc |= hycol_model_q_check(mq);
  hycol_data_q_init(&data_q);
  rc |= hycol_evaluate_q(mq, &data_q, qq, vq);
  rc |= (int32_t)data_q.active_count;
#endif
  return rc < 0 ? 1 : 0;
}

#endif
