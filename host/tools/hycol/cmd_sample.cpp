// hycol sample ROBOT --pair NAME -o DIR [--points N] [--seed S] [--test N] ...
// The d_S dataset of one pair: collision-surface samples, labelled training,
// validation and test configurations, d_S on a grid (docs/joint-space.md).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli_common.hpp"
#include "hycol/distance_dataset.hpp"
#include "hycol/error.hpp"
#include "sample_options.hpp"

namespace hycol::cli {

void add_sample_options(CLI::App& cmd, DatasetOptions& o) {
  cmd.add_option("--points", o.surface_points, "Collision-surface points (0: 10,000 for 2 joints, 50,000 above)")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "Random seed")->capture_default_str();
  cmd.add_option("--train", o.train, "Training configurations (0: 20,000 for 2 joints, 60,000 above)")
      ->capture_default_str();
  cmd.add_option("--validation", o.validation,
                 "Validation configurations, which tune the empirical offset (0: 200,000 / 400,000)")
      ->capture_default_str();
  cmd.add_option("--test", o.test, "Held-out test configurations, uniform in the range")->capture_default_str();
  cmd.add_option("--near-share", o.near_share,
                 "Share of training and validation configurations drawn near S (the rest uniform)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd.add_option("--near-sigma", o.near_sigma, "Spread of the configurations drawn near S (rad)")->capture_default_str();
  cmd.add_option("--grid", o.grid_resolution, "d_S grid nodes per joint (0: 256 for 2 joints, 64 for 3, 24 for 4)")
      ->capture_default_str();
  cmd.add_option("--tolerance", o.tolerance, "Surface bisection tolerance (rad)")->capture_default_str();
  cmd.add_option("--threads", o.threads, "Worker threads (0: every core); results do not depend on it")
      ->capture_default_str();
}

void print_dataset_summary(const JointSpaceDataset& ds, const std::string& dir) {
  auto count_colliding = [](const DistanceSet& s) {
    Eigen::Index c = 0;
    for (Eigen::Index k = 0; k < s.size(); ++k) c += s.colliding(k);
    return c;
  };
  std::printf("%s %s over %zu joints:", ds.problem.robot.c_str(), ds.problem.pair.c_str(), ds.problem.joints.size());
  for (const std::string& j : ds.problem.joint_names) std::printf(" %s", j.c_str());
  std::printf("\n  surface: %lld points + %lld images, spacing median %.2e max %.2e rad, %.1f s\n",
              static_cast<long long>(ds.surface.cols()), static_cast<long long>(ds.images.cols()),
              ds.surface_spacing_median, ds.surface_spacing_max, ds.seconds_sampling);
  std::printf("  train %lld, validation %lld, test %lld (%.1f%% colliding), grid %lld nodes: labelled in %.1f s\n",
              static_cast<long long>(ds.train.size()), static_cast<long long>(ds.validation.size()),
              static_cast<long long>(ds.test.size()),
              100.0 * static_cast<double>(count_colliding(ds.test)) / static_cast<double>(ds.test.size()),
              static_cast<long long>(ds.grid.values.size()), ds.seconds_labelling);
  if (!dir.empty()) std::printf("wrote %s\n", dir.c_str());
}

JointSpaceDataset dataset_in(const Robot& robot, const JointSpaceProblem& problem, const std::string& dir,
                             const DatasetOptions& options, bool resample, double* sample_seconds) {
  *sample_seconds = 0;
  if (!resample && std::filesystem::exists(dir + "/dataset.json")) {
    JointSpaceDataset ds = load_dataset(dir, robot);
    if (ds.problem.pair != problem.pair)
      throw InputError(dir + "/dataset.json: pair: holds " + ds.problem.pair + ", not " + problem.pair);
    return ds;
  }
  const auto t0 = std::chrono::steady_clock::now();
  ProgressReporter progress;
  JointSpaceDataset ds = build_dataset(robot, problem, options, std::ref(progress));
  save_dataset(dir, ds);
  *sample_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_dataset_summary(ds, dir);
  return ds;
}

Command register_sample(CLI::App& app) {
  auto* cmd = app.add_subcommand("sample", "Sample a pair's collision surface and its joint-space distance dataset");
  struct Args {
    RobotArgs robot;
    std::string pair, dir;
    DatasetOptions dataset;
  };
  auto args = std::make_shared<Args>();
  add_robot_args(*cmd, args->robot);
  cmd->add_option("--pair", args->pair, "Body pair BODY_A|BODY_B, as named by `hycol pairs`")->required();
  cmd->add_option("-o,--output", args->dir, "Dataset folder (created)")->required();
  add_sample_options(*cmd, args->dataset);
  return [args]() {
    const Robot robot = load(args->robot);
    const JointSpaceProblem problem = joint_space_problem(robot, args->pair);
    ProgressReporter progress;
    const JointSpaceDataset ds = build_dataset(robot, problem, args->dataset, std::ref(progress));
    save_dataset(args->dir, ds);
    print_dataset_summary(ds, args->dir);
    return 0;
  };
}

}  // namespace hycol::cli
