// d_S by k-d tree, the NPY files and the d_S dataset on the bundled robot's shoulder.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "hycol/distance_dataset.hpp"
#include "hycol/npy.hpp"
#include "hycol/surface_distance.hpp"
#include "test_support.hpp"

namespace {

TEST(SurfaceDistance, KdTreeEqualsBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int n = 1; n <= 4; ++n) {
    Eigen::MatrixXd points(n, 700);
    for (Eigen::Index k = 0; k < points.size(); ++k) points.data()[k] = u(rng);
    const hycol::SurfaceDistance tree(points);
    for (int t = 0; t < 500; ++t) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = u(rng);
      Eigen::Index wt = -1, wb = -1;
      const double dt = tree.nearest(q.data(), &wt), db = hycol::nearest_brute_force(points, q.data(), &wb);
      EXPECT_DOUBLE_EQ(dt, db) << "n=" << n;
      EXPECT_DOUBLE_EQ((points.col(wt) - q).norm(), db);
    }
  }
}

TEST(SurfaceDistance, SpacingIsTheNearestOtherPoint) {
  Eigen::MatrixXd points(2, 3);
  points << 0, 1, 1, 0, 0, 3;
  const hycol::SurfaceDistance tree(points);
  EXPECT_DOUBLE_EQ(tree.spacing(0), 1.0);
  EXPECT_DOUBLE_EQ(tree.spacing(1), 1.0);
  EXPECT_DOUBLE_EQ(tree.spacing(2), 3.0);
}

TEST(SurfaceDistance, SurvivesAMove) {
  Eigen::MatrixXd points(2, 2);
  points << 0, 2, 0, 0;
  hycol::SurfaceDistance a(points);
  hycol::SurfaceDistance b(std::move(a));
  const double q[2] = {1.9, 0};
  EXPECT_NEAR(b.nearest(q, nullptr), 0.1, 1e-12);
}

TEST(Npy, RoundTripsAndRejectsDamage) {
  hycol::NpyArray a(3, 4);
  for (Eigen::Index k = 0; k < a.size(); ++k) a.data()[k] = 0.5 * static_cast<double>(k) - 1;
  const std::string bytes = hycol::encode_npy(a);
  EXPECT_EQ(bytes.substr(1, 5), "NUMPY");
  EXPECT_EQ((bytes.size() - 12 * 8) % 64, 0u) << "header padded to 64 bytes";
  EXPECT_EQ(hycol::decode_npy(bytes, "a.npy"), a);
  EXPECT_NE(hycol::test::input_error([&] { hycol::decode_npy(bytes.substr(0, bytes.size() - 8), "a.npy"); })
                .find("a.npy: "),
            std::string::npos);
  std::string wrong = bytes;
  wrong.replace(wrong.find("<f8"), 3, "<f4");
  EXPECT_NE(hycol::test::input_error([&] { hycol::decode_npy(wrong, "b.npy"); }).find("dtype"), std::string::npos);
}

struct SmallDataset {
  hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  hycol::JointSpaceProblem problem = hycol::joint_space_problem(robot, "base_link|FL_UPPER_LEG");
  static hycol::DatasetOptions options(unsigned threads) {
    hycol::DatasetOptions o;
    o.surface_points = 400;
    o.train = 600;
    o.validation = 500;
    o.test = 3000;
    o.grid_resolution = 24;
    o.threads = threads;
    return o;
  }
};

TEST(DistanceDataset, PairNamesAndJoints) {
  SmallDataset s;
  EXPECT_EQ(s.problem.pair, "FL_UPPER_LEG|base_link");
  EXPECT_EQ(s.problem.joint_names, (std::vector<std::string>{"FL_HAA", "FL_HFE"}));
  EXPECT_TRUE(s.problem.periodic[0] && s.problem.periodic[1]);
  EXPECT_NE(hycol::test::input_error([&] { hycol::joint_space_problem(s.robot, "base_link|nope"); }).find("'nope'"),
            std::string::npos);
  EXPECT_NE(hycol::test::input_error([&] { hycol::joint_space_problem(s.robot, "base_link"); }).find("BODY_A|BODY_B"),
            std::string::npos);
}

TEST(DistanceDataset, SignsComeFromFclAndDistancesFromTheSurface) {
  SmallDataset s;
  const hycol::JointSpaceDataset ds = hycol::build_dataset(s.robot, s.problem, SmallDataset::options(0));
  ASSERT_EQ(ds.test.size(), 3000);
  ASSERT_EQ(ds.grid.values.size(), 24 * 24);
  Eigen::MatrixXd all(2, ds.surface.cols() + ds.images.cols());
  all << ds.surface, ds.images;
  hycol::CollisionLabeler labeler(s.robot, s.problem, 1);
  const std::vector<std::uint8_t> truth = labeler(ds.test.q);
  Eigen::Index colliding = 0;
  for (Eigen::Index k = 0; k < ds.test.size(); ++k) {
    EXPECT_EQ(ds.test.colliding(k), truth[static_cast<std::size_t>(k)] == 1) << k;
    EXPECT_NEAR(std::abs(ds.test.d[k]), hycol::nearest_brute_force(all, ds.test.q.col(k).data(), nullptr), 1e-12);
    EXPECT_NEAR(ds.test.gradient(k).norm(), 1.0, 1e-9);
    colliding += ds.test.colliding(k);
  }
  // hookquad's shoulder collides in about 65% of the range.
  EXPECT_GT(colliding, 1500);
  EXPECT_LT(colliding, 2400);
  // Training data concentrates near S: half of it within a few sigma.
  Eigen::Index near = 0;
  for (Eigen::Index k = 0; k < ds.train.size(); ++k) near += std::abs(ds.train.d[k]) < 0.15;
  EXPECT_GT(near, 300);
}

TEST(DistanceDataset, SameBytesWhateverTheThreadCount) {
  SmallDataset s;
  const auto one = hycol::build_dataset(s.robot, s.problem, SmallDataset::options(1));
  const auto two = hycol::build_dataset(s.robot, s.problem, SmallDataset::options(2));
  EXPECT_EQ(one.surface, two.surface);
  EXPECT_EQ(one.train.q, two.train.q);
  EXPECT_EQ(one.train.d, two.train.d);
  EXPECT_EQ(one.test.d, two.test.d);
  EXPECT_EQ(one.grid.values, two.grid.values);
}

TEST(DistanceDataset, SavesAndLoadsBack) {
  SmallDataset s;
  const auto ds = hycol::build_dataset(s.robot, s.problem, SmallDataset::options(0));
  const std::string dir = hycol::test::temp_dir("dataset_roundtrip");
  hycol::save_dataset(dir, ds);
  for (const char* f : {"dataset.json", "surface.npy", "train.npy", "validation.npy", "test.npy", "grid.npy"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const auto back = hycol::load_dataset(dir, s.robot);
  EXPECT_EQ(back.problem.pair, ds.problem.pair);
  EXPECT_EQ(back.surface, ds.surface);
  EXPECT_EQ(back.images, ds.images);
  EXPECT_EQ(back.test.q, ds.test.q);
  EXPECT_EQ(back.test.d, ds.test.d);
  EXPECT_EQ(back.validation.witness, ds.validation.witness);
  EXPECT_EQ(back.grid.values, ds.grid.values);
  EXPECT_EQ(back.grid.resolution, ds.grid.resolution);
  const nlohmann::json meta = hycol::dataset_metadata(ds);
  EXPECT_EQ(meta["robot"], "hookquad");
  EXPECT_EQ(meta["joints"], (std::vector<std::string>{"FL_HAA", "FL_HFE"}));
  EXPECT_EQ(meta["seed"], 1);
  EXPECT_TRUE(meta.contains("tool_version"));
  // A dataset of another pair is refused.
  hycol::test::write_file(dir + "/dataset.json",
                          hycol::test::read_file(dir + "/dataset.json").replace(
                              hycol::test::read_file(dir + "/dataset.json").find("\"FL_HAA\""), 8, "\"FR_HAA\""));
  EXPECT_NE(hycol::test::input_error([&] { hycol::load_dataset(dir, s.robot); }).find("joints"), std::string::npos);
}

}  // namespace
