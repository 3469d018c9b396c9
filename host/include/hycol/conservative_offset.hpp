// Making a learned distance conservative (#4): the offset d_off subtracted
// from d̂ so that no colliding configuration is predicted free
// (free ⇔ d̂(q) − d_off > 0), found two ways, and the metrics of the result.
//
// Empirical: the largest d̂ over the colliding configurations of the
// validation set (FCL truth). The test set is held out: its false negatives
// and lost range are measured with that offset.
//
// Certified (docs/joint-space.md): the supremum of d̂ over the set M of
// configurations that collide or lie within a coverage margin of the sampled
// surface, by a best-first branch and bound over boxes covering the whole
// range. A box may meet M unless its centre is free and farther from the
// sampled surface than the box's radius plus the margin; on a box,
// d̂ ≤ d̂(centre) + L_box · radius with L_box an interval bound of |∇d̂| there.
// Centres in M give lower bounds; boxes are halved, highest bound first, until
// the bound is within the tolerance of the best lower bound.
#pragma once

#include <cstdint>

#include "hycol/distance_model.hpp"
#include "hycol/distance_set.hpp"
#include "hycol/joint_space.hpp"
#include "hycol/surface_distance.hpp"

namespace hycol {

struct CertificateOptions {
  double coverage_margin = 0;           // rad: allowance for surface the sampling missed between points
  double tolerance = 1e-4;              // stop when the bound is within this of a colliding centre's d̂
  std::uint64_t max_collision_checks = 2000000;
  double min_half_width = 1e-7;         // rad: boxes this small are not split further
  unsigned threads = 0;
};

struct Certificate {
  double offset = 0;                    // certified d_off (>= 0)
  double lower_bound = 0;               // max d̂ over colliding box centres: no valid offset is smaller
  bool converged = false;               // gap below tolerance (else: budget spent, offset still valid)
  std::uint64_t boxes = 0;              // boxes evaluated
  std::uint64_t collision_checks = 0;
  double smallest_box = 0;              // half-width of the smallest box evaluated
  // The one-shot form on the grid: eps + (L + 1) h sqrt(n) / 2 with
  // eps = max |d̂ − d_S| on the grid and L the global layer-norm bound.
  double lipschitz_formula = 0;
  double grid_epsilon = 0;
  double lipschitz_global = 0;
};

// `grid` is d_S on the starting grid (signed, FCL sign); `lipschitz_global`
// the model's global bound (for the one-shot form only; 0 to skip it).
Certificate certify_offset(const DistanceModel& model, CollisionLabeler& labeler, const JointSpaceProblem& problem,
                           const SurfaceDistance& surface, const DistanceGrid& grid, double lipschitz_global,
                           const CertificateOptions& options);

struct OffsetMetrics {
  double rmse = 0;                      // test
  double offset_empirical = 0;          // from validation
  double offset_test_min = 0;           // the smallest offset with zero false negatives on the test set
  std::uint64_t false_negatives = 0;    // test, with offset_empirical
  double lost_range_pct = 0;            // test: free predicted colliding, share of the free ones
  std::uint64_t test_size = 0, test_free = 0, test_colliding = 0;
  double max_abs_error = 0;             // test
  double max_abs_error_near = 0;        // test, |d_S| < 0.1 rad
};

// Largest d̂ over the colliding configurations of `set` (0 if none or all negative).
double empirical_offset(const DistanceModel& model, const DistanceSet& set, unsigned threads = 0);

OffsetMetrics offset_metrics(const DistanceModel& model, const DistanceSet& validation, const DistanceSet& test,
                             unsigned threads = 0);

// False negatives and lost range (%) of `offset` on `set`.
struct Classification {
  std::uint64_t false_negatives = 0, false_positives = 0, free = 0, colliding = 0;
  double lost_range_pct() const { return free ? 100.0 * static_cast<double>(false_positives) / static_cast<double>(free) : 0; }
};
Classification classify(const DistanceModel& model, const DistanceSet& set, double offset, unsigned threads = 0);

}  // namespace hycol
