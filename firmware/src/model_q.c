/* The hybrid model in fixed point (Cortex-M3: integer only, no libm): FK,
 * capsule pairs, joint-space pairs, safety torque. It mirrors model_f32.c
 * function by function; see hycol/model.h for the conventions and formats
 * and hycol/fixed_math.h for the arithmetic (rounding half away from zero,
 * saturation, no shift of a negative value).
 *
 * Magnitudes. Every accumulator below states its worst case. The inputs
 * that bound them: positions and lengths are int32 Q27 (|x| < 16 m),
 * rotations, axes and normals Q30 clamped to ±1 (|x| <= 2^30) after every
 * product, table values are int32 of any content (a corrupt table can
 * saturate a result but never overflow an intermediate), |v| <= 1000 rad/s
 * in Q20 (< 2^30).
 *
 * Divisions per capsule pair (64-bit, __aeabi_uldivmod on a Cortex-M3, all
 * guarded; a quotient clamped to 0 or 1 returns before dividing): the
 * segment parameters take 2 (t1, then t2 or, when t2 is clamped, t1 again;
 * 3 on the parallel branch, 1 when a segment is a point), the normal 1 (a
 * reciprocal), plus one 32-step integer square root: 3 divisions and 1 root
 * in general, at most 4 and 1; segments within 1 mm of crossing add 1 and 1
 * (their exact common normal), the fallback normal of intersecting ones
 * adds 1 and 1. The rest is 32 x 32 -> 64 multiplies (the 128-bit products of the
 * closest points are 4 each).
 */
#include "hycol/crc_stream.h"
#include "hycol/fixed_math.h"
#include "hycol/model.h"

/* Formats of the tables are chosen by the generator (<= Q30); anything
 * beyond Q31 in a 32-bit table is a corrupt table. */
#define MAX_TABLE_FRAC 31u

/* |v| <= HYCOL_MAX_ABS_V rad/s in Q20 (the cast of the float macro is an
 * integer constant expression: no floating point at run time). */
#define MAX_ABS_V_Q20 ((int32_t)HYCOL_MAX_ABS_V * ((int32_t)1 << HYCOL_Q_VELOCITY_FRAC))

/* Q27 LSBs under which the closest points coincide and the fallback normal
 * is used (1.2e-7 m: the float path's 4 eps scale for a robot of ~0.25 m). */
#define INTERSECT_THRESHOLD_Q27 16u

/* Q27 LSBs (1 mm) under which the normal of interior closest points is taken
 * from the exact d1 x d2 rather than from s2 - s1. */
#define NEAR_CROSSING_Q27 ((uint64_t)1 << 17)

/* Internal: the force of a pair, N or N·m. */
#define FORCE_FRAC 20

/* The accumulator bounds below assume sums of at most 64 terms. */
_Static_assert(HYCOL_MLP_MAX_WIDTH <= 64, "network sums need more headroom than 6 bits");
_Static_assert(HYCOL_MAX_JOINTS <= 32, "data->saturated has one bit per joint");

static int32_t clamp_unit(int64_t x) { return (int32_t)hycol_clamp_s64(x, -HYCOL_Q30_ONE, HYCOL_Q30_ONE); }

/* ------------------------------------------------------------- networks */

static int mlp_shape_ok(const hycol_mlp_q* net) {
  return hycol_mlp_shape_ok(net->layer_count, net->sizes);
}

static uint32_t mlp_parameter_count(const hycol_mlp_q* net) {
  return net == 0 ? 0u : hycol_mlp_shape_parameter_count(net->layer_count, net->sizes);
}

static int mlp_formats_ok(const hycol_mlp_q* net) {
  for (uint32_t l = 0; l + 1u < net->layer_count; ++l)
    if (net->weight_frac[l] > MAX_TABLE_FRAC || net->bias_frac[l] > MAX_TABLE_FRAC) return 0;
  return 1;
}

/* ceil(log2(count)) for count in 1..HYCOL_MLP_MAX_WIDTH (<= 64): the bits a sum of `count` terms
 * needs beyond one term. */
static uint32_t headroom_bits(uint32_t count) {
  uint32_t bits = 0u;
  while (bits < 7u && ((uint32_t)1 << bits) < count) ++bits;
  return bits;
}

/* out = in 2^-shift with the returned shift (negative: scaled up) chosen so
 * that the largest |out| is within 2^limit_bits; exact when scaling up,
 * rounded when scaling down. All zero: shift 0. */
static int32_t block_normalize(const int64_t* in, uint32_t count, uint32_t limit_bits, int32_t* out) {
  uint64_t largest = 0u;
  for (uint32_t i = 0; i < count; ++i) {
    const uint64_t m = hycol_abs_u64(in[i]);
    if (m > largest) largest = m;
  }
  const uint32_t length = hycol_bit_length_u64(largest);
  if (largest == 0u) {
    for (uint32_t i = 0; i < count; ++i) out[i] = 0;
    return 0;
  }
  if (length > limit_bits) {
    const uint32_t down = length - limit_bits;
    for (uint32_t i = 0; i < count; ++i) out[i] = (int32_t)hycol_shift_round_s64(in[i], down); /* <= 2^limit */
    return (int32_t)down;
  }
  const uint32_t up = limit_bits - length;
  for (uint32_t i = 0; i < count; ++i) out[i] = (int32_t)(in[i] * ((int64_t)1 << up)); /* < 2^limit */
  return -(int32_t)up;
}

/* d̂ (Q27) and, when gradient is not null, ∂d̂/∂x (Q27, n = sizes[0] / 2
 * values) of the network at the angles x whose features are given
 * (features[i] = cos x_i, features[n + i] = sin x_i, Q30).
 *
 * Forward: layer l's inputs (Q30, |.| <= 2^30) are first rounded to
 * Q(30 - h), h = ceil(log2(in)), so that each product with a weight
 * (|w| <= 2^31) is <= 2^(61 - h) and the sum of `in` of them <= 2^61; the
 * bias, brought to the sum's format Q(weight_frac + 30 - h), is clamped to
 * ±2^61 (only a corrupt table gets there), so z <= 2^62. z goes to Q27
 * (saturated: tanh(16) = 1 - 2.5e-14) for tanh, or is the output.
 *
 * Backward: the deltas are a block format (int32 mantissas, one exponent per
 * layer) renormalised at every layer, so nothing saturates and the relative
 * precision stays 2^-30 of the layer's largest delta: the mantissas are
 * brought within 2^(30 - h), h = ceil(log2(out)), so that the sum over
 * `out` products with weights is <= 2^61, then to 2^30 for the product with
 * 1 - a^2 (Q30). */
static int32_t mlp_q_evaluate(const hycol_mlp_q* net, const hycol_q30_t* features, int32_t* value_q27,
                              int32_t* gradient_q27) {
  if (net->parameters == 0 || !mlp_shape_ok(net)) return HYCOL_ERROR_MODEL;
  const uint32_t n = net->sizes[0] / 2u;
  int32_t act[HYCOL_MLP_MAX_LAYERS][HYCOL_MLP_MAX_WIDTH]; /* Q30, every layer kept for the backward pass */
  for (uint32_t i = 0; i < 2u * n; ++i) act[0][i] = features[i];
  const uint32_t weight_layers = net->layer_count - 1u;
  uint32_t offsets[HYCOL_MLP_MAX_LAYERS];
  uint32_t at = 0u;
  int32_t output = 0;
  for (uint32_t l = 0; l < weight_layers; ++l) {
    const uint32_t in = net->sizes[l], out = net->sizes[l + 1u];
    offsets[l] = at;
    const int32_t* w = net->parameters + at;
    const int32_t* b = w + in * out;
    const uint32_t h = headroom_bits(in);
    int32_t x[HYCOL_MLP_MAX_WIDTH]; /* Q(30 - h) */
    for (uint32_t i = 0; i < in; ++i) x[i] = (int32_t)hycol_shift_round_s64(act[l][i], h);
    const int32_t sum_frac = (int32_t)net->weight_frac[l] + 30 - (int32_t)h;
    const int64_t bias_limit = (int64_t)1 << 61;
    for (uint32_t o = 0; o < out; ++o) {
      int64_t z = 0; /* |z| <= in 2^(61 - h) <= 2^61 */
      for (uint32_t i = 0; i < in; ++i) z += (int64_t)w[o * in + i] * x[i];
      z += hycol_clamp_s64(hycol_rescale_s64(b[o], net->bias_frac[l], sum_frac), -bias_limit, bias_limit);
      const int32_t z_q27 = hycol_rescale_sat_s32(z, sum_frac, HYCOL_Q_DISTANCE_FRAC);
      if (l + 1u < weight_layers) {
        act[l + 1u][o] = hycol_tanh_q30(z_q27);
      } else {
        output = z_q27;
      }
    }
    at += in * out + out;
  }

  if (gradient_q27 != 0) {
    /* delta_o = mantissa[o] 2^-frac: dŷ/dz_o of layer l + 1's outputs. */
    int64_t delta[HYCOL_MLP_MAX_WIDTH];
    int32_t frac = 30;
    delta[0] = HYCOL_Q30_ONE;
    int32_t mantissa[HYCOL_MLP_MAX_WIDTH];
    for (uint32_t l = weight_layers; l-- > 0u;) {
      const uint32_t in = net->sizes[l], out = net->sizes[l + 1u];
      const int32_t* w = net->parameters + offsets[l];
      frac -= block_normalize(delta, out, 30u - headroom_bits(out), mantissa);
      int64_t sum[HYCOL_MLP_MAX_WIDTH]; /* Q(weight_frac + frac), |.| <= out 2^(61 - h) <= 2^61 */
      for (uint32_t i = 0; i < in; ++i) {
        int64_t s = 0;
        for (uint32_t o = 0; o < out; ++o) s += (int64_t)w[o * in + i] * mantissa[o];
        sum[i] = s;
      }
      frac += (int32_t)net->weight_frac[l];
      frac -= block_normalize(sum, in, 30u, mantissa); /* |mantissa| <= 2^30 */
      for (uint32_t i = 0; i < in; ++i)
        delta[i] = l > 0u ? hycol_shift_round_s64((int64_t)mantissa[i] * hycol_tanh_derivative_q30(act[l][i]), 30u)
                          : mantissa[i]; /* <= 2^30 */
    }
    /* dŷ/dx_i = -sin x_i delta_i + cos x_i delta_{n+i}, Q(30 + frac): each term <= 2^60. */
    for (uint32_t i = 0; i < n; ++i) {
      const int64_t g = -(int64_t)act[0][n + i] * delta[i] + (int64_t)act[0][i] * delta[n + i];
      gradient_q27[i] = hycol_rescale_sat_s32(g, 30 + frac, HYCOL_Q_DISTANCE_FRAC);
    }
  }
  *value_q27 = output;
  return HYCOL_OK;
}

/* ------------------------------------------------------------ checking */

static uint32_t crc_gains(uint32_t crc, const hycol_gains_q* g) {
  crc = crc_u32(crc, (uint32_t)g->d0);
  crc = crc_u32(crc, (uint32_t)g->ke);
  crc = crc_u32(crc, (uint32_t)g->kv);
  crc = crc_u8(crc, g->d0_frac);
  crc = crc_u8(crc, g->ke_frac);
  return crc_u8(crc, g->kv_frac);
}

uint32_t hycol_model_q_crc32(const hycol_model_q* m) {
  if (m == 0) return 0u;
  uint32_t crc = 0u;
  crc = crc_u8(crc, m->joint_count);
  crc = crc_u8(crc, m->frame_count);
  crc = crc_u8(crc, m->capsule_count);
  crc = crc_u8(crc, m->capsule_pair_count);
  crc = crc_u8(crc, m->network_count);
  crc = crc_u8(crc, m->joint_space_pair_count);
  crc = crc_u8(crc, m->origin_frac);
  crc = crc_u8(crc, m->capsule_frac);
  crc = crc_u8(crc, m->offset_frac);
  crc = crc_u8(crc, m->torque_limit_frac);
  for (uint32_t i = 0; m->frames != 0 && i < m->frame_count && i < HYCOL_MAX_FRAMES; ++i) {
    const hycol_frame_q* f = &m->frames[i];
    crc = crc_u8(crc, f->parent);
    crc = crc_u8(crc, f->joint);
    crc = crc_i32s(crc, f->origin, 3u);
    crc = crc_i32s(crc, f->a, 9u);
    crc = crc_i32s(crc, f->b, 9u);
    crc = crc_i32s(crc, f->c, 9u);
    crc = crc_i32s(crc, f->axis, 3u);
  }
  for (uint32_t i = 0; m->capsules != 0 && i < m->capsule_count && i < HYCOL_MAX_CAPSULES; ++i) {
    const hycol_capsule_q* c = &m->capsules[i];
    crc = crc_u8(crc, c->frame);
    crc = crc_i32s(crc, c->a, 3u);
    crc = crc_i32s(crc, c->b, 3u);
    crc = crc_u32(crc, (uint32_t)c->radius);
  }
  for (uint32_t i = 0; m->capsule_pairs != 0 && i < m->capsule_pair_count && i < HYCOL_MAX_CAPSULE_PAIRS; ++i) {
    crc = crc_u8(crc, m->capsule_pairs[i].capsule_a);
    crc = crc_u8(crc, m->capsule_pairs[i].capsule_b);
  }
  for (uint32_t i = 0; m->networks != 0 && i < m->network_count && i < HYCOL_MAX_NETWORKS; ++i) {
    const hycol_mlp_q* n = &m->networks[i];
    crc = crc_u8(crc, n->layer_count);
    for (uint32_t l = 0; l < n->layer_count && l < HYCOL_MLP_MAX_LAYERS; ++l) crc = crc_u16(crc, n->sizes[l]);
    for (uint32_t l = 0; l + 1u < n->layer_count && l + 1u < HYCOL_MLP_MAX_LAYERS; ++l) crc = crc_u8(crc, n->weight_frac[l]);
    for (uint32_t l = 0; l + 1u < n->layer_count && l + 1u < HYCOL_MLP_MAX_LAYERS; ++l) crc = crc_u8(crc, n->bias_frac[l]);
    if (n->parameters != 0) crc = crc_i32s(crc, n->parameters, mlp_parameter_count(n));
  }
  for (uint32_t i = 0; m->joint_space_pairs != 0 && i < m->joint_space_pair_count && i < HYCOL_MAX_JOINT_SPACE_PAIRS;
       ++i) {
    const hycol_joint_space_pair_q* p = &m->joint_space_pairs[i];
    crc = crc_u8(crc, p->network);
    crc = crc_u8(crc, p->joint_count);
    for (uint32_t k = 0; k < p->joint_count && k < HYCOL_MLP_MAX_JOINTS; ++k) crc = crc_u8(crc, p->joints[k]);
    for (uint32_t k = 0; k < p->joint_count && k < HYCOL_MLP_MAX_JOINTS; ++k) crc = crc_u8(crc, (uint8_t)p->signs[k]);
    crc = crc_u32(crc, (uint32_t)p->offset);
  }
  crc = crc_gains(crc, &m->capsule_gains);
  crc = crc_gains(crc, &m->joint_space_gains);
  const uint32_t joints = m->joint_count <= HYCOL_MAX_JOINTS ? m->joint_count : HYCOL_MAX_JOINTS;
  if (m->torque_limit != 0) crc = crc_i32s(crc, m->torque_limit, joints);
  for (uint32_t i = 0; m->joint_names != 0 && i < joints; ++i) crc = crc_string(crc, m->joint_names[i]);
  uint32_t pairs = (uint32_t)m->capsule_pair_count + m->joint_space_pair_count;
  if (pairs > HYCOL_MAX_PAIRS) pairs = HYCOL_MAX_PAIRS;
  for (uint32_t i = 0; m->pair_names != 0 && i < pairs; ++i) crc = crc_string(crc, m->pair_names[i]);
  return crc;
}

static int frame_depth_ok(const hycol_model_q* m, uint32_t frame) {
  uint32_t depth = 0;
  while (frame != HYCOL_ROOT_FRAME) {
    if (++depth > HYCOL_MAX_DEPTH) return 0;
    frame = m->frames[frame].parent;
  }
  return 1;
}

static int gains_ok(const hycol_gains_q* g) {
  /* d0 of any sign (below zero only overlaps activate; the generator
   * writes positive ones), gains not negative. */
  return g->ke >= 0 && g->kv >= 0 && g->d0_frac <= MAX_TABLE_FRAC && g->ke_frac <= MAX_TABLE_FRAC &&
         g->kv_frac <= MAX_TABLE_FRAC;
}

/* The counts that size the scratch state: what evaluation itself checks. */
static int counts_ok(const hycol_model_q* m) {
  return m->joint_count >= 1u && m->joint_count <= HYCOL_MAX_JOINTS && m->frame_count <= HYCOL_MAX_FRAMES &&
         m->capsule_count <= HYCOL_MAX_CAPSULES && m->capsule_pair_count <= HYCOL_MAX_CAPSULE_PAIRS &&
         m->network_count <= HYCOL_MAX_NETWORKS && m->joint_space_pair_count <= HYCOL_MAX_JOINT_SPACE_PAIRS;
}

/* A joint-space pair's network is usable with the pair's inputs. */
static int joint_space_pair_ok(const hycol_model_q* m, const hycol_joint_space_pair_q* p) {
  if (p->network >= m->network_count) return 0;
  const hycol_mlp_q* net = &m->networks[p->network];
  if (net->parameters == 0 || mlp_parameter_count(net) == 0u || !mlp_formats_ok(net)) return 0;
  return p->joint_count >= 1u && p->joint_count <= HYCOL_MLP_MAX_JOINTS && net->sizes[0] == 2u * p->joint_count;
}

/* Every count, index, format and value the evaluation relies on: run by the
 * check and by the first evaluation with a model (data->validated), so that
 * tables that were never checked give HYCOL_ERROR_MODEL and never an
 * out-of-bounds access. */
static int tables_ok(const hycol_model_q* m) {
  if (!counts_ok(m)) return 0;
  if (m->joint_names == 0 || m->pair_names == 0 || m->torque_limit == 0) return 0;
  if ((m->frame_count > 0u && m->frames == 0) || (m->capsule_count > 0u && m->capsules == 0) ||
      (m->capsule_pair_count > 0u && m->capsule_pairs == 0) || (m->network_count > 0u && m->networks == 0) ||
      (m->joint_space_pair_count > 0u && m->joint_space_pairs == 0))
    return 0;
  if (m->origin_frac > MAX_TABLE_FRAC || m->capsule_frac > MAX_TABLE_FRAC || m->offset_frac > MAX_TABLE_FRAC ||
      m->torque_limit_frac > MAX_TABLE_FRAC)
    return 0;
  for (uint32_t i = 0; i < m->frame_count; ++i) {
    const hycol_frame_q* f = &m->frames[i];
    if ((f->parent != HYCOL_ROOT_FRAME && f->parent >= i) || f->joint >= m->joint_count) return 0;
    if (!frame_depth_ok(m, i)) return 0;
  }
  for (uint32_t i = 0; i < m->capsule_count; ++i) {
    const hycol_capsule_q* c = &m->capsules[i];
    if (c->frame != HYCOL_ROOT_FRAME && c->frame >= m->frame_count) return 0;
    if (c->radius < 0) return 0;
  }
  for (uint32_t i = 0; i < m->capsule_pair_count; ++i)
    if (m->capsule_pairs[i].capsule_a >= m->capsule_count || m->capsule_pairs[i].capsule_b >= m->capsule_count)
      return 0;
  for (uint32_t i = 0; i < m->network_count; ++i)
    if (m->networks[i].parameters == 0 || mlp_parameter_count(&m->networks[i]) == 0u ||
        !mlp_formats_ok(&m->networks[i]))
      return 0;
  for (uint32_t i = 0; i < m->joint_space_pair_count; ++i) {
    const hycol_joint_space_pair_q* p = &m->joint_space_pairs[i];
    if (!joint_space_pair_ok(m, p)) return 0;
    for (uint32_t k = 0; k < p->joint_count; ++k)
      if (p->joints[k] >= m->joint_count || (p->signs[k] != 1 && p->signs[k] != -1)) return 0;
  }
  if (!gains_ok(&m->capsule_gains) || !gains_ok(&m->joint_space_gains)) return 0;
  for (uint32_t j = 0; j < m->joint_count; ++j)
    if (m->torque_limit[j] <= 0) return 0;
  return 1;
}

int32_t hycol_model_q_check(const hycol_model_q* m) {
  if (m == 0 || m->info == 0) return HYCOL_ERROR_ARGUMENT;
  if (!tables_ok(m)) return HYCOL_ERROR_MODEL;
  if (hycol_model_q_crc32(m) != m->info->crc32_q) return HYCOL_ERROR_CHECKSUM;
  return HYCOL_OK;
}

void hycol_data_q_init(hycol_data_q* data) {
  if (data == 0) return;
  memset(data, 0, sizeof *data);
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) data->clearance[j] = 1 << 30; /* as the float data: no pair near */
}

/* ------------------------------------------------------------ geometry */

/* Q30 rotation times a Q(v_frac) vector plus a Q27 point, into Q27:
 * |r v| <= 3 2^30 2^31 < 2^63 before the rescale. */
static void transform(const int32_t* r, const int32_t* p, const int32_t* v, uint32_t v_frac, int32_t* out) {
  for (uint32_t i = 0; i < 3u; ++i) {
    const int64_t rv = (int64_t)r[3u * i] * v[0] + (int64_t)r[3u * i + 1u] * v[1] + (int64_t)r[3u * i + 2u] * v[2];
    out[i] = hycol_sat_s32(hycol_rescale_s64(rv, 30 + (int32_t)v_frac, HYCOL_Q_LENGTH_FRAC) + p[i]);
  }
}

static void forward_kinematics(const hycol_model_q* m, hycol_data_q* d, const int32_t* q) {
  static const int32_t identity[9] = {HYCOL_Q30_ONE, 0, 0, 0, HYCOL_Q30_ONE, 0, 0, 0, HYCOL_Q30_ONE};
  static const int32_t zero[3] = {0, 0, 0};
  for (uint32_t i = 0; i < m->frame_count; ++i) {
    const hycol_frame_q* f = &m->frames[i];
    const int32_t* rp = f->parent == HYCOL_ROOT_FRAME ? identity : d->frame_r[f->parent];
    const int32_t* pp = f->parent == HYCOL_ROOT_FRAME ? zero : d->frame_p[f->parent];
    hycol_q30_t s, c;
    hycol_sincos_q30(q[f->joint], &s, &c);
    const int64_t one_minus_c = (int64_t)HYCOL_Q30_ONE - c; /* [0, 2^31] */
    int32_t local[9];
    /* a 2^30 + s b + (1 - c) c: each term within [-2^62, 2^62], the three
     * within [-2^63, 2^63) (the extreme needs every table value at INT32_MIN):
     * no overflow. A rotation: clamped to ±1. */
    for (uint32_t k = 0; k < 9u; ++k)
      local[k] = clamp_unit(hycol_shift_round_s64(
          (int64_t)f->a[k] * HYCOL_Q30_ONE + (int64_t)s * f->b[k] + one_minus_c * f->c[k], 30u));
    int32_t* r = d->frame_r[i];
    for (uint32_t row = 0; row < 3u; ++row)
      for (uint32_t col = 0; col < 3u; ++col)
        r[3u * row + col] = clamp_unit(hycol_shift_round_s64((int64_t)rp[3u * row] * local[col] +
                                                                 (int64_t)rp[3u * row + 1u] * local[3u + col] +
                                                                 (int64_t)rp[3u * row + 2u] * local[6u + col],
                                                             30u)); /* <= 3 2^60 */
    transform(rp, pp, f->origin, m->origin_frac, d->frame_p[i]);
    for (uint32_t row = 0; row < 3u; ++row)
      d->frame_axis[i][row] = clamp_unit(hycol_shift_round_s64((int64_t)r[3u * row] * f->axis[0] +
                                                                   (int64_t)r[3u * row + 1u] * f->axis[1] +
                                                                   (int64_t)r[3u * row + 2u] * f->axis[2],
                                                               30u)); /* <= 3 2^61 */
  }
}

/* Components of the broad phase's vectors stay below 2^31 Q27 LSBs (16 m),
 * so that a squared length, three squares, fits a uint64; a capsule or a
 * pair beyond it (only saturated coordinates reach it) takes the exact path. */
#define BOUND_LIMIT ((int64_t)1 << 31)

/* The bounding sphere of capsule i, conservative in Q27: the centre (a + b) / 2
 * truncated (within 1/2 LSB), the reach |b - a| / 2 + r rounded up by 2 LSBs
 * (the floor of the square root, the halving and the centre's error); -1
 * when the capsule is too long for the broad phase. */
static void bound_capsule(const hycol_model_q* m, hycol_data_q* d, uint32_t i) {
  const int32_t *a = d->capsule_a[i], *b = d->capsule_b[i];
  uint64_t length2 = 0u;
  int fits = 1;
  for (uint32_t k = 0; k < 3u; ++k) {
    const int64_t e = (int64_t)b[k] - a[k];
    if (e >= BOUND_LIMIT || e <= -BOUND_LIMIT)
      fits = 0;
    else
      length2 += (uint64_t)(e * e);
    d->capsule_center[i][k] = (int32_t)(((int64_t)a[k] + b[k]) / 2);
  }
  const int32_t radius = hycol_rescale_sat_s32(m->capsules[i].radius, m->capsule_frac, HYCOL_Q_LENGTH_FRAC);
  d->capsule_reach[i] = fits ? hycol_sat_s32((int64_t)(hycol_isqrt_u64(length2) / 2u) + 2 + radius) : -1;
}

static void place_capsules(const hycol_model_q* m, hycol_data_q* d) {
  for (uint32_t i = 0; i < m->capsule_count; ++i) {
    const hycol_capsule_q* c = &m->capsules[i];
    if (c->frame == HYCOL_ROOT_FRAME) {
      for (uint32_t k = 0; k < 3u; ++k) {
        d->capsule_a[i][k] = hycol_rescale_sat_s32(c->a[k], m->capsule_frac, HYCOL_Q_LENGTH_FRAC);
        d->capsule_b[i][k] = hycol_rescale_sat_s32(c->b[k], m->capsule_frac, HYCOL_Q_LENGTH_FRAC);
      }
    } else {
      transform(d->frame_r[c->frame], d->frame_p[c->frame], c->a, m->capsule_frac, d->capsule_a[i]);
      transform(d->frame_r[c->frame], d->frame_p[c->frame], c->b, m->capsule_frac, d->capsule_b[i]);
    }
    bound_capsule(m, d, i);
  }
}

static int64_t dot3(const int64_t* a, const int64_t* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const int64_t* a, const int64_t* b, int64_t* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Exact a . b of vectors with components below 2^61 (cross products). */
static hycol_i128 dot3_wide(const int64_t* a, const int64_t* b) {
  hycol_i128 s = hycol_i128_mul_s64(a[0], b[0]);
  s = hycol_i128_add(s, hycol_i128_mul_s64(a[1], b[1]));
  return hycol_i128_add(s, hycol_i128_mul_s64(a[2], b[2]));
}

/* d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0 (Q27 points, so |.| < 2^32),
 * divided by one common power of two so that every component is within
 * 2^29: then dot products are <= 3 2^58 and cross products <= 2^59, both
 * exact in int64, and their products exact in 128 bits. Returns the shift:
 * 0 for any two segments within 4 m of each other (at most 3); the segment
 * parameters do not depend on it. */
static uint32_t segment_vectors(const int32_t* p0, const int32_t* p1, const int32_t* q0, const int32_t* q1,
                                int64_t* d1, int64_t* d2, int64_t* r) {
  uint64_t largest = 0u;
  for (uint32_t k = 0; k < 3u; ++k) {
    d1[k] = (int64_t)p1[k] - p0[k];
    d2[k] = (int64_t)q1[k] - q0[k];
    r[k] = (int64_t)p0[k] - q0[k];
    const uint64_t m[3] = {hycol_abs_u64(d1[k]), hycol_abs_u64(d2[k]), hycol_abs_u64(r[k])};
    for (uint32_t j = 0; j < 3u; ++j)
      if (m[j] > largest) largest = m[j];
  }
  const uint32_t length = hycol_bit_length_u64(largest);
  if (length <= 29u) return 0u;
  for (uint32_t k = 0; k < 3u; ++k) {
    d1[k] = hycol_shift_round_s64(d1[k], length - 29u);
    d2[k] = hycol_shift_round_s64(d2[k], length - 29u);
    r[k] = hycol_shift_round_s64(r[k], length - 29u);
  }
  return length - 29u;
}

/* d2 . (s1 - q0) with s1 - q0 = r + t1 d1: the numerator of Ericson's
 * t2 = (b t1 + f) / e, computed from the point so that no product exceeds
 * 2^61 (|r + t1 d1| <= 2^30). */
static int64_t t2_numerator(const int64_t* d1, const int64_t* d2, const int64_t* r, hycol_q30_t t1) {
  int64_t s[3];
  for (uint32_t k = 0; k < 3u; ++k) s[k] = r[k] + hycol_shift_round_s64(d1[k] * t1, 30u);
  return dot3(d2, s);
}

static hycol_q30_t ratio01(int64_t num, int64_t den) {
  return hycol_ratio01_q30(hycol_i128_from_s64(num), hycol_i128_from_s64(den));
}

/* The closest points of two segments as capsule_pair needs them. */
typedef struct {
  hycol_q30_t t1, t2;     /* s1 = p0 + t1 (p1 - p0), s2 = q0 + t2 (q1 - q0) */
  int64_t between[3];     /* s2 - s1 in Q(57 - shift) */
  uint32_t shift;         /* of segment_vectors */
  int interior;           /* both parameters strictly inside (0, 1), segments not parallel: */
  int64_t common_normal[3]; /* then d1 x d2 (exact) oriented from s1 to s2, the direction of s2 - s1 */
} segment_closest_points;

/* Closest points of segments [p0, p1] and [q0, q1] (see the host
 * reference). The integer products are exact, so the only rounding is in
 * the quotients (relative 2^-32, then Q30) and in s1 (half a scaled LSB); a
 * segment is a point only when its length is exactly 0. The parallel
 * threshold is the float path's: sin(angle) <= 2^-20. */
static void closest_points(const int32_t* p0, const int32_t* p1, const int32_t* q0, const int32_t* q1,
                           segment_closest_points* out) {
  int64_t d1[3], d2[3], r[3];
  out->shift = segment_vectors(p0, p1, q0, q1, d1, d2, r);
  out->interior = 0;
  const int64_t a = dot3(d1, d1), e = dot3(d2, d2); /* <= 3 2^58 */
  const int point1 = a == 0, point2 = e == 0;
  hycol_q30_t t1 = 0, t2 = 0;
  if (point1 && point2) {
    /* both points */
  } else if (point1) {
    t2 = ratio01(dot3(d2, r), e);
  } else if (point2) {
    t1 = ratio01(-dot3(d1, r), a);
  } else {
    const int64_t b = dot3(d1, d2), c = dot3(d1, r); /* <= 3 2^58: b - c <= 3 2^59 */
    int64_t n[3];
    cross3(d1, d2, n); /* <= 2^59 */
    const hycol_i128 nn = dot3_wide(n, n);
    /* nn > 2^-40 a e  <=>  nn > floor(a e / 2^40) (nn an integer) */
    if (hycol_i128_compare(nn, hycol_i128_shift_right(hycol_i128_mul_s64(a, e), 40u)) > 0) {
      int64_t x[3];
      cross3(d2, r, x); /* (-r) x d2, <= 2^59 */
      const hycol_i128 xn = dot3_wide(x, n);
      t1 = hycol_ratio01_q30(xn, nn);
      const int64_t num2 = t2_numerator(d1, d2, r, t1);
      if (num2 < 0) {
        t2 = 0;
        t1 = ratio01(-c, a);
      } else if (num2 > e) {
        t2 = HYCOL_Q30_ONE;
        t1 = ratio01(b - c, a);
      } else {
        t2 = ratio01(num2, e);
        /* Both inside: s1, s2 are the feet of the lines' common
         * perpendicular, s2 - s1 = ((q0 - p0) . n) n / |n|^2 (r . n <= 2^90). */
        if (hycol_i128_sign(xn) > 0 && hycol_i128_compare(xn, nn) < 0 && num2 > 0 && num2 < e) {
          const int flip = hycol_i128_sign(dot3_wide(r, n)) > 0;
          out->interior = 1;
          for (uint32_t k = 0; k < 3u; ++k) out->common_normal[k] = flip ? -n[k] : n[k];
        }
      }
    } else {
      /* Parallel: middle of the overlap of [0, 1] with segment 2 projected on
       * segment 1. Clamping u0 and u1 to [0, 1] first gives the same t1 as
       * clamping from, to and their mean. */
      const hycol_q30_t u0 = ratio01(-c, a), u1 = ratio01(b - c, a);
      const hycol_q30_t from = u0 < u1 ? u0 : u1, to = u0 < u1 ? u1 : u0;
      t1 = (hycol_q30_t)(((int64_t)from + to + 1) / 2);
      t2 = ratio01(t2_numerator(d1, d2, r, t1), e);
    }
  }
  /* s2 - s1 = t2 d2 - t1 d1 - r with 30 more fraction bits than the scaled
   * points, so that its direction (the normal) is not limited by the Q27
   * rounding of s1 and s2: each term <= 2^59, the sum < 2^61. */
  for (uint32_t k = 0; k < 3u; ++k) out->between[k] = d2[k] * t2 - d1[k] * t1 - r[k] * HYCOL_Q30_ONE;
  out->t1 = t1;
  out->t2 = t2;
}

/* u x e_k / |u x e_k| (Q30), e_k the axis of the smallest |u_k|; u != 0,
 * |u_k| <= 2^29. */
static void perpendicular(const int64_t* u, hycol_q30_t* out) {
  uint32_t k = 0;
  if (hycol_abs_u64(u[1]) < hycol_abs_u64(u[k])) k = 1;
  if (hycol_abs_u64(u[2]) < hycol_abs_u64(u[k])) k = 2;
  int64_t e[3] = {0, 0, 0};
  e[k] = 1;
  int64_t v[3];
  cross3(u, e, v);
  (void)hycol_vec3_normalize_q30(v, out);
}

/* The normal when the closest points coincide: the unit d1 x d2 when
 * sin(angle)^2 > 2^-23 (the float path's FLT_EPSILON), else perpendicular
 * to a segment, else x. */
static void fallback_normal(const int32_t* a0, const int32_t* a1, const int32_t* b0, const int32_t* b1,
                            hycol_q30_t* n) {
  int64_t d1[3], d2[3], r[3], x[3];
  (void)segment_vectors(a0, a1, b0, b1, d1, d2, r);
  const int64_t la = dot3(d1, d1), le = dot3(d2, d2);
  cross3(d1, d2, x);
  const hycol_i128 xx = dot3_wide(x, x);
  if (la > 0 && le > 0 && hycol_i128_compare(xx, hycol_i128_shift_right(hycol_i128_mul_s64(la, le), 23u)) > 0) {
    (void)hycol_vec3_normalize_q30(x, n);
  } else if (la > 0) {
    perpendicular(d1, n);
  } else if (le > 0) {
    perpendicular(d2, n);
  } else {
    n[0] = HYCOL_Q30_ONE;
    n[1] = 0;
    n[2] = 0;
  }
}

/* p + t (q - p), t in Q30: between p and q, so within int32. */
static int32_t along(int32_t p, int32_t q, hycol_q30_t t) {
  return (int32_t)(p + hycol_shift_round_s64(((int64_t)q - p) * t, 30u)); /* |q - p| t < 2^62 */
}

/* The broad phase (see the float path): into *bound the bounding spheres'
 * distance, a lower bound of the capsules' (the square root's floor keeps it
 * one); 0 when a sphere is missing or the centres are beyond BOUND_LIMIT. */
static int sphere_bound(const hycol_model_q* m, const hycol_data_q* d, uint32_t pair, int32_t* bound) {
  const uint32_t ia = m->capsule_pairs[pair].capsule_a, ib = m->capsule_pairs[pair].capsule_b;
  if (d->capsule_reach[ia] < 0 || d->capsule_reach[ib] < 0) return 0;
  uint64_t between2 = 0u;
  for (uint32_t k = 0; k < 3u; ++k) {
    const int64_t e = (int64_t)d->capsule_center[ib][k] - d->capsule_center[ia][k];
    if (e >= BOUND_LIMIT || e <= -BOUND_LIMIT) return 0;
    between2 += (uint64_t)(e * e);
  }
  *bound = hycol_sat_s32((int64_t)hycol_isqrt_u64(between2) - d->capsule_reach[ia] - d->capsule_reach[ib]);
  return 1;
}

/* The exact distance of capsule pair `pair` with its witness points and
 * normal (into the caller's arrays: the data's, or a culled pair's on demand). */
static int32_t capsule_pair(const hycol_model_q* m, const hycol_data_q* d, uint32_t pair, int32_t* witness_a,
                            int32_t* witness_b, int32_t* n) {
  const uint32_t ia = m->capsule_pairs[pair].capsule_a, ib = m->capsule_pairs[pair].capsule_b;
  const int32_t *a0 = d->capsule_a[ia], *a1 = d->capsule_b[ia], *b0 = d->capsule_a[ib], *b1 = d->capsule_b[ib];
  segment_closest_points cp;
  closest_points(a0, a1, b0, b1, &cp);
  int32_t s1[3], s2[3];
  for (uint32_t k = 0; k < 3u; ++k) {
    s1[k] = along(a0[k], a1[k], cp.t1);
    s2[k] = along(b0[k], b1[k], cp.t2);
  }
  hycol_q30_t unit[3];
  /* |s2 - s1| in Q(57 - shift) -> Q27 (< 2^33). */
  const uint64_t norm = hycol_vec3_normalize_q30(cp.between, unit);
  const uint32_t down = 30u - cp.shift;
  const uint64_t dist = (norm >> down) + ((norm >> (down - 1u)) & 1u);
  if (dist > INTERSECT_THRESHOLD_Q27) {
    /* The direction of s2 - s1 is good to ~2^-30 segment length / dist
     * (the Q30 parameters); close to crossing, and when the points are
     * interior, the exact common normal is used instead. */
    if (cp.interior && dist < NEAR_CROSSING_Q27) {
      (void)hycol_vec3_normalize_q30(cp.common_normal, n);
    } else {
      for (uint32_t k = 0; k < 3u; ++k) n[k] = unit[k];
    }
  } else {
    fallback_normal(a0, a1, b0, b1, n);
  }
  const int32_t ra = hycol_rescale_sat_s32(m->capsules[ia].radius, m->capsule_frac, HYCOL_Q_LENGTH_FRAC);
  const int32_t rb = hycol_rescale_sat_s32(m->capsules[ib].radius, m->capsule_frac, HYCOL_Q_LENGTH_FRAC);
  for (uint32_t k = 0; k < 3u; ++k) {
    witness_a[k] = hycol_sat_s32(s1[k] + hycol_shift_round_s64((int64_t)ra * n[k], 30u));
    witness_b[k] = hycol_sat_s32(s2[k] - hycol_shift_round_s64((int64_t)rb * n[k], 30u));
  }
  return hycol_sat_s32((int64_t)dist - ra - rb);
}

static void evaluate_capsule_pairs(const hycol_model_q* m, hycol_data_q* d, int32_t d0) {
  for (uint32_t i = 0; i < m->capsule_pair_count; ++i) {
    int32_t bound = 0;
    d->culled[i] = sphere_bound(m, d, i, &bound) && bound > d0 ? 1u : 0u;
    d->distance[i] = d->culled[i] ? bound : capsule_pair(m, d, i, d->witness_a[i], d->witness_b[i], d->normal[i]);
  }
}

static int32_t joint_space_pair(const hycol_model_q* m, hycol_data_q* d, uint32_t index, const int32_t* q) {
  const hycol_joint_space_pair_q* p = &m->joint_space_pairs[index];
  /* The network sees x = sign q: cos x = cos q, sin x = sign sin q (no
   * negation of the angle, which could be INT32_MIN). */
  hycol_q30_t features[2u * HYCOL_MLP_MAX_JOINTS];
  for (uint32_t k = 0; k < p->joint_count; ++k) {
    hycol_q30_t s, c;
    hycol_sincos_q30(q[p->joints[k]], &s, &c);
    features[k] = c;
    features[p->joint_count + k] = p->signs[k] < 0 ? -s : s;
  }
  int32_t value, gradient[HYCOL_MLP_MAX_JOINTS];
  const int32_t rc = mlp_q_evaluate(&m->networks[p->network], features, &value, gradient);
  if (rc != HYCOL_OK) return rc;
  const int32_t offset = hycol_rescale_sat_s32(p->offset, m->offset_frac, HYCOL_Q_DISTANCE_FRAC);
  d->distance[m->capsule_pair_count + index] = hycol_sub_sat_s32(value, offset);
  for (uint32_t k = 0; k < p->joint_count; ++k)
    d->gradient[index][k] = p->signs[k] < 0 ? hycol_neg_sat_s32(gradient[k]) : gradient[k];
  return HYCOL_OK;
}

/* True when `frame` is on the path from `other` to the root: a joint that
 * moves both capsules moves them rigidly together and adds nothing. */
static int on_path(const hycol_model_q* m, uint32_t frame, uint32_t other) {
  for (uint32_t depth = 0; other != HYCOL_ROOT_FRAME && depth < HYCOL_MAX_DEPTH; ++depth) {
    if (other == frame) return 1;
    other = m->frames[other].parent;
  }
  return 0;
}

/* row[j] += sign n . (axis_j x (point - origin_j)) (Q27) over the joints
 * moving `frame` and not `other`, as (n x axis_j) . lever: n x axis is
 * <= 2 2^60 before rounding, clamped to ±1 (unit vectors), the lever is
 * clamped to ±16 m (only a corrupt table reaches it), so the dot product is
 * <= 3 2^30 2^31 < 2^63; each term is <= 2^33 in Q27 and the sum of at most
 * 2 HYCOL_MAX_DEPTH terms stays far inside int64. */
static void add_point_terms(const hycol_model_q* m, const hycol_data_q* d, uint32_t frame, uint32_t other,
                            const int32_t* point, const int32_t* n, int32_t sign, int64_t* row) {
  for (uint32_t depth = 0; frame != HYCOL_ROOT_FRAME && depth < HYCOL_MAX_DEPTH; ++depth) {
    if (!on_path(m, frame, other)) {
      const int32_t* axis = d->frame_axis[frame];
      const int64_t na[3] = {(int64_t)n[1] * axis[2] - (int64_t)n[2] * axis[1],
                             (int64_t)n[2] * axis[0] - (int64_t)n[0] * axis[2],
                             (int64_t)n[0] * axis[1] - (int64_t)n[1] * axis[0]};
      int64_t moment = 0;
      for (uint32_t k = 0; k < 3u; ++k) {
        const int64_t lever = hycol_clamp_s64((int64_t)point[k] - d->frame_p[frame][k], -INT32_MAX, INT32_MAX);
        moment += (int64_t)clamp_unit(hycol_shift_round_s64(na[k], 30u)) * lever;
      }
      const int64_t term = hycol_shift_round_s64(moment, 30u); /* Q57 -> Q27 */
      row[m->frames[frame].joint] += sign < 0 ? -term : term;
    }
    frame = m->frames[frame].parent;
  }
}

static void jacobian_row(const hycol_model_q* m, const hycol_data_q* d, uint32_t pair, int32_t* row) {
  int64_t sum[HYCOL_MAX_JOINTS];
  for (uint32_t j = 0; j < m->joint_count; ++j) sum[j] = 0;
  if (pair < m->capsule_pair_count) {
    const hycol_capsule_pair* cp = &m->capsule_pairs[pair];
    const uint32_t frame_a = m->capsules[cp->capsule_a].frame, frame_b = m->capsules[cp->capsule_b].frame;
    int32_t witness_a[3], witness_b[3], normal[3];
    const int32_t *wa = d->witness_a[pair], *wb = d->witness_b[pair], *n = d->normal[pair];
    if (d->culled[pair]) { /* culled: no witness points yet */
      (void)capsule_pair(m, d, pair, witness_a, witness_b, normal);
      wa = witness_a;
      wb = witness_b;
      n = normal;
    }
    add_point_terms(m, d, frame_b, frame_a, wb, n, 1, sum);
    add_point_terms(m, d, frame_a, frame_b, wa, n, -1, sum);
  } else {
    const uint32_t index = pair - m->capsule_pair_count;
    const hycol_joint_space_pair_q* p = &m->joint_space_pairs[index];
    for (uint32_t k = 0; k < p->joint_count; ++k) sum[p->joints[k]] += d->gradient[index][k];
  }
  for (uint32_t j = 0; j < m->joint_count; ++j) row[j] = hycol_sat_s32(sum[j]);
}

int32_t hycol_pair_jacobian_q(const hycol_model_q* m, const hycol_data_q* d, uint32_t pair, int32_t* row) {
  if (m == 0 || d == 0 || row == 0) return HYCOL_ERROR_ARGUMENT;
  if (d->validated != m && !tables_ok(m)) return HYCOL_ERROR_MODEL;
  if (pair >= (uint32_t)m->capsule_pair_count + m->joint_space_pair_count) return HYCOL_ERROR_ARGUMENT;
  jacobian_row(m, d, pair, row);
  return HYCOL_OK;
}

/* ------------------------------------------------------------ evaluation */

static int32_t fail(hycol_data_q* d, int32_t code) {
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    d->tau[j] = 0;
    d->clearance[j] = 0;
    d->away[j] = 0;
  }
  d->active_count = 0u;
  d->saturated = 0u;
  d->faults[-code] += 1u;
  return code;
}

/* The clearance of hycol_data_f32: d / d0 clamped into [0, 1], in Q30. */
#define CLEARANCE_ONE (1 << 30)
#define CLEARANCE_MIN_ROW ((int32_t)(HYCOL_CLEARANCE_MIN_JACOBIAN * (float)(1 << HYCOL_Q_DISTANCE_FRAC))) /* Q27 */
static int32_t clearance_share(int32_t distance, int32_t d0) {
  if (d0 <= 0 || distance <= 0) return 0;
  if (distance >= d0) return CLEARANCE_ONE;
  return (int32_t)(((int64_t)distance << 30) / d0);
}

/* f = -ke (d - d0) - kv ḋ in Q20 (N or N·m), from d - d0 in Q27 and ḋ in
 * Q47 (Q27 row times Q20 velocity); 128-bit products, saturated to int64. */
static int64_t pair_force(const hycol_gains_q* g, int64_t penetration_q27, int64_t rate_q47) {
  const int64_t spring = hycol_i128_shift_round_sat_s64(hycol_i128_mul_s64(g->ke, penetration_q27),
                                                        (uint32_t)g->ke_frac + HYCOL_Q_DISTANCE_FRAC - FORCE_FRAC);
  const int64_t damper = hycol_i128_shift_round_sat_s64(
      hycol_i128_mul_s64(g->kv, rate_q47),
      (uint32_t)g->kv_frac + HYCOL_Q_DISTANCE_FRAC + HYCOL_Q_VELOCITY_FRAC - FORCE_FRAC);
  return hycol_sub_sat_s64(hycol_sub_sat_s64(0, spring), damper);
}

int32_t hycol_evaluate_q(const hycol_model_q* m, hycol_data_q* d, const int32_t* q, const int32_t* v) {
  if (d == 0) return HYCOL_ERROR_ARGUMENT;
  if (m == 0 || q == 0) return fail(d, HYCOL_ERROR_ARGUMENT);
  /* The tables are checked before anything is written, so that an error
   * leaves every distance as it was. */
  if (d->validated != m) {
    if (!tables_ok(m)) return fail(d, HYCOL_ERROR_MODEL);
    d->validated = m;
  }
  /* Every int32 is a valid Q27 angle (±16 rad); velocities are bounded. */
  for (uint32_t j = 0; v != 0 && j < m->joint_count; ++j)
    if (v[j] > MAX_ABS_V_Q20 || v[j] < -MAX_ABS_V_Q20) return fail(d, HYCOL_ERROR_INPUT);

  const int32_t d0_capsule = hycol_rescale_sat_s32(m->capsule_gains.d0, m->capsule_gains.d0_frac, HYCOL_Q_DISTANCE_FRAC);
  const int32_t d0_joint_space =
      hycol_rescale_sat_s32(m->joint_space_gains.d0, m->joint_space_gains.d0_frac, HYCOL_Q_DISTANCE_FRAC);
  forward_kinematics(m, d, q);
  place_capsules(m, d);
  evaluate_capsule_pairs(m, d, d0_capsule);
  for (uint32_t i = 0; i < m->joint_space_pair_count; ++i) {
    const int32_t rc = joint_space_pair(m, d, i, q);
    if (rc != HYCOL_OK) return fail(d, rc);
  }

  int64_t tau[HYCOL_MAX_JOINTS]; /* Q20, saturating sums */
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    tau[j] = 0;
    d->clearance[j] = CLEARANCE_ONE;
    d->away[j] = 0;
  }
  const uint32_t pairs = (uint32_t)m->capsule_pair_count + m->joint_space_pair_count;
  uint8_t active_count = 0u;
  for (uint32_t i = 0; i < pairs; ++i) {
    const int is_capsule = i < m->capsule_pair_count;
    const hycol_gains_q* g = is_capsule ? &m->capsule_gains : &m->joint_space_gains;
    const int32_t d0 = is_capsule ? d0_capsule : d0_joint_space;
    const int32_t distance = d->distance[i];
    if (!(distance < d0)) continue;
    d->active[active_count++] = (uint8_t)i;
    int32_t row[HYCOL_MAX_JOINTS];
    jacobian_row(m, d, i, row);
    int64_t rate = 0; /* Q47: each |row v| < 2^31 2^30, saturating over the joints */
    if (v != 0)
      for (uint32_t j = 0; j < m->joint_count; ++j) rate = hycol_add_sat_s64(rate, (int64_t)row[j] * v[j]);
    const int64_t force = pair_force(g, (int64_t)distance - d0, rate);
    const int32_t share = clearance_share(distance, d0);
    for (uint32_t j = 0; j < m->joint_count; ++j) {
      tau[j] = hycol_add_sat_s64(
          tau[j], hycol_i128_shift_round_sat_s64(hycol_i128_mul_s64(row[j], force), HYCOL_Q_DISTANCE_FRAC));
      if ((row[j] > CLEARANCE_MIN_ROW || row[j] < -CLEARANCE_MIN_ROW) && share < d->clearance[j]) {
        d->clearance[j] = share;
        d->away[j] = row[j] > 0 ? 1 : -1;
      }
    }
  }
  uint32_t saturated = 0u;
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    const int64_t limit = hycol_rescale_s64(m->torque_limit[j], m->torque_limit_frac, HYCOL_Q_TORQUE_FRAC);
    if (tau[j] > limit) {
      tau[j] = limit;
      saturated |= 1u << j;
    } else if (tau[j] < -limit) {
      tau[j] = -limit;
      saturated |= 1u << j;
    }
  }
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) d->tau[j] = j < m->joint_count ? hycol_sat_s32(tau[j]) : 0;
  d->active_count = active_count;
  d->saturated = saturated;
  return HYCOL_OK;
}
