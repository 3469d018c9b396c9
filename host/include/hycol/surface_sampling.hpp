// Samples of the collision surface S of a body pair in the joint subspace q_R
// (the joints between the two bodies; the other joints held at a reference
// configuration): the raw material of the joint-space distance d_S (#4).
//
// Free/colliding configuration pairs are drawn, each free-colliding segment
// is bisected with FCL collide on the real geometry down to `tolerance`, and
// the midpoint of the final bracket is a point of S. Draws come in fixed
// chunks with their own generators and chunk results are used in chunk
// order, so the points do not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "hycol/bodies.hpp"
#include "hycol/robot_config.hpp"

namespace hycol {

struct SurfaceSamplingOptions {
  std::size_t points = 10000;
  std::uint64_t seed = 1;
  double tolerance = 1e-6;   // rad (or m): final bracket width
  double step = 0.5;         // second end of a segment: within this of the first, per joint
  double image_margin = 0.5; // periodic joints: images of points this close to a border
  unsigned threads = 0;      // 0: every core
};

struct SurfaceSamples {
  std::vector<int> joints;                // q indices of q_R, ascending
  Eigen::VectorXd reference;              // full configuration for the other joints
  Eigen::MatrixXd points;                 // n_R x N, on S, inside the sampling ranges
  Eigen::MatrixXd images;                 // n_R x M: ±2π images near the borders of periodic joints
  std::uint64_t collision_checks = 0;
  std::uint64_t segments = 0;             // free/colliding segments bisected
};

using SamplingProgress = std::function<void(std::size_t done, std::size_t total)>;

// Throws InputError when joints is empty or longer than 4.
SurfaceSamples sample_surface(const Robot& robot, const Body& a, const Body& b, const std::vector<int>& joints,
                              const Eigen::VectorXd& reference, const SurfaceSamplingOptions& options,
                              const SamplingProgress& progress = {});

// A joint whose sampling range spans a full turn (revolute or continuous):
// its coordinate is an angle and d_S must be measured around the circle.
bool is_periodic(const Model& model, int q);

}  // namespace hycol
