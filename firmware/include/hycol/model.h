/* hycol firmware model: the hybrid self-collision model evaluated on the MCU.
 *
 * A model is constant tables written by `hycol generate` (generated/<name>/):
 * the kinematic frames the pairs need, the capsules, the capsule pairs, the
 * joint-space networks and pairs, the safety gains and the torque limits. It
 * exists twice, as float (hycol_model_f32, Cortex-M4F and hosts) and as fixed
 * point (hycol_model_q, Cortex-M3: no floating point, no libm). The scratch
 * state of one evaluation lives in a caller-owned hycol_data_f32 /
 * hycol_data_q (model constant, data scratch, as in Pinocchio).
 *
 * One evaluation, for joint positions q and velocities v (actuated order):
 *   1. FK of every frame (one per moving body the pairs need).
 *   2. Every capsule pair: first the broad phase, the bounding spheres
 *      (centre (a + b) / 2, radius |b - a| / 2 + r): when their distance
 *      already exceeds d0 the pair cannot be active and that distance, a
 *      lower bound of the capsules', is its d (data->culled[pair] = 1);
 *      otherwise the exact distance d (m) and witness points p_a, p_b (world).
 *      Below d0 every d is exact.
 *   3. Every joint-space pair: d = d̂(s ⊙ q_R) - d_off (rad), d̂ the pair's
 *      network, s its mirror signs, q_R its input joints; its gradient when
 *      the pair is active (the float path computes inactive pairs' rows on
 *      demand in hycol_pair_jacobian_f32).
 *   4. Safety torque: for every pair with d < d0 (its class's threshold),
 *      J = ∂d/∂q, ḋ = J v, f = -ke (d - d0) - kv ḋ, τ += Jᵀ f; then every τ_j is
 *      saturated to ±torque_limit[j]. The pairs that took part are listed in
 *      data->active (telemetry: which pair tripped).
 *   5. Per joint, its clearance: the smallest d / d0 (clamped to [0, 1]; 0
 *      when d0 <= 0) of the active pairs whose J involves the joint
 *      (|J_j| > HYCOL_CLEARANCE_MIN_JACOBIAN: an entry that is zero but for
 *      rounding moves nothing, and its sign is noise), 1 when none does, and
 *      the direction of that pair's J_j (away: the sign of q_j that
 *      increases its distance). The gateway scales down the relayed
 *      stiffness of a joint pulled into that pair by it (docs/gateway.md).
 *
 * Pair order: capsule pairs first (index 0..capsule_pair_count-1), then the
 * joint-space pairs; pair_names[] follows the same order ("LINK_A|LINK_B").
 *
 * Conventions of a capsule pair (as host/include/hycol/capsule_distance.hpp):
 * n is the unit vector from capsule a's segment point to capsule b's,
 * d = |s_b - s_a| - (r_a + r_b), J = nᵀ (J_{p_b} - J_{p_a}).
 *
 * Every function checks its arguments and returns HYCOL_OK or a named
 * negative code. The first evaluation with a model (and the first after the
 * data is used with another one) validates every count and index of its
 * tables (not their CRC) and remembers them in data->validated; the tables
 * are const and must not change afterwards. So the 10 kHz path pays one
 * pointer comparison, and unchecked tables still give HYCOL_ERROR_MODEL
 * rather than an out-of-bounds access. On any error of an evaluation the
 * outputs are safe: τ is zero, the active list is empty and the error is
 * counted in data->faults; the distances and witness points are not valid
 * (the fixed path leaves them as they were, the float path may have updated
 * some). hycol_pair_jacobian_* take the data read-only: their errors are
 * returned, not counted, and the row is then not written. No heap, no
 * recursion, every loop bounded by the limits below.
 */
#ifndef HYCOL_MODEL_H
#define HYCOL_MODEL_H

#include <stdint.h>

#include "hycol/mlp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Capacities of the scratch state (hycol_data_*), compile-time: they size
 * its RAM (Solo-12 needs 12 joints, 12 frames, 16 capsules and 48 capsule
 * pairs since its base is covered by 4 capsules (#9: the triage's covers stay
 * within these two), 1 network, 4 joint-space pairs). */
#define HYCOL_MAX_JOINTS 16
#define HYCOL_MAX_FRAMES 16
#define HYCOL_MAX_DEPTH 8 /* frames on the path from the root to any frame */
#define HYCOL_MAX_CAPSULES 16
#define HYCOL_MAX_CAPSULE_PAIRS 48
#define HYCOL_MAX_NETWORKS 8
#define HYCOL_MAX_JOINT_SPACE_PAIRS 16
#define HYCOL_MAX_PAIRS (HYCOL_MAX_CAPSULE_PAIRS + HYCOL_MAX_JOINT_SPACE_PAIRS)
#define HYCOL_ROOT_FRAME 255u /* frame index of the root body (the world) */

/* The clearance's involvement threshold: 1e-4 m (or rad) of distance per
 * rad, a tenth of a millimetre per radian; the float and fixed-point rows
 * agree far above it (their Q27 grain is 7.5e-9). */
#define HYCOL_CLEARANCE_MIN_JACOBIAN 1e-4f

/* Input ranges. A joint position beyond ±HYCOL_MAX_ABS_Q rad or a velocity
 * beyond ±HYCOL_MAX_ABS_V rad/s (or any non-finite value) is rejected. */
#define HYCOL_MAX_ABS_Q 100.0f
#define HYCOL_MAX_ABS_V 1000.0f

enum {
  HYCOL_OK = 0,
  HYCOL_ERROR_ARGUMENT = -1, /* a null pointer, or a pair index out of range */
  HYCOL_ERROR_MODEL = -2,    /* tables inconsistent: a count beyond capacity, an index out of range, a bad shape */
  HYCOL_ERROR_CHECKSUM = -3, /* the tables' CRC-32 differs from the one generated with them */
  HYCOL_ERROR_INPUT = -4,    /* q or v not finite or out of range */
  HYCOL_ERROR_NUMERIC = -5   /* a non-finite intermediate (corrupt tables) */
};

/* Fault counters, indexed by -code (faults[0] unused). */
#define HYCOL_FAULT_KINDS 6

/* Description of a generated model (identical for its float and fixed tables). */
typedef struct {
  const char* name;              /* robot / model name */
  const char* generator_version; /* "hycol 0.1.0" */
  const char* content_hash;      /* hex FNV-1a 64 of the generator's inputs (URDF, meshes, config, pairs, networks) */
  uint32_t crc32_f32;            /* CRC-32 of the float tables' canonical serialisation */
  uint32_t crc32_q;              /* CRC-32 of the fixed-point tables' canonical serialisation */
} hycol_model_info;

/* ---------------------------------------------------------------- float */

/* A moving frame: the child link frame of one actuated joint (bodies merged
 * over fixed joints). Its placement is
 *   R = R_parent (A + sin q B + (1 - cos q) C),  p = p_parent + R_parent o
 * with A = R_origin, B = R_origin K, C = R_origin K², K = [axis]x: Rodrigues'
 * formula folded into the constant origin rotation. */
typedef struct {
  uint8_t parent;  /* frame index (< own index) or HYCOL_ROOT_FRAME */
  uint8_t joint;   /* q index of the joint */
  float origin[3]; /* joint origin in the parent frame, m */
  float a[9], b[9], c[9]; /* row-major 3x3 */
  float axis[3];   /* joint axis in the joint frame (unit); world axis = R axis */
} hycol_frame_f32;

typedef struct {
  uint8_t frame;   /* frame index or HYCOL_ROOT_FRAME */
  float a[3], b[3]; /* segment end points in the frame, m */
  float radius;    /* m */
} hycol_capsule_f32;

typedef struct {
  uint8_t capsule_a, capsule_b;
} hycol_capsule_pair;

typedef struct {
  uint8_t network;                    /* index into networks[] */
  uint8_t joint_count;                /* 1..HYCOL_MLP_MAX_JOINTS, = network input / 2 */
  uint8_t joints[HYCOL_MLP_MAX_JOINTS]; /* q indices of the network's inputs */
  int8_t signs[HYCOL_MLP_MAX_JOINTS];   /* mirror signs: the network sees signs[i] * q[joints[i]] */
  float offset;                       /* d_off, rad: d = d̂ - d_off */
} hycol_joint_space_pair_f32;

typedef struct {
  float d0; /* activation threshold: m for capsule pairs, rad for joint-space pairs */
  float ke; /* N/m or N·m/rad */
  float kv; /* N·s/m or N·m·s/rad */
} hycol_gains_f32;

/* The frames' placements written out for one robot (`hycol generate`: its
 * constants as literals, the terms with a zero constant left out): from each
 * joint's sine and cosine, every frame's R (row-major), p, joint axis z and
 * o x z. The generic loop's values where multiply-adds are not fused
 * (tests/host/test_generated_c.cpp, x86-64); with fused multiply-adds
 * (Cortex-M4F) a left-out term can move a fusion, so within an ulp or so (the
 * golden vectors compare the M4F with the host). Nothing checks that the
 * function belongs to these frames: the generator writes both together. */
typedef void (*hycol_forward_kinematics_f32)(const float* joint_sin, const float* joint_cos, float (*frame_r)[9],
                                             float (*frame_p)[3], float (*frame_axis)[3], float (*frame_moment)[3]);

typedef struct {
  const hycol_model_info* info;
  uint8_t joint_count;
  uint8_t frame_count;
  uint8_t capsule_count;
  uint8_t capsule_pair_count;
  uint8_t network_count;
  uint8_t joint_space_pair_count;
  const char* const* joint_names; /* joint_count, actuated order */
  const char* const* pair_names;  /* capsule_pair_count + joint_space_pair_count */
  const hycol_frame_f32* frames;
  const hycol_capsule_f32* capsules;
  const hycol_capsule_pair* capsule_pairs;
  const hycol_mlp_f32* networks;
  const hycol_joint_space_pair_f32* joint_space_pairs;
  hycol_gains_f32 capsule_gains;
  hycol_gains_f32 joint_space_gains;
  const float* torque_limit; /* joint_count, N·m, > 0 */
  hycol_forward_kinematics_f32 forward_kinematics; /* written out for these frames, or null: the generic loop */
} hycol_model_f32;

typedef struct {
  /* results */
  float distance[HYCOL_MAX_PAIRS];          /* per pair, m or rad; <= 0: collision predicted */
  float witness_a[HYCOL_MAX_CAPSULE_PAIRS][3]; /* capsule pairs: witness point on capsule a, world */
  float witness_b[HYCOL_MAX_CAPSULE_PAIRS][3];
  float normal[HYCOL_MAX_CAPSULE_PAIRS][3]; /* unit, from a's segment to b's */
  uint8_t culled[HYCOL_MAX_CAPSULE_PAIRS];  /* 1: the broad phase put the pair beyond d0; its distance is the
                                               bounding spheres' (a lower bound, > d0) and its witness points
                                               and normal were not computed (hycol_pair_jacobian_f32 computes
                                               them on demand) */
  float gradient[HYCOL_MAX_JOINT_SPACE_PAIRS][HYCOL_MLP_MAX_JOINTS]; /* ∂d/∂q_R of the active joint-space pairs
                                                   (signs applied; 0 for inactive ones, whose row
                                                   hycol_pair_jacobian_f32 computes on demand) */
  float tau[HYCOL_MAX_JOINTS];              /* saturated safety torque, N·m */
  float q[HYCOL_MAX_JOINTS];                /* the joint positions of the last evaluation */
  float clearance[HYCOL_MAX_JOINTS];        /* per model joint, in [0, 1]: the smallest d / d0 of the active
                                               pairs involving it; 1 when none does, 0 after an error */
  float away[HYCOL_MAX_JOINTS];             /* per joint: +1 or -1, the sign of J_j of the pair giving its
                                               clearance (moving q_j that way opens it); 0 when none */
  uint8_t active[HYCOL_MAX_PAIRS];          /* pair indices with d < d0, ascending */
  uint8_t active_count;
  uint32_t saturated;                       /* bit j: tau[j] was saturated */
  uint32_t faults[HYCOL_FAULT_KINDS];       /* errors counted by kind (-code) */
  const hycol_model_f32* validated;         /* the tables last validated with this data (see below) */
  /* scratch: the joints' sines and cosines, frame placements, capsules in the world */
  float joint_sin[HYCOL_MAX_JOINTS];
  float joint_cos[HYCOL_MAX_JOINTS];
  float frame_r[HYCOL_MAX_FRAMES][9];
  float frame_p[HYCOL_MAX_FRAMES][3];
  float frame_axis[HYCOL_MAX_FRAMES][3];   /* the frame's joint axis z in the world */
  float frame_moment[HYCOL_MAX_FRAMES][3]; /* o x z, o the frame's origin: Jacobian terms are z.(p x n) + n.(o x z) */
  float capsule_a[HYCOL_MAX_CAPSULES][3];
  float capsule_axis[HYCOL_MAX_CAPSULES][3];  /* b - a in the world */
  float capsule_length2[HYCOL_MAX_CAPSULES];  /* |b - a|² */
  float capsule_center[HYCOL_MAX_CAPSULES][3]; /* (a + b) / 2 in the world */
  float capsule_reach[HYCOL_MAX_CAPSULES];     /* |b - a| / 2 + radius: the bounding sphere's radius */
} hycol_data_f32;

/* Checks the tables' structure (counts within capacity, indices in range,
 * network shapes) and their CRC-32 against info->crc32_f32. Call once before use. */
int32_t hycol_model_f32_check(const hycol_model_f32* model);

/* CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF: the zlib
 * crc32) of the tables' canonical serialisation, which the generator computes
 * the same way. Every value little-endian (floats as their IEEE-754 bits),
 * in this order:
 *   u8  joint_count, frame_count, capsule_count, capsule_pair_count,
 *       network_count, joint_space_pair_count
 *   [fixed point only] u8 origin_frac, capsule_frac, offset_frac, torque_limit_frac
 *   frames:   u8 parent, u8 joint, origin[3], a[9], b[9], c[9], axis[3]
 *   capsules: u8 frame, a[3], b[3], radius
 *   capsule pairs: u8 capsule_a, u8 capsule_b
 *   networks: u8 layer_count, u16 sizes[layer_count],
 *             [fixed point only] u8 weight_frac[layer_count-1], u8 bias_frac[layer_count-1],
 *             parameters (hycol_mlp_parameter_count values)
 *   joint-space pairs: u8 network, u8 joint_count, u8 joints[joint_count],
 *             i8 signs[joint_count], offset
 *   capsule_gains d0, ke, kv, then joint_space_gains d0, ke, kv
 *             [fixed point: after each gains triple, u8 d0_frac, ke_frac, kv_frac]
 *   torque_limit[joint_count]
 *   joint_names then pair_names: each string's bytes and its terminating 0.
 * Numbers are float in the float tables, int32 in the fixed-point ones. */
uint32_t hycol_model_f32_crc32(const hycol_model_f32* model);

/* Zeroes data (results, scratch, fault counters). */
void hycol_data_f32_init(hycol_data_f32* data);

/* One evaluation. v may be null: then ḋ = 0 (no damping). The model must have
 * passed hycol_model_f32_check. */
int32_t hycol_evaluate_f32(const hycol_model_f32* model, hycol_data_f32* data, const float* q, const float* v);

/* Distance Jacobian row ∂d/∂q (joint_count values) of pair `pair` after an
 * evaluation. */
int32_t hycol_pair_jacobian_f32(const hycol_model_f32* model, const hycol_data_f32* data, uint32_t pair,
                                float* row);

/* ---------------------------------------------------------- fixed point
 *
 * Working formats (value = integer / 2^frac):
 *   joint positions  Q27 rad  (HYCOL_Q_ANGLE_FRAC)   range ±16 rad, every int32 valid (2π-periodic)
 *   velocities       Q20 rad/s (HYCOL_Q_VELOCITY_FRAC) range ±2048 rad/s
 *   lengths          Q27 m    (HYCOL_Q_LENGTH_FRAC)  range ±16 m
 *   rotations, axes  Q30      (HYCOL_Q_UNIT_FRAC)    range ±2
 *   distances out    Q27 (m or rad)
 *   torques out      Q20 N·m  (HYCOL_Q_TORQUE_FRAC)  range ±2048 N·m
 * Each table's own format is chosen by the generator from its value range and
 * stored with it (*_frac); a value that does not fit is a generation error. */
#define HYCOL_Q_ANGLE_FRAC 27
#define HYCOL_Q_VELOCITY_FRAC 20
#define HYCOL_Q_LENGTH_FRAC 27
#define HYCOL_Q_UNIT_FRAC 30
#define HYCOL_Q_DISTANCE_FRAC 27
#define HYCOL_Q_TORQUE_FRAC 20

typedef struct {
  uint8_t parent, joint;
  int32_t origin[3];           /* Q(origin_frac) m */
  int32_t a[9], b[9], c[9];    /* Q30 */
  int32_t axis[3];             /* Q30 */
} hycol_frame_q;

typedef struct {
  uint8_t frame;
  int32_t a[3], b[3];          /* Q(capsule_frac) m */
  int32_t radius;              /* Q(capsule_frac) m */
} hycol_capsule_q;

/* A network's parameters in the host's flat order; every weight layer l has
 * its own formats: weights Q(weight_frac[l]), biases Q(bias_frac[l]). */
typedef struct {
  uint8_t layer_count;
  uint16_t sizes[HYCOL_MLP_MAX_LAYERS];
  uint8_t weight_frac[HYCOL_MLP_MAX_LAYERS - 1];
  uint8_t bias_frac[HYCOL_MLP_MAX_LAYERS - 1];
  const int32_t* parameters;
} hycol_mlp_q;

typedef struct {
  uint8_t network, joint_count;
  uint8_t joints[HYCOL_MLP_MAX_JOINTS];
  int8_t signs[HYCOL_MLP_MAX_JOINTS];
  int32_t offset;              /* Q(offset_frac) rad */
} hycol_joint_space_pair_q;

typedef struct {
  int32_t d0, ke, kv;          /* Q(d0_frac), Q(ke_frac), Q(kv_frac) */
  uint8_t d0_frac, ke_frac, kv_frac;
} hycol_gains_q;

typedef struct {
  const hycol_model_info* info;
  uint8_t joint_count, frame_count, capsule_count, capsule_pair_count, network_count, joint_space_pair_count;
  const char* const* joint_names;
  const char* const* pair_names;
  uint8_t origin_frac;         /* frames[].origin */
  uint8_t capsule_frac;        /* capsules[].a, b, radius */
  uint8_t offset_frac;         /* joint_space_pairs[].offset */
  uint8_t torque_limit_frac;   /* torque_limit[] */
  const hycol_frame_q* frames;
  const hycol_capsule_q* capsules;
  const hycol_capsule_pair* capsule_pairs;
  const hycol_mlp_q* networks;
  const hycol_joint_space_pair_q* joint_space_pairs;
  hycol_gains_q capsule_gains;
  hycol_gains_q joint_space_gains;
  const int32_t* torque_limit;
} hycol_model_q;

typedef struct {
  int32_t distance[HYCOL_MAX_PAIRS];                  /* Q27 m or rad */
  int32_t witness_a[HYCOL_MAX_CAPSULE_PAIRS][3];      /* Q27 m */
  int32_t witness_b[HYCOL_MAX_CAPSULE_PAIRS][3];
  int32_t normal[HYCOL_MAX_CAPSULE_PAIRS][3];         /* Q30 */
  uint8_t culled[HYCOL_MAX_CAPSULE_PAIRS];            /* as hycol_data_f32.culled */
  int32_t gradient[HYCOL_MAX_JOINT_SPACE_PAIRS][HYCOL_MLP_MAX_JOINTS]; /* Q27 rad/rad */
  int32_t tau[HYCOL_MAX_JOINTS];                      /* Q20 N·m */
  int32_t clearance[HYCOL_MAX_JOINTS];                /* Q30 in [0, 1]: as hycol_data_f32.clearance */
  int8_t away[HYCOL_MAX_JOINTS];                      /* +1, -1 or 0: as hycol_data_f32.away */
  uint8_t active[HYCOL_MAX_PAIRS];
  uint8_t active_count;
  uint32_t saturated;
  uint32_t faults[HYCOL_FAULT_KINDS];
  const hycol_model_q* validated;
  int32_t frame_r[HYCOL_MAX_FRAMES][9];               /* Q30 */
  int32_t frame_p[HYCOL_MAX_FRAMES][3];               /* Q27 m */
  int32_t frame_axis[HYCOL_MAX_FRAMES][3];            /* Q30 */
  int32_t capsule_a[HYCOL_MAX_CAPSULES][3];           /* Q27 m */
  int32_t capsule_b[HYCOL_MAX_CAPSULES][3];
  int32_t capsule_center[HYCOL_MAX_CAPSULES][3];      /* Q27 m, (a + b) / 2 truncated */
  int32_t capsule_reach[HYCOL_MAX_CAPSULES];          /* Q27 m, rounded up; -1: no bounding sphere */
} hycol_data_q;

int32_t hycol_model_q_check(const hycol_model_q* model); /* as hycol_model_f32_check, against info->crc32_q */
uint32_t hycol_model_q_crc32(const hycol_model_q* model);
void hycol_data_q_init(hycol_data_q* data);
/* q in Q27 rad (every int32 is a valid angle: FK and networks are 2π-periodic),
 * v in Q20 rad/s, |v| <= HYCOL_MAX_ABS_V (may be null). */
int32_t hycol_evaluate_q(const hycol_model_q* model, hycol_data_q* data, const int32_t* q, const int32_t* v);
/* Row in Q27 (m/rad or rad/rad). */
int32_t hycol_pair_jacobian_q(const hycol_model_q* model, const hycol_data_q* data, uint32_t pair, int32_t* row);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_MODEL_H */
