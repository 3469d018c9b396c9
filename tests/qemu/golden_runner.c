/* Golden-vector test of one generated model under QEMU (boards/qemu-mps2).
 *
 * Built per model and per core by tests/qemu/CMakeLists.txt with
 *   HYCOL_GOLDEN_MODEL=<name>            the model (hycol_<name>_f32 / _q, hycol_golden_<name>)
 *   HYCOL_GOLDEN_MODEL_HEADER="hycol_model_<name>.h"
 *   HYCOL_GOLDEN_F32=0|1, HYCOL_GOLDEN_Q=0|1  which paths to check
 *
 * For each path: checks the tables (hycol_model_*_check), evaluates every
 * golden vector and compares with the host's results
 *   float: distances within 1e-5 (m or rad), torques within 1e-4 relative
 *          + 5e-5 N.m absolute, active sets equal (the Cortex-M4F fuses
 *          multiply-adds, the x86 host does not: distances differ by up to
 *          ~1e-6 m, which the stiffness, ke 100 N/m, and a Jacobian of up to
 *          0.5 m turn into 5e-5 N.m);
 *   fixed: everything bit-exact;
 * then counts instructions (SysTick under -icount shift=0, see the board):
 *   typical   the drawn golden vectors as they are (mean and max);
 *   busiest   the vectors a seeded search found with the most active pairs
 *             among configurations the robot is kept in (golden_gen.c):
 *             the worst case that can occur, as far as the search sees;
 *   worst     an upper bound that cannot occur: a RAM copy of the model
 *             whose thresholds d0 exceed every
 *             distance (capsule pairs: WORST_CASE_D0_M, beyond the reach of
 *             any bounding sphere, since the golden distances of culled pairs
 *             are only lower bounds), so every pair takes the exact distance
 *             and the Jacobian + torque path;
 *   breakdown RAM copies with parts switched off (pair counts 0, or d0 below
 *             every distance: every capsule pair culled by the broad phase),
 *             means over the drawn vectors;
 * and paints the stack around one evaluation. Prints a SUMMARY line per path;
 * exits 1 (QEMU's status) on any mismatch or error. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "golden.h"
#include "hycol/model.h"
#include "qemu_mps2/board.h"
#include HYCOL_GOLDEN_MODEL_HEADER

#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)
#define STR_(x) #x
#define STR(x) STR_(x)
#define GOLDEN CAT3(hycol_golden_, HYCOL_GOLDEN_MODEL, )
#define MODEL_F32 CAT3(hycol_, HYCOL_GOLDEN_MODEL, _f32)
#define MODEL_Q CAT3(hycol_, HYCOL_GOLDEN_MODEL, _q)
#define MODEL_INFO CAT3(hycol_, HYCOL_GOLDEN_MODEL, _info)

extern const hycol_golden_set GOLDEN;

#define REPS 8u /* evaluations per timing: resolution 40 / REPS instructions */
#define DISTANCE_TOL 1e-5
#define TORQUE_REL_TOL 1e-4
#define TORQUE_ABS_TOL 5e-5
#define MAX_REPORTS 10u
/* m: beyond every capsule distance of a robot (the fixed path's coordinates
 * end at 16 m); every pair must then be active, which the runner checks. */
#define WORST_CASE_D0_M 15.0

static uint32_t failures, reports;

#define FAIL(...)                  \
  do {                             \
    ++failures;                    \
    if (reports++ < MAX_REPORTS) { \
      printf("FAIL: ");            \
      printf(__VA_ARGS__);         \
      printf("\n");                \
    }                              \
  } while (0)

/* The painted stack reached its limit (board_stack_used() is then
 * 0xFFFFFFFF) or more than the board has: an overflow, a failure. */
static void check_stack(uint32_t typical, uint32_t worst) {
  if (typical > board_stack_size() || worst > board_stack_size())
    FAIL("stack overflow: %lu / %lu B used of %lu", (unsigned long)typical, (unsigned long)worst,
         (unsigned long)board_stack_size());
}

typedef struct {
  uint64_t sum;
  uint32_t n, min, max;
} stats;

__attribute__((unused)) static void stat_add(stats* s, uint32_t x) {
  if (s->n == 0u || x < s->min) s->min = x;
  if (x > s->max) s->max = x;
  s->sum += x;
  s->n += 1u;
}
__attribute__((unused)) static uint32_t stat_mean(const stats* s) { return s->n == 0u ? 0u : (uint32_t)((s->sum + s->n / 2u) / s->n); }

__attribute__((unused)) static int mask_has(const uint32_t* mask, uint32_t pair) { return (mask[pair / 32u] >> (pair % 32u)) & 1u; }

__attribute__((unused)) static void mask_of(const uint8_t* active, uint32_t n, uint32_t* mask) {
  for (uint32_t w = 0; w < HYCOL_GOLDEN_MASK_WORDS; ++w) mask[w] = 0u;
  for (uint32_t i = 0; i < n; ++i) mask[active[i] / 32u] |= 1u << (active[i] % 32u);
}

/* Cost of the timing loop itself (calls of a function that returns at once),
 * subtracted from every measurement. */
static uint64_t loop_overhead;
__attribute__((noinline)) static int32_t noop(const void* m, void* d, const void* q, const void* v) {
  __asm__ volatile("" ::"r"(m), "r"(d), "r"(q), "r"(v) : "memory");
  return 0;
}
static void calibrate(void) {
  int32_t rc = 0;
  const uint64_t t0 = board_icount();
  for (uint32_t r = 0; r < REPS; ++r) rc |= noop(0, 0, 0, 0);
  const uint64_t t1 = board_icount();
  loop_overhead = t1 - t0 + (uint64_t)rc;
}
__attribute__((unused)) static uint32_t per_call(uint64_t t0, uint64_t t1) {
  const uint64_t dt = t1 - t0;
  const uint64_t net = dt > loop_overhead ? dt - loop_overhead : 0u;
  return (uint32_t)((net + REPS / 2u) / REPS);
}

static const char* core_name(void) {
  switch (board_cpu()) {
    case 3u:
      return "Cortex-M3";
    case 4u:
      return board_has_fpu() ? "Cortex-M4F" : "Cortex-M4";
    default:
      return "unknown core";
  }
}

/* ============================================================== float */
#if HYCOL_GOLDEN_F32

static hycol_data_f32 data_f32;
static hycol_model_f32 variant_f32; /* RAM copies: worst case, breakdown (not CRC-checked) */

static uint32_t time_f32(const hycol_model_f32* m, uint32_t i, int32_t* rc) {
  const hycol_golden_set* g = &GOLDEN;
  const float* q = &g->q_f32[i * g->joint_count];
  const float* v = &g->v_f32[i * g->joint_count];
  hycol_data_f32_init(&data_f32);
  int32_t r = HYCOL_OK;
  const uint64_t t0 = board_icount();
  for (uint32_t k = 0; k < REPS; ++k) r |= hycol_evaluate_f32(m, &data_f32, q, v);
  const uint64_t t1 = board_icount();
  *rc = r;
  return per_call(t0, t1);
}

static uint32_t stack_f32(const hycol_model_f32* m, uint32_t i) {
  const hycol_golden_set* g = &GOLDEN;
  hycol_data_f32_init(&data_f32);
  board_stack_paint();
  (void)hycol_evaluate_f32(m, &data_f32, &g->q_f32[i * g->joint_count], &g->v_f32[i * g->joint_count]);
  return board_stack_used();
}

/* Means over the vectors of hycol_evaluate_f32 on a variant; every pair
 * active when want_all, none when want_none. */
static stats time_variant_f32(const char* what, int want_all, int want_none) {
  const hycol_golden_set* g = &GOLDEN;
  stats s = {0u, 0u, 0u, 0u};
  const uint32_t pairs = (uint32_t)variant_f32.capsule_pair_count + variant_f32.joint_space_pair_count;
  for (uint32_t i = 0; i < g->busiest_first; ++i) {
    int32_t rc;
    stat_add(&s, time_f32(&variant_f32, i, &rc));
    if (rc != HYCOL_OK) FAIL("f32 %s: vector %u: hycol_evaluate_f32 returned %d", what, (unsigned)i, (int)rc);
    if (want_all && data_f32.active_count != pairs)
      FAIL("f32 %s: vector %u: %u of %u pairs active", what, (unsigned)i, (unsigned)data_f32.active_count,
           (unsigned)pairs);
    if (want_none && data_f32.active_count != 0u)
      FAIL("f32 %s: vector %u: %u pairs active", what, (unsigned)i, (unsigned)data_f32.active_count);
  }
  return s;
}

static void run_f32(void) {
  const hycol_golden_set* g = &GOLDEN;
  const hycol_model_f32* m = &MODEL_F32;
  const uint32_t failures_before = failures;
  const uint32_t J = g->joint_count, P = g->pair_count;
  printf("-- %s, float path (hycol_evaluate_f32), %u vectors, %u joints, %u pairs (%u capsule, %u joint-space)\n",
         g->model, (unsigned)g->count, (unsigned)J, (unsigned)P, (unsigned)m->capsule_pair_count,
         (unsigned)m->joint_space_pair_count);
  if (m->info->crc32_f32 != g->crc32_f32)
    FAIL("f32: golden vectors made for tables with CRC 0x%08lx, these have 0x%08lx (regenerate them)",
         (unsigned long)g->crc32_f32, (unsigned long)m->info->crc32_f32);
  if (m->joint_count != J || (uint32_t)m->capsule_pair_count + m->joint_space_pair_count != P)
    FAIL("f32: golden vectors have %u joints %u pairs, the model %u and %u", (unsigned)J, (unsigned)P,
         (unsigned)m->joint_count, (unsigned)(m->capsule_pair_count + m->joint_space_pair_count));
  if (failures != failures_before) return;

  const uint64_t c0 = board_icount();
  const int32_t check = hycol_model_f32_check(m);
  const uint64_t c1 = board_icount();
  if (check != HYCOL_OK) {
    FAIL("f32: hycol_model_f32_check returned %d", (int)check);
    return;
  }

  /* ---- golden comparison and typical counts */
  stats typical = {0u, 0u, 0u, 0u}, busiest = {0u, 0u, 0u, 0u};
  uint32_t busiest_active_min = 0xFFu, busiest_active_max = 0u;
  double max_d = 0.0, max_t_abs = 0.0, max_t_rel = 0.0, max_t_excess = 0.0;
  uint32_t mismatch_d = 0u, mismatch_t = 0u, mismatch_a = 0u, active_total = 0u;
  float min_js = FLT_MAX, max_js = -FLT_MAX;
  for (uint32_t i = 0; i < g->count; ++i) {
    int32_t rc;
    stat_add(i < g->busiest_first ? &typical : &busiest, time_f32(m, i, &rc));
    if (rc != HYCOL_OK) {
      FAIL("f32: vector %u: hycol_evaluate_f32 returned %d", (unsigned)i, (int)rc);
      continue;
    }
    for (uint32_t p = 0; p < P; ++p) {
      const float got = data_f32.distance[p], want = g->distance_f32[i * P + p];
      const double err = fabs((double)got - (double)want);
      if (err > max_d) max_d = err;
      if (!(err <= DISTANCE_TOL)) {
        ++mismatch_d;
        FAIL("f32: vector %u pair %u: distance %.9g, host %.9g (|diff| %.3g > %.0e)", (unsigned)i, (unsigned)p,
             (double)got, (double)want, err, DISTANCE_TOL);
      }
      if (p >= m->capsule_pair_count) {
        min_js = fminf(min_js, want);
        max_js = fmaxf(max_js, want);
      }
    }
    for (uint32_t j = 0; j < J; ++j) {
      const float got = data_f32.tau[j], want = g->tau_f32[i * J + j];
      const double err = fabs((double)got - (double)want);
      const double allowed = TORQUE_REL_TOL * fabs((double)want) + TORQUE_ABS_TOL;
      if (err > max_t_abs) max_t_abs = err;
      if (want != 0.0f && err / fabs((double)want) > max_t_rel) max_t_rel = err / fabs((double)want);
      if (err / allowed > max_t_excess) max_t_excess = err / allowed;
      if (!(err <= allowed)) {
        ++mismatch_t;
        FAIL("f32: vector %u joint %u: torque %.9g, host %.9g (|diff| %.3g > %.3g)", (unsigned)i, (unsigned)j,
             (double)got, (double)want, err, allowed);
      }
    }
    uint32_t mask[HYCOL_GOLDEN_MASK_WORDS];
    mask_of(data_f32.active, data_f32.active_count, mask);
    active_total += data_f32.active_count;
    if (i >= g->busiest_first) {
      if (data_f32.active_count < busiest_active_min) busiest_active_min = data_f32.active_count;
      if (data_f32.active_count > busiest_active_max) busiest_active_max = data_f32.active_count;
    }
    if (data_f32.active_count != g->active_count_f32[i] ||
        memcmp(mask, &g->active_mask_f32[i * HYCOL_GOLDEN_MASK_WORDS], sizeof mask) != 0) {
      ++mismatch_a;
      for (uint32_t p = 0; p < P; ++p)
        if (mask_has(mask, p) != mask_has(&g->active_mask_f32[i * HYCOL_GOLDEN_MASK_WORDS], p))
          FAIL("f32: vector %u pair %u: active %d, host %d (distance %.9g)", (unsigned)i, (unsigned)p,
               mask_has(mask, p), !mask_has(mask, p), (double)data_f32.distance[p]);
    }
  }
  printf("   vs host float: max |d diff| %.3g (tol %.0e), max |tau diff| %.3g N.m, max rel %.3g "
         "(tol %.0e rel + %.0e; worst use of the tolerance %.3f), mismatches: %u distance, %u torque, "
         "%u active set; %u active pairs in all\n",
         max_d, DISTANCE_TOL, max_t_abs, max_t_rel, TORQUE_REL_TOL, TORQUE_ABS_TOL, max_t_excess,
         (unsigned)mismatch_d, (unsigned)mismatch_t, (unsigned)mismatch_a, (unsigned)active_total);

  /* ---- worst case: every pair active */
  variant_f32 = *m;
  variant_f32.capsule_gains.d0 = (float)WORST_CASE_D0_M;
  variant_f32.joint_space_gains.d0 = max_js + 0.01f;
  const stats worst = time_variant_f32("worst case", 1, 0);

  /* ---- breakdown: parts switched off */
  const float below = -1.0e30f; /* no pair active */
  variant_f32 = *m;
  variant_f32.capsule_count = 0u;
  variant_f32.capsule_pair_count = 0u;
  variant_f32.joint_space_pair_count = 0u;
  const stats fk = time_variant_f32("FK only", 0, 1);
  variant_f32.capsule_count = m->capsule_count;
  const stats place = time_variant_f32("FK + capsules", 0, 1);
  variant_f32.capsule_pair_count = m->capsule_pair_count;
  variant_f32.capsule_gains.d0 = below;
  variant_f32.joint_space_gains.d0 = below;
  const stats capsule = time_variant_f32("capsule distances", 0, 1);
  variant_f32.joint_space_pair_count = m->joint_space_pair_count;
  const stats all_distances = time_variant_f32("all distances", 0, 1);

  /* ---- stack: deepest over the vectors, typical and worst case */
  uint32_t stack_typical = 0u, stack_worst = 0u;
  for (uint32_t i = 0; i < g->count; ++i) {
    const uint32_t s = stack_f32(m, i);
    if (s > stack_typical) stack_typical = s;
  }
  variant_f32 = *m;
  variant_f32.capsule_gains.d0 = (float)WORST_CASE_D0_M;
  variant_f32.joint_space_gains.d0 = max_js + 0.01f;
  for (uint32_t i = 0; i < g->busiest_first; ++i) {
    const uint32_t s = stack_f32(&variant_f32, i);
    if (s > stack_worst) stack_worst = s;
  }

  if (busiest.n == 0u) busiest_active_min = 0u;
  printf("   instructions per hycol_evaluate_f32 (call excluded, resolution %u): typical (%lu drawn vectors) mean %lu "
         "max %lu (min %lu, %.2f active pairs on average over all vectors); busiest (%lu configurations a search "
         "found, %lu-%lu active pairs) mean %lu max %lu; every pair active (a bound, cannot occur: all %u pairs) "
         "mean %lu max %lu; "
         "hycol_model_f32_check %lu\n",
         (unsigned)(BOARD_INSTRUCTIONS_PER_TICK / REPS), (unsigned long)typical.n, (unsigned long)stat_mean(&typical),
         (unsigned long)typical.max, (unsigned long)typical.min, (double)active_total / (double)g->count,
         (unsigned long)busiest.n, (unsigned long)busiest_active_min, (unsigned long)busiest_active_max,
         (unsigned long)stat_mean(&busiest), (unsigned long)busiest.max, (unsigned)P, (unsigned long)stat_mean(&worst), (unsigned long)worst.max, (unsigned long)(c1 - c0));
  printf("   breakdown (means): FK %lu, capsule placement + bounding spheres %lu, broad phase of %u capsule pairs "
         "(all culled) %lu, %u joint-space distances %lu; at the model's d0 the exact distances of the pairs within "
         "reach + Jacobians and torque of the active ones %ld; every pair active: exact distances + Jacobians + "
         "torque of all pairs %lu\n",
         (unsigned long)stat_mean(&fk), (unsigned long)(stat_mean(&place) - stat_mean(&fk)),
         (unsigned)m->capsule_pair_count, (unsigned long)(stat_mean(&capsule) - stat_mean(&place)),
         (unsigned)m->joint_space_pair_count, (unsigned long)(stat_mean(&all_distances) - stat_mean(&capsule)),
         (long)stat_mean(&typical) - (long)stat_mean(&all_distances),
         (unsigned long)(stat_mean(&worst) - stat_mean(&all_distances)));
  check_stack(stack_typical, stack_worst);
  printf("   stack of one evaluation: %lu B typical, %lu B worst case (of %lu); sizeof(hycol_data_f32) %lu B\n",
         (unsigned long)stack_typical, (unsigned long)stack_worst, (unsigned long)board_stack_size(),
         (unsigned long)sizeof(hycol_data_f32));
  printf("SUMMARY %s f32 %s: %s max_d_err=%.3g max_tau_err=%.3g max_tau_rel=%.3g typical_mean=%lu typical_max=%lu "
         "busiest_mean=%lu busiest_max=%lu worst_mean=%lu worst_max=%lu stack=%lu data=%lu\n",
         g->model, core_name(), failures == failures_before ? "PASS" : "FAIL", max_d, max_t_abs, max_t_rel,
         (unsigned long)stat_mean(&typical), (unsigned long)typical.max, (unsigned long)stat_mean(&busiest),
         (unsigned long)busiest.max, (unsigned long)stat_mean(&worst), (unsigned long)worst.max,
         (unsigned long)stack_worst, (unsigned long)sizeof(hycol_data_f32));
}
#endif /* HYCOL_GOLDEN_F32 */

/* ============================================================== fixed */
#if HYCOL_GOLDEN_Q

static hycol_data_q data_q;
static hycol_model_q variant_q;

/* A threshold d0 in Q27 for a RAM copy of the gains (d0_frac set to 27:
 * the tables' own d0 format, e.g. Q30 with its range of +-2, may not hold
 * a value beyond every distance), saturated to int32. */
static void set_d0_q27(hycol_gains_q* g, int64_t v) {
  if (v > INT32_MAX) v = INT32_MAX;
  if (v < INT32_MIN) v = INT32_MIN;
  g->d0 = (int32_t)v;
  g->d0_frac = HYCOL_Q_DISTANCE_FRAC;
}

static uint32_t time_q(const hycol_model_q* m, uint32_t i, int32_t* rc) {
  const hycol_golden_set* g = &GOLDEN;
  const int32_t* q = &g->q_q[i * g->joint_count];
  const int32_t* v = &g->v_q[i * g->joint_count];
  hycol_data_q_init(&data_q);
  int32_t r = HYCOL_OK;
  const uint64_t t0 = board_icount();
  for (uint32_t k = 0; k < REPS; ++k) r |= hycol_evaluate_q(m, &data_q, q, v);
  const uint64_t t1 = board_icount();
  *rc = r;
  return per_call(t0, t1);
}

static uint32_t stack_q(const hycol_model_q* m, uint32_t i) {
  const hycol_golden_set* g = &GOLDEN;
  hycol_data_q_init(&data_q);
  board_stack_paint();
  (void)hycol_evaluate_q(m, &data_q, &g->q_q[i * g->joint_count], &g->v_q[i * g->joint_count]);
  return board_stack_used();
}

static stats time_variant_q(const char* what, int want_all, int want_none) {
  const hycol_golden_set* g = &GOLDEN;
  stats s = {0u, 0u, 0u, 0u};
  const uint32_t pairs = (uint32_t)variant_q.capsule_pair_count + variant_q.joint_space_pair_count;
  for (uint32_t i = 0; i < g->busiest_first; ++i) {
    int32_t rc;
    stat_add(&s, time_q(&variant_q, i, &rc));
    if (rc != HYCOL_OK) FAIL("q %s: vector %u: hycol_evaluate_q returned %d", what, (unsigned)i, (int)rc);
    if (want_all && data_q.active_count != pairs)
      FAIL("q %s: vector %u: %u of %u pairs active", what, (unsigned)i, (unsigned)data_q.active_count,
           (unsigned)pairs);
    if (want_none && data_q.active_count != 0u)
      FAIL("q %s: vector %u: %u pairs active", what, (unsigned)i, (unsigned)data_q.active_count);
  }
  return s;
}

static void run_q(void) {
  const hycol_golden_set* g = &GOLDEN;
  const hycol_model_q* m = &MODEL_Q;
  const uint32_t failures_before = failures;
  const uint32_t J = g->joint_count, P = g->pair_count;
  printf("-- %s, fixed-point path (hycol_evaluate_q), %u vectors, %u joints, %u pairs (%u capsule, %u joint-space)\n",
         g->model, (unsigned)g->count, (unsigned)J, (unsigned)P, (unsigned)m->capsule_pair_count,
         (unsigned)m->joint_space_pair_count);
  if (g->distance_q == 0) FAIL("q: the golden set has no fixed-point results (generator built without model_q.c)");
  if (m->info->crc32_q != g->crc32_q)
    FAIL("q: golden vectors made for tables with CRC 0x%08lx, these have 0x%08lx (regenerate them)",
         (unsigned long)g->crc32_q, (unsigned long)m->info->crc32_q);
  if (m->joint_count != J || (uint32_t)m->capsule_pair_count + m->joint_space_pair_count != P)
    FAIL("q: golden vectors have %u joints %u pairs, the model %u and %u", (unsigned)J, (unsigned)P,
         (unsigned)m->joint_count, (unsigned)(m->capsule_pair_count + m->joint_space_pair_count));
  if (failures != failures_before) return;

  const uint64_t c0 = board_icount();
  const int32_t check = hycol_model_q_check(m);
  const uint64_t c1 = board_icount();
  if (check != HYCOL_OK) {
    FAIL("q: hycol_model_q_check returned %d", (int)check);
    return;
  }

  stats typical = {0u, 0u, 0u, 0u}, busiest = {0u, 0u, 0u, 0u};
  uint32_t busiest_active_min = 0xFFu, busiest_active_max = 0u;
  uint32_t mismatch_d = 0u, mismatch_t = 0u, mismatch_a = 0u, active_total = 0u;
  int64_t min_js = INT64_MAX, max_js = INT64_MIN;
  for (uint32_t i = 0; i < g->count; ++i) {
    int32_t rc;
    stat_add(i < g->busiest_first ? &typical : &busiest, time_q(m, i, &rc));
    if (rc != HYCOL_OK) {
      FAIL("q: vector %u: hycol_evaluate_q returned %d", (unsigned)i, (int)rc);
      continue;
    }
    for (uint32_t p = 0; p < P; ++p) {
      const int32_t got = data_q.distance[p], want = g->distance_q[i * P + p];
      if (got != want) {
        ++mismatch_d;
        FAIL("q: vector %u pair %u: distance %ld, host %ld", (unsigned)i, (unsigned)p, (long)got, (long)want);
      }
      if (p >= m->capsule_pair_count) {
        if (want < min_js) min_js = want;
        if (want > max_js) max_js = want;
      }
    }
    for (uint32_t j = 0; j < J; ++j)
      if (data_q.tau[j] != g->tau_q[i * J + j]) {
        ++mismatch_t;
        FAIL("q: vector %u joint %u: torque %ld, host %ld", (unsigned)i, (unsigned)j, (long)data_q.tau[j],
             (long)g->tau_q[i * J + j]);
      }
    uint32_t mask[HYCOL_GOLDEN_MASK_WORDS];
    mask_of(data_q.active, data_q.active_count, mask);
    active_total += data_q.active_count;
    if (i >= g->busiest_first) {
      if (data_q.active_count < busiest_active_min) busiest_active_min = data_q.active_count;
      if (data_q.active_count > busiest_active_max) busiest_active_max = data_q.active_count;
    }
    if (data_q.active_count != g->active_count_q[i] ||
        memcmp(mask, &g->active_mask_q[i * HYCOL_GOLDEN_MASK_WORDS], sizeof mask) != 0) {
      ++mismatch_a;
      FAIL("q: vector %u: active set differs (%u pairs, host %u)", (unsigned)i, (unsigned)data_q.active_count,
           (unsigned)g->active_count_q[i]);
    }
  }
  printf("   vs host fixed point (bit-exact): mismatches: %u distance, %u torque, %u active set; "
         "%u active pairs in all\n",
         (unsigned)mismatch_d, (unsigned)mismatch_t, (unsigned)mismatch_a, (unsigned)active_total);
  if (m->joint_space_pair_count == 0u) min_js = max_js = 0;

  const int64_t margin = (int64_t)1 << (HYCOL_Q_DISTANCE_FRAC - 7); /* 1/128 m or rad */
  variant_q = *m;
  set_d0_q27(&variant_q.capsule_gains, (int64_t)(WORST_CASE_D0_M * (double)(1 << HYCOL_Q_DISTANCE_FRAC)));
  set_d0_q27(&variant_q.joint_space_gains, max_js + margin);
  const stats worst = time_variant_q("worst case", 1, 0);

  variant_q = *m;
  variant_q.capsule_count = 0u;
  variant_q.capsule_pair_count = 0u;
  variant_q.joint_space_pair_count = 0u;
  const stats fk = time_variant_q("FK only", 0, 1);
  variant_q.capsule_count = m->capsule_count;
  const stats place = time_variant_q("FK + capsules", 0, 1);
  variant_q.capsule_pair_count = m->capsule_pair_count;
  set_d0_q27(&variant_q.capsule_gains, INT32_MIN); /* below every bound: all culled */
  set_d0_q27(&variant_q.joint_space_gains, min_js - margin);
  const stats capsule = time_variant_q("capsule distances", 0, 1);
  variant_q.joint_space_pair_count = m->joint_space_pair_count;
  const stats all_distances = time_variant_q("all distances", 0, 1);

  uint32_t stack_typical = 0u, stack_worst = 0u;
  for (uint32_t i = 0; i < g->count; ++i) {
    const uint32_t s = stack_q(m, i);
    if (s > stack_typical) stack_typical = s;
  }
  variant_q = *m;
  set_d0_q27(&variant_q.capsule_gains, (int64_t)(WORST_CASE_D0_M * (double)(1 << HYCOL_Q_DISTANCE_FRAC)));
  set_d0_q27(&variant_q.joint_space_gains, max_js + margin);
  for (uint32_t i = 0; i < g->busiest_first; ++i) {
    const uint32_t s = stack_q(&variant_q, i);
    if (s > stack_worst) stack_worst = s;
  }

  check_stack(stack_typical, stack_worst);
  if (busiest.n == 0u) busiest_active_min = 0u;
  printf("   instructions per hycol_evaluate_q (call excluded, resolution %u): typical (%lu drawn vectors) mean %lu "
         "max %lu (min %lu, %.2f active pairs on average over all vectors); busiest (%lu configurations a search "
         "found, %lu-%lu active pairs) mean %lu max %lu; every pair active (a bound, cannot occur: all %u pairs) "
         "mean %lu max %lu; "
         "hycol_model_q_check %lu\n",
         (unsigned)(BOARD_INSTRUCTIONS_PER_TICK / REPS), (unsigned long)typical.n, (unsigned long)stat_mean(&typical),
         (unsigned long)typical.max, (unsigned long)typical.min, (double)active_total / (double)g->count,
         (unsigned long)busiest.n, (unsigned long)busiest_active_min, (unsigned long)busiest_active_max,
         (unsigned long)stat_mean(&busiest), (unsigned long)busiest.max, (unsigned)P, (unsigned long)stat_mean(&worst), (unsigned long)worst.max, (unsigned long)(c1 - c0));
  printf("   breakdown (means): FK %lu, capsule placement + bounding spheres %lu, broad phase of %u capsule pairs "
         "(all culled) %lu, %u joint-space distances %lu; at the model's d0 the exact distances of the pairs within "
         "reach + Jacobians and torque of the active ones %ld; every pair active: exact distances + Jacobians + "
         "torque of all pairs %lu\n",
         (unsigned long)stat_mean(&fk), (unsigned long)(stat_mean(&place) - stat_mean(&fk)),
         (unsigned)m->capsule_pair_count, (unsigned long)(stat_mean(&capsule) - stat_mean(&place)),
         (unsigned)m->joint_space_pair_count, (unsigned long)(stat_mean(&all_distances) - stat_mean(&capsule)),
         (long)stat_mean(&typical) - (long)stat_mean(&all_distances),
         (unsigned long)(stat_mean(&worst) - stat_mean(&all_distances)));
  printf("   stack of one evaluation: %lu B typical, %lu B worst case (of %lu); sizeof(hycol_data_q) %lu B\n",
         (unsigned long)stack_typical, (unsigned long)stack_worst, (unsigned long)board_stack_size(),
         (unsigned long)sizeof(hycol_data_q));
  printf("SUMMARY %s q %s: %s exact=%s typical_mean=%lu typical_max=%lu busiest_mean=%lu busiest_max=%lu "
         "worst_mean=%lu worst_max=%lu stack=%lu data=%lu\n",
         g->model, core_name(), failures == failures_before ? "PASS" : "FAIL",
         mismatch_d + mismatch_t + mismatch_a == 0u ? "yes" : "no", (unsigned long)stat_mean(&typical),
         (unsigned long)typical.max, (unsigned long)stat_mean(&busiest), (unsigned long)busiest.max,
         (unsigned long)stat_mean(&worst), (unsigned long)worst.max,
         (unsigned long)stack_worst, (unsigned long)sizeof(hycol_data_q));
}
#endif /* HYCOL_GOLDEN_Q */

int main(void) {
  board_icount_init();
  calibrate();
  printf("hycol golden-vector test: model %s (content hash %s) on %s under QEMU\n", STR(HYCOL_GOLDEN_MODEL),
         GOLDEN.content_hash, core_name());
#if HYCOL_GOLDEN_F32
  run_f32();
#endif
#if HYCOL_GOLDEN_Q
  run_q();
#endif
#if !HYCOL_GOLDEN_F32 && !HYCOL_GOLDEN_Q
  FAIL("built with neither HYCOL_GOLDEN_F32 nor HYCOL_GOLDEN_Q");
#endif
  if (failures > MAX_REPORTS) printf("(%lu more failures not shown)\n", (unsigned long)(failures - MAX_REPORTS));
  printf("%s: %lu failure(s)\n", failures == 0u ? "PASS" : "FAIL", (unsigned long)failures);
  return failures == 0u ? 0 : 1;
}
