// The second half of `hycol train` and `hycol mirror`: a model's metrics on
// the dataset (test RMSE, offsets, lost range, certificate), metrics.json, the
// model file and, for 2 joints, the Fig. 5 pictures.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hycol/conservative_offset.hpp"
#include "hycol/distance_dataset.hpp"
#include "hycol/distance_model.hpp"

namespace hycol::cli {

struct ReportOptions {
  std::string dir;
  unsigned threads = 0;
  CertificateOptions certificate;
  bool plots = true;
  double train_seconds = 0, sample_seconds = 0;
  nlohmann::json training = nlohmann::json::object();
  nlohmann::json extra = nlohmann::json::object();  // merged into metrics.json
};

nlohmann::json evaluate_and_write(const Robot& robot, const JointSpaceDataset& dataset, const DistanceModel& model,
                                  const ReportOptions& options);

}  // namespace hycol::cli
