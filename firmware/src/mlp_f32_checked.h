/* The float network's passes without their argument and shape checks, for
 * the model (model_f32.c): its table check has checked every network's shape
 * once (hycol_mlp_parameter_count), and one evaluation calls up to 2
 * networks a pair, where a shape check is ~50 instructions. Private to the
 * library: the public entry points of hycol/mlp.h check and then call these. */
#ifndef HYCOL_MLP_F32_CHECKED_H
#define HYCOL_MLP_F32_CHECKED_H

#include "hycol/mlp.h"

/* hycol_mlp_f32_forward_features for non-null pointers and a valid shape. */
int32_t hycol_mlp_f32_forward_checked(const hycol_mlp_f32* net, hycol_mlp_f32_scratch* scratch, float* distance);

/* hycol_mlp_f32_gradient for non-null pointers and a valid shape. */
int32_t hycol_mlp_f32_gradient_checked(const hycol_mlp_f32* net, const hycol_mlp_f32_scratch* scratch,
                                       float* gradient);

#endif /* HYCOL_MLP_F32_CHECKED_H */
