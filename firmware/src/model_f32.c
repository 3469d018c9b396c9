/* The hybrid model in float: FK, capsule pairs, joint-space pairs, safety
 * torque. See hycol/model.h for the conventions; the capsule code mirrors
 * host/include/hycol/capsule_distance_impl.hpp branch for branch. */
#include <float.h>
#include <math.h>

#include "hycol/crc_stream.h"
#include "hycol/fast_math_f32.h"
#include "hycol/model.h"
#include "mlp_f32_checked.h"

/* ------------------------------------------------------------ checking */

static uint32_t crc_f32s(uint32_t crc, const float* v, uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) crc = crc_f32(crc, v[i]);
  return crc;
}

static uint32_t crc_gains(uint32_t crc, const hycol_gains_f32* g) {
  crc = crc_f32(crc, g->d0);
  crc = crc_f32(crc, g->ke);
  return crc_f32(crc, g->kv);
}

uint32_t hycol_model_f32_crc32(const hycol_model_f32* m) {
  if (m == 0) return 0u;
  uint32_t crc = 0u;
  crc = crc_u8(crc, m->joint_count);
  crc = crc_u8(crc, m->frame_count);
  crc = crc_u8(crc, m->capsule_count);
  crc = crc_u8(crc, m->capsule_pair_count);
  crc = crc_u8(crc, m->network_count);
  crc = crc_u8(crc, m->joint_space_pair_count);
  for (uint32_t i = 0; m->frames != 0 && i < m->frame_count && i < HYCOL_MAX_FRAMES; ++i) {
    const hycol_frame_f32* f = &m->frames[i];
    crc = crc_u8(crc, f->parent);
    crc = crc_u8(crc, f->joint);
    crc = crc_f32s(crc, f->origin, 3u);
    crc = crc_f32s(crc, f->a, 9u);
    crc = crc_f32s(crc, f->b, 9u);
    crc = crc_f32s(crc, f->c, 9u);
    crc = crc_f32s(crc, f->axis, 3u);
  }
  for (uint32_t i = 0; m->capsules != 0 && i < m->capsule_count && i < HYCOL_MAX_CAPSULES; ++i) {
    const hycol_capsule_f32* c = &m->capsules[i];
    crc = crc_u8(crc, c->frame);
    crc = crc_f32s(crc, c->a, 3u);
    crc = crc_f32s(crc, c->b, 3u);
    crc = crc_f32(crc, c->radius);
  }
  for (uint32_t i = 0; m->capsule_pairs != 0 && i < m->capsule_pair_count && i < HYCOL_MAX_CAPSULE_PAIRS; ++i) {
    crc = crc_u8(crc, m->capsule_pairs[i].capsule_a);
    crc = crc_u8(crc, m->capsule_pairs[i].capsule_b);
  }
  for (uint32_t i = 0; m->networks != 0 && i < m->network_count && i < HYCOL_MAX_NETWORKS; ++i) {
    const hycol_mlp_f32* n = &m->networks[i];
    crc = crc_u8(crc, n->layer_count);
    for (uint32_t l = 0; l < n->layer_count && l < HYCOL_MLP_MAX_LAYERS; ++l) crc = crc_u16(crc, n->sizes[l]);
    if (n->parameters != 0) crc = crc_f32s(crc, n->parameters, hycol_mlp_parameter_count(n));
  }
  for (uint32_t i = 0; m->joint_space_pairs != 0 && i < m->joint_space_pair_count && i < HYCOL_MAX_JOINT_SPACE_PAIRS;
       ++i) {
    const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[i];
    crc = crc_u8(crc, p->network);
    crc = crc_u8(crc, p->joint_count);
    for (uint32_t k = 0; k < p->joint_count && k < HYCOL_MLP_MAX_JOINTS; ++k) crc = crc_u8(crc, p->joints[k]);
    for (uint32_t k = 0; k < p->joint_count && k < HYCOL_MLP_MAX_JOINTS; ++k) crc = crc_u8(crc, (uint8_t)p->signs[k]);
    crc = crc_f32(crc, p->offset);
  }
  crc = crc_gains(crc, &m->capsule_gains);
  crc = crc_gains(crc, &m->joint_space_gains);
  const uint32_t joints = m->joint_count <= HYCOL_MAX_JOINTS ? m->joint_count : HYCOL_MAX_JOINTS;
  if (m->torque_limit != 0) crc = crc_f32s(crc, m->torque_limit, joints);
  for (uint32_t i = 0; m->joint_names != 0 && i < joints; ++i) crc = crc_string(crc, m->joint_names[i]);
  uint32_t pairs = (uint32_t)m->capsule_pair_count + m->joint_space_pair_count;
  if (pairs > HYCOL_MAX_PAIRS) pairs = HYCOL_MAX_PAIRS;
  for (uint32_t i = 0; m->pair_names != 0 && i < pairs; ++i) crc = crc_string(crc, m->pair_names[i]);
  return crc;
}

static int finite_nonnegative(float x) { return isfinite(x) && x >= 0.0f; }

static int frame_depth_ok(const hycol_model_f32* m, uint32_t frame) {
  uint32_t depth = 0;
  while (frame != HYCOL_ROOT_FRAME) {
    if (++depth > HYCOL_MAX_DEPTH) return 0;
    frame = m->frames[frame].parent;
  }
  return 1;
}

/* Every count, index and value the evaluation relies on: run by the check
 * and by the first evaluation with a model (data->validated), so that tables
 * that were never checked give HYCOL_ERROR_MODEL and never an out-of-bounds
 * access. */
static int tables_ok(const hycol_model_f32* m) {
  if (m->joint_count < 1u || m->joint_count > HYCOL_MAX_JOINTS || m->frame_count > HYCOL_MAX_FRAMES ||
      m->capsule_count > HYCOL_MAX_CAPSULES || m->capsule_pair_count > HYCOL_MAX_CAPSULE_PAIRS ||
      m->network_count > HYCOL_MAX_NETWORKS || m->joint_space_pair_count > HYCOL_MAX_JOINT_SPACE_PAIRS)
    return 0;
  if (m->joint_names == 0 || m->pair_names == 0 || m->torque_limit == 0) return 0;
  if ((m->frame_count > 0u && m->frames == 0) || (m->capsule_count > 0u && m->capsules == 0) ||
      (m->capsule_pair_count > 0u && m->capsule_pairs == 0) || (m->network_count > 0u && m->networks == 0) ||
      (m->joint_space_pair_count > 0u && m->joint_space_pairs == 0))
    return 0;
  for (uint32_t i = 0; i < m->frame_count; ++i) {
    const hycol_frame_f32* f = &m->frames[i];
    if ((f->parent != HYCOL_ROOT_FRAME && f->parent >= i) || f->joint >= m->joint_count) return 0;
    if (!frame_depth_ok(m, i)) return 0;
  }
  for (uint32_t i = 0; i < m->capsule_count; ++i) {
    const hycol_capsule_f32* c = &m->capsules[i];
    if (c->frame != HYCOL_ROOT_FRAME && c->frame >= m->frame_count) return 0;
    if (!finite_nonnegative(c->radius)) return 0;
  }
  for (uint32_t i = 0; i < m->capsule_pair_count; ++i)
    if (m->capsule_pairs[i].capsule_a >= m->capsule_count || m->capsule_pairs[i].capsule_b >= m->capsule_count)
      return 0;
  for (uint32_t i = 0; i < m->network_count; ++i)
    if (m->networks[i].parameters == 0 || hycol_mlp_parameter_count(&m->networks[i]) == 0u) return 0;
  for (uint32_t i = 0; i < m->joint_space_pair_count; ++i) {
    const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[i];
    if (p->network >= m->network_count) return 0;
    if (p->joint_count < 1u || p->joint_count > HYCOL_MLP_MAX_JOINTS ||
        m->networks[p->network].sizes[0] != 2u * p->joint_count)
      return 0;
    for (uint32_t k = 0; k < p->joint_count; ++k)
      if (p->joints[k] >= m->joint_count || (p->signs[k] != 1 && p->signs[k] != -1)) return 0;
    if (!isfinite(p->offset)) return 0;
  }
  const hycol_gains_f32* gains[2] = {&m->capsule_gains, &m->joint_space_gains};
  for (uint32_t i = 0; i < 2u; ++i)
    /* d0 of any sign (below zero only overlaps activate; the generator
     * writes positive ones), gains not negative. */
    if (!isfinite(gains[i]->d0) || !finite_nonnegative(gains[i]->ke) || !finite_nonnegative(gains[i]->kv))
      return 0;
  for (uint32_t j = 0; j < m->joint_count; ++j)
    if (!(isfinite(m->torque_limit[j]) && m->torque_limit[j] > 0.0f)) return 0;
  return 1;
}

int32_t hycol_model_f32_check(const hycol_model_f32* m) {
  if (m == 0 || m->info == 0) return HYCOL_ERROR_ARGUMENT;
  if (!tables_ok(m)) return HYCOL_ERROR_MODEL;
  if (hycol_model_f32_crc32(m) != m->info->crc32_f32) return HYCOL_ERROR_CHECKSUM;
  return HYCOL_OK;
}

void hycol_data_f32_init(hycol_data_f32* data) {
  if (data == 0) return;
  memset(data, 0, sizeof *data);
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) data->clearance[j] = 1.0f;
}

/* ------------------------------------------------------------ geometry */

static float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const float* a, const float* b, float* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

static float clamp01(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }

/* R v + p with R row-major. */
static void transform(const float* r, const float* p, const float* v, float* out) {
  for (uint32_t i = 0; i < 3u; ++i) out[i] = r[3u * i] * v[0] + r[3u * i + 1u] * v[1] + r[3u * i + 2u] * v[2] + p[i];
}

/* Each joint's sine and cosine once: FK and the networks' features share them. */
static void forward_kinematics(const hycol_model_f32* m, hycol_data_f32* d, const float* q) {
  for (uint32_t j = 0; j < m->joint_count; ++j) hycol_sincosf(q[j], &d->joint_sin[j], &d->joint_cos[j]);
  if (m->forward_kinematics != 0) {
    m->forward_kinematics(d->joint_sin, d->joint_cos, d->frame_r, d->frame_p, d->frame_axis, d->frame_moment);
    return;
  }
  for (uint32_t i = 0; i < m->frame_count; ++i) {
    const hycol_frame_f32* f = &m->frames[i];
    const float s = d->joint_sin[f->joint], c = d->joint_cos[f->joint];
    const float one_minus_c = 1.0f - c;
    float local[9];
    for (uint32_t k = 0; k < 9u; ++k) local[k] = f->a[k] + s * f->b[k] + one_minus_c * f->c[k];
    float* r = d->frame_r[i];
    float* p = d->frame_p[i];
    if (f->parent == HYCOL_ROOT_FRAME) {
      for (uint32_t k = 0; k < 9u; ++k) r[k] = local[k];
      for (uint32_t k = 0; k < 3u; ++k) p[k] = f->origin[k];
    } else {
      const float* rp = d->frame_r[f->parent];
      const float* pp = d->frame_p[f->parent];
      for (uint32_t row = 0; row < 3u; ++row) {
        const float r0 = rp[3u * row], r1 = rp[3u * row + 1u], r2 = rp[3u * row + 2u];
        r[3u * row] = r0 * local[0] + r1 * local[3] + r2 * local[6];
        r[3u * row + 1u] = r0 * local[1] + r1 * local[4] + r2 * local[7];
        r[3u * row + 2u] = r0 * local[2] + r1 * local[5] + r2 * local[8];
        p[row] = r0 * f->origin[0] + r1 * f->origin[1] + r2 * f->origin[2] + pp[row];
      }
    }
    float* z = d->frame_axis[i];
    for (uint32_t row = 0; row < 3u; ++row)
      z[row] = r[3u * row] * f->axis[0] + r[3u * row + 1u] * f->axis[1] + r[3u * row + 2u] * f->axis[2];
    cross3(p, z, d->frame_moment[i]);
  }
}

static void place_capsules(const hycol_model_f32* m, hycol_data_f32* d) {
  for (uint32_t i = 0; i < m->capsule_count; ++i) {
    const hycol_capsule_f32* c = &m->capsules[i];
    float b[3];
    if (c->frame == HYCOL_ROOT_FRAME) {
      for (uint32_t k = 0; k < 3u; ++k) {
        d->capsule_a[i][k] = c->a[k];
        b[k] = c->b[k];
      }
    } else {
      transform(d->frame_r[c->frame], d->frame_p[c->frame], c->a, d->capsule_a[i]);
      transform(d->frame_r[c->frame], d->frame_p[c->frame], c->b, b);
    }
    for (uint32_t k = 0; k < 3u; ++k) d->capsule_axis[i][k] = b[k] - d->capsule_a[i][k];
    d->capsule_length2[i] = dot3(d->capsule_axis[i], d->capsule_axis[i]);
    for (uint32_t k = 0; k < 3u; ++k) d->capsule_center[i][k] = d->capsule_a[i][k] + 0.5f * d->capsule_axis[i][k];
    d->capsule_reach[i] = 0.5f * sqrtf(d->capsule_length2[i]) + c->radius;
  }
}

/* The broad phase: every point of a capsule lies within its reach of its
 * centre, so |c_b - c_a| - reach_a - reach_b never exceeds the capsules'
 * distance. When that bound already clears d0 the pair cannot be active and
 * the exact distance (~10x the instructions) is skipped; the bound stands in
 * for it. */
static float sphere_bound(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t pair) {
  const uint32_t ia = m->capsule_pairs[pair].capsule_a, ib = m->capsule_pairs[pair].capsule_b;
  float between[3];
  for (uint32_t k = 0; k < 3u; ++k) between[k] = d->capsule_center[ib][k] - d->capsule_center[ia][k];
  return sqrtf(dot3(between, between)) - (d->capsule_reach[ia] + d->capsule_reach[ib]);
}

/* Squared-length floor under which a segment is a point: sqrt(FLT_MIN) / FLT_EPSILON. */
#define TINY_SQUARED_LENGTH 9.0949470e-13f
#define SQRT_FLT_MIN 1.0842022e-19f

/* Closest points of segments p0 + t d1 and q0 + t d2, t in [0, 1], with
 * a = |d1|², e = |d2|² (see the host reference). */
static void closest_points(const float* p0, const float* d1, float a, const float* q0, const float* d2, float e,
                           float* s1, float* s2) {
  const float eps = FLT_EPSILON;
  const float parallel = 8.0f * eps;
  float r[3];
  for (uint32_t k = 0; k < 3u; ++k) r[k] = p0[k] - q0[k];
  const int point1 = a <= TINY_SQUARED_LENGTH || a <= eps * eps * e;
  const int point2 = e <= TINY_SQUARED_LENGTH || e <= eps * eps * a;
  float t1 = 0.0f, t2 = 0.0f;
  if (point1 && point2) {
    /* both points */
  } else if (point1) {
    t2 = clamp01(dot3(d2, r) / e);
  } else if (point2) {
    t1 = clamp01(-dot3(d1, r) / a);
  } else {
    const float b = dot3(d1, d2), c = dot3(d1, r), f = dot3(d2, r);
    float n[3];
    cross3(d1, d2, n);
    const float nn = dot3(n, n);
    if (nn > parallel * parallel * a * e) {
      const float minus_r[3] = {-r[0], -r[1], -r[2]};
      float x[3];
      cross3(minus_r, d2, x);
      t1 = clamp01(dot3(x, n) / nn);
      t2 = (b * t1 + f) / e;
      if (t2 < 0.0f) {
        t2 = 0.0f;
        t1 = clamp01(-c / a);
      } else if (t2 > 1.0f) {
        t2 = 1.0f;
        t1 = clamp01((b - c) / a);
      }
    } else {
      const float u0 = -c / a, u1 = (b - c) / a;
      const float lo = u0 < u1 ? u0 : u1, hi = u0 < u1 ? u1 : u0;
      const float from = lo > 0.0f ? lo : 0.0f, to = hi < 1.0f ? hi : 1.0f;
      t1 = clamp01((from + to) / 2.0f);
      t2 = clamp01((b * t1 + f) / e);
    }
  }
  for (uint32_t k = 0; k < 3u; ++k) {
    s1[k] = p0[k] + t1 * d1[k];
    s2[k] = q0[k] + t2 * d2[k];
  }
}

/* u x e_k / |u x e_k|, e_k the axis of the smallest |u_k|. */
static void perpendicular(const float* u, float* out) {
  uint32_t k = 0;
  if (fabsf(u[1]) < fabsf(u[k])) k = 1;
  if (fabsf(u[2]) < fabsf(u[k])) k = 2;
  float e[3] = {0.0f, 0.0f, 0.0f};
  e[k] = 1.0f;
  cross3(u, e, out);
  const float norm = sqrtf(dot3(out, out));
  for (uint32_t i = 0; i < 3u; ++i) out[i] /= norm;
}

static float max_abs3(const float* v, float m) {
  for (uint32_t k = 0; k < 3u; ++k) {
    const float x = fabsf(v[k]);
    m = x > m ? x : m;
  }
  return m;
}

/* Below this segment distance the normal may be rounding noise and the exact
 * test of the host reference (4 eps scale) is made; above it that test always
 * passes for capsules within +-200 m of the root (4 eps 200 m < 1e-4 m), so
 * the scale need not be computed on the common path. */
#define NORMAL_CHECK_DISTANCE 1e-4f

/* The exact distance of capsule pair `pair`, with its witness points and
 * normal (into the caller's arrays: the data's, or a culled pair's on demand). */
static float capsule_pair(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t pair, float* witness_a,
                          float* witness_b, float* n) {
  const uint32_t ia = m->capsule_pairs[pair].capsule_a, ib = m->capsule_pairs[pair].capsule_b;
  const float *a0 = d->capsule_a[ia], *d1 = d->capsule_axis[ia], *b0 = d->capsule_a[ib], *d2 = d->capsule_axis[ib];
  const float la = d->capsule_length2[ia], le = d->capsule_length2[ib];
  float s1[3], s2[3], diff[3];
  closest_points(a0, d1, la, b0, d2, le, s1, s2);
  for (uint32_t k = 0; k < 3u; ++k) diff[k] = s2[k] - s1[k];
  const float dist = sqrtf(dot3(diff, diff));
  int separated = dist > NORMAL_CHECK_DISTANCE;
  if (!separated) {
    float a1[3], b1[3];
    for (uint32_t k = 0; k < 3u; ++k) {
      a1[k] = a0[k] + d1[k];
      b1[k] = b0[k] + d2[k];
    }
    float scale = max_abs3(a0, 0.0f);
    scale = max_abs3(a1, scale);
    scale = max_abs3(b0, scale);
    scale = max_abs3(b1, scale);
    const float threshold = 4.0f * FLT_EPSILON * scale;
    separated = dist > (threshold > SQRT_FLT_MIN ? threshold : SQRT_FLT_MIN);
  }
  if (separated) {
    const float inverse = 1.0f / dist;
    for (uint32_t k = 0; k < 3u; ++k) n[k] = diff[k] * inverse;
  } else {
    float x[3];
    cross3(d1, d2, x);
    const float xx = dot3(x, x);
    if (la > TINY_SQUARED_LENGTH && le > TINY_SQUARED_LENGTH && xx > FLT_EPSILON * la * le) {
      const float norm = sqrtf(xx);
      for (uint32_t k = 0; k < 3u; ++k) n[k] = x[k] / norm;
    } else if (la > TINY_SQUARED_LENGTH) {
      perpendicular(d1, n);
    } else if (le > TINY_SQUARED_LENGTH) {
      perpendicular(d2, n);
    } else {
      n[0] = 1.0f;
      n[1] = 0.0f;
      n[2] = 0.0f;
    }
  }
  const float ra = m->capsules[ia].radius, rb = m->capsules[ib].radius;
  for (uint32_t k = 0; k < 3u; ++k) {
    witness_a[k] = s1[k] + ra * n[k];
    witness_b[k] = s2[k] - rb * n[k];
  }
  return dist - (ra + rb);
}

static void evaluate_capsule_pairs(const hycol_model_f32* m, hycol_data_f32* d) {
  const float d0 = m->capsule_gains.d0;
  for (uint32_t i = 0; i < m->capsule_pair_count; ++i) {
    const float bound = sphere_bound(m, d, i);
    d->culled[i] = bound > d0 ? 1u : 0u;
    d->distance[i] = d->culled[i] ? bound : capsule_pair(m, d, i, d->witness_a[i], d->witness_b[i], d->normal[i]);
  }
}

/* d̂(s ⊙ q_R) of a joint-space pair from the evaluation's shared sines and
 * cosines (sin(-q) = -sin q: the signs are exact), activations in scratch;
 * tables_ok has checked the network's shape. */
static int32_t network_forward(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t index,
                               hycol_mlp_f32_scratch* scratch, float* value) {
  const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[index];
  float* features = scratch->activation[0];
  for (uint32_t k = 0; k < p->joint_count; ++k) {
    features[k] = d->joint_cos[p->joints[k]];
    features[p->joint_count + k] = (float)p->signs[k] * d->joint_sin[p->joints[k]];
  }
  return hycol_mlp_f32_forward_checked(&m->networks[p->network], scratch, value);
}

/* ∂d/∂q_R (signs applied) from the scratch of network_forward. */
static int32_t network_gradient(const hycol_model_f32* m, uint32_t index, const hycol_mlp_f32_scratch* scratch,
                                float* gradient) {
  const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[index];
  float g[HYCOL_MLP_MAX_JOINTS];
  if (hycol_mlp_f32_gradient_checked(&m->networks[p->network], scratch, g) != HYCOL_MLP_OK) return HYCOL_ERROR_NUMERIC;
  for (uint32_t k = 0; k < p->joint_count; ++k) gradient[k] = (float)p->signs[k] * g[k];
  return HYCOL_OK;
}

/* d = d̂(s ⊙ q_R) - d_off; the gradient only when the pair is active (the
 * backward pass costs as much as the forward one), else on demand in
 * hycol_pair_jacobian_f32. */
static int32_t joint_space_pair(const hycol_model_f32* m, hycol_data_f32* d, uint32_t index) {
  const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[index];
  float value;
  hycol_mlp_f32_scratch scratch;
  const int32_t rc = network_forward(m, d, index, &scratch, &value);
  if (rc != HYCOL_MLP_OK) return rc == HYCOL_MLP_ERROR_INPUT ? HYCOL_ERROR_INPUT : HYCOL_ERROR_NUMERIC;
  const float distance = value - p->offset;
  d->distance[m->capsule_pair_count + index] = distance;
  if (!(distance < m->joint_space_gains.d0)) {
    for (uint32_t k = 0; k < p->joint_count; ++k) d->gradient[index][k] = 0.0f;
    return HYCOL_OK;
  }
  return network_gradient(m, index, &scratch, d->gradient[index]);
}

/* A Jacobian row as its non-zero terms: a capsule pair's joints are those
 * moving either frame (at most 2 HYCOL_MAX_DEPTH; a joint moving both appears
 * twice, with terms that cancel), a joint-space pair's are its inputs. */
typedef struct {
  uint32_t count;
  uint8_t joint[2u * HYCOL_MAX_DEPTH];
  float value[2u * HYCOL_MAX_DEPTH];
} sparse_row;

/* sign * n . (z_j x (point - o_j)) for the joints moving `frame`; with
 * m = point x n that is sign * (z_j . m + n . (o_j x z_j)), o_j x z_j from FK. */
static void add_point_terms(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t frame, const float* point,
                            const float* n, float sign, sparse_row* row) {
  float moment[3];
  cross3(point, n, moment);
  for (uint32_t depth = 0; frame != HYCOL_ROOT_FRAME && depth < HYCOL_MAX_DEPTH; ++depth) {
    const float* z = d->frame_axis[frame];
    const float* w = d->frame_moment[frame];
    row->joint[row->count] = m->frames[frame].joint;
    row->value[row->count] = sign * (dot3(z, moment) + dot3(n, w));
    ++row->count;
    frame = m->frames[frame].parent;
  }
}

static void capsule_terms(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t pair, const float* witness_a,
                          const float* witness_b, const float* n, sparse_row* row) {
  const hycol_capsule_pair* cp = &m->capsule_pairs[pair];
  row->count = 0u;
  add_point_terms(m, d, m->capsules[cp->capsule_b].frame, witness_b, n, 1.0f, row);
  add_point_terms(m, d, m->capsules[cp->capsule_a].frame, witness_a, n, -1.0f, row);
}

static void jacobian_terms(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t pair, sparse_row* row) {
  row->count = 0u;
  if (pair < m->capsule_pair_count) {
    capsule_terms(m, d, pair, d->witness_a[pair], d->witness_b[pair], d->normal[pair], row);
  } else {
    const uint32_t index = pair - m->capsule_pair_count;
    const hycol_joint_space_pair_f32* p = &m->joint_space_pairs[index];
    for (uint32_t k = 0; k < p->joint_count; ++k) {
      row->joint[k] = p->joints[k];
      row->value[k] = d->gradient[index][k];
    }
    row->count = p->joint_count;
  }
}

/* An inactive joint-space pair's gradient, from the sines and cosines of the last evaluation. */
static int32_t joint_space_gradient(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t index,
                                    float* gradient) {
  float value;
  hycol_mlp_f32_scratch scratch;
  if (network_forward(m, d, index, &scratch, &value) != HYCOL_MLP_OK) return HYCOL_ERROR_NUMERIC;
  return network_gradient(m, index, &scratch, gradient);
}

int32_t hycol_pair_jacobian_f32(const hycol_model_f32* m, const hycol_data_f32* d, uint32_t pair, float* row) {
  if (m == 0 || d == 0 || row == 0) return HYCOL_ERROR_ARGUMENT;
  if (d->validated != m && !tables_ok(m)) return HYCOL_ERROR_MODEL;
  if (pair >= (uint32_t)m->capsule_pair_count + m->joint_space_pair_count) return HYCOL_ERROR_ARGUMENT;
  sparse_row terms;
  if (pair < m->capsule_pair_count && d->culled[pair]) { /* culled: no witness points yet */
    float witness_a[3], witness_b[3], n[3];
    (void)capsule_pair(m, d, pair, witness_a, witness_b, n);
    capsule_terms(m, d, pair, witness_a, witness_b, n, &terms);
  } else {
    jacobian_terms(m, d, pair, &terms);
  }
  if (pair >= m->capsule_pair_count &&
      !(d->distance[pair] < m->joint_space_gains.d0)) { /* inactive: no gradient yet */
    const int32_t rc = joint_space_gradient(m, d, pair - m->capsule_pair_count, terms.value);
    if (rc != HYCOL_OK) return rc;
  }
  for (uint32_t j = 0; j < m->joint_count && j < HYCOL_MAX_JOINTS; ++j) row[j] = 0.0f;
  for (uint32_t k = 0; k < terms.count; ++k) row[terms.joint[k]] += terms.value[k];
  return HYCOL_OK;
}

/* ------------------------------------------------------------ evaluation */

static int32_t fail(hycol_data_f32* d, int32_t code) {
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) {
    d->tau[j] = 0.0f;
    d->clearance[j] = 0.0f;
    d->away[j] = 0.0f;
  }
  d->active_count = 0u;
  d->saturated = 0u;
  d->faults[-code] += 1u;
  return code;
}

int32_t hycol_evaluate_f32(const hycol_model_f32* m, hycol_data_f32* d, const float* q, const float* v) {
  if (d == 0) return HYCOL_ERROR_ARGUMENT;
  if (m == 0 || q == 0) return fail(d, HYCOL_ERROR_ARGUMENT);
  if (d->validated != m) {
    if (!tables_ok(m)) return fail(d, HYCOL_ERROR_MODEL);
    d->validated = m;
  }
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    if (!(q[j] >= -HYCOL_MAX_ABS_Q && q[j] <= HYCOL_MAX_ABS_Q)) return fail(d, HYCOL_ERROR_INPUT);
    if (v != 0 && !(v[j] >= -HYCOL_MAX_ABS_V && v[j] <= HYCOL_MAX_ABS_V)) return fail(d, HYCOL_ERROR_INPUT);
  }

  for (uint32_t j = 0; j < m->joint_count; ++j) d->q[j] = q[j];
  forward_kinematics(m, d, q);
  place_capsules(m, d);
  evaluate_capsule_pairs(m, d);
  for (uint32_t i = 0; i < m->joint_space_pair_count; ++i) {
    const int32_t rc = joint_space_pair(m, d, i);
    if (rc != HYCOL_OK) return fail(d, rc);
  }

  /* tau is kept local until it is known finite; clearance and away go
   * straight to the data (an error later resets them with fail()). */
  float tau[HYCOL_MAX_JOINTS];
  float* clearance = d->clearance;
  float* away = d->away;
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    tau[j] = 0.0f;
    clearance[j] = 1.0f;
    away[j] = 0.0f;
  }
  const uint32_t pairs = (uint32_t)m->capsule_pair_count + m->joint_space_pair_count;
  uint8_t active_count = 0u;
  for (uint32_t i = 0; i < pairs; ++i) {
    const hycol_gains_f32* g = i < m->capsule_pair_count ? &m->capsule_gains : &m->joint_space_gains;
    const float distance = d->distance[i];
    if (!isfinite(distance)) return fail(d, HYCOL_ERROR_NUMERIC);
    if (!(distance < g->d0)) continue;
    d->active[active_count++] = (uint8_t)i;
    sparse_row row;
    jacobian_terms(m, d, i, &row);
    float rate = 0.0f;
    if (v != 0)
      for (uint32_t k = 0; k < row.count; ++k) rate += row.value[k] * v[row.joint[k]];
    const float force = -g->ke * (distance - g->d0) - g->kv * rate;
    const float share = g->d0 > 0.0f ? clamp01(distance / g->d0) : 0.0f;
    for (uint32_t k = 0; k < row.count; ++k) {
      const uint32_t jk = row.joint[k];
      const float jv = row.value[k];
      tau[jk] += jv * force;
      if (fabsf(jv) > HYCOL_CLEARANCE_MIN_JACOBIAN && share < clearance[jk]) {
        clearance[jk] = share;
        away[jk] = jv > 0.0f ? 1.0f : -1.0f;
      }
    }
  }
  uint32_t saturated = 0u;
  for (uint32_t j = 0; j < m->joint_count; ++j) {
    if (!isfinite(tau[j])) return fail(d, HYCOL_ERROR_NUMERIC);
    const float limit = m->torque_limit[j];
    if (tau[j] > limit) {
      tau[j] = limit;
      saturated |= 1u << j;
    } else if (tau[j] < -limit) {
      tau[j] = -limit;
      saturated |= 1u << j;
    }
  }
  for (uint32_t j = 0; j < HYCOL_MAX_JOINTS; ++j) d->tau[j] = j < m->joint_count ? tau[j] : 0.0f;
  d->active_count = active_count;
  d->saturated = saturated;
  return HYCOL_OK;
}
