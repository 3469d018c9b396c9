/* hycol-fw-golden: golden vectors for the Cortex-M tests, produced by the
 * host build of the firmware library (the same C sources the cross builds
 * compile).
 *
 *   hycol-fw-golden --out DIR [--count N] [--busiest K] [--search S]
 *                   [--seed SEED] [--list] [MODEL...]
 *
 * For every generated model linked in (all when no MODEL is named) it draws
 * N seeded configurations (q uniform in [-pi, pi], v uniform in [-10, 10]
 * rad/s), evaluates them with hycol_evaluate_f32 and (when the library has
 * it) hycol_evaluate_q on the same values in Q27 / Q20, and writes
 * DIR/golden_<name>.c (a hycol_golden_set, tests/qemu/golden.h) for
 * tests/qemu/golden_runner.c.
 *
 * The set: vector 0 is the zero configuration at rest; vectors 1 .. N/2-1
 * are plain draws; the second half is drawn until some pair is active (a
 * quarter with an active capsule pair that is not in contact, d0 > d > 0,
 * i.e. near collision; a quarter with an active joint-space pair when the
 * model has any). Every draw in which a float distance lies within
 * GOLDEN_THRESHOLD_MARGIN of its pair's threshold d0 is redrawn: there the
 * active set, and with it the torque, could differ between two correct libm
 * (newlib vs glibc).
 *
 * After those N come the K busiest configurations (default 100) a seeded
 * search finds (#9's worst case over configurations that can occur, not an
 * artificial "every pair active"): S uniform draws (default 1,000,000), of
 * those where the model puts every pair apart (every distance >= 0: the
 * robot inside the set the safety layer keeps it in; the model is
 * conservative, so the meshes are apart too) the K with the most active
 * pairs kept (ties: more capsule pairs the broad phase could not cull, i.e.
 * exact distances), then from each a local
 * search (GOLDEN_LOCAL_STEPS perturbations of one or two joints, kept when
 * no less busy) on the float path. Exit status 0 on success, 1 on any
 * error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "golden.h"
#include "golden_models.h" /* written by CMake: HYCOL_GOLDEN_MODELS(X), X(name, info, f32, q) */
#include "hycol/model.h"

#define GOLDEN_PI 3.14159265358979323846
#define GOLDEN_MAX_V 10.0
#define GOLDEN_THRESHOLD_MARGIN 1e-4 /* m or rad */
#define GOLDEN_MAX_TRIES 100000u
#define GOLDEN_MAX_COUNT 1024u /* plain + busiest vectors */
#define GOLDEN_DEFAULT_BUSIEST 100u
#define GOLDEN_DEFAULT_SEARCH 1000000u
#define GOLDEN_MAX_SEARCH 100000000u
#define GOLDEN_LOCAL_STEPS 10000u
#define GOLDEN_LOCAL_STEP_RAD 0.2

#define GOLDEN_Q_ARG(x) x

typedef struct {
  const char* name;
  const hycol_model_info* info;
  const hycol_model_f32* f32;
  const void* q; /* const hycol_model_q*, or null */
} model_entry;

#define GOLDEN_ENTRY(name, info, f32, q) {#name, info, f32, GOLDEN_Q_ARG(q)},
static const model_entry models[] = {HYCOL_GOLDEN_MODELS(GOLDEN_ENTRY)};
#define MODEL_COUNT (sizeof models / sizeof models[0])

/* ------------------------------------------------------------- random */

static uint64_t rng_state;
static uint64_t splitmix64(void) {
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
static double uniform(double lo, double hi) {
  return lo + (hi - lo) * ((double)(splitmix64() >> 11) * (1.0 / 9007199254740992.0));
}
static uint64_t fnv1a(const char* s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (; *s != '\0'; ++s) h = (h ^ (uint8_t)*s) * 0x100000001b3ull;
  return h;
}

/* ------------------------------------------------------------ one set */

typedef struct {
  uint32_t count, joints, pairs;
  uint32_t busiest_first; /* vectors [busiest_first, count) are the search's */
  float *q, *v, *distance, *tau;
  int32_t *qq, *vq, *distance_q, *tau_q;
  uint8_t *active_count, *active_count_q;
  uint32_t *mask, *mask_q;
} golden_data;

static int32_t to_fixed(double x, int frac) { return (int32_t)llround(x * ldexp(1.0, frac)); }

static void mask_of(const uint8_t* active, uint32_t n, uint32_t* mask) {
  for (uint32_t w = 0; w < HYCOL_GOLDEN_MASK_WORDS; ++w) mask[w] = 0u;
  for (uint32_t i = 0; i < n; ++i) mask[active[i] / 32u] |= 1u << (active[i] % 32u);
}

enum { WANT_ANY, WANT_ACTIVE, WANT_NEAR_CAPSULE, WANT_JOINT_SPACE };

/* Evaluates vector i (inputs already in g); returns 1 when it qualifies,
 * 0 when it must be redrawn, -1 on an error. */
static int evaluate(const model_entry* m, golden_data* g, uint32_t i, int want) {
  static hycol_data_f32 d;
  const hycol_model_f32* f = m->f32;
  const uint32_t J = g->joints, P = g->pairs;
  hycol_data_f32_init(&d);
  int32_t rc = hycol_evaluate_f32(f, &d, &g->q[i * J], &g->v[i * J]);
  if (rc != HYCOL_OK) {
    fprintf(stderr, "hycol-fw-golden: %s: hycol_evaluate_f32 returned %d on vector %u\n", m->name, (int)rc, i);
    return -1;
  }
  int near_capsule = 0, joint_space = 0;
  for (uint32_t p = 0; p < P; ++p) {
    const hycol_gains_f32* gains = p < f->capsule_pair_count ? &f->capsule_gains : &f->joint_space_gains;
    if (fabs((double)d.distance[p] - (double)gains->d0) < GOLDEN_THRESHOLD_MARGIN) return 0;
    if (d.distance[p] < gains->d0) {
      if (p < f->capsule_pair_count && d.distance[p] > 0.0f) near_capsule = 1;
      if (p >= f->capsule_pair_count) joint_space = 1;
    }
  }
  if (want == WANT_ACTIVE && d.active_count == 0u) return 0;
  if (want == WANT_NEAR_CAPSULE && !near_capsule) return 0;
  if (want == WANT_JOINT_SPACE && !joint_space) return 0;
  memcpy(&g->distance[i * P], d.distance, P * sizeof(float));
  memcpy(&g->tau[i * J], d.tau, J * sizeof(float));
  g->active_count[i] = d.active_count;
  mask_of(d.active, d.active_count, &g->mask[i * HYCOL_GOLDEN_MASK_WORDS]);
  if (m->q != 0) {
    static hycol_data_q dq;
    hycol_data_q_init(&dq);
    rc = hycol_evaluate_q((const hycol_model_q*)m->q, &dq, &g->qq[i * J], &g->vq[i * J]);
    if (rc != HYCOL_OK) {
      fprintf(stderr, "hycol-fw-golden: %s: hycol_evaluate_q returned %d on vector %u\n", m->name, (int)rc, i);
      return -1;
    }
    memcpy(&g->distance_q[i * P], dq.distance, P * sizeof(int32_t));
    memcpy(&g->tau_q[i * J], dq.tau, J * sizeof(int32_t));
    g->active_count_q[i] = dq.active_count;
    mask_of(dq.active, dq.active_count, &g->mask_q[i * HYCOL_GOLDEN_MASK_WORDS]);
  }
  return 1;
}

/* ------------------------------------------------------ busiest search */

/* How busy a configuration keeps the float path: active pairs first (each
 * takes the Jacobian and torque path), then capsule pairs the broad phase
 * cannot cull (each takes the exact segment distance). 0 when some pair is
 * in contact (distance < 0: not a configuration the robot is kept in) or
 * a distance lies within GOLDEN_THRESHOLD_MARGIN of its threshold (not a
 * usable golden vector, see above). */
static uint32_t busyness(const hycol_model_f32* f, const float* q) {
  static hycol_data_f32 d;
  static const float zero_v[HYCOL_MAX_JOINTS];
  hycol_data_f32_init(&d);
  if (hycol_evaluate_f32(f, &d, q, zero_v) != HYCOL_OK) return 0u;
  uint32_t exact = 0u;
  const uint32_t P = (uint32_t)f->capsule_pair_count + f->joint_space_pair_count;
  for (uint32_t p = 0; p < P; ++p) {
    const hycol_gains_f32* gains = p < f->capsule_pair_count ? &f->capsule_gains : &f->joint_space_gains;
    if (d.distance[p] < 0.0f || fabs((double)d.distance[p] - (double)gains->d0) < GOLDEN_THRESHOLD_MARGIN) return 0u;
    if (p < f->capsule_pair_count && d.culled[p] == 0u) ++exact;
  }
  return 1u + (uint32_t)d.active_count * 256u + exact;
}

typedef struct {
  uint32_t score;
  float q[HYCOL_MAX_JOINTS];
} candidate;

/* Keeps best[0..k) sorted by falling score (earlier draws first on ties). */
static void keep_if_busier(candidate* best, uint32_t k, uint32_t* kept, uint32_t score, const float* q, uint32_t J) {
  if (score == 0u || (*kept == k && score <= best[k - 1u].score)) return;
  uint32_t at = *kept < k ? (*kept)++ : k - 1u;
  while (at > 0u && best[at - 1u].score < score) {
    best[at] = best[at - 1u];
    --at;
  }
  best[at].score = score;
  memcpy(best[at].q, q, J * sizeof(float));
}

static float wrap_pi(double x) {
  while (x > GOLDEN_PI) x -= 2.0 * GOLDEN_PI;
  while (x < -GOLDEN_PI) x += 2.0 * GOLDEN_PI;
  return (float)x;
}

/* Fills vectors [first, first + k) of g; returns 0, or -1 on an error. */
static int find_busiest(const model_entry* m, golden_data* g, uint32_t first, uint32_t k, uint32_t draws) {
  const hycol_model_f32* f = m->f32;
  const uint32_t J = g->joints;
  candidate* best = calloc(k, sizeof(candidate));
  if (best == 0) {
    fprintf(stderr, "hycol-fw-golden: out of memory\n");
    return -1;
  }
  uint32_t kept = 0u;
  float q[HYCOL_MAX_JOINTS];
  for (uint32_t s = 0; s < draws; ++s) {
    for (uint32_t j = 0; j < J; ++j) q[j] = (float)uniform(-GOLDEN_PI, GOLDEN_PI);
    keep_if_busier(best, k, &kept, busyness(f, q), q, J);
  }
  uint32_t uniform_best = kept > 0u ? best[0].score : 0u, improved = 0u;
  for (uint32_t c = 0; c < kept; ++c) {
    const uint32_t before = best[c].score;
    for (uint32_t step = 0; step < GOLDEN_LOCAL_STEPS; ++step) {
      memcpy(q, best[c].q, J * sizeof(float));
      const uint32_t moved = 1u + (uint32_t)(splitmix64() % 2u);
      for (uint32_t n = 0; n < moved; ++n) {
        const uint32_t j = (uint32_t)(splitmix64() % J);
        q[j] = wrap_pi((double)q[j] + uniform(-GOLDEN_LOCAL_STEP_RAD, GOLDEN_LOCAL_STEP_RAD));
      }
      const uint32_t score = busyness(f, q);
      if (score != 0u && score >= best[c].score) {
        best[c].score = score;
        memcpy(best[c].q, q, J * sizeof(float));
      }
    }
    improved += best[c].score > before;
  }
  int status = kept == k ? 0 : -1;
  if (status != 0)
    fprintf(stderr, "hycol-fw-golden: %s: only %u of %u draws usable for the busiest vectors\n", m->name, kept, k);
  uint32_t min_active = 0xFFu, max_active = 0u, sum_active = 0u;
  for (uint32_t c = 0; status == 0 && c < k; ++c) {
    const uint32_t i = first + c;
    for (uint32_t j = 0; j < J; ++j) {
      const float v = (float)uniform(-GOLDEN_MAX_V, GOLDEN_MAX_V);
      g->q[i * J + j] = best[c].q[j];
      g->v[i * J + j] = v;
      g->qq[i * J + j] = to_fixed((double)best[c].q[j], HYCOL_Q_ANGLE_FRAC);
      g->vq[i * J + j] = to_fixed((double)v, HYCOL_Q_VELOCITY_FRAC);
    }
    const int ok = evaluate(m, g, i, WANT_ANY);
    if (ok != 1) {
      if (ok == 0) fprintf(stderr, "hycol-fw-golden: %s: busiest vector %u is within the margin of a threshold\n", m->name, c);
      status = -1;
      break;
    }
    const uint32_t a = g->active_count[i];
    sum_active += a;
    if (a < min_active) min_active = a;
    if (a > max_active) max_active = a;
  }
  if (status == 0)
    printf("%s: busiest %u of %u uniform draws (most active: %u pairs), then %u local steps each (%u improved): "
           "%u-%u active pairs, mean %.2f\n",
           m->name, k, draws, (uniform_best - 1u) / 256u, GOLDEN_LOCAL_STEPS, improved, min_active, max_active,
           (double)sum_active / k);
  free(best);
  return status;
}

/* --------------------------------------------------------------- output */

static void put_floats(FILE* out, const char* name, const float* x, uint32_t n) {
  fprintf(out, "static const float %s[%u] = {", name, n);
  for (uint32_t i = 0; i < n; ++i) fprintf(out, "%s%a%s", i % 6u == 0u ? "\n  " : " ", (double)x[i], "f,");
  fprintf(out, "\n};\n");
}
static void put_i32s(FILE* out, const char* name, const int32_t* x, uint32_t n) {
  fprintf(out, "static const int32_t %s[%u] = {", name, n);
  for (uint32_t i = 0; i < n; ++i) {
    /* INT32_MIN is not an int literal: write it as an expression. */
    if (x[i] == INT32_MIN)
      fprintf(out, "%s(-2147483647 - 1),", i % 8u == 0u ? "\n  " : " ");
    else
      fprintf(out, "%s%ld,", i % 8u == 0u ? "\n  " : " ", (long)x[i]);
  }
  fprintf(out, "\n};\n");
}
static void put_u8s(FILE* out, const char* name, const uint8_t* x, uint32_t n) {
  fprintf(out, "static const uint8_t %s[%u] = {", name, n);
  for (uint32_t i = 0; i < n; ++i) fprintf(out, "%s%uu,", i % 16u == 0u ? "\n  " : " ", (unsigned)x[i]);
  fprintf(out, "\n};\n");
}
static void put_u32s(FILE* out, const char* name, const uint32_t* x, uint32_t n) {
  fprintf(out, "static const uint32_t %s[%u] = {", name, n);
  for (uint32_t i = 0; i < n; ++i) fprintf(out, "%s0x%08lxu,", i % 6u == 0u ? "\n  " : " ", (unsigned long)x[i]);
  fprintf(out, "\n};\n");
}

static int write_set(const model_entry* m, const golden_data* g, uint32_t seed, const char* dir) {
  char path[4096];
  char tmp[4096 + 8];
  snprintf(path, sizeof path, "%s/golden_%s.c", dir, m->name);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE* out = fopen(tmp, "w");
  if (out == 0) {
    fprintf(stderr, "hycol-fw-golden: cannot write %s: %s\n", tmp, strerror(errno));
    return -1;
  }
  const int has_q = m->q != 0;
  const uint32_t J = g->joints, P = g->pairs, N = g->count;
  fprintf(out,
          "/* Golden vectors of model %s (content hash %s, CRC-32 f32 0x%08lx q 0x%08lx):\n"
          " * %u configurations (from %u on: the busiest found by a search), seed %u,\n"
          " * and the host firmware library's results.\n"
          " * Written by hycol-fw-golden (tests/qemu/golden_gen.c); do not edit. */\n"
          "#include \"golden.h\"\n\n",
          m->name, m->info->content_hash, (unsigned long)m->info->crc32_f32, (unsigned long)m->info->crc32_q, N,
          g->busiest_first, seed);
  put_floats(out, "q_f32", g->q, N * J);
  put_floats(out, "v_f32", g->v, N * J);
  put_i32s(out, "q_q", g->qq, N * J);
  put_i32s(out, "v_q", g->vq, N * J);
  put_floats(out, "distance_f32", g->distance, N * P);
  put_floats(out, "tau_f32", g->tau, N * J);
  put_u8s(out, "active_count_f32", g->active_count, N);
  put_u32s(out, "active_mask_f32", g->mask, N * HYCOL_GOLDEN_MASK_WORDS);
  if (has_q) {
    put_i32s(out, "distance_q", g->distance_q, N * P);
    put_i32s(out, "tau_q", g->tau_q, N * J);
    put_u8s(out, "active_count_q", g->active_count_q, N);
    put_u32s(out, "active_mask_q", g->mask_q, N * HYCOL_GOLDEN_MASK_WORDS);
  }
  fprintf(out,
          "\nconst hycol_golden_set hycol_golden_%s = {\n"
          "    \"%s\", \"%s\", 0x%08lxu, 0x%08lxu, %uu, %uu, %uu, %uu, %uu,\n"
          "    q_f32, v_f32, q_q, v_q,\n"
          "    distance_f32, tau_f32, active_count_f32, active_mask_f32,\n",
          m->name, m->name, m->info->content_hash, (unsigned long)m->info->crc32_f32, (unsigned long)m->info->crc32_q,
          seed, N, g->busiest_first, J, P);
  if (has_q)
    fprintf(out, "    distance_q, tau_q, active_count_q, active_mask_q};\n");
  else
    fprintf(out, "    0, 0, 0, 0};\n");
  const int failed = ferror(out) != 0;
  if (fclose(out) != 0 || failed || rename(tmp, path) != 0) {
    fprintf(stderr, "hycol-fw-golden: cannot write %s\n", path);
    remove(tmp);
    return -1;
  }
  return 0;
}

static int make_set(const model_entry* m, uint32_t plain, uint32_t busiest, uint32_t search, uint32_t seed,
                    const char* dir) {
  const uint32_t count = plain + busiest;
  const hycol_model_f32* f = m->f32;
  int32_t rc = hycol_model_f32_check(f);
  if (rc != HYCOL_OK) {
    fprintf(stderr, "hycol-fw-golden: %s: hycol_model_f32_check returned %d\n", m->name, (int)rc);
    return -1;
  }
  if (m->q != 0 && (rc = hycol_model_q_check((const hycol_model_q*)m->q)) != HYCOL_OK) {
    fprintf(stderr, "hycol-fw-golden: %s: hycol_model_q_check returned %d\n", m->name, (int)rc);
    return -1;
  }
  golden_data g;
  memset(&g, 0, sizeof g);
  g.count = count;
  g.busiest_first = plain;
  g.joints = f->joint_count;
  g.pairs = (uint32_t)f->capsule_pair_count + f->joint_space_pair_count;
  const uint32_t NJ = count * g.joints, NP = count * g.pairs, NM = count * HYCOL_GOLDEN_MASK_WORDS;
  g.q = calloc(NJ, sizeof(float));
  g.v = calloc(NJ, sizeof(float));
  g.tau = calloc(NJ, sizeof(float));
  g.distance = calloc(NP, sizeof(float));
  g.qq = calloc(NJ, sizeof(int32_t));
  g.vq = calloc(NJ, sizeof(int32_t));
  g.tau_q = calloc(NJ, sizeof(int32_t));
  g.distance_q = calloc(NP, sizeof(int32_t));
  g.active_count = calloc(count, 1u);
  g.active_count_q = calloc(count, 1u);
  g.mask = calloc(NM, sizeof(uint32_t));
  g.mask_q = calloc(NM, sizeof(uint32_t));
  int status = 0;
  if (!g.q || !g.v || !g.tau || !g.distance || !g.qq || !g.vq || !g.tau_q || !g.distance_q || !g.active_count ||
      !g.active_count_q || !g.mask || !g.mask_q) {
    fprintf(stderr, "hycol-fw-golden: out of memory\n");
    status = -1;
  }
  rng_state = (uint64_t)seed ^ fnv1a(m->name);
  uint32_t tries_total = 0u, fallbacks = 0u;
  for (uint32_t i = 0; status == 0 && i < plain; ++i) {
    int want = WANT_ANY;
    if (i >= plain / 2u) want = i < (3u * plain) / 4u ? WANT_NEAR_CAPSULE : WANT_JOINT_SPACE;
    if (want == WANT_JOINT_SPACE && f->joint_space_pair_count == 0u) want = WANT_ACTIVE;
    if (want == WANT_NEAR_CAPSULE && f->capsule_pair_count == 0u) want = WANT_ACTIVE;
    int ok = 0;
    for (uint32_t tries = 0; ok == 0 && tries < GOLDEN_MAX_TRIES; ++tries) {
      if (tries + 1u == GOLDEN_MAX_TRIES / 2u && want != WANT_ANY) {
        want = WANT_ACTIVE; /* not found: settle for any active pair */
        ++fallbacks;
      }
      for (uint32_t j = 0; j < g.joints; ++j) {
        const float q = i == 0u ? 0.0f : (float)uniform(-GOLDEN_PI, GOLDEN_PI);
        const float v = i == 0u ? 0.0f : (float)uniform(-GOLDEN_MAX_V, GOLDEN_MAX_V);
        g.q[i * g.joints + j] = q;
        g.v[i * g.joints + j] = v;
        g.qq[i * g.joints + j] = to_fixed((double)q, HYCOL_Q_ANGLE_FRAC);
        g.vq[i * g.joints + j] = to_fixed((double)v, HYCOL_Q_VELOCITY_FRAC);
      }
      ok = evaluate(m, &g, i, i == 0u ? WANT_ANY : want);
      ++tries_total;
      if (ok == 0 && i == 0u) {
        ok = -1;
        fprintf(stderr, "hycol-fw-golden: %s: the zero configuration has a distance within %g of its threshold\n",
                m->name, GOLDEN_THRESHOLD_MARGIN);
      }
    }
    if (ok != 1) {
      if (ok == 0) fprintf(stderr, "hycol-fw-golden: %s: no qualifying draw for vector %u\n", m->name, i);
      status = -1;
    }
  }
  if (status == 0 && busiest > 0u) status = find_busiest(m, &g, plain, busiest, search);
  if (status == 0) status = write_set(m, &g, seed, dir);
  if (status == 0) {
    uint32_t active = 0u, with_active = 0u, max_active = 0u;
    double max_dq = 0.0, max_tq = 0.0;
    for (uint32_t i = 0; i < count; ++i) {
      active += g.active_count[i];
      with_active += g.active_count[i] > 0u;
      if (g.active_count[i] > max_active) max_active = g.active_count[i];
      if (m->q != 0) {
        for (uint32_t p = 0; p < g.pairs; ++p)
          max_dq = fmax(max_dq, fabs(ldexp(g.distance_q[i * g.pairs + p], -HYCOL_Q_DISTANCE_FRAC) -
                                     (double)g.distance[i * g.pairs + p]));
        for (uint32_t j = 0; j < g.joints; ++j)
          max_tq = fmax(max_tq, fabs(ldexp(g.tau_q[i * g.joints + j], -HYCOL_Q_TORQUE_FRAC) -
                                     (double)g.tau[i * g.joints + j]));
      }
    }
    printf("%s: %s/golden_%s.c: %u vectors (%u draws, %u fallbacks), %u joints, %u pairs; "
           "float path: %u vectors with active pairs, mean %.2f max %u active",
           m->name, dir, m->name, count, tries_total, fallbacks, g.joints, g.pairs, with_active,
           (double)active / count, max_active);
    if (m->q != 0)
      printf("; fixed vs float on the host: max |d| diff %.3g, max |tau| diff %.3g N.m", max_dq, max_tq);
    else
      printf("; no fixed-point tables");
    printf("\n");
  }
  free(g.q), free(g.v), free(g.tau), free(g.distance), free(g.qq), free(g.vq), free(g.tau_q), free(g.distance_q);
  free(g.active_count), free(g.active_count_q), free(g.mask), free(g.mask_q);
  return status;
}

static int usage(FILE* to) {
  fprintf(to, "usage: hycol-fw-golden --out DIR [--count N] [--busiest K] [--search S] [--seed SEED] [--list] [MODEL...]\n");
  return to == stdout ? 0 : 1;
}

static int parse_u32(const char* s, uint32_t lo, uint32_t hi, uint32_t* out) {
  char* end = 0;
  errno = 0;
  const unsigned long v = strtoul(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return -1;
  *out = (uint32_t)v;
  return 0;
}

int main(int argc, char** argv) {
  const char* dir = 0;
  uint32_t count = 64u, busiest = GOLDEN_DEFAULT_BUSIEST, search = GOLDEN_DEFAULT_SEARCH, seed = 5u;
  int list = 0;
  const char* names[64];
  int name_count = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (strcmp(a, "--out") == 0 && i + 1 < argc) {
      dir = argv[++i];
    } else if (strcmp(a, "--count") == 0 && i + 1 < argc) {
      if (parse_u32(argv[++i], 1u, GOLDEN_MAX_COUNT, &count) != 0) return usage(stderr);
    } else if (strcmp(a, "--busiest") == 0 && i + 1 < argc) {
      if (parse_u32(argv[++i], 0u, GOLDEN_MAX_COUNT, &busiest) != 0) return usage(stderr);
    } else if (strcmp(a, "--search") == 0 && i + 1 < argc) {
      if (parse_u32(argv[++i], 1u, GOLDEN_MAX_SEARCH, &search) != 0) return usage(stderr);
    } else if (strcmp(a, "--seed") == 0 && i + 1 < argc) {
      if (parse_u32(argv[++i], 0u, 0xFFFFFFFFu, &seed) != 0) return usage(stderr);
    } else if (strcmp(a, "--list") == 0) {
      list = 1;
    } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      return usage(stdout);
    } else if (a[0] == '-' || name_count == 64) {
      return usage(stderr);
    } else {
      names[name_count++] = a;
    }
  }
  if (list) {
    for (size_t m = 0; m < MODEL_COUNT; ++m) printf("%s\n", models[m].name);
    return 0;
  }
  if (dir == 0) return usage(stderr);
  if (count + busiest > GOLDEN_MAX_COUNT || busiest > search) {
    fprintf(stderr, "hycol-fw-golden: --count + --busiest must be <= %u and --busiest <= --search\n", GOLDEN_MAX_COUNT);
    return 1;
  }
  int status = 0;
  for (size_t m = 0; m < MODEL_COUNT; ++m) {
    int wanted = name_count == 0;
    for (int k = 0; k < name_count; ++k) wanted |= strcmp(names[k], models[m].name) == 0;
    if (wanted && make_set(&models[m], count, busiest, search, seed, dir) != 0) status = 1;
  }
  for (int k = 0; k < name_count; ++k) {
    int found = 0;
    for (size_t m = 0; m < MODEL_COUNT; ++m) found |= strcmp(names[k], models[m].name) == 0;
    if (!found) {
      fprintf(stderr, "hycol-fw-golden: no model named %s\n", names[k]);
      status = 1;
    }
  }
  return status;
}
