// Robots and configuration sets shared by the benchmarks.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <fcl/math/geometry.h>

#include "hycol/capsule.hpp"
#include "hycol/robot_config.hpp"

namespace hycol::bench {

// Loaded once per process; nullptr (with `error` set) when the robot is missing.
const Robot* solo12(std::string* error);
const Robot* hookquad(std::string* error);

// `count` configurations uniform in the sampling ranges, fixed seed.
std::vector<Eigen::VectorXd> random_configurations(const Model& model, int count, unsigned seed);

// The frame of an fcl::Capsule (centred, along z) that coincides with `c`.
fcl::Transform3d capsule_frame(const Capsule<double>& c);

}  // namespace hycol::bench
