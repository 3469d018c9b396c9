/* Joint-space distance network, float path (#5 groundwork).
 *
 * The network of host/include/hycol/mlp.hpp: tanh hidden layers on the
 * features [cos q, sin q] (cosines first), one linear output, and its
 * gradient with respect to q. Parameters are the host's flat vector, layer
 * by layer: weights (out x in, row-major), then biases.
 *
 * Freestanding C11: no heap, no recursion, loops bounded by the limits below;
 * scratch lives on the caller's stack (about 2 * HYCOL_MLP_MAX_LAYERS *
 * HYCOL_MLP_MAX_WIDTH floats). Every call checks its inputs and returns a
 * named negative code instead of writing a NaN.
 */
#ifndef HYCOL_MLP_H
#define HYCOL_MLP_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HYCOL_MLP_MAX_LAYERS 5  /* layer sizes, input and output included: up to 3 hidden layers */
#define HYCOL_MLP_MAX_WIDTH 48  /* the paper's widest network is [6, 48, 18, 1] */
#define HYCOL_MLP_MAX_JOINTS 4

enum {
  HYCOL_MLP_OK = 0,
  HYCOL_MLP_ERROR_ARGUMENT = -1,   /* a null pointer */
  HYCOL_MLP_ERROR_SHAPE = -2,      /* layer sizes outside the limits, input not 2 n, output not 1 */
  HYCOL_MLP_ERROR_INPUT = -3,      /* a joint position that is not finite or beyond ±HYCOL_MLP_MAX_ANGLE,
                                      or a feature beyond ±HYCOL_MLP_MAX_FEATURE */
  HYCOL_MLP_ERROR_NUMERIC = -4     /* a non-finite result (corrupt parameters) */
};

#define HYCOL_MLP_MAX_ANGLE 1000.0f /* rad: beyond this float cos/sin lose their meaning */
#define HYCOL_MLP_MAX_FEATURE 1.001f /* a sine or cosine, with room for an approximation's rounding */

/* A network's dense layers written out for its shape (`hycol generate`
 * writes one per shape into the float tables: the widths as constants, the
 * layer's inputs in registers, ~2 instructions a multiply-add instead of the
 * generic loop's 5). Both compute what the generic loops compute, in the
 * same order (tests/host/test_generated_c.cpp asserts equal bits):
 *   forward:  activation[1..] from the features in activation[0];
 *   backward: ∂d̂/∂features (sizes[0] values) from those activations. */
typedef void (*hycol_mlp_f32_forward_layers)(const float* parameters, float (*activation)[HYCOL_MLP_MAX_WIDTH]);
typedef void (*hycol_mlp_f32_backward_layers)(const float* parameters,
                                              const float (*activation)[HYCOL_MLP_MAX_WIDTH],
                                              float* feature_gradient);

typedef struct {
  uint8_t layer_count;                 /* entries of sizes[], 2..HYCOL_MLP_MAX_LAYERS */
  uint16_t sizes[HYCOL_MLP_MAX_LAYERS];
  const float* parameters;             /* hycol_mlp_parameter_count(sizes) values */
  /* Written out for exactly these sizes, or null for the generic loops. */
  hycol_mlp_f32_forward_layers forward_layers;
  hycol_mlp_f32_backward_layers backward_layers;
} hycol_mlp_f32;

/* Parameters a shape needs, or 0 when the shape is invalid. */
uint32_t hycol_mlp_parameter_count(const hycol_mlp_f32* net);

/* The shape rules of any network, the fixed-point tables' too: layer sizes
 * within the limits, input 2 n, output 1. Inline, so that the fixed path
 * (Cortex-M3) shares the rule without linking mlp_f32.c and libm, and the
 * 10 kHz path pays no call. */
static inline int hycol_mlp_shape_ok(uint8_t layer_count, const uint16_t* sizes) {
  if (sizes == 0 || layer_count < 2u || layer_count > HYCOL_MLP_MAX_LAYERS) return 0;
  for (uint32_t l = 0; l < layer_count; ++l)
    if (sizes[l] < 1u || sizes[l] > HYCOL_MLP_MAX_WIDTH) return 0;
  return sizes[0] % 2u == 0u && sizes[0] / 2u <= HYCOL_MLP_MAX_JOINTS && sizes[layer_count - 1u] == 1u;
}

/* Parameters of a valid shape, or 0. */
static inline uint32_t hycol_mlp_shape_parameter_count(uint8_t layer_count, const uint16_t* sizes) {
  if (!hycol_mlp_shape_ok(layer_count, sizes)) return 0u;
  uint32_t count = 0u;
  for (uint32_t l = 0; l + 1u < layer_count; ++l) {
    const uint32_t in = sizes[l], out = sizes[l + 1u];
    count += in * out + out;
  }
  return count;
}

/* The activations of one evaluation, kept for the gradient. */
typedef struct {
  float activation[HYCOL_MLP_MAX_LAYERS][HYCOL_MLP_MAX_WIDTH];
} hycol_mlp_f32_scratch;

/* d̂(q) into *distance, the activations into *scratch. */
int32_t hycol_mlp_f32_forward(const hycol_mlp_f32* net, const float* q, hycol_mlp_f32_scratch* scratch,
                              float* distance);

/* The same from the features [cos q, sin q] (2 n values, cosines first)
 * the caller wrote into scratch->activation[0]: the model takes them from
 * its forward kinematics' sines and cosines (sin(-q) = -sin q: a mirror's
 * signs are exact). */
int32_t hycol_mlp_f32_forward_features(const hycol_mlp_f32* net, hycol_mlp_f32_scratch* scratch, float* distance);

/* ∂d̂/∂q (n values) from the scratch of a forward pass of the same network. */
int32_t hycol_mlp_f32_gradient(const hycol_mlp_f32* net, const hycol_mlp_f32_scratch* scratch, float* gradient);

/* Both: d̂(q) into *distance and, when gradient is not null, ∂d̂/∂q (n = sizes[0] / 2
 * values). Returns HYCOL_MLP_OK or a negative code; outputs are untouched
 * on error. */
int32_t hycol_mlp_f32_evaluate(const hycol_mlp_f32* net, const float* q, float* distance, float* gradient);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_MLP_H */
