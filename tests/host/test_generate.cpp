// `hycol generate` (docs/generate.md): the description (frames against the
// host kinematics), the fixed-point rule, CRC-32 and float literals, the
// committed generated/ folders (staleness), determinism, and bad inputs
// (exit 2, one line naming the file and field, nothing written).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hycol/c_table_writer.hpp"
#include "hycol/c_tables.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics_c_writer.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/mlp.h"  // the firmware capacities
#include "hycol/safety_model.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hycol::test::run_cli;
using hycol::test::source_path;
using hycol::test::temp_dir;

namespace {

// The bundled robots have a can: section: the gateway configuration too.
const char* const kGeneratedFiles[] = {"hycol_model_%s.h", "%s_info.c", "%s_f32.c", "%s_q.c", "hycol_gateway_%s.h",
                                      "%s_gateway.c"};

std::vector<std::string> generated_files(const std::string& name) {
  std::vector<std::string> out;
  for (const char* pattern : kGeneratedFiles) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, pattern, name.c_str());
    out.push_back(buffer);
  }
  return out;
}

// ---------------------------------------------------------------- unit

TEST(CTables, Crc32IsZlibs) {
  EXPECT_EQ(hycol::crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(hycol::crc32(""), 0u);
}

// The written-out kinematics: a frame's parent must be written before it.
TEST(CTables, KinematicsWriterRefusesAParentAfterItsChild) {
  hycol::FloatTables t;
  t.frames.resize(2);
  t.frames[0].parent = 255;
  t.frames[1].parent = 0;
  EXPECT_NE(hycol::forward_kinematics_f32_c("x_", t).find("static void x_forward_kinematics("), std::string::npos);
  t.frames[0].parent = 1;
  EXPECT_THROW(hycol::forward_kinematics_f32_c("x_", t), hycol::RuntimeFailure);
  t.frames[0].parent = 0;  // itself
  EXPECT_THROW(hycol::forward_kinematics_f32_c("x_", t), hycol::RuntimeFailure);
}

TEST(CTables, FixedFormatRule) {
  EXPECT_EQ(hycol::fixed_frac(0.0), 30);
  EXPECT_EQ(hycol::fixed_frac(1.0), 30);
  EXPECT_EQ(hycol::fixed_frac(1.9999999990), 30);  // rounds to 2^31 - 1
  EXPECT_EQ(hycol::fixed_frac(2.0), 29);
  EXPECT_EQ(hycol::fixed_frac(15.9), 27);
  EXPECT_EQ(hycol::fixed_frac(16.0), 26);
  EXPECT_EQ(hycol::fixed_frac(2147483647.0), 0);
  EXPECT_EQ(hycol::fixed_frac(2147483648.0), -1);
  EXPECT_EQ(hycol::to_fixed(-0.5, 1), -1);
  EXPECT_EQ(hycol::to_fixed(0.75, 30), 805306368);
  EXPECT_EQ(hycol::to_fixed(-1.0, 30), -1073741824);
}

TEST(CTables, FloatLiteralsReadBackExactly) {
  EXPECT_EQ(hycol::c_float_literal(0.02f), "0.02f");
  EXPECT_EQ(hycol::c_float_literal(1.0f), "1.0f");
  EXPECT_EQ(hycol::c_float_literal(-0.0f), "-0.0f");
  EXPECT_EQ(hycol::c_float_literal(1e10f), "1e+10f");
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> bits;
  std::vector<float> values{FLT_MIN, FLT_MAX, -FLT_MAX, FLT_TRUE_MIN, 0.1f, 1.0f / 3.0f};
  for (int k = 0; k < 20000; ++k) {
    const std::uint32_t b = bits(rng);
    float v;
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (float v : values) {
    std::string text = hycol::c_float_literal(v);
    ASSERT_EQ(text.back(), 'f');
    text.pop_back();
    ASSERT_NE(text.find_first_of(".e"), std::string::npos) << text;
    const float back = std::strtof(text.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
  }
}

// The frames' folded Rodrigues form (model.h) composed in double gives the
// host kinematics' placement of every frame's link.
void expect_frames_match_kinematics(const std::string& config) {
  const hycol::Robot robot = hycol::load_robot(config);
  const hycol::SafetyModelDescription d = hycol::describe_safety_model(robot);
  ASSERT_FALSE(d.frames.empty());
  hycol::Data data(robot.model);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(robot.model.nq());
    for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
    hycol::forward_kinematics(robot.model, data, q);
    std::vector<Eigen::Matrix3d> r(d.frames.size());
    std::vector<Eigen::Vector3d> p(d.frames.size());
    for (std::size_t f = 0; f < d.frames.size(); ++f) {
      const hycol::SafetyFrame& fr = d.frames[f];
      ASSERT_LT(fr.parent, static_cast<int>(f));
      const Eigen::Matrix3d rp = fr.parent < 0 ? Eigen::Matrix3d::Identity() : r[static_cast<std::size_t>(fr.parent)];
      const Eigen::Vector3d pp = fr.parent < 0 ? Eigen::Vector3d::Zero() : p[static_cast<std::size_t>(fr.parent)];
      const double s = std::sin(q[fr.q]), c = std::cos(q[fr.q]);
      r[f] = rp * (fr.a + s * fr.b + (1 - c) * fr.c);
      p[f] = pp + rp * fr.origin;
      const Eigen::Isometry3d& x = data.link_placement[static_cast<std::size_t>(robot.model.link_index(fr.link))];
      worst = std::max({worst, (r[f] - x.linear()).cwiseAbs().maxCoeff(), (p[f] - x.translation()).cwiseAbs().maxCoeff()});
    }
  }
  EXPECT_LT(worst, 1e-12);
  for (const hycol::SafetyCapsule& c : d.capsules) {
    if (c.frame < 0) EXPECT_EQ(robot.model.links[0].name, c.body);
    else EXPECT_EQ(d.frames[static_cast<std::size_t>(c.frame)].link, c.body);
  }
}

TEST(SafetyModel, FramesMatchTheKinematicsHookquad) {
  expect_frames_match_kinematics(hycol::test::bundled_config());
}

TEST(SafetyModel, FramesMatchTheKinematicsSolo12) {
  HYCOL_REQUIRE_SHARED();
  expect_frames_match_kinematics(hycol::test::solo12_config());
}

TEST(SafetyModel, HookquadMirrorsShareTheTrainedNetworks) {
  const hycol::Robot robot = hycol::load_robot(hycol::test::bundled_config());
  const hycol::SafetyModelDescription d = hycol::describe_safety_model(robot);
  EXPECT_EQ(d.joint_names.size(), 12u);
  EXPECT_EQ(d.frames.size(), 12u);  // the HAA outputs (no geometry) are frames too
  // 28 capsule pairs from the triage, of which the four lower legs against
  // the body are taken by FL's 3-D network and its mirrors (it loses less).
  EXPECT_EQ(d.capsule_pairs.size(), 24u);
  ASSERT_EQ(d.networks.size(), 3u);
  ASSERT_EQ(d.joint_space_pairs.size(), 12u);
  ASSERT_EQ(d.model_choices.size(), 4u);
  for (const auto& c : d.model_choices) {
    EXPECT_TRUE(c.joint_space) << c.pair;
    EXPECT_EQ(c.network_pair, "FL_LOWER_LEG|base_link");
    EXPECT_EQ(c.offset_kind, "empirical");
    EXPECT_LT(c.network_lost_pct, c.capsule_lost_pct) << c.pair;
  }
  double lower_leg_offset = -1;
  for (const auto& p : d.joint_space_pairs) {
    if (p.name.find("LOWER_LEG|base_link") == std::string::npos) continue;
    if (lower_leg_offset < 0) lower_leg_offset = p.offset;
    EXPECT_EQ(p.offset, lower_leg_offset) << p.name;  // one network, one offset
    EXPECT_EQ(p.mirror_check.empty(), p.mirror_of.empty()) << p.name;  // every mirror's own check is committed
  }
  for (const auto& p : d.joint_space_pairs) {
    const hycol::SafetyNetwork& n = d.networks[static_cast<std::size_t>(p.network)];
    EXPECT_EQ(p.mirror_of.empty() ? p.name : p.mirror_of, n.pair) << p.name;
    EXPECT_EQ(static_cast<int>(p.joints.size()) * 2, n.layers.front());
  }
  EXPECT_EQ(d.offset_kind, "certified");
  for (double t : d.torque_limit) EXPECT_EQ(t, 2.7);  // the URDF's effort limits
  EXPECT_EQ(d.content_hash.size(), 16u);
}

// Safety keys of the robot config.
TEST(SafetyModel, SafetyConfigKeys) {
  const std::string dir = temp_dir("config");
  const std::string path = dir + "/robot.yaml";
  hycol::test::write_file(path, "urdf: x.urdf\nmodels: nets\nsafety:\n  capsule: {d0: 0.03}\n"
                                "  joint_space: {kv: 0.1, offset: empirical}\n  torque_limit: {default: 2.5, j1: 3}\n");
  const hycol::RobotConfig c = hycol::load_robot_config(path);
  EXPECT_EQ(c.models, "nets");
  EXPECT_EQ(c.safety.capsule.d0, 0.03);
  EXPECT_EQ(c.safety.capsule.ke, 100.0);
  EXPECT_EQ(c.safety.joint_space.kv, 0.1);
  EXPECT_EQ(c.safety.joint_space.d0, 0.2);
  EXPECT_EQ(c.safety.offset, hycol::RobotConfig::Offset::Empirical);
  EXPECT_EQ(*c.safety.torque_limit_default, 2.5);
  EXPECT_EQ(c.safety.torque_limit.at("j1"), 3.0);
  hycol::test::write_file(path, "urdf: x.urdf\nsafety:\n  torque_limit: 2.7\n");
  EXPECT_EQ(*hycol::load_robot_config(path).safety.torque_limit_default, 2.7);
  hycol::test::write_file(path, "urdf: x.urdf\njoint_space:\n  a|b: {offset: empirical}\n  c|d: {mirror_of: a|b, signs: [1, -1]}\n"
                                "  e|f: {}\n");
  const hycol::RobotConfig js = hycol::load_robot_config(path);
  ASSERT_EQ(js.joint_space.size(), 3u);
  EXPECT_FALSE(js.joint_space.at("a|b").is_mirror());
  EXPECT_EQ(js.joint_space.at("a|b").offset, hycol::RobotConfig::Offset::Empirical);
  EXPECT_EQ(js.joint_space.at("c|d").source, "a|b");
  EXPECT_EQ(js.joint_space.at("c|d").signs, (std::vector<double>{1, -1}));
  EXPECT_FALSE(js.joint_space.at("c|d").offset.has_value());
  EXPECT_FALSE(js.joint_space.at("e|f").is_mirror());
  const std::vector<std::pair<std::string, std::string>> bad{
      {"safety:\n  capsule: {d0: 0.02, gain: 1}\n", ":3: safety.capsule.gain: unknown key"},
      {"safety:\n  capsule: {d0: -1}\n", ":3: safety.capsule.d0: must be positive"},
      {"safety:\n  joint_space: {ke: 0}\n", ":3: safety.joint_space.ke: must be positive"},
      {"safety:\n  joint_space: {offset: best}\n", ":3: safety.joint_space.offset: expected certified or empirical"},
      {"safety:\n  torque_limit: [1, 2]\n", ":3: safety.torque_limit: expected a number"},
      {"safety:\n  torque_limit: {j1: abc}\n", ":3: safety.torque_limit.j1: expected a number"},
      {"safety:\n  speed: 3\n", ":3: safety.speed: unknown key"},
      {"models: [a]\n", ":2: models: expected a string"},
      {"joint_space:\n  a|b: {signs: [1]}\n", ":3: joint_space.a|b.mirror_of: required with signs"},
      {"joint_space:\n  a|b: {mirror_of: c|d}\n", ":3: joint_space.a|b.signs: required with mirror_of"},
      {"joint_space:\n  a|b: {offset: best}\n", ":3: joint_space.a|b.offset: expected certified or empirical"},
      {"joint_space:\n  a|b: {mirror_of: c|d, signs: [1], offset: empirical}\n",
       ":3: joint_space.a|b.offset: a mirror takes its source's offset"},
  };
  for (const auto& [yaml, message] : bad) {
    hycol::test::write_file(path, "urdf: x.urdf\n" + yaml);
    const std::string e = hycol::test::input_error([&] { hycol::load_robot_config(path); });
    EXPECT_NE(e.find(path + message), std::string::npos) << e;
  }
}

// ---------------------------------------------------------------- CLI

void expect_same_files(const std::string& name, const std::string& expected_dir, const std::string& dir,
                       const std::string& hint) {
  for (const std::string& f : generated_files(name)) {
    const std::string want = hycol::test::read_file(expected_dir + "/" + f);
    ASSERT_FALSE(want.empty()) << expected_dir << "/" << f << " is missing; " << hint;
    EXPECT_TRUE(hycol::test::read_file(dir + "/" + f) == want) << f << " differs; " << hint;
  }
}

void expect_fresh(const std::string& robot, const std::string& config) {
  const std::string dir = temp_dir("regenerated");
  const auto r = run_cli({"generate", config, "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_files(robot, source_path("generated/" + robot), dir,
                    "generated/" + robot + " is stale: regenerate it with `build/host/host/hycol generate host/robots/" +
                        robot + "/robot.yaml -o generated/" + robot + "`");
}

TEST(CliGenerate, CommittedHookquadIsFresh) { expect_fresh("hookquad", hycol::test::bundled_config()); }

TEST(CliGenerate, CommittedSolo12IsFresh) {
  HYCOL_REQUIRE_SHARED();
  expect_fresh("solo12", hycol::test::solo12_config());
}

// A writable copy of the bundled robot (config, URDF, pairs, models).
std::string copy_hookquad() {
  const std::string dir = temp_dir("hookquad");
  const fs::path from = source_path("host/robots/hookquad");
  for (const char* f : {"robot.yaml", "hookquad.urdf", "pairs.json", "can.yaml"}) fs::copy_file(from / f, fs::path(dir) / f);
  fs::create_directories(fs::path(dir) / "models");
  for (const auto& e : fs::directory_iterator(from / "models")) fs::copy_file(e.path(), fs::path(dir) / "models" / e.path().filename());
  return dir;
}

// A capsule pair the config names under joint_space is modelled by
// whichever loses less of the free range: its network (the model file's
// figure at the pair's offset) or its capsules (pairs.json's).
void write_lower_leg_network(const std::string& robot, double lost_pct, double lost_certified_pct) {
  nlohmann::json m;
  m["pair"] = "FL_LOWER_LEG|base_link";
  m["joints"] = {"FL_HAA", "FL_HFE", "FL_KFE"};
  std::vector<double> p(6 * 4 + 4 + 4 + 1);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 0.01 * static_cast<double>(i % 7) - 0.03;
  m["model_data"] = {{"kind", "mlp"}, {"layers", {6, 4, 1}}, {"parameters", p}};
  m["offset_certified"] = 0.5;
  m["offset_empirical"] = 0.1;
  m["lost_range_pct"] = lost_pct;
  m["lost_range_pct_certified"] = lost_certified_pct;
  hycol::test::write_file(robot + "/models/FL_LOWER_LEG+base_link.json", m.dump(2));
}

TEST(SafetyModel, CapsulePairNamedUnderJointSpaceTakesTheModelThatLosesLess) {
  const std::string robot = copy_hookquad();
  // The bundled config without its lower-leg entries, then with this test's.
  std::string yaml, line;
  std::istringstream committed(hycol::test::read_file(robot + "/robot.yaml"));
  while (std::getline(committed, line))
    if (line.find("LOWER_LEG|base_link:") == std::string::npos) yaml += line + "\n";
  for (const char* leg : {"FL", "FR", "HL", "HR"}) fs::remove(robot + "/models/" + leg + "_LOWER_LEG+base_link.json");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  const hycol::SafetyModelDescription before = hycol::describe_safety_model(hycol::load_robot(robot + "/robot.yaml"));
  EXPECT_TRUE(before.model_choices.empty());
  yaml.replace(yaml.find("joint_space:\n"), 13,
               "joint_space:\n  FL_LOWER_LEG|base_link: {offset: empirical}\n"
               "  FR_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [-1, 1, 1]}\n");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  auto count_named = [](const hycol::SafetyModelDescription& d, const std::string& name) {
    std::size_t capsule = 0, joint_space = 0;
    for (const auto& p : d.capsule_pairs) capsule += p.name == name;
    for (const auto& p : d.joint_space_pairs) joint_space += p.name == name;
    return std::make_pair(capsule, joint_space);
  };

  // The network loses less at its (empirical) offset: both pairs take it.
  write_lower_leg_network(robot, 0.5, 99.0);
  hycol::SafetyModelDescription d = hycol::describe_safety_model(hycol::load_robot(robot + "/robot.yaml"));
  ASSERT_EQ(d.model_choices.size(), 2u);
  for (const auto& c : d.model_choices) {
    EXPECT_EQ(c.network_pair, "FL_LOWER_LEG|base_link") << c.pair;
    EXPECT_EQ(c.offset_kind, "empirical") << c.pair;
    EXPECT_DOUBLE_EQ(c.network_lost_pct, 0.5) << c.pair;
    EXPECT_GT(c.capsule_lost_pct, 0.5) << c.pair;
    EXPECT_TRUE(c.joint_space) << c.pair;
  }
  for (const char* name : {"FL_LOWER_LEG|base_link", "FR_LOWER_LEG|base_link"}) {
    EXPECT_EQ(count_named(d, name), std::make_pair(std::size_t{0}, std::size_t{1})) << name;
    for (const auto& p : d.joint_space_pairs) {
      if (p.name != name) continue;
      EXPECT_EQ(p.offset_kind, "empirical");
      EXPECT_DOUBLE_EQ(p.offset, 0.1);
    }
  }
  EXPECT_EQ(d.networks.size(), before.networks.size() + 1);
  EXPECT_EQ(d.joint_space_pairs.size(), before.joint_space_pairs.size() + 2);
  EXPECT_EQ(count_named(d, "HL_LOWER_LEG|base_link").first, 1u);  // not named: capsules
  EXPECT_EQ(d.offset_kind, "certified");  // the other pairs keep safety's
  for (const auto& p : d.joint_space_pairs) {
    if (p.name.find("UPPER_LEG|base_link") == std::string::npos) continue;
    EXPECT_EQ(p.offset_kind, "certified") << p.name;
  }
  const std::string taken = d.content_hash;

  // The same network losing more than the capsules (certified offset): capsules.
  yaml.replace(yaml.find("{offset: empirical}"), 19, "{offset: certified}");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  d = hycol::describe_safety_model(hycol::load_robot(robot + "/robot.yaml"));
  ASSERT_EQ(d.model_choices.size(), 2u);
  for (const auto& c : d.model_choices) {
    EXPECT_EQ(c.offset_kind, "certified");
    EXPECT_DOUBLE_EQ(c.network_lost_pct, 99.0);
    EXPECT_FALSE(c.joint_space) << c.pair;
  }
  EXPECT_EQ(d.capsule_pairs.size(), before.capsule_pairs.size());
  EXPECT_EQ(d.networks.size(), before.networks.size());
  EXPECT_NE(d.content_hash, taken);
  EXPECT_NE(d.content_hash, before.content_hash);  // the choice is an input even when the capsules win

  // A mirror's own check (`hycol mirror`'s file under the mirror's name)
  // raises the offset of every pair on the network when it asks for more,
  // never lowers it.
  yaml.replace(yaml.find("{offset: certified}"), 19, "{offset: empirical}");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  auto mirror_offset = [&](double own_empirical, const std::string& mirror_of) {
    nlohmann::json m = nlohmann::json::parse(hycol::test::read_file(robot + "/models/FL_LOWER_LEG+base_link.json"));
    m["pair"] = "FR_LOWER_LEG|base_link";
    m["mirror_of"] = mirror_of;
    m["offset_empirical"] = own_empirical;
    m["lost_range_pct"] = 0.7;
    hycol::test::write_file(robot + "/models/FR_LOWER_LEG+base_link.json", m.dump(2));
    const hycol::SafetyModelDescription dm = hycol::describe_safety_model(hycol::load_robot(robot + "/robot.yaml"));
    double offset = -1, source_offset = -2;
    for (const auto& p : dm.joint_space_pairs) {
      if (p.name == "FR_LOWER_LEG|base_link") offset = p.offset;
      if (p.name == "FL_LOWER_LEG|base_link") source_offset = p.offset;
    }
    EXPECT_EQ(offset, source_offset);  // one network, one offset: the largest any check asks for
    for (const auto& c : dm.model_choices) EXPECT_DOUBLE_EQ(c.network_lost_pct, 0.7) << c.pair;  // the largest figure, for every pair on the network
    return offset;
  };
  EXPECT_DOUBLE_EQ(mirror_offset(0.125, "FL_LOWER_LEG|base_link"), 0.125);
  EXPECT_DOUBLE_EQ(mirror_offset(0.05, "FL_LOWER_LEG|base_link"), 0.1);
  const std::string wrong = hycol::test::input_error([&] { mirror_offset(0.125, "HL_LOWER_LEG|base_link"); });
  EXPECT_NE(wrong.find("FR_LOWER_LEG+base_link.json: mirror_of"), std::string::npos) << wrong;
  fs::remove(robot + "/models/FR_LOWER_LEG+base_link.json");

  // The model file missing: one line naming it and how to make it.
  fs::remove(robot + "/models/FL_LOWER_LEG+base_link.json");
  const auto r = run_cli({"generate", robot + "/robot.yaml", "-o", temp_dir("out")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("FL_LOWER_LEG+base_link.json: missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hycol train"), std::string::npos) << r.err;
}

TEST(CliGenerate, SameInputsSameBytesAndNoAbsolutePaths) {
  const std::string robot = copy_hookquad();
  const std::string a = temp_dir("a"), b = temp_dir("b");
  const auto ra = run_cli({"generate", robot + "/robot.yaml", "-o", a});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const auto rb = run_cli({"generate", source_path("host/robots/hookquad/robot.yaml"), "-o", b + "/nested"});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  expect_same_files("hookquad", a, b + "/nested", "generation is not deterministic or depends on the folder");
  for (const std::string& f : generated_files("hookquad")) {
    const std::string text = hycol::test::read_file(a + "/" + f);
    EXPECT_EQ(text.find(robot), std::string::npos) << f << " names the input folder";
    EXPECT_EQ(text.find(HYCOL_SOURCE_DIR), std::string::npos) << f << " names the source folder";
  }
  // Another offset kind changes the tables and the hash.
  std::string yaml = hycol::test::read_file(robot + "/robot.yaml");
  yaml.replace(yaml.find("offset: certified"), 17, "offset: empirical");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  const std::string c = temp_dir("c");
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", c}).exit_code, 0);
  EXPECT_NE(hycol::test::read_file(c + "/hookquad_info.c"), hycol::test::read_file(a + "/hookquad_info.c"));
}

// The can: file is an input: another bus plan changes the gateway
// configuration and the hash, not the model tables. Without a can: section
// there is no gateway configuration; a can: the firmware could not run is
// refused with its field, and nothing is written.
TEST(CliGenerate, CanSectionIsTheGatewayConfiguration) {
  const std::string robot = copy_hookquad();
  const std::string a = temp_dir("a");
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", a}).exit_code, 0);
  const std::string gateway = hycol::test::read_file(a + "/hookquad_gateway.c");
  EXPECT_NE(gateway.find(".period_us = 1900u"), std::string::npos) << "hycol busplan's period of the 6 MIT motors";
  EXPECT_NE(gateway.find(".host_timeout_us = 5000u"), std::string::npos);
  EXPECT_NE(gateway.find(".torque_limit = 2.7f"), std::string::npos);

  std::string can = hycol::test::read_file(robot + "/can.yaml");
  can.replace(can.find("telemetry_hz: 100"), 17, "telemetry_hz: 50");
  hycol::test::write_file(robot + "/can.yaml", can);
  const std::string b = temp_dir("b");
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", b}).exit_code, 0);
  EXPECT_NE(hycol::test::read_file(b + "/hookquad_gateway.c").find(".telemetry_period_us = 20000u"), std::string::npos);
  EXPECT_NE(hycol::test::read_file(b + "/hookquad_info.c"), hycol::test::read_file(a + "/hookquad_info.c"))
      << "the hash covers can.yaml";
  const auto after_banner = [](const std::string& text) { return text.substr(text.find("*/")); };
  EXPECT_EQ(after_banner(hycol::test::read_file(b + "/hookquad_f32.c")),
            after_banner(hycol::test::read_file(a + "/hookquad_f32.c")))
      << "the tables themselves do not change";

  std::string yaml = hycol::test::read_file(robot + "/robot.yaml");
  yaml.replace(yaml.find("can: can.yaml"), 13, "");
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  const std::string c = a;  // over the folder with a gateway configuration: it goes, it would be stale
  const auto without = run_cli({"generate", robot + "/robot.yaml", "-o", c});
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_FALSE(fs::exists(c + "/hookquad_gateway.c"));
  EXPECT_FALSE(fs::exists(c + "/hycol_gateway_hookquad.h"));
  EXPECT_TRUE(fs::exists(c + "/hookquad_f32.c"));
  EXPECT_NE(without.out.find("removed"), std::string::npos) << without.out;

  yaml += "can: can.yaml\n";
  hycol::test::write_file(robot + "/robot.yaml", yaml);
  can.replace(can.find("rate_hz: 1000"), 13, "rate_hz: 20000");
  hycol::test::write_file(robot + "/can.yaml", can);
  const std::string d = temp_dir("d");
  const auto r = run_cli({"generate", robot + "/robot.yaml", "-o", d});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("can.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("can.host.rate_hz"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d + "/hookquad_info.c"));
}

// A retrained model file with the same weights differs only in its timings:
// the same tables and hash. Another weight changes both.
TEST(CliGenerate, ModelFileTimingsDoNotChangeTheTables) {
  const std::string robot = copy_hookquad();
  const std::string a = temp_dir("timings-a"), b = temp_dir("timings-b"), c = temp_dir("timings-c");
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", a}).exit_code, 0);
  const std::string model = robot + "/models/FL_UPPER_LEG+base_link.json";
  nlohmann::json j = nlohmann::json::parse(hycol::test::read_file(model));
  // Model files hold no run facts now (older ones did): adding them must not matter.
  j["train_seconds"] = 12.5;
  j["evaluation_ns"] = 1.0;
  hycol::test::write_file(model, j.dump(2));
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", b}).exit_code, 0);
  expect_same_files("hookquad", a, b, "a model file's timings changed the generated files");
  j["model_data"]["parameters"][0] = j["model_data"]["parameters"][0].get<double>() + 1e-3;
  hycol::test::write_file(model, j.dump(2));
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", c}).exit_code, 0);
  EXPECT_NE(hycol::test::read_file(c + "/hookquad_info.c"), hycol::test::read_file(a + "/hookquad_info.c"));
  EXPECT_NE(hycol::test::read_file(c + "/hookquad_f32.c"), hycol::test::read_file(a + "/hookquad_f32.c"));
}

// Exit 2, one line naming every fragment, nothing on stdout, and the output
// folder untouched (here: never created).
void expect_generate_error(const std::string& robot_dir, const std::vector<std::string>& fragments,
                           const std::vector<std::string>& extra = {}) {
  const std::string out = temp_dir("out") + "/generated";
  std::vector<std::string> args{"generate", robot_dir + "/robot.yaml", "-o", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.err << r.out;
  EXPECT_EQ(r.err.rfind("hycol: error: ", 0), 0u) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' not in: " << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out)) << "the output folder was created on error";
}

void edit_json(const std::string& path, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(hycol::test::read_file(path));
  edit(j);
  hycol::test::write_file(path, j.dump(2));
}

void edit_text(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = hycol::test::read_file(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  hycol::test::write_file(path, text);
}

TEST(CliGenerate, MissingModelFile) {
  const std::string robot = copy_hookquad();
  fs::remove(robot + "/models/FL_LOWER_LEG+FL_UPPER_LEG.json");
  expect_generate_error(robot, {robot + "/models/FL_LOWER_LEG+FL_UPPER_LEG.json: missing", "hycol train",
                                "--pair 'FL_LOWER_LEG|FL_UPPER_LEG'"});
}

TEST(CliGenerate, MissingModelFolderAndModelsOption) {
  const std::string robot = copy_hookquad();
  fs::rename(robot + "/models", robot + "/nets");
  expect_generate_error(robot, {robot + "/models/FL_", ": missing"});
  const std::string out = temp_dir("out");
  const auto r = run_cli({"generate", robot + "/robot.yaml", "-o", out, "--models", robot + "/nets"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliGenerate, WrongModelKind) {
  const std::string robot = copy_hookquad();
  edit_json(robot + "/models/FL_UPPER_LEG+base_link.json", [](nlohmann::json& j) { j["model_data"]["kind"] = "fourier"; });
  expect_generate_error(robot, {"FL_UPPER_LEG+base_link.json: model_data.kind: 'fourier'", "mlp"});
}

TEST(CliGenerate, ModelTrainedForAnotherPair) {
  const std::string robot = copy_hookquad();
  edit_json(robot + "/models/FL_LOWER_LEG+FL_UPPER_LEG.json", [](nlohmann::json& j) { j["joints"] = {"FR_KFE"}; });
  expect_generate_error(robot, {"FL_LOWER_LEG+FL_UPPER_LEG.json: joints: [FR_KFE]", "another robot or pair"});
}

TEST(CliGenerate, UnknownSafetyKey) {
  const std::string robot = copy_hookquad();
  edit_text(robot + "/robot.yaml", "capsule: {d0: 0.02,", "capsule: {gain: 3, d0: 0.02,");
  expect_generate_error(robot, {robot + "/robot.yaml:", "safety.capsule.gain: unknown key"});
}

TEST(CliGenerate, ValueThatDoesNotFitFixedPoint) {
  {
    const std::string robot = copy_hookquad();
    edit_text(robot + "/robot.yaml", "kv: 0.05", "kv: 1e-5");
    expect_generate_error(robot, {robot + "/robot.yaml: safety.joint_space.kv = 1e-05", "fixed point"});
  }
  {
    const std::string robot = copy_hookquad();
    edit_text(robot + "/robot.yaml", "offset: certified}", "offset: certified}\n  torque_limit: {FL_KFE: 1e10}");
    expect_generate_error(robot, {robot + "/robot.yaml: safety.torque_limit.FL_KFE = 1e+10", "even at Q0"});
  }
  {
    const std::string robot = copy_hookquad();
    edit_text(robot + "/robot.yaml", "offset: certified}", "offset: certified}\n  torque_limit: 3000");
    expect_generate_error(robot, {"safety.torque_limit = 3000", "Q20"});
  }
}

TEST(CliGenerate, CapacityTooSmall) {
  const std::string robot = copy_hookquad();
  constexpr int kWide = HYCOL_MLP_MAX_WIDTH + 8;
  edit_json(robot + "/models/FL_LOWER_LEG+FL_UPPER_LEG.json", [&](nlohmann::json& j) {
    j["model_data"]["layers"] = {2, kWide, 1};
    j["model_data"]["parameters"] = std::vector<double>(2 * kWide + kWide + kWide + 1, 0.25);
  });
  expect_generate_error(robot, {"FL_LOWER_LEG+FL_UPPER_LEG.json: model_data.layers",
                                "units in a layer: " + std::to_string(kWide),
                                "HYCOL_MLP_MAX_WIDTH (" + std::to_string(HYCOL_MLP_MAX_WIDTH) + ", firmware/include/hycol/mlp.h)"});
}

TEST(CliGenerate, MissingOrStalePairsFile) {
  {
    const std::string robot = copy_hookquad();
    fs::remove(robot + "/pairs.json");
    expect_generate_error(robot, {robot + "/pairs.json: not found", "hycol pairs"});
  }
  {
    const std::string robot = copy_hookquad();
    edit_json(robot + "/pairs.json", [](nlohmann::json& j) { std::swap(j["joints"][0], j["joints"][1]); });
    expect_generate_error(robot, {robot + "/pairs.json: joints", "stale", "hycol pairs"});
  }
  {
    const std::string robot = copy_hookquad();
    edit_json(robot + "/pairs.json", [](nlohmann::json& j) { j["capsules"]["links"]["FL_LOWER_LEG"]["radius"] = 0.001; });
    expect_generate_error(robot, {robot + "/pairs.json: capsules.links.FL_LOWER_LEG: does not contain", "stale"});
  }
}

TEST(CliGenerate, NameMustBeACIdentifier) {
  const std::string robot = copy_hookquad();
  edit_text(robot + "/robot.yaml", "name: hookquad", "name: hook-quad");
  expect_generate_error(robot, {robot + "/robot.yaml: name: 'hook-quad' is not a C identifier"});
}

TEST(CliGenerate, AFailedRunLeavesThePreviousFiles) {
  const std::string robot = copy_hookquad();
  const std::string out = temp_dir("out");
  ASSERT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", out}).exit_code, 0);
  std::vector<std::string> before;
  for (const std::string& f : generated_files("hookquad")) before.push_back(hycol::test::read_file(out + "/" + f));
  edit_json(robot + "/models/FL_UPPER_LEG+base_link.json", [](nlohmann::json& j) { j["model_data"]["kind"] = "svm"; });
  EXPECT_EQ(run_cli({"generate", robot + "/robot.yaml", "-o", out}).exit_code, 2);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, generated_files("hookquad").size()) << "temporary or extra files left";
  for (std::size_t i = 0; i < before.size(); ++i)
    EXPECT_TRUE(hycol::test::read_file(out + "/" + generated_files("hookquad")[i]) == before[i]);
}

}  // namespace
