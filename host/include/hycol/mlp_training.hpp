// Training the joint-space MLP: Levenberg-Marquardt (hycol/levenberg_marquardt.hpp)
// on the residuals d̂(q_k) − d_S(q_k) of the whole training set, from seeded
// Glorot starts.
//
// The residual rows are split over the threads and the normal equations are
// summed in a fixed order, so the network is the same bits for any thread
// count and on any machine. Of the restarts, the one kept is judged on the
// validation set by what its loss is for: with the cutoff loss (the safety
// use, the default) the least range lost at zero validation false
// negatives, with plain least squares (cutoff 0) the lowest RMSE.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hycol/distance_set.hpp"
#include "hycol/mlp.hpp"

namespace hycol {

struct MlpTrainingOptions {
  std::uint64_t seed = 1;
  int max_iterations = 200;
  int restarts = 8;                 // independent starts; the best on validation wins (docs/joint-space.md §10)
  unsigned threads = 0;             // 0: every core
  std::size_t max_train = 0;        // use the first max_train rows (0: all)
  double function_tolerance = 1e-9;
  // > 0: configurations farther than this from S (either side) only ask d̂ to
  // be beyond it too, which leaves the network's capacity to the band
  // around S where the safety controller acts (its activation distance d0 is
  // smaller). 0: plain least squares everywhere, as in the paper.
  double cutoff = 0.3;
};

// One start's outcome on the validation set.
struct MlpRestartReport {
  std::uint64_t seed = 0;
  int iterations = 0;
  double train_rmse = 0;
  double validation_rmse = 0;
  // The share of the validation set's free configurations that the network
  // flags as colliding once offset by its largest value on the validation
  // set's colliding ones: the lost range at zero validation false negatives.
  double validation_lost_pct = 0;
};

struct MlpTrainingReport {
  int iterations = 0;  // of the kept start
  double train_rmse = 0;
  double validation_rmse = 0;
  double validation_lost_pct = 0;
  std::uint64_t seed = 0;  // of the kept start
  double seconds = 0;
  std::string termination;
  std::vector<MlpRestartReport> restarts;
};

using TrainingProgress = std::function<void(int iteration, double train_rmse)>;

Mlp train_mlp(const std::vector<int>& layers, const DistanceSet& train, const DistanceSet& validation,
              const MlpTrainingOptions& options, MlpTrainingReport* report = nullptr,
              const TrainingProgress& progress = {});

// The share (%) of a set's free rows that `model` flags as colliding once
// offset by its largest value over the set's colliding rows.
double lost_at_zero_false_negatives_pct(const DistanceModel& model, const DistanceSet& set, unsigned threads = 0);

// Root mean square of d̂ − d_S over a set.
double rmse(const DistanceModel& model, const DistanceSet& set, unsigned threads = 0);

}  // namespace hycol
