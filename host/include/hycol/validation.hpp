// The generated model against the truth (#9): the firmware library on the
// tables `hycol generate` writes (firmware_model.hpp), FCL on the meshes, on
// N configurations uniform in the sampling ranges. What users care about: no
// missed collision, and how much of the free range the whole robot loses.
//
// Seeded and split in fixed chunks with their own generators, so the counts
// do not depend on the thread count. The truth covers the model's pairs
// (pairs.json's capsule and joint-space pairs; the triage's never and always
// pairs are outside the model).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hycol/firmware_model.hpp"
#include "hycol/robot_config.hpp"
#include "hycol/safety_model.hpp"

namespace hycol {

struct ValidationOptions {
  std::uint64_t samples = 100000;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: every core
  FirmwarePath path = FirmwarePath::Float;
  std::size_t max_examples = 20;  // missed collisions kept with their configuration
};

struct PairValidation {
  std::string name;                 // "A|B"
  std::string cls;                  // "capsule" or "joint_space"
  std::string offset_kind;          // joint-space pairs: "certified" or "empirical"; "" for capsules
  std::uint64_t collisions = 0;     // mesh collisions
  std::uint64_t missed = 0;         // mesh collision, the model's distance > 0
  std::uint64_t free = 0;           // meshes apart
  std::uint64_t flagged_free = 0;   // meshes apart, the model's distance <= 0
  double lost_range_pct = 0;        // 100 flagged_free / free
  // Its share of the whole robot's loss: of the configurations where no model
  // pair collides on the meshes, those this pair flags, and those it alone
  // flags (what the whole robot would gain were this pair exact).
  std::uint64_t flagged_robot_free = 0, sole_flagged_robot_free = 0;
  double robot_lost_range_pct = 0;       // 100 flagged_robot_free / robot free
  double sole_robot_lost_range_pct = 0;  // 100 sole_flagged_robot_free / robot free
};

struct MissedExample {
  std::string pair;
  std::uint64_t sample = 0;
  std::vector<double> q;
};

struct ValidationResult {
  std::string robot;
  ValidationOptions options;
  std::uint32_t tables_crc32 = 0;   // of the evaluated path's tables
  std::uint64_t colliding = 0;      // configurations where some model pair collides on the meshes
  std::uint64_t missed = 0;         // (configuration, pair) collisions the model did not predict
  std::uint64_t free = 0;           // configurations where no model pair collides
  std::uint64_t flagged_free = 0;   // of those, where the model predicts some collision
  double lost_range_pct = 0;        // 100 flagged_free / free
  std::vector<PairValidation> pairs;  // the model's order: capsule pairs, then joint-space pairs
  std::vector<MissedExample> missed_examples;  // the first ones by sample index
};

using ValidationProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

// Throws InputError when a model pair names a body without collision
// geometry, RuntimeFailure when the firmware refuses the tables.
ValidationResult validate_model(const Robot& robot, const SafetyModelDescription& d, const ValidationOptions& options,
                                const ValidationProgress& progress = {});

// A trajectory (rows of joint positions, the model's actuated order) against
// the meshes: per model pair, the rows where the meshes collide, the smallest
// mesh distance (FCL, 0 when colliding; computed on the rows where the
// model's distance is below 0.05, infinity when it never is) and the model's
// smallest distance.
struct TrajectoryPair {
  std::string name;
  std::uint64_t collisions = 0;
  double min_mesh_distance = 0;
  double min_model_distance = 0;
  std::uint64_t first_collision_row = 0;  // valid when collisions > 0
};
struct TrajectoryResult {
  std::uint64_t rows = 0;
  std::uint64_t colliding_rows = 0;
  std::vector<TrajectoryPair> pairs;
};
TrajectoryResult check_trajectory(const Robot& robot, const SafetyModelDescription& d,
                                  const std::vector<std::vector<double>>& rows);

// Tracking where the reference is free (#8): per row of the controller's
// reference (hycol-pilot's CSV: t_us, state, q_ref_<joint>) that the gateway
// relayed (state ARMED) and at whose configuration no model pair comes
// within its activation distance d0 (the safety layer has no reason to act
// there), the error |q - q_ref| of every joint against the simulated joints
// at the same time (hycol-motorsim's CSV: t_us, q_<joint>; a reference row
// without one is not counted). Throws InputError naming the file, line and
// column.
struct TrackingResult {
  std::uint64_t reference_rows = 0;  // rows of the reference file
  std::uint64_t free_rows = 0;       // ARMED, the reference free, the joints known at that time
  double max_error = 0;              // rad, over the free rows and every joint
  double rms_error = 0;              // rad, the same set
  std::string max_joint, max_time;   // where the largest error is (its t_us cell)
};
TrackingResult check_tracking(const SafetyModelDescription& d, const std::string& reference_csv,
                              const std::string& actual_csv);

// CSVs of joint positions, one configuration per row: hycol-motorsim's
// joints.csv (q_<joint>), hycol-pilot's pilot.csv (q_ref_<joint> and q_<joint>).
struct JointTable {
  std::string key_name;                // the key column's header ("" when there is none)
  std::vector<std::string> keys;       // per row, that column's cell as written (a time, say)
  std::vector<std::vector<double>> q;  // per row, the joint positions in the order asked for
};

// Reads the columns <prefix><joint> of every joint in `joints` (the model's
// actuated order) from a CSV whose first line is its header; blank lines are
// skipped. With a non-empty `key_column`, that column's cells are kept as
// they are written: required when `key_required`, otherwise used only when
// the header has it. Throws InputError naming the file, its line and the
// column: a missing column, a cell that is not a finite number, no rows.
JointTable read_joint_table(const std::string& path, const std::vector<std::string>& joints,
                            const std::string& prefix = "q_", const std::string& key_column = "",
                            bool key_required = false);

// The joint positions of a CSV with a header naming them q_<joint> (as
// hycol-motorsim --csv writes): one row per line, the model's joint order.
// Throws InputError naming the file, line and column.
std::vector<std::vector<double>> read_trajectory_csv(const std::string& path, const std::vector<std::string>& joints);

}  // namespace hycol
