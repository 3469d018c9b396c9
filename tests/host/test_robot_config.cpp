// The robot config (robot.yaml): schema checks with file:line: key messages,
// and load_robot combining it with a small URDF.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "hycol/error.hpp"
#include "hycol/robot_config.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hycol::InputError;
using hycol::test::input_error;
using hycol::test::temp_dir;
using hycol::test::write_file;

namespace {

// Primitives only. Actuated joints in document order: j_a (revolute, limits
// [-1, 1]), j_b (continuous), j_c (prismatic, [0, 0.5]); j_fixed is fixed.
const char* const kUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"><collision><geometry><box size="0.4 0.3 0.2"/></geometry></collision></link>
  <link name="link_a"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link_b"><collision><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision></link>
  <link name="tip"/>
  <link name="link_c"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j_a" type="revolute">
    <parent link="base"/><child link="link_a"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="2" velocity="3"/>
  </joint>
  <joint name="j_b" type="continuous">
    <parent link="link_a"/><child link="link_b"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="j_fixed" type="fixed"><parent link="link_b"/><child link="tip"/><origin xyz="0 0 0.3"/></joint>
  <joint name="j_c" type="prismatic">
    <parent link="base"/><child link="link_c"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
</robot>
)";

struct Files {
  std::string dir;
  std::string config;
};

// A folder with tiny.urdf and robot.yaml holding `yaml`.
Files write_robot(const std::string& yaml, const std::string& name = "robot") {
  Files f;
  f.dir = temp_dir(name);
  write_file(f.dir + "/tiny.urdf", kUrdf);
  f.config = f.dir + "/robot.yaml";
  write_file(f.config, yaml);
  return f;
}

std::string write_config(const std::string& yaml) { return write_robot(yaml, "config").config; }

hycol::LoadOptions hermetic() {
  hycol::LoadOptions o;
  o.use_ros_package_path = false;
  return o;
}


// The message names "FILE:LINE: KEY" and contains `fragment`, on one line.
void expect_error_at(const std::string& what, const std::string& file, int line, const std::string& key,
                     const std::string& fragment) {
  const std::string where = file + ":" + std::to_string(line) + ": " + key + ":";
  EXPECT_EQ(what.rfind(where, 0), 0u) << "expected to start with '" << where << "': " << what;
  EXPECT_NE(what.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
}

void expect_config_error(const std::string& yaml, int line, const std::string& key, const std::string& fragment) {
  SCOPED_TRACE(yaml);
  const std::string path = write_config(yaml);
  expect_error_at(input_error([&] { hycol::load_robot_config(path); }), path, line, key, fragment);
}

// ---------------------------------------------------------------- parsing

TEST(RobotConfig, FullRoundTrip) {
  const std::string path = write_config(R"(# A comment first.
name: my_robot
urdf: package://zeta/robots/r.urdf
srdf: srdf/r.srdf
package_paths:
  zeta: ../zeta_pkg
  alpha: /opt/alpha
joints: [j_c, j_a,
         j_b]
sampling_range:
  default: [-pi, pi]
  j_a: [-pi/2, 2*pi]
  j_b: [-3*pi/4, 0.25]
  j_c: [-0.5, 1e-1]
ignore_pairs:
  - [base, link_a]
  - [link_b, tip]
)");
  const hycol::RobotConfig c = hycol::load_robot_config(path);
  EXPECT_EQ(c.path, path);
  EXPECT_EQ(c.name, "my_robot");
  EXPECT_EQ(c.urdf, "package://zeta/robots/r.urdf");
  EXPECT_EQ(c.srdf, "srdf/r.srdf");
  // File order, not sorted.
  ASSERT_EQ(c.package_paths.size(), 2u);
  EXPECT_EQ(c.package_paths[0], std::make_pair(std::string("zeta"), std::string("../zeta_pkg")));
  EXPECT_EQ(c.package_paths[1], std::make_pair(std::string("alpha"), std::string("/opt/alpha")));
  EXPECT_EQ(c.joint_order, (std::vector<std::string>{"j_c", "j_a", "j_b"}));
  EXPECT_EQ(c.joint_order_line, 8);
  ASSERT_TRUE(c.default_sampling_range.has_value());
  EXPECT_DOUBLE_EQ(c.default_sampling_range->lower, -M_PI);
  EXPECT_DOUBLE_EQ(c.default_sampling_range->upper, M_PI);
  ASSERT_EQ(c.sampling_range.size(), 3u) << "'default' is not a joint";
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_a").lower, -M_PI / 2);
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_a").upper, 2 * M_PI);
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_b").lower, -3 * M_PI / 4);
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_b").upper, 0.25);
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_c").lower, -0.5);
  EXPECT_DOUBLE_EQ(c.sampling_range.at("j_c").upper, 0.1);
  EXPECT_EQ(c.sampling_range_line.at("j_a"), 12);
  EXPECT_EQ(c.sampling_range_line.at("j_c"), 14);
  ASSERT_EQ(c.ignore_pairs.size(), 2u);
  EXPECT_EQ(c.ignore_pairs[0], std::make_pair(std::string("base"), std::string("link_a")));
  EXPECT_EQ(c.ignore_pairs[1], std::make_pair(std::string("link_b"), std::string("tip")));
  EXPECT_EQ(c.ignore_pairs_line, (std::vector<int>{16, 17}));
}

TEST(RobotConfig, MinimalConfig) {
  const std::string path = write_config("urdf: tiny.urdf\n");
  const hycol::RobotConfig c = hycol::load_robot_config(path);
  EXPECT_EQ(c.urdf, "tiny.urdf");
  EXPECT_EQ(c.name, "");
  EXPECT_EQ(c.srdf, "");
  EXPECT_TRUE(c.package_paths.empty());
  EXPECT_TRUE(c.joint_order.empty());
  EXPECT_FALSE(c.default_sampling_range.has_value());
  EXPECT_TRUE(c.sampling_range.empty());
  EXPECT_TRUE(c.ignore_pairs.empty());
}

TEST(RobotConfig, MultiplesOfPi) {
  struct Case {
    const char* text;
    double value;
  };
  const Case cases[] = {{"pi", M_PI},         {"-pi", -M_PI},          {"pi/2", M_PI / 2},    {"-pi/2", -M_PI / 2},
                        {"-3*pi/4", -0.75 * M_PI}, {"2*pi", 2 * M_PI}, {"+pi", M_PI},         {"0.5*pi", 0.5 * M_PI},
                        {"-pi / 3", -M_PI / 3},   {"1.5", 1.5},       {"-2e-1", -0.2},       {"0", 0.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    // Quoted and unquoted YAML scalars are the same text.
    for (const std::string& quote : {std::string(""), std::string("\"")}) {
      const std::string path = write_config("urdf: tiny.urdf\nsampling_range:\n  j: [" + quote + c.text + quote +
                                            ", 100]\n");
      const hycol::RobotConfig config = hycol::load_robot_config(path);
      EXPECT_DOUBLE_EQ(config.sampling_range.at("j").lower, c.value);
    }
  }
}

TEST(RobotConfig, NotANumber) {
  for (const char* text : {"pie", "2pi", "pi*2", "pi/", "pi/0", "3*pi/-4", "*pi", "x", "nan", "inf", "1e400", "pi pi"}) {
    // Quoted: "*pi" would be a YAML alias.
    expect_config_error(std::string("urdf: tiny.urdf\nsampling_range:\n  j_a: [\"") + text + "\", 100]\n", 3,
                        "sampling_range.j_a", "expected a number or a multiple of pi");
  }
}

// ---------------------------------------------------------------- schema errors

TEST(RobotConfigErrors, UnknownTopLevelKey) {
  expect_config_error("name: x\nurdf: tiny.urdf\ncolour: red\n", 3, "colour", "unknown key");
  // The message lists the valid keys.
  expect_config_error("urdf: tiny.urdf\njoint: [a]\n", 2, "joint", "joints");
}

TEST(RobotConfigErrors, WrongTypes) {
  expect_config_error("urdf: tiny.urdf\njoints: 3\n", 2, "joints", "expected a list");
  expect_config_error("urdf: tiny.urdf\njoints: [j_a, [x]]\n", 2, "joints", "expected a string");
  expect_config_error("urdf: [a, b]\n", 1, "urdf", "expected a string");
  expect_config_error("urdf: tiny.urdf\nname: {a: 1}\n", 2, "name", "expected a string");
  expect_config_error("urdf: tiny.urdf\nsrdf: [x]\n", 2, "srdf", "expected a string");
  expect_config_error("urdf: tiny.urdf\npackage_paths: [a]\n", 2, "package_paths", "expected a mapping");
  expect_config_error("urdf: tiny.urdf\npackage_paths:\n  p: [1]\n", 3, "package_paths.p", "expected a string");
  expect_config_error("urdf: tiny.urdf\nsampling_range: 3\n", 2, "sampling_range", "expected a mapping");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  X: [1]\n", 3, "sampling_range.X", "expected [lower, upper]");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  X: [1, 2, 3]\n", 3, "sampling_range.X",
                      "expected [lower, upper]");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  default: 5\n", 3, "sampling_range.default",
                      "expected [lower, upper]");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  X: [[1], 2]\n", 3, "sampling_range.X", "expected a number");
  expect_config_error("urdf: tiny.urdf\nignore_pairs: 3\n", 2, "ignore_pairs", "expected a list");
  expect_config_error("urdf: tiny.urdf\nignore_pairs:\n  - [a, b]\n  - [a]\n", 4, "ignore_pairs", "expected [link, link]");
  expect_config_error("urdf: tiny.urdf\nignore_pairs:\n  - [a, [b]]\n", 3, "ignore_pairs", "expected a string");
}

TEST(RobotConfigErrors, LowerNotBelowUpper) {
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  j_a: [2, 1]\n", 3, "sampling_range.j_a", "lower must be below upper");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  j_a: [pi, pi]\n", 3, "sampling_range.j_a",
                      "lower must be below upper");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  default: [pi, -pi]\n", 3, "sampling_range.default",
                      "lower must be below upper");
}

TEST(RobotConfigErrors, UrdfMissing) {
  // Reported at the mapping that lacks it.
  expect_config_error("name: x\nsrdf: a.srdf\n", 1, "urdf", "required key is missing");
  expect_config_error("# header\n\nname: x\n", 3, "urdf", "required key is missing");
}

TEST(RobotConfigErrors, EmptyValueIsReportedAtItsKey) {
  // yaml-cpp marks an empty value on the line after its key.
  expect_config_error("name:\nurdf: tiny.urdf\n", 1, "name", "missing value");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  j_a:\n  j_b: [0, 1]\n", 3, "sampling_range.j_a",
                      "missing value");
  expect_config_error("urdf: tiny.urdf\npackage_paths:\n  p:\n", 3, "package_paths.p", "missing value");
}

TEST(RobotConfigErrors, NonScalarKeys) {
  // Used to escape as a yaml-cpp "bad conversion" (not an InputError).
  expect_config_error("[a, b]: 1\nurdf: tiny.urdf\n", 1, "top level", "expected a name as key");
  expect_config_error("urdf: tiny.urdf\nsampling_range:\n  [a]: [0, 1]\n", 3, "sampling_range", "expected a name as key");
  expect_config_error("urdf: tiny.urdf\npackage_paths:\n  {a: 1}: x\n", 3, "package_paths", "expected a name as key");
}

TEST(RobotConfigErrors, MalformedYaml) {
  {
    const std::string path = write_config("urdf: tiny.urdf\n  bad: : x\n");
    const std::string what = input_error([&] { hycol::load_robot_config(path); });
    EXPECT_EQ(what.rfind(path + ":2: malformed YAML", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  {
    const std::string path = write_config("name: x\nurdf: tiny.urdf\njoints: [a, b\n");
    const std::string what = input_error([&] { hycol::load_robot_config(path); });
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("malformed YAML"), std::string::npos) << what;
    // The unterminated list starts on line 3; yaml-cpp notices at the end of the file.
    const int line = std::stoi(what.substr(path.size() + 1));
    EXPECT_GE(line, 3) << what;
    EXPECT_LE(line, 4) << what;
  }
}

TEST(RobotConfigErrors, NotAMappingOrMissing) {
  for (const char* yaml : {"- a\n- b\n", "", "just text\n"}) {
    SCOPED_TRACE(yaml);
    const std::string path = write_config(yaml);
    const std::string what = input_error([&] { hycol::load_robot_config(path); });
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("mapping"), std::string::npos) << what;
  }
  const std::string missing = temp_dir("none") + "/robot.yaml";
  const std::string what = input_error([&] { hycol::load_robot_config(missing); });
  EXPECT_EQ(what.rfind(missing + ":", 0), 0u) << what;
  EXPECT_NE(what.find("not found"), std::string::npos) << what;
}

// ---------------------------------------------------------------- load_robot

TEST(LoadRobot, ConfigAppliesToTheModel) {
  const Files f = write_robot(R"(name: renamed
urdf: tiny.urdf
joints: [j_c, j_b, j_a]
sampling_range:
  default: [-pi/2, pi/2]
  j_c: [0.1, 0.2]
ignore_pairs:
  - [link_b, base]
)");
  const hycol::Robot robot = hycol::load_robot(f.config, hermetic());
  const hycol::Model& m = robot.model;
  EXPECT_EQ(robot.config.name, "renamed");
  EXPECT_EQ(m.name, "tiny");
  EXPECT_EQ(robot.urdf_path, (fs::path(f.dir) / "tiny.urdf").lexically_normal().string());
  EXPECT_EQ(robot.srdf_path, "");
  ASSERT_EQ(m.nq(), 3);
  EXPECT_EQ(m.actuated_joint(0).name, "j_c");
  EXPECT_EQ(m.actuated_joint(1).name, "j_b");
  EXPECT_EQ(m.actuated_joint(2).name, "j_a");
  for (int q = 0; q < 3; ++q) EXPECT_EQ(m.actuated_joint(q).q_index, q);
  // Per joint beats default beats the URDF limits.
  EXPECT_DOUBLE_EQ(m.sampling_range[0].lower, 0.1);
  EXPECT_DOUBLE_EQ(m.sampling_range[0].upper, 0.2);
  EXPECT_DOUBLE_EQ(m.sampling_range[1].lower, -M_PI / 2);
  EXPECT_DOUBLE_EQ(m.sampling_range[2].upper, M_PI / 2);
  // The joint limits themselves are untouched.
  EXPECT_DOUBLE_EQ(m.actuated_joint(2).limits.lower, -1);
  EXPECT_DOUBLE_EQ(m.actuated_joint(2).limits.upper, 1);
  ASSERT_EQ(robot.ignored_pairs.size(), 1u);
  const auto [a, b] = robot.ignored_pairs[0];
  EXPECT_LT(a, b);
  EXPECT_EQ(m.links[static_cast<std::size_t>(a)].name, "base");
  EXPECT_EQ(m.links[static_cast<std::size_t>(b)].name, "link_b");
}

TEST(LoadRobot, DefaultsComeFromTheUrdf) {
  const Files f = write_robot("urdf: tiny.urdf\n");
  const hycol::Robot robot = hycol::load_robot(f.config, hermetic());
  const hycol::Model& m = robot.model;
  EXPECT_EQ(robot.config.name, "tiny") << "name defaults to the URDF robot name";
  ASSERT_EQ(m.nq(), 3);
  EXPECT_EQ(m.actuated_joint(0).name, "j_a");
  EXPECT_EQ(m.actuated_joint(1).name, "j_b");
  EXPECT_EQ(m.actuated_joint(2).name, "j_c");
  EXPECT_DOUBLE_EQ(m.sampling_range[0].lower, -1);  // limits
  EXPECT_DOUBLE_EQ(m.sampling_range[0].upper, 1);
  EXPECT_DOUBLE_EQ(m.sampling_range[1].lower, -M_PI);  // continuous
  EXPECT_DOUBLE_EQ(m.sampling_range[1].upper, M_PI);
  EXPECT_DOUBLE_EQ(m.sampling_range[2].lower, 0);
  EXPECT_DOUBLE_EQ(m.sampling_range[2].upper, 0.5);
}

TEST(LoadRobot, BareUrdf) {
  const Files f = write_robot("urdf: tiny.urdf\n");
  const hycol::Robot robot = hycol::load_robot(f.dir + "/tiny.urdf", hermetic());
  EXPECT_EQ(robot.config.path, "");
  EXPECT_EQ(robot.config.name, "tiny");
  EXPECT_EQ(robot.model.nq(), 3);
  EXPECT_EQ(robot.model.collision.size(), 4u);
}

TEST(LoadRobot, PackagePathsAreRelativeToTheConfig) {
  const std::string root = temp_dir("pkg");
  write_file(root + "/pkgs/tiny_description/urdf/tiny.urdf", kUrdf);
  write_file(root + "/other/tiny_description/urdf/tiny.urdf", kUrdf);
  write_file(root + "/config/robot.yaml",
             "urdf: package://tiny_description/urdf/tiny.urdf\n"
             "srdf: package://tiny_description/urdf/tiny.srdf\n"
             "package_paths:\n  tiny_description: ../pkgs/tiny_description\n");
  write_file(root + "/pkgs/tiny_description/urdf/tiny.srdf", "<robot name=\"tiny\"/>\n");
  write_file(root + "/other/tiny_description/urdf/tiny.srdf", "<robot name=\"tiny\"/>\n");
  const hycol::Robot robot = hycol::load_robot(root + "/config/robot.yaml", hermetic());
  EXPECT_EQ(robot.urdf_path, root + "/pkgs/tiny_description/urdf/tiny.urdf");
  EXPECT_EQ(robot.srdf_path, root + "/pkgs/tiny_description/urdf/tiny.srdf");

  // --package-path beats the config.
  hycol::LoadOptions options = hermetic();
  options.package_paths = {"tiny_description=" + root + "/other/tiny_description"};
  const hycol::Robot overridden = hycol::load_robot(root + "/config/robot.yaml", options);
  EXPECT_EQ(overridden.urdf_path, root + "/other/tiny_description/urdf/tiny.urdf");

  options.package_paths = {"tiny_description"};
  const std::string what = input_error([&] { hycol::load_robot(root + "/config/robot.yaml", options); });
  EXPECT_NE(what.find("NAME=DIR"), std::string::npos) << what;
}

TEST(LoadRobot, SamplingRangeForUnknownJoint) {
  const Files f = write_robot("urdf: tiny.urdf\nsampling_range:\n  j_a: [0, 1]\n  ghost: [0, 1]\n");
  const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
  expect_error_at(what, f.config, 4, "sampling_range.ghost", "not an actuated joint");
}

TEST(LoadRobot, SamplingRangeForFixedJoint) {
  const Files f = write_robot("urdf: tiny.urdf\nsampling_range:\n  j_fixed: [0, 1]\n");
  const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
  expect_error_at(what, f.config, 3, "sampling_range.j_fixed", "not an actuated joint");
}

TEST(LoadRobot, IgnorePairsWithUnknownLink) {
  const Files f = write_robot("urdf: tiny.urdf\nignore_pairs:\n  - [base, link_a]\n  - [link_b, ghost_link]\n");
  const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
  expect_error_at(what, f.config, 4, "ignore_pairs", "unknown link 'ghost_link'");
}

TEST(LoadRobot, IgnorePairWithItself) {
  const Files f = write_robot("urdf: tiny.urdf\nignore_pairs:\n  - [tip, tip]\n");
  const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
  expect_error_at(what, f.config, 3, "ignore_pairs", "'tip'");
}

TEST(LoadRobot, JointsMustBeAPermutation) {
  struct Case {
    const char* joints;
    const char* fragment;
  };
  for (const Case& c : {Case{"[j_a, j_b]", "'j_c' is missing"}, Case{"[j_a, j_b, j_c, j_a]", "'j_a' listed twice"},
                       Case{"[j_a, j_b, j_c, j_fixed]", "'j_fixed' is not an actuated joint"},
                       Case{"[j_a, j_b, nope]", "'nope' is not an actuated joint"}}) {
    SCOPED_TRACE(c.joints);
    const Files f = write_robot(std::string("name: t\nurdf: tiny.urdf\njoints: ") + c.joints + "\n");
    const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
    expect_error_at(what, f.config, 3, "joints", c.fragment);
  }
}

TEST(LoadRobot, MissingFilesNameTheConfig) {
  {
    const Files f = write_robot("urdf: nothere.urdf\n");
    const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
    EXPECT_EQ(what.rfind(f.config + ":", 0), 0u) << what;
    EXPECT_NE(what.find(f.dir + "/nothere.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("not found"), std::string::npos) << what;
  }
  {
    const Files f = write_robot("urdf: tiny.urdf\nsrdf: nothere.srdf\n");
    const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
    EXPECT_EQ(what.rfind(f.config + ":", 0), 0u) << what;
    EXPECT_NE(what.find("srdf"), std::string::npos) << what;
    EXPECT_NE(what.find(f.dir + "/nothere.srdf"), std::string::npos) << what;
  }
  {
    const Files f = write_robot("urdf: package://no_such_pkg/tiny.urdf\n");
    const std::string what = input_error([&] { hycol::load_robot(f.config, hermetic()); });
    EXPECT_NE(what.find(f.config), std::string::npos) << what;
    EXPECT_NE(what.find("'no_such_pkg'"), std::string::npos) << what;
  }
}

}  // namespace

namespace {
TEST(RobotConfigDuplicates, KeyGivenTwiceIsAnErrorWithItsLine) {
  const std::string dir = hycol::test::temp_dir("dup");
  hycol::test::write_file(dir + "/robot.yaml", "urdf: a.urdf\nname: x\nurdf: b.urdf\n");
  try {
    hycol::load_robot_config(dir + "/robot.yaml");
    FAIL() << "expected InputError";
  } catch (const hycol::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml:3: urdf: key given twice"), std::string::npos) << e.what();
  }
  hycol::test::write_file(dir + "/nested.yaml", "urdf: a.urdf\nsampling_range:\n  J1: [0, 1]\n  J1: [0, 2]\n");
  try {
    hycol::load_robot_config(dir + "/nested.yaml");
    FAIL() << "expected InputError";
  } catch (const hycol::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nested.yaml:4: sampling_range.J1: key given twice"), std::string::npos)
        << e.what();
  }
}
}  // namespace
