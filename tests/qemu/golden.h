/* Golden vectors of one generated model: joint positions and velocities and
 * the host firmware's results for them, written as C by hycol-fw-golden
 * (tests/qemu/golden_gen.c) and checked under QEMU by golden_runner.c.
 *
 * Arrays are row-major, one row per vector: q_* and v_* and tau_* have
 * joint_count columns, distance_* pair_count columns, active_mask_*
 * HYCOL_GOLDEN_MASK_WORDS words (bit i of word i / 32: pair i active). The
 * fixed-point arrays are null when the generator was built without the
 * fixed-point path. */
#ifndef HYCOL_TESTS_QEMU_GOLDEN_H
#define HYCOL_TESTS_QEMU_GOLDEN_H

#include <stdint.h>

#define HYCOL_GOLDEN_MASK_WORDS 3u /* >= HYCOL_MAX_PAIRS / 32 */

typedef struct {
  const char* model;        /* model name */
  const char* content_hash; /* of the tables the vectors were computed with */
  uint32_t crc32_f32, crc32_q;
  uint32_t seed;
  uint32_t count;       /* vectors */
  uint32_t busiest_first; /* vectors [0, busiest_first): drawn (typical); from there on: the busiest
                             configurations a seeded search found (the worst case that can occur) */
  uint32_t joint_count; /* columns of q, v, tau */
  uint32_t pair_count;  /* columns of distance */
  /* inputs: float, and the same values in Q27 rad / Q20 rad/s */
  const float* q_f32;
  const float* v_f32;
  const int32_t* q_q;
  const int32_t* v_q;
  /* float path on the host (hycol_evaluate_f32) */
  const float* distance_f32;
  const float* tau_f32;
  const uint8_t* active_count_f32;
  const uint32_t* active_mask_f32;
  /* fixed-point path on the host (hycol_evaluate_q), or null */
  const int32_t* distance_q;
  const int32_t* tau_q;
  const uint8_t* active_count_q;
  const uint32_t* active_mask_q;
} hycol_golden_set;

#endif /* HYCOL_TESTS_QEMU_GOLDEN_H */
