// Dataset options shared by `hycol sample` and `hycol train` (which samples
// first when its folder holds no dataset).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "hycol/distance_dataset.hpp"

namespace hycol::cli {

void add_sample_options(CLI::App& cmd, DatasetOptions& options);
void print_dataset_summary(const JointSpaceDataset& dataset, const std::string& dir);

// DIR's dataset for `problem`, or, when DIR has none (or `resample`), a new
// one sampled and saved there; *sample_seconds gets the sampling time (0 when read).
JointSpaceDataset dataset_in(const Robot& robot, const JointSpaceProblem& problem, const std::string& dir,
                             const DatasetOptions& options, bool resample, double* sample_seconds);

}  // namespace hycol::cli
