// Robots and configuration sets shared by the benchmarks.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hycol/robot_config.hpp"

namespace hycol::bench {

// Loaded once per process; nullptr (with `error` set) when the robot is missing.
const Robot* solo12(std::string* error);
const Robot* hookquad(std::string* error);

// `count` configurations uniform in the sampling ranges, fixed seed.
std::vector<Eigen::VectorXd> random_configurations(const Model& model, int count, unsigned seed);

}  // namespace hycol::bench
