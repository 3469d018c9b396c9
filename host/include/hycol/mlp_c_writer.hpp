// A joint-space network's dense layers written out as C for its shape
// (`hycol generate`, the float tables): hycol_mlp_f32's forward_layers and
// backward_layers (firmware/include/hycol/mlp.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hycol {

// "<prefix>layers_6_16_8_1": the forward function's name; the backward one
// appends "_backward".
std::string mlp_f32_layers_name(const std::string& prefix, const std::vector<std::uint16_t>& sizes);

// Both static functions for one shape: the same operations in the same order
// as the generic loops of firmware/src/mlp_f32.c, with the widths as
// constants and each layer's inputs in locals.
std::string mlp_f32_layers_c(const std::string& prefix, const std::vector<std::uint16_t>& sizes);

}  // namespace hycol
