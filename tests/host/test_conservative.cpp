// Solo-12 triage on 100,000 random configurations in [-pi, pi]^12: the
// classification the paper's analysis predicts, and the fitted capsules are
// conservative — for every capsule pair, a mesh collision is a capsule
// collision (zero false negatives). The false-positive rates are printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "hycol/triage.hpp"
#include "test_support.hpp"

namespace {

TEST(Solo12Triage, ClassesAndZeroCapsuleFalseNegativesOn100000Configurations) {
  HYCOL_REQUIRE_SHARED();
  const hycol::Robot robot = hycol::load_robot(hycol::test::solo12_config());
  const hycol::RobotCapsules capsules = hycol::robot_capsules(robot);
  hycol::TriageOptions options;
  options.samples = 100000;
  options.trust_capsule_bounds = false;  // test the meshes independently of the capsules
  const hycol::TriageResult r = hycol::triage(robot, capsules, options);

  const char* const legs[4] = {"FL", "FR", "HL", "HR"};
  std::set<std::string> shoulders, leg_pairs;
  for (const char* leg : legs) shoulders.insert(hycol::pair_name("base_link", std::string(leg) + "_UPPER_LEG"));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (const char* si : {"_UPPER_LEG", "_LOWER_LEG"})
        for (const char* sj : {"_UPPER_LEG", "_LOWER_LEG"})
          if (i != j) leg_pairs.insert(hycol::pair_name(std::string(legs[i]) + si, std::string(legs[j]) + sj));
  ASSERT_EQ(leg_pairs.size(), 24u);

  std::size_t capsule_legs = 0, never_legs = 0, seen_shoulders = 0;
  std::printf("%-28s %-11s %9s %9s %9s  %s\n", "pair", "class", "collide", "caps FP", "caps FN", "reason");
  for (const hycol::PairReport& p : r.pairs) {
    std::printf("%-28s %-11s %8.3f%% %8.3f%% %9llu  %s\n", p.name.c_str(), hycol::pair_class_name(p.cls),
                100 * p.collision_rate, 100 * p.capsule_false_positive_rate,
                static_cast<unsigned long long>(p.capsule_false_negatives), p.reason.c_str());
    if (p.cls == hycol::PairClass::Capsule) {
      EXPECT_EQ(p.capsule_false_negatives, 0u) << p.name;
    }
    if (shoulders.count(p.name)) {
      ++seen_shoulders;
      EXPECT_EQ(p.cls, hycol::PairClass::JointSpace) << p.name << ": " << p.reason;
    }
    if (leg_pairs.count(p.name)) {
      EXPECT_TRUE(p.cls == hycol::PairClass::Capsule || p.cls == hycol::PairClass::Never) << p.name << ": " << p.reason;
      capsule_legs += p.cls == hycol::PairClass::Capsule;
      never_legs += p.cls == hycol::PairClass::Never;
      RecordProperty(p.name + "_capsule_fp_rate", std::to_string(p.capsule_false_positive_rate));
    }
  }
  EXPECT_EQ(seen_shoulders, 4u);
  EXPECT_EQ(capsule_legs + never_legs, 24u);
  // As in the paper, 20 of the 24 are kept: the front and hind upper legs
  // (hips 0.389 m apart, 0.16 m thighs) cannot reach each other.
  EXPECT_EQ(capsule_legs, 20u);
  for (const hycol::PairReport& p : r.pairs) {
    const bool front_hind_thighs = p.name.find("UPPER_LEG|") != std::string::npos &&
                                   p.name.substr(p.name.find('|')).find("UPPER_LEG") != std::string::npos &&
                                   p.name[0] != p.name[p.name.find('|') + 1];
    if (leg_pairs.count(p.name) && front_hind_thighs) {
      EXPECT_EQ(p.cls, hycol::PairClass::Never) << p.name << ": " << p.reason;
    }
  }
  std::printf("leg-to-leg pairs: %zu capsule, %zu never\n", capsule_legs, never_legs);
}

}  // namespace
