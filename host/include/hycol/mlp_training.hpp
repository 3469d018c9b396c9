// Training the joint-space MLP: Levenberg-Marquardt (hycol/levenberg_marquardt.hpp)
// on the residuals d̂(q_k) − d_S(q_k) of the whole training set, from seeded
// Glorot starts.
//
// The residual rows are split over the threads and the normal equations are
// summed in a fixed order, so the network is the same bits for any thread
// count and on any machine. Of the restarts, the network with the lowest
// validation RMSE is kept.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "hycol/distance_set.hpp"
#include "hycol/mlp.hpp"

namespace hycol {

struct MlpTrainingOptions {
  std::uint64_t seed = 1;
  int max_iterations = 200;
  int restarts = 1;                 // independent starts; the best on validation wins
  unsigned threads = 0;             // 0: every core
  std::size_t max_train = 0;        // use the first max_train rows (0: all)
  double function_tolerance = 1e-9;
  // > 0: configurations farther than this from S (either side) only ask d̂ to
  // be beyond it too, which leaves the network's capacity to the band
  // around S where the safety controller acts (its activation distance d0 is
  // smaller). 0: plain least squares everywhere, as in the paper.
  double cutoff = 0.3;
};

struct MlpTrainingReport {
  int iterations = 0;
  double train_rmse = 0;
  double validation_rmse = 0;
  double seconds = 0;
  std::string termination;
};

using TrainingProgress = std::function<void(int iteration, double train_rmse)>;

Mlp train_mlp(const std::vector<int>& layers, const DistanceSet& train, const DistanceSet& validation,
              const MlpTrainingOptions& options, MlpTrainingReport* report = nullptr,
              const TrainingProgress& progress = {});

// Root mean square of d̂ − d_S over a set.
double rmse(const DistanceModel& model, const DistanceSet& set, unsigned threads = 0);

}  // namespace hycol
