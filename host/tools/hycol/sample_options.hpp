// Dataset options shared by `hycol sample` and `hycol train` (which samples
// first when its folder holds no dataset).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "hycol/distance_dataset.hpp"

namespace hycol::cli {

void add_sample_options(CLI::App& cmd, DatasetOptions& options);
void print_dataset_summary(const JointSpaceDataset& dataset, const std::string& dir);

}  // namespace hycol::cli
