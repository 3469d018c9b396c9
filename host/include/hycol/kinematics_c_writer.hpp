// The forward kinematics of one robot's frames written out as C (`hycol
// generate`, the float tables): hycol_model_f32's forward_kinematics
// (firmware/include/hycol/model.h).
#pragma once

#include <string>

#include "hycol/c_tables.hpp"

namespace hycol {

// "static void <prefix>forward_kinematics(...)": the generic loop of
// firmware/src/model_f32.c for these frames, with their constants as
// literals and the terms whose constant factor is zero left out (the others
// in the loop's order, so the values are the loop's).
std::string forward_kinematics_f32_c(const std::string& prefix, const FloatTables& t);

}  // namespace hycol
