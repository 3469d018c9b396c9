// `hycol collide` on the bundled robot, whose primitives give closed forms.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

const std::string kZero = "0,0,0,0,0,0,0,0,0,0,0,0";

TEST(CliCollide, StandingShoulderGapIsTheSocketClearance) {
  const auto r = hycol::test::run_cli({"collide", hycol::test::bundled_config(), "--q", kZero, "--pair",
                                       "base_link:FL_UPPER_LEG", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  ASSERT_EQ(out["pairs"].size(), 1u);
  const auto& p = out["pairs"][0];
  EXPECT_FALSE(p["collision"].get<bool>());
  // Ball (r = 0.02) centred at the hip, z = 0; cradle top at z = -0.025.
  EXPECT_NEAR(p["distance"].get<double>(), 0.005, 1e-9);
  EXPECT_NEAR(p["point_a"][2].get<double>(), -0.025, 1e-9);
  EXPECT_NEAR(p["point_b"][2].get<double>(), -0.020, 1e-9);
  EXPECT_EQ(p["element_a"], "cradle_FL");
  EXPECT_EQ(p["element_b"], "FL_ball");
}

TEST(CliCollide, CrossedLegsCollideAndAreListedFirst) {
  // FL thigh swung back, HL thigh swung forward: the thighs meet under the body.
  const auto r = hycol::test::run_cli(
      {"collide", hycol::test::bundled_config(), "--q=0,1.2,-1.0,0,0,0,0,-1.3,1.9,0,0,0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  bool thighs = false;
  bool seen_free = false;
  for (const auto& p : out["pairs"]) {
    const bool hit = p["collision"].get<bool>();
    EXPECT_FALSE(hit && seen_free) << "colliding pairs must come first";
    seen_free = seen_free || !hit;
    if (p["a"] == "FL_UPPER_LEG" && p["b"] == "HL_UPPER_LEG") thighs = hit;
  }
  EXPECT_TRUE(thighs);
  EXPECT_EQ(out["checked_pairs"], out["pairs"].size());
  EXPECT_GE(out["colliding_pairs"].get<int>(), 2);
}

TEST(CliCollide, BadPairIsAnInputError) {
  const auto r = hycol::test::run_cli({"collide", hycol::test::bundled_config(), "--q", kZero, "--pair", "base_link"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--pair"), std::string::npos);
  const auto nogeom =
      hycol::test::run_cli({"collide", hycol::test::bundled_config(), "--q", kZero, "--pair", "base_link:imu_link"});
  EXPECT_EQ(nogeom.exit_code, 2);
  EXPECT_NE(nogeom.err.find("imu_link"), std::string::npos);
}

}  // namespace
