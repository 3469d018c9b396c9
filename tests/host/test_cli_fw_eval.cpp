// hycol-fw-eval, the firmware library on the host: its CSV interface, both
// variants, and its one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstdio>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "fw_models.hpp"
#include "test_support.hpp"

namespace {

struct FwEvalRun {
  int exit_code;
  std::string out, err;
};

// Runs hycol-fw-eval with `args`, `input` on stdin.
FwEvalRun fw_eval(const std::string& args, const std::string& input) {
  const std::string dir = hycol::test::temp_dir("fw_eval");
  hycol::test::write_file(dir + "/in.csv", input);
  const std::string cmd = std::string(HYCOL_FW_EVAL_PATH) + " " + args + " < " + dir + "/in.csv > " + dir +
                          "/out.csv 2> " + dir + "/err.txt";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, hycol::test::read_file(dir + "/out.csv"),
          hycol::test::read_file(dir + "/err.txt")};
}

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, by);) out.push_back(item);
  return out;
}

TEST(CliFwEval, HeaderNamesEveryPairThenTheTorquesAndOneLinePerInput) {
  const FwEvalRun r = fw_eval("--model hookquad", "# standing\n0,0,0,0,0,0,0,0,0,0,0,0\n\n"
                                           "0,1.2,-1.0,0,0,0,0,-1.3,1.9,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = split(r.out, '\n');
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> header = split(lines[0], ',');
  const hycol_model_f32& m = *hycol::fw::find_generated_model("hookquad")->float_tables;
  const std::size_t pairs = std::size_t(m.capsule_pair_count) + m.joint_space_pair_count;
  ASSERT_EQ(header.size(), pairs + m.joint_count);
  EXPECT_EQ(header[0], m.pair_names[0]);
  EXPECT_EQ(header[pairs], "tau_0");
  EXPECT_EQ(header.back(), "tau_" + std::to_string(m.joint_count - 1));
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split(lines[i], ',').size(), header.size());
  // The crossed left legs: the front and hind lower legs overlap (d < 0).
  const std::vector<std::string> crossed = split(lines[2], ',');
  std::size_t legs = 0;
  while (legs < pairs && header[legs] != "FL_LOWER_LEG|HL_LOWER_LEG") ++legs;
  ASSERT_LT(legs, pairs);
  EXPECT_LT(std::stod(crossed[legs]), 0.0);
}

TEST(CliFwEval, FixedPointAgreesWithFloat) {
  const std::string q = "0.3,1.2,-1.0,0.1,-0.4,0.9,0,-1.3,1.9,0.2,0.5,-0.7,1,2,3,-1,-2,-3,0.5,0.5,0.5,0,0,0\n";
  const FwEvalRun f = fw_eval("--model hookquad", q), x = fw_eval("--model hookquad --fixed", q);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_EQ(x.exit_code, 0) << x.err;
  const auto header = split(split(f.out, '\n')[0], ',');
  const auto a = split(split(f.out, '\n')[1], ','), b = split(split(x.out, '\n')[1], ',');
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(std::stod(a[i]), std::stod(b[i]), header[i].rfind("tau_", 0) == 0 ? 1e-3 : 1e-4) << header[i];
}

TEST(CliFwEval, BadInputIsAOneLineErrorNamingTheLine) {
  struct Case {
    std::string args, input, expected;
    int code;
  };
  const std::vector<Case> cases = {
      {"", "0,0,0\n", "stdin:1: expected 12 positions or 24 positions and velocities, got 3 values", 2},
      {"", "0,0,0,0,0,0,0,0,0,0,0,0\n0,0,x,0,0,0,0,0,0,0,0,0\n", "stdin:2: field 3 'x' is not a finite number", 2},
      {"", "0,0,0,0,0,0,0,0,0,0,0,nan\n", "stdin:1: field 12 'nan' is not a finite number", 2},
      {"", "0,0,0,0,0,0,0,0,0,0,0,150\n", "stdin:1: the firmware rejected the input: HYCOL_ERROR_INPUT", 2},
      {"--fixed", "0,0,0,0,0,0,0,0,0,0,0,20\n", "stdin:1: q_11 = 20.000000 is outside the fixed-point range", 2},
      {"--model nosuch", "", "--model nosuch: no such generated model", 2},
  };
  for (const Case& c : cases) {
    const FwEvalRun r = fw_eval(c.args, c.input);
    EXPECT_EQ(r.exit_code, c.code) << c.input;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(CliFwEval, ListsTheLinkedModels) {
  const FwEvalRun r = fw_eval("--list", "");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("hookquad hycol 0.1.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solo12 hycol 0.1.0"), std::string::npos) << r.out;
}

}  // namespace
