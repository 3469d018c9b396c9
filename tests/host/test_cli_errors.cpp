// The hycol binary on bad input: exit code 2 and one line on stderr,
// "hycol: error: FILE[:LINE]: what is wrong". Also --help and a good inspect.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"

using hycol::test::CliResult;
using hycol::test::run_cli;
using hycol::test::temp_dir;
using hycol::test::write_file;

namespace {

const char* const kLimit = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";

// Three actuated joints (revolute, continuous, prismatic) and one fixed joint.
std::string good_urdf() {
  return std::string(R"(<?xml version="1.0"?>
<robot name="cli_bot">
  <link name="base"><collision><geometry><box size="0.4 0.3 0.2"/></geometry></collision></link>
  <link name="a"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="b"><collision><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
                 <collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="c"/>
  <link name="d"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>)") +
         kLimit + R"(</joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j4" type="prismatic"><parent link="base"/><child link="d"/><axis xyz="1 0 0"/>)" +
         kLimit + R"(</joint>
</robot>
)";
}
constexpr int kActuated = 3, kJoints = 4, kLinks = 5, kElements = 5;

// Writes `content` to DIR/name and returns the path.
std::string file(const std::string& name, const std::string& content) {
  const std::string path = temp_dir("input") + "/" + name;
  write_file(path, content);
  return path;
}

// Exit code 2 and exactly one line on stderr, "hycol: error: ...", containing
// every fragment.
void expect_input_error(const CliResult& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hycol: error: ", 0), 0u) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' not in: " << r.err;
  EXPECT_EQ(r.out, "") << "nothing on stdout";
}

TEST(CliErrors, MissingMeshFile) {
  const std::string urdf = file("robot.urdf", R"(<robot name="m">
  <link name="base"><collision><geometry><mesh filename="meshes/nothere.stl"/></geometry></collision></link>
</robot>
)");
  const std::string mesh = urdf.substr(0, urdf.rfind('/')) + "/meshes/nothere.stl";
  for (const char* command : {"inspect", "fk"}) {
    SCOPED_TRACE(command);
    std::vector<std::string> args{command, urdf};
    if (std::string(command) == "fk") args.insert(args.end(), {"--q", ""});
    expect_input_error(run_cli(args), {urdf + ":2: ", "link 'base'", mesh, "not found"});
  }
}

TEST(CliErrors, BrokenXml) {
  const std::string urdf = file("broken.urdf", "<robot name=\"b\">\n  <link name=\"base\">\n</robot>\n");
  expect_input_error(run_cli({"inspect", urdf}), {urdf + ":3: ", "malformed XML"});
}

TEST(CliErrors, NotXmlAtAll) {
  const std::string urdf = file("text.urdf", "this is not a robot\n");
  expect_input_error(run_cli({"inspect", urdf}), {urdf});
}

TEST(CliErrors, UrdfdomRejectsJointWithUnknownParent) {
  const std::string urdf = file("badparent.urdf", std::string(R"(<robot name="b">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute"><parent link="nolink"/><child link="arm"/><axis xyz="0 0 1"/>)") +
                                                      kLimit + "</joint>\n</robot>\n");
  expect_input_error(run_cli({"inspect", urdf}), {urdf + ": ", "malformed URDF", "nolink", "j1"});
}

TEST(CliErrors, UrdfdomRejectsJointWithoutType) {
  const std::string urdf = file("notype.urdf", R"(<robot name="b">
  <link name="base"/><link name="arm"/>
  <joint name="j1"><parent link="base"/><child link="arm"/></joint>
</robot>
)");
  expect_input_error(run_cli({"inspect", urdf}), {urdf + ": ", "malformed URDF"});
}

TEST(CliErrors, UnknownPackage) {
  const std::string urdf = file("nopkg.urdf", R"(<robot name="m">
  <link name="base"><collision><geometry><mesh filename="package://nope/meshes/a.stl"/></geometry></collision></link>
</robot>
)");
  const CliResult r = run_cli({"inspect", urdf});
  expect_input_error(r, {urdf + ":2: ", "unknown package 'nope'", "package://nope/meshes/a.stl", "--package-path"});
  // The file is named once, with its line, not repeated by the resolver.
  EXPECT_EQ(r.err.find(urdf), r.err.rfind(urdf)) << r.err;
}

TEST(CliErrors, MimicJoint) {
  const std::string urdf = file("mimic.urdf", std::string(R"(<robot name="b">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>)") +
                                                  kLimit + R"(</joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>)" + kLimit +
                                                  R"(<mimic joint="j1"/></joint>
</robot>
)");
  expect_input_error(run_cli({"inspect", urdf}), {urdf + ":6: ", "'j2'", "mimic"});
}

TEST(CliErrors, UnknownKeyInRobotConfig) {
  const std::string dir = temp_dir("config");
  write_file(dir + "/robot.urdf", good_urdf());
  write_file(dir + "/robot.yaml", "name: x\nurdf: robot.urdf\ncolour: red\n");
  expect_input_error(run_cli({"inspect", dir + "/robot.yaml"}), {dir + "/robot.yaml:3: colour: ", "unknown key"});
}

TEST(CliErrors, NonScalarKeyInRobotConfigIsAnInputError) {
  // Used to exit 1 with yaml-cpp's "bad conversion".
  const std::string dir = temp_dir("config");
  write_file(dir + "/robot.urdf", good_urdf());
  write_file(dir + "/robot.yaml", "urdf: robot.urdf\n[a, b]: 1\n");
  expect_input_error(run_cli({"inspect", dir + "/robot.yaml"}), {dir + "/robot.yaml:2: "});
}

TEST(CliErrors, MissingRobotFile) {
  const std::string path = temp_dir("none") + "/robot.urdf";
  expect_input_error(run_cli({"inspect", path}), {path, "not found"});
  const std::string yaml = temp_dir("none") + "/robot.yaml";
  expect_input_error(run_cli({"fk", yaml, "--q", "0"}), {yaml, "not found"});
}

TEST(CliErrors, WrongQCount) {
  const std::string urdf = file("robot.urdf", good_urdf());
  expect_input_error(run_cli({"fk", urdf, "--q", "0.1,0.2"}), {"--q", "expected 3", "got 2"});
  expect_input_error(run_cli({"fk", urdf, "--q", "0,0,0,0"}), {"--q", "expected 3", "got 4"});
  expect_input_error(run_cli({"fk", urdf, "--q", "0,x,0"}), {"--q", "'x'", "not a finite number"});
  expect_input_error(run_cli({"fk", urdf, "--q", "0,nan,0"}), {"--q", "'nan'"});
}

TEST(CliErrors, UnknownFrame) {
  const std::string urdf = file("robot.urdf", good_urdf());
  expect_input_error(run_cli({"fk", urdf, "--q", "0,0,0", "--frame", "ghost"}), {"--frame", "'ghost'", urdf});
}

// fk --trajectory: every bad CSV names the file, its line and the column.
TEST(CliErrors, FkTrajectory) {
  const std::string urdf = file("robot.urdf", good_urdf());
  const std::string dir = temp_dir("trajectory");
  auto csv = [&](const std::string& name, const std::string& content) {
    write_file(dir + "/" + name, content);
    return dir + "/" + name;
  };
  const std::string good = csv("good.csv", "t_us,q_j1,q_j2,q_j4\n0,0,0,0\n");
  const std::string missing = csv("missing.csv", "t_us,q_j1,q_j2\n0,0,0\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", missing}), {missing + ":1: no column q_j4"});
  const std::string bad = csv("bad.csv", "t_us,q_j1,q_j2,q_j4\n0,0,0,0\n\n1000,0,x,0\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", bad}), {bad + ":4: column q_j2 is not a number"});
  const std::string nan = csv("nan.csv", "t_us,q_j1,q_j2,q_j4\n0,0,0,nan\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", nan}), {nan + ":2: column q_j4 is not a number"});
  const std::string trailing = csv("trailing.csv", "t_us,q_j1,q_j2,q_j4\n0,0,0.5rad,0\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", trailing}), {trailing + ":2: column q_j2"});
  const std::string short_row = csv("short.csv", "t_us,q_j1,q_j2,q_j4\n0,0,0\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", short_row}), {short_row + ":2: column q_j4"});
  const std::string header = csv("header.csv", "t_us,q_j1,q_j2,q_j4\n");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", header}), {header, "no rows"});
  const std::string empty = csv("empty.csv", "");
  expect_input_error(run_cli({"fk", urdf, "--trajectory", empty}), {empty, "empty"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", dir + "/none.csv"}), {dir + "/none.csv", "cannot read"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--columns", "q_ref_"}), {good + ":1: no column q_ref_j1"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--columns", ""}), {"--columns"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--time", "time_s"}), {good + ":1: no column time_s"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--frame", "ghost"}), {"--frame", "'ghost'"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--q", "0,0,0"}), {"--q", "--trajectory"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--jacobian"}), {"--jacobian"});
  expect_input_error(run_cli({"fk", urdf, "--trajectory", good, "--json"}), {"--json"});
  expect_input_error(run_cli({"fk", urdf, "--q", "0,0,0", "--columns", "q_"}), {"--columns needs --trajectory"});
  expect_input_error(run_cli({"fk", urdf, "--q", "0,0,0", "-o", dir + "/out.csv"}), {"--output needs --trajectory"});
  const CliResult ok = run_cli({"fk", urdf, "--trajectory", good, "--frame", "d"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, "t_us,d_x,d_y,d_z\n0,0.000000,0.000000,0.000000\n");
}

TEST(CliErrors, BadUsage) {
  const std::string urdf = file("robot.urdf", good_urdf());
  expect_input_error(run_cli({"inspect", urdf, "--bogus"}), {"--bogus", "--help"});
  // Without a subcommand CLI11 reports the missing subcommand first.
  expect_input_error(run_cli({"--bogus"}), {"subcommand", "--help"});
  expect_input_error(run_cli({}), {"subcommand"});
  expect_input_error(run_cli({"frobnicate", urdf}), {"subcommand"});
  expect_input_error(run_cli({"inspect"}), {"ROBOT"});
  expect_input_error(run_cli({"fk", urdf}), {"--q"});
  expect_input_error(run_cli({"fk", urdf, "--q"}), {"--q"});
}

TEST(CliErrors, HelpExitsZero) {
  struct Case {
    std::vector<std::string> args;
    std::string mentions;
  };
  for (const Case& c : {Case{{"--help"}, "inspect"}, Case{{"inspect", "--help"}, "--json"},
                        Case{{"fk", "--help"}, "--q"}, Case{{"inspect", "-h"}, "--package-path"},
                        Case{{"fk", "-h"}, "--jacobian"}, Case{{"collide", "--help"}, "--pair"},
                        Case{{"capsules", "--help"}, "--json"}, Case{{"pairs", "--help"}, "--samples"},
                        Case{{"--help"}, "pairs"}}) {
    SCOPED_TRACE(c.args[0] + (c.args.size() > 1 ? " " + c.args[1] : ""));
    const CliResult r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(c.mentions), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "");
  }
  const CliResult v = run_cli({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("hycol ", 0), 0u) << v.out;
}

TEST(CliInspect, JsonOnASmallUrdf) {
  const std::string urdf = file("robot.urdf", good_urdf());
  const CliResult r = run_cli({"inspect", urdf, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_EQ(j.at("robot"), "cli_bot");
  EXPECT_EQ(j.at("urdf"), urdf);
  const nlohmann::json& counts = j.at("counts");
  EXPECT_EQ(counts.at("actuated_joints"), kActuated);
  EXPECT_EQ(counts.at("joints"), kJoints);
  EXPECT_EQ(counts.at("links"), kLinks);
  EXPECT_EQ(counts.at("collision_elements"), kElements);
  EXPECT_EQ(counts.at("triangles"), 0);
  // The actuated joints, in document order, with their types.
  ASSERT_EQ(j.at("joints").size(), static_cast<std::size_t>(kActuated));
  const char* const names[] = {"j1", "j2", "j4"};
  const char* const types[] = {"revolute", "continuous", "prismatic"};
  for (int q = 0; q < kActuated; ++q) {
    EXPECT_EQ(j["joints"][q].at("name"), names[q]);
    EXPECT_EQ(j["joints"][q].at("type"), types[q]);
    EXPECT_EQ(j["joints"][q].at("q_index"), q);
  }
  // Continuous joint: no limits (null), sampling range [-pi, pi].
  EXPECT_TRUE(j["joints"][1]["limits"][0].is_null());
  EXPECT_DOUBLE_EQ(j["joints"][1]["sampling_range"][1].get<double>(), M_PI);
  ASSERT_EQ(j.at("collision").size(), static_cast<std::size_t>(kElements));
  // The sphere of link a, raised by its <origin>.
  const nlohmann::json& sphere = j["collision"][1];
  EXPECT_EQ(sphere.at("link"), "a");
  EXPECT_EQ(sphere.at("type"), "sphere");
  EXPECT_NEAR(sphere["bounding_box"]["min"][2].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(sphere["bounding_box"]["max"][2].get<double>(), 0.15, 1e-12);
}

}  // namespace
