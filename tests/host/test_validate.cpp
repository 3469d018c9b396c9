// hycol validate (#9): the firmware model built in memory is the generated
// one, and the validation's counts are right: invariants, independence from
// the thread count, and a model made to miss collisions is caught with the
// configurations where it does.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "hycol/bodies.hpp"
#include "hycol/error.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/firmware_model.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/validation.hpp"
#include "hycol_model_hookquad.h"
#include "test_support.hpp"

namespace {

using namespace hycol;

struct Hookquad {
  Robot robot = load_robot(hycol::test::source_path("host/robots/hookquad/robot.yaml"));
  SafetyModelDescription d = describe_safety_model(robot);
};

const Hookquad& hookquad() {
  static const Hookquad h;
  return h;
}

// The same CRC-32 as the committed generated tables, and the same distances
// bit for bit as the compiled ones, on both paths.
TEST(FirmwareModel, InMemoryTablesAreTheGeneratedOnes) {
  const FirmwareModel f(hookquad().d, FirmwarePath::Float), q(hookquad().d, FirmwarePath::Fixed);
  EXPECT_EQ(f.crc32(), hycol_hookquad_info.crc32_f32);
  EXPECT_EQ(q.crc32(), hycol_hookquad_info.crc32_q);
  ASSERT_EQ(f.pair_count(), static_cast<std::size_t>(hycol_hookquad_f32.capsule_pair_count +
                                                     hycol_hookquad_f32.joint_space_pair_count));
  FirmwareModel::Scratch sf(f), sq(q);
  hycol_data_f32 df;
  hycol_data_q dq;
  hycol_data_f32_init(&df);
  hycol_data_q_init(&dq);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  const std::size_t n = hookquad().d.joint_names.size();
  std::vector<double> out(f.pair_count());
  for (int k = 0; k < 200; ++k) {
    std::vector<double> qd(n);
    float qf[HYCOL_MAX_JOINTS] = {}, vf[HYCOL_MAX_JOINTS] = {};
    int32_t qq[HYCOL_MAX_JOINTS] = {}, vq[HYCOL_MAX_JOINTS] = {};
    for (std::size_t j = 0; j < n; ++j) {
      qd[j] = u(rng);
      qf[j] = static_cast<float>(qd[j]);
      qq[j] = to_fixed(qd[j], HYCOL_Q_ANGLE_FRAC);
    }
    ASSERT_EQ(hycol_evaluate_f32(&hycol_hookquad_f32, &df, qf, vf), HYCOL_OK);
    f.distances(qd.data(), sf, out.data());
    for (std::size_t p = 0; p < out.size(); ++p) ASSERT_EQ(out[p], static_cast<double>(df.distance[p])) << k << " " << p;
    ASSERT_EQ(hycol_evaluate_q(&hycol_hookquad_q, &dq, qq, vq), HYCOL_OK);
    q.distances(qd.data(), sq, out.data());
    for (std::size_t p = 0; p < out.size(); ++p)
      ASSERT_EQ(out[p], std::ldexp(static_cast<double>(dq.distance[p]), -HYCOL_Q_DISTANCE_FRAC)) << k << " " << p;
  }
}

TEST(Validate, CountsAddUpAndDoNotDependOnThreads) {
  ValidationOptions o;
  o.samples = 3000;  // three chunks
  o.threads = 1;
  const ValidationResult a = validate_model(hookquad().robot, hookquad().d, o);
  o.threads = 2;
  const ValidationResult b = validate_model(hookquad().robot, hookquad().d, o);
  EXPECT_EQ(a.colliding + a.free, o.samples);
  std::uint64_t missed = 0, sole = 0, most_flags = 0;
  for (std::size_t p = 0; p < a.pairs.size(); ++p) {
    const PairValidation& x = a.pairs[p];
    EXPECT_EQ(x.collisions + x.free, o.samples) << x.name;
    EXPECT_LE(x.flagged_free, x.free) << x.name;
    EXPECT_GE(x.lost_range_pct, 0.0);
    EXPECT_LE(x.lost_range_pct, 100.0);
    missed += x.missed;
    EXPECT_EQ(x.collisions, b.pairs[p].collisions) << x.name;
    EXPECT_EQ(x.flagged_free, b.pairs[p].flagged_free) << x.name;
    // The robot's free configurations are free for every pair: a pair flags
    // at most those it flags among its own free ones, and at least those it
    // alone flags; each flagged robot-free configuration has a flagging pair.
    EXPECT_LE(x.sole_flagged_robot_free, x.flagged_robot_free) << x.name;
    EXPECT_LE(x.flagged_robot_free, a.flagged_free) << x.name;
    EXPECT_LE(x.flagged_robot_free, x.flagged_free) << x.name;
    EXPECT_EQ(x.sole_flagged_robot_free, b.pairs[p].sole_flagged_robot_free) << x.name;
    EXPECT_DOUBLE_EQ(x.robot_lost_range_pct, 100.0 * static_cast<double>(x.flagged_robot_free) / a.free);
    sole += x.sole_flagged_robot_free;
    most_flags = std::max(most_flags, x.flagged_robot_free);
    EXPECT_EQ(x.cls, p < hookquad().d.capsule_pairs.size() ? "capsule" : "joint_space");
  }
  EXPECT_EQ(missed, a.missed);
  EXPECT_LE(sole, a.flagged_free);
  EXPECT_GE(a.flagged_free, most_flags);
  EXPECT_GT(most_flags, 0u);
  EXPECT_EQ(a.colliding, b.colliding);
  EXPECT_EQ(a.flagged_free, b.flagged_free);
  EXPECT_EQ(a.missed, 0u);  // the committed model is conservative (docs/validate.md)
  EXPECT_GT(a.colliding, 0u);
  EXPECT_GT(a.free, 0u);
  o.seed = 2;
  const ValidationResult c = validate_model(hookquad().robot, hookquad().d, o);
  EXPECT_NE(a.colliding * 100000 + a.flagged_free, c.colliding * 100000 + c.flagged_free);  // other configurations
}

// Capsules shrunk to a quarter of their radius no longer contain the legs:
// the validation must report misses, each at a configuration where FCL says
// the meshes collide and the model's distance is positive.
TEST(Validate, AModelThatMissesIsCaughtWithItsConfigurations) {
  SafetyModelDescription d = hookquad().d;
  for (auto& c : d.capsules) c.capsule.radius *= 0.25;
  ValidationOptions o;
  o.samples = 2000;
  o.max_examples = 5;
  const ValidationResult r = validate_model(hookquad().robot, d, o);
  ASSERT_GT(r.missed, 0u);
  ASSERT_EQ(r.missed_examples.size(), 5u);
  const Model& model = hookquad().robot.model;
  const CollisionModel cmodel(model);
  CollisionData cdata(cmodel);
  Data data(model);
  const std::vector<Body> bodies = collision_bodies(model);
  const FirmwareModel fw(d, FirmwarePath::Float);
  FirmwareModel::Scratch scratch(fw);
  std::vector<double> distance(fw.pair_count());
  for (const MissedExample& e : r.missed_examples) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(e.q.data(), static_cast<Eigen::Index>(e.q.size()));
    forward_kinematics(model, data, q);
    cdata.update(data);
    const std::size_t bar = e.pair.find('|');
    const int a = body_of_link(bodies, model.link_index(e.pair.substr(0, bar)));
    const int b = body_of_link(bodies, model.link_index(e.pair.substr(bar + 1)));
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_TRUE(collide_elements(cdata, bodies[static_cast<std::size_t>(a)].elements,
                                 bodies[static_cast<std::size_t>(b)].elements))
        << e.pair;
    fw.distances(e.q.data(), scratch, distance.data());
    std::size_t p = 0;
    while (p < fw.pair_count() && fw.pair_names()[p] != e.pair) ++p;
    ASSERT_LT(p, fw.pair_count());
    EXPECT_GT(distance[p], 0.0) << e.pair;
  }
}

TEST(CliValidate, JsonHasTheIssuesKeysAndTablesAreChecked) {
  const auto r = hycol::test::run_cli({"validate", hycol::test::source_path("host/robots/hookquad/robot.yaml"),
                                       "--samples", "1500", "--json", "--tables",
                                       hycol::test::source_path("generated/hookquad")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"robot", "samples", "colliding", "missed", "lost_range_pct", "path", "pairs", "missed_examples"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["robot"], "hookquad");
  EXPECT_EQ(j["samples"], 1500);
  EXPECT_EQ(j["path"], "float");
  ASSERT_FALSE(j["pairs"].empty());
  for (const char* key : {"name", "class", "lost_range_pct", "missed", "robot_lost_range_pct", "sole_robot_lost_range_pct"})
    EXPECT_TRUE(j["pairs"][0].contains(key)) << key;
  // Tables of another robot: refused, one line naming the folder.
  const auto bad = hycol::test::run_cli({"validate", hycol::test::source_path("host/robots/hookquad/robot.yaml"),
                                         "--samples", "10", "--tables", hycol::test::source_path("generated/solo12")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("generated/solo12"), std::string::npos) << bad.err;
}

// A trajectory through the crossed legs of `./run demo`: the rows there
// collide on the meshes, the standing ones do not; the CSV reader names
// the file, line and column of what it cannot read.
TEST(Validate, TrajectoryRowsAgainstTheMeshes) {
  const std::vector<double> standing(12, 0.0);
  const std::vector<double> crossed = {0, 1.2, -1.0, 0, 0, 0, 0, -1.3, 1.9, 0, 0, 0};
  const TrajectoryResult t = check_trajectory(hookquad().robot, hookquad().d, {standing, crossed, standing});
  EXPECT_EQ(t.rows, 3u);
  EXPECT_EQ(t.colliding_rows, 1u);
  bool crossing = false;
  for (const TrajectoryPair& p : t.pairs) {
    if (p.collisions > 0) {
      EXPECT_EQ(p.first_collision_row, 1u) << p.name;
      EXPECT_EQ(p.min_mesh_distance, 0.0) << p.name;
      EXPECT_LE(p.min_model_distance, 0.0) << p.name << ": a mesh collision the model missed";
      crossing = crossing || p.name == "FL_LOWER_LEG|HL_LOWER_LEG";
    }
  }
  EXPECT_TRUE(crossing);
  const std::string dir = hycol::test::temp_dir("trajectory");
  const std::string good = dir + "/good.csv", bad = dir + "/bad.csv";
  {
    std::ofstream f(good);
    f << "t_us";
    for (const auto& j : hookquad().d.joint_names) f << ",q_" << j;
    f << ",tau_x\n0";
    for (int j = 0; j < 12; ++j) f << "," << 0.01 * j;
    f << ",5\n";
  }
  const auto rows = read_trajectory_csv(good, hookquad().d.joint_names);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0][11], 0.11);
  {
    std::ofstream f(bad);
    f << "t_us,q_FL_HAA\n0,1\n";
  }
  try {
    read_trajectory_csv(bad, hookquad().d.joint_names);
    FAIL() << "a missing column was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":1: no column q_FL_HFE"), std::string::npos) << e.what();
  }
}

// Tracking where the reference is free: only ARMED rows whose reference no
// model pair comes within d0 of, and that have the simulated joints at the
// same time, count; the error is |q - q_ref| over every joint.
TEST(Validate, TrackingCountsOnlyFreeArmedReferences) {
  const auto& names = hookquad().d.joint_names;
  const std::vector<double> standing(12, 0.0);
  const std::vector<double> crossed = {0, 1.2, -1.0, 0, 0, 0, 0, -1.3, 1.9, 0, 0, 0};
  const std::string dir = hycol::test::temp_dir("tracking");
  const std::string reference = dir + "/pilot.csv", actual = dir + "/joints.csv";
  auto row = [](std::ofstream& f, const std::vector<double>& q, double add) {
    for (double x : q) f << "," << x + add;
  };
  {
    std::ofstream f(reference);
    f << "t_us,state,faults";
    for (const auto& j : names) f << ",q_ref_" << j << ",q_" << j;  // pilot.csv interleaves them
    f << "\n";
    auto line = [&](int t, int state, const std::vector<double>& q) {
      f << t << "," << state << ",0";
      for (double x : q) f << "," << x << ",nan";  // the gateway's q: not used
      f << "\n";
    };
    line(0, 1, standing);      // WAIT_DRIVERS: not relayed
    line(1000, 2, standing);   // counts: error 0.02 on joint 3
    line(2000, 2, standing);   // counts: error 0.05 on joint 7 (the largest)
    line(3000, 2, crossed);    // the reference collides: not free
    line(4000, 3, standing);   // SAFE
    line(5000, 2, standing);   // no simulated joints at 5 ms
  }
  {
    std::ofstream f(actual);
    f << "t_us";
    for (const auto& j : names) f << ",q_" << j;
    f << "\n";
    std::vector<double> a = standing, b = standing;
    a[3] = 0.02;
    b[7] = -0.05;
    for (int t = 0; t <= 4000; t += 1000) {
      f << t;
      row(f, t == 1000 ? a : t == 2000 ? b : t == 3000 ? standing : standing, t == 3000 ? 0.5 : 0.0);
      f << "\n";
    }
  }
  const TrackingResult t = check_tracking(hookquad().d, reference, actual);
  EXPECT_EQ(t.reference_rows, 6u);
  EXPECT_EQ(t.free_rows, 2u);
  EXPECT_NEAR(t.max_error, 0.05, 1e-12);
  EXPECT_EQ(t.max_joint, names[7]);
  EXPECT_EQ(t.max_time, "2000");
  EXPECT_NEAR(t.rms_error, std::sqrt((0.02 * 0.02 + 0.05 * 0.05) / 24.0), 1e-12);
  // A reference without its state column is refused, naming it.
  {
    std::ofstream f(dir + "/nostate.csv");
    f << "t_us";
    for (const auto& j : names) f << ",q_ref_" << j;
    f << "\n0";
    row(f, standing, 0.0);
    f << "\n";
  }
  try {
    check_tracking(hookquad().d, dir + "/nostate.csv", actual);
    FAIL() << "a reference without its state was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nostate.csv:1: no column state"), std::string::npos) << e.what();
  }
}

}  // namespace
