// The d_S dataset of one pair (#4): surface samples, then labelled query
// configurations split into training, validation and test sets, and d_S on a
// regular grid over the whole range.
//
//   train, validation: mostly near S (a surface point plus Gaussian noise),
//                      where accuracy matters, interleaved with uniform rows;
//   test:              uniform only (the paper's lost-range denominator),
//                      never used for training or for tuning the offset;
//   grid:              for the Fourier baseline, the pictures and the
//                      certified offset.
//
// d_S is exact with respect to the sampled surface (k-d tree over the surface
// points and their ±2π images), its sign comes from FCL collide on the meshes.
// Every set has its own generator, so a set's content depends on the seed and
// its own size only, never on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "hycol/distance_set.hpp"
#include "hycol/joint_space.hpp"
#include "hycol/surface_distance.hpp"
#include "hycol/surface_sampling.hpp"

namespace hycol {

struct DatasetOptions {
  std::size_t surface_points = 0;  // 0: 10,000 for n_R <= 2, 50,000 above
  std::uint64_t seed = 1;
  std::size_t train = 0;           // 0: 20,000 for n_R <= 2, 60,000 above
  std::size_t validation = 0;      // 0: 200,000 for n_R <= 2, 400,000 above
  std::size_t test = 1000000;
  double near_share = 0.8;         // of train and validation, interleaved with uniform rows
  double near_sigma = 0.05;        // rad: noise around a surface point
  int grid_resolution = 0;         // nodes per joint; 0: 256 (2-D), 64 (3-D), 24 (4-D), 4096 (1-D)
  double tolerance = 1e-6;         // surface bisection
  unsigned threads = 0;
};

struct JointSpaceDataset {
  JointSpaceProblem problem;
  DatasetOptions options;                  // resolved (no zeros)
  Eigen::MatrixXd surface;                 // n_R x N, on S, in the range
  Eigen::MatrixXd images;                  // n_R x M, ±2π images near the borders
  DistanceSet train, validation, test;
  DistanceGrid grid;
  // Nearest-neighbour spacing of the surface points (median, max): d_S
  // measured to points overestimates the distance to S by up to max/2.
  double surface_spacing_median = 0, surface_spacing_max = 0;
  std::uint64_t collision_checks = 0;
  double seconds_sampling = 0, seconds_labelling = 0;
};

using DatasetProgress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

DatasetOptions resolved(const DatasetOptions& options, int dimension);

JointSpaceDataset build_dataset(const Robot& robot, const JointSpaceProblem& problem, const DatasetOptions& options,
                                const DatasetProgress& progress = {});

// Labels and d_S of arbitrary configurations (n_R x M) against a surface.
DistanceSet label_distances(CollisionLabeler& labeler, const SurfaceDistance& surface, Eigen::MatrixXd q,
                            unsigned threads, const LabelProgress& progress = {});

// DIR/dataset.json (metadata) and DIR/{surface,train,validation,test,grid}.npy
// (docs/joint-space.md). Every file is written atomically, dataset.json last.
void save_dataset(const std::string& dir, const JointSpaceDataset& dataset);
// Reads it back; problem.bodies etc. are re-derived from `robot`, and the
// metadata must match it (pair, joints, ranges): InputError otherwise.
JointSpaceDataset load_dataset(const std::string& dir, const Robot& robot);
nlohmann::json dataset_metadata(const JointSpaceDataset& dataset);

}  // namespace hycol
