// `hycol fk --json` and `hycol inspect --json` against an independent reading
// of the URDF: tinyxml and plain 3x3 arrays, no urdfdom, no Eigen, no hycol
// kinematics. Agreement to 1e-9 is the acceptance bar of the robot model.
#include <gtest/gtest.h>
#include <tinyxml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "test_support.hpp"

namespace {

struct Mat {
  double m[3][3];
};
struct Pose {
  Mat r;
  double p[3];
};

Mat mul(const Mat& a, const Mat& b) {
  Mat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c.m[i][j] += a.m[i][k] * b.m[k][j];
  return c;
}
Pose compose(const Pose& a, const Pose& b) {
  Pose c;
  c.r = mul(a.r, b.r);
  for (int i = 0; i < 3; ++i) c.p[i] = a.p[i] + a.r.m[i][0] * b.p[0] + a.r.m[i][1] * b.p[1] + a.r.m[i][2] * b.p[2];
  return c;
}
// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat rpy(double r, double p, double y) {
  const Mat rx{{{1, 0, 0}, {0, std::cos(r), -std::sin(r)}, {0, std::sin(r), std::cos(r)}}};
  const Mat ry{{{std::cos(p), 0, std::sin(p)}, {0, 1, 0}, {-std::sin(p), 0, std::cos(p)}}};
  const Mat rz{{{std::cos(y), -std::sin(y), 0}, {std::sin(y), std::cos(y), 0}, {0, 0, 1}}};
  return mul(rz, mul(ry, rx));
}
// Rodrigues about a unit axis.
Mat axis_angle(const double a[3], double t) {
  const double c = std::cos(t), s = std::sin(t), v = 1 - c;
  const double x = a[0], y = a[1], z = a[2];
  return Mat{{{c + x * x * v, x * y * v - z * s, x * z * v + y * s},
              {y * x * v + z * s, c + y * y * v, y * z * v - x * s},
              {z * x * v - y * s, z * y * v + x * s, c + z * z * v}}};
}

void read3(const TiXmlElement* e, const char* attr, double out[3], double fallback) {
  out[0] = out[1] = out[2] = fallback;
  if (e == nullptr || e->Attribute(attr) == nullptr) return;
  std::stringstream s(e->Attribute(attr));
  s >> out[0] >> out[1] >> out[2];
}

struct UrdfJoint {
  std::string name, type, parent, child;
  Pose origin;
  double axis[3];
};

class IndependentFk {
 public:
  explicit IndependentFk(const std::string& path) {
    TiXmlDocument doc(path.c_str());
    if (!doc.LoadFile()) throw std::runtime_error("cannot read " + path);
    for (const TiXmlElement* e = doc.FirstChildElement("robot")->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint")) {
      UrdfJoint j;
      j.name = e->Attribute("name");
      j.type = e->Attribute("type");
      j.parent = e->FirstChildElement("parent")->Attribute("link");
      j.child = e->FirstChildElement("child")->Attribute("link");
      double xyz[3], r[3];
      read3(e->FirstChildElement("origin"), "xyz", xyz, 0);
      read3(e->FirstChildElement("origin"), "rpy", r, 0);
      j.origin.r = rpy(r[0], r[1], r[2]);
      for (int i = 0; i < 3; ++i) j.origin.p[i] = xyz[i];
      j.axis[0] = 1, j.axis[1] = 0, j.axis[2] = 0;
      if (e->FirstChildElement("axis")) read3(e->FirstChildElement("axis"), "xyz", j.axis, 0);
      const double n = std::sqrt(j.axis[0] * j.axis[0] + j.axis[1] * j.axis[1] + j.axis[2] * j.axis[2]);
      for (double& a : j.axis) a /= n;
      by_child_[j.child] = j;
    }
  }
  Pose placement(const std::string& link, const std::map<std::string, double>& q) const {
    Pose x{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {0, 0, 0}};
    std::string at = link;
    std::vector<const UrdfJoint*> chain;
    for (auto it = by_child_.find(at); it != by_child_.end(); it = by_child_.find(it->second.parent))
      chain.push_back(&it->second);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const UrdfJoint& j = **it;
      x = compose(x, j.origin);
      const double v = q.count(j.name) ? q.at(j.name) : 0.0;
      Pose motion{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {0, 0, 0}};
      if (j.type == "revolute" || j.type == "continuous") motion.r = axis_angle(j.axis, v);
      if (j.type == "prismatic")
        for (int i = 0; i < 3; ++i) motion.p[i] = j.axis[i] * v;
      x = compose(x, motion);
    }
    return x;
  }

 private:
  std::map<std::string, UrdfJoint> by_child_;
};

std::string csv(const std::vector<double>& q) {
  std::string s;
  char buf[40];
  for (double v : q) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    s += (s.empty() ? "" : ",") + std::string(buf);
  }
  return s;
}

void check_robot(const std::string& config, const std::string& urdf, int configurations) {
  const IndependentFk ref(urdf);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<std::string> names;
  for (int n = 0; n < configurations; ++n) {
    std::vector<double> q(12);
    for (double& v : q) v = n == 0 ? 0.0 : u(rng);
    const auto r = hycol::test::run_cli({"fk", config, "--q", csv(q), "--json", "--jacobian"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto out = nlohmann::json::parse(r.out);
    names = out.at("joints").get<std::vector<std::string>>();
    ASSERT_EQ(names.size(), 12u);
    std::map<std::string, double> qmap;
    for (std::size_t i = 0; i < names.size(); ++i) qmap[names[i]] = q[i];
    ASSERT_FALSE(out.at("frames").empty());
    for (const auto& [link, frame] : out.at("frames").items()) {
      const Pose x = ref.placement(link, qmap);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(frame["translation"][i].get<double>(), x.p[i], 1e-9) << link;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(frame["rotation"][i][j].get<double>(), x.r.m[i][j], 1e-9) << link;
      // Linear Jacobian rows against central differences of the independent FK.
      for (std::size_t c = 0; c < names.size(); ++c) {
        auto qp = qmap, qm = qmap;
        qp[names[c]] += 1e-6;
        qm[names[c]] -= 1e-6;
        const Pose xp = ref.placement(link, qp), xm = ref.placement(link, qm);
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(frame["jacobian"][i][c].get<double>(), (xp.p[i] - xm.p[i]) / 2e-6, 1e-6) << link << " col " << c;
      }
    }
  }
}

TEST(CliFk, Solo12AgreesWithIndependentUrdfReading) {
  HYCOL_REQUIRE_SHARED();
  check_robot(hycol::test::solo12_config(),
              hycol::test::example_robot_data_dir() + "/robots/solo_description/robots/solo12.urdf", 10);
}

TEST(CliFk, BundledRobotAgreesWithIndependentUrdfReading) {
  check_robot(hycol::test::bundled_config(), hycol::test::source_path("host/robots/hookquad/hookquad.urdf"), 10);
}

TEST(CliFk, FrameSelectionAndTextOutput) {
  const auto r = hycol::test::run_cli({"fk", hycol::test::bundled_config(), "--q", "0,0,0,0,0,0,0,0,0,0,0,0",
                                       "--frame", "FL_FOOT", "--frame", "base_link", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out.at("frames").size(), 2u);
  EXPECT_TRUE(out.at("frames").contains("FL_FOOT"));
  EXPECT_FALSE(out.at("frames").at("FL_FOOT").contains("jacobian"));
  const auto unknown = hycol::test::run_cli({"fk", hycol::test::bundled_config(), "--q", "0,0,0,0,0,0,0,0,0,0,0,0",
                                             "--frame", "NOPE"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("NOPE"), std::string::npos);
  const auto text = hycol::test::run_cli({"fk", hycol::test::bundled_config(), "--q=-0.5,0,0,0,0,0,0,0,0,0,0,0",
                                          "--frame", "FL_FOOT", "--jacobian"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("translation"), std::string::npos);
  EXPECT_NE(text.out.find("J wz"), std::string::npos);
}

// fk --trajectory on a CSV laid out as hycol-pilot writes it (t_us, state,
// q_ref_<joint> and q_<joint> interleaved): each row's frame origins against
// the independent reading, from the columns --columns names, t_us copied as
// written; the default prefix reads the other columns.
TEST(CliFk, TrajectoryRowsAgreeWithIndependentUrdfReading) {
  const IndependentFk ref(hycol::test::source_path("host/robots/hookquad/hookquad.urdf"));
  const auto at_zero = hycol::test::run_cli(
      {"fk", hycol::test::bundled_config(), "--q", "0,0,0,0,0,0,0,0,0,0,0,0", "--frame", "base_link", "--json"});
  ASSERT_EQ(at_zero.exit_code, 0) << at_zero.err;
  const auto names = nlohmann::json::parse(at_zero.out).at("joints").get<std::vector<std::string>>();
  ASSERT_EQ(names.size(), 12u);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  constexpr int kRows = 25;
  std::vector<std::vector<double>> ref_q(kRows, std::vector<double>(12)), act_q = ref_q;
  std::string text = "t_us,state";
  for (const std::string& n : names) text += ",q_ref_" + n + ",q_" + n;
  text += "\n";
  char cell[64];
  for (int r = 0; r < kRows; ++r) {
    text += std::to_string(1000 * r) + "00,2";  // t_us 0, 100000, ...: copied, not parsed
    for (int j = 0; j < 12; ++j) {
      ref_q[r][j] = u(rng);
      act_q[r][j] = u(rng);
      std::snprintf(cell, sizeof cell, ",%.17g,%.17g", ref_q[r][j], act_q[r][j]);
      text += cell;
    }
    text += "\n";
  }
  const std::string dir = hycol::test::temp_dir("fk_trajectory");
  hycol::test::write_file(dir + "/pilot.csv", text);
  const std::vector<std::string> frames = {"FL_FOOT", "HL_LOWER_LEG"};
  for (const std::string prefix : {"q_ref_", "q_"}) {
    SCOPED_TRACE(prefix);
    const std::string out = dir + "/" + prefix + "paths.csv";
    const auto r = hycol::test::run_cli({"fk", hycol::test::bundled_config(), "--trajectory", dir + "/pilot.csv",
                                         "--columns", prefix, "--frame", frames[0], "--frame", frames[1], "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    std::stringstream lines(hycol::test::read_file(out));
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line, "t_us,FL_FOOT_x,FL_FOOT_y,FL_FOOT_z,HL_LOWER_LEG_x,HL_LOWER_LEG_y,HL_LOWER_LEG_z");
    int row = 0;
    for (; std::getline(lines, line); ++row) {
      ASSERT_LT(row, kRows);
      std::stringstream cells(line);
      std::string t;
      std::getline(cells, t, ',');
      EXPECT_EQ(t, std::to_string(1000 * row) + "00");
      std::map<std::string, double> q;
      for (int j = 0; j < 12; ++j) q[names[j]] = prefix == "q_ref_" ? ref_q[row][j] : act_q[row][j];
      for (const std::string& f : frames) {
        const Pose x = ref.placement(f, q);
        for (int i = 0; i < 3; ++i) {
          std::string v;
          ASSERT_TRUE(std::getline(cells, v, ',')) << line;
          EXPECT_NEAR(std::stod(v), x.p[i], 6e-7) << f << " row " << row << " axis " << i;
        }
      }
      EXPECT_FALSE(std::getline(cells, t, ',')) << "more columns than asked: " << line;
    }
    EXPECT_EQ(row, kRows);
  }
  // No t_us column: the row number instead; every link without --frame.
  hycol::test::write_file(dir + "/no_time.csv", "q_" + names[0] + "," + [&] {
    std::string h;
    for (std::size_t j = 1; j < names.size(); ++j) h += (j > 1 ? ",q_" : "q_") + names[j];
    return h;
  }() + "\n0,0,0,0,0,0,0,0,0,0,0,0\n0,0,0,0,0,0,0,0,0,0,0,0\n");
  const auto all = hycol::test::run_cli({"fk", hycol::test::bundled_config(), "--trajectory", dir + "/no_time.csv"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(all.out.rfind("row,base_link_x,base_link_y,base_link_z,", 0), 0u) << all.out.substr(0, 200);
  EXPECT_NE(all.out.find("\n2,"), std::string::npos);
  EXPECT_NE(all.out.find("HR_FOOT_z\n"), std::string::npos);
}

TEST(CliInspect, Solo12ListsTheTwelveActuatedJointsInOrder) {
  HYCOL_REQUIRE_SHARED();
  const auto r = hycol::test::run_cli({"inspect", hycol::test::solo12_config(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  const char* const expected[12] = {"FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE",
                                    "HL_HAA", "HL_HFE", "HL_KFE", "HR_HAA", "HR_HFE", "HR_KFE"};
  ASSERT_EQ(out.at("joints").size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(out["joints"][i]["name"], expected[i]);
    EXPECT_EQ(out["joints"][i]["type"], "revolute");
    EXPECT_NEAR(out["joints"][i]["sampling_range"][1].get<double>(), M_PI, 1e-15);
  }
  EXPECT_EQ(out["counts"]["actuated_joints"], 12);
  EXPECT_EQ(out["counts"]["links"], 17);
  EXPECT_EQ(out["counts"]["collision_elements"], 17);
  const auto text = hycol::test::run_cli({"inspect", hycol::test::solo12_config()});
  ASSERT_EQ(text.exit_code, 0);
  std::size_t at = 0;
  for (const char* name : expected) {
    at = text.out.find(name, at);
    ASSERT_NE(at, std::string::npos) << name << " missing or out of order";
  }
}

}  // namespace
