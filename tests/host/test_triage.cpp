// Pair triage on the bundled robot: classes, determinism, the JSON interface.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hycol/triage.hpp"
#include "test_support.hpp"

namespace {

const hycol::PairReport* find(const hycol::TriageResult& r, const std::string& name) {
  for (const auto& p : r.pairs)
    if (p.name == name) return &p;
  return nullptr;
}

class BundledTriage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new hycol::Robot(hycol::load_robot(hycol::test::bundled_config()));
    capsules_ = new hycol::RobotCapsules(hycol::robot_capsules(*robot_));
    hycol::TriageOptions o;
    o.samples = 30000;
    o.trust_capsule_bounds = false;
    result_ = new hycol::TriageResult(hycol::triage(*robot_, *capsules_, o));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete capsules_;
    delete robot_;
  }
  static hycol::Robot* robot_;
  static hycol::RobotCapsules* capsules_;
  static hycol::TriageResult* result_;
};
hycol::Robot* BundledTriage::robot_ = nullptr;
hycol::RobotCapsules* BundledTriage::capsules_ = nullptr;
hycol::TriageResult* BundledTriage::result_ = nullptr;

TEST_F(BundledTriage, HookShouldersAreJointSpaceOverHaaAndHfe) {
  for (const char* leg : {"FL", "FR", "HL", "HR"}) {
    const auto* p = find(*result_, hycol::pair_name("base_link", std::string(leg) + "_UPPER_LEG"));
    ASSERT_NE(p, nullptr) << leg;
    EXPECT_EQ(p->cls, hycol::PairClass::JointSpace) << p->name << ": " << p->reason;
    ASSERT_EQ(p->joints.size(), 2u);
    EXPECT_EQ(robot_->model.actuated_joint(p->joints[0]).name, std::string(leg) + "_HAA");
    EXPECT_EQ(robot_->model.actuated_joint(p->joints[1]).name, std::string(leg) + "_HFE");
    EXPECT_GE(p->mean_distance, 0.0);  // computed exactly
    EXPECT_LT(p->mean_distance, 0.005);
    EXPECT_GT(p->collision_rate, 0.2);
  }
}

TEST_F(BundledTriage, CrossingLegsAreCapsulePairsAndCapsulesAreConservative) {
  std::size_t capsule_pairs = 0;
  for (const auto& p : result_->pairs) {
    if (p.cls == hycol::PairClass::Capsule) ++capsule_pairs;
    // Fitted capsules contain the geometry: a mesh collision is always a capsule collision.
    EXPECT_EQ(p.capsule_false_negatives, 0u) << p.name;
  }
  EXPECT_GE(capsule_pairs, 20u);
  for (const char* name : {"FL_UPPER_LEG|HL_UPPER_LEG", "FL_LOWER_LEG|HL_LOWER_LEG", "FL_LOWER_LEG|FR_LOWER_LEG"}) {
    const auto* p = find(*result_, name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->cls, hycol::PairClass::Capsule) << name << ": " << p->reason;
    EXPECT_GT(p->collisions, 0u) << name;
  }
}

TEST_F(BundledTriage, ReportsAreConsistent) {
  for (const auto& p : result_->pairs) {
    EXPECT_EQ(p.samples, 30000u);
    EXPECT_NEAR(p.collision_rate, static_cast<double>(p.collisions) / 30000.0, 1e-15);
    EXPECT_LE(p.capsule_false_positives, p.capsule_collisions);
    if (p.mean_distance >= 0) {
      EXPECT_LE(p.min_distance, p.mean_distance + 1e-15) << p.name;
      EXPECT_GE(p.mean_distance, p.mean_distance_lower_bound - 1e-12) << p.name;
    }
    if (p.collisions > 0) {
      EXPECT_EQ(p.min_distance, 0.0);
    }
    EXPECT_FALSE(p.reason.empty());
    EXPECT_LT(p.name.substr(0, p.name.find('|')), p.name.substr(p.name.find('|') + 1));
  }
  // Names are sorted and unique.
  for (std::size_t i = 1; i < result_->pairs.size(); ++i) EXPECT_LT(result_->pairs[i - 1].name, result_->pairs[i].name);
}

TEST(Triage, ResultsDoNotDependOnTheThreadCount) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const hycol::RobotCapsules capsules = hycol::robot_capsules(robot);
  hycol::TriageOptions o;
  o.samples = 5000;  // several chunks
  o.distance_samples = 500;
  o.threads = 1;
  const auto one = hycol::triage(robot, capsules, o);
  o.threads = 3;
  const auto three = hycol::triage(robot, capsules, o);
  ASSERT_EQ(one.pairs.size(), three.pairs.size());
  for (std::size_t i = 0; i < one.pairs.size(); ++i) {
    EXPECT_EQ(one.pairs[i].collisions, three.pairs[i].collisions);
    EXPECT_EQ(one.pairs[i].capsule_false_positives, three.pairs[i].capsule_false_positives);
    EXPECT_EQ(one.pairs[i].mean_distance, three.pairs[i].mean_distance);  // bit for bit
    EXPECT_EQ(one.pairs[i].mean_distance_lower_bound, three.pairs[i].mean_distance_lower_bound);
    EXPECT_EQ(one.pairs[i].min_distance, three.pairs[i].min_distance);
    EXPECT_EQ(one.pairs[i].cls, three.pairs[i].cls);
  }
  o.seed = 2;
  const auto other = hycol::triage(robot, capsules, o);
  bool differs = false;
  for (std::size_t i = 0; i < one.pairs.size(); ++i) differs |= one.pairs[i].collisions != other.pairs[i].collisions;
  EXPECT_TRUE(differs) << "the seed changes the samples";
}

TEST(Triage, IgnorePairsAreReportedAsDisabled) {
  const std::string dir = hycol::test::temp_dir("ignore");
  hycol::test::write_file(dir + "/robot.yaml", "urdf: " + hycol::test::source_path("host/robots/hookquad/hookquad.urdf") +
                                                   "\nsampling_range:\n  default: [-pi, pi]\n"
                                                   "ignore_pairs:\n  - [FL_FOOT, FR_UPPER_LEG]\n");
  const hycol::Robot robot = hycol::load_robot(dir + "/robot.yaml");
  hycol::TriageOptions o;
  o.samples = 200;
  const auto r = hycol::triage(robot, hycol::robot_capsules(robot), o);
  ASSERT_EQ(r.disabled.size(), 1u);
  // The foot belongs to the lower-leg body.
  EXPECT_EQ(r.disabled[0].name, "FL_LOWER_LEG|FR_UPPER_LEG");
  EXPECT_EQ(r.disabled[0].reason, "robot config: ignore_pairs");
  for (const auto& p : r.pairs) EXPECT_NE(p.name, "FL_LOWER_LEG|FR_UPPER_LEG");
}

TEST(CliPairs, JsonInterfaceAndPairsFile) {
  const std::string dir = hycol::test::temp_dir("pairs");
  const auto r = hycol::test::run_cli({"pairs", hycol::test::bundled_config(), "--samples", "3000", "--seed", "5",
                                       "--json", "--output", dir + "/pairs.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  ASSERT_TRUE(out.contains("pairs"));
  ASSERT_FALSE(out["pairs"].empty());
  for (const auto& p : out["pairs"]) {
    for (const char* key : {"name", "class", "joints", "collision_rate", "capsule_false_positive_rate", "reason"})
      EXPECT_TRUE(p.contains(key)) << key;
    const std::string cls = p["class"];
    EXPECT_TRUE(cls == "never" || cls == "always" || cls == "capsule" || cls == "joint_space") << cls;
    const std::string name = p["name"];
    EXPECT_NE(name.find('|'), std::string::npos);
  }
  // The file holds the same document, and a second run writes the same bytes.
  const std::string first = hycol::test::read_file(dir + "/pairs.json");
  EXPECT_EQ(nlohmann::json::parse(first), out);
  const auto again = hycol::test::run_cli({"pairs", hycol::test::bundled_config(), "--samples", "3000", "--seed", "5",
                                           "--threads", "1", "--output", dir + "/pairs.json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const std::string second = hycol::test::read_file(dir + "/pairs.json");
  EXPECT_EQ(first, second);
  EXPECT_NE(again.out.find("joint_space"), std::string::npos);
}

TEST(CliPairs, BadSamplesIsUsageError) {
  const auto r = hycol::test::run_cli({"pairs", hycol::test::bundled_config(), "--samples", "0", "--no-write"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace

namespace {

// The committed pairs files are what the later stages read: they must be what
// the current code produces from the current inputs (same bytes).
void expect_pairs_file_fresh(const std::string& config, const std::string& committed) {
  const std::string dir = hycol::test::temp_dir("fresh");
  const auto r = hycol::test::run_cli({"pairs", config, "--output", dir + "/pairs.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(hycol::test::read_file(dir + "/pairs.json"), hycol::test::read_file(committed))
      << committed << " is stale: regenerate it with hycol pairs " << config;
}

TEST(PairsFile, BundledRobotPairsFileIsFresh) {
  expect_pairs_file_fresh(hycol::test::bundled_config(), hycol::test::source_path("host/robots/hookquad/pairs.json"));
}

TEST(PairsFile, Solo12PairsFileIsFresh) {
  HYCOL_REQUIRE_SHARED();
  expect_pairs_file_fresh(hycol::test::solo12_config(), hycol::test::source_path("host/robots/solo12/pairs.json"));
}

}  // namespace
