#include "hycol/mlp.h"

#include <math.h>

#include "hycol/fast_math_f32.h"
#include "mlp_f32_checked.h"

static int shape_ok(const hycol_mlp_f32* net) {
  return hycol_mlp_shape_ok(net->layer_count, net->sizes);
}

uint32_t hycol_mlp_parameter_count(const hycol_mlp_f32* net) {
  return net == 0 ? 0u : hycol_mlp_shape_parameter_count(net->layer_count, net->sizes);
}

/* The generic loops: any valid shape. */
static void forward_layers(const hycol_mlp_f32* net, float (*act)[HYCOL_MLP_MAX_WIDTH]) {
  const uint8_t weight_layers = (uint8_t)(net->layer_count - 1u);
  const float* p = net->parameters;
  for (uint8_t l = 0; l < weight_layers; ++l) {
    const uint32_t in = net->sizes[l], out = net->sizes[l + 1u];
    const float* w = p;
    const float* b = w + in * out;
    const float* x = act[l];
    float* y = act[l + 1u];
    const int hidden = l + 1u < weight_layers;
    for (uint32_t o = 0; o < out; ++o, w += in) {
      float z = b[o];
      for (uint32_t i = 0; i < in; ++i) z += w[i] * x[i];
      y[o] = hidden ? hycol_tanhf(z) : z;
    }
    p = b + out;
  }
}

/* The layers from the features in scratch->activation[0]. */
static int32_t forward_from_features(const hycol_mlp_f32* net, hycol_mlp_f32_scratch* scratch, float* distance) {
  float(*act)[HYCOL_MLP_MAX_WIDTH] = scratch->activation;
  if (net->forward_layers != 0) {
    net->forward_layers(net->parameters, act);
  } else {
    forward_layers(net, act);
  }
  const float y = act[net->layer_count - 1u][0];
  if (!isfinite(y)) return HYCOL_MLP_ERROR_NUMERIC;
  *distance = y;
  return HYCOL_MLP_OK;
}

int32_t hycol_mlp_f32_forward(const hycol_mlp_f32* net, const float* q, hycol_mlp_f32_scratch* scratch,
                              float* distance) {
  if (net == 0 || q == 0 || scratch == 0 || distance == 0 || net->parameters == 0) return HYCOL_MLP_ERROR_ARGUMENT;
  if (!shape_ok(net)) return HYCOL_MLP_ERROR_SHAPE;
  const uint16_t n = (uint16_t)(net->sizes[0] / 2u);
  for (uint16_t i = 0; i < n; ++i)
    if (!(q[i] >= -HYCOL_MLP_MAX_ANGLE && q[i] <= HYCOL_MLP_MAX_ANGLE)) return HYCOL_MLP_ERROR_INPUT;
  /* Every layer's output is kept for the backward pass. */
  float* features = scratch->activation[0];
  for (uint16_t i = 0; i < n; ++i) hycol_sincosf(q[i], &features[n + i], &features[i]);
  return forward_from_features(net, scratch, distance);
}

int32_t hycol_mlp_f32_forward_features(const hycol_mlp_f32* net, hycol_mlp_f32_scratch* scratch, float* distance) {
  if (net == 0 || scratch == 0 || distance == 0 || net->parameters == 0) return HYCOL_MLP_ERROR_ARGUMENT;
  if (!shape_ok(net)) return HYCOL_MLP_ERROR_SHAPE;
  return hycol_mlp_f32_forward_checked(net, scratch, distance);
}

int32_t hycol_mlp_f32_forward_checked(const hycol_mlp_f32* net, hycol_mlp_f32_scratch* scratch, float* distance) {
  const float* features = scratch->activation[0];
  for (uint16_t i = 0; i < net->sizes[0]; ++i)
    if (!(features[i] >= -HYCOL_MLP_MAX_FEATURE && features[i] <= HYCOL_MLP_MAX_FEATURE)) return HYCOL_MLP_ERROR_INPUT;
  return forward_from_features(net, scratch, distance);
}

/* The generic loops: delta_l = W_l^T delta_{l+1}, times tanh' = 1 - a²
 * below the output, accumulated row by row (contiguous weights); the
 * features' gradient into feature_gradient. */
static void backward_layers(const hycol_mlp_f32* net, const float (*act)[HYCOL_MLP_MAX_WIDTH],
                            float* feature_gradient) {
  const uint8_t weight_layers = (uint8_t)(net->layer_count - 1u);
  const float* weights[HYCOL_MLP_MAX_LAYERS];
  const float* p = net->parameters;
  for (uint8_t l = 0; l < weight_layers; ++l) {
    weights[l] = p;
    p += (uint32_t)net->sizes[l] * net->sizes[l + 1u] + net->sizes[l + 1u];
  }
  float delta[HYCOL_MLP_MAX_WIDTH], next[HYCOL_MLP_MAX_WIDTH];
  delta[0] = 1.0f;
  for (uint8_t l = weight_layers; l-- > 0u;) {
    const uint32_t in = net->sizes[l], out = net->sizes[l + 1u];
    const float* w = weights[l];
    for (uint32_t i = 0; i < in; ++i) next[i] = 0.0f;
    for (uint32_t o = 0; o < out; ++o, w += in) {
      const float g = delta[o];
      for (uint32_t i = 0; i < in; ++i) next[i] += w[i] * g;
    }
    if (l > 0u) {
      const float* a_l = act[l];
      for (uint32_t i = 0; i < in; ++i) delta[i] = next[i] * (1.0f - a_l[i] * a_l[i]);
    } else {
      for (uint32_t i = 0; i < in; ++i) feature_gradient[i] = next[i];
    }
  }
}

int32_t hycol_mlp_f32_gradient(const hycol_mlp_f32* net, const hycol_mlp_f32_scratch* scratch, float* gradient) {
  if (net == 0 || scratch == 0 || gradient == 0 || net->parameters == 0) return HYCOL_MLP_ERROR_ARGUMENT;
  if (!shape_ok(net)) return HYCOL_MLP_ERROR_SHAPE;
  return hycol_mlp_f32_gradient_checked(net, scratch, gradient);
}

int32_t hycol_mlp_f32_gradient_checked(const hycol_mlp_f32* net, const hycol_mlp_f32_scratch* scratch, float* gradient) {
  const uint16_t n = (uint16_t)(net->sizes[0] / 2u);
  const float(*act)[HYCOL_MLP_MAX_WIDTH] = scratch->activation;
  float delta[2u * HYCOL_MLP_MAX_JOINTS]; /* ∂d̂/∂[cos q, sin q] */
  if (net->backward_layers != 0) {
    net->backward_layers(net->parameters, act, delta);
  } else {
    backward_layers(net, act, delta);
  }
  float g[HYCOL_MLP_MAX_JOINTS];
  for (uint16_t i = 0; i < n; ++i) {
    g[i] = -act[0][n + i] * delta[i] + act[0][i] * delta[n + i];
    if (!isfinite(g[i])) return HYCOL_MLP_ERROR_NUMERIC;
  }
  for (uint16_t i = 0; i < n; ++i) gradient[i] = g[i];
  return HYCOL_MLP_OK;
}

int32_t hycol_mlp_f32_evaluate(const hycol_mlp_f32* net, const float* q, float* distance, float* gradient) {
  if (distance == 0) return HYCOL_MLP_ERROR_ARGUMENT;
  hycol_mlp_f32_scratch scratch;
  float value;
  const int32_t rc = hycol_mlp_f32_forward(net, q, &scratch, &value);
  if (rc != HYCOL_MLP_OK) return rc;
  if (gradient != 0) {
    const int32_t grc = hycol_mlp_f32_gradient(net, &scratch, gradient);
    if (grc != HYCOL_MLP_OK) return grc;
  }
  *distance = value;
  return HYCOL_MLP_OK;
}
