// The generated models linked into a host program, by name (the registry
// source is written by CMake from the folders of generated/).
#pragma once

#include <cstddef>
#include <string>

#include "hycol/model.h"

namespace hycol::fw {

struct GeneratedModel {
  const char* name;
  const hycol_model_info* info;
  const hycol_model_f32* float_tables;
  const hycol_model_q* fixed_tables;
};

extern const GeneratedModel kGeneratedModels[];
extern const std::size_t kGeneratedModelCount;

// nullptr when no model has that name.
const GeneratedModel* find_generated_model(const std::string& name);

}  // namespace hycol::fw
