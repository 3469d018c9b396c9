// hycol sample / hycol train end to end: the interface keys of metrics.json,
// the dataset folder, errors, and the CI-sized Solo-12 shoulder run of #4.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using nlohmann::json;
const char* kShoulder = "base_link|FL_UPPER_LEG";

json read_json(const std::string& path) {
  const std::string text = hycol::test::read_file(path);
  EXPECT_FALSE(text.empty()) << path;
  return text.empty() ? json() : json::parse(text);
}

TEST(CliTrain, SampleThenTrainOnTheBundledRobot) {
  const std::string dir = hycol::test::temp_dir("cli_train_hookquad");
  const auto sampled = hycol::test::run_cli({"sample", hycol::test::bundled_config(), "--pair", kShoulder, "-o", dir,
                                             "--points", "800", "--train", "3000", "--validation", "3000", "--test",
                                             "20000", "--grid", "48"});
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  EXPECT_NE(sampled.err.find("surface: "), std::string::npos) << "progress lines on a pipe";
  const json meta = read_json(dir + "/dataset.json");
  EXPECT_EQ(meta["pair"], "FL_UPPER_LEG|base_link");
  EXPECT_EQ(meta["test"], 20000);
  const auto trained = hycol::test::run_cli(
      {"train", hycol::test::bundled_config(), "--pair", kShoulder, "--model", "4,8,1", "-o", dir, "--iterations", "30"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const json m = read_json(dir + "/metrics.json");
  for (const char* key : {"pair", "model", "joints", "rmse", "lost_range_pct", "false_negatives", "test_size",
                          "offset_empirical", "offset_certified", "train_seconds"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_EQ(m["pair"], "FL_UPPER_LEG|base_link");
  EXPECT_EQ(m["model"], json::array({4, 8, 1}));
  EXPECT_EQ(m["joints"], json::array({"FL_HAA", "FL_HFE"}));
  EXPECT_EQ(m["test_size"], 20000);
  EXPECT_GE(m["offset_certified"].get<double>(), m["offset_empirical"].get<double>());
  EXPECT_EQ(m["false_negatives_certified"], 0);
  for (const char* f : {"mlp-4-8-1.json", "mlp-4-8-1/fig5.svg", "mlp-4-8-1/fig5_truth.png",
                        "mlp-4-8-1/fig5_classification.png", "mlp-4-8-1/fig5_scatter.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const json saved = read_json(dir + "/mlp-4-8-1.json");
  EXPECT_EQ(saved["model_data"]["parameters"].size(), 49u);

  // The baselines on the same data.
  const auto fourier = hycol::test::run_cli(
      {"train", hycol::test::bundled_config(), "--pair", kShoulder, "--model", "fourier:40", "-o", dir, "--no-plots"});
  ASSERT_EQ(fourier.exit_code, 0) << fourier.err;
  EXPECT_EQ(read_json(dir + "/metrics.json")["model"], "fourier:40");
  const auto svm = hycol::test::run_cli({"train", hycol::test::bundled_config(), "--pair", kShoulder, "--model", "svm",
                                         "-o", dir, "--no-plots", "--svm-max-train", "1000"});
  ASSERT_EQ(svm.exit_code, 0) << svm.err;
  const json ms = read_json(dir + "/metrics.json");
  EXPECT_EQ(ms["model"], "svm");
  EXPECT_GT(ms["size"].get<int>(), 0);

  // The right shoulder from the left one's network, checked on its own samples.
  const std::string fr = hycol::test::temp_dir("cli_train_hookquad_fr");
  const auto mirrored = hycol::test::run_cli({"mirror", hycol::test::bundled_config(), "--pair",
                                              "base_link|FR_UPPER_LEG", "--from", dir, "--model", "4,8,1", "-o", fr,
                                              "--points", "800", "--train", "3000", "--validation", "3000", "--test",
                                              "20000", "--grid", "48", "--no-plots"});
  ASSERT_EQ(mirrored.exit_code, 0) << mirrored.err;
  const json mm = read_json(fr + "/metrics.json");
  EXPECT_EQ(mm["pair"], "FR_UPPER_LEG|base_link");
  EXPECT_EQ(mm["mirror_of"], "FL_UPPER_LEG|base_link");
  EXPECT_EQ(mm["joints"], json::array({"FR_HAA", "FR_HFE"}));
  // A true mirror image: the network is as good on the right as on the left.
  EXPECT_NEAR(mm["rmse_band"].get<double>(), m["rmse_band"].get<double>(), 0.2 * m["rmse_band"].get<double>());
  EXPECT_LE(mm["false_negatives_source_offset"].get<int>(), 2);
  EXPECT_EQ(mm["false_negatives_certified"], 0);
  // Without its sign flip the same network is far off: the check can fail.
  const std::string wrong = hycol::test::temp_dir("cli_train_hookquad_wrong");
  hycol::test::write_file(wrong + "/robot.yaml",
                          "name: hookquad\nurdf: " + hycol::test::source_path("host/robots/hookquad/hookquad.urdf") +
                              "\nsampling_range: {default: [-pi, pi]}\n"
                              "joint_space:\n  FR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [1, 1]}\n");
  const auto unflipped = hycol::test::run_cli({"mirror", wrong + "/robot.yaml", "--pair", "base_link|FR_UPPER_LEG",
                                               "--from", dir, "--model", "4,8,1", "-o", fr, "--no-plots"});
  ASSERT_EQ(unflipped.exit_code, 0) << unflipped.err;
  EXPECT_GT(read_json(fr + "/metrics.json")["false_negatives_source_offset"].get<int>(), 100);
}

TEST(CliTrain, BadInputIsAOneLineErrorAndWritesNothing) {
  const std::string dir = hycol::test::temp_dir("cli_train_errors");
  const std::string out = dir + "/never";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"train", hycol::test::bundled_config(), "--pair", kShoulder, "--model", "6,8,1", "-o", out},
        {"train", hycol::test::bundled_config(), "--pair", kShoulder, "--model", "fourier:x", "-o", out},
        {"sample", hycol::test::bundled_config(), "--pair", "base_link|nope", "-o", out},
        {"sample", hycol::test::bundled_config(), "--pair", "FL_UPPER_LEG", "-o", out}}) {
    const auto r = hycol::test::run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args[4];
    EXPECT_EQ(r.err.rfind("hycol: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The CI-sized run: Solo-12's FL shoulder, [4,8,1], plain least
// squares as in the paper, the default 8 restarts (kept by validation RMSE).
// Its bytes are the same on every machine (test_reproducibility); the bounds
// come from the spread over dataset seeds 1..10 of this same run
// (docs/joint-space.md §10): RMSE 0.0507 (seed 1, this test) to 0.0607, band
// RMSE up to 0.0280, one empirical false negative in two of the seeds, never
// a certified one. Bounds: the largest of the ten plus 10 %, and the empirical
// offset (an estimate) allowed twice the worst count seen.
TEST(CliTrain, Solo12ShoulderCiSized) {
  HYCOL_REQUIRE_SHARED();
  const std::string dir = hycol::test::temp_dir("cli_train_solo12");
  const auto r = hycol::test::run_cli({"train", hycol::test::solo12_config(), "--pair", kShoulder, "--model", "4,8,1",
                                       "-o", dir, "--points", "3000", "--train", "20000", "--validation", "60000",
                                       "--test", "200000", "--grid", "128", "--cutoff", "0", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = read_json(dir + "/metrics.json");
  RecordProperty("rmse", hycol::test::sci(m["rmse"].get<double>()));
  RecordProperty("lost_range_pct", hycol::test::sci(m["lost_range_pct"].get<double>()));
  EXPECT_LE(m["rmse"].get<double>(), 0.067);
  EXPECT_LE(m["rmse_band"].get<double>(), 0.031);
  EXPECT_LE(m["false_negatives"].get<int>(), 2);
  EXPECT_EQ(m["false_negatives_certified"], 0);
  EXPECT_GE(m["offset_certified"].get<double>(), m["offset_empirical"].get<double>());
  EXPECT_EQ(m["training"]["restarts"], 8);
  EXPECT_EQ(m["training"]["starts"].size(), 8u);
}

}  // namespace
